"""`aerorom freq` against an independent evaluation of the table: a model written with h5py
(tests/rom_model.py) whose coefficients vary nonlinearly over (Mach, alpha) is evaluated by the CLI
at grid nodes, between them and outside the grid; the reference here schedules each coefficient
by nested 1-D PCHIP (Fritsch-Carlson with MATLAB's one-sided end slopes, alpha first, then Mach;
the query clamped to the grid) and sums Roger's form. Outside the grid the CLI must warn and
answer at the edge. Env: AEROROM (CLI), WORK (scratch dir)."""
import csv
import json
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rom_model  # noqa: E402  (the shared h5py model writer)

AEROROM = os.environ["AEROROM"]
WORK = os.environ["WORK"]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)

MACH = np.array([0.3, 0.4, 0.55, 0.7])
ALPHA = np.array([-4.0, -1.0, 0.0, 3.0, 8.0])
POLES = [0.03, 0.12, 0.4]
LOADS, MOTIONS = ["cl", "cm", "cd"], ["W0", "W1"]


def coefficient(M, a, t, l, h):
    return (1 + 0.2 * t + 0.1 * l - 0.05 * h) * (1 + 2 * M ** 3) * np.cos(0.1 * a + 0.3 * t) + 0.01 * (l + 1) * a * a


def slopes(x, y):
    """Node slopes of the shape-preserving PCHIP (as MATLAB pchip)."""
    n = len(x)
    h = np.diff(x)
    d = np.diff(y) / h
    if n == 2:
        return np.array([d[0], d[0]])
    s = np.zeros(n)
    for k in range(1, n - 1):
        if d[k - 1] * d[k] > 0:
            w1, w2 = 2 * h[k] + h[k - 1], h[k] + 2 * h[k - 1]
            s[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k])

    def end(h0, h1, d0, d1):
        e = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
        if np.sign(e) != np.sign(d0):
            return 0.0
        if np.sign(d0) != np.sign(d1) and abs(e) > abs(3 * d0):
            return 3 * d0
        return e

    s[0] = end(h[0], h[1], d[0], d[1])
    s[-1] = end(h[-1], h[-2], d[-1], d[-2])
    return s


def pchip(x, y, q):
    q = min(max(q, x[0]), x[-1])
    s = slopes(x, y)
    i = min(max(np.searchsorted(x, q, side="right") - 1, 0), len(x) - 2)
    hh = x[i + 1] - x[i]
    t = (q - x[i]) / hh
    h00, h10 = 2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t
    h01, h11 = -2 * t ** 3 + 3 * t ** 2, t ** 3 - t ** 2
    return h00 * y[i] + h10 * hh * s[i] + h01 * y[i + 1] + h11 * hh * s[i + 1]


def reference(C, M, a, k):
    """Q~(ik)[load][motion] from the coefficient array C[M][alpha][term][load][motion]."""
    Q = np.zeros((len(LOADS), len(MOTIONS)), dtype=complex)
    for l in range(len(LOADS)):
        for h in range(len(MOTIONS)):
            c = [pchip(MACH, [pchip(ALPHA, C[i, :, t, l, h], a) for i in range(len(MACH))], M)
                 for t in range(len(POLES) + 2)]
            s = 1j * k
            Q[l, h] = c[0] + c[1] * s + sum(c[2 + n] * s / (s + g) for n, g in enumerate(POLES))
    return Q


C = np.zeros((len(MACH), len(ALPHA), len(POLES) + 2, len(LOADS), len(MOTIONS)))
for i, M in enumerate(MACH):
    for j, a in enumerate(ALPHA):
        for t in range(len(POLES) + 2):
            for l in range(len(LOADS)):
                for h in range(len(MOTIONS)):
                    C[i, j, t, l, h] = coefficient(M, a, t, l, h)
model = os.path.join(WORK, "model.h5")
rom_model.write_table(model, case_name="freq", airfoil="NACA 0012", software="h5py test writer",
                      source_manifest="case.json", fit_options="{}", mach=MACH, alpha=ALPHA, loads=LOADS,
                      motions=MOTIONS, poles=np.tile(POLES, (len(MACH), len(ALPHA), 1)), coefficients=C,
                      static_alpha=ALPHA, static_values=np.zeros((len(MACH), len(ALPHA), 1, len(LOADS))),
                      max_rel_error=np.full((len(MACH), len(ALPHA), len(LOADS), len(MOTIONS)), 1e-4))

K = [0.0, 0.02, 0.1, 0.35]
# (Mach, alpha, outside the grid): nodes, between nodes, edges, outside on one or both axes
points = [(0.4, 0.0, False), (0.7, -4.0, False), (0.3, 8.0, False), (0.47, 1.7, False), (0.62, -2.5, False),
          (0.33, 6.1, False), (0.2, 1.7, True), (0.85, 1.7, True), (0.47, -9.0, True), (0.47, 12.0, True),
          (0.1, 20.0, True)]
worst = 0.0
for M, a, outside in points:
    out = os.path.join(WORK, f"q_{M}_{a}.csv")
    r = subprocess.run([AEROROM, "freq", model, "--mach", repr(M), "--alpha", repr(a), "--k", ",".join(map(str, K)),
                        "-o", out, "--json"], capture_output=True, text=True)
    assert r.returncode == 0, (M, a, r.stderr)
    summary = json.loads(r.stdout)
    assert summary["clamped"] == outside, (M, a, summary)
    assert (summary["status"] == "warning") == outside, (M, a, summary)
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == len(K) * len(LOADS) * len(MOTIONS), len(rows)
    for row in rows:
        k = float(row["k"])
        want = reference(C, M, a, k)[LOADS.index(row["load"]), MOTIONS.index(row["motion"])]
        got = complex(float(row["re"]), float(row["im"]))
        err = abs(got - want) / (1 + abs(want))
        worst = max(worst, err)
        assert err < 1e-12, (M, a, row, want)

# outside the grid the answer is the edge's
edge, far = os.path.join(WORK, "edge.csv"), os.path.join(WORK, "far.csv")
for (M, a), path in (((0.7, -4.0), edge), ((0.95, -30.0), far)):
    subprocess.run([AEROROM, "freq", model, "--mach", str(M), "--alpha", str(a), "--k", "0.1", "-o", path, "-q"],
                   check=True, capture_output=True)
assert open(edge).read() == open(far).read()
print(f"freq agreement: {len(points)} points x {len(K)} k, worst relative difference {worst:.2e}")
