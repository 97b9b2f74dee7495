#!/usr/bin/env bash
# test_trace_object.sh — the library's trace object with NULL options is
# `balloon trace` with its defaults: examples/balloon_fig3 (the Fig. 3 drag
# curve with stability, by balloon_trace_run) prints the same folds and
# stability changes, to the last bit, as the command line's special.json.
#   tests/test_trace_object.sh BALLOON EXAMPLE_FIG3
set -u
balloon=$1
example=$2
source "$(dirname "$0")/tap.sh"
"$example" >"$tmp/example.out" 2>"$tmp/example.err"
check "examples/balloon_fig3 runs and checks its numbers" test $? -eq 0
"$balloon" trace --param delta0 --from -0.8 --to 0.45 --dn 1 --Lambda 2 --stability --out "$tmp/t" \
  >"$tmp/trace.out" 2>"$tmp/trace.err"
check "balloon trace on the same curve" test $? -eq 0
check "the example's special points are special.json's (type, kind, delta0, p_e, error, counts, frequency), row count and end" \
  python3 - "$tmp/example.out" "$tmp/t/special.json" "$tmp/t/run.json" <<'PY'
import json, sys
tail = json.load(open(sys.argv[1]))
ex = tail["special"]
sp = json.load(open(sys.argv[2]))
run = json.load(open(sys.argv[3]))
assert len(ex) == len(sp), (len(ex), len(sp))
for a, b in zip(ex, sp):
    assert a["type"] == b["type"] and a["delta0"] == b["delta0"] and a["pe"] == b["pe"], (a, b)
    assert abs(a["error"] - b["error"]) <= 5e-3 * b["error"], (a, b)   # printed to 3 digits
    if b["type"] == "stability_change":
        assert a["kind"] == b["kind"] and a["unstable"] == [b["unstable_before"], b["unstable_after"]], (a, b)
        assert a["frequency"] == b["frequency"], (a, b)
    else:
        assert a["parameter"] == b["parameter"], (a, b)
assert tail["rows"] == run["points"] and tail["end"] == run["end"], (tail, run)
assert tail["changes"] == sum(b["type"] == "stability_change" for b in sp) > 0
PY
tap_done
