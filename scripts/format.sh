#!/usr/bin/env bash
# Format every C/C++ source of the project in place with clang-format and the repository's
# .clang-format:  bash scripts/format.sh          (all files)
#                 bash scripts/format.sh --check  (list the files that differ; exit 1 if any)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "format.sh: clang-format not found (apt-get install clang-format)" >&2; exit 1; }
mapfile -t files < <(git ls-files -- lib tools bench tests fuzz examples | grep -E '\.(c|cc|cpp|h|hpp)$' || true)
if [[ ${1:-} == --check ]]; then
  # one clang-format process: --dry-run warns once per line it would change
  # (grep finds nothing on a formatted tree: not an error)
  out=$(clang-format --style=file --dry-run "${files[@]}" 2>&1 | { grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error)' || true; } |
        cut -d: -f1 | sort | uniq -c | awk '{print "differs from clang-format: " $2 " (" $1 " places)"}')
  [[ -z $out ]] && exit 0
  echo "$out"
  exit 1
fi
clang-format --style=file -i "${files[@]}"
echo "formatted ${#files[@]} files"
