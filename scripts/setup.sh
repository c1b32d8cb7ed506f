#!/usr/bin/env bash
# Sets up a fresh checkout: npm packages, and the Python training environment in .venv.
# Safe to run again; each step is skipped when already current.
set -euo pipefail
cd "$(dirname "$0")/.."

log() { printf '\n== %s\n' "$*"; }

log "npm packages"
npm ci --no-audit --no-fund

log "Python training environment (.venv, pinned in training/pyproject.toml)"
PYTHON=${PYTHON:-python3.11}
command -v "$PYTHON" >/dev/null || PYTHON=python3
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -e 'training[test]'
.venv/bin/python -c 'import torch, onnx, onnxruntime, scipy; print("torch", torch.__version__, "onnxruntime", onnxruntime.__version__)'

log "Chromium for the browser tests (Debian's package; no test tool downloads a browser)"
if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  else
    echo "chromium is not installed; the browser tests will skip (install Debian's chromium to run them)"
  fi
fi
command -v chromium >/dev/null 2>&1 && chromium --version || true

log "The demo build (dist/web), which the browser tests serve"
bash scripts/build.sh web

log "The package build (dist/lib), which the package's tests pack"
bash scripts/build.sh lib
