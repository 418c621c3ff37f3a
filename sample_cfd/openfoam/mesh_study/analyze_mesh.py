#!/usr/bin/python3
"""Grid-convergence analysis of the mesh study (sample_cfd/openfoam/mesh_study.sh).

  /usr/bin/python3 sample_cfd/openfoam/mesh_study/analyze_mesh.py

Condition: M 0.5, mean alpha 0, pitch 1 deg about c/4, k = 0.1, 4 cycles x 400 steps.
Levels: coarse = mesh_study/coarse/, medium = the committed runs/M0.50_a00_k0.10_pitch/,
fine = mesh_study/fine/ (a missing level is reported and left out).

From the last 2 whole cycles of each level (t in (T_end - 2T, T_end], samples equally spaced,
so the discrete Fourier sum is exact for the harmonics): the first-harmonic amplitude (per deg
of pitch) and phase (deg, > 0 = load leads the pitch angle) of cl and cm (about c/4, nose up),
x(t) = Re(X e^{i omega t}) as in analyze.py, and the mean cd. Also the cycle-3-to-cycle-4
change of each quantity on each level (how well the periodic state is settled, a floor under
which mesh differences cannot be resolved).

With three levels: Roache's grid convergence index as in Celik et al. (2008), J. Fluids Eng.
130, 078001: h = (1/N_cells)^(1/2) (2-D), r21 = h2/h1, r32 = h3/h2 (1 = fine); the observed
order p from the fixed-point iteration
    p = |ln|eps32/eps21| + ln((r21^p - s)/(r32^p - s))| / ln r21,  s = sign(eps32/eps21),
the Richardson-extrapolated value phi_ext = (r21^p phi1 - phi2)/(r21^p - 1) and
GCI_fine = 1.25 |phi1 - phi2| / (r21^p - 1), GCI_medium = 1.25 |phi2 - phi3| / (r32^p - 1),
given in the quantity's units and as % of the level's value. If the convergence is
oscillatory (eps21/eps32 < 0), divergent (eps21/eps32 > 1) or p is outside 0.5..4, no
extrapolation is made and the spread max - min of the three levels is reported instead.
With two levels only (fine missing): the difference coarse - medium.
"""
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OF = os.path.dirname(HERE)
sys.path.insert(0, OF)
from analyze import read_coef, theory  # noqa: E402  (sample_cfd/openfoam/analyze.py)

FS = 1.25              # Roache's safety factor for three-grid studies
P_MIN, P_MAX = 0.5, 4.0  # observed orders outside this range are not trusted
K = 0.1
PITCH_DEG = 1.0
LEVELS = [  # (name, coefficient.dat, run_info.txt), coarse to fine
    ("coarse", os.path.join(HERE, "coarse", "coefficient.dat"), os.path.join(HERE, "coarse", "run_info.txt")),
    ("medium", os.path.join(OF, "runs", "M0.50_a00_k0.10_pitch", "coefficient.dat"),
     os.path.join(OF, "runs", "M0.50_a00_k0.10_pitch", "run_info.txt")),
    ("fine", os.path.join(HERE, "fine", "coefficient.dat"), os.path.join(HERE, "fine", "run_info.txt")),
]
QUANTITIES = [  # key, label, unit, format
    ("cl_amp", "cl amplitude", "/deg", "{:.5f}"),
    ("cl_phase", "cl phase", "deg", "{:.2f}"),
    ("cm_amp", "cm amplitude", "/deg", "{:.6f}"),
    ("cm_phase", "cm phase", "deg", "{:.2f}"),
    ("cd_mean", "mean cd", "", "{:.6f}"),
    ("cd_static", "static cd (precursor, 20 transits)", "", "{:.6f}"),
]


def info(path):
    out = {}
    for line in open(path):
        parts = line.split(None, 1)
        if len(parts) == 2:
            out[parts[0]] = parts[1].strip()
    return out


def first_harmonics(d, omega, t_lo, t_hi):
    """cl, cm per deg of pitch (complex, relative to the pitch angle) and mean cd on (t_lo, t_hi]."""
    t = d["t"]
    m = (t > t_lo + 1e-9) & (t <= t_hi + 1e-9)
    tt = t[m]
    e = np.exp(-1j * omega * tt)
    X = 2 * np.mean(math.radians(PITCH_DEG) * np.sin(omega * tt) * e)
    cl = 2 * np.mean(d["cl"][m] * e) / X * math.pi / 180
    cm = 2 * np.mean(d["cm"][m] * e) / X * math.pi / 180
    return {"cl_amp": abs(cl), "cl_phase": math.degrees(np.angle(cl)),
            "cm_amp": abs(cm), "cm_phase": math.degrees(np.angle(cm)),
            "cd_mean": float(np.mean(d["cd"][m])), "cl": cl, "cm": cm, "n": int(m.sum())}


def observed_order(e21, e32, r21, r32):
    """Celik et al. (2008) fixed-point iteration; returns (p, kind)."""
    if e21 == 0 or e32 == 0:
        return None, "equal values"
    R = e21 / e32
    if R < 0:
        return None, "oscillatory"
    if R >= 1:
        return None, "divergent"
    s = 1.0
    p = abs(math.log(abs(e32 / e21))) / math.log(r21)
    for _ in range(200):
        q = math.log((r21 ** p - s) / (r32 ** p - s))
        p_new = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
        if abs(p_new - p) < 1e-12:
            p = p_new
            break
        p = p_new
    return p, "monotonic"


def main():
    speed = json.load(open(os.path.join(OF, "case.json")))["speed_of_sound_mps"]
    U = 0.5 * speed
    omega = 2 * K * U / 1.0
    T = 2 * math.pi / omega
    res = []
    for name, coef, ri in LEVELS:
        if not os.path.isfile(coef):
            print(f"level {name}: {os.path.relpath(coef, OF)} missing, left out")
            continue
        d = read_coef(coef)
        ncyc = int(round(d["t"][-1] / T))
        q = first_harmonics(d, omega, (ncyc - 2) * T, ncyc * T)
        q3 = first_harmonics(d, omega, (ncyc - 2) * T, (ncyc - 1) * T)
        q4 = first_harmonics(d, omega, (ncyc - 1) * T, ncyc * T)
        inf = info(ri)
        cpu = inf.get("cpu_s", "-")
        # static cd of the alpha-0 precursor at 20 chord transits (the committed medium
        # precursor stopped there; coarse/fine ran on to 40, their run_info has both)
        if name == "medium":
            s = read_coef(os.path.join(OF, "runs", "M0.50_a00_steady", "coefficient.dat"))
            i = int(np.argmin(np.abs(s["t"] - 20.0 / U)))
            q["cd_static"] = float(s["cd"][i])
        else:
            q["cd_static"] = float(inf["precursor_at_20_transits"].split()[1])
        mi = os.path.join(HERE, name, "mesh_info.txt")
        yp = os.path.join(HERE, name, "wall_yplus.txt")
        mesh = info(mi) if os.path.isfile(mi) else {}
        ypl = info(yp).get("wall_yplus_alpha0", "-") if os.path.isfile(yp) else "-"
        res.append({"name": name, "cells": int(inf["cells"]), "cpu": cpu, "wall": inf.get("wall_s", "-"),
                    "steps": inf.get("time_steps", "-"), "ncyc": ncyc, "q": q, "q3": q3, "q4": q4,
                    "mesh": mesh, "yplus": ypl})

    print(f"M 0.5, alpha 0, pitch {PITCH_DEG:g} deg about c/4, k = {K}; last 2 of the cycles; "
          f"omega = {omega:.4f} rad/s, T = {T:.6f} s")
    print()
    print("| level | cells | time steps | CPU s (pitch run) | wall s | cycles | samples used |")
    print("|---|---|---|---|---|---|---|")
    for r in res:
        print(f"| {r['name']} | {r['cells']} | {r['steps']} | {r['cpu']} | {r['wall']} | {r['ncyc']} | {r['q']['n']} |")
    print()
    print("| level | cells | aerofoil faces | first cell (c), mean [min, max] | wall y+ at alpha 0, mean [min, max] |")
    print("|---|---|---|---|---|")
    for r in res:
        m = r["mesh"]
        y = r["yplus"].split()
        ys = f"{float(y[5]):.0f} [{float(y[1]):.0f}, {float(y[3]):.0f}]" if len(y) == 6 else "-"
        print(f"| {r['name']} | {r['cells']} | {m.get('aerofoil_faces', '-')} | "
              f"{m.get('first_cell_height_c_mean', '-')} [{m.get('first_cell_height_c_min', '-')}, "
              f"{m.get('first_cell_height_c_max', '-')}] | {ys} |")
    print()
    head = "| quantity | " + " | ".join(r["name"] for r in res)
    if len(res) == 3:
        head += " | convergence | p | extrapolated | GCI fine | GCI medium | spread (3 levels) |"
        sep = "|---|" + "---|" * 3 + "---|---|---|---|---|---|"
    else:
        head += " | difference (first - last) |"
        sep = "|---|" + "---|" * len(res) + "---|"
    print(head)
    print(sep)
    out = {}
    for key, label, unit, f in QUANTITIES:
        vals = [r["q"][key] for r in res]
        row = f"| {label}{' (' + unit + ')' if unit else ''} | " + " | ".join(f.format(v) for v in vals)
        if len(res) == 3:
            h = [(1.0 / r["cells"]) ** 0.5 for r in res]  # coarse, medium, fine
            phi3, phi2, phi1 = vals
            r21, r32 = h[1] / h[2], h[0] / h[1]
            e21, e32 = phi2 - phi1, phi3 - phi2
            p, kind = observed_order(e21, e32, r21, r32)
            spread = max(vals) - min(vals)
            if p is not None and P_MIN <= p <= P_MAX:
                ext = (r21 ** p * phi1 - phi2) / (r21 ** p - 1)
                g21 = FS * abs(e21) / (r21 ** p - 1)
                g32 = FS * abs(e32) / (r32 ** p - 1)
                row += (f" | {kind} | {p:.2f} | {f.format(ext)} | {f.format(g21)} ({100 * g21 / abs(phi1):.2f} %)"
                        f" | {f.format(g32)} ({100 * g32 / abs(phi2):.2f} %) | {f.format(spread)} |")
                out[key] = dict(p=p, ext=ext, g21=g21, g32=g32, kind=kind)
            else:
                why = kind if p is None else f"{kind}, p = {p:.2f} outside {P_MIN:g}..{P_MAX:g}"
                row += f" | {why} | - | - | - | - | {f.format(spread)} ({100 * spread / abs(phi2):.2f} % of medium) |"
                out[key] = dict(p=p, kind=why, spread=spread)
        else:
            diff = vals[0] - vals[-1]
            row += f" | {f.format(diff)} ({100 * diff / abs(vals[-1]):.2f} %) |"
        print(row + ("" if row.endswith("|") else " |"))
    if len(res) == 3:
        print()
        print(f"refinement ratios from the cell counts: r21 = {((res[2]['cells'] / res[1]['cells']) ** 0.5):.4f} "
              f"(fine/medium), r32 = {((res[1]['cells'] / res[0]['cells']) ** 0.5):.4f} (medium/coarse); "
              f"nominal sqrt(2) = {math.sqrt(2):.4f}")

    print()
    print("Cycle-to-cycle change (cycle n-1 -> cycle n, last two cycles) per level, same quantities:")
    print("| quantity | " + " | ".join(r["name"] for r in res) + " |")
    print("|---|" + "---|" * len(res))
    for key, label, unit, f in QUANTITIES[:-1]:
        print(f"| {label}{' (' + unit + ')' if unit else ''} | "
              + " | ".join(f.format(r["q4"][key] - r["q3"][key]) for r in res) + " |")

    # complex first harmonics (amplitude and phase together): mesh-to-mesh change against the
    # cycle-to-cycle change, abs(X_a - X_b)/abs(X_b)
    print()
    print("Complex first harmonic, abs(X_a - X_b)/abs(X_b): between levels (last 2 cycles) and between "
          "the last two cycles of each level:")
    print("| load | " + " | ".join(f"{a['name']} vs {b['name']}" for a, b in zip(res[:-1], res[1:]))
          + " | " + " | ".join(f"cycle {r['ncyc'] - 1} vs {r['ncyc']}, {r['name']}" for r in res) + " |")
    print("|---|" + "---|" * (2 * len(res) - 1))
    for load in ("cl", "cm"):
        mesh = [abs(a["q"][load] - b["q"][load]) / abs(b["q"][load]) for a, b in zip(res[:-1], res[1:])]
        cyc = [abs(r["q4"][load] - r["q3"][load]) / abs(r["q4"][load]) for r in res]
        print(f"| {load} | " + " | ".join(f"{100 * v:.2f} %" for v in mesh) + " | "
              + " | ".join(f"{100 * v:.2f} %" for v in cyc) + " |")

    # against Theodorsen / beta (the README's comparison uses the last cycle of the medium mesh)
    th_cl, th_cm = theory(K, "pitch", 0.5)
    th_amp, th_ph = abs(th_cl) * math.pi / 180, math.degrees(np.angle(th_cl))
    print()
    print(f"Theodorsen/beta: cl {th_amp:.5f}/deg at {th_ph:.2f} deg")
    print("| level | cl amplitude / theory | cl phase - theory (deg) |")
    print("|---|---|---|")
    for r in res:
        print(f"| {r['name']} | {r['q']['cl_amp'] / th_amp:.3f} | {r['q']['cl_phase'] - th_ph:.2f} |")
    if "cl_amp" in out and "ext" in out["cl_amp"]:
        print(f"| extrapolated | {out['cl_amp']['ext'] / th_amp:.3f} | "
              f"{(out['cl_phase']['ext'] - th_ph) if 'ext' in out.get('cl_phase', {}) else float('nan'):.2f} |")


if __name__ == "__main__":
    main()
