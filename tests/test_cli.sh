#!/usr/bin/env bash
# test_cli.sh — `balloon solve` end to end: a good solve prints one JSON
# object and exits 0; bad input and failed solves print one line on
# stderr naming the cause, nothing on stdout, and exit non-zero.
set -u
balloon=$1
source "$(dirname "$0")/tap.sh"

# expect_fail CODE PATTERN ARGS...: exit CODE, empty stdout, stderr matching PATTERN
expect_fail() {
  local code=$1 pattern=$2
  shift 2
  "$balloon" solve "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne $code || -s $tmp/out ]] || ! grep -q -- "$pattern" "$tmp/err" \
     || [[ $(wc -l <"$tmp/err") -ne 1 ]]; then
    not_ok "solve $* -> exit $rc, stdout $(wc -c <"$tmp/out") bytes, stderr: $(cat "$tmp/err")"
  else
    ok "solve $*: exit $code, '$pattern'"
  fi
}

expect_fail 2 '--gamma' --gamma 0 --delta0 -0.5
expect_fail 2 '--gamma' --gamma -3 --delta0 -0.5
expect_fail 2 '--h' --h 0 --delta0 -0.5
expect_fail 2 '--dn' --dn -1 --delta0 -0.5
expect_fail 2 '--b' --b -0.1 --delta0 -0.5
expect_fail 2 '--Lambda' --Lambda 0.5 --delta0 -0.5
expect_fail 2 '--Lambda' --Lambda sometimes --delta0 -0.5
expect_fail 2 '--delta0' --delta0 1
expect_fail 2 '--delta0' --delta0 1.5
expect_fail 2 '--delta0' --delta0 abc
expect_fail 2 '--gamma' --gamma 33x --delta0 -0.5
expect_fail 2 '--gamma' --gamma nan --delta0 -0.5
expect_fail 2 '--pe' --pe 0
expect_fail 2 '--rtol' --rtol 0 --delta0 -0.5
expect_fail 2 'unknown option' --frobnicate --delta0 -0.5
expect_fail 2 'needs a value' --delta0
expect_fail 2 'nothing to solve' --gamma 33
expect_fail 2 'only one of' --delta0 -0.5 --pe 15
expect_fail 2 '--all lists' --guess /dev/null --all
expect_fail 2 'planar model has no drag' --model planar --dn 1 --delta0 -0.5
expect_fail 2 '--guess' --guess "$tmp/missing.json" --delta0 -0.5
echo '{"pe": 15, "alpha": "x"}' >"$tmp/bad.json"
expect_fail 2 'alpha' --guess "$tmp/bad.json"
# a target past the single-loop family's end: no number may be printed
expect_fail 3 'unbounded tension' --delta0 0.3
expect_fail 3 'the first integral needs p_e >= 0.49' --pe 0.01 --l0-max 5
expect_fail 4 '--shape' --delta0 -0.5 --shape "$tmp/no/such/dir/shape.csv"
expect_fail 2 '--crossings' --delta0 -0.5 --crossings 1
expect_fail 2 '--accuracy' --delta0 -0.5 --accuracy extreme
expect_fail 3 'axis crossings' --pe 15 --crossings 9 --l0-max 12
expect_fail 2 '--shooting' --delta0 -0.5 --shooting double
expect_fail 2 '--segments' --delta0 -0.5 --shooting multiple --segments 1
expect_fail 2 '--segments' --delta0 -0.5 --shooting multiple --segments 1000
expect_fail 2 '--max-growth' --delta0 -0.5 --shooting auto --max-growth 0
expect_fail 2 '--clock' --delta0 -0.5 --clock tau
# the quadrature: drag-free only, nothing to cut into segments, its nodes in range
expect_fail 2 '--method quadrature: drag-free models only' --delta0 -0.5 --dn 1 --method quadrature
expect_fail 2 '--method quadrature: drag-free models only' --delta0 -0.5 --model drag --method quadrature
expect_fail 2 '--shooting: --method quadrature' --delta0 -0.5 --method quadrature --shooting multiple
expect_fail 2 '--segments: --method quadrature' --delta0 -0.5 --method quadrature --segments 8
expect_fail 2 '--quadrature-nodes' --delta0 -0.5 --quadrature-nodes 1
expect_fail 2 '--quadrature-nodes' --delta0 -0.5 --quadrature-nodes 129
expect_fail 2 '--method' --delta0 -0.5 --method simpson
"$balloon" solve --delta0 -0.5 >"$tmp/q1.json" 2>/dev/null
"$balloon" solve --delta0 -0.5 --dn 1 >"$tmp/q2.json" 2>/dev/null
"$balloon" solve --delta0 -0.5 --method variational >"$tmp/q3.json" 2>/dev/null
check "--method auto (the default) says in cost what it chose: the quadrature without drag, shooting with it; --method variational shoots" \
  python3 -c "
import json; a, b, c = (json.load(open('$tmp/q%d.json' % k)) for k in (1, 2, 3))
assert a['cost']['method'] == 'quadrature' and a['cost']['chosen'].startswith('auto') and a['cost']['sensitivities'] == 'quadrature', a['cost']
assert b['cost']['method'] == 'shooting' and b['cost']['chosen'].startswith('auto') and b['cost']['sensitivities'] == 'variational', b['cost']
assert c['cost']['method'] == 'shooting' and c['cost']['chosen'].startswith('given'), c['cost']
assert abs(a['pe'] - c['pe']) < 1e-7 * a['pe'] and abs(a['alpha'] - c['alpha']) < 1e-7, (a['pe'], c['pe'])"
"$balloon" trace --param dn --from 0 --to 1 --delta0 -0.5 --method quadrature --out "$tmp/qd" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "trace --param dn --method quadrature: refused, exit 2, naming both" \
  bash -c "[[ $rc -eq 2 ]] && grep -q -- '--param dn' '$tmp/err' && grep -q -- '--method quadrature' '$tmp/err'"
"$balloon" trace --param l0 --from 6 --to 7 --segments 8 --method quadrature --out "$tmp/qs" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "trace --segments --method quadrature: refused, exit 2" bash -c "[[ $rc -eq 2 ]] && grep -q -- '--segments' '$tmp/err'"

has_keys() {
  local f=$1 key
  shift
  for key in "$@"; do grep -q "\"$key\":" "$f" || { echo "# missing key $key"; return 1; }; done
}

# a good solve: JSON with the documented keys, and a shape file
"$balloon" solve --delta0 -0.676 --shape "$tmp/shape.csv" >"$tmp/out.json" 2>"$tmp/err"
check "solve --delta0 -0.676 --shape exits 0" test $? -eq 0
check "the JSON has every documented key" has_keys "$tmp/out.json" pe lambda_e l0 delta0 l1 delta1 \
  alpha beta r_max lambda_min lambda_max axis_crossings newton_iterations residual \
  first_integral_drift model error_estimate
check "the shape CSV has its header" test "$(head -1 "$tmp/shape.csv")" = "s,x,y,z,r,lambda,p"
check "the shape CSV has 201 rows or more" test "$(wc -l <"$tmp/shape.csv")" -ge 202
check "no temporary file is left" bash -c "! ls '$tmp' | grep -q '\.tmp\.'"
# the JSON round-trips as a guess: Newton starts converged
"$balloon" solve --guess "$tmp/out.json" >"$tmp/again.json" 2>"$tmp/err"
check "a solve's JSON is a converged guess" grep -qE '"newton_iterations": [01],' "$tmp/again.json"
# and steps to another Δ0 from it
"$balloon" solve --guess "$tmp/out.json" --delta0 -0.6 >"$tmp/step.json" 2>"$tmp/err"
check "--guess then --delta0 steps to the target" grep -qE '"delta0": -0.(6|5999999)' "$tmp/step.json"

# --all prints an array with one object per balloon, shapes FILE-K
"$balloon" solve --pe 7 --all --shape "$tmp/s.csv" >"$tmp/all.json" 2>"$tmp/err"
check "--all prints a JSON array" test "$(head -c 1 "$tmp/all.json")" = "["
check "--all writes one shape per balloon" test -f "$tmp/s-1.csv" -a -f "$tmp/s-2.csv"

# presets set the tolerances; --rtol overrides
"$balloon" solve --delta0 -0.5 --accuracy high >"$tmp/h.json" 2>/dev/null
check "--accuracy high means rtol 1e-10" grep -q '"rtol": 1e-10' "$tmp/h.json"
"$balloon" solve --delta0 -0.5 --accuracy high --rtol 1e-7 >"$tmp/h.json" 2>/dev/null
check "--rtol overrides the preset" grep -q '"rtol": 9.9999999999999995e-8' "$tmp/h.json"

# the clock is reported: tension by default; in s the same balloon to rtol
"$balloon" solve --delta0 -0.5 >"$tmp/ct.json" 2>/dev/null
"$balloon" solve --delta0 -0.5 --clock s >"$tmp/cs.json" 2>/dev/null
check "the clock is reported, tension by default; --clock s gives the same p_e to 1e-7" python3 -c "
import json; a = json.load(open('$tmp/ct.json')); b = json.load(open('$tmp/cs.json'))
assert a['cost']['clock'] == 'tension' and b['cost']['clock'] == 's', (a['cost'], b['cost'])
assert abs(a['pe'] - b['pe']) <= 1e-7 * a['pe'], (a['pe'], b['pe'])"

# the shooting is reported: single by default, multiple when asked or when auto
# finds single shooting's growth above the limit; both give the same balloon
"$balloon" solve --delta0 -0.5 >"$tmp/s1.json" 2>/dev/null
"$balloon" solve --delta0 -0.5 --shooting multiple --segments 6 >"$tmp/s6.json" 2>/dev/null
"$balloon" solve --delta0 -0.5 --shooting auto --max-growth 0.01 >"$tmp/sa.json" 2>/dev/null
check "single shooting is reported with its growth" python3 -c "
import json; d = json.load(open('$tmp/s1.json'))['shooting']
assert d['method'] == 'single' and d['segments'] == 1 and 0.1 < d['growth'] < 10, d"
check "--shooting multiple --segments 6 is reported, same p_e to 1e-6" python3 -c "
import json; a = json.load(open('$tmp/s1.json')); b = json.load(open('$tmp/s6.json'))
s = b['shooting']
assert s['method'] == 'multiple' and s['segments'] == 6 and s['reason'] == 'requested', s
assert s['continuity'] < 1e-7 and s['single_shot_residual'] < 1e-5, s
assert abs(a['pe'] - b['pe']) < 1e-6 * a['pe'], (a['pe'], b['pe'])"
check "--shooting auto switches past --max-growth and says why" python3 -c "
import json; s = json.load(open('$tmp/sa.json'))['shooting']
assert s['method'] == 'multiple' and s['segments'] >= 4 and 'growth' in s['reason'], s"

# --crossings picks the family
"$balloon" solve --pe 15 --crossings 1 >"$tmp/c1.json" 2>"$tmp/err"
check "--pe 15 --crossings 1 gives a two-loop balloon" grep -q '"axis_crossings": 1,' "$tmp/c1.json"

# an interrupted run leaves no file behind
# (a million-row shape takes over a second to write; SIGINT comes in the middle)
( cd "$tmp" && timeout -s INT 0.4 "$balloon" solve --delta0 -0.5 --shape big.csv --shape-points 1000000 >/dev/null 2>&1 )
check "an interrupted run leaves no file behind" bash -c "! ls '$tmp' | grep -q big"

# -- stability (issue 13, first step: drag-free, virgin) --------------------------------
"$balloon" stability --pe 15 --delta0-guess -0.676 --count 8 >"$tmp/st.json" 2>"$tmp/err"
check "stability --pe 15: exit 0, the published balloon stable, 8 modes each with re, im, error, kind, nodes" \
  python3 -c "
import json; j = json.load(open('$tmp/st.json'))
assert j['stable'] is True and j['unstable_count'] == 0 and len(j['eigenvalues']) == 8, j
assert abs(j['delta0'] + 0.676) < 5e-4
for e in j['eigenvalues']: assert {'re', 'im', 'error', 'kind', 'nodes'} <= set(e) and abs(e['re']) < 1e-8 and e['error'] < 1e-6, e
assert all(e['confirmed'] for e in j['eigenvalues'][:2])"
"$balloon" stability --pe 7 --delta0-guess -0.2 --count 4 >"$tmp/st2.json" 2>"$tmp/err"
check "stability between the two-loop family's folds: one real pair (a divergence, frequency 0), confirmed by shooting" \
  python3 -c "
import json; j = json.load(open('$tmp/st2.json'))
assert j['stable'] is False and j['unstable_count'] == 1 and j['frequency'] == 0.0, j
lead = max(j['eigenvalues'], key=lambda e: e['re'])
assert abs(lead['im']) < 1e-9 and abs(j['growth_rate'] - lead['re']) < 1e-15 and lead['re'] > 0.05, lead
assert lead['confirmed'] is True and lead['shooting']['re'] > 0.05 and j['unconfirmed'] == 0, lead"
"$balloon" stability --dn 1 --Lambda 2 --pe 9 --delta0-guess -0.13 --count 4 >"$tmp/st4.json" 2>"$tmp/err"
check "stability with drag (the Fig. 3 curve between its first two folds in Δ0): one real eigenvalue grows, confirmed" \
  python3 -c "
import json; j = json.load(open('$tmp/st4.json'))
assert j['stable'] is False and j['unstable_count'] == 1 and j['frequency'] == 0.0, j
lead = max(j['eigenvalues'], key=lambda e: e['re'])
assert lead['confirmed'] is True and lead['re'] > 1e-3 and j['unconfirmed'] == 0, lead"
"$balloon" stability --pe 15 --delta0-guess -0.689 --b 0.527 --count 4 >"$tmp/st5.json" 2>"$tmp/err"
check "stability of the published softened balloon (Λ = λ_e): stable, its lowest pair confirmed by shooting" \
  python3 -c "
import json; j = json.load(open('$tmp/st5.json'))
assert j['stable'] is True and all(e['confirmed'] for e in j['eigenvalues'][:2]), j"
"$balloon" trace --param pe --from 4.1 --to 9 --delta0-guess -0.07 --stability --out "$tmp/stab" >"$tmp/out" 2>"$tmp/err"
check "trace --stability on the two-loop family: the Krein collision at delta0 -0.0890694 (flutter, frequency 0.336) and the divergence at the fold in delta0, within 1e-8 of it" \
  python3 -c "
import csv, json
sp = json.load(open('$tmp/stab/special.json'))
ch = [p for p in sp if p['type'] == 'stability_change']
fold = [p for p in sp if p['type'] == 'fold' and p['parameter'] == 'delta0']
assert len(ch) == 2 and len(fold) == 1, sp
k, r = ch
assert k['kind'] == 'krein' and k['located'] and abs(k['delta0'] + 0.0890694) < 1e-6 and abs(k['frequency'] - 0.3361) < 1e-3, k
assert k['unstable_before'] == 2 and k['unstable_after'] == 0, k
assert r['kind'] == 'real' and r['located'] and abs(r['delta0'] - fold[0]['delta0']) < 1e-8 and abs(r['growth_rate']) < 1e-5, r
rows = list(csv.DictReader(open('$tmp/stab/branch.csv')))
assert rows[0]['unstable_count'] == '2' and rows[0]['stable'] == '0' and rows[-1]['unstable_count'] == '1', rows[0]
assert any(w['stable'] == '1' for w in rows), 'a stable stretch between the two'
assert json.load(open('$tmp/stab/run.json'))['stability']['rows_failed'] == 0"
"$balloon" trace --b 0.75 --dn 1 --Lambda 2 --param pe --from 1.40 --to 1.33 --start-pe 1.40 --delta0-guess 0.122 \
  --stability --out "$tmp/stab3" >"$tmp/out" 2>"$tmp/err"
check "trace --stability: three modes stabilise between two rows (drag, b = 0.75, at a fold in delta0): a Hopf pair and a real one, both located, the real one on the fold, both crossing eigenvalues refined onto the axis (|Re sigma| < 1e-10)" \
  python3 -c "
import json
sp = json.load(open('$tmp/stab3/special.json'))
ch = [p for p in sp if p['type'] == 'stability_change']
fold = [p for p in sp if p['type'] == 'fold' and p['parameter'] == 'delta0']
assert sorted(p['kind'] for p in ch) == ['hopf', 'real'] and all(p['located'] for p in ch) and len(fold) == 1, sp
r = [p for p in ch if p['kind'] == 'real'][0]
assert abs(r['delta0'] - fold[0]['delta0']) < 1e-8 and all(abs(p['growth_rate']) < 1e-10 for p in ch), ch"
# the issue's curve (Fig. 3, b = 0, the scene's rows): every change located, each crossing eigenvalue refined onto
# the axis, no two the same change, and between every two rows the changes found there account for the count's
# move exactly (a real eigenvalue one mode, a Hopf pair two); near delta0 0.1817 two pairs cross between two rows
# (frequencies 0.730 and 0.152), where a change was once missed and once reported twice.  |Re sigma| at a change is
# held to the curve's rtol 1e-8: its points, so the eigenvalues at them, are that accurate (where the 0.152 pair
# crosses slowly, Re sigma wanders by a few 1e-9 from point to point); the same curve at rtol 1e-10 below checks
# the location itself
"$balloon" trace --scene "$(dirname "$0")/../data/scenes/drag-gamma33.ini" --curve b0 --out "$tmp/stab4" >"$tmp/out" 2>"$tmp/err"
check "trace --stability on the Fig. 3 drag curve: 17 changes, all located, |Re sigma| < 1e-8 (the rtol) at each, no two alike, each count move between rows accounted for by the changes there" \
  python3 -c "
import csv, json
sp = json.load(open('$tmp/stab4/special.json'))
ch = [p for p in sp if p['type'] == 'stability_change']
assert len(ch) == 17 and all(p['located'] for p in ch) and all(abs(p['growth_rate']) < 1e-8 for p in ch), ch
for i, p in enumerate(ch):
    for q in ch[i + 1:]:
        assert not (p['kind'] == q['kind'] and abs(p['delta0'] - q['delta0']) < 1e-7 and abs(p['frequency'] - q['frequency']) < 1e-6), (p, q)
rows = [(float(r['delta0']), float(r['pe']), int(r['unstable_count'])) for r in csv.DictReader(open('$tmp/stab4/branch.csv'))]
def interval(p):   # the row interval whose segment (in delta0, p_e/20) passes nearest the change
    best, at = None, None
    for i in range(len(rows) - 1):
        (x0, y0, _), (x1, y1, _) = rows[i], rows[i + 1]
        dx, dy, px, py = x1 - x0, (y1 - y0) / 20, p['delta0'] - x0, (p['pe'] - y0) / 20
        t = max(0.0, min(1.0, (px * dx + py * dy) / (dx * dx + dy * dy)))
        d = (px - t * dx) ** 2 + (py - t * dy) ** 2
        if best is None or d < best: best, at = d, i
    return at
moved = {}
for p in ch:
    step = (1 if p['kind'] == 'real' else 2) * (1 if p['unstable_after'] > p['unstable_before'] else -1)
    moved[interval(p)] = moved.get(interval(p), 0) + step
for i in range(len(rows) - 1):
    assert moved.get(i, 0) == rows[i + 1][2] - rows[i][2], (i, rows[i], rows[i + 1], moved.get(i))
run = json.load(open('$tmp/stab4/run.json'))['stability']
assert run['count_noise'] == 0 and run['rows_failed'] == 0, run"
check "... each change with the track of its mode: from the stable first row, every mode's changes along the curve go out, back, out, … (its own growing count 0 or its kind's size between them), one kind a mode, and the modes' counts at the end add up to the last row's" \
  python3 -c "
import csv, json
ch = [p for p in json.load(open('$tmp/stab4/special.json')) if p['type'] == 'stability_change']
rows = list(csv.DictReader(open('$tmp/stab4/branch.csv')))
assert int(rows[0]['unstable_count']) == 0
assert all(p['mode'] > 0 and p['mode_shape'] in ('in-plane', 'out-of-plane', 'axial') for p in ch), ch
own, kind = {}, {}
for p in ch:   # special.json is in the order of the curve
    size = 1 if p['kind'] == 'real' else 2
    up = p['unstable_after'] > p['unstable_before']
    assert kind.setdefault(p['mode'], p['kind'] == 'real') == (p['kind'] == 'real'), (p, kind)
    own[p['mode']] = own.get(p['mode'], 0) + (size if up else -size)
    assert own[p['mode']] in (0, size), ('mode', p['mode'], 'not out and back in turn', p)
assert sum(own.values()) == int(rows[-1]['unstable_count']), (own, rows[-1]['unstable_count'])
assert sum(1 for m in own if own[m] == 0) >= 7, own   # modes that went out and came back"
"$balloon" trace --scene "$(dirname "$0")/../data/scenes/drag-gamma33.ini" --curve b0 --rtol 1e-10 --out "$tmp/stab5" \
  >"$tmp/out" 2>"$tmp/err"
check "the same curve at --rtol 1e-10: the same 17 changes, |Re sigma| < 2 rtol at each, and each of the rtol-1e-8 curve's within the error in delta0 it states of this one's" \
  python3 -c "
import json
def changes(d): return [p for p in json.load(open(d + '/special.json')) if p['type'] == 'stability_change']
coarse, fine = changes('$tmp/stab4'), changes('$tmp/stab5')
# |Re sigma| at a located change is the eigenvalue's accuracy there, about rtol (at most 1.1e-10: the
# real one at the fold delta0 0.1807468, which crosses slowly)
assert len(fine) == 17 and all(p['located'] for p in fine) and all(abs(p['growth_rate']) < 2e-10 for p in fine), fine
for p in coarse:
    q = min(fine, key=lambda q: abs(q['delta0'] - p['delta0']) + abs(q['frequency'] - p['frequency']))
    assert q['kind'] == p['kind'] and abs(q['frequency'] - p['frequency']) < 1e-6, (p, q)
    assert abs(q['delta0'] - p['delta0']) < p['error'] and q['error'] < 1e-8, (p, q)"
"$balloon" trace --param pe --from 4.1 --to 9 --delta0-guess -0.07 --stability --path-rtol 1e-6 --out "$tmp/stab2" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "trace --stability with --path-rtol: refused, exit 2, naming both" bash -c "[[ $rc -eq 2 ]] && grep -q -- '--stability' '$tmp/err' && grep -q -- '--path-rtol' '$tmp/err'"
"$balloon" stability --pe 33.3 --delta0-guess 0.495 --points 16 --tol 0 --count 4 >"$tmp/st3.json" 2>"$tmp/err"
check "stability of a tense balloon at too few --points, kept (--tol 0): not called stable, its modes counted unresolved, said" \
  bash -c "python3 -c \"import json; j = json.load(open('$tmp/st3.json')); assert j['stable'] is False and j['unresolved'] > 0, j\" && grep -q 'raise --points' '$tmp/err'"
# the README's own balloon: unresolved at 32 points, resolved by raising them (by itself), at 72
"$balloon" stability --pe 7 --delta0-guess 0.23 --b 0.527 >"$tmp/st9.json" 2>"$tmp/err"
check "stability raises its points by itself until every mode is resolved: the README's balloon stable at 72 points, no note" \
  bash -c "python3 -c \"import json; j = json.load(open('$tmp/st9.json')); assert j['stable'] is True and j['unresolved'] == 0 and j['points'] > 32, j\" && ! [[ -s '$tmp/err' ]]"
"$balloon" stability --pe 7 --delta0-guess 0.23 --b 0.527 --points-cap 32 >"$tmp/st10.json" 2>"$tmp/err"
check "stability --points-cap 32: the cap reached, the modes counted unresolved, the note names --points-cap" \
  bash -c "python3 -c \"import json; j = json.load(open('$tmp/st10.json')); assert j['stable'] is False and j['unresolved'] > 0 and j['points'] == 32, j\" && grep -q 'points-cap 32 reached' '$tmp/err'"
"$balloon" trace --param pe --from 7 --to 6.5 --delta0-guess 0.23 --b 0.527 --stability --stability-points-cap 32 \
  --out "$tmp/ucap" >/dev/null 2>"$tmp/err"
check "trace --stability-points-cap 32: the rows unresolved there said (a note naming the cap and how many), in run.json as in branch.csv (nothing was said before)" \
  python3 -c "
import csv, json, re
n = sum(int(r['unresolved']) > 0 for r in csv.DictReader(open('$tmp/ucap/branch.csv')))
st = json.load(open('$tmp/ucap/run.json'))['stability']
m = re.search(r'note: (\d+) of the (\d+) rows have modes not resolved at --stability-points-cap 32', open('$tmp/err').read())
assert n > 0 and st['rows_unresolved'] == n and st['points_cap'] == 32 and m and int(m[1]) == n, (n, st, m)"
"$balloon" stability --pe 7 --delta0-guess -0.2 --count 6 --modes "$tmp/modes.csv" >"$tmp/st6.json" 2>"$tmp/err"
check "stability --modes FILE: every mode's shape, zero at both eyelets, max |phi| = 1" \
  python3 -c "
import csv, json
rows = list(csv.DictReader(open('$tmp/modes.csv')))
j = json.load(open('$tmp/st6.json'))
assert sorted({int(r['mode']) for r in rows}) == list(range(6)), rows[0]
for k in range(6):
    m = [r for r in rows if int(r['mode']) == k]
    assert float(m[0]['s']) == 0.0 and abs(float(m[-1]['s']) - j['l0']) < 1e-12
    mod = [max(abs(float(r[c + '_re'])), abs(float(r[c + '_im']))) for r in m for c in 'xyz']
    assert max(mod[:3]) == 0.0 and max(mod[-3:]) == 0.0 and abs(max(mod) - 1.0) < 1e-12, k
    assert abs(float(m[0]['re']) - j['eigenvalues'][k]['re']) < 1e-15"
if [[ -x "$(dirname "$balloon")/balloon-plot" ]]; then
  "$balloon" stability --pe 7 --delta0-guess -0.2 --count 6 --plot "$tmp/pic" >"$tmp/st7.json" 2>"$tmp/err"
  check "stability --plot FILE: the spectrum and the leading mode, PNG and SVG, and the JSON on stdout alone" \
    bash -c "test -s '$tmp/pic-spectrum.png' -a -s '$tmp/pic-spectrum.svg' -a -s '$tmp/pic-mode.png' -a -s '$tmp/pic-mode.svg' && python3 -c \"import json; json.load(open('$tmp/st7.json'))\""
fi
"$balloon" stability --pe 7 --delta0-guess -0.2 --modes /nonexistent/dir/m.csv >/dev/null 2>"$tmp/err"
rc=$?
check "stability --modes into a folder that is not there: exit 2, naming the option" bash -c "[[ $rc -eq 2 ]] && grep -q -- '--modes' '$tmp/err'"
"$balloon" stability --dn 1 --Lambda 2 --pe 11 --delta0-guess -0.6 --count 10 --window 0.05 >"$tmp/st8.json" 2>"$tmp/err"
check "stability --window EPS: the resolved modes past the lowest K with Re > -EPS, none of them the lowest K's" \
  python3 -c "
import json; j = json.load(open('$tmp/st8.json'))
w = j['window']; low = max(abs(complex(e['re'], e['im'])) for e in j['eigenvalues'])
assert len(w) > 0 and j['window_eps'] == 0.05 and j['stable'] is True, j
assert all(e['re'] > -0.05 and e['error'] <= 1e-6 * (1 + abs(complex(e['re'], e['im']))) for e in w), w
assert all(abs(complex(e['re'], e['im'])) >= low - 1e-12 for e in w), w"
"$balloon" help stability >"$tmp/help" 2>&1
check "balloon help stability shows its options" grep -q -- '--count K' "$tmp/help"

# errors that cannot be fooled: a softened two-loop balloon (Λ = 1.3 fixed) whose stretch crosses Λ
# four times; at fixed floors its softened pieces sat at 8 intervals at N and 1.5 N alike, and the
# estimate (6e-8) missed a quartet 2.5e-4 off.  Converged (N = 108, 162, 243 agree to 1e-8):
# 0.01403894 ± 0.4902731i; the family's Krein change at delta0 0.349928537
"$balloon" stability --b 0.527 --Lambda 1.3 --pe 15 --delta0-guess 0.4162 --count 4 >"$tmp/st11.json" 2>"$tmp/err"
check "stability of the Lambda 1.3 balloon: its flutter quartet within its stated error of the converged one" \
  python3 -c "
import json; j = json.load(open('$tmp/st11.json'))
q = [e for e in j['eigenvalues'] if abs(e['im']) > 0.4]
assert q and j['unresolved'] == 0, j
for e in q:
    d = abs(complex(abs(e['re']), abs(e['im'])) - complex(0.01403894, 0.4902731))
    assert d <= e['error'] + 2e-8 and e['error'] < 1e-5, (e, d)"
"$balloon" trace --b 0.527 --Lambda 1.3 --start-pe 15 --delta0-guess 0.4162 --param pe --from 15 --to 8 --stability \
  --out "$tmp/l13" >/dev/null 2>&1
check "the Lambda 1.3 family's Krein change within its stated error (the discretisation's share in it) of the converged one" \
  python3 -c "
import json; c = [s for s in json.load(open('$tmp/l13/special.json')) if s['type'] == 'stability_change']
assert len(c) == 1 and c[0]['kind'] == 'krein' and c[0]['located'], c
assert abs(c[0]['delta0'] - 0.349928537) <= c[0]['error'] < 1e-6, c"

# a zero between rows that do not resolve their modes is not called located (b = 0.75: rows at the cap)
"$balloon" trace --param delta0 --from -0.8 --to 0.45 --dn 1 --Lambda 2 --b 0.75 --stability --out "$tmp/b75" >/dev/null 2>&1
check "b = 0.75 drag curve: every change called located has its nearest row resolved; the others bracketed, not dropped" \
  python3 -c "
import csv, json
rows = list(csv.DictReader(open('$tmp/b75/branch.csv')))
ch = [s for s in json.load(open('$tmp/b75/special.json')) if s['type'] == 'stability_change']
assert len(ch) == 22, len(ch)
assert all(int(rows[c['row']]['unresolved']) == 0 for c in ch if c['located']), [c for c in ch if c['located'] and int(rows[c['row']]['unresolved'])]
assert any(not c['located'] for c in ch)"

tap_done
