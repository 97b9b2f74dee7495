#!/usr/bin/env python3
"""test_extremes.py — the extremes of issue 5: each either solves with verified
accuracy (residual, first integral, and agreement with a tighter solve) or stops
with one clear line and a non-zero exit, never a NaN and never a number printed as
an answer when it failed. TAP."""
import json, math, subprocess, sys

balloon = sys.argv[1]
n = failed = 0


def check(ok, desc):
    global n, failed
    n += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {n} - {desc}", flush=True)


def solve(args):
    r = subprocess.run([balloon, "solve", *args], capture_output=True, text=True)
    return r


def verified(args, desc, flag=None):
    """solves, finite, small residual and drift, error estimate small, optional flag"""
    r = solve(args)
    if r.returncode != 0:
        check(False, f"{desc}: {' '.join(args)} failed: {r.stderr.strip()}")
        return None
    d = json.loads(r.stdout)
    d = d[0] if isinstance(d, list) else d
    nums = [v for v in d.values() if isinstance(v, float)]
    # Newton's tolerance grows with the string's deformed length (docs/model.md, Newton)
    size = max(1.0, d["lambda_e"] * d["l0"] / 10)
    ok = all(math.isfinite(v) for v in nums) and d["residual"] < 1e-6 * size and d["first_integral_drift"] < 1e-5 \
        and d["error_estimate"].get("pe", 1) < 1e-5 * d["pe"]
    if flag is not None:
        ok = ok and d["outside_model_range"] == flag
    check(ok, f"{desc}: p_e = {d['pe']:.6g}, l0 = {d['l0']:.6g}, λ_max = {d['lambda_max']:.3g}, "
              f"residual {d['residual']:.1e}, drift {d['first_integral_drift']:.1e}"
              + ("" if flag is None else f", outside the model's range: {d['outside_model_range']}"))
    return d


def clear_failure(args, pattern, desc):
    r = solve(args)
    ok = r.returncode == 3 and not r.stdout and pattern in r.stderr and r.stderr.count("\n") == 1 \
        and "nan" not in r.stderr.lower()
    check(ok, f"{desc}: exit {r.returncode}, '{r.stderr.strip()[:90]}'")


# nearly slack: small eyelet tension, λ_e → 1⁺
verified(["--pe", "2", "--l0-max", "60"], "low tension, λ_e → 1⁺ (p_e = 2)")
clear_failure(["--pe", "0.05", "--l0-max", "30"], "the first integral needs p_e >= 0.49", "p_e = 0.05: no balloon (below the first integral's least p_e), said so")
# large stretch: flagged, not hidden
verified(["--delta0", "-5"], "λ ≈ 6 at Δ0 = -5, flagged", flag=True)
verified(["--delta0", "0.02"], "λ ≈ 6 near the single-loop asymptote, flagged", flag=True)
verified(["--delta0", "-0.6"], "λ < 3 is inside the model's range", flag=False)
# the √ singularity: Λ = λ_e at the start; Λ fixed and crossed inside the string
verified(["--delta0", "-0.5", "--b", "2"], "Λ = λ_e, b = 2 (the singular start, strongest softening)")
# (a nearly straight string keeps λ_e just below a fixed Λ, where dp/dλ is infinite:
# the crossing needs the stretch to vary, as on a right single-loop balloon)
d = verified(["--pe", "18", "--delta0-guess", "-0.1", "--crossings", "0", "--b", "0.75", "--Lambda", "1.6"],
             "Λ = 1.6 fixed, crossed inside the string")
if d:
    check(d["lambda_min"] < 1.6 < d["lambda_max"], f"the stretch does cross Λ there ({d['lambda_min']:.4f} … {d['lambda_max']:.4f})")
# very stiff and very fast strings
verified(["--delta0", "-0.676", "--gamma", "1000"], "γ = 1000")
verified(["--delta0", "-0.2", "--gamma", "10000"], "γ = 10⁴, nearly inextensible")
clear_failure(["--delta0", "-0.5", "--gamma", "5"], "unbounded tension near l0 = 4.0",
              "γ = 5: the single-loop family ends at l0 = π√(γ/3) = 4.06 < 6.67")
verified(["--delta0", "-1.8", "--gamma", "5"], "γ = 5 within its family")
# eyelet heights
verified(["--delta0", "-0.5", "--h", "1"], "h = 1")
clear_failure(["--delta0", "-0.5", "--h", "50"], "unbounded tension near l0 = 10.41", "h = 50 at Δ0 = -0.5: past l0 = π√11")
verified(["--delta0", "-4", "--h", "50"], "h = 50 within the family", flag=True)
# strong drag, strong softening
verified(["--delta0", "-0.5", "--dn", "10", "--Lambda", "2", "--b", "0.527"], "d_n = 10")
verified(["--delta0", "-0.5", "--b", "2", "--Lambda", "2"], "b = 2, Λ = 2")
# a long string: the 30-loop balloon of p_e = 5 at h = 50 (l0 ≈ 183), by single and
# by multiple shooting; they agree within their error estimates, and multiple
# shooting's estimate is no larger (tighter integration, restarted per segment;
# single shooting in the tension clock comes as close: in s its estimate was
# 9 times larger)
long = ["--pe", "5", "--h", "50", "--delta0-guess", "0.727", "--method", "variational"]
a = verified(long, "a 30-loop string, single shooting")
b = verified(long + ["--shooting", "multiple"], "the same, multiple shooting")
if a and b:
    sa, sb = a["shooting"], b["shooting"]
    ea, eb = a["error_estimate"]["l0"], b["error_estimate"]["l0"]
    check(a["axis_crossings"] == b["axis_crossings"] == 30 and sb["segments"] >= 40
          and abs(a["l0"] - b["l0"]) <= 2 * (ea + eb) and eb <= 1.01 * ea,
          f"30 crossings both; {sb['segments']} segments; l0 {a['l0']:.9g} / {b['l0']:.9g}, "
          f"estimates {ea:.1e} / {eb:.1e}; growth {sa['growth']:.2f}")
# and by the quadrature (no ODE, --method auto's choice without drag): the same balloon
# within shooting's estimates, its own at round-off
q = verified(long[:-2], "the same by the quadrature")
if a and q:
    check(q["cost"]["method"] == "quadrature" and q["axis_crossings"] == 30
          and abs(q["l0"] - a["l0"]) <= 2 * a["error_estimate"]["l0"] and q["error_estimate"]["l0"] < 1e-12 * q["l0"],
          f"30 crossings by the quadrature: l0 {q['l0']:.12g} (shooting {a['l0']:.12g} ± {a['error_estimate']['l0']:.1e}), "
          f"estimate {q['error_estimate']['l0']:.1e}, {q['cost']['steps']} evaluations")
# near the straight-string limit
verified(["--delta0", "-20"], "Δ0 = -20, nearly straight and hugely stretched", flag=True)

# the far right end: p_e → ∞ as l0 → π√(γ/3) on the single-loop family
import os, tempfile
out = tempfile.mkdtemp()
r = subprocess.run([balloon, "trace", "--param", "l0", "--from", "8", "--to", "11", "--out", out],
                   capture_output=True, text=True)
rows = open(os.path.join(out, "branch.csv")).read().splitlines()[1:]
last = rows[-1].split(",")
l0_end, pe_end, lmax = float(last[4]), float(last[2]), float(last[9])
asym = math.pi * math.sqrt(33 / 3)
check(r.returncode == 0 and "unbounded tension" in r.stderr and asym * 0.995 < l0_end < asym,
      f"the trace runs up the asymptote: l0 = {l0_end:.5f} < π√(γ/3) = {asym:.5f}, p_e = {pe_end:.1f}")
check(lmax > 3, f"and its stretch there (λ = {lmax:.1f}) is beyond the model's range, visible in branch.csv")
# approaching the asymptote the tension grows like the linear spring's: p/λ → γ/3
pe_l = [(float(x.split(",")[2]), float(x.split(",")[3])) for x in rows[-5:]]
check(all(abs(p / l - 11.0) < 0.5 for p, l in pe_l), "p/λ → γ/3 = 11 there: " + ", ".join(f"{p / l:.3f}" for p, l in pe_l))

print(f"1..{n}")
sys.exit(1 if failed else 0)
