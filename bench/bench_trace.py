#!/usr/bin/env python3
"""bench_trace.py — what a whole curve costs: `balloon trace` on the benchmark
curves of issue 3, median wall time of 3 runs, points, points per second, and
the folds found and the seconds spent locating them; below rtol 1e-8 also
with the path at a loose tolerance and the rows corrected at rtol
(--path-rtol, 1e-6 or $PATH_RTOL; one thread and two). Run: meson test -C
build --benchmark -v (or directly, with the balloon binary and tolerances as
arguments). Prints figures; never fails on timing."""
import json, os, statistics, subprocess, sys, tempfile, time

balloon = sys.argv[1]
cases = [
    ("planar virgin single-loop, l0 5.9 -> 10.3", ["--param", "l0", "--from", "5.9", "--to", "10.3"]),
    ("drag g=33 b=0.527 L=2, delta0 -0.8 -> 0.45",
     ["--param", "delta0", "--from", "-0.8", "--to", "0.45", "--dn", "1", "--Lambda", "2", "--b", "0.527"]),
    ("drag g=50 b=0.527 L=2, delta0 -0.8 -> 0.45",
     ["--param", "delta0", "--from", "-0.8", "--to", "0.45", "--dn", "1", "--Lambda", "2", "--b", "0.527",
      "--gamma", "50"]),
]
tols = sys.argv[2:] or ["1e-8"]
path_rtol = os.environ.get("PATH_RTOL", "1e-6")
print(f"{'curve':46s} {'rtol':>6s} {'median s':>9s} {'points':>7s} {'pts/s':>7s} {'folds':>5s} {'fold s':>7s} {'shots':>6s}")
for name, args in cases:
    for rtol, extra in [(t, e) for t in tols for e in
                        ([[]] + ([["--path-rtol", path_rtol, "--threads", "1"], ["--path-rtol", path_rtol, "--threads", "2"]]
                                 if float(t) < 1e-8 else []))]:
        out = tempfile.mkdtemp()
        times, fold_s = [], []
        for _ in range(3):
            t0 = time.perf_counter()
            r = subprocess.run([balloon, "trace", *args, "--rtol", rtol, *extra, "--out", out], capture_output=True, text=True)
            times.append(time.perf_counter() - t0)
            run = json.load(open(os.path.join(out, "run.json")))
            fold_s.append(run.get("timing", {}).get("folds", float("nan")))
        folds = sum(1 for s in json.load(open(os.path.join(out, "special.json"))) if s["type"] == "fold")
        med = statistics.median(times)
        label = name if not extra else f"  path {path_rtol}" + (", 2 threads" if "2" in extra else ", 1 thread")
        print(f"{label:46s} {rtol:>6s} {med:9.3f} {run['points']:7d} {run['points'] / med:7.0f} {folds:5d}"
              f" {statistics.median(fold_s):7.3f} {run['shots']:6d}"
              + ("" if r.returncode == 0 else f"  (exit {r.returncode}: {r.stderr.strip()})"))

# -- issue 15: the planar single-loop branch with its fold, by the quadrature and by
# shooting, at rtol 1e-12 (and the quadrature at 1e-13), one thread: the computation
# (run.json: start, path, folds) and the whole process, medians of 7; the rows' worst p_e
# error against re-solves at rtol 1e-14 by the quadrature (every 8th row)
print()
print(f"{'planar l0 5.9 -> 10.3':38s} {'computed s':>10s} {'process s':>9s} {'points':>6s} {'shots':>6s} "
      f"{'fold pe':>20s} {'rows: worst p_e error':>22s}")
for method, rtol in (("quadrature", "1e-12"), ("quadrature", "1e-13"), ("variational", "1e-12")):
    args = ["--param", "l0", "--from", "5.9", "--to", "10.3", "--rtol", rtol, "--threads", "1"]
    out = tempfile.mkdtemp()
    comp, wall = [], []
    for _ in range(7):
        t0 = time.perf_counter()
        subprocess.run([balloon, "trace", *args, "--method", method, "--out", out], capture_output=True, check=True)
        wall.append(time.perf_counter() - t0)
        run = json.load(open(os.path.join(out, "run.json")))
        comp.append(sum(run["timing"][k] for k in ("start", "path", "folds")))
    fold = [s for s in json.load(open(os.path.join(out, "special.json"))) if s["type"] == "fold"][0]
    rows = open(os.path.join(out, "branch.csv")).read().splitlines()[1:]
    worst = 0.0
    for row in rows[::8]:
        f = row.split(",")
        pe, l0, al = float(f[2]), float(f[4]), float(f[6])
        guess = os.path.join(out, "row.json")
        json.dump({"pe": pe, "alpha": al, "beta": 0.0, "l0": l0}, open(guess, "w"))
        r = subprocess.run([balloon, "solve", "--guess", guess, "--l0", repr(l0), "--rtol", "1e-14", "--method",
                            "quadrature"], capture_output=True, text=True)
        if r.returncode == 0:
            worst = max(worst, abs(pe - json.loads(r.stdout)["pe"]) / pe)
    print(f"{method + ', rtol ' + rtol:38s} {statistics.median(comp):10.4f} {statistics.median(wall):9.4f} {run['points']:6d} "
          f"{run['shots']:6d} {fold['pe']:20.15f} {worst:22.1e}")
