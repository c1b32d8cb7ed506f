#!/usr/bin/env bash
# Builds the demo (dist/web) or the package (dist/lib), unless this script built it last from the
# same checkout: scripts/setup.sh builds both and CI's npm test follows it, which then reuses
# them instead of building each twice. "The same" is every file git tracks or would track
# (untracked and not ignored), Node's version, and the build's own output as it was written.
# Run: bash scripts/build.sh web|lib
set -euo pipefail
cd "$(dirname "$0")/.."

case ${1:-} in
  web) out=dist/web build=(npx vite build --logLevel warn) ;;
  lib) out=dist/lib build=(npm run --silent build:lib) ;;
  *)
    echo "usage: bash scripts/build.sh web|lib (got '${1:-}')" >&2
    exit 2
    ;;
esac
stamp=dist/.built-$1.sha256

# What the build reads, hashed; empty outside a git checkout, which then always builds.
inputs() {
  git rev-parse --is-inside-work-tree >/dev/null 2>&1 || return 0
  {
    node --version
    # A tracked file deleted from the work tree has no line: its absence changes the hash.
    git ls-files -z --cached --others --exclude-standard | xargs -0 -r sha256sum -- 2>/dev/null || true
  } | sha256sum | cut -d' ' -f1
}
# What the build wrote, hashed: a build run by other means since then does not match.
outputs() {
  [ -d "$out" ] || return 0
  find "$out" -type f -print0 | sort -z | xargs -0 -r sha256sum -- | sha256sum | cut -d' ' -f1
}

from=$(inputs)
if [ -n "$from" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$from $(outputs)" ]; then
  echo "$out is current: built by scripts/build.sh from this checkout as it is now"
  exit 0
fi
rm -f "$stamp"
echo "building $out: ${build[*]}"
"${build[@]}"
[ -z "$from" ] || echo "$from $(outputs)" >"$stamp"
