#!/usr/bin/env python3
"""work_precision.py — what each accuracy setting buys, and what it costs.

For a planar and a drag balloon at fixed Δ0, the folds of a planar and a drag
curve, and those whole curves (rows re-converged at max accuracy), the error against a run at --accuracy max (and
the first integral's drift) against the time, for each preset, both
sensitivity methods, Adams against BDF, single against multiple shooting
(also on a 30-loop string), the tension clock against s, the planar against the
6-state model, and without drag the quadrature of the first integral against
shooting. Drag-free errors are against the quadrature at --accuracy max (exact to
round-off), the others against the same method at max. Prints a markdown table; with --csv DIR also writes
DIR/wp-*/branch.csv for `balloon plot`. Run on demand (minutes):

    python3 bench/work_precision.py build/balloon [--csv DIR]
"""
import json, math, os, statistics, subprocess, sys, tempfile

balloon = sys.argv[1]
csv_dir = sys.argv[sys.argv.index("--csv") + 1] if "--csv" in sys.argv else None
presets = ["fast", "default", "high", "max"]
tmp = tempfile.mkdtemp()


def solve(args, preset, method="variational", repeat=5):
    """method: variational | cvodes, with +bdf (the integrator), +multiple (multiple shooting)
    or +s (stepping in s, not the tension clock); or quadrature"""
    times, out = [], None
    integ = "bdf" if method.endswith("+bdf") else "adams"
    shooting = "multiple" if method.endswith("+multiple") else "single"
    clock = "s" if method.endswith("+s") else "tension"
    method = method.split("+")[0]
    for _ in range(repeat):
        r = subprocess.run([balloon, "solve", *args, "--accuracy", preset, "--method", method, "--integrator", integ,
                            "--shooting", shooting, "--clock", clock], capture_output=True, text=True, check=True)
        out = json.loads(r.stdout)
        times.append(out["cost"]["seconds"])
    return out, statistics.median(times)


def trace(args, preset, clock="tension", method="variational"):
    d = os.path.join(tmp, "t")
    subprocess.run([balloon, "trace", *args, "--accuracy", preset, "--clock", clock, "--method", method, "--out", d],
                   capture_output=True, check=True)
    run = json.load(open(os.path.join(d, "run.json")))
    folds = [s for s in json.load(open(os.path.join(d, "special.json"))) if s["type"] == "fold"]
    rows = open(os.path.join(d, "branch.csv")).read().splitlines()[1:]
    return folds, run["seconds"], rows


planar = ["--delta0", "-0.5", "--b", "0.527"]
drag = ["--delta0", "-0.5", "--b", "0.527", "--dn", "1", "--Lambda", "2"]
series = {}
print("| case | setting | seconds (median) | error | estimate | first-integral drift |")
print("|---|---|---|---|---|---|")
full = planar + ["--model", "drag"]   # the same drag-free balloon in the 6-state model
# a long string: the 30-loop balloon of p_e = 5 with h = 50 (l0 ≈ 183); the unknown is l0
long = ["--pe", "5", "--h", "50", "--delta0-guess", "0.727"]
all_methods = ["variational", "variational+s", "cvodes", "variational+bdf", "variational+multiple"]
for name, args, methods, key in [("planar solve, Δ0 = −0.5", planar, all_methods + ["quadrature"], "pe"),
                                 ("same, 6-state model", full, all_methods[:4], "pe"),
                                 ("drag solve, Δ0 = −0.5", drag, all_methods, "pe"),
                                 ("planar 30-loop string, p_e = 5, h = 50", long,
                                  ["variational", "variational+s", "variational+multiple", "quadrature"], "l0")]:
    drag_free = "--dn" not in args
    planar_args = [a for i, a in enumerate(args) if a != "--model" and (i == 0 or args[i - 1] != "--model")]
    qref = solve(planar_args, "max", "quadrature", 1)[0] if drag_free else None   # the 6-state model's too
    for method in methods:
        repeat = 1 if args is long else 5
        ref = qref if drag_free else solve(args, "max", method, repeat)[0]
        for p in presets[:-1]:
            out, t = solve(args, p, method, repeat)
            err = abs(out[key] - ref[key]) / ref[key]
            est = out["error_estimate"].get(key, float("nan")) / ref[key]
            seg = f", {out['shooting']['segments']} segments" if out["shooting"]["segments"] > 1 else ""
            print(f"| {name}, {method}{seg} | {p} | {t:.5f} | {err:.1e} ({key}, rel.) | {est:.1e} | {out['first_integral_drift']:.1e} |")
            series.setdefault(f"{name} {method}", []).append((t, err))

curves = [("planar single-loop fold", ["--param", "l0", "--from", "5.9", "--to", "10.3"]),
          ("drag curve, 11 folds", ["--param", "delta0", "--from", "-0.8", "--to", "0.45", "--dn", "1",
                                    "--Lambda", "2", "--b", "0.527"])]
for name, args, clock, method in [(n, a, c, m) for n, a in curves for c, m in
                                  (("tension", "variational"), ("s", "variational"), ("tension", "quadrature"))
                                  if m == "variational" or "--dn" not in a]:
    drag_free = "--dn" not in args
    ref, _, _ = trace(args, "max", "tension", "quadrature" if drag_free else "variational")
    if clock == "s":
        name += ", in s"
    if method == "quadrature":
        name += ", quadrature"
    for p in presets[:-1]:
        folds, t, rows = trace(args, p, clock, method)
        if len(folds) != len(ref):
            print(f"| {name} | {p} | {t:.3f} | {len(folds)} folds, not {len(ref)} | | |")
            continue
        err = max(abs(a["value"] - b["value"]) / max(abs(b["value"]), 1e-3) for a, b in zip(folds, ref))
        est = max(a["error"] / max(abs(a["value"]), 1e-3) for a in folds)
        print(f"| {name} ({len(rows)} points) | {p} | {t:.3f} | {err:.1e} (folds, max rel.) | {est:.1e} | |")
        series.setdefault(name, []).append((t, err))
        # the whole curve: every fourth row against the balloon re-converged from it
        # at --accuracy max with its l0 held (rows at a fold in l0 are skipped: there
        # l0 cannot be held); p_e's relative error against the row's own estimate
        werr = west = 0.0
        for row in rows[::4]:
            f = row.split(",")
            d0, pe, l0, al, be, pe_err = float(f[1]), float(f[2]), float(f[4]), float(f[6]), float(f[7]), float(f[12])
            guess = os.path.join(tmp, "row.json")
            json.dump({"pe": pe, "alpha": al, "beta": be, "l0": l0}, open(guess, "w"))
            extra = args[args.index("--dn"):] if "--dn" in args else []
            r = subprocess.run([balloon, "solve", "--guess", guess, "--l0", repr(l0), "--accuracy", "max", *extra],
                               capture_output=True, text=True)
            if r.returncode != 0:
                continue
            exact = json.loads(r.stdout)["pe"]
            werr = max(werr, abs(pe - exact) / exact)
            west = max(west, pe_err / exact)
        print(f"| {name}, whole curve (every 4th row) | {p} | {t:.3f} | {werr:.1e} (p_e, max rel.) | {west:.1e} | |")

if csv_dir:
    for name, pts in series.items():
        d = os.path.join(csv_dir, "wp-" + "".join(c if c.isalnum() else "-" for c in name))
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "branch.csv"), "w") as f:
            f.write("log10_seconds,log10_error\n")
            for t, e in pts:
                f.write(f"{math.log10(t)},{math.log10(max(e, 1e-16))}\n")
        json.dump([], open(os.path.join(d, "special.json"), "w"))
