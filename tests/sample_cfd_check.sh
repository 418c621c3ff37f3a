#!/usr/bin/env bash
# Re-runs scripts/gen_sample_cfd.py from the cached XFOIL polars into a scratch dir and checks it
# reproduces the committed sample dataset bit for bit (manifest + every run), and that the
# dataset keeps within the 40 MB budget of issue 2.
set -euo pipefail
: "${SRC:?}" "${WORK:?}"
rm -rf "$WORK" && mkdir -p "$WORK"
/usr/bin/python3 "$SRC/scripts/gen_sample_cfd.py" --out "$WORK/case" >"$WORK/gen.log"
diff -r -q "$SRC/sample_cfd/naca0012_microflap" "$WORK/case"
size=$(du -sb "$SRC/sample_cfd/naca0012_microflap" | cut -f1)
if (( size > 40000000 )); then echo "sample dataset is $size bytes > 40 MB"; exit 1; fi
# Subset mode writes the same bytes as the full run (per-run seeds).
/usr/bin/python3 "$SRC/scripts/gen_sample_cfd.py" --out "$WORK/sub" --only 'runs/M0.70_a010_*' >/dev/null
for f in "$WORK"/sub/runs/*.csv; do cmp "$f" "$WORK/case/runs/$(basename "$f")"; done
test "$(ls "$WORK"/sub/runs | wc -l)" -eq 14
echo "sample_cfd_check: OK ($(cat "$WORK/gen.log"))"
