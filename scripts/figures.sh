#!/usr/bin/env bash
# Regenerate the screenshots in docs/figures/ (README and docs/report.md show them):
# a few cheap example runs with --report --png, then headless Chromium screenshots
# of the top of their reports and a few plot PNGs (resvg, bundled font).
# Needs chromium on PATH (`apt-get install chromium`). Usage: scripts/figures.sh
# (debug build; set HB to use another binary)
set -euo pipefail
cd "$(dirname "$0")/.."
# Relative, and the binary run as `herringbone` (through PATH), so that the
# screenshots' provenance shows the command a reader types, not this machine's paths.
out=out/figures
rm -rf "$out"
mkdir -p "$out"
# Run as `herringbone` (through PATH; HB or the debug build).
source scripts/herringbone_on_path.sh
hb=herringbone
"$hb" simulate examples/paper002_startup_backlash_0.1.toml --out "$out/startup" --report --png --quiet >/dev/null
"$hb" stiffness examples/paper001_stiffness_hub.toml --out "$out/stiffness" --report --png --quiet >/dev/null
"$hb" geometry examples/paper001_31x102.toml --out "$out/geometry" --report --png --quiet >/dev/null
shot() { # report dir, png name, window height, section id to show ("" = the top)
  local page="$PWD/$1/report.html"
  if [ -n "$4" ]; then
    # A copy showing only that section (headless screenshots do not scroll).
    page="$PWD/$1/shot_$4.html"
    sed "s#<style>#<style>header,nav,section:not(\#$4){display:none}#" "$1/report.html" >"$page"
  fi
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$out/profile" --window-size=1000,"$3" \
    --screenshot="docs/figures/$2" "file://$page" 2>/dev/null
}
shot "$out/startup" report_startup.png 1000 ""
shot "$out/startup" report_startup_plots.png 1400 startup
shot "$out/stiffness" report_stiffness.png 1400 stiffness
cp "$out/startup/speed_spectrum.png" docs/figures/speed_spectrum.png
cp "$out/startup/mesh_force_components.png" docs/figures/mesh_force_components.png
cp "$out/stiffness/stiffness_halves.png" docs/figures/stiffness_halves.png
cp "$out/geometry/mesh.png" docs/figures/mesh.png
ls -l docs/figures/
