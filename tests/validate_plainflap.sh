#!/usr/bin/env bash
# Plain-flap generalized-motion runs validated as ingest counts them: a D0 run imposes D0 = U delta
# alone and a D1 run D1 = b deltadot alone (sample_cfd/naca0012_rotor/plainflap.json, whose D0 and
# D1 runs impose one flap motion each). Driving both flap motions from the recorded deflection
# put the D1 runs' cl NRMSE near 1000 % on average; driven as imposed it is ~2 %. Also the rates
# the C1 term is given.
set -euo pipefail
: "${AEROROM:?}" "${SRC:?}" "${WORK:?}"
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK"
case_json="$SRC/sample_cfd/naca0012_rotor/plainflap.json"
"$AEROROM" build "$case_json" -o pf.h5 --quiet --json > build.json
"$AEROROM" validate pf.h5 "$case_json" -o report --no-plots --quiet --json > validate.json
/usr/bin/python3 - <<'PYEOF'
import json, statistics
j = json.load(open("report/metrics.json"))
by = {}
for r in j["runs"]:
    for load, m in r["loads"].items():
        if m.get("nrmse_pct") is not None:
            by.setdefault((r["motion"], load), []).append(m["nrmse_pct"])
mean = {k: statistics.mean(v) for k, v in by.items()}
for k in sorted(mean):
    print(f"{k[0]:7s} {k[1]:3s} runs {len(by[k]):3d}  mean NRMSE {mean[k]:7.2f} %  max {max(by[k]):7.2f} %")
assert len(by[("D0", "cl")]) > 0 and len(by[("D1", "cl")]) > 0, "no D0 / D1 runs validated"
for motion in ("D0", "D1"):
    assert mean[(motion, "cl")] < 5, (motion, mean[(motion, "cl")])
    assert mean[(motion, "cm")] < 3, (motion, mean[(motion, "cm")])
# the rule is about the flap motions only: the pitch and plunge runs are as accurate as the D runs
assert mean[("pitch", "cl")] < 5 and mean[("plunge", "cl")] < 5, mean
# the C1 term gets the inputs' second-order rates (as eval): cm of the pitch and plunge runs
# 5.3 % and 6.3 %; differencing the generalized motions backwards gave 5.7 % and 7.0 %
assert mean[("pitch", "cm")] < 5.5 and mean[("plunge", "cm")] < 6.6, mean
print("validate_plainflap: ok")
PYEOF
