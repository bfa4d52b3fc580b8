# Sourced by the scripts that write published pages and pictures
# (example_reports.sh, figures.sh): builds the debug binary unless HB names one,
# and puts it on PATH as `herringbone`, so that the provenance of what they write
# shows the command a reader types, not this machine's build path.
if [ -z "${HB:-}" ]; then
  cargo build -q -p herringbone-cli
  HB=${CARGO_TARGET_DIR:-target}/debug/herringbone
fi
hb_bindir=$(mktemp -d)
trap 'rm -rf "$hb_bindir"' EXIT
ln -s "$(realpath "$HB")" "$hb_bindir/herringbone"
export PATH="$hb_bindir:$PATH"
