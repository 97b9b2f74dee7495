#!/usr/bin/env bash
# test_simulate.sh — `balloon simulate` end to end: its files and their
# columns, a balloon at rest staying at rest, a disturbed one keeping its
# energy without drag and settling with it, a slow length ramp through the
# steady balloons, and bad input refused with exit 2 naming the option.
set -u
balloon=$1
source "$(dirname "$0")/tap.sh"

"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.01 --turns 2 --nodes 60 --out "$tmp/a" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "simulate --disturb: exit 0, series.csv (33 rows and the issue's columns), snapshots.csv, run.json; the mode is the lowest, σ ≈ ±0.5617i; without drag the energy kept to 1e-7" \
  python3 -c "
import csv, json
assert $rc == 0
rows = list(csv.DictReader(open('$tmp/a/series.csv')))
assert len(rows) == 33 and all(k in rows[0] for k in ('t', 'pe', 'r_max', 'lambda_max', 'energy', 'axis_crossings', 'distance')), rows[0]
snaps = list(csv.DictReader(open('$tmp/a/snapshots.csv')))
assert len(snaps) == 3 * 61 and set(snaps[0]) == {'t', 's', 'x', 'y', 'z', 'vx', 'vy', 'vz', 'Lambda'}, len(snaps)
r = json.load(open('$tmp/a/run.json'))
assert r['complete'] and abs(abs(r['disturbance']['mode_im']) - 0.5617) < 1e-3 and r['start']['cost']['method'] == 'quadrature', r['disturbance']
assert abs(r['energy_end'] - r['energy_start']) < 1e-7 * abs(r['energy_start']), (r['energy_start'], r['energy_end'])
assert 0.009 < float(rows[0]['distance']) < 0.011 and abs(float(rows[0]['pe']) - 15) < 0.01, rows[0]"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 1 --nodes 60 --out "$tmp/b" >/dev/null 2>&1
check "simulate without a disturbance: the discrete steady state stays at rest (distance below 1e-9 over a turn)" \
  python3 -c "
import csv
rows = list(csv.DictReader(open('$tmp/b/series.csv')))
assert max(float(r['distance']) for r in rows) < 1e-9, max(float(r['distance']) for r in rows)"
"$balloon" simulate --delta0 -0.5 --dn 1 --Lambda 2 --b 0.527 --disturb 0.01 --turns 10 --nodes 60 --out "$tmp/c" >/dev/null 2>&1
check "simulate with drag: the disturbance of a stable balloon dies away (10 turns: below a hundredth)" \
  python3 -c "
import csv, json
rows = list(csv.DictReader(open('$tmp/c/series.csv')))
r = json.load(open('$tmp/c/run.json'))
assert r['complete'] and float(rows[-1]['distance']) < 0.01 * float(rows[0]['distance']), (rows[0]['distance'], rows[-1]['distance'])"
"$balloon" simulate --ramp l0:5.9:6.1:20 --turns 22 --nodes 80 --samples 4 --out "$tmp/d" >/dev/null 2>&1
"$balloon" solve --l0 6.1 >"$tmp/d.json" 2>/dev/null
check "a slow length ramp (l0 5.9 -> 6.1 over 20 turns): it ends at the steady balloon solve finds at 6.1 (p_e to 2e-3)" \
  python3 -c "
import csv, json
rows = list(csv.DictReader(open('$tmp/d/series.csv')))
s = json.load(open('$tmp/d.json'))
assert abs(float(rows[-1]['l0']) - 6.1) < 1e-12 and abs(float(rows[-1]['pe']) - s['pe']) < 2e-3 * s['pe'], (rows[-1]['pe'], s['pe'])"

# hysteresis: the drag curve's S between its folds in Δ0 at l0 = 8.8395 and 8.8854 (γ = 33, d_n = 1,
# Λ = 2, b = 0). Ramped up from the high-tension balloon at l0 = 8.80 the string stays on its branch
# past the fold at 8.8854 and then jumps to the low-tension one; ramped down from that one at 8.95
# it jumps back only past the other fold, at 8.8395. Both end at the steady balloon solve finds at
# the end length (N = 60: to 1e-3).
drag=(--dn 1 --Lambda 2)
"$balloon" trace --param delta0 --from -0.2 --to -0.1 "${drag[@]}" --out "$tmp/s" >/dev/null 2>&1
"$balloon" solve "${drag[@]}" --l0 8.80 >"$tmp/high.json" 2>/dev/null
"$balloon" solve "${drag[@]}" --pe 5.4 --delta0-guess -0.117 >"$tmp/low0.json" 2>/dev/null
"$balloon" solve "${drag[@]}" --guess "$tmp/low0.json" --l0 8.95 >"$tmp/low.json" 2>/dev/null
"$balloon" simulate "${drag[@]}" --ramp l0:8.80:8.95:40 --turns 120 --nodes 60 --samples 4 --out "$tmp/up" >/dev/null 2>&1
"$balloon" simulate "${drag[@]}" --guess "$tmp/low.json" --ramp l0:8.95:8.80:40 --turns 120 --nodes 60 --samples 4 \
  --out "$tmp/down" >/dev/null 2>&1
check "hysteresis through the S of the drag curve: up, the jump past trace's fold at l0 8.8854 to the low-tension balloon; down, back past the fold at 8.8395; each ends at solve's balloon (p_e to 1e-3)" \
  python3 -c "
import csv, json
folds = sorted(s['l0'] for s in json.load(open('$tmp/s/special.json')) if s['type'] == 'fold' and s['parameter'] == 'delta0')
assert len(folds) == 2 and abs(folds[0] - 8.8395) < 1e-3 and abs(folds[1] - 8.8854) < 1e-3, folds
high, low = json.load(open('$tmp/high.json'))['pe'], json.load(open('$tmp/low.json'))['pe']
def run(name):
    rows = list(csv.DictReader(open('$tmp/%s/series.csv' % name)))
    pe, l0 = [float(r['pe']) for r in rows], [float(r['l0']) for r in rows]
    mid = 0.5 * (high + low)
    jump = next(l0[i] for i in range(len(rows)) if (pe[i] < mid) != (pe[0] < mid))
    return jump, pe[-1]
up_jump, up_end = run('up')
down_jump, down_end = run('down')
assert up_jump > folds[1] and down_jump < folds[0], (up_jump, down_jump, folds)
assert abs(up_end - low) < 1e-3 * low and abs(down_end - high) < 1e-3 * high, (up_end, low, down_end, high)"
# hysteresis in the eyelet height: at l0 = 8.86 the same S folds in h at 9.9138 and 10.0472. Ramped
# up from the low-tension balloon at h = 9.8 to 10.2 over 40 turns the string stays on its branch past
# the upper fold, then jumps to the high-tension balloon (losing its loop); ramped down from that one
# it jumps back only past the lower fold. Both end at solve's balloon (p_e to 1e-3).
"$balloon" trace --param h --l0 8.86 --from 10 --to 9.5 "${drag[@]}" --out "$tmp/sh" >/dev/null 2>&1
"$balloon" solve "${drag[@]}" --h 9.8 --pe 5.2 --delta0-guess -0.107 >"$tmp/hlow0.json" 2>/dev/null
"$balloon" solve "${drag[@]}" --h 9.8 --guess "$tmp/hlow0.json" --l0 8.86 >"$tmp/hlow.json" 2>/dev/null
"$balloon" solve "${drag[@]}" --h 10.2 --l0 8.86 >"$tmp/hhigh.json" 2>/dev/null
"$balloon" simulate "${drag[@]}" --h 9.8 --guess "$tmp/hlow.json" --ramp h:9.8:10.2:40 --turns 120 --nodes 60 --samples 4 \
  --out "$tmp/hup" >/dev/null 2>&1
"$balloon" simulate "${drag[@]}" --l0 8.86 --h 10.2 --ramp h:10.2:9.8:40 --turns 120 --nodes 60 --samples 4 \
  --out "$tmp/hdown" >/dev/null 2>&1
check "hysteresis in the eyelet height (l0 = 8.86): up, the jump past trace's fold in h at 10.0472 and the loop lost past it; down, back only past the fold at 9.9138, the loop regained below it; each ends at solve's balloon (p_e to 1e-3)" \
  python3 -c "
import csv, json
folds = sorted(s['h'] for s in json.load(open('$tmp/sh/special.json')) if s['type'] == 'fold' and s['parameter'] == 'h')
assert len(folds) == 2 and abs(folds[0] - 9.9138) < 1e-3 and abs(folds[1] - 10.0472) < 1e-3, folds
low, high = json.load(open('$tmp/hlow.json')), json.load(open('$tmp/hhigh.json'))
assert abs(low['l0'] - 8.86) < 1e-9 and abs(high['l0'] - 8.86) < 1e-9 and low['pe'] < 6 < 10 < high['pe'], (low['pe'], high['pe'])
mid = 0.5 * (low['pe'] + high['pe'])
def run(name, before, after):
    rows = list(csv.DictReader(open('$tmp/%s/series.csv' % name)))
    pe, h = [float(r['pe']) for r in rows], [float(r['h']) for r in rows]
    jump = next(h[i] for i in range(len(rows)) if (pe[i] < mid) != (pe[0] < mid))
    ev = [e for e in csv.DictReader(open('$tmp/%s/events.csv' % name)) if e['kind'] == 'loops']
    assert len(ev) == 1 and ev[0]['located'] == '1', ev
    assert (int(ev[0]['axis_crossings_before']), int(ev[0]['axis_crossings_after'])) == (before, after), ev
    t = float(ev[0]['t'])
    h_event = next(h[i] for i in range(len(rows)) if float(rows[i]['t']) >= t)
    return jump, h_event, pe[-1]
up_jump, up_event, up_end = run('hup', 1, 0)
down_jump, down_event, down_end = run('hdown', 0, 1)
assert up_jump > folds[1] and up_event > folds[1] and down_jump < folds[0] and down_event < folds[0], (up_jump, up_event, down_jump, down_event)
assert abs(up_end - high['pe']) < 1e-3 * high['pe'] and abs(down_end - low['pe']) < 1e-3 * low['pe'], (up_end, down_end)"
check "events located in time on the hysteresis loop: up, the loop count 0 -> 1, down, 1 -> 0, each located (events.csv, run.json) inside the two rows of series.csv between which the count changes" \
  python3 -c "
import csv, json
for name, before, after in (('up', 0, 1), ('down', 1, 0)):
    rows = list(csv.DictReader(open('$tmp/%s/series.csv' % name)))
    ev = [e for e in csv.DictReader(open('$tmp/%s/events.csv' % name)) if e['kind'] == 'loops']
    js = json.load(open('$tmp/%s/run.json' % name))['events']
    assert len(ev) == 1 and len(js) == 1 and js[0]['located'] and ev[0]['located'] == '1', (ev, js)
    e = ev[0]
    assert int(e['axis_crossings_before']) == before and int(e['axis_crossings_after']) == after, e
    t = float(e['t'])
    assert abs(js[0]['t'] - t) < 1e-12 * t
    k = next(i for i in range(1, len(rows)) if rows[i]['axis_crossings'] != rows[i - 1]['axis_crossings'])
    assert float(rows[k - 1]['t']) < t <= float(rows[k]['t']), (rows[k - 1]['t'], t, rows[k]['t'])"
"$balloon" simulate "${drag[@]}" --ramp l0:8.80:8.95:40 --turns 120 --nodes 60 --samples 4 --no-events --out "$tmp/upn" \
  >/dev/null 2>&1
check "simulate --no-events: the same series to the last digit, no events.csv, the loop-count change to its row (located false)" \
  python3 -c "
import json, os
assert open('$tmp/up/series.csv').read() == open('$tmp/upn/series.csv').read()
assert not os.path.exists('$tmp/upn/events.csv')
js = json.load(open('$tmp/upn/run.json'))
assert len(js['events']) == 1 and not js['events'][0]['located'] and 'axis_passages' not in js, js['events']"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.02 --turns 1 --nodes 40 --samples 4 --snapshots 2 \
  --frames --out "$tmp/f" >/dev/null 2>"$tmp/ferr"
rc=$?
check "simulate --frames: exit 0, quiet, three frames (every snapshot) from the side and from above, PNG and SVG, their CSV" \
  bash -c "[[ $rc -eq 0 && ! -s '$tmp/ferr' ]] && for k in 0000 0001 0002; do for v in side top; do [[ -s '$tmp/f/frames/'\$v-\$k.png && -s '$tmp/f/frames/'\$v-\$k.svg ]] || exit 1; done; [[ -s '$tmp/f/frames/frame-'\$k.csv ]] || exit 1; done; [[ ! -e '$tmp/f/frames/frame-0003.csv' ]]"
# a given shape: out of the plane and in it, over the string (s past l0 a little), scaled to A
python3 -c "
import math
l0 = 5.97
print('s, dy, dx')
for k in range(101):
    s = l0 * k / 100
    print('%.10g, %.10g, %.10g' % (s, math.sin(math.pi * s / l0), 0.2 * math.sin(2 * math.pi * s / l0)))" >"$tmp/shape.csv"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.01 --disturb-shape "$tmp/shape.csv" --turns 2 --nodes 60 \
  --out "$tmp/ds" >/dev/null 2>"$tmp/dserr"
rc=$?
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.01 --disturb-mode 2 --turns 1 --nodes 60 --out "$tmp/dm" \
  >/dev/null 2>&1
check "simulate --disturb-shape: the given shape at the nodes, its largest displacement A = 0.01 (the distance at t = 0), out of the plane; the energy kept; run.json names it; --disturb-mode 2: the next mode up (σ ≠ the lowest's)" \
  bash -c "[[ $rc -eq 0 && ! -s '$tmp/dserr' ]] && python3 -c \"
import csv, json
rows = list(csv.DictReader(open('$tmp/ds/series.csv')))
assert abs(float(rows[0]['distance']) - 0.01) < 1e-12, rows[0]['distance']
e = [float(r['energy']) for r in rows]
assert max(abs(x - e[0]) for x in e) < 1e-5 * abs(e[0]) and float(rows[-1]['distance']) > 1e-3
d = json.load(open('$tmp/ds/run.json'))['disturbance']
assert d['shape'].endswith('shape.csv') and d['shape_points'] == 101 and d['amplitude'] == 0.01, d
m = json.load(open('$tmp/dm/run.json'))['disturbance']
assert m['mode'] == 2 and abs(abs(m['mode_im']) - 0.5616538) > 1e-3, m
\""
printf 's,dq\n0,1\n' >"$tmp/bad1.csv"
printf 's,dy\n0,1\n3,2\n3,2\n' >"$tmp/bad2.csv"
printf 's,dy\n0,1\n1,2\n' >"$tmp/bad3.csv"
printf 's,dy\n0,1\n8,abc\n' >"$tmp/bad4.csv"
# COMMAND refuses the arguments: exit 2, its message matching PATTERN
expect_refusal() {
  local command=$1 pattern=$2
  shift 2
  "$balloon" "$command" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -eq 2 ]] && grep -q -- "$pattern" "$tmp/err"; then ok "$command $*: exit 2, '$pattern'"
  else not_ok "$command $* -> exit $rc: $(cat "$tmp/err")"; fi
}
gifinfo=$(dirname "$0")/gifinfo.py
"$balloon" simulate --pe 15 --delta0-guess -0.676 --disturb 0.02 --turns 1 --nodes 40 --samples 4 --snapshots 2 \
  --animate --out "$tmp/an" >/dev/null 2>"$tmp/anerr"
rc=$?
check "simulate --animate: exit 0, quiet, animation.gif (read by the test's own decoder): GIF89a, looping for ever, three frames (every snapshot) of 0.1 s, the side and top views side by side (650 pixels high), every pixel of the plot palette or a tint of its colour (antialiased), the string (blue) and the axes (black) in each; the frames' CSV, no per-frame pictures" \
  bash -c "[[ $rc -eq 0 && ! -s '$tmp/anerr' ]] && python3 '$gifinfo' '$tmp/an/animation.gif' >'$tmp/an.json' && python3 -c \"
import json, glob
g = json.load(open('$tmp/an.json'))
assert g['version'] == 'GIF89a' and g['loop'] == 0 and g['height'] == 650 and 700 < g['width'] < 1800, (g['version'], g['loop'], g['width'])
assert g['palette'][:3] == [[255, 255, 255], [0, 0, 0], [31, 119, 180]], g['palette'][:3]
assert len(g['frames']) == 3, len(g['frames'])
for f in g['frames']:
    assert f['delay'] == 10 and (f['w'], f['h']) == (g['width'], g['height']), f
    c = {int(k): v for k, v in f['colours'].items()}
    # the plot's colours and their tints toward white (cairo's antialiased edges): index 10 + 24 (c - 1) + t - 1
    tint = lambda base: {base} | set(range(10 + 24 * (base - 1), 10 + 24 * base))
    # (an edge of blue over the grey grid may land nearest a tint of another colour: a handful of pixels)
    assert sum(v for k, v in c.items() if k not in {0} | tint(1) | tint(2) | tint(9)) < 100, c
    assert sum(c.get(k, 0) for k in tint(2)) > 200 and sum(c.get(k, 0) for k in tint(1)) > 1000, c
assert sorted(glob.glob('$tmp/an/frames/*')) == ['$tmp/an/frames/frame-%04d.csv' % k for k in range(3)]
\""
# a string that leaves its plane by a hair (a drag-free ramp: the Coriolis force): its view from above magnified
"$balloon" simulate --ramp h:10:10.5:1 --pe 15 --delta0-guess -0.676 --turns 1 --nodes 30 --snapshots 8 --animate \
  --out "$tmp/thin" >/dev/null 2>"$tmp/thinerr"
rc=$?
check "simulate --animate of a nearly planar motion: exit 0, two views, the top one magnified in y (plot --aspect2 auto)" \
  bash -c "[[ $rc -eq 0 && ! -s '$tmp/thinerr' ]] && python3 '$gifinfo' '$tmp/thin/animation.gif' >'$tmp/thin.json' && python3 -c \"
import json
g = json.load(open('$tmp/thin.json'))
assert len(g['frames']) == 3 and g['width'] > 900, (len(g['frames']), g['width'])
\""
expect_refusal plot '--aspect2' --aspect2 auto --x x --y z --out "$tmp/g" "$tmp/an/frames/frame-0000.csv"
expect_refusal plot '--markers' --gif --markers --x x --y z --out "$tmp/g" "$tmp/an/frames/frame-0000.csv"
expect_refusal plot '--x2 and --y2' --gif --x x --y z --x2 x --out "$tmp/g" "$tmp/an/frames/frame-0000.csv"
expect_refusal plot '--x2' --x x --y z --x2 x --y2 y --out "$tmp/g" "$tmp/an/frames/frame-0000.csv"
expect_refusal plot '--delay' --gif --delay 0 --x x --y z --out "$tmp/g" "$tmp/an/frames/frame-0000.csv"
"$balloon" simulate --pe 15 --delta0-guess -0.676 --turns 200 --samples 16 --snapshots 1 --animate --out "$tmp/big" \
  >/dev/null 2>"$tmp/err"
rc=$?
check "simulate --animate with 3200 snapshots: exit 2 before integrating, naming --animate and --snapshots, nothing written" \
  bash -c "[[ $rc -eq 2 ]] && grep -q -- '--animate' '$tmp/err' && grep -q -- '--snapshots' '$tmp/err' && [[ ! -e '$tmp/big/series.csv' ]]"
"$balloon" simulate --pe 15 --delta0-guess -0.68 --b 0.527 --Lambda 1.7 --ramp h:10:10.4:6 --turns 8 --nodes 60 \
  --samples 4 --history --out "$tmp/hist" >/dev/null 2>&1
"$balloon" simulate --pe 15 --delta0-guess -0.689 --b 0.527 --turns 1 --out "$tmp/eyelet" >/dev/null 2>"$tmp/eerr"
rc=$?
check "simulate --history: Lambda_max follows the largest stretch seen and never falls, the front over the string, snapshots.csv's Lambda at or above each element's stretch; with Λ = λ_e: exit 0, Λ the discrete string's eyelet stretch (within 1e-4 of the shot's λ_e), the balloon at rest over a turn" \
  bash -c "python3 -c \"
import csv, json
rows = list(csv.DictReader(open('$tmp/hist/series.csv')))
L = [float(r['Lambda_max']) for r in rows]
assert L[0] == 1.7 and all(b >= a for a, b in zip(L, L[1:])) and L[-1] >= max(float(r['lambda_max']) for r in rows) - 1e-12
assert float(rows[-1]['front']) > 5.9, rows[-1]
snaps = list(csv.DictReader(open('$tmp/hist/snapshots.csv')))
last = [r for r in snaps if r['t'] == snaps[-1]['t']]
for a, b in zip(last, last[1:]):   # each element's Λ at or above its stretch, from the snapshot's positions
    d = sum((float(b[c]) - float(a[c])) ** 2 for c in 'xyz') ** 0.5 / (float(b['s']) - float(a['s']))
    assert float(b['Lambda']) >= 1.7 and float(b['Lambda']) >= d * (1 - 1e-12), (b['s'], b['Lambda'], d)
assert max(float(r['Lambda']) for r in last) == L[-1]
j = json.load(open('$tmp/eyelet/run.json'))
L, le = j['Lambda'], j['start']['lambda_e']
rows = list(csv.DictReader(open('$tmp/eyelet/series.csv')))
assert L != le and abs(L - le) < 1e-4 and abs(float(rows[0]['Lambda_max']) - L) < 1e-15, (L, le)
assert max(float(r['distance']) for r in rows) < 1e-6, [r['distance'] for r in rows]
\" && [[ $rc -eq 0 ]]"

expect_refusal simulate '--ramp' --ramp x:1:2:3 --out "$tmp/e"
expect_refusal simulate '--ramp' --ramp h:1:2 --delta0 -0.5 --out "$tmp/e"
expect_refusal simulate 'the balloon found has l0' --ramp l0:6:7:3 --pe 15 --out "$tmp/e"
expect_refusal simulate '--nodes' --delta0 -0.5 --nodes 2 --out "$tmp/e"
expect_refusal simulate '--solver' --delta0 -0.5 --solver lu --out "$tmp/e"
expect_refusal simulate 'exactly one of' --out "$tmp/e"
expect_refusal simulate '--turns' --delta0 -0.5 --turns 0 --out "$tmp/e"
expect_refusal simulate "line 1: column 'dq'" --pe 15 --disturb 0.01 --disturb-shape "$tmp/bad1.csv" --out "$tmp/e"
expect_refusal simulate 'line 4: s = 3 does not increase' --pe 15 --disturb 0.01 --disturb-shape "$tmp/bad2.csv" --out "$tmp/e"
expect_refusal simulate 'not over the string' --pe 15 --delta0-guess -0.676 --disturb 0.01 --disturb-shape "$tmp/bad3.csv" --out "$tmp/e"
expect_refusal simulate "line 3: field 2 (dy): 'abc'" --pe 15 --disturb 0.01 --disturb-shape "$tmp/bad4.csv" --out "$tmp/e"
expect_refusal simulate 'cannot read' --pe 15 --disturb 0.01 --disturb-shape "$tmp/none.csv" --out "$tmp/e"
expect_refusal simulate 'give the amplitude' --pe 15 --disturb-shape "$tmp/shape.csv" --out "$tmp/e"
expect_refusal simulate 'not both' --pe 15 --disturb 0.01 --disturb-shape "$tmp/shape.csv" --disturb-mode 1 --out "$tmp/e"
expect_refusal simulate '--disturb-mode' --pe 15 --disturb 0.01 --disturb-mode 8 --out "$tmp/e"
touch "$tmp/file"
"$balloon" simulate --delta0 -0.5 --out "$tmp/file" >/dev/null 2>"$tmp/err"
rc=$?
check "simulate --out onto a file: exit 4, naming it" bash -c "[[ $rc -eq 4 ]] && grep -q -- '--out' '$tmp/err'"

tap_done
