#!/usr/bin/python3
"""`aerorom export c81|openfast`: each file read back by an independent parser (fixed 7-column
C81 fields; AeroDyn keyword/value lines) and checked against the model's static polars, read
straight from the HDF5 file with h5py (layout: schemas/model.md, /static/*)."""
import os, shutil, subprocess, sys
import h5py
import numpy as np

A, SRC, WORK = os.environ["AEROROM"], os.environ["SRC"], os.environ["WORK"]
shutil.rmtree(WORK, ignore_errors=True); os.makedirs(WORK)
os.chdir(WORK)
def run(*a):
    r = subprocess.run([A, *a], capture_output=True, text=True)
    if r.returncode: sys.exit("FAIL: aerorom %s: %s%s" % (" ".join(a), r.stdout, r.stderr))
    return r.stdout
subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests", "report_case.py"), SRC, WORK], check=True)
run("build", "case.json", "-o", "model.h5", "--poles", "2", "--quiet")
with h5py.File("model.h5", "r") as f:
    mach = f["/static/mach"][()]; alpha = f["/static/alpha_deg"][()]; delta = f["/static/delta"][()]
    loads = [s.decode() if isinstance(s, bytes) else s for s in f["/static/loads"][()]]
    vals = f["/static/values"][()]
iD = int(np.argmin(np.abs(delta)))
polar = {l: vals[:, :, iD, loads.index(l)] for l in ("cl", "cd", "cm")}

# ---- C81: header A30 + 6I2, then per table a Mach row (7X, 9 fields per line) and alpha rows.
run("export", "c81", "model.h5", "-o", "model.c81")
lines = open("model.c81").read().split("\n")
hdr = lines[0]
counts = [int(hdr[30 + 2 * i:32 + 2 * i]) for i in range(6)]
assert counts == [len(mach), len(alpha)] * 3, counts
TOL = 0.5e-3 + 1e-12   # values carry >= 3 decimals in 7-character fields
li = 1
def fields(n, first):
    global li
    line = lines[li]; li += 1
    lead = line[:7]
    out, col = [], 1
    while len(out) < n:
        if col == 10:
            line = lines[li]; li += 1; col = 1
            assert line[:7].strip() == "", "continuation line must start with 7 blanks"
        out.append(float(line[7 * col:7 * col + 7])); col += 1
    return (float(lead) if first else None), out
for name in ("cl", "cd", "cm"):
    _, m = fields(len(mach), False)
    assert np.allclose(m, mach, atol=TOL), (name, m)
    for ia, a in enumerate(alpha):
        a_read, row = fields(len(mach), True)
        assert abs(a_read - a) <= TOL, (name, a_read, a)
        err = np.max(np.abs(np.array(row) - polar[name][:, ia]))
        assert err <= TOL, (name, a, err)
print("c81: %d Mach x %d alpha, cl/cd/cm within %.1e" % (len(mach), len(alpha), TOL))

# ---- OpenFAST AeroDyn airfoil file at a grid Mach.
M = float(mach[len(mach) // 2])
out = run("export", "openfast", "model.h5", "--mach", repr(M), "-o", "model.dat", "--json")
kv, rows, numalf = {}, [], None
for raw in open("model.dat"):
    s = raw.strip()
    if not s or s.startswith("!"):
        continue
    tok = s.split("!")[0].split()
    if numalf is None and len(tok) >= 2 and not tok[1][0].isdigit() and tok[1][0] not in "-+.":
        kv[tok[1]] = tok[0]
        if tok[1] == "NumAlf":
            numalf = int(tok[0])
        continue
    rows.append([float(x) for x in tok])
for key in ("InterpOrd", "NonDimArea", "NumCoords", "NumTabs", "Re", "UserProp", "InclUAdata", "alpha0", "alpha1",
            "alpha2", "eta_e", "C_nalpha", "T_f0", "T_V0", "T_p", "T_VL", "b1", "b2", "b5", "A1", "A2", "A5", "S1",
            "S2", "S3", "S4", "Cn1", "Cn2", "St_sh", "Cd0", "Cm0", "k0", "k1", "k2", "k3", "k1_hat", "x_cp_bar",
            "UACutout", "filtCutOff", "NumAlf"):
    assert key in kv, "missing " + key
assert kv["NumCoords"] == "0" and kv["NumTabs"] == "1" and kv["InclUAdata"] == "True", kv
rows = np.array(rows)
assert rows.shape == (numalf, 4), rows.shape
assert rows[0, 0] == -180 and rows[-1, 0] == 180 and np.all(np.diff(rows[:, 0]) > 0)
iM = int(np.argmin(np.abs(mach - M)))
for ia, a in enumerate(alpha):
    r = rows[np.where(rows[:, 0] == a)[0]]
    assert len(r) == 1, ("grid alpha missing", a)
    for j, name in ((1, "cl"), (2, "cd"), (3, "cm")):
        v = polar[name][iM, ia]
        assert abs(r[0, j] - v) <= 1e-8 * max(1, abs(v)), (name, a, r[0, j], v)
# UA block: alpha0 is the zero crossing of the static cl; b1 < b2 positive; C_nalpha near the polar slope.
cl = polar["cl"][iM]
a0 = float(kv["alpha0"])
assert alpha[0] - 5 <= a0 <= alpha[-1] + 5, a0
assert abs(np.interp(a0, alpha, cl)) < 0.02 if np.any(cl < 0) else True
b1, b2 = float(kv["b1"]), float(kv["b2"])
assert 0 < b1 <= b2, (b1, b2)
slope = np.polyfit(np.radians(alpha), cl, 1)[0]
assert abs(float(kv["C_nalpha"]) - slope) < 0.15 * slope, (kv["C_nalpha"], slope)
print("openfast: %d rows -180..180, grid values exact, alpha0 %.3f, C_nalpha %.3f (polar %.3f), b1 %s b2 %s A1 %s A2 %s"
      % (numalf, a0, float(kv["C_nalpha"]), slope, kv["b1"], kv["b2"], kv["A1"], kv["A2"]))
