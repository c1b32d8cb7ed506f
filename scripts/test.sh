#!/usr/bin/env bash
# Runs every check: lint (eslint, prettier, ruff), type-check, import cycles (madge), pytest,
# the demo and library builds and vitest; then prints each step's time and both runners' counts.
# Needs scripts/setup.sh to have run.
set -uo pipefail
cd "$(dirname "$0")/.."
mkdir -p test-results
status=0
times=()
step() {
  local name=$1 start=$SECONDS failed=''
  printf '\n== %s\n' "$name"
  shift
  "$@" || { status=1 && failed='  FAILED'; }
  times+=("$(printf '%5d s  %s%s' $((SECONDS - start)) "$name" "$failed")")
}

# pytest runs on one thread (tests/python/conftest.py) beside everything else, which leaves it
# the other core for most of the run; its output follows vitest's.
printf '\n== pytest (beside the other steps; its output follows vitest)\n'
(
  start=$SECONDS
  .venv/bin/python -m pytest -c training/pyproject.toml -p no:cacheprovider \
    --junit-xml=test-results/pytest.xml tests/python
  rc=$?
  echo $((SECONDS - start)) >test-results/pytest.seconds
  exit $rc
) >test-results/pytest.log 2>&1 &
pytest_pid=$!

step "eslint" npx eslint .
step "prettier" npx prettier --check .
step "ruff" .venv/bin/ruff check training tests/python
step "ruff format" .venv/bin/ruff format --check training tests/python
step "tsc" npx tsc --noEmit
step "import cycles" npm run --silent cycles
# Each build is skipped where scripts/setup.sh (or an earlier run) built it from this checkout as it is.
step "vite build" bash scripts/build.sh web
step "library build" bash scripts/build.sh lib
step "vitest" npx vitest run --reporter=default --reporter=junit --outputFile.junit=test-results/vitest.xml

printf '\n== pytest\n'
failed=''
wait $pytest_pid || { status=1 && failed='  FAILED'; }
cat test-results/pytest.log
times+=("$(printf '%5d s  %s%s' "$(cat test-results/pytest.seconds 2>/dev/null || echo 0)" "pytest (beside the rest)" "$failed")")

printf '\n== time\n'
printf '%s\n' "${times[@]}"
printf '%5d s  in all\n' "$SECONDS"

printf '\n== counts\n'
.venv/bin/python scripts/test_counts.py test-results/pytest.xml test-results/vitest.xml || status=1
exit $status
