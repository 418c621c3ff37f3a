#!/usr/bin/env bash
# Bad-input corpus (tests/bad_inputs/cases.txt): exit status, message, nothing left behind, no file changed.
# Env: AEROROM (CLI), SRC, WORK.
set -euo pipefail
: "${AEROROM:?}" "${SRC:?}" "${WORK:?}"
exec /usr/bin/python3 "$SRC/tests/bad_inputs/run.py"
