#!/usr/bin/env bash
# The full fuzz run over each format of the shared Mixamo files (tests/ts/fuzzReal.test.ts runs
# a smaller count in the suite): CASES mutated copies of each (default 300), their summary
# lines and each file's wall time. Exit 1 if any case is unclear or over 5 s.
#   bash scripts/fuzz_shared.sh [CASES]
set -uo pipefail
cd "$(dirname "$0")/.."
cases=${1:-300}
mixamo=${RLANIMATE_MIXAMO_DIR:-../shared/mixamo}
status=0
for f in point/pointing-b3654212.fbx wave/waving-55e2743c.glb characters/xbot-002f8d26.glb; do
  start=$SECONDS
  out=$(node bin/rlanimate.mjs fuzz "$mixamo/$f" --cases "$cases" --seed 1) || status=1
  printf '%s\n' "$out" | grep -E '^[0-9]+ mutated|^slowest|^UNCLEAR'
  echo "  ($((SECONDS - start)) s)"
done
exit $status
