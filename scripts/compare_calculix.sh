#!/usr/bin/env bash
# Housing modal analysis, herringbone against CalculiX on the same Gmsh mesh,
# alternating on the same machine (paper 001 housing, 20 modes).
#
#   scripts/compare_calculix.sh [MESH_SIZE_MM ...]      default: 34
#   REPEAT=2 (runs per solver and size, alternating ours, ccx, ours, ccx)
#
# For each size: mesh examples/housing/housing.geo (tet10, straight-edged) with
# `-setnumber lc SIZE` (the .geo's largest element size; 34 mm ≈ 100k DOFs,
# 18 mm ≈ 320k DOFs), then REPEAT times: herringbone (crate example
# ccx_compare, release build of herringbone-structure only) under
# /usr/bin/time -v, then CalculiX (`ccx`, OMP_NUM_THREADS=2) under
# /usr/bin/time -v on the deck the example wrote, each line prefixed with the
# `uptime` load at its start. Then both frequency tables side by side.
# Large meshes stay in $WORK (default /tmp/herringbone-ccx), never in the repo.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v gmsh >/dev/null || { echo "gmsh not found (apt-get install gmsh)"; exit 1; }
command -v ccx >/dev/null || { echo "ccx not found (apt-get install calculix-ccx)"; exit 1; }
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-2}
sizes=("${@:-34}")
repeat=${REPEAT:-2}
work=${WORK:-/tmp/herringbone-ccx}
mkdir -p "$work"
cargo build -q --release -p herringbone-structure --example ccx_compare
bin="${CARGO_TARGET_DIR:-target}/release/examples/ccx_compare"
load() { uptime | sed 's/.*load average: //'; }
summary() { # wall clock and peak RSS from /usr/bin/time -v output
  awk -F': ' '/Elapsed \(wall clock\)/{w=$2} /Maximum resident set size/{m=$2}
    END{printf "wall %s, peak RSS %.0f MB", w, m/1024}' "$1"
}
for s in "${sizes[@]}"; do
  d="$work/lc$s"; mkdir -p "$d"
  gmsh -3 -order 2 -format msh41 -bin -setnumber lc "$s" examples/housing/housing.geo \
    -o "$d/housing.msh" >/dev/null
  echo "=== lc $s mm ==="
  for r in $(seq 1 "$repeat"); do
    l=$(load)
    HB_CCX=skip /usr/bin/time -v "$bin" "$d/housing.msh" "$d" 20 >"$d/ours$r.out" 2>"$d/ours$r.time"
    echo "herringbone run $r (load $l): $(summary "$d/ours$r.time")"
    grep '^herringbone:' "$d/ours$r.out" | sed 's/^/    /'
    l=$(load)
    (cd "$d" && /usr/bin/time -v ccx -i housing >"ccx$r.out" 2>"ccx$r.time")
    echo "calculix    run $r (load $l): $(summary "$d/ccx$r.time")"
  done
  "$bin" --compare "$d"
done
