#!/usr/bin/env python3
"""bench_python.py — a solve from Python against the same solve in C
(bench_find): medians of interleaved batches, the ratio and the
difference per solve.  The issue's bound: within 10 % or 50 µs.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py build/bench/bench_find
"""
import statistics
import subprocess
import sys
import time

import balloon

CASES = [
    ("pe 15, delta0_guess -0.676", dict(pe=15, delta0_guess=-0.676)),
    ("delta0 -0.5 (l0 20/3)", dict(delta0=-0.5)),
    ("drag: pe 7, delta0_guess 0.23, dn 1, Lambda 2", dict(pe=7, delta0_guess=0.23, dn=1, Lambda=2)),
]


def c_medians(exe):
    out = subprocess.run([exe], capture_output=True, text=True, check=True).stdout
    return {line.rsplit(":", 1)[0]: float(line.rsplit(":", 1)[1].split()[0]) for line in out.splitlines()}


def py_median(kw, repeat=201):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        balloon.solve(**kw)
        t.append(time.perf_counter() - t0)
    return 1e6 * statistics.median(t)


def main():
    exe = sys.argv[1]
    rounds = 5
    c = {name: [] for name, _ in CASES}
    p = {name: [] for name, _ in CASES}
    for _ in range(rounds):              # interleaved: the machine's noise shared
        for name, med in c_medians(exe).items():
            c[name].append(med)
        for name, kw in CASES:
            p[name].append(py_median(kw))
    print(f"{'case':48s} {'C us':>9s} {'Python us':>10s} {'ratio':>6s} {'diff us':>8s}")
    for name, _ in CASES:
        cm, pm = statistics.median(c[name]), statistics.median(p[name])
        print(f"{name:48s} {cm:9.1f} {pm:10.1f} {pm / cm:6.3f} {pm - cm:8.1f}")


if __name__ == "__main__":
    main()
