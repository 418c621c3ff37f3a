#!/usr/bin/env bash
# The results a restructuring must not change, for both sample datasets: spectra and model table
# (ingest + fit), the fit summary and the validation metrics. Run it with two builds and compare
# the folders with scripts/compare_outputs.py (every number equal to a relative 1e-12).
# Usage: bash scripts/reference_outputs.sh AEROROM OUT_DIR
#   e.g. bash scripts/reference_outputs.sh build/bin/aerorom /tmp/after
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: $0 AEROROM OUT_DIR" >&2; exit 2; }
aerorom=$(realpath "$1")
out=$2
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
for name in naca0012_microflap openfoam; do
  case_json="$here/sample_cfd/$name/case.json"
  extra=()
  [[ $name == openfoam ]] && extra=(--allow-transient)  # one run is 2.4 % from periodic (see its README)
  d="$out/$name"
  mkdir -p "$d"
  echo "reference_outputs: $name" >&2
  "$aerorom" build "$case_json" "${extra[@]}" -o "$d/model.h5" --spectra "$d/spectra.h5" --json -q > "$d/build.json"
  "$aerorom" validate "$d/model.h5" "$case_json" -o "$d/report" --no-plots --json -q > "$d/validate.json"
done
echo "reference_outputs: wrote $out" >&2
