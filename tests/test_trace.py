#!/usr/bin/env python3
"""test_trace.py — `balloon trace` end to end, against answers it did not compute
itself: the fold of the single-loop family against the p_e scan of `solve`,
branch points against their scalar equation, forward against backward, and the
fold counts of the drag curves. Prints TAP."""
import csv, json, math, os, subprocess, sys, tempfile, time

balloon = sys.argv[1]
tmp = tempfile.mkdtemp()
n = 0
failed = 0


def check(ok, desc):
    global n, failed
    n += 1
    if not ok:
        failed += 1
    print(("ok" if ok else "not ok") + f" {n} - {desc}", flush=True)


def run(args, expect=0):
    r = subprocess.run([balloon] + args, capture_output=True, text=True)
    if r.returncode != expect:
        print(f"# {' '.join(args)} -> exit {r.returncode}: {r.stderr.strip()}")
    return r


def trace(name, args, expect=0):
    out = os.path.join(tmp, name)
    r = run(["trace"] + args + ["--out", out], expect)
    special = json.load(open(os.path.join(out, "special.json"))) if r.returncode in (0, 3, 5) else []
    rows = list(csv.DictReader(open(os.path.join(out, "branch.csv")))) if r.returncode in (0, 3, 5) else []
    return r, special, rows


def solve(args):
    r = run(["solve"] + args)
    return json.loads(r.stdout) if r.returncode == 0 else None


def worst_pe_ratio(rows, accuracy):
    """The largest |p_e − p_e(solve)| / pe_error over rows, each re-converged
    by solve (given the accuracy options) with its l0 held."""
    worst = 0.0
    for row in rows:
        with open(os.path.join(tmp, "row.json"), "w") as f:
            json.dump({"pe": float(row["pe"]), "alpha": float(row["alpha"]), "beta": 0.0, "l0": float(row["l0"])}, f)
        d = solve(["--guess", os.path.join(tmp, "row.json"), "--l0", row["l0"]] + accuracy)
        if d:
            worst = max(worst, abs(float(row["pe"]) - d["pe"]) / float(row["pe_error"]))
    return worst


# -- planar virgin single-loop branch: one fold, the minimum of p_e -------------
r, sp, rows = trace("single", ["--param", "l0", "--from", "5.9", "--to", "10.3"])
check(r.returncode == 0 and abs(float(rows[-1]["l0"]) - 10.3) < 1e-9, "single-loop branch reaches l0 = 10.3")
folds = [s for s in sp if s["type"] == "fold"]
# every row's p_e_error bounds its error: rows re-converged at rtol 1e-12 with l0 held
worst = worst_pe_ratio(rows[::8], ["--accuracy", "max"])
check(0.0 < worst <= 1.0, f"each row's pe_error bounds its p_e error (worst ratio {worst:.2f})")
check(len(folds) == 1 and folds[0]["parameter"] == "pe", "exactly one fold on it, in p_e")
pmin = folds[0]["pe"] if folds else float("nan")
# independent: the angle scan of solve finds no 0-crossing balloon just below the
# minimum and two just above it, near the fold's length
def single_loops(pe):
    res = solve(["--pe", repr(pe), "--all", "--l0-max", "10.4"]) or []
    return [b for b in res if b["axis_crossings"] == 0]
check(len(single_loops(pmin * (1 - 1e-4))) == 0, "no single-loop balloon just below the fold's p_e")
above = single_loops(pmin * (1 + 1e-4))
check(len(above) == 2 and all(abs(b["l0"] - folds[0]["l0"]) < 0.1 for b in above),
      "two single-loop balloons just above it, either side of the fold")
# self-convergence: the fold at rtol 1e-10 agrees within the error estimate of 1e-8
r2, sp2, _ = trace("single-tight", ["--param", "l0", "--from", "5.9", "--to", "10.3", "--rtol", "1e-10"])
f2 = [s for s in sp2 if s["type"] == "fold"]
check(len(f2) == 1 and abs(f2[0]["pe"] - pmin) <= folds[0]["error"] + f2[0]["error"],
      f"fold p_e at rtol 1e-8 and 1e-10 agree within their error estimates ({pmin!r})")

# -- the two-loop family: its minimum and the turn back near its left end ---------
two = solve(["--pe", "7", "--delta0-guess", "0.238"])
with open(os.path.join(tmp, "two.json"), "w") as f:
    json.dump(two, f)
r, sp, rows = trace("two", ["--param", "delta0", "--from", "0.238", "--to", "-0.2",
                            "--guess", os.path.join(tmp, "two.json")])
kinds = [(s["parameter"], s["axis_crossings"]) for s in sp]
check(kinds[:2] == [("pe", 1), ("delta0", 1)], f"two-loop family: fold in p_e, then Δ0 turns back ({kinds})")
check(all(int(x["axis_crossings"]) == 1 for x in rows), "the two-loop family keeps one axis crossing")

# -- the quadrature (--method auto's choice without drag) against shooting: the folds of the
# single-loop branch and of the two-loop family at rtol 1e-12, to 1e-11 relative in the
# quantity that folds (the other is ill-conditioned there: a fold in Δ0 at p_e = 62 moves
# p_e by 1e-8 between shooting's rtol 1e-12 and 1e-13); located by the same Newton (second
# derivatives from the variational equations), on a residual exact to round-off
for name, args in [("single", ["--param", "l0", "--from", "5.9", "--to", "10.3"]),
                   ("two", ["--param", "delta0", "--from", "0.238", "--to", "-0.2", "--guess", os.path.join(tmp, "two.json")])]:
    got = {}
    for method in ("quadrature", "variational"):
        r, sp, rows = trace(f"{name}-{method}", args + ["--rtol", "1e-12", "--method", method])
        got[method] = ([s for s in sp if s["type"] == "fold"], json.load(open(os.path.join(tmp, f"{name}-{method}", "run.json"))))
    (fq, rq), (fv, rv) = got["quadrature"], got["variational"]
    worst = max((abs(a[k] - b[k]) / max(1.0, abs(b[k])) for a, b in zip(fq, fv) for k in ("value", "l0")), default=1.0)
    check(len(fq) == len(fv) >= 1 and worst < 1e-11 and rq["method"] == "quadrature" and rv["method"] == "shooting",
          f"{name}: the {len(fq)} fold(s) by quadrature and by shooting at rtol 1e-12 agree to {worst:.1e} "
          f"(the quadrature's shots {rq['shots']}, {rq['seconds']:.3f} s; shooting's {rv['shots']}, {rv['seconds']:.3f} s)")

# -- the drag curve, forward and backward ---------------------------------------
drag = ["--dn", "1", "--Lambda", "2", "--b", "0.527"]
r, fw, rows = trace("fw", ["--param", "delta0", "--from", "-0.8", "--to", "0.45"] + drag)
check(r.returncode == 0 and abs(float(rows[-1]["delta0"]) - 0.45) < 1e-9, "drag curve traced from Δ0 = -0.8 to 0.45")
check(len(fw) == 11 and all(s["type"] == "fold" for s in fw), f"11 folds on it (found {len(fw)})")
# consecutive points are one step apart: the chord in (p_e, α, β, l0) is at
# most the step cap (--h-max, 1) plus the corrector's miss
jumps = max(math.sqrt(sum((float(a[k]) - float(b[k])) ** 2 for k in ("pe", "alpha", "beta", "l0")))
            for a, b in zip(rows, rows[1:]))
check(jumps < 1.1, f"no jump between consecutive points (largest chord {jumps:.3f} ≤ the step cap 1)")
last = rows[-1]
guess = {"pe": float(last["pe"]), "alpha": float(last["alpha"]), "beta": float(last["beta"]), "l0": float(last["l0"])}
with open(os.path.join(tmp, "end.json"), "w") as f:
    json.dump(guess, f)
r, bw, _ = trace("bw", ["--param", "delta0", "--from", "0.45", "--to", "-0.8", "--guess",
                        os.path.join(tmp, "end.json")] + drag)
bw = list(reversed(bw))
same = len(bw) == len(fw) and all(a["parameter"] == b["parameter"] and abs(a["pe"] - b["pe"]) < 1e-6
                                  and abs(a["delta0"] - b["delta0"]) < 1e-6 for a, b in zip(fw, bw))
check(same, "traced backward: the same folds, in reverse order, to 1e-6")
winding = max(abs(float(x["beta"])) for x in rows)
check(winding > 2 * math.pi, f"the azimuth of T(0) winds through more than a turn ({winding:.2f} rad)")

# -- gamma = 50: thirteen folds, an S-pair less than 1e-3 apart in Δ0 ----------------
r, g50, _ = trace("g50", ["--param", "delta0", "--from", "-0.8", "--to", "0.45", "--gamma", "50"] + drag)
d0 = sorted(s["delta0"] for s in g50 if s["parameter"] == "delta0")
gap = min(b - a for a, b in zip(d0, d0[1:])) if len(d0) > 1 else 1
check(len(g50) == 13, f"gamma = 50: 13 folds (found {len(g50)})")
# the S-pair is not stepped over at any step cap (the tracer's Hermite check)
for cap in ("2", "4", "8"):
    r, g50c, _ = trace("g50-" + cap, ["--param", "delta0", "--from", "-0.8", "--to", "0.45", "--gamma", "50",
                                       "--h-max", cap] + drag)
    check(len(g50c) == 13 and all(abs(a["delta0"] - b["delta0"]) < 1e-6 for a, b in zip(g50, g50c)),
          f"gamma = 50 with --h-max {cap}: the same 13 folds (found {len(g50c)})")
check(gap < 1e-3, f"including a pair of Δ0 folds {gap:.2e} apart")

# -- both eyelets on the axis: pitchforks off the straight string ----------------------
r, sp, rows = trace("axis", ["--eyelet-radius", "0", "--param", "l0", "--from", "3", "--to", "9.9",
                             "--rtol", "1e-10", "--switch"])
bps = [s for s in sp if s["type"] == "branch_point" and s["branch"] == 0]
check(bps and all(s["parameter"] == "l0" for s in sp if s["type"] == "branch_point"),
      "branch points name the traced parameter (was \"\")")
def bp_l0(k, g=33.0, h=10.0):
    f = lambda l0: g / 3 * (h / l0 - (l0 / h) ** 2) / (h / l0) - (l0 / (k * math.pi)) ** 2
    a, b = 1.0, h * (1 - 1e-12)
    for _ in range(200):
        m = 0.5 * (a + b)
        a, b = (a, m) if f(a) * f(m) <= 0 else (m, b)
    return 0.5 * (a + b)
# they accumulate at l0 = h (k = 4, 5 lie at 9.81, 9.88): at least the first
# three are found, and every one found is the k-th in order
exact = [bp_l0(k) for k in range(1, len(bps) + 1)]
check(len(bps) >= 3 and all(abs(s["l0"] - e) < 1e-7 * e for s, e in zip(bps, exact)),
      f"{len(bps)} branch points where p(λ)/λ = (l0/kπ)², k = 1, 2, …, to 1e-7: "
      + ", ".join(f"{s['l0']:.10f}/{e:.10f}" for s, e in zip(bps, exact)))
switched = {int(x["branch"]) for x in rows if abs(float(x["alpha"])) > 0.05}
check(len(switched) >= 2, f"switched onto the bent branches on both sides ({sorted(switched)})")

# -- continuation in the eyelet radius at p_e = 15: a fold in the radius, located by
# Newton (the radius only moves the target, so its second derivatives vanish), and
# no spurious fold in the held p_e
r, er, _ = trace("radius", ["--param", "eyelet-radius", "--from", "1", "--to", "6", "--pe", "15"])
r, er11, _ = trace("radius11", ["--param", "eyelet-radius", "--from", "1", "--to", "6", "--pe", "15",
                                "--rtol", "1e-11"])
check(len(er) == 1 and er[0]["parameter"] == "eyelet-radius" and len(er11) == 1
      and abs(er[0]["value"] - er11[0]["value"]) <= er[0]["error"] and er[0]["evaluations"] <= 6,
      "eyelet radius: one fold, at " + (f"{er[0]['value']:.10f} (rtol 1e-11: {er11[0]['value']:.10f}, "
                                        f"error {er[0]['error']:.1e})" if er and er11 else "none"))

# down to radius 0, the edge of its domain: the balloon becomes the straight string,
# λ = h/l0 = 1.6 and p_e = (γ/3)(λ − λ⁻²) = 13.303125 exactly
r, _, rows0 = trace("radius0", ["--param", "eyelet-radius", "--from", "1", "--to", "0", "--delta0", "-0.6"])
end = rows0[-1] if rows0 else {}
check(r.returncode == 0 and end and float(end["eyelet-radius"]) == 0.0
      and abs(float(end["pe"]) - 13.303125) < 1e-7 and abs(float(end["lambda_e"]) - 1.6) < 1e-9,
      "eyelet radius down to 0 ends on the straight string: p_e = " + (end.get("pe", "?") if end else "?"))

# -- continuation in a fixed Λ: its second derivatives are in the second-order shot,
# so folds are located by Newton; below the string's least stretch the string is
# virgin throughout and p_e no longer depends on Λ — no spurious fold there, and
# p_e is the virgin balloon's
r, lf, _ = trace("Lambda", ["--param", "Lambda", "--from", "2", "--to", "4", "--delta0", "-0.3", "--dn", "1",
                            "--b", "0.527", "--Lambda", "2"])
r, lf11, _ = trace("Lambda11", ["--param", "Lambda", "--from", "2", "--to", "4", "--delta0", "-0.3", "--dn", "1",
                                "--b", "0.527", "--Lambda", "2", "--rtol", "1e-11"])
check(len(lf) == 2 and len(lf11) == 2 and all(a["parameter"] == "pe" and a["evaluations"] <= 6
                                             and abs(a["value"] - b["value"]) <= a["error"] for a, b in zip(lf, lf11)),
      "Λ from 2 to 4: two folds in p_e by Newton, within their errors of rtol 1e-11: "
      + ", ".join(f"{a['value']:.9f}" for a in lf))
r, lv, rowsv = trace("Lambda-virgin", ["--param", "Lambda", "--from", "1.8", "--to", "1.05", "--delta0", "-0.6",
                                       "--b", "0.75", "--Lambda", "1.8"])
check(r.returncode == 0 and lv == [] and rowsv and abs(float(rowsv[-1]["pe"]) - 13.9042408) < 2e-6,
      f"Λ below the least stretch: no spurious fold, p_e = {rowsv[-1]['pe'] if rowsv else '?'} (virgin 13.9042408)")

# -- continuation in γ: the law depends on p/γ, so its γ-derivatives come from its
# p-derivatives and folds in γ are located by Newton as well
gq = ["--param", "gamma", "--from", "33", "--to", "15", "--delta0", "0.1", "--dn", "1", "--Lambda", "2", "--b", "0.527"]
r, gf, _ = trace("gamma", gq)
r, gf11, _ = trace("gamma11", gq + ["--rtol", "1e-11"])
gfolds = [(a, b) for a, b in zip(gf, gf11) if a["parameter"] == "gamma"]
check(len(gf) == len(gf11) == 3 and len(gfolds) == 2
      and all(a["evaluations"] <= 6 and abs(a["value"] - b["value"]) <= a["error"] for a, b in zip(gf, gf11)),
      "γ from 33: two folds in γ and one in p_e, by Newton, within their errors of rtol 1e-11: "
      + ", ".join(f"{a['parameter']} {a['value']:.8f}" for a in gf))

# -- continuation in d_n: the drag is linear in it; a fold in d_n by Newton (the
# branch then turns back to d_n = 0, the edge of its domain, and ends there)
dq = ["--param", "dn", "--from", "1", "--to", "10", "--delta0", "0.1", "--dn", "1", "--Lambda", "2", "--b", "0.527"]
r, df, drows = trace("dn", dq)
check(r.returncode == 0 and "edge of dn's domain" in r.stderr and drows and float(drows[-1]["dn"]) == 0.0,
      "d_n: the branch that turns back ends on the edge of the domain, d_n = 0, and says so")
r, df11, _ = trace("dn11", dq + ["--rtol", "1e-11"])
check(len(df) == len(df11) == 1 and df[0]["parameter"] == "dn" and df[0]["evaluations"] <= 6
      and abs(df[0]["value"] - df11[0]["value"]) <= df[0]["error"],
      "d_n from 1: a fold in d_n by Newton, within its error of rtol 1e-11: "
      + (f"{df[0]['value']:.9f} / {df11[0]['value']:.9f}" if df and df11 else "none"))

# -- continuation in b: the softened law's b-derivatives (from the pair that defines
# it) give a fold in b by Newton (the branch then runs back to b = 0 and ends there)
bq = ["--param", "b", "--from", "0.527", "--to", "2", "--delta0", "0.1", "--dn", "1", "--Lambda", "2", "--b", "0.527"]
r, bf, _ = trace("b", bq)
r, bf11, _ = trace("b11", bq + ["--rtol", "1e-11"])
check(len(bf) == len(bf11) == 1 and bf[0]["parameter"] == "b" and bf[0]["evaluations"] <= 6
      and abs(bf[0]["value"] - bf11[0]["value"]) <= bf[0]["error"],
      "b from 0.527: a fold in b by Newton, within its error of rtol 1e-11: "
      + (f"{bf[0]['value']:.9f} / {bf11[0]['value']:.9f}" if bf and bf11 else "none"))

# -- fold continuation: the minimum p_e as gamma goes 33 -> 50 ------------------------
r = run(["folds", "--fold", "pe", "--param", "gamma", "--from", "33", "--to", "50", "--out", os.path.join(tmp, "fg")])
fc = list(csv.DictReader(open(os.path.join(tmp, "fg", "folds.csv")))) if r.returncode == 0 else []
check(len(fc) > 5 and float(fc[0]["gamma"]) == 33 and float(fc[-1]["gamma"]) == 50, "fold continued from gamma 33 to 50")
check(fc and abs(float(fc[0]["pe"]) - pmin) < 1e-7 * pmin, "it starts at the traced fold")
r, s50, _ = trace("g50-planar", ["--gamma", "50", "--param", "delta0", "--from", "-0.7", "--to", "0"])
f50 = [s for s in s50 if s["parameter"] == "pe"]
check(fc and f50 and abs(float(fc[-1]["pe"]) - f50[0]["pe"]) < 1e-7 * f50[0]["pe"],
      "its end agrees with a trace at gamma = 50")
check(all(float(a["pe"]) < float(b["pe"]) for a, b in zip(fc, fc[1:])), "the minimum tension rises with gamma")
# a cusp: the S-pair of Δ0 folds at gamma = 50 merges as gamma falls, and the tool says so
r = run(["folds", "--fold", "delta0", "--param", "gamma", "--from", "50", "--to", "33", "--dn", "1", "--Lambda", "2",
         "--b", "0.527", "--start-delta0", "-0.4", "--out", os.path.join(tmp, "fd")], 3)
check(r.returncode == 3 and "turn back" in r.stderr, "a fold curve that turns back in gamma is reported, exit 3")

# -- every balloon of one length: traced families, checked by the angle scan ----------
allb = solve(["--delta0", "0.3", "--all"]) or []
check(len(allb) == 7, f"solve --delta0 0.3 --all: 7 balloons (found {len(allb)})")
ok_all = True
for b in allb:
    hits = [x for x in (solve(["--pe", repr(b["pe"]), "--all"]) or []) if abs(x["l0"] - b["l0"]) < 1e-6]
    ok_all = ok_all and len(hits) >= 1
check(ok_all, "each of them is found again by the angle scan at its own p_e")
one = solve(["--delta0", "-0.2", "--all"]) or []
ref = solve(["--delta0", "-0.2"])
check(len(one) == 1 and ref and abs(one[0]["pe"] - ref["pe"]) < 1e-7 * ref["pe"],
      "at Δ0 = -0.2 only the single-loop balloon, the one the straight-string start finds")
# with drag the families join into one curve winding on to longer strings: followed to --l0-max
# (4h), a few seconds (43 s when it was followed to lambda_e = 4, past l0 = 80, for the same balloon)
t0 = time.time()
drag = solve(["--l0", "8.95", "--all", "--dn", "1", "--Lambda", "2"]) or []
took = time.time() - t0
check(len(drag) == 1 and abs(drag[0]["l0"] - 8.95) < 1e-9 and drag[0]["axis_crossings"] == 1 and took < 20,
      f"solve --l0 8.95 --all with drag: its one balloon (p_e {drag[0]['pe'] if drag else 'none'}) in {took:.1f} s")
short = solve(["--l0", "8.95", "--all", "--dn", "1", "--Lambda", "2", "--l0-max", "12"]) or []
check([round(b["pe"], 9) for b in short] == [round(b["pe"], 9) for b in drag],
      "--l0-max bounds the families of --all too (the same balloon with 12)")

# -- pictures ---------------------------------------------------------------------
pic = os.path.join(tmp, "fig")
r = run(["plot", "--out", pic, "--ylim", "0:14", os.path.join(tmp, "fw"), os.path.join(tmp, "g50")])
if r.returncode == 2 and "without PLplot" in r.stderr:
    check(True, "# SKIP balloon built without PLplot")
else:
    png = open(pic + ".png", "rb").read(8) if os.path.exists(pic + ".png") else b""
    check(r.returncode == 0 and png.startswith(b"\x89PNG"), "plot writes a PNG")
    check(os.path.exists(pic + ".svg") and "<svg" in open(pic + ".svg").read(4096), "and an SVG")
    check(not [f for f in os.listdir(tmp) if ".tmp." in f], "and leaves no temporary file")
    r = run(["plot", "--out", pic, "--ylim", "14:0", os.path.join(tmp, "fw")], 2)
    check(r.returncode == 2 and "--ylim" in r.stderr, "plot --ylim 14:0: exit 2, names the option")
    r = run(["plot", "--out", pic, os.path.join(tmp, "missing")], 2)
    check(r.returncode == 2 and "missing" in r.stderr, "plot of a missing folder: exit 2, names it")

# -- the path at a loose tolerance, the rows and folds corrected at --rtol -------
base = ["--param", "l0", "--from", "5.9", "--to", "9.5", "--rtol", "1e-12"]
r, spr, rowsr = trace("refined", base + ["--path-rtol", "1e-8", "--threads", "2"])
meta = json.load(open(os.path.join(tmp, "refined", "run.json")))
check(r.returncode == 0 and meta["path_rtol"] == 1e-8 and meta["refine"]["rows"] == len(rowsr)
      and meta["refine"]["evaluations"] <= 3 * len(rowsr),
      f"--path-rtol 1e-8: {len(rowsr)} rows refined in {meta.get('refine', {}).get('evaluations')} evaluations")
check(rowsr and float(rowsr[0]["l0"]) == 5.9 and float(rowsr[-1]["l0"]) == 9.5, "its ends stay at --from and --to")
worst = worst_pe_ratio(rowsr[::6], ["--rtol", "1e-14"])
check(0.0 < worst <= 1.0, f"refined rows: pe_error bounds each p_e error (worst ratio {worst:.2f})")
r, spu, rowsu = trace("unrefined", base + ["--path-rtol", "1e-12"])
fr = [s for s in spr if s["type"] == "fold"]
fu = [s for s in spu if s["type"] == "fold"]
check(len(fr) == len(fu) == 1 and abs(fr[0]["pe"] - fu[0]["pe"]) <= fr[0]["error"] + fu[0]["error"],
      "its fold is the one traced at --rtol throughout, within their errors")
r, spr1, rowsr1 = trace("refined1", base + ["--path-rtol", "1e-8", "--threads", "1"])
check(len(rowsr1) == len(rowsr) and all(abs(float(a["pe"]) - float(b["pe"])) <= 1e-12 * float(a["pe"])
                                        for a, b in zip(rowsr, rowsr1)),
      "one thread or two: the same rows")

# rows refined far out on the softened branch's run to unbounded tension
# (λ_e 20–30, the deformed string ~30 times l0): their shots tighten with
# λ_e l0, and each row stays inside its pe_error
r, sps, rowss = trace("softened-refined", ["--param", "delta0", "--from", "-0.8", "--to", "0.2", "--b", "0.527",
                                           "--rtol", "1e-11", "--path-rtol", "1e-6", "--threads", "2"])
far = [row for row in rowss if float(row["lambda_e"]) > 20.0]
worst = worst_pe_ratio(far[::4] + far[-1:], ["--b", "0.527", "--rtol", "1e-14"])
check(r.returncode == 0 and len(far) >= 10 and 0.0 < worst <= 1.0,
      f"refined rows at λ_e 20–30 inside their pe_error (worst ratio {worst:.2f}, {len(far)} rows)")

# a path too loose to follow the curve: the drag curve's γ-continuation past
# γ = 160 is flat, a path at 1e-6 wanders there past the fold at γ = 163.27, and
# its rows cannot be corrected; the curve is then traced again at --rtol
# throughout, with a note, and has the folds of a trace at --rtol
r, spl, rowsl = trace("loose", gq + ["--rtol", "1e-11", "--path-rtol", "1e-6", "--threads", "1"])
meta = json.load(open(os.path.join(tmp, "loose", "run.json"))) if r.returncode == 0 else {}
check(r.returncode == 0 and "traced again" in r.stderr and meta.get("path_rtol_given_up") == 1e-6
      and meta.get("path_rtol") == 1e-11 and len(spl) == len(gf11) == 3
      and all(abs(a["value"] - b["value"]) <= a["error"] + b["error"] for a, b in zip(spl, gf11)),
      "a path too loose for the curve: traced again at --rtol, the same three folds, and said so")

# the fold at rtol 1e-13 from a path at 1e-6, against an independent reference:
# p_e at the minimum, 11.724888468818982, from five solves of the same equations
# by classical RK4 in long double (Richardson-extrapolated, 8e4 steps) with
# Newton, l0 = 7.2321578787 ± 0.01, ± 0.02, and the quartic through them.  Its
# re-location from the path's fold takes a few evaluations, not the 20 a Newton
# iteration chasing the residual's noise floor took.
r, spt, rowst = trace("tight", ["--param", "l0", "--from", "5.9", "--to", "10.3", "--rtol", "1e-13",
                                "--path-rtol", "1e-6"])
ft = [s for s in spt if s["type"] == "fold"]
check(r.returncode == 0 and len(ft) == 1 and abs(ft[0]["pe"] - 11.724888468818982) <= 2e-12 * 11.72
      and abs(ft[0]["pe"] - 11.724888468818982) <= ft[0]["error"] and ft[0]["evaluations"] <= 8,
      "fold at rtol 1e-13 within 2e-12 (relative) of the long-double reference, in "
      f"{ft[0]['evaluations'] if ft else '?'} evaluations (off by {(ft[0]['pe'] - 11.724888468818982) / 11.72 if ft else 0:.1e})")

# -- bad input ------------------------------------------------------------------
for args, pattern in [(["--from", "0", "--to", "1"], "--param"),
                      (["--param", "nonsense", "--from", "0", "--to", "1"], "--param"),
                      (["--param", "delta0", "--from", "-0.5", "--to", "-0.5"], "differ"),
                      (["--param", "delta0", "--from", "-0.5", "--to", "1.5"], "< 1"),
                      (["--param", "gamma", "--from", "33", "--to", "40"], "fixed"),
                      (["--param", "Lambda", "--from", "2", "--to", "3", "--delta0", "-0.5"], "numeric"),
                      (["--param", "delta0", "--from", "-0.5", "--to", "0", "--max-points", "x"], "--max-points"),
                      (["--param", "gamma", "--from", "33", "--to", "-5", "--delta0", "-0.4"], "--to -5"),
                      (["--param", "l0", "--from", "6", "--to", "7", "--path-rtol", "1e-10"], "--path-rtol"),
                      (["--param", "l0", "--from", "6", "--to", "7", "--threads", "0"], "--threads")]:
    r = run(["trace"] + args + ["--out", os.path.join(tmp, "bad")], 2)
    check(r.returncode == 2 and pattern in r.stderr and not r.stdout, f"trace {' '.join(args)}: exit 2, '{pattern}'")

print(f"1..{n}")
sys.exit(1 if failed else 0)
