#!/usr/bin/env bash
# libFuzzer build and runs (see fuzz/CMakeLists.txt).
#   smoke.sh build FUZZ_BUILD_DIR                      configure + build the fuzzers with clang
#   smoke.sh run FUZZ_BUILD_DIR TARGET SECONDS [WORK]  fuzz TARGET from its committed corpus
# The mutation seed is AEROROM_FUZZ_SEED (default 1): with a fixed seed every machine tries the same
# sequence of inputs, a slower one a shorter prefix of it, so a ctest smoke run that passed once
# passes again. AEROROM_FUZZ_SEED=0 lets libFuzzer pick a new seed (use it for long campaigns).
# Exit 77 (skipped) with a message when clang++ is not installed. A run writes new corpus inputs
# and any crash artefact under WORK (default: FUZZ_BUILD_DIR/work_TARGET), never into fuzz/corpus.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(dirname "$here")
mode=${1:?usage: smoke.sh build|run FUZZ_BUILD_DIR ...}
dir=${2:?fuzz build directory}
cxx=${AEROROM_FUZZ_CXX:-clang++}
cc=${AEROROM_FUZZ_CC:-clang}
if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "SKIP: $cxx not found; the libFuzzer targets need clang (Debian: apt-get install clang)"
  exit 77
fi

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
if [ "$mode" = build ]; then
  start=$(date +%s)
  cmake -S "$src" -B "$dir" -G Ninja -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=None -DAEROROM_FUZZ=ON -DAEROROM_BUILD_BENCH=OFF >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; exit 1; }
  cmake --build "$dir" -j"${AEROROM_FUZZ_JOBS:-2}"
  echo "fuzz build: $(( $(date +%s) - start )) s"
  exit 0
fi

target=${3:?target}
seconds=${4:?seconds}
work=${5:-$dir/work_$target}
bin=$dir/fuzz/fuzz_$target
corpus=$here/corpus/$target
[ -x "$bin" ] || { echo "no fuzzer $bin: run 'smoke.sh build $dir' first"; exit 1; }
[ -d "$corpus" ] || { echo "no corpus $corpus"; exit 1; }
rm -rf "$work"
mkdir -p "$work/new"
work=$(cd "$work" && pwd)
max_len=$(find "$corpus" -type f -printf '%s\n' | sort -n | tail -1)
max_len=$(( max_len > 4096 ? max_len * 2 : 8192 ))
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$work"
set +e
"$bin" "$work/new" "$corpus" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -seed="${AEROROM_FUZZ_SEED:-1}" \
  -malloc_limit_mb=1024 -artifact_prefix="$work/" -print_final_stats=1 -print_pcs=0 >"$work/log" 2>&1
rc=$?
set -e
grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|stat::new_units_added)' "$work/log" || true
grep -E 'INITED|DONE' "$work/log" | tail -2 || true
if [ $rc -ne 0 ]; then
  tail -60 "$work/log"
  echo "FAIL: fuzz_$target exited $rc; artefacts in $work"
  exit 1
fi
echo "fuzz_$target: $seconds s without a finding"
