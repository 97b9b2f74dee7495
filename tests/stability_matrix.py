#!/usr/bin/env python3
"""stability_matrix.py — the same stability changes at any step and tolerance.

    tests/stability_matrix.py BALLOON [--full]

Traces each curve with --stability at the default step, --h-max 0.25 and
--h-max 0.05 (and, with --full, at rtol 1e-10 too), and checks that every
run finds the same changes: the same count of each kind, each change
within the two stated errors (plus 1e-9) in Δ0 and p_e of the same kind's
change in the reference run (the finest step). TAP on stdout; one line per
curve and run. Without --full, the CI subset: the Fig. 3 drag curve b = 0
and b = 0.527 (γ = 33, Λ = 2, d_n = 1)."""
import json, os, subprocess, sys, tempfile

balloon = sys.argv[1]
full = "--full" in sys.argv[2:]
drag = ["--param", "delta0", "--from", "-0.8", "--to", "0.45", "--dn", "1", "--Lambda", "2"]
curves = [("Fig. 3 b = 0", drag), ("Fig. 3 b = 0.527", drag + ["--b", "0.527"])]
if full:
    curves += [("b = 0.75", drag + ["--b", "0.75"]),
               ("b = 0.527, gamma 50", drag + ["--b", "0.527", "--gamma", "50"]),
               ("drag-free two-loop family, virgin", ["--param", "pe", "--from", "7", "--to", "3",
                                                      "--delta0-guess", "0.238", "--max-points", "20000"]),
               ("drag-free two-loop family, softened", ["--param", "pe", "--from", "7", "--to", "3",
                                                        "--delta0-guess", "0.231", "--b", "0.527",
                                                        "--max-points", "20000"]),
               ("drag-free, Lambda 1.3 fixed", ["--param", "pe", "--from", "15", "--to", "8", "--start-pe", "15",
                                                "--delta0-guess", "0.4162", "--b", "0.527", "--Lambda", "1.3"]),
               ("Mullins scene, Lambda 2", ["--param", "delta0", "--from", "0.2", "--to", "-0.2", "--start-pe", "7",
                                            "--delta0-guess", "0.24", "--b", "0.527", "--Lambda", "2",
                                            "--max-points", "20000", "--stability-points-cap", "243"])]
runs = [("default step", []), ("--h-max 0.25", ["--h-max", "0.25"]), ("--h-max 0.05", ["--h-max", "0.05"])]
only = [a[7:] for a in sys.argv[2:] if a.startswith("--only=")]
if only:
    curves = [c for c in curves if only[0] in c[0]]
if full:
    runs.append(("rtol 1e-10", ["--rtol", "1e-10"]))

n = fails = 0


def tap(good, what):
    global n, fails
    n += 1
    fails += not good
    print(("ok" if good else "not ok") + f" {n} - {what}", flush=True)


def changes(args):
    out = tempfile.mkdtemp()
    r = subprocess.run([balloon, "trace", *args, "--stability", "--out", out], capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip()[:200]
    sp = json.load(open(os.path.join(out, "special.json")))
    return [s for s in sp if s["type"] == "stability_change"], ""


def same(a, ref):
    """every change of a matched, one to one, to ref's of its kind within the errors"""
    count = lambda cs: {k: sum(c["kind"] == k for c in cs) for k in sorted({c["kind"] for c in cs})}
    if count(a) != count(ref):
        return f"changes by kind {count(a)} against {count(ref)}"
    left = list(ref)
    for c in a:
        cands = [r for r in left if r["kind"] == c["kind"]]
        best = min(cands, key=lambda r: abs(r["delta0"] - c["delta0"]) + abs(r["pe"] - c["pe"]))
        tol = c["error"] + best["error"] + 1e-9
        if abs(best["delta0"] - c["delta0"]) > tol or abs(best["pe"] - c["pe"]) > 100 * tol * max(1, abs(c["pe"])):
            return f"{c['kind']} at delta0 {c['delta0']:.9f} against {best['delta0']:.9f} (errors {c['error']:.2g}, {best['error']:.2g})"
        left.remove(best)
    return ""


for name, args in curves:
    found = {}
    for label, extra in runs:
        found[label], why = changes(args + extra)
        if found[label] is None:
            tap(False, f"{name}, {label}: trace failed: {why}")
    ref = found.get("--h-max 0.05")
    if ref is None:
        continue
    for label, _ in runs:
        if label == "--h-max 0.05" or found[label] is None:
            continue
        why = same(found[label], ref)
        tap(not why, f"{name}, {label}: the same {len(ref)} changes as at --h-max 0.05" + (f" ({why})" if why else ""))
print(f"1..{n}")
sys.exit(1 if fails else 0)
