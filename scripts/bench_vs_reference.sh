#!/usr/bin/env bash
# Time herringbone's 12-DOF solver against the C and SciPy references on the same
# case (../shared/bench/params.json = examples/bench_12dof_lumped.toml), in the same
# run on the same machine, and print the ratios.
#
#   bash scripts/bench_vs_reference.sh            # full reference run (~2-3 min) + ours
#   QUICK=1 bash scripts/bench_vs_reference.sh    # fewer repeats in run_all.sh
#
# After run_all.sh, C (c_rk4, c_dp54) and ours run interleaved, 3 rounds of 30
# in-process repeats each; the table uses the minimum over everything.
#
# Ours: the release build of crates/herringbone-dynamics/examples/time_bench.rs, which
# times one solve exactly as c_12dof.c does (static state, integration, 20 000
# samples, RMS) and prints the same JSON fields. The criterion bench
# (cargo bench -p herringbone-dynamics --bench bench_12dof) measures the same solve.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BENCH="${BENCH_DIR:-$HERE/../shared/bench}"
BUILD_DIR="${BUILD_DIR:-/tmp/herringbone_perf}"
mkdir -p "$BUILD_DIR"
# Ours and C once more, interleaved (cheap: ~20 ms a solve).
REP_OURS=30; ROUNDS=3

echo "== building ours (release)" >&2
(cd "$HERE" && cargo build --release -q -p herringbone-dynamics --example time_bench)
TGT="${CARGO_TARGET_DIR:-$HERE/target}"
OURS="$TGT/release/examples/time_bench"

echo "== reference run (run_all.sh)" >&2
QUICK="${QUICK:-0}" SKIP_INSTALL="${SKIP_INSTALL:-1}" BUILD_DIR="$BUILD_DIR" bash "$BENCH/run_all.sh" | tee "$BUILD_DIR/reference_table.txt" >&2 || true
echo "== ours and C, interleaved: $ROUNDS rounds of $REP_OURS repeats each" >&2
# The machine is shared: alternate C and ours so that both see the same load, and
# keep the minimum over all rounds (the figure to trust, as run_all.sh says).
: > "$BUILD_DIR/ours.jsonl"; : > "$BUILD_DIR/c_again.jsonl"
for _ in $(seq "$ROUNDS"); do
    "$BUILD_DIR/c_12dof" "$BENCH/params.json" c_rk4 "$REP_OURS" >> "$BUILD_DIR/c_again.jsonl"
    "$BUILD_DIR/c_12dof" "$BENCH/params.json" c_dp54 "$REP_OURS" >> "$BUILD_DIR/c_again.jsonl"
    "$OURS" "$REP_OURS" >> "$BUILD_DIR/ours.jsonl"
done
cat "$BUILD_DIR/ours.jsonl" >&2
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)" >&2

python3 - "$BUILD_DIR/results.jsonl" "$BUILD_DIR/c_again.jsonl" "$BUILD_DIR/ours.jsonl" <<'PY'
import json, sys
ref = {}
for f in sys.argv[1:3]:
    for l in open(f):
        if l.strip():
            d = json.loads(l)
            # keep the faster of the two C runs (min over repeats is the figure to trust)
            if d["variant"] not in ref or d["wall_s_min"] < ref[d["variant"]]["wall_s_min"]:
                ref[d["variant"]] = d
ours = {}
for l in open(sys.argv[3]):
    if l.strip():
        d = json.loads(l)
        if d["variant"] not in ours or d["wall_s_min"] < ours[d["variant"]]["wall_s_min"]:
            ours[d["variant"]] = d
print()
print("| ours | steps | RHS evals | min ms | RMS mesh | RMS axial | / c_rk4 | / c_dp54 | scipy_rk45 / ours |")
print("|---|--:|--:|--:|--:|--:|--:|--:|--:|")
sc = ref.get("scipy_rk45", {}).get("wall_s_min")
for name, o in ours.items():
    r4 = o["wall_s_min"] / ref["c_rk4"]["wall_s_min"]
    d5 = o["wall_s_min"] / ref["c_dp54"]["wall_s_min"]
    s = ("%.0f" % (sc / o["wall_s_min"])) if sc else "-"
    print("| %s | %d | %d | %.3f | %.6f | %.6f | %.2f | %.2f | %s |" % (
        name, o["steps"], o["nfev"], 1e3 * o["wall_s_min"], o["rms_mesh_acc"], o["rms_axial_acc"], r4, d5, s))
print()
print("c_rk4 %.3f ms, c_dp54 %.3f ms, scipy_rk45 %s ms (min over repeats)" % (
    1e3 * ref["c_rk4"]["wall_s_min"], 1e3 * ref["c_dp54"]["wall_s_min"], "%.0f" % (1e3 * sc) if sc else "-"))
PY
