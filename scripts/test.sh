#!/usr/bin/env bash
# Runs every check: lint (eslint, prettier, ruff), type-check, import cycles (madge), pytest,
# the demo and library builds and vitest; then prints both runners' counts. Needs
# scripts/setup.sh to have run.
set -uo pipefail
cd "$(dirname "$0")/.."
mkdir -p test-results
status=0
step() {
  printf '\n== %s\n' "$1"
  shift
  "$@" || status=1
}

step "eslint" npx eslint .
step "prettier" npx prettier --check .
step "ruff" .venv/bin/ruff check training tests/python
step "ruff format" .venv/bin/ruff format --check training tests/python
step "tsc" npx tsc --noEmit
step "import cycles" npm run --silent cycles
step "pytest" .venv/bin/python -m pytest -c training/pyproject.toml -p no:cacheprovider \
  --junit-xml=test-results/pytest.xml tests/python
step "vite build" npx vite build --logLevel warn
step "library build" npm run --silent build:lib
step "vitest" npx vitest run --reporter=default --reporter=junit --outputFile.junit=test-results/vitest.xml

printf '\n== counts\n'
.venv/bin/python scripts/test_counts.py test-results/pytest.xml test-results/vitest.xml || status=1
exit $status
