#!/usr/bin/env bash
# End-to-end `aerorom ingest` (+ `inspect`) on a small exact thin-airfoil case generated here, and
# every CLI-level bad input of ingest: specific message, non-zero exit, no output file left.
# Env: AEROROM (CLI), WORK (scratch dir).
set -euo pipefail
: "${AEROROM:?}" "${WORK:?}"
PY=/usr/bin/python3
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK"

# ---- generator: Theodorsen (design §3) pitch + plunge runs, steady runs, pure sinusoids ----
cat > gen.py <<'PYEOF'
import json, math, os, sys
import numpy as np

def theodorsen(k):
    # C(k) = H1 / (H1 + i H0), H_n = J_n - i Y_n; J, Y by numerical integration (Bessel's integrals).
    th = np.linspace(0.0, math.pi, 20001)
    def J(n): return np.trapz(np.cos(n * th - k * np.sin(th)), th) / math.pi
    # Y_n(x) = 1/pi int_0^pi sin(x sin t - n t) dt - 1/pi int_0^inf (e^{nt} + (-1)^n e^{-nt}) e^{-x sinh t} dt
    t2 = np.linspace(0.0, 12.0, 400001)
    def Y(n):
        a = np.trapz(np.sin(k * np.sin(th) - n * th), th) / math.pi
        b = np.trapz((np.exp(n * t2) + (-1) ** n * np.exp(-n * t2)) * np.exp(-k * np.sinh(t2)), t2) / math.pi
        return a - b
    H1 = J(1) - 1j * Y(1)
    H0 = J(0) - 1j * Y(0)
    return H1 / (H1 + 1j * H0)

def Q(k):
    C, ik = theodorsen(k), 1j * k
    return {("cl", "W0"): 2 * math.pi * C + math.pi * ik, ("cl", "W1"): 2 * math.pi * C + math.pi / 2 * ik,
            ("cm", "W0"): -math.pi / 4 * ik, ("cm", "W1"): -math.pi / 4 - 3 * math.pi / 16 * ik,
            ("cd", "W0"): 0.0, ("cd", "W1"): 0.0}

out = sys.argv[1]
os.makedirs(os.path.join(out, "runs"), exist_ok=True)
chord, a_inf = 0.5, 340.0
b = chord / 2
A = math.radians(1.0)
runs, qref = [], {}
def static(alpha_deg):
    a = math.radians(alpha_deg)
    return {"cl": 2 * math.pi * a, "cm": -0.01 * a, "cd": 0.008 + 0.2 * a * a}
def write(path, cols, names):
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*cols):
            f.write(",".join(f"{v:.12g}" for v in row) + "\n")
for M in (0.3, 0.5):
    U = M * a_inf
    for a0 in (0.0, 4.0):
        n = 200
        t = np.arange(n) * 1e-3
        s = static(a0)
        fn = f"runs/M{M}_a{a0:g}_steady.csv"
        write(os.path.join(out, fn), [t, np.full(n, a0), np.zeros(n), np.full(n, s["cl"]), np.full(n, s["cm"]), np.full(n, s["cd"])],
              ["time_s", "alpha_deg", "plunge_c", "cl", "cm", "cd"])
        runs.append({"file": fn, "mach": M, "alpha_deg": a0, "motion": "steady"})
        for k in (0.05, 0.1):
            w = 2 * k * U / chord
            T = 2 * math.pi / w
            t = np.arange(4 * 200) * T / 200
            q = Q(k)
            qref[f"{M:g},{a0:g},{k:g}"] = {f"{l},{m}": [complex(v).real, complex(v).imag] for (l, m), v in q.items()}
            for motion in ("pitch", "plunge"):
                H0 = U * A * -1j
                H1 = b * A * w if motion == "pitch" else 0.0
                e = np.exp(1j * w * t)
                if motion == "pitch":
                    alpha, plunge = a0 + math.degrees(A) * np.sin(w * t), np.zeros_like(t)
                else:
                    alpha, plunge = np.full_like(t, a0), (U * A / w) * np.cos(w * t) / chord
                loads = {l: s[l] + np.real((q[(l, "W0")] * H0 + q[(l, "W1")] * H1) * e) / U for l in ("cl", "cm", "cd")}
                fn = f"runs/M{M}_a{a0:g}_k{k}_{motion}.csv"
                write(os.path.join(out, fn), [t, alpha, plunge, loads["cl"], loads["cm"], loads["cd"]],
                      ["time_s", "alpha_deg", "plunge_c", "cl", "cm", "cd"])
                runs.append({"file": fn, "mach": M, "alpha_deg": a0, "k": k, "motion": motion})
case = {"format": "aerorom-case/1", "name": "cli-theodorsen", "airfoil": "thin plate", "chord_m": chord,
        "speed_of_sound_mps": a_inf, "loads": ["cl", "cm", "cd"], "runs": runs}
json.dump(case, open(os.path.join(out, "case.json"), "w"), indent=1)
json.dump(qref, open(os.path.join(out, "qref.json"), "w"))
PYEOF
$PY gen.py good

# ---- the good case ----
"$AEROROM" ingest good/case.json -o good.h5 --json --quiet > good.json
$PY - <<'PYEOF'
import json, h5py, numpy as np
s = json.load(open("good.json"))
assert s["status"] == "ok", s
assert s["runs"] == 20 and s["grid_points"] == 8, s
assert s["bytes_read"] > 0 and s["seconds"] > 0
f = h5py.File("good.h5", "r")
assert f.attrs["format"] in (b"aerorom-spectra/1.0", "aerorom-spectra/1.0")
for d in ("mach", "alpha_deg", "k", "Q", "uncertainty", "condition", "statics/values", "runs/cycle_residual"):
    assert "units" in f[d].attrs, d
Q = f["Q"][...]; Q = Q[..., 0] + 1j * Q[..., 1]
assert list(f["k"][...]) == [0.0, 0.05, 0.1]
ref = json.load(open("good/qref.json"))
loads = [x.decode() if isinstance(x, bytes) else x for x in f["loads"][...]]
motions = [x.decode() if isinstance(x, bytes) else x for x in f["motions"][...]]
worst = 0.0
for iM, M in enumerate(f["mach"][...]):
    for iA, a in enumerate(f["alpha_deg"][...]):
        for iK, k in enumerate(f["k"][...][1:], start=1):
            r = ref[f"{M:g},{a:g},{k:g}"]
            qmax = max(abs(complex(*v)) for v in r.values())
            for il, l in enumerate(loads):
                for im, m in enumerate(motions):
                    err = abs(Q[iM, iA, iK, il, im] - complex(*r[f"{l},{m}"])) / qmax
                    worst = max(worst, err)
        # Q(0) of W0 = static lift slope 2 pi per rad (exact polar, 2 angles -> linear)
        assert abs(Q[iM, iA, 0, loads.index("cl"), motions.index("W0")] - 2 * np.pi) < 1e-9
# exact data, 200 steps/cycle: error from the second-order motion rates (~(w dt)^2/6 = 1.6e-4)
assert worst < 1e-3, worst
print("good case: worst |Q - Q_theory| / max|Q| =", worst)
PYEOF
if "$AEROROM" --help 2>/dev/null | grep -qw inspect; then  # inspect is built (full builds)
  "$AEROROM" inspect good.h5 > inspect.txt
  grep -q "worst-conditioned points" inspect.txt
  grep -q "least periodic runs" inspect.txt
  grep -q "highest-uncertainty" inspect.txt
fi
# progress bar on stderr when asked for
AEROROM_PROGRESS=1 "$AEROROM" ingest good/case.json -o good2.h5 2> progress.txt > /dev/null
grep -q "20/20" progress.txt

# ---- bad input: expect failure, message fragments, no output ----
fails=0
expect_fail() {  # name, case dir, fragments...
  local name=$1 dir=$2; shift 2
  local out="bad_$name.h5"
  set +e
  "$AEROROM" ingest "$dir/case.json" -o "$out" --quiet 2> "err_$name.txt" > /dev/null
  local rc=$?
  set -e
  local ok=1
  [ "$rc" -ne 0 ] || { echo "FAIL $name: exit 0"; ok=0; }
  ls "$out"* > /dev/null 2>&1 && { echo "FAIL $name: output left behind"; ok=0; }
  for frag in "$@"; do
    grep -qiF -- "$frag" "err_$name.txt" || { echo "FAIL $name: message lacks '$frag':"; cat "err_$name.txt"; ok=0; }
  done
  [ $ok = 1 ] && echo "ok   $name: $(head -c 300 "err_$name.txt")" || fails=$((fails + 1))
}
mkcase() {  # name, python snippet editing `case` (dict) and files under d
  rm -rf "$1" && cp -r good "$1"
  $PY - "$1" "$2" <<'PYEOF'
import json, sys, os, numpy as np
d = sys.argv[1]
case = json.load(open(os.path.join(d, "case.json")))
def lines(f): return open(os.path.join(d, f)).read().splitlines()
def put(f, ls): open(os.path.join(d, f), "w").write("\n".join(ls) + ("\n" if ls else ""))
exec(sys.argv[2])
json.dump(case, open(os.path.join(d, "case.json"), "w"), indent=1)
PYEOF
}
P=runs/M0.3_a0_k0.05_pitch.csv
mkcase unknown_field 'case["colour"] = "red"';                 expect_fail unknown_field unknown_field colour
mkcase missing_field 'del case["chord_m"]';                    expect_fail missing_field missing_field chord_m
mkcase wrong_version 'case["format"] = "aerorom-case/2"';      expect_fail wrong_version wrong_version format "aerorom-case/2"
mkcase missing_file "os.remove(os.path.join(d, '$P'))";        expect_fail missing_file missing_file "$P"
mkcase missing_column "put('$P', [','.join(l.split(',')[:3] + l.split(',')[4:]) for l in lines('$P')])"
expect_fail missing_column missing_column "$P" cl
mkcase non_numeric "ls = lines('$P'); ls[5] = ls[5].replace(ls[5].split(',')[3], 'abc', 1); put('$P', ls)"
expect_fail non_numeric non_numeric "$P" "line 6"
mkcase nan_cell "ls = lines('$P'); f = ls[7].split(','); f[4] = 'nan'; ls[7] = ','.join(f); put('$P', ls)"
expect_fail nan_cell nan_cell "$P" "line 8"
mkcase inf_cell "ls = lines('$P'); f = ls[9].split(','); f[4] = 'inf'; ls[9] = ','.join(f); put('$P', ls)"
expect_fail inf_cell inf_cell "$P" "line 10"
mkcase time_back "ls = lines('$P'); ls[10], ls[11] = ls[11], ls[10]; put('$P', ls)"
expect_fail time_back time_back "$P" time
mkcase short_run "put('$P', lines('$P')[:300])";               expect_fail short_run short_run "$P" "whole cycles"
mkcase never_periodic "
ls = lines('$P'); out = [ls[0]]
for i, l in enumerate(ls[1:]):
    f = l.split(','); f[3] = repr(float(f[3]) * (1 + 0.2 * i / len(ls))); out.append(','.join(f))
put('$P', out)"
expect_fail never_periodic never_periodic "$P" "periodic"
mkcase duplicate 'case["runs"].append(dict(case["runs"][2]))'; expect_fail duplicate duplicate duplicate
mkcase undetermined 'case["runs"] = [r for r in case["runs"] if not (r.get("k") == 0.1 and r["mach"] == 0.5 and r["alpha_deg"] == 4.0 and r["motion"] == "plunge")]'
expect_fail undetermined undetermined "M = 0.5" "alpha = 4" "k = 0.1" "W0 and W1" "pitch.csv"
mkcase missing_point 'case["runs"] = [r for r in case["runs"] if not (r.get("k") == 0.1 and r["mach"] == 0.5 and r["alpha_deg"] == 4.0)]'
expect_fail missing_point missing_point "M = 0.5" "alpha = 4" "k = 0.1"
mkcase mach_range 'case["runs"][3]["mach"] = 1.2';             expect_fail mach_range mach_range "runs[3].mach" 
mkcase unknown_motion 'case["runs"][3]["motion"] = "wobble"';  expect_fail unknown_motion unknown_motion "runs[3].motion" wobble
mkcase empty_file "put('$P', [])";                              expect_fail empty_file empty_file "$P" empty
mkcase no_statics 'case["runs"] = [r for r in case["runs"] if r["motion"] != "steady"]'
expect_fail no_statics no_statics "steady"
# --json on failure: every problem in "problems" (a missing file and an unknown field: two)
mkcase two_problems "os.remove(os.path.join(d, '$P')); case['runs'][3]['motion'] = 'wobble'"
set +e
"$AEROROM" ingest two_problems/case.json -o two.h5 --json --quiet > two.json 2> /dev/null; rc=$?
set -e
$PY - "$rc" <<'PYEOF' || fails=$((fails + 1))
import json, sys
j = json.load(open("two.json"))
assert sys.argv[1] == "1" and j["status"] == "error", (sys.argv[1], j)
p = j["problems"]
assert len(p) == 2 and any("wobble" in m for m in p) and any("M0.3_a0_k0.05_pitch.csv" in m for m in p), p
print("ok   json problems:", p)
PYEOF
set +e
"$AEROROM" ingest unknown_field/case.json -o one.h5 --json --quiet > one.json 2> /dev/null; rc=$?
set -e
$PY -c "
import json, sys
j = json.load(open('one.json'))
assert sys.argv[1] == '1' and j['status'] == 'error' and j['problems'] == [j['message']], (sys.argv[1], j)
" "$rc" || fails=$((fails + 1))
# allowed transient: the never-periodic run passes with a warning
"$AEROROM" ingest never_periodic/case.json -o allowed.h5 --allow-transient --json --quiet > allowed.json
$PY -c "import json; s = json.load(open('allowed.json')); assert s['status'] == 'warning' and s['warnings'], s"
[ "$fails" = 0 ] || { echo "$fails bad-input case(s) failed"; exit 1; }
echo "ingest_cli: all passed"
