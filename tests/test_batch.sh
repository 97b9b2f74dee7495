#!/usr/bin/env bash
# test_batch.sh — scenes and `balloon batch` end to end: every scene of
# data/scenes parses and runs (at a fast accuracy), a re-run skips what is
# current, a stale curve is redone alone, an interrupted batch leaves no
# broken file and resumes, malformed scenes fail naming the line. TAP.
set -u
balloon=$1
scenes=$2
source "$(dirname "$0")/tap.sh"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

# every scene, fast (the curves alone: the spectra of stability = true
# scenes are checked below on a short curve)
"$balloon" batch --rtol 1e-5 --no-stability --out "$tmp/out" "$scenes"/*.ini 2>"$tmp/err"
check "batch of every scene in data/scenes exits 0" test $? -eq 0
[[ -s $tmp/err ]] && sed 's/^/# /' "$tmp/err"
for f in "$scenes"/*.ini; do
  s=$(basename "$f" .ini)
  check "$s: figure (PNG, SVG) and run.json" test -s "$tmp/out/$s/figure.png" -a -s "$tmp/out/$s/figure.svg" \
    -a "$(json "$tmp/out/$s/run.json" "d['ok']")" = True
done
check "no temporary file anywhere" bash -c "! find '$tmp/out' -name '*.tmp.*' | grep -q ."

# a re-run skips every current curve
"$balloon" batch --rtol 1e-5 --no-stability --out "$tmp/out" "$scenes"/drag-b0.75.ini 2>/dev/null
check "a re-run skips current curves" test "$(json "$tmp/out/drag-b0.75/run.json" "all(c['skipped'] for c in d['curves'])")" = True
# a stale curve is redone, alone
rm "$tmp/out/drag-b0.75/curves/gamma50/branch.csv"
"$balloon" batch --rtol 1e-5 --no-stability --out "$tmp/out" "$scenes"/drag-b0.75.ini 2>/dev/null
check "a missing output is redone, and only it" test \
  "$(json "$tmp/out/drag-b0.75/run.json" "[c['skipped'] for c in d['curves']]")" = "[True, False]"
# another accuracy is another hash
"$balloon" batch --rtol 1e-6 --no-stability --out "$tmp/out" "$scenes"/drag-b0.75.ini 2>/dev/null
check "another accuracy redoes the scene" test \
  "$(json "$tmp/out/drag-b0.75/run.json" "[c['skipped'] for c in d['curves']]")" = "[False, False]"

# interrupted: no broken file, and a resume finishes without redoing what was done
setsid "$balloon" batch --rtol 1e-6 --no-stability --jobs 2 --out "$tmp/int" "$scenes"/drag-gamma33.ini "$scenes"/eyelet-tension.ini \
  >/dev/null 2>&1 &
pid=$!
sleep 1.5
kill -INT -- -"$pid" 2>/dev/null
wait "$pid" 2>/dev/null
check "an interrupted batch leaves no temporary file" bash -c "! find '$tmp/int' -name '*.tmp.*' | grep -q ."
done_before=$(find "$tmp/int" -name .hash | wc -l)
"$balloon" batch --rtol 1e-6 --no-stability --jobs 2 --out "$tmp/int" "$scenes"/drag-gamma33.ini "$scenes"/eyelet-tension.ini 2>/dev/null
check "the resumed batch completes" test $? -eq 0
skipped=$(cat "$tmp"/int/*/run.json | grep -c '"skipped": true')
check "and skips the $done_before curves finished before ($skipped skipped)" test "$skipped" -eq "$done_before"

# malformed scenes fail, naming the file and the line
bad() {   # description, expected "file:line" fragment, scene text
  printf '%s\n' "$3" >"$tmp/bad.ini"
  "$balloon" batch --out "$tmp/bad" "$tmp/bad.ini" >/dev/null 2>"$tmp/err"
  local rc=$?
  if [[ $rc -eq 2 ]] && grep -q "bad.ini:$2" "$tmp/err"; then ok "$1"; else not_ok "$1: exit $rc, $(cat "$tmp/err")"; fi
}
bad "unknown key names its line" "5: unknown key 'gama'" $'[scene]\nkind = trace\n\n[model]\ngama = 33\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0'
bad "unknown section names its header's line" "2: unknown section" $'[scene]\n[modle]\ngamma = 33'
bad "a bad kind names its line" "2: kind must be" $'[scene]\nkind = movie\n[curve a]\npe = 15'
bad "a key foreign to the kind names its line" "4: unknown key 'pe'" $'[scene]\nkind = folds\n[curve a]\npe = 15'
bad "a simulate scene: a trace key is foreign to it" "4: unknown key 'param'" $'[scene]\nkind = simulate\n[curve a]\nparam = l0'
bad "a simulate scene: its whole numbers read as such" "5: 'nodes'" $'[scene]\nkind = simulate\n[curve a]\npe = 15\nnodes = many'
bad "a simulate scene: a column series.csv does not write" "3: y = alpha: no such column" $'[scene]\nkind = simulate\ny = alpha\n[curve a]\npe = 15'
bad "a syntax error names its line" "3:" $'[scene]\nkind = trace\nthis is not ini\n[curve a]\nparam = l0'
bad "a bad value names its line and the option" "7: --gamma: must be a number > 0" \
  $'[scene]\nkind = trace\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0\ngamma = -3'
bad "a non-number names its line" "5: 'from' needs a number" $'[scene]\nkind = trace\n[curve a]\nparam = delta0\nfrom = minus one\nto = 0'
# the first error is the one told, with its own line; long lines, ':' and
# form feeds keep their line numbers; repeats and unknown columns are named
bad "the first of two errors, its line and its text" "3: unknown key 'gama'" $'[scene]\n[model]\ngama = 33\nbeta = 2'
bad "a 300-character line is one line (an error on the next names line 3)" "3: unknown key 'gama'" \
  "$(printf '[model]\n; %300s\ngama = 33\n' x)"
bad "a line over 64 KiB is refused, naming it" "2: line longer than" "$(printf '[model]\n;%70000s\n' x)"
bad "key : value names its own line" "4: --gamma" $'[scene]\nkind = trace\n[model]\ngamma : -1\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0'
bad "a form feed does not lose the line" "4: --gamma" $'[scene]\nkind = trace\n[model]\n\fgamma = -1\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0'
bad "a repeated key names both lines" "5: 'from' given twice in \[curve a\] (first at line 4)" \
  $'[scene]\nkind = trace\n[curve a]\nfrom = -0.5\nfrom = -0.4\nparam = delta0\nto = 0'
bad "a whole number out of range" "4: 'max-points' needs a whole number" \
  $'[scene]\nkind = trace\n[curve a]\nmax-points = 1e999\nparam = delta0\nfrom = -0.5\nto = 0'
bad "an unknown plot column, before any curve is computed, with the columns there are" \
  "3: y = p_e: no such column in a trace scene's branch.csv; its columns: branch, delta0, pe" \
  $'[scene]\nkind = trace\ny = p_e\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0'
bad "no curve: the sections there are" " no \[curve NAME\] section (its sections: \[scene\], \[model\])" $'[scene]\nkind = trace\n[model]\ngamma = 33'
bad "an empty unknown section" "2: unknown section \[modle\]" $'[scene]\n[modle]\n[curve a]\npe = 1'
bad "an empty curve" "3: \[curve a\] is empty" $'[scene]\nkind = shapes\n[curve a]\n[curve b]\npe = 15'
bad "a bad legend place" "3: legend must be" $'[scene]\nkind = shapes\nlegend = middle\n[curve a]\npe = 15'
bad "stability takes true or false" "3: stability must be true or false" $'[scene]\nkind = trace\nstability = maybe\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0'
bad "a stability column without stability = true" "4: y = max_re: no such column" $'[scene]\nkind = trace\nx = delta0\ny = max_re\n[curve a]\nparam = delta0\nfrom = -0.5\nto = 0'

# stability = true: the curves traced with --stability, the figure dashed where unstable
printf '[scene]\nkind = trace\nstability = true\n[curve two-loop]\nparam = pe\nfrom = 4.1\nto = 9\ndelta0-guess = -0.07\n' >"$tmp/stab.ini"
"$balloon" batch --out "$tmp/stabout" "$tmp/stab.ini" >/dev/null 2>"$tmp/err"
check "a stability = true scene: its curve has the stability columns and changes, and a figure" \
  python3 -c "
import csv, json, os
d = '$tmp/stabout/stab'
rows = list(csv.DictReader(open(d + '/curves/two-loop/branch.csv')))
assert {'stable', 'unstable_count', 'max_re', 'omega'} <= set(rows[0]), rows[0]
sp = json.load(open(d + '/curves/two-loop/special.json'))
assert [p['kind'] for p in sp if p['type'] == 'stability_change'] == ['krein', 'real'], sp
assert os.path.getsize(d + '/figure.png') > 0"
"$balloon" batch --no-stability --out "$tmp/stabout2" "$tmp/stab.ini" >/dev/null 2>"$tmp/err"
check "batch --no-stability: the same scene's curve without them" \
  python3 -c "
import csv
rows = list(csv.DictReader(open('$tmp/stabout2/stab/curves/two-loop/branch.csv')))
assert 'stable' not in rows[0], rows[0]"

# a value only the command can judge fails its curve, naming the curve's line
printf '[scene]\nkind = trace\n[curve a]\nparam = delta0\nfrom = -0.5\nto = -0.5\n' >"$tmp/same.ini"
"$balloon" batch --out "$tmp/same" "$tmp/same.ini" >/dev/null 2>"$tmp/err"
check "a curve its command refuses names the scene's line and the command's message" \
  grep -q 'same.ini:3: \[curve a\].*differ' "$tmp/err"

# --scene for solve and trace; the command line overrides the scene
"$balloon" solve --scene "$scenes/pe18-r.ini" --curve left-b0 >"$tmp/s.json" 2>"$tmp/err"
check "solve --scene takes the curve's options" test "$(json "$tmp/s.json" "d['pe']")" = 18.0
"$balloon" solve --scene "$scenes/pe18-r.ini" --curve left-b0 --pe 17 >"$tmp/s.json" 2>"$tmp/err"
check "options on the command line override the scene" test "$(json "$tmp/s.json" "d['pe']")" = 17.0
"$balloon" trace --scene "$scenes/drag-b0.75.ini" --to -0.6 --out "$tmp/tr" >/dev/null 2>"$tmp/err"
check "trace --scene runs the first curve to an overridden end" \
  python3 -c "import sys; v=float(open(sys.argv[1]).read().split()[-1].split(',')[1]); sys.exit(abs(v + 0.6) > 1e-9)" "$tmp/tr/branch.csv"
printf '[scene]\nkind = trace\n[model]\neyelet-radius = 0\n[curve a]\nparam = l0\nfrom = 3\nto = 9.9\nswitch = false\n' >"$tmp/noswitch.ini"
"$balloon" trace --scene "$tmp/noswitch.ini" --out "$tmp/nosw" >/dev/null 2>"$tmp/err"
check "trace --scene with switch = false does not switch branches (one branch only)" \
  python3 -c "import csv, sys; sys.exit(any(r['branch'] != '0' for r in csv.DictReader(open('$tmp/nosw/branch.csv'))))"
printf '[scene]\nkind = shapes\n[model]\ngamma = fast\n[curve a]\npe = 15\n' >"$tmp/malformed.ini"
"$balloon" solve --scene "$tmp/malformed.ini" --delta0 -0.5 >"$tmp/out2" 2>"$tmp/err"
rc=$?
check "solve --scene with a bad value: exit 2, one line naming file, line and option, nothing on stdout" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'malformed.ini:4: --gamma' '$tmp/err' && [[ \$(wc -l <'$tmp/err') -eq 1 ]] && [[ ! -s '$tmp/out2' ]]"

tap_done
