#!/usr/bin/python3
"""What a user would write instead of `aerorom ingest`: numpy loadtxt + DFT + least squares.

Usage: /usr/bin/python3 bench/ingest_numpy.py CASE.json   -> prints {"seconds", "runs", "points"} as JSON.
Only our CSV format; fundamentals by a DFT over the last two whole cycles; generalized motions
W0, W1 (and D0 = U delta for a control surface) from the displacement amplitudes; Q per
(M, alpha, k) by numpy.linalg.lstsq over the runs there. No transient fit, no checks: a fair lower
bound on effort.
"""
import json, math, os, sys, time
import numpy as np

t0 = time.perf_counter()
man = sys.argv[1]
case = json.load(open(man))
base = os.path.dirname(os.path.abspath(man))
c, a = case["chord_m"], case["speed_of_sound_mps"]
b = c / 2
points = {}
nruns = 0
for r in case["runs"]:
    if "k" not in r or r.get("format", "csv") != "csv":
        continue
    d = np.loadtxt(os.path.join(base, r["file"]), delimiter=",", skiprows=1)
    names = [s.strip() for s in open(os.path.join(base, r["file"])).readline().split(",")]
    col = {n: i for i, n in enumerate(names)}
    t = d[:, col["time_s"]]
    U = r["mach"] * a
    w = 2 * r["k"] * U / c
    T = 2 * math.pi / w
    sel = t > t[-1] - 2 * T + 0.5 * (t[1] - t[0])
    ts = t[sel]
    e = np.exp(-1j * w * ts) * (2.0 / sel.sum())
    amp = lambda y: np.dot(y[sel], e)
    alpha = np.radians(d[:, col["alpha_deg"]])
    y = d[:, col["plunge_c"]] * c
    xa = r.get("pitch_axis_c", 0.25)
    Xa, Xy = amp(alpha), amp(y)
    H = [U * Xa - 1j * w * Xy - (xa - 0.25) * c * 1j * w * Xa, b * 1j * w * Xa]
    if "flap_deg" in col:
        Xd = amp(np.radians(d[:, col["flap_deg"]]))
        H += [U * Xd, b * 1j * w * Xd]
    elif "microflap_c" in col:
        H += [U * amp(d[:, col["microflap_c"]])]
    F = [U * amp(d[:, col[l]]) for l in case["loads"]]
    points.setdefault((r["mach"], r["alpha_deg"], r["k"]), []).append((H, F))
    nruns += 1
Q = {}
for key, rows in points.items():
    Hm = np.array([h for h, _ in rows])
    Fm = np.array([f for _, f in rows])
    Q[key] = np.linalg.lstsq(Hm, Fm, rcond=None)[0].T
print(json.dumps({"seconds": time.perf_counter() - t0, "runs": nruns, "points": len(Q)}))
