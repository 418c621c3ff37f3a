#!/usr/bin/env bash
# aerorom rotor --sweep / --hhc end to end on a reduced example (one Gauss point per segment, 9
# basis modes; tables built from sample_cfd/ by the toolchain): a coarse phase sweep of the 4/rev
# input at two phases, a short closed loop on the 4/rev inputs with a cap of updates, a loop
# whose microflap height is so small that every command saturates, and one update of the dual
# microflap example. Checks the behaviour (J falls,
# the deflection never leaves the device range, saturation is reported), the CSV and JSON keys and
# the report files, and refusals of bad control options.
source "$(dirname "$0")/lib/rotor_setup.sh"

build_tables airfoil microflap
for name in bo105 bo105_dual; do
  reduced_config "$name" "$out/$name.json" airfoil="$out/airfoil.h5" microflap="$out/microflap.h5"
done
/usr/bin/python3 - "$SRC" <<'PY'
import json, sys, pathlib
src = pathlib.Path(sys.argv[1])
d = json.loads((src / "examples/rotor/bo105_dual.json").read_text())["surfaces"]
assert [(s["center"], s["width"]) for s in d] == [(0.72, 0.06), (0.92, 0.06)]
PY
cfg=$out/bo105.json

"$CLI" rotor "$cfg" -o "$out/run" --json --sweep --hhc --harmonics 4 --phase-step 180 --max-updates 2 \
  > "$out/run.json" 2> "$out/run.err"
grep -q "sweep 3/3: 4/rev, phi_c 180.0 deg" "$out/run.err"   # progress per point on stderr
grep -q "hhc: update 2" "$out/run.err"
"$CLI" rotor "$cfg" -o "$out/sat" --json --quiet --no-plots --hhc --harmonics 4 --max-updates 1 \
  --microflap-height 0.0004 --saturation truncate --input-weight 0.001 > "$out/sat.json" 2> "$out/sat.err"
test ! -s "$out/sat.err"  # --quiet: nothing on stderr
"$CLI" rotor "$out/bo105_dual.json" -o "$out/dual" --json --quiet --no-plots --hhc --harmonics 4 --max-updates 1 \
  > "$out/dual.json"

/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, sys, pathlib
out = pathlib.Path(sys.argv[1])
j = json.loads((out / "run.json").read_text())
assert j["status"] == "ok" and j["trim"]["converged"]
for k in ("modes", "trim", "periodicity", "hub_4p", "J", "out_of_grid", "sweep", "hhc"):
    assert k in j, k
# Sweep: two phases of the 4/rev input plus the baseline row; the microflap moves F_HZ4.
sw = j["sweep"]
pts = sw["points"]
assert [(p["n"], p["phase_deg"]) for p in pts] == [(4, 0), (4, 180)], pts
F0 = sw["baseline"]["FHZ4"]
assert abs(F0 - j["hub_4p"]["FHZ4"]["amplitude"]) <= 1e-12 * F0
for p in pts:
    assert p["trimmed"]
    assert abs(p["reduction_pct"] - 100 * (1 - p["FHZ4"] / F0)) < 1e-9
    assert abs(p["FHZ4"] - F0) > 0.1 * F0, "the 4/rev microflap input does not change F_HZ4"
    assert set(p["hub"]) == {"FHX4", "FHY4", "FHZ4", "MHX4", "MHY4", "MHZ4"}
    assert abs(p["hub"]["FHZ4"]["amplitude"] - p["FHZ4"]) <= 1e-15
best = sw["best"][0]
assert best["n"] == 4 and best["FHZ4"] == min(p["FHZ4"] for p in pts)
rows = list(csv.DictReader(open(out / "run" / "sweep.csv")))
assert [r["n"] for r in rows] == ["0", "4", "4"]
for r, p in zip(rows[1:], pts):
    assert abs(float(r["FHZ4"]) - p["FHZ4"]) <= 1e-8 * p["FHZ4"]
    assert abs(math.hypot(float(r["FHZ4c"]), float(r["FHZ4s"])) - p["FHZ4"]) <= 1e-7 * p["FHZ4"]
# Closed loop: J falls, the commands stay inside the microflap's range [0, 1.5 % c].
h = j["hhc"]
for k in ("J_baseline", "J_controlled", "reduction_pct", "updates", "inputs", "saturated"):
    assert k in h, k
assert h["updates"] == 2 and len(h["J"]) == 3 and h["evaluations"] == 1 + 2 + 2
assert h["J_controlled"] < 0.5 * h["J_baseline"], (h["J_baseline"], h["J_controlled"])
assert abs(h["reduction_pct"] - 100 * (1 - h["J_controlled"] / h["J_baseline"])) < 1e-9
assert [(i["n"], i["surface"]) for i in h["inputs"]] == [(4, "microflap")]
for i in h["inputs"]:
    assert abs(math.hypot(i["cos"], i["sin"]) - i["amplitude"]) < 1e-15
    assert abs(math.degrees(math.atan2(i["sin"], i["cos"])) - i["phase_deg"]) < 1e-9
assert h["input_weight_requested"] == "automatic" and h["input_weight"] == 0   # 2 inputs, R = 0
assert h["options"]["input_weight"] is None and h["options"]["max_updates"] == 2 and h["options"]["harmonics"] == [4]
assert sw["options"]["phase_step_deg"] == 180 and sw["options"]["limits"]["microflap_height"] == 0.015
lim = h["limits"][0]
assert lim["kind"] == "microflap"
assert lim["offset"] == 0.0075 and lim["authority"] == 0.0075 and lim["peak"] <= lim["authority"] + 1e-15
hcsv = list(csv.DictReader(open(out / "run" / "hhc.csv")))
assert [int(r["update"]) for r in hcsv] == [0, 1, 2]
assert all(abs(float(r["J"]) - Jk) <= 1e-8 * Jk for r, Jk in zip(hcsv, h["J"]))
assert float(hcsv[0]["s1_d4c"]) == 0 and float(hcsv[0]["s1_d4s"]) == 0
defl = [float(r["delta_s1"]) for r in csv.DictReader(open(out / "run" / "hhc_deflection.csv"))]
assert len(defl) == 361 and min(defl) >= -1e-15 and max(defl) <= 0.015 + 1e-15
hub = {r["load"]: r for r in csv.DictReader(open(out / "run" / "hhc_hub.csv"))}
assert set(hub) == {"FHX4", "FHY4", "FHZ4", "MHX4", "MHY4", "MHZ4"}
Jw = lambda col: sum((1 if k.startswith("F") else 10) * float(r[col]) ** 2 for k, r in hub.items())
assert abs(Jw("baseline") - h["J_baseline"]) <= 1e-6 * h["J_baseline"]
assert abs(Jw("controlled") - h["J_controlled"]) <= 1e-6 * h["J_baseline"]
# Report page with its four figures.
rep = out / "run" / "report"
html = (rep / "index.html").read_text()
for p in ("sweep", "hub_bars", "deflection", "J"):
    assert (rep / "plots" / f"{p}.png").stat().st_size > 1000, p
    assert f'plots/{p}.png' in html, p
assert "Closed-loop HHC" in html and "Open-loop phase sweep" in html
# Saturation: a 0.04 % c microflap cannot take the commands; clipped and said so, never exceeded.
s = json.loads((out / "sat.json").read_text())["hhc"]
assert s["saturated"] and s["saturation_events"] and s["status"] == "warning"
assert s["input_weight_requested"] == 0.001 and s["input_weight"] == 0.001   # --input-weight overrides
assert s["limits"][0]["authority"] == 0.0002 and s["limits"][0]["peak"] <= 0.0002 + 1e-15
for e in s["saturation_events"]:
    assert e["commanded"] <= e["requested"] and e["commanded"] <= 0.0002 + 1e-15
assert s["J_controlled"] < s["J_baseline"]
assert not (out / "sat" / "report").exists()  # --no-plots
# Two surfaces: the inputs of each (Eq. 6.27 order), each within its own range; J falls.
d = json.loads((out / "dual.json").read_text())["hhc"]
assert [(i["surface"], i["n"]) for i in d["inputs"]] == [("microflap_inboard", 4), ("microflap_outboard", 4)]
assert d["evaluations"] == 1 + 4 + 1 and d["J_controlled"] < d["J_baseline"]
assert d["input_weight_requested"] == "automatic" and d["input_weight"] == 0   # 4 inputs: R = 0
for l in d["limits"]:
    assert l["peak"] <= l["authority"] + 1e-15
cols = next(csv.reader(open(out / "dual" / "hhc_deflection.csv")))
assert cols == ["psi_deg", "delta_s1", "delta_s2"], cols
print("sweep", [(p["phase_deg"], round(p["reduction_pct"], 1)) for p in pts],
      "hhc J %.3e -> %.3e (%.1f %%)" % (h["J_baseline"], h["J_controlled"], h["reduction_pct"]),
      "saturated J %.1f %%" % s["reduction_pct"])
PY

# Bad control options are refused before any output is written, with exit code 1 (an input error):
# a flag out of its table's range names the flag, a check of the library names the field.
bad() {
  local rc=0
  "$CLI" rotor "$cfg" -o "$out/bad" --quiet "${@:2}" 2> "$out/err" || rc=$?
  [[ $rc == 1 ]] || { echo "exit code $rc for: ${*:2}"; cat "$out/err"; exit 1; }
  grep -q -- "$1" "$out/err" || { echo "message lacks $1:"; cat "$out/err"; exit 1; }
}
bad "command line: --phase-step = 0; expected \[1, 180\]" --sweep --phase-step 0
bad amplitude --sweep --amplitude 0.01   # 2 A = 2 % c exceeds the 1.5 % c microflap
bad harmonics --sweep --harmonics 7
bad "--relaxed = 1.5" --hhc --relaxed 1.5
bad "--relaxed = 0" --hhc --relaxed 0
bad "--max-updates = 0" --hhc --max-updates 0
bad "--microflap-height = 0.2" --hhc --microflap-height 0.2
bad "--j-tolerance = nan" --hhc --j-tolerance nan
bad "--input-weight = -1" --hhc --input-weight -1   # automatic is the flag left out, not a negative weight
test ! -e "$out/bad/sweep.csv" && test ! -e "$out/bad/hhc.csv"
# A config without a control surface has nothing to sweep or control.
/usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["surfaces"]=[]; json.dump(j,open(sys.argv[2],"w"))' \
  "$cfg" "$out/bare.json"
for mode in --sweep --hhc; do
  if "$CLI" rotor "$out/bare.json" -o "$out/bare" --quiet $mode 2> "$out/err"; then echo "bare $mode accepted"; exit 1; fi
  grep -q "no control surface" "$out/err"
done
test ! -e "$out/bare"
echo "rotor_control: ok"
