#!/usr/bin/env bash
# End-to-end `aerorom build` / `fit` / `freq` on sample_cfd/naca0012_microflap, checked with h5py:
# the scheduled Q~ at a grid node agrees with the spectra to the fit's own reported error, Bode
# columns, ranges, automatic order, and the bad inputs (too many poles, bad --k): message,
# non-zero exit, no output file. Env: AEROROM (CLI), SRC (source dir), WORK (scratch dir).
set -euo pipefail
: "${AEROROM:?}" "${SRC:?}" "${WORK:?}"
PY=/usr/bin/python3
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }

# ---- build (ingest + fit), default options: 6 poles capped to the data (4 frequencies: 3) ----
"$AEROROM" build "$SRC/sample_cfd/naca0012_microflap/case.json" -o model.h5 --spectra spectra.h5 --json -q > build.json
[ -s model.h5 ] || fail "build wrote no model"
$PY - <<'PYEOF'
import json
j = json.load(open("build.json"))
assert j["status"] in ("ok", "warning"), j["status"]
# default order on the data noise: the fewest poles (up to 6; 7 data frequencies determine 6)
# putting 95 % of the entries within 2 sigma (measured: 4 poles, 27 / 54 / 80 / 99 % for 1..4)
t = j["order_trials"]
assert j["auto_order"] and j["n_poles"] == t[-1]["n_poles"] <= 6, t
assert t[-1]["within_2sigma"] >= 0.95 and all(x["within_2sigma"] < 0.95 for x in t[:-1]), t
assert not j["warnings"], j["warnings"]
n = j["n_poles"]
assert len(j["final_poles"]) == 1 and len(j["final_poles"][0]) == n, j["final_poles"]
# automatic pole bounds: kmin / 8 and 10 kmax of the data band 0.02..0.2
assert abs(j["gamma_min"] - 0.0025) < 1e-15 and abs(j["gamma_max"] - 2) < 1e-15, (j["gamma_min"], j["gamma_max"])
assert all(0.0025 * (1 - 1e-12) <= g <= 2 * (1 + 1e-12) for g in j["final_poles"][0]), j["final_poles"]
assert j["sigma_entries"] > 0 and 0 <= j["within_2sigma"] <= 1, j
assert j["final_cost"] <= j["initial_cost"], (j["final_cost"], j["initial_cost"])
assert j["ingest"]["runs"] > 0
w = j["worst"]
assert w["load"] in ("cl", "cm", "cd") and w["motion"] in ("W0", "W1", "D0"), w
assert abs(w["rel_error"] - j["final_max_rel_error"]) < 1e-15
print("build ok: cost %.4g -> %.4g, worst %s/%s %.3g" % (j["initial_cost"], j["final_cost"], w["load"], w["motion"], w["rel_error"]))
PYEOF

# ---- fit from the spectra file: 3 poles, one set per grid point ----
"$AEROROM" fit spectra.h5 -o model_point.h5 --poles 3 --pole-sharing point --json -q > fit_point.json
$PY - <<'PYEOF'
import json
j = json.load(open("fit_point.json"))
assert j["n_poles"] == 3 and len(j["final_poles"]) == len(j["points"]) > 1
assert j["final_cost"] <= j["initial_cost"]
PYEOF

# ---- freq at a grid node at the data frequencies == the spectra, to the fit's reported error ----
read -r M A K < <($PY - <<'PYEOF'
import h5py
f = h5py.File("spectra.h5", "r")
print(f["mach"][1], f["alpha_deg"][2], ",".join("%.17g" % k for k in f["k"][:]))
PYEOF
)
"$AEROROM" freq model.h5 --mach "$M" --alpha "$A" --k "$K" -o q.csv -q
$PY - "$M" "$A" <<'PYEOF'
import csv, json, sys
import h5py, numpy as np
M, A = float(sys.argv[1]), float(sys.argv[2])
f = h5py.File("spectra.h5", "r")
Q = f["Q"][1, 2]  # [k][load][motion][2]
loads = [x.decode() if isinstance(x, bytes) else x for x in f["loads"][:]]
motions = [x.decode() if isinstance(x, bytes) else x for x in f["motions"][:]]
ks = f["k"][:]
rows = list(csv.reader(open("q.csv")))
assert rows[0] == ["k", "load", "motion", "re", "im"], rows[0]
assert len(rows) == 1 + len(ks) * len(loads) * len(motions), len(rows)
pt = [p for p in json.load(open("build.json"))["points"] if abs(p["mach"] - M) < 1e-12 and abs(p["alpha_deg"] - A) < 1e-12][0]
err = {(e["load"], e["motion"]): e["max_rel_error"] for e in pt["entries"]}
worst = 0
for r in rows[1:]:
    k, l, m = float(r[0]), r[1], r[2]
    q = ks.tolist().index(k)
    li, mi = loads.index(l), motions.index(m)
    data = Q[q, li, mi, 0] + 1j * Q[q, li, mi, 1]
    scale = np.abs(Q[:, li, mi, 0] + 1j * Q[:, li, mi, 1]).max()
    e = abs(complex(float(r[3]), float(r[4])) - data) / scale
    assert e <= err[(l, m)] + 1e-9, (l, m, k, e, err[(l, m)])
    worst = max(worst, e)
print("freq at grid node agrees with the spectra to the reported error (max %.3g)" % worst)
PYEOF

# ---- Bode columns and a k range ----
"$AEROROM" freq model.h5 --mach 0.45 --alpha 3.3 --k 0.02:0.2:0.01 --bode -o bode.csv -q
$PY - <<'PYEOF'
import csv, math
rows = list(csv.reader(open("bode.csv")))
assert rows[0] == ["k", "load", "motion", "re", "im", "mag", "phase_deg"], rows[0]
ks = sorted({float(r[0]) for r in rows[1:]})
assert len(ks) == 19 and abs(ks[0] - 0.02) < 1e-12 and abs(ks[-1] - 0.2) < 1e-9, ks
for r in rows[1:]:
    re, im, mag, ph = map(float, r[3:])
    assert abs(mag - math.hypot(re, im)) <= 1e-12 * max(1, mag)
    assert abs(ph - math.degrees(math.atan2(im, re))) <= 1e-9
PYEOF
"$AEROROM" freq model.h5 --mach 0.95 --alpha 3 --k 0.1 -o off.csv 2> off.err >/dev/null
grep -q "outside the model grid" off.err || fail "no clamp warning off the grid"

# ---- automatic order ----
# (7 data frequencies: at most 6 poles are tried; measured max relative errors 0.63, 0.51, 0.55,
# 0.58, 0.44, 0.44 for 1..6: the noisy low-k W1 entries set them, see the sigma summary)
"$AEROROM" fit spectra.h5 -o model_auto.h5 --target-error 0.5 --json -q > auto.json
"$AEROROM" fit spectra.h5 -o model_auto2.h5 --target-error 0.01 --json -q > auto_unmet.json
$PY - <<'PYEOF'
import json
j = json.load(open("auto.json"))
assert j["auto_order"] and j["order_trials"], j
t = j["order_trials"]
assert [x["n_poles"] for x in t] == list(range(1, len(t) + 1))
assert t[-1]["max_rel_error"] <= 0.5 and all(x["max_rel_error"] > 0.5 for x in t[:-1]), t
assert j["n_poles"] == t[-1]["n_poles"]
u = json.load(open("auto_unmet.json"))
assert [x["n_poles"] for x in u["order_trials"]] == [1, 2, 3, 4, 5, 6], u["order_trials"]
assert u["status"] == "warning" and any("the data frequencies allow no more poles" in w for w in u["warnings"]), u["warnings"]
PYEOF

# ---- automatic order on the data noise: relative errors stay ~0.5 (noisy W1), sigmas do not ----
# (measured: 27, 54, 80, 99 % of the entries within 2 sigma for 1..4 poles)
"$AEROROM" fit spectra.h5 -o model_noise.h5 --target-within-2sigma 0.95 --json -q > noise.json
$PY - <<'PYEOF'
import json
j = json.load(open("noise.json"))
t = j["order_trials"]
assert j["auto_order"] and j["n_poles"] == t[-1]["n_poles"] < 6, t
assert t[-1]["within_2sigma"] >= 0.95 and all(x["within_2sigma"] < 0.95 for x in t[:-1]), t
assert j["within_2sigma"] >= 0.95 and not j["warnings"], j["warnings"]
PYEOF

# ---- bad input: message, exit 1, no output ----
set +e
"$AEROROM" fit spectra.h5 -o bad.h5 --poles 7 2> bad.err; rc=$?
set -e
[ $rc -eq 1 ] || fail "too many poles: exit $rc"
grep -q "7 poles need at least 8 data frequencies (k > 0); the spectra have 7 (k = .*): use n_poles <= 6" bad.err \
  || fail "too many poles message: $(cat bad.err)"
[ ! -e bad.h5 ] || fail "bad.h5 left behind"
"$AEROROM" fit spectra.h5 -o reduced.h5 --poles 9 --reduce-poles --fixed-poles --json -q > reduced.json
$PY -c "import json; j=json.load(open('reduced.json')); assert j['n_poles']==6 and j['status']=='warning', j['warnings']"
# explicit bounds override the automatic ones
"$AEROROM" fit spectra.h5 -o wide.h5 --poles 2 --gamma-min 0.001 --gamma-max 5 --json -q > wide.json
$PY -c "import json; j=json.load(open('wide.json')); assert (j['gamma_min'], j['gamma_max']) == (0.001, 5.0), j"
set +e
"$AEROROM" freq model.h5 --mach 0.5 --alpha 0 --k 0.1,abc -o badk.csv 2> badk.err; rc=$?
set -e
[ $rc -eq 1 ] && grep -q -- '--k: "abc"' badk.err || fail "bad --k: exit $rc, $(cat badk.err)"
[ ! -e badk.csv ] || fail "badk.csv left behind"
set +e
"$AEROROM" fit spectra.h5 -o bad2.h5 --pole-list 0.05,x 2> bad2.err; rc=$?
set -e
[ $rc -eq 1 ] && grep -q -- '--pole-list' bad2.err || fail "bad --pole-list: exit $rc"
# a command line CLI11 refuses: exit 2, the message prefixed like the other errors, JSON with --json
set +e
"$AEROROM" fit spectra.h5 -o badu.h5 --poles abc --json > badu.json 2> badu.err; rc=$?
"$AEROROM" fit spectra.h5 -o badu.h5 --no-such-flag 2> badu2.err; rc2=$?
set -e
[ $rc -eq 2 ] && [ $rc2 -eq 2 ] && grep -q "^aerorom fit: usage error: Could not convert: --poles = abc" badu.err &&
  grep -q "^aerorom fit: usage error: .*--no-such-flag" badu2.err || fail "usage errors: exit $rc / $rc2"
$PY -c "import json; j = json.load(open('badu.json')); assert j['status'] == 'error' and j['problems'] == [j['message']], j"
[ ! -e badu.h5 ] || fail "badu.h5 written"
# pole merge and restart flags: range checks name the flag, no output; the restarts in the summary
# (the ranges come from the options table: "--poles = 0; expected [1, 30]")
for bad in "--merge-pole-ratio 0.5" "--merge-cost-factor 0.9" "--restart-cost-factor 0.99" "--restart-cost-factor nan" \
           "--poles 0" "--poles 31" "--gamma-min 0" "--gamma-max -1" "--noise-fraction 1" "--max-iterations -1" \
           "--target-within-2sigma 1.5" "--threads 0"; do
  set +e
  # shellcheck disable=SC2086
  "$AEROROM" fit spectra.h5 -o badm.h5 $bad 2> badm.err; rc=$?
  set -e
  flag=${bad%% *}
  [ $rc -eq 1 ] && grep -q -- "$flag = " badm.err || fail "bad $bad: exit $rc, $(cat badm.err)"
  [ ! -e badm.h5 ] || fail "badm.h5 left behind ($bad)"
done
"$AEROROM" fit spectra.h5 -o one.h5 --poles 3 --no-restarts --merge-pole-ratio 1 --json -q > one.json
"$AEROROM" fit spectra.h5 -o three.h5 --poles 3 --restart-cost-factor 1 --merge-cost-factor 1.5 --json -q > three.json
$PY - <<'PYEOF'
import json
one, three = json.load(open("one.json")), json.load(open("three.json"))
assert [r["start"] for r in one["restarts"]] == ["Bode"] and one["restart_choice"] == "one start", one["restarts"]
assert one["pole_merges"] == [], one["pole_merges"]
rs = three["restarts"]
assert len(rs) == 3 and sum(r["chosen"] for r in rs) == 1, rs
low = min(r["final_cost"] for r in rs)
chosen = next(r for r in rs if r["chosen"])
assert chosen["final_cost"] <= low * (1 + 1e-9) and "restart_cost_factor = 1 " in three["restart_choice"], rs
PYEOF
echo "fit_cli: all checks passed"
