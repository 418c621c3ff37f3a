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
# M 0.7, alpha 10: 5 steady (microflap 0, 0.00375, 0.0075, 0.01125, 0.015) + 7 k x 3 motions.
test "$(ls "$WORK"/sub/runs | wc -l)" -eq 26
# Manifest: 507 runs; every steady (M, alpha) has the 5-node delta axis; the 246 runs of the
# original 0 / 1.5 %c, 4-frequency design come first, then the 153 intermediate-deployment steady
# runs, then the 108 runs at k 0.03, 0.075, 0.15 (a run's index = its random stream, so runs are
# only ever appended and the bytes of the earlier ones stay fixed).
/usr/bin/python3 - "$SRC/sample_cfd/naca0012_microflap/case.json" <<'PY'
import collections, json, sys
runs = json.load(open(sys.argv[1]))["runs"]
assert len(runs) == 507, len(runs)
deltas = collections.defaultdict(list)
for r in runs:
    if r["motion"] == "steady":
        deltas[(r["mach"], r["alpha_deg"])].append(r.get("delta_mean", 0.0))
assert len(deltas) == 3 * 17, len(deltas)
for key, d in deltas.items():
    assert sorted(d) == [0.0, 0.00375, 0.0075, 0.01125, 0.015], (key, d)
assert all(r.get("delta_mean", 0.0) in (0.0, 0.015) for r in runs[:246])
assert all(r.get("delta_mean") in (0.00375, 0.0075, 0.01125) for r in runs[246:399])
assert all(r["k"] in (0.03, 0.075, 0.15) for r in runs[399:])
ks = sorted({r["k"] for r in runs if "k" in r})
assert ks == [0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2], ks
for r in runs:
    if r["motion"] == "steady" and "delta_mean" in r:
        assert r["file"].endswith("_d%g_steady.csv" % r["delta_mean"]), r
PY
echo "sample_cfd_check: OK ($(cat "$WORK/gen.log"))"
