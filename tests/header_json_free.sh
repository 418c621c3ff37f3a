#!/usr/bin/env bash
# Every public header of lib/include/aerorom compiles on its own (it includes what it uses) and
# without nlohmann/json: the library's API carries JSON as text (the summaries' json() and
# InspectReport::json), so that a client of the runtime or of the C++ API does not need
# nlohmann/json. nlohmann/json is hidden by a directory placed first on the include path whose
# nlohmann/json.hpp and json_fwd.hpp stop the compilation.
# Headers about JSON itself would be listed in JSON_HEADERS (exempt from the second check).
# Usage: SRC=<source dir> BUILD=<build dir> bash tests/header_json_free.sh   (ctest sets both)
set -euo pipefail
SRC=${SRC:-$(cd "$(dirname "$0")/.." && pwd)}
BUILD=${BUILD:-$SRC/build}
JSON_HEADERS=()
CXX=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$BUILD/CMakeCache.txt" 2>/dev/null || true)
CXX=${CXX:-c++}
EIGEN=${EIGEN3_INCLUDE_DIR:-/usr/include/eigen3}  # rotor.hpp uses Eigen
work=$(mktemp -d "${TMPDIR:-/tmp}/aerorom_headers.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/no_json/nlohmann"
for h in json.hpp json_fwd.hpp; do
  echo "#error \"nlohmann/$h included by a public header that is not about JSON\"" > "$work/no_json/nlohmann/$h"
done
flags=(-std=c++20 -fsyntax-only -Wall -Wextra -Werror -I"$SRC/lib/include" -I"$BUILD/include" -isystem "$EIGEN")

# The hiding works: a file that includes nlohmann/json must fail to compile.
printf '#include <nlohmann/json.hpp>\n' > "$work/probe.cpp"
if "$CXX" -I"$work/no_json" "${flags[@]}" "$work/probe.cpp" 2>/dev/null; then
  echo "header_json_free: nlohmann/json is still found with $work/no_json first on the include path"; exit 1
fi

fail=0 n=0
for h in "$SRC"/lib/include/aerorom/*.hpp "$SRC"/lib/include/aerorom/*.h; do
  name=aerorom/$(basename "$h")
  hide=(-I"$work/no_json")
  for e in "${JSON_HEADERS[@]}"; do [ "$e" = "$name" ] && hide=(); done
  printf '#include "%s"\n#include "%s"\n' "$name" "$name" > "$work/one.cpp"  # twice: include guard / pragma once
  if ! out=$("$CXX" "${hide[@]}" "${flags[@]}" "$work/one.cpp" 2>&1); then
    echo "header_json_free: $name does not compile alone without nlohmann/json:"
    echo "$out" | grep -m5 -E 'error|required from' || true
    fail=1
  fi
  n=$((n + 1))
done
[ "$fail" = 0 ] && echo "header_json_free: $n public headers compile alone without nlohmann/json"
exit "$fail"
