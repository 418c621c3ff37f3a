#!/usr/bin/env bash
# Every C/C++ file in lib/ tools/ bench/ tests/ fuzz/ examples/ must be as clang-format (with the
# repository's .clang-format) writes it; scripts/format.sh formats them.
# ENFORCED=1: a difference fails the test (0 would report it and exit 77, "skipped" in ctest).
ENFORCED=1
set -uo pipefail
SRC=${SRC:-$(cd "$(dirname "$0")/.." && pwd)}
command -v clang-format >/dev/null || { echo "format_check: clang-format not found"; exit 1; }
out=$(bash "$SRC/scripts/format.sh" --check)
rc=$?
[[ -n $out ]] && echo "$out"
if [[ $rc -eq 0 ]]; then echo "format_check: ok"; exit 0; fi
if [[ $ENFORCED -eq 0 ]]; then
  echo "format_check: $(echo "$out" | wc -l) file(s) differ; skipped until the tree is formatted (bash scripts/format.sh)"
  exit 77
fi
echo "format_check: run bash scripts/format.sh"
exit 1
