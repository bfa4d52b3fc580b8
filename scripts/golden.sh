#!/usr/bin/env bash
# Regenerate crates/herringbone/tests/golden/ from a herringbone binary:
#   scripts/golden.sh [BINARY]      (default: cargo's release build)
# Only do this when a change of numbers is intended and documented
# (docs/validation.md); the golden test exists to catch the unintended ones.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-}
if [ -z "$bin" ]; then cargo build --release -q; bin=target/release/herringbone; fi
out=crates/herringbone/tests/golden
for f in examples/*.toml examples/housing/*.toml; do
  n=$(basename "$f" .toml)
  for c in geometry stiffness impact simulate modal response; do
    # The Gmsh housing modal runs take a minute each in a debug test build.
    case "$n/$c" in */modal) grep -q '^\[housing\]' "$f" && continue;; esac
    if "$bin" "$c" "$f" --json > "$out/${n}__$c.json.tmp" 2>/dev/null; then
      mv "$out/${n}__$c.json.tmp" "$out/${n}__$c.json"
    else
      rm -f "$out/${n}__$c.json.tmp"
    fi
  done
done
