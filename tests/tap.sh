# tap.sh — what the shell tests share, sourced by each: a temporary folder
# removed on exit, and TAP output, a line per check (ok / not_ok / check),
# closed by tap_done with the plan and the exit status.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0
fails=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
not_ok() { n=$((n + 1)); fails=$((fails + 1)); echo "not ok $n - $1"; }
# check DESC COMMAND...: ok when COMMAND succeeds
check() { local d=$1; shift; if "$@"; then ok "$d"; else not_ok "$d"; fi; }
tap_done() { echo "1..$n"; [[ $fails -eq 0 ]]; }
