# Shared set-up of the rotor tests (sourced by tests/rotor_*.sh, not a test itself):
#   CLI, SRC        the aerorom binary and the source tree (ctest sets AEROROM and SRC)
#   out             a scratch directory, removed on exit
#   build_tables T..  model tables $out/T.h5 from sample_cfd/naca0012_rotor/T.json
#   reduced_config EXAMPLE OUT NAME=TABLE..  examples/rotor/EXAMPLE.json, checked against
#                   schemas/rotor.schema.json, reduced to one Gauss point per segment and 9 basis
#                   modes (a quick solve), its tables NAME pointed at the files TABLE, written to OUT
set -euo pipefail
CLI=${AEROROM:-build/bin/aerorom}
SRC=${SRC:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

build_tables() {
  local t
  for t in "$@"; do "$CLI" build "$SRC/sample_cfd/naca0012_rotor/$t.json" -o "$out/$t.h5" --quiet; done
}

reduced_config() {
  /usr/bin/python3 - "$SRC" "$@" <<'PY'
import json, sys, pathlib, jsonschema
src, example, target, tables = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4:]
v = jsonschema.Draft202012Validator(json.loads((src / "schemas/rotor.schema.json").read_text()))
j = json.loads((src / f"examples/rotor/{example}.json").read_text())
v.validate(j)
j["rotor"].update(gauss_points=1, max_segment=0.4)
j["blade"]["basis"] = 9
j["tables"] = {k: {"table": f} for k, f in (t.split("=", 1) for t in tables)}
json.dump(j, open(target, "w"), indent=1)
PY
}
