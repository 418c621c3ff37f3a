#!/usr/bin/env bash
# Set up, build, and run the main job on sample_cfd/: ingest the sample case and inspect it.
# Usage: bash scripts/run_sample.sh [OUT_DIR]     (default out/)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/out}
bash "$here/scripts/setup.sh"
cmake -S "$here" -B "$here/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j"$(nproc)" --target aerorom_cli
mkdir -p "$out"
aerorom="$here/build/bin/aerorom"
"$aerorom" ingest "$here/sample_cfd/naca0012_microflap/case.json" -o "$out/spectra.h5"
"$aerorom" inspect "$out/spectra.h5"
