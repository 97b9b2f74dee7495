#!/usr/bin/env bash
# test_mpi.sh — `balloon batch` under `mpirun -n 2`: the ranks share the
# curves, rank 0 draws and writes run.json, and the result is the one a
# single process gives. TAP. Needs a balloon built with -Dmpi=enabled.
set -u
balloon=$1
scenes=$2
source "$(dirname "$0")/tap.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
mpirun -n 2 --oversubscribe "$balloon" batch --rtol 1e-5 --jobs 1 --out "$tmp/mpi" \
  "$scenes/drag-b0.75.ini" "$scenes/pe18-r.ini" >"$tmp/log" 2>&1
check "mpirun -n 2 balloon batch exits 0" test $? -eq 0
for s in drag-b0.75 pe18-r; do
  check "$s: picture and run.json from rank 0" test -s "$tmp/mpi/$s/figure.png" -a -s "$tmp/mpi/$s/run.json"
done
check "run.json has every curve's time and rank, both ranks' among them" python3 -c "
import json
cs = [c for s in ('drag-b0.75', 'pe18-r') for c in json.load(open('$tmp/mpi/' + s + '/run.json'))['curves']]
assert all(c['seconds'] > 0 and not c['skipped'] for c in cs), cs
assert {c['rank'] for c in cs} == {0, 1}, [c['rank'] for c in cs]"
"$balloon" batch --rtol 1e-5 --jobs 1 --out "$tmp/one" "$scenes/drag-b0.75.ini" >/dev/null 2>&1
check "the curves equal a single process's" cmp -s "$tmp/mpi/drag-b0.75/curves/gamma50/special.json" \
  "$tmp/one/drag-b0.75/curves/gamma50/special.json"
tap_done
