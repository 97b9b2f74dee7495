#!/usr/bin/env python3
"""bench_boundary.py — what a stability boundary costs: a Hopf point of the
Fig. 3 drag curve (b = 0, gamma = 33, Lambda = 2, d_n = 1, the one at
delta0 = -0.0843) followed by `balloon folds --from-special` up in gamma to
80, in d_n to 1.2, and down in gamma round its turn at gamma 22.76 back to
33 (and the first two in steps of 1 %: about 100 points); median wall
time of 5 runs, the points, milliseconds a point, and the
shooting refinements of the crossing eigenvalue a point.  Run: meson test
-C build --benchmark -v (or directly, with the balloon binary).  Prints
figures; never fails on timing."""
import csv, json, os, statistics, subprocess, sys, tempfile, time

balloon = sys.argv[1]
work = tempfile.mkdtemp()
subprocess.run([balloon, "trace", "--param", "delta0", "--from", "-0.2", "--to", "0.0", "--dn", "1", "--Lambda", "2",
                "--stability", "--out", f"{work}/seed"], capture_output=True, check=True)
special = json.load(open(f"{work}/seed/special.json"))
hopf = next(k for k, e in enumerate(special) if e.get("kind") == "hopf")
cases = [("gamma 33 -> 80", ["--param", "gamma", "--to", "80"]),
         ("dn 1 -> 1.2", ["--param", "dn", "--to", "1.2"]),
         ("gamma 33 -> turn at 22.76 -> 33", ["--param", "gamma", "--to", "20"]),
         ("gamma 33 -> 80, --max-step 0.01", ["--param", "gamma", "--to", "80", "--max-step", "0.01"]),
         ("dn 1 -> 1.2, --max-step 0.01", ["--param", "dn", "--to", "1.2", "--max-step", "0.01"])]
print(f"{'boundary':34s} {'median s':>9s} {'points':>7s} {'ms/point':>9s} {'shots/point':>12s}")
for name, args in cases:
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        r = subprocess.run([balloon, "folds", "--from-special", f"{work}/seed/special.json", "--index", str(hopf), *args,
                            "--out", f"{work}/b"], capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
    rows = list(csv.DictReader(open(f"{work}/b/boundary.csv")))
    run = json.load(open(f"{work}/b/run.json"))
    med = statistics.median(times)
    print(f"{name:34s} {med:9.3f} {len(rows):7d} {1e3 * med / len(rows):9.1f} {run['shots'] / len(rows):12.1f}"
          + ("" if r.returncode == 0 else f"  (exit {r.returncode}: {r.stderr.strip()})"))
