#!/usr/bin/env bash
# Regenerate the example reports linked from the README: each example of the
# README's "The report" list is run with --report, and its report.html is kept as
# docs/examples/<name>.html when it is smaller than LIMIT bytes (self-contained
# pages: inline SVG and CSS); a larger one is not committed and
# docs/examples/index.md gives the command that writes it instead.
# Usage: scripts/example_reports.sh   (debug build; set HB to use another binary)
set -euo pipefail
cd "$(dirname "$0")/.."
LIMIT=${LIMIT:-300000}
# Relative, so that the command line in each report's provenance reads as the
# README gives it.
out=out/r
rm -rf "$out"
mkdir -p "$out"
# Run as `herringbone` (through PATH; HB or the debug build).
source scripts/herringbone_on_path.sh
mkdir -p docs/examples
index=docs/examples/index.md
{
  echo "# Example reports"
  echo
  echo "Written by \`scripts/example_reports.sh\` (one \`--report\` run per example; pages"
  echo "over $((LIMIT / 1000)) kB are not kept: run the command to get them)."
  echo
  echo "| example | command | report |"
  echo "|---|---|---|"
} >"$index"
report() { # name, then the herringbone arguments (without --out/--report)
  local name=$1
  shift
  # stderr (notes, and no progress bar: not a terminal) kept beside the run.
  herringbone "$@" --out "$out/$name" --report >/dev/null 2>"$out/$name.stderr"
  local page="$out/$name/report.html" size
  size=$(stat -c %s "$page")
  local cmd="herringbone $* --out $out/$name --report"
  if [ "$size" -lt "$LIMIT" ]; then
    cp "$page" "docs/examples/$name.html"
    echo "| $name | \`$cmd\` | [$name.html]($name.html) ($((size / 1000)) kB) |" >>"$index"
  else
    rm -f "docs/examples/$name.html"
    echo "| $name | \`$cmd\` | not kept ($((size / 1000)) kB): run the command |" >>"$index"
  fi
  echo "$name: $size bytes"
}
report geometry  geometry  examples/paper001_31x102.toml
report stiffness stiffness examples/paper001_stiffness_hub.toml
report impact    impact    examples/paper000_contact_ratio_study.toml
report eps330    simulate  examples/paper000_contact_ratio_330.toml
report startup   simulate  examples/paper002_startup_backlash_0.1.toml
report mb001     simulate  examples/paper001_multibody.toml
report shafts    modal     examples/paper001_shafts.toml
report backlash  sweep     examples/paper002_startup_backlash_0.toml --set pair.normal_backlash_mm=0,0.1,0.2
# The README's picture: the dynamic-response section of the 12-DOF example's report
# (headless Chromium; skipped without it).
if command -v chromium >/dev/null; then
  d=$out/eps330
  sed "s#<style>#<style>header,nav,section:not(\#dynamics){display:none}#" "$d/report.html" >"$d/shot.html"
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$out/profile" --window-size=1000,1390 \
    --screenshot=docs/figures/report_simulate.png "file://$PWD/$d/shot.html" 2>/dev/null
  echo "docs/figures/report_simulate.png: $(stat -c %s docs/figures/report_simulate.png) bytes"
else
  echo "skipped docs/figures/report_simulate.png: chromium not on PATH"
fi
