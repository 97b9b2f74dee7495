#!/usr/bin/env bash
# test_robust.sh — outputs stay where they belong, every failure says why:
# names that would leave the output folder, silent truncation, two scenes
# or two batches on one folder, stale pictures and temporaries after a
# kill, children outliving their batch, special files, unwritable outputs,
# partial traces, impossible requests, ignored options, and the rough
# edges of help, plot and folds.  Each check failed before it was mended
# (issue 11).  TAP.
set -u
balloon=$1
scenes=$2
source "$(dirname "$0")/tap.sh"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
fast=$'[scene]\nkind = shapes\nx = x\ny = z\n[accuracy]\nrtol = 1e-5\n[curve a]\ndelta0 = -0.5\nshape-points = 21\n'

# -- 1. names that are not plain names ------------------------------------------
mkdir -p "$tmp/A" "$tmp/S"
printf '%s' "$fast" >"$tmp/S/...ini"
"$balloon" batch --out "$tmp/A/out" "$tmp/S/...ini" >/dev/null 2>"$tmp/err"
rc=$?
check "a scene file '...ini' (scene '..') is refused, exit 2, naming the file" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'S/...ini: the scene.s name .... .*plain name' '$tmp/err'"
check "and nothing is written outside the output" bash -c "[[ -z \$(ls -A '$tmp/A') ]]"
printf '[scene]\nkind = shapes\n[curve ..]\ndelta0 = -0.5\n' >"$tmp/S/dots.ini"
"$balloon" batch --out "$tmp/A/out" "$tmp/S/dots.ini" >/dev/null 2>"$tmp/err"
check "a curve named '..' is refused at its line" grep -q 'dots.ini:3: curve name' "$tmp/err"

# -- 2. nothing cut short: long curve names, many scenes --------------------------
long=$(printf 'c%.0s' {1..60})
printf '[scene]\nkind = shapes\n[accuracy]\nrtol = 1e-5\n[curve %sA]\ndelta0 = -0.5\nshape-points = 11\n[curve %sB]\ndelta0 = -0.4\nshape-points = 11\n' \
  "$long" "$long" >"$tmp/S/long.ini"
"$balloon" batch --out "$tmp/L" "$tmp/S/long.ini" >/dev/null 2>"$tmp/err"
check "two curves whose 61-character names share 60 stay two" \
  bash -c "[[ \$(ls '$tmp/L/long/curves' | grep -vc log) -eq 2 ]] && [[ \$(python3 -c \"import json; print(len(json.load(open('$tmp/L/long/run.json'))['curves']))\") -eq 2 ]]"
mkdir -p "$tmp/many"
for k in $(seq 1 66); do printf '%s' "$fast" >"$tmp/many/s$k.ini"; done
"$balloon" batch --jobs 2 --out "$tmp/M" "$tmp"/many/*.ini >/dev/null 2>"$tmp/err"
check "66 scene files: all 66 run (at most 64 were kept)" test "$(ls "$tmp"/M/*/run.json | wc -l)" -eq 66

# -- 3. two scenes of one name --------------------------------------------------
mkdir -p "$tmp/s1" "$tmp/s2"
printf '%s' "$fast" >"$tmp/s1/x.ini"
printf '%s' "$fast" >"$tmp/s2/x.ini"
"$balloon" batch --out "$tmp/D" "$tmp/s1/x.ini" "$tmp/s2/x.ini" >/dev/null 2>"$tmp/err"
rc=$?
check "s1/x.ini and s2/x.ini are refused (they would share OUT/x), exit 2" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 's1/x.ini and .*s2/x.ini are both scene' '$tmp/err'"

# -- 4. the picture is redrawn when any input changed ------------------------------
"$balloon" batch --rtol 1e-5 --out "$tmp/F" "$scenes/drag-b0.75.ini" 2>/dev/null
cp "$tmp/F/drag-b0.75/figure.svg" "$tmp/old.svg"
cp "$tmp/F/drag-b0.75/.figure-hash" "$tmp/old.hash"
"$balloon" batch --rtol 1e-6 --out "$tmp/F" "$scenes/drag-b0.75.ini" 2>/dev/null
# as if killed while drawing at 1e-6: the curves are new, the picture and its hash the old ones
cp "$tmp/old.svg" "$tmp/F/drag-b0.75/figure.svg"
cp "$tmp/old.hash" "$tmp/F/drag-b0.75/.figure-hash"
"$balloon" batch --rtol 1e-6 --out "$tmp/F" "$scenes/drag-b0.75.ini" 2>/dev/null
check "curves current, picture stale: the picture is redrawn" \
  bash -c "[[ \$(python3 -c \"import json; print(all(c['skipped'] for c in json.load(open('$tmp/F/drag-b0.75/run.json'))['curves']))\") == True ]] && ! cmp -s '$tmp/old.svg' '$tmp/F/drag-b0.75/figure.svg'"

# -- 5. temporaries of killed runs are removed by the next run -----------------------
touch "$tmp/F/drag-b0.75/curves/gamma33/branch.csv.tmp.999999" "$tmp/F/drag-b0.75/figure.tmp.999998.png" \
  "$tmp/F/drag-b0.75/curves/gamma33/solution.json.tmp.999997"
"$balloon" batch --rtol 1e-6 --out "$tmp/F" "$scenes/drag-b0.75.ini" 2>/dev/null
check "a batch removes its output's stale temporaries" bash -c "! find '$tmp/F' -name '*.tmp.*' | grep -q ."
mkdir -p "$tmp/T"
touch "$tmp/T/branch.csv.tmp.999996"
"$balloon" trace --param delta0 --from -0.7 --to -0.6 --out "$tmp/T" >/dev/null 2>&1
check "trace removes a dead run's temporary in its --out" test ! -e "$tmp/T/branch.csv.tmp.999996"

# -- 6. children die with their batch -------------------------------------------------
"$balloon" batch --jobs 2 --out "$tmp/K" "$scenes/drag-gamma33.ini" >/dev/null 2>&1 &
bpid=$!
for _ in $(seq 50); do pgrep -f -- "--out $tmp/K/" >/dev/null && break; sleep 0.1; done
kill -9 "$bpid"
wait "$bpid" 2>/dev/null
sleep 0.5
# ([-] keeps the pattern from matching the shell that runs pgrep)
check "kill -9 of the batch alone leaves none of its curves running" bash -c "! pgrep -f -- '[-]-out $tmp/K/' >/dev/null"

# -- 7. special files are not replaced -------------------------------------------------
mkfifo "$tmp/fifo"
"$balloon" solve --delta0 -0.5 --shape "$tmp/fifo" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "solve --shape FIFO: exit 4, one line, the FIFO left a FIFO" \
  bash -c "[[ $rc -eq 4 && -p '$tmp/fifo' && ! -s '$tmp/out' ]] && grep -q 'not a regular file' '$tmp/err' && [[ \$(wc -l <'$tmp/err') -eq 1 ]]"
echo old >"$tmp/target.csv"
ln -s "$tmp/target.csv" "$tmp/link.csv"
"$balloon" solve --delta0 -0.5 --shape "$tmp/link.csv" >/dev/null 2>&1
check "solve --shape LINK writes through the link, which stays a link" \
  bash -c "[[ -L '$tmp/link.csv' ]] && head -1 '$tmp/target.csv' | grep -q '^s,x,y,z'"

# -- 8. one batch at a time on a folder --------------------------------------------------
"$balloon" batch --jobs 1 --out "$tmp/B" "$scenes/drag-gamma33.ini" >/dev/null 2>&1 &
bpid=$!
for _ in $(seq 50); do [[ -e $tmp/B/.lock ]] && break; sleep 0.1; done
sleep 0.2
"$balloon" batch --out "$tmp/B" "$scenes/drag-gamma33.ini" >/dev/null 2>"$tmp/err"
rc=$?
kill "$bpid" 2>/dev/null
wait "$bpid" 2>/dev/null
check "a second batch on a folder in use: exit 4, 'in use'" bash -c "[[ $rc -eq 4 ]] && grep -q 'in use by another run' '$tmp/err'"

# -- 9. unwritable outputs: said at once, exit 4 --------------------------------------------
echo x >"$tmp/afile"
io() {   # description, command...
  local d=$1; shift
  local t0=$SECONDS
  "$balloon" "$@" >/dev/null 2>"$tmp/err"
  local rc=$?
  if [[ $rc -eq 4 && $(wc -l <"$tmp/err") -eq 1 ]] && grep -q "afile" "$tmp/err" && ((SECONDS - t0 < 3)); then
    ok "$d"
  else
    not_ok "$d: exit $rc, $(cat "$tmp/err")"
  fi
}
io "trace --out FILE: exit 4 before tracing" trace --param delta0 --from -0.8 --to 0.45 --dn 1 --Lambda 2 --out "$tmp/afile"
io "trace --out FILE/sub: exit 4" trace --param delta0 --from -0.8 --to 0.45 --out "$tmp/afile/sub"
io "folds --out FILE: exit 4" folds --fold pe --param gamma --from 33 --to 50 --out "$tmp/afile"
io "batch --out FILE: exit 4" batch --out "$tmp/afile" "$scenes/drag-gamma33.ini"
io "solve --shape FILE/x.csv: exit 4 before solving" solve --pe 7 --all --shape "$tmp/afile/x.csv"
if [[ -x $(dirname "$balloon")/balloon-plot ]]; then
  io "plot --out FILE/fig: exit 4, one line (was PLplot's eleven and an abort)" plot --out "$tmp/afile/fig" "$tmp/T"
fi
mkdir -p "$tmp/C/drag-b0.75/curves"
echo x >"$tmp/C/drag-b0.75/curves/gamma33"
"$balloon" batch --out "$tmp/C" "$scenes/drag-b0.75.ini" >/dev/null 2>"$tmp/err"
rc=$?
check "a file where a curve's folder should be: exit 4 naming it" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'cannot create .*curves/gamma33.*Not a directory' '$tmp/err'"

# -- 11. outside the model: said on stderr; error estimates never exactly 0 -----------------
"$balloon" solve --pe 1e6 >"$tmp/out" 2>"$tmp/err"
check "solve --pe 1e6: exit 0 with a warning line naming the range" \
  bash -c "[[ \$? -eq 0 ]] && grep -q 'warning: .*outside the model' '$tmp/err'"
for args in "--delta0 -1e6" "--h 1e-9 --delta0 0.02"; do
  "$balloon" solve $args >"$tmp/out" 2>/dev/null
  check "solve $args: the p_e estimate is Newton's step at rtol/100, above round-off (was exactly 0)" python3 -c "
import json, sys; d = json.load(open('$tmp/out')); e = d['error_estimate']
assert e['pe'] > 1.01 * sys.float_info.epsilon * d['pe'] and all(e[k] > 0 for k in ('l0', 'delta0', 'alpha')) \
    and e['beta'] == 0, e"
done
# and the estimate is the error: against the same balloons at rtol 1e-13, when shooting
# (the drag-free ones by --method variational: by the quadrature, --method auto's,
# they are at round-off at any rtol, below)
for args in "--delta0 -0.5 --method variational" "--pe 7 --delta0-guess 0.24 --method variational" \
            "--delta0 -0.5 --dn 1 --Lambda 2 --b 0.527" "--pe 15 --delta0-guess -0.2 --method variational"; do
  "$balloon" solve $args >"$tmp/a.json" 2>/dev/null
  "$balloon" solve $args --rtol 1e-13 >"$tmp/b.json" 2>/dev/null
  check "solve $args: error_estimate within a factor 2 of the error against rtol 1e-13" python3 -c "
import json; a = json.load(open('$tmp/a.json')); b = json.load(open('$tmp/b.json'))
free = ('l0', 'alpha') if '--pe' in '$args' else ('pe', 'alpha')
r = [abs(a[k] - b[k]) / a['error_estimate'][k] for k in free]
assert all(0.5 < x < 2 for x in r), (free, r)"
done
for args in "--delta0 -0.5" "--pe 7 --delta0-guess 0.24" "--pe 15 --delta0-guess -0.2"; do
  "$balloon" solve $args >"$tmp/a.json" 2>/dev/null
  "$balloon" solve $args --rtol 1e-13 >"$tmp/b.json" 2>/dev/null
  check "solve $args (drag-free: the quadrature): the error against rtol 1e-13 within twice error_estimate, which is within twice the error unless both are at round-off" python3 -c "
import json; a = json.load(open('$tmp/a.json')); b = json.load(open('$tmp/b.json'))
free = ('l0', 'alpha') if '--pe' in '$args' else ('pe', 'alpha')
assert a['cost']['method'] == 'quadrature', a['cost']
pairs = [(abs(a[k] - b[k]), a['error_estimate'][k], max(1, abs(a[k]))) for k in free]
assert all(err <= 2 * est and (est <= 2 * err or est < 1e-13 * size) for err, est, size in pairs), pairs"
done

# -- 12. a trace cut short by --max-points says so ---------------------------------------
"$balloon" trace --param delta0 --from -0.8 --to 0.45 --max-points 10 --out "$tmp/P" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "trace stopped by --max-points: exit 5, run.json complete false, end max-points" \
  bash -c "[[ $rc -eq 5 ]] && [[ \$(python3 -c \"import json; d=json.load(open('$tmp/P/run.json')); print(d['complete'], d['end'])\") == 'False max-points' ]] && grep -q incomplete '$tmp/err'"
"$balloon" trace --param delta0 --from -0.7 --to 0.03 --out "$tmp/P2" >"$tmp/out" 2>&1
check "a whole trace: complete true, end target, and a summary on stdout" \
  bash -c "[[ \$(python3 -c \"import json; d=json.load(open('$tmp/P2/run.json')); print(d['complete'], d['end'])\") == 'True target' ]] && grep -q '^trace: [0-9]* points' '$tmp/out' && grep -q 'fold *in pe' '$tmp/out'"

# -- 13. hopeless requests fail within a second ----------------------------------------------
for args in "--pe 1e-12" "--h 1000000 --pe 15"; do
  t0=$(date +%s.%N)
  "$balloon" solve $args >"$tmp/out" 2>"$tmp/err"
  rc=$?
  t1=$(date +%s.%N)
  check "solve $args: exit 3 in under a second, saying why" \
    bash -c "[[ $rc -eq 3 && ! -s '$tmp/out' ]] && python3 -c 'import sys; sys.exit(not ($t1 - $t0 < 1.0))' && grep -qE 'first integral|cross the axis' '$tmp/err'"
done

# -- 14. options that would be ignored are refused ---------------------------------------
refused() {   # pattern, args...
  local pat=$1; shift
  "$balloon" solve "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -eq 2 && ! -s $tmp/out ]] && grep -q -- "$pat" "$tmp/err"; then ok "solve $*: refused"; else not_ok "solve $*: exit $rc, $(cat "$tmp/err")"; fi
}
refused "--l0-max" --delta0 -0.5 --l0-max 3
refused "--delta0-guess" --pe 12 --all --delta0-guess 0.3
refused "would not be used" --scene "$scenes/drag-gamma33.ini" --pe 4

# -- 15. folds from any fold a trace found ------------------------------------------------
"$balloon" trace --gamma 40 --b 0.6 --Lambda 2 --dn 0.5 --param delta0 --from -0.7 --to 0.4 --out "$tmp/t40" >/dev/null 2>&1
check "folds from every fold of a drag trace (special.json), each starting at that fold" python3 - "$balloon" "$tmp" <<'PY'
import json, subprocess, sys, csv, os
balloon, tmp = sys.argv[1], sys.argv[2]
sp = json.load(open(f"{tmp}/t40/special.json"))
assert len(sp) >= 9, len(sp)
for k, e in enumerate(sp):
    out = f"{tmp}/f40-{k}"
    r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/t40/special.json", "--index", str(k),
                        "--param", "gamma", "--to", "40.5", "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, (k, e["parameter"], r.stderr)
    row = next(csv.DictReader(open(f"{out}/folds.csv")))
    assert float(row["gamma"]) == 40 and abs(float(row["pe"]) - e["pe"]) < 1e-5 * e["pe"] \
        and abs(float(row["delta0"]) - e["delta0"]) < 1e-6, (k, row, e)
    assert json.load(open(f"{out}/run.json"))["parameters"]["b"] == 0.6
PY
"$balloon" trace --param pe --start-pe 7 --delta0-guess 0.238 --from 7 --to 3 --out "$tmp/two" >/dev/null 2>&1
"$balloon" folds --from-special "$tmp/two/special.json" --index 0 --param gamma --to 36 --out "$tmp/ftwo" >"$tmp/out" 2>"$tmp/err"
check "folds continues the planar two-loop minimum from its special.json entry" python3 -c "
import json, csv; e = json.load(open('$tmp/two/special.json'))[0]; rows = list(csv.DictReader(open('$tmp/ftwo/folds.csv')))
assert e['parameter'] == 'pe' and abs(float(rows[0]['pe']) - e['pe']) < 1e-6 * e['pe'] and float(rows[-1]['gamma']) == 36, (e, rows[0])"
check "and says what it found on stdout" grep -q '^folds: [0-9]* folds in p_e from gamma = 33 to 36' "$tmp/out"
"$balloon" folds --fold pe --param gamma --from 40 --to 41 --b 0.6 --Lambda 2 --dn 0.5 --start-pe 12 --out "$tmp/fsp" >/dev/null 2>&1
check "folds --start-pe starts from the nearest fold along that balloon's branch" test $? -eq 0
"$balloon" folds --from-special "$tmp/two/special.json" --index 9 --param gamma --to 36 --out "$tmp/fx" >/dev/null 2>"$tmp/err"
check "--index past the end names how many there are" grep -q 'has 3 special points (0 to 2)' "$tmp/err"
# a real stability change is a zero eigenvalue, so a fold in delta0: continued as one; a Hopf point
# followed as its stability boundary, its end where a trace at that gamma locates the Hopf point
"$balloon" trace --param delta0 --from -0.2 --to 0.0 --dn 1 --Lambda 2 --stability --out "$tmp/rt" >/dev/null 2>&1
check "folds --from-special with a real stability change: the same curve as from the fold in delta0 it sits on (to 1e-9); with a Hopf point its boundary in gamma (boundary.csv), ending where trace --stability at gamma 34 puts the Hopf point (delta0 within both errors, omega to 1e-6); followed down in gamma it turns back (near gamma 22.76) and returns to gamma 33 at the curve's other Hopf point (within both errors); in d_n the tongue closes near 1.49, and as d_n -> 0 the Hopf point ends on a stable drag-free balloon, omega its frequency; --map follows every fold and Hopf point of the seed from its own entry, its Hopf curves those of --from-special to the last digit, and marks the double Hopf point of Fig. 3's curve near gamma 38.35 (both pairs within 1e-4 of the axis there), which the one boundary locates (both within 1e-5); its region labels (stretches of one unstable count on one sheet of five sample curves) each agree with a spectrum at their middle balloon, three of them with balloon stability, and two sheets over one delta0 carry different counts; a Krein collision without drag followed in b ends where the trace at that b locates it" \
  python3 - "$balloon" "$tmp" <<'PY'
import csv, json, subprocess, sys
balloon, tmp = sys.argv[1], sys.argv[2]
sp = json.load(open(f"{tmp}/rt/special.json"))
fold = next(k for k, e in enumerate(sp) if e["type"] == "fold" and e["parameter"] == "delta0")
real = next(k for k, e in enumerate(sp) if e["type"] == "stability_change" and e["kind"] == "real")
hopf = next(k for k, e in enumerate(sp) if e["type"] == "stability_change" and e["kind"] == "hopf")
assert abs(sp[fold]["delta0"] - sp[real]["delta0"]) < 1e-7, (sp[fold], sp[real])
curves = []
for k in (fold, real):
    out = f"{tmp}/rf{k}"
    r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/rt/special.json", "--index", str(k), "--param",
                        "gamma", "--to", "33.2", "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    curves.append(list(csv.DictReader(open(f"{out}/folds.csv"))))
a, b = curves
assert len(a) == len(b) > 2 and all(abs(float(x["delta0"]) - float(y["delta0"])) < 1e-9 for x, y in zip(a, b)), (a, b)
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/rt/special.json", "--index", str(hopf), "--param",
                    "gamma", "--to", "34", "--out", f"{tmp}/rh"], capture_output=True, text=True)
assert r.returncode == 0 and "Hopf points from gamma = 33 to 34" in r.stdout, r.stderr
rows = list(csv.DictReader(open(f"{tmp}/rh/boundary.csv")))
assert len(rows) > 5 and float(rows[0]["gamma"]) == 33 and float(rows[-1]["gamma"]) == 34, rows
assert abs(float(rows[0]["delta0"]) - sp[hopf]["delta0"]) < sp[hopf]["error"] + float(rows[0]["error"]), (rows[0], sp[hopf])
run = json.load(open(f"{tmp}/rh/run.json"))
assert run["fold"] == "hopf" and run["complete"] and run["folds"] == len(rows), run
subprocess.run([balloon, "trace", "--param", "delta0", "--from", "-0.2", "--to", "-0.05", "--dn", "1", "--Lambda", "2",
                "--gamma", "34", "--stability", "--out", f"{tmp}/rt34"], capture_output=True, check=True)
h34 = next(e for e in json.load(open(f"{tmp}/rt34/special.json")) if e.get("kind") == "hopf")
end = rows[-1]
assert abs(float(end["delta0"]) - h34["delta0"]) < h34["error"] + float(end["error"]), (end, h34)
assert abs(float(end["omega"]) - h34["frequency"]) < 1e-6, (end, h34)
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/rt/special.json", "--index", str(hopf), "--param",
                    "gamma", "--to", "20", "--out", f"{tmp}/rh20"], capture_output=True, text=True)
assert r.returncode == 0 and "turned back in gamma and returned to gamma = 33" in r.stderr, (r.stdout, r.stderr)
rows = list(csv.DictReader(open(f"{tmp}/rh20/boundary.csv")))
turn = min(float(x["gamma"]) for x in rows)
other = [e for e in sp if e.get("kind") == "hopf"][1]
assert 22.7 < turn < 22.8 and float(rows[-1]["gamma"]) == 33, (turn, rows[-1])
assert abs(float(rows[-1]["delta0"]) - other["delta0"]) < other["error"] + float(rows[-1]["error"]), (rows[-1], other)
assert abs(float(rows[-1]["omega"]) - other["frequency"]) < 1e-6, (rows[-1], other)
# in d_n: up, the tongue closes near d_n 1.49 and returns to d_n 1 at the other Hopf point; down to 0.001 the
# Hopf point ends on a drag-free balloon that is stable (its frequency the limit of omega)
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/rt/special.json", "--index", str(hopf), "--param",
                    "dn", "--to", "5", "--out", f"{tmp}/rdn"], capture_output=True, text=True)
rows = list(csv.DictReader(open(f"{tmp}/rdn/boundary.csv")))
assert r.returncode == 0 and 1.45 < max(float(x["dn"]) for x in rows) < 1.55, (r.stderr, rows)
assert all(float(x["dn"]) >= 1 for x in rows) and abs(float(rows[-1]["delta0"]) - other["delta0"]) < 1e-7, rows
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/rt/special.json", "--index", str(hopf), "--param",
                    "dn", "--to", "0.001", "--out", f"{tmp}/rd0"], capture_output=True, text=True)
end = list(csv.DictReader(open(f"{tmp}/rd0/boundary.csv")))[-1]
s0 = json.loads(subprocess.run([balloon, "stability", "--pe", end["pe"], "--delta0-guess", end["delta0"], "--Lambda",
                                "2", "--count", "4"], capture_output=True, text=True, check=True).stdout)
assert r.returncode == 0 and float(end["dn"]) == 0.001 and s0["stable"], (r.stderr, end, s0)
assert min(abs(abs(e["im"]) - float(end["omega"])) for e in s0["eigenvalues"]) < 1e-4, (end, s0["eigenvalues"])
# --map: every fold and Hopf point of the seed followed, each Hopf curve the one --from-special gives
r = subprocess.run([balloon, "folds", "--map", "--param", "gamma", "--from", "33", "--to", "34", "--dn", "1", "--Lambda",
                    "2", "--seed-from", "-0.2", "--seed-to", "0.0", "--out", f"{tmp}/map"], capture_output=True, text=True)
assert r.returncode == 0 and "a map of" in r.stdout, r.stderr
mrun, mrows = json.load(open(f"{tmp}/map/run.json")), list(csv.DictReader(open(f"{tmp}/map/map.csv")))
seed = json.load(open(f"{tmp}/map/special.json"))
want = [k for k, e in enumerate(seed) if (e["type"] == "fold" and e["parameter"] in ("pe", "delta0"))
        or (e.get("kind") == "hopf" and e["located"])]
assert [c["entry"] for c in mrun["curves"]] == want, (mrun["curves"], want)
for k, c in enumerate(mrun["curves"]):
    pts = [x for x in mrows if int(x["branch"]) == k]
    e = seed[c["entry"]]
    assert len(pts) == c["points"] > 2 and float(pts[0]["gamma"]) == 33 and float(pts[-1]["gamma"]) == 34, (c, pts[:1])
    assert abs(float(pts[0]["delta0"]) - e["delta0"]) < 1e-6, (c, pts[0], e)
    assert c["kind"] == ("hopf" if e["type"] == "stability_change" else "fold-" + e["parameter"]), c
h = next(k for k, c in enumerate(mrun["curves"]) if c["kind"] == "hopf")
mine = [x for x in mrows if int(x["branch"]) == h]
single = list(csv.DictReader(open(f"{tmp}/rh/boundary.csv")))
assert [x["delta0"] for x in mine] == [x["delta0"] for x in single] and [x["omega"] for x in mine] == [x["omega"] for x in single]
# the map of the whole Fig. 3 curve to gamma 40: the two Hopf boundaries of the pair at delta0 0.213 and 0.220
# cross near gamma 38.35 (a double Hopf point); there both pairs are on the axis
r = subprocess.run([balloon, "folds", "--map", "--param", "gamma", "--from", "33", "--to", "40", "--dn", "1", "--Lambda",
                    "2", "--out", f"{tmp}/map40"], capture_output=True, text=True)
dh = [p for p in json.load(open(f"{tmp}/map40/run.json"))["points"] if p["type"] == "double-hopf"]
assert r.returncode == 0 and len(dh) == 1 and 38.2 < dh[0]["gamma"] < 38.5, (r.stderr, dh)
p = dh[0]
st = json.loads(subprocess.run([balloon, "stability", "--pe", repr(p["pe"]), "--delta0-guess", repr(p["delta0"]), "--dn",
                                "1", "--Lambda", "2", "--gamma", repr(p["gamma"]), "--count", "12"],
                               capture_output=True, text=True, check=True).stdout)
for w in (p["omega"], p["omega2"]):
    e = min(st["eigenvalues"], key=lambda e: abs(e["im"] - w))
    assert abs(e["im"] - w) < 1e-3 and abs(e["re"]) < 1e-4, (w, e)
# the one boundary from the seed's Hopf point at delta0 0.2131628 to gamma 40: its double Hopf point located
# (within the map's interpolation of the map's), both pairs on the axis there (balloon stability)
seed40 = json.load(open(f"{tmp}/map40/special.json"))
k = next(i for i, e in enumerate(seed40) if e.get("kind") == "hopf" and abs(e["delta0"] - 0.2131628) < 1e-6)
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/map40/special.json", "--index", str(k), "--param",
                    "gamma", "--to", "40", "--out", f"{tmp}/bdh"], capture_output=True, text=True)
bdh = [g for g in json.load(open(f"{tmp}/bdh/special.json")) if g["type"] == "double_hopf"]
assert r.returncode == 0 and "double_hopf point at gamma = 38.3" in r.stdout and len(bdh) == 1 and bdh[0]["located"], (r.stdout, bdh)
g = bdh[0]
assert abs(g["gamma"] - p["gamma"]) < 0.05 and abs(g["delta0"] - p["delta0"]) < p["resolution"] and g["resolution"] < 1e-5, (g, p)
st = json.loads(subprocess.run([balloon, "stability", "--pe", repr(g["pe"]), "--delta0-guess", repr(g["delta0"]), "--dn",
                                "1", "--Lambda", "2", "--gamma", repr(g["gamma"]), "--count", "12"],
                               capture_output=True, text=True, check=True).stdout)
for w in (g["omega"], g["omega2"]):
    e = min(st["eigenvalues"], key=lambda e: abs(e["im"] - w))
    assert abs(e["im"] - w) < 1e-4 and abs(e["re"]) < 1e-5, (w, e, g)
others = [int(x["others_unstable"]) for x in csv.DictReader(open(f"{tmp}/bdh/boundary.csv"))]
assert others[0] == 3 and others[-1] == 1, others
# its regions' labels: every one checked, and some by `balloon stability` here, at their middle balloon;
# the plane is many-sheeted: at one (gamma, delta0) two sheets with different counts
m40 = json.load(open(f"{tmp}/map40/run.json"))
labels = list(csv.DictReader(open(f"{tmp}/map40/map-labels.csv")))
assert len(labels) == m40["labels"] == m40["labels_checked_agree"] > 20 and len(m40["samples"]) == 5, m40["samples"]
assert all(sm["status"] == "ok" and sm["end"] == "target" for sm in m40["samples"]), m40["samples"]
pick = [labels[0], next(l for l in labels if int(l["unstable"]) >= 2), next(l for l in labels if int(l["sheet"]) >= 3)]
for l in pick:
    st = json.loads(subprocess.run([balloon, "stability", "--pe", l["pe"], "--delta0-guess", l["delta0"], "--dn", "1",
                                    "--Lambda", "2", "--gamma", l["gamma"], "--count", "12"],
                                   capture_output=True, text=True, check=True).stdout)
    assert st["unstable_count"] == int(l["unstable"]) and st["unresolved"] == 0 and abs(st["delta0"] - float(l["delta0"])) < 1e-6, (l, st)
span = lambda l: sorted((float(l["delta0_from"]), float(l["delta0_to"])))
over = [(a, b) for a in labels for b in labels if a["sample"] == b["sample"] and a["sheet"] != b["sheet"]
        and a["unstable"] != b["unstable"] and max(span(a)[0], span(b)[0]) + 1e-3 < min(span(a)[1], span(b)[1])]
assert over, "no two sheets over one delta0"
# a Krein collision without drag (the b = 0.527, Lambda = 1.3 two-loop family) followed in b to 0.6: where a
# trace of that family at b = 0.6 locates it
fam = ["--Lambda", "1.3", "--start-pe", "15", "--delta0-guess", "0.4162", "--param", "pe", "--from", "15", "--to", "8",
       "--stability"]
subprocess.run([balloon, "trace", "--b", "0.527", *fam, "--out", f"{tmp}/kr"], capture_output=True, check=True)
subprocess.run([balloon, "trace", "--b", "0.6", *fam, "--out", f"{tmp}/kr6"], capture_output=True, check=True)
kr = [k for k, e in enumerate(json.load(open(f"{tmp}/kr/special.json"))) if e.get("kind") == "krein"]
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/kr/special.json", "--index", str(kr[0]), "--param", "b",
                    "--to", "0.6", "--out", f"{tmp}/krb"], capture_output=True, text=True)
end = list(csv.DictReader(open(f"{tmp}/krb/boundary.csv")))[-1]
k6 = next(e for e in json.load(open(f"{tmp}/kr6/special.json")) if e.get("kind") == "krein")
assert r.returncode == 0 and "Krein points" in r.stdout and json.load(open(f"{tmp}/krb/run.json"))["fold"] == "krein", r
assert float(end["b"]) == 0.6 and abs(float(end["delta0"]) - k6["delta0"]) < k6["error"] + float(end["error"]), (end, k6)
assert abs(float(end["omega"]) - k6["frequency"]) < 1e-5, (end, k6)
r = subprocess.run([balloon, "folds", "--fold", "hopf", "--param", "gamma", "--from", "33", "--to", "34", "--dn", "1",
                    "--out", f"{tmp}/rh2"], capture_output=True, text=True)
assert r.returncode == 2 and "--from-special" in r.stderr, r.stderr
PY
# a stability boundary from a balloon and one of its modes: the same curve as from the trace's Hopf point
"$balloon" solve --pe 4.39 --delta0-guess -0.084 --dn 1 --Lambda 2 >"$tmp/g.json" 2>/dev/null
"$balloon" folds --guess "$tmp/g.json" --mode-index 1 --param gamma --from 33 --to 34 --dn 1 --Lambda 2 --out "$tmp/gm" >/dev/null 2>&1
check "folds --guess FILE --mode-index K: that balloon's mode's stability boundary, the one --from-special gives (delta0 within both errors, omega to 1e-8); a real mode or none refused, named" \
  python3 - "$balloon" "$tmp" <<'PY'
import csv, json, subprocess, sys
balloon, tmp = sys.argv[1], sys.argv[2]
a, b = list(csv.DictReader(open(f"{tmp}/gm/boundary.csv"))), list(csv.DictReader(open(f"{tmp}/rh/boundary.csv")))
assert len(a) > 5 and float(a[-1]["gamma"]) == 34, a
for x, y in ((a[0], b[0]), (a[-1], b[-1])):
    assert abs(float(x["delta0"]) - float(y["delta0"])) < float(x["error"]) + float(y["error"]), (x, y)
    assert abs(float(x["omega"]) - float(y["omega"])) < 1e-8, (x, y)
st = json.loads(subprocess.run([balloon, "stability", "--guess", f"{tmp}/g.json", "--dn", "1", "--Lambda", "2"],
                               capture_output=True, text=True, check=True).stdout)
assert abs(st["eigenvalues"][1]["im"] - float(a[0]["omega"])) < 1e-3, st["eigenvalues"][:2]
r = subprocess.run([balloon, "folds", "--mode-index", "1", "--param", "gamma", "--from", "33", "--to", "34", "--dn", "1",
                    "--out", f"{tmp}/gm2"], capture_output=True, text=True)
assert r.returncode == 2 and "--mode-index: with --guess FILE" in r.stderr, r.stderr
PY
# the criticality of Hopf points (docs/stability.md, "Criticality"): in special.json; along a boundary, where it
# changes sign, a generalised Hopf point, checked by a trace at a gamma beside it
"$balloon" trace --param delta0 --from -0.8 --to 0.26 --dn 1 --Lambda 2 --b 0.527 --stability --out "$tmp/gh" >"$tmp/ghout" 2>&1
"$balloon" trace --param delta0 --from 0.15 --to 0.26 --gamma 46 --dn 1 --Lambda 2 --b 0.527 --stability --out "$tmp/gh46" >/dev/null 2>&1
check "trace --stability gives each located Hopf point's criticality (the b = 0.527 curve's point at delta0 0.2098684 subcritical, l1 +0.00113), the summary says it; its boundary in gamma has a generalised Hopf point (special.json, located) near gamma 46.46, where the trace at gamma 46 has the tongue's two Hopf points of opposite criticality on either side of it in delta0, the boundary's l1 there as the trace's (to both errors); --criticality 0 leaves it out" \
  python3 - "$balloon" "$tmp" <<'PY'
import csv, json, subprocess, sys
balloon, tmp = sys.argv[1], sys.argv[2]
sp = json.load(open(f"{tmp}/gh/special.json"))
hopf = [e for e in sp if e.get("kind") == "hopf"]
assert hopf and all(e["located"] and e["criticality"] in ("supercritical", "subcritical") for e in hopf), hopf
k, e = next((k, e) for k, e in enumerate(sp) if e.get("kind") == "hopf" and abs(e["delta0"] - 0.2098684) < 1e-6)
assert e["criticality"] == "subcritical" and abs(e["lyapunov"] - 0.00113) < 2e-5 and e["lyapunov_error"] < 1e-5, e
assert "subcritical (l1 0.00113" in open(f"{tmp}/ghout").read()
r = subprocess.run([balloon, "folds", "--from-special", f"{tmp}/gh/special.json", "--index", str(k), "--param", "gamma",
                    "--to", "50", "--out", f"{tmp}/ghb"], capture_output=True, text=True)
assert "generalised_hopf point at gamma = 46.4" in r.stdout, (r.stdout, r.stderr)
gh = [g for g in json.load(open(f"{tmp}/ghb/special.json")) if g["type"] == "generalised_hopf"]
assert len(gh) == 1 and 46.3 < gh[0]["gamma"] < 46.6 and gh[0]["located"] and gh[0]["resolution"] < 1e-3, gh
at46 = sorted((h for h in json.load(open(f"{tmp}/gh46/special.json")) if h.get("kind") == "hopf"
               and 0.2 < h["delta0"] < 0.24), key=lambda h: h["delta0"])
assert [h["criticality"] for h in at46] == ["supercritical", "subcritical"], at46
assert at46[0]["delta0"] < gh[0]["delta0"] < at46[1]["delta0"], (at46, gh)
rows = list(csv.DictReader(open(f"{tmp}/ghb/boundary.csv")))
near = min(rows, key=lambda w: abs(float(w["gamma"]) - 46) + abs(float(w["delta0"]) - at46[1]["delta0"]))
assert abs(float(near["gamma"]) - 46) < 0.01 and near["criticality"] == "subcritical", near
assert abs(float(near["lyapunov"]) - at46[1]["lyapunov"]) < float(near["lyapunov_error"]) + at46[1]["lyapunov_error"] + 2e-6, (near, at46[1])
r = subprocess.run([balloon, "trace", "--param", "delta0", "--from", "-0.2", "--to", "0.0", "--dn", "1", "--Lambda", "2",
                    "--stability", "--criticality", "0", "--out", f"{tmp}/gh0"], capture_output=True, text=True)
assert r.returncode == 0 and "hopf" in r.stdout and "critical" not in r.stdout, r.stdout
assert all("lyapunov" not in h for h in json.load(open(f"{tmp}/gh0/special.json")))
PY

# -- 16, 17. plot takes files and every folder; the legend hides no data ---------------------
if [[ -x $(dirname "$balloon")/balloon-plot ]]; then
  "$balloon" solve --pe 15 --shape "$tmp/shape-1.csv" >/dev/null 2>&1
  "$balloon" plot --x x --y z --out "$tmp/pic" "$tmp/shape-1.csv" >"$tmp/out" 2>"$tmp/err"
  check "plot a shape CSV file: equal scales" bash -c "[[ \$? -eq 0 && -s '$tmp/pic.png' ]] && grep -q 'equal scales' '$tmp/out'"
  "$balloon" plot --x gamma --y pe --out "$tmp/pic2" "$tmp/ftwo" >"$tmp/out" 2>"$tmp/err"
  check "plot a folds folder" test $? -eq 0 -a -s "$tmp/pic2.svg"
  "$balloon" plot --y p_e --out "$tmp/pic3" "$tmp/t40" >/dev/null 2>"$tmp/err"
  check "an unknown column lists the columns there are" grep -q "no column 'p_e'; its columns: branch,delta0,pe" "$tmp/err"
  printf '[scene]\nkind = shapes\n[accuracy]\nrtol = 1e-5\n[curve a]\ndelta0 = -0.5\n[curve b]\nlabel = B\ndelta0 = -0.4\n' >"$tmp/S/lab.ini"
  "$balloon" batch --out "$tmp/lab" "$tmp/S/lab.ini" >/dev/null 2>&1
  check "a batch's labels go to their own curves (an unlabelled first curve did take the second's)" \
    bash -c "grep -q '^  curve 1: a$' '$tmp/lab/lab/plot.log' && grep -q '^  curve 2: B$' '$tmp/lab/lab/plot.log'"
  "$balloon" plot --out "$tmp/pic4" "$tmp/t40" >"$tmp/out" 2>&1
  check "the legend of the γ = 40 drag curve covers none of its 9 folds or curve" grep -q 'covering 0 of' "$tmp/out"
  # axes_at_least DESC W H ARGS...: plot ARGS prints axes at least W x H of the page
  axes_at_least() {
    local d=$1 w=$2 h=$3; shift 3
    "$balloon" plot "$@" >"$tmp/out" 2>&1
    check "$d" python3 -c "
import re, sys; m = re.search(r'axes ([0-9.]+) x ([0-9.]+) of the page', open('$tmp/out').read())
sys.exit(not (m and float(m[1]) >= $w and float(m[2]) >= $h))"
  }
  axes_at_least "a long label's legend outside goes below: the axes keep 0.7 x 0.5 of the page (were a strip 0.35 wide)" \
    0.7 0.5 --legend outside --label 'gamma = 33, b = 0.527, d#dn#u = 1, #gL = 2' --out "$tmp/pic5" "$tmp/t40"
  check "... and says it is below" grep -q 'legend outside below' "$tmp/out"
  axes_at_least "a short label's legend outside goes on the right: the axes keep half the page's width" \
    0.5 0.7 --legend outside --label 'a' --out "$tmp/pic6" "$tmp/t40"
fi

# -- 18. progress stops at --to -------------------------------------------------------------
"$balloon" trace --param delta0 --from -0.8 --to 0.45 --dn 1 --Lambda 2 --progress --out "$tmp/G" >/dev/null 2>"$tmp/err"
check "the last progress line of a trace is at --to, not past it" python3 -c "
import re; v = [float(x) for x in re.findall(r'delta0 = *(-?[0-9.]+)', open('$tmp/err').read())]
assert v and abs(v[-1] - 0.45) < 1e-9, v[-3:]"

# -- 19. help --------------------------------------------------------------------------------
check "balloon solve -h shows solve's usage" bash -c "'$balloon' solve -h | grep -q '^usage: balloon solve'"
check "balloon help trace shows trace's usage" bash -c "'$balloon' help trace | grep -q '^usage: balloon trace'"
"$balloon" solve --Lambda eyelt --pe 15 >/dev/null 2>"$tmp/err"
check "--Lambda eyelt suggests eyelet" grep -q "did you mean 'eyelet'" "$tmp/err"
"$balloon" trace --parm delta0 >/dev/null 2>"$tmp/err"
check "an unknown option suggests the nearest" grep -q "did you mean --param" "$tmp/err"
"$balloon" solve --accuracy hihg --pe 15 >/dev/null 2>"$tmp/err"
check "a misspelt choice suggests the nearest (--accuracy hihg)" grep -q "did you mean 'high'" "$tmp/err"
"$balloon" trace --param gama --from 33 --to 40 --pe 15 >/dev/null 2>"$tmp/err"
check "so does a misspelt parameter (--param gama)" grep -q "did you mean 'gamma'" "$tmp/err"

# -- 20. branch.csv: full precision, lambda_min and delta1 as solve reports them ---------------
check "branch.csv: pe_error to 17 digits, lambda_min and delta1 as solve gives them" python3 - "$balloon" "$tmp" <<'PY'
import csv, json, subprocess, sys
balloon, tmp = sys.argv[1], sys.argv[2]
row = next(csv.DictReader(open(f"{tmp}/P2/branch.csv")))
assert len(row["pe_error"].replace("e-", "").replace(".", "").split("e")[0]) > 8, row["pe_error"]
j = json.loads(subprocess.run([balloon, "solve", "--delta0", "-0.7"], capture_output=True, text=True).stdout)
for k in ("lambda_min", "delta1", "l1"):
    assert abs(float(row[k]) - j[k]) < 1e-6 * abs(j[k]), (k, row[k], j[k])
PY

# -- 21. the library redesign (issue 12): paths that leaked or said "complete" ----------------
"$balloon" folds --fold pe --param gamma --from 33 --to 34 --start-pe 300 --out "$tmp/fnf" >/dev/null 2>"$tmp/err"
rc=$?
check "folds with no fold near its start: exit 3, said, and (under LeakSanitizer) nothing leaked" \
  bash -c "[[ $rc -eq 3 ]] && grep -q 'no fold in p_e near the starting balloon' '$tmp/err'"
"$balloon" folds --fold pe --param gamma --from 33 --to 35 --steps 2 --out "$tmp/fst" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "folds that runs out of --steps: exit 5, 'incomplete', run.json complete false, the rows written" \
  bash -c "[[ $rc -eq 5 ]] && grep -q '^balloon folds: incomplete: stopped after 2 steps.*raise --steps' '$tmp/err' \
    && [[ \$(python3 -c \"import json; print(json.load(open('$tmp/fst/run.json'))['complete'])\") == False ]] \
    && [[ \$(wc -l <'$tmp/fst/folds.csv') -eq 4 ]]"
"$balloon" trace --param delta0 --from -0.7 --to 0.0 --segments 8 --out "$tmp/ms8" >/dev/null 2>&1
rc=$?
"$balloon" trace --param delta0 --from -0.7 --to 0.0 --out "$tmp/ms1" >/dev/null 2>&1
check "trace --segments 8 (multiple shooting, a sparse curve): exit $rc, the fold in p_e where single shooting finds it" \
  python3 -c "
import json, sys
a, b = json.load(open('$tmp/ms8/special.json')), json.load(open('$tmp/ms1/special.json'))
r = json.load(open('$tmp/ms8/run.json'))
assert $rc == 0 and r['shooting'] == 'multiple' and r['segments'] == 8, r
assert len(a) == len(b) == 1 and abs(a[0]['pe'] - b[0]['pe']) < a[0]['error'] + b[0]['error'], (a, b)"
"$balloon" trace --param gamma --from 33 --to 40 --delta0 -0.4 --segments 8 --out "$tmp/msg" >/dev/null 2>"$tmp/err"
rc=$?
check "--segments with a model parameter is refused, exit 2, saying why" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'multiple shooting traces the p_e' '$tmp/err'"


# -- issue 26: a word that is another option's value is not taken for --scene -----------------
abs_balloon="$(cd "$(dirname "$balloon")" && pwd)/$(basename "$balloon")"   # (for the tests that cd)
mkdir -p "$tmp/sv"
(cd "$tmp/sv" && "$abs_balloon" simulate --out --scene "$scenes/motion-release.ini" --aspect >/dev/null 2>"$tmp/err")
rc=$?
check "simulate --out --scene S --aspect: --scene is --out's value, not a scene: refused (exit 2), nothing written" \
  bash -c "[[ $rc -eq 2 ]] && [[ -z \$(ls -A '$tmp/sv') ]] && grep -q -- '--aspect' '$tmp/err'"
# a batch --out that starts with '-' reaches the picture as a path (the folders after --)
(cd "$tmp" && "$abs_balloon" batch --out -dash "$scenes/shapes-x.ini" >/dev/null 2>"$tmp/err")
rc=$?
check "batch --out -dash: the picture drawn there (a path that starts with '-' is no option to plot)" \
  bash -c "[[ $rc -eq 0 ]] && test -s '$tmp/-dash/shapes-x/figure.png'"
# a start past the fold: the fold's l0 and a hint, as solve says it
"$balloon" simulate --dn 1 --Lambda 2 --l0 8.95 --turns 0.1 --out "$tmp/sf" >/dev/null 2>"$tmp/err"
rc=$?
check "simulate at an l0 past the fold: exit 3, the fold's l0 and the way round named" \
  bash -c "[[ $rc -eq 3 ]] && grep -q 'folds back at l0 = 8.8854' '$tmp/err' && grep -q -- '--delta0-guess' '$tmp/err'"
# the summary of an l0 trace gives each fold's l0 first
"$balloon" trace --param l0 --from 5.9 --to 10.3 --out "$tmp/tl" >"$tmp/out" 2>"$tmp/err"
check "trace --param l0: the summary gives each fold's l0 first" grep -q 'fold  *in pe  *l0 = ' "$tmp/out"


# -- issue 26: no write through a link at a name the command writes ---------------------------
mkdir -p "$tmp/lk/out" && echo keep >"$tmp/lk/elsewhere.csv" && ln -s ../elsewhere.csv "$tmp/lk/out/series.csv"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 0.2 --nodes 20 --out "$tmp/lk/out" >/dev/null 2>"$tmp/err"
rc=$?
check "simulate --out DIR with DIR/series.csv a link outside: refused (exit 4), the file it points to untouched" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'symbolic link: not followed' '$tmp/err' && [[ \$(cat '$tmp/lk/elsewhere.csv') == keep ]]"
rm "$tmp/lk/out/series.csv"
mkdir -p "$tmp/lk/away" && ln -s ../away "$tmp/lk/out/frames"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 0.2 --nodes 20 --frames --out "$tmp/lk/out" >/dev/null 2>"$tmp/err"
rc=$?
check "simulate --frames with DIR/frames a link: refused (exit 4), no frame written through it" \
  bash -c "[[ $rc -eq 4 ]] && [[ -z \$(ls -A '$tmp/lk/away') ]]"
# -- every pending temporary removed on a signal (series and snapshots both) --------------------
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.02 --turns 1000 --nodes 60 --snapshots 1 --out "$tmp/sg" \
  >/dev/null 2>&1 &
pid=$!
for _ in $(seq 300); do [[ -n $(ls "$tmp/sg" 2>/dev/null | grep snapshots.csv.tmp) ]] && break; sleep 0.1; done
kill -TERM $pid; wait $pid
check "SIGTERM during simulate: both series.csv's and snapshots.csv's temporaries removed" \
  bash -c "! ls '$tmp/sg' | grep -q tmp"
# -- a picture child dies with its parent ------------------------------------------------------------
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.02 --turns 40 --nodes 60 --snapshots 1 --animate \
  --out "$tmp/sk" >/dev/null 2>&1 &
pid=$!
child=
for _ in $(seq 1200); do child=$(pgrep -f "plot.*--gif.*$tmp/sk" | head -1); [[ -n $child ]] && break; sleep 0.1; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
sleep 3
check "simulate --animate killed (SIGKILL) while drawing: its picture child gone with it, no animation.gif after it" \
  bash -c "[[ -n '$child' ]] && ! kill -0 '$child' 2>/dev/null && ! test -e '$tmp/sk/animation.gif'"

# -- never a non-finite number: a start refused, a shape too small to scale, a planned output too big --
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 1e200 --turns 0.5 --nodes 20 --out "$tmp/nan" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "simulate --disturb 1e200: refused (exit 2) naming why, nothing written, no nan on stdout" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'not finite' '$tmp/err' && ! grep -qi 'nan' '$tmp/out' && ! test -e '$tmp/nan/series.csv'"
printf 's,dx\n0,4.9e-324\n100,4.9e-324\n' >"$tmp/subnormal.csv"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.01 --disturb-shape "$tmp/subnormal.csv" --turns 0.5 --nodes 20 \
  --out "$tmp/nan2" >/dev/null 2>"$tmp/err"
rc=$?
check "a disturbance shape whose largest value is subnormal: refused (exit 2), as --disturb 4.9e-324 is" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'too small to scale' '$tmp/err'"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 1e6 --samples 10 --snapshots 1 --nodes 100000 --out "$tmp/huge" \
  >/dev/null 2>"$tmp/err"
rc=$?
check "a planned output of 2e5 GB: refused up front (exit 2), the product of the options named, nothing written" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'more than --max-output 2 GB' '$tmp/err' && ! test -e '$tmp/huge/series.csv'"

# -- a command owns its files: an earlier run's stale ones removed; one run at a time in a folder --
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 1 --nodes 20 --frames --out "$tmp/st" >/dev/null 2>&1
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 0.5 --nodes 20 --no-events --out "$tmp/st" >/dev/null 2>&1
check "a re-run into the same --out (fewer turns, no events, no frames): the earlier run's events.csv and frames gone" \
  bash -c "! test -e '$tmp/st/events.csv' && [[ -z \$(ls -A '$tmp/st/frames') ]] && test -s '$tmp/st/series.csv'"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.02 --turns 1000 --nodes 60 --out "$tmp/lock" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 300); do [[ -n $(ls "$tmp/lock" 2>/dev/null | grep series.csv.tmp) ]] && break; sleep 0.1; done
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 0.5 --nodes 20 --out "$tmp/lock" >/dev/null 2>"$tmp/err"
rc=$?
kill -TERM $pid; wait $pid
check "a second simulate into a folder in use: refused (exit 4), the lock named" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'in use by another run' '$tmp/err'"
mkdir -p "$tmp/lock2"
flock "$tmp/lock2/.lock" sleep 30 &
holder=$!
for _ in $(seq 100); do flock -n "$tmp/lock2/.lock" true 2>/dev/null || break; sleep 0.05; done
"$balloon" trace --param delta0 --from -0.8 --to -0.5 --out "$tmp/lock2" >/dev/null 2>"$tmp/err"
rc=$?
check "a trace into a folder in use: refused (exit 4), the lock named (trace held none)" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'in use by another run' '$tmp/err' && ! test -e '$tmp/lock2/branch.csv'"
"$balloon" folds --fold pe --param gamma --from 33 --to 34 --out "$tmp/lock2" >/dev/null 2>"$tmp/err"
rc=$?
check "so is folds" bash -c "[[ $rc -eq 4 ]] && grep -q 'in use by another run' '$tmp/err'"
kill $holder; wait $holder 2>/dev/null

# -- plot's edges: the data validated before PLplot sees them, and PLplot never reads stdin ---------
if [[ -x $(dirname "$balloon")/balloon-plot ]]; then
  # plot_refused DESC PATTERN ARGS...: plot ARGS exits 2 with PATTERN on stderr (stdin closed)
  plot_refused() {
    local desc=$1 pattern=$2
    shift 2
    "$balloon" plot "$@" </dev/null >/dev/null 2>"$tmp/err"
    local rc=$?
    check "$desc" bash -c "[[ $rc -eq 2 ]] && grep -q -- '$pattern' '$tmp/err'"
  }
  printf 'delta0,pe,branch\n0,1,0\n0.1,2,1e308\n' >"$tmp/pb1.csv"
  plot_refused "plot: a branch column of 1e308: refused (exit 2) naming the line, no float-to-int" \
    'pb1.csv:3:.*branch' --out "$tmp/pp" "$tmp/pb1.csv"
  printf 'delta0,pe,branch\n0,1,0\n0.1,2\n' >"$tmp/pb2.csv"
  plot_refused "plot: a short row (no branch value): refused (exit 2), not read unset" \
    'pb2.csv:3: too few columns' --out "$tmp/pp" "$tmp/pb2.csv"
  printf 'delta0,pe\n0,1\n0.1,nan\n' >"$tmp/pb3.csv"
  plot_refused "plot: a nan in a plotted column: refused (exit 2) naming the line" \
    'pb3.csv:3:.*finite' --out "$tmp/pp" "$tmp/pb3.csv"
  plot_refused "plot --xlim -1e308:1e308: refused (exit 2), not a broken picture with exit 0" \
    '--xlim' --out "$tmp/pp" --xlim=-1e308:1e308 "$tmp/pb3.csv"
  printf 'delta0,pe\n0,1\n0.1,2\n' >"$tmp/pb4.csv"
  plot_refused "plot --out with a 244-character name: refused (exit 2) naming PLplot's limit, stdin not read" \
    'PLplot' --out "$tmp/$(printf 'a%.0s' $(seq 244))" "$tmp/pb4.csv"
  # data PLplot cannot scale, and nothing at all: refused before PLplot sees them (were exit 0 and a broken picture)
  printf 'delta0,pe\n0,1\n1e308,2\n' >"$tmp/pb5.csv"
  plot_refused "plot: data up to 1e308 (window past ±1e300): refused (exit 2) naming the column and --xlim" \
    '.delta0. runs from .* too wide to draw.*--xlim' --out "$tmp/pp" "$tmp/pb5.csv"
  printf 'delta0,pe\n' >"$tmp/pb6.csv"
  plot_refused "plot: a file with no rows: refused (exit 2), nothing to draw" \
    'nothing to draw: .*pb6.csv has no rows' --out "$tmp/pp" "$tmp/pb6.csv"
  printf 's,x,y,z\n0,0,0,0\n1,1e308,0,1\n' >"$tmp/pb7.csv"
  plot_refused "plot --gif: a frame up to 1e308: refused (exit 2) naming the column" \
    '.x. runs from .* too wide' --gif --x x --y z --out "$tmp/pg" "$tmp/pb7.csv" "$tmp/pb7.csv"
  # --gif's error paths with two views: under the sanitizers, exit 2 and no leak of ours (LeakSanitizer's
  # exit would not be 2; fontconfig's and libltdl's caches are suppressed, tests/lsan.supp)
  printf 's,x,y,z\n0,0,0,0\n1,1,0,1\n' >"$tmp/pg1.csv"
  printf 's,x,y,z\n0,0,0,0\n1,1\n' >"$tmp/pg2.csv"
  printf 's,x,y\n0,0,0\n1,1,0\n' >"$tmp/pg3.csv"
  two=(--gif --x x --y z --x2 x --y2 y --out "$tmp/pg")
  plot_refused "plot --gif, two views, a ragged frame: exit 2, no leak" 'pg2.csv:3: too few columns' \
    "${two[@]}" "$tmp/pg1.csv" "$tmp/pg2.csv"
  plot_refused "plot --gif, two views, a frame without the second view's column: exit 2, no leak" 'no column .z.' \
    "${two[@]}" "$tmp/pg1.csv" "$tmp/pg3.csv"
  plot_refused "plot --gif, two views, a frame that is not there: exit 2, no leak" 'No such file' \
    "${two[@]}" "$tmp/pg1.csv" "$tmp/nothing.csv"
  plot_refused "plot --gif, two views, --xlim2 out of order: exit 2, no leak" '--xlim2' \
    "${two[@]}" --xlim2 3:1 "$tmp/pg1.csv" "$tmp/pg1.csv"
fi
# -- refusals that do not take seconds: a target far beyond the branch from the straight string ----
t0=$(date +%s.%N)
"$balloon" stability --delta0 0.9999999999 >/dev/null 2>"$tmp/err"
rc=$?
t1=$(date +%s.%N)
check "stability --delta0 0.9999999999: refused at once (under 2 s, 10 s before), exit 3, the runaway named" \
  bash -c "[[ $rc -eq 3 ]] && grep -q 'unbounded tension near l0 = 10.38' '$tmp/err' && python3 -c 'import sys; sys.exit(0 if $t1 - $t0 < 2 else 1)'"

# -- messages that say what happened ------------------------------------------------------------------
"$balloon" trace --param delta0 --from -2147483649 --to 0 --out "$tmp/tq1" >"$tmp/out" 2>"$tmp/err"
check "trace from an absurd delta0: no '-inf' printed, the start named" \
  bash -c "! grep -q inf '$tmp/out' '$tmp/err' && grep -q 'starting balloon found at delta0' '$tmp/err'"
"$balloon" solve --Lambda 65536 --b 0.527 --delta0 -0.5 >/dev/null 2>"$tmp/err"
rc=$?
check "solve --Lambda 65536 --b 0.527: exit 3, the residual not finite and why, not 'residual inf after 0 iterations'" \
  bash -c "[[ $rc -eq 3 ]] && grep -q 'not a finite number' '$tmp/err' && ! grep -q 'residual inf' '$tmp/err'"
printf '[scene]\nkind = trace\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0\nbogus\033[31m = 1\n' >"$tmp/ctl.ini"
"$balloon" trace --scene "$tmp/ctl.ini" --out "$tmp/ctl" >/dev/null 2>"$tmp/err"
check "a scene's control bytes reach stderr escaped (\\x1b), not raw" \
  bash -c "grep -q 'x1b' '$tmp/err' && ! grep -q \$'\\033' '$tmp/err'"
printf '[scene]\nkind = trace\n[curve a]\nparam = delta0\nfrom = -0.5\n' >"$tmp/nofrom.ini"
"$balloon" batch --out "$tmp/nf" "$tmp/nofrom.ini" >/dev/null 2>"$tmp/err"
rc=$?
check "a trace scene's curve without 'to': refused when read (exit 2, not 3 after the others), its line named" \
  bash -c "[[ $rc -eq 2 ]] && grep -q \"nofrom.ini:3: \\[curve a\\] has no 'to'\" '$tmp/err'"

# -- the steps not given fit the ones given -----------------------------------------------------------
"$balloon" trace --param delta0 --from -0.8 --to -0.5 --h-max 0.02 --out "$tmp/hs" >/dev/null 2>"$tmp/err"
rc=$?
check "trace --h-max 0.02 alone: accepted (h0 follows it), was refused until --h0 was given" \
  bash -c "[[ $rc -eq 0 ]] && python3 -c \"import json; d = json.load(open('$tmp/hs/run.json')); assert d['end'] == 'target', d\""
"$balloon" trace --param delta0 --from -0.8 --to -0.5 --h0 0.5 --h-max 0.02 --out "$tmp/hs2" >/dev/null 2>"$tmp/err"
rc=$?
check "trace --h0 0.5 --h-max 0.02: the steps given out of order, refused (exit 2)" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'h-min <= --h0 <= --h-max' '$tmp/err'"

# -- a full disk: the system's reason said (simulate, trace), the real cause (batch) --------------
full=$tmp/full
mkdir -p "$full"
if [[ $(id -u) -eq 0 ]] && mount -t tmpfs -o size=64k tmpfs "$full" 2>/dev/null; then
  trap 'umount "$full" 2>/dev/null; rm -rf "$tmp"' EXIT
  "$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.02 --turns 2 --nodes 100 --out "$full/s" \
    >/dev/null 2>"$tmp/err"
  rc=$?
  check "simulate onto a full disk: exit 4, the file and the system's reason named" \
    bash -c "[[ $rc -eq 4 ]] && grep -q 'snapshots.csv.: No space left on device' '$tmp/err'"
  rm -rf "${full:?}"/*
  "$balloon" trace --param delta0 --from -0.8 --to 0.45 --out "$full/t" >/dev/null 2>"$tmp/err"
  rc=$?
  check "trace onto a full disk: exit 4 with the system's reason (was 'cannot write' alone)" \
    bash -c "[[ $rc -eq 4 ]] && grep -q 'branch.csv.: No space left on device' '$tmp/err'"
  rm -rf "${full:?}"/*
  "$balloon" batch "$scenes/pe18-r.ini" --out "$full/b" >/dev/null 2>"$tmp/err"
  rc=$?
  check "batch onto a full disk: each failed curve's cause is the full file system (its log empty), not a bare exit 4" \
    bash -c "[[ $rc -ne 0 ]] && grep -q 'no space left on the file system of' '$tmp/err'"
  umount "$full"
else
  ok "onto a full disk # SKIP no small tmpfs can be mounted here (not root, or not allowed)"
fi

# -- stdout that cannot take the answer; a curve's error after its warning ----------------------
"$balloon" solve --pe 15 >/dev/full 2>"$tmp/err"
rc=$?
check "solve >/dev/full: exit 4, stdout and the reason named (was exit 0 with the JSON lost)" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'cannot write the JSON to stdout: No space left on device' '$tmp/err'"
"$balloon" stability --pe 15 --delta0-guess -0.676 >/dev/full 2>"$tmp/err"
rc=$?
check "stability >/dev/full: exit 4, the reason named" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'cannot write the JSON to stdout' '$tmp/err'"
# a balloon past the model's range (a warning), its solution.json past a file-size limit of 1 KiB (an error)
printf '[scene]\nkind = shapes\n[curve a]\ndelta0 = -5\nshape-points = 5\n' >"$tmp/S/warned.ini"
bash -c "trap '' XFSZ; ulimit -f 1; '$balloon' batch --out '$tmp/warned' '$tmp/S/warned.ini'" >/dev/null 2>"$tmp/err"
rc=$?
check "batch: a curve that warned and then failed is quoted by its error, not its warning (exit 4)" \
  bash -c "[[ $rc -eq 4 ]] && grep -q 'failed (exit 4): balloon solve: cannot write the JSON to stdout: File too large' '$tmp/err' \
           && grep -q 'warning: the balloon is outside' '$tmp/warned/warned/curves/a.log'"

tap_done
