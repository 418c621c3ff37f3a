#!/usr/bin/python3
"""Quick checks of the OpenFOAM runs in sample_cfd/openfoam (not part of the pipeline).

  /usr/bin/python3 sample_cfd/openfoam/analyze.py [--markdown]

Reads case.json and runs/*/coefficient.dat. For every oscillatory run: first-harmonic
amplitude and phase of cl and cm per cycle, relative to the motion (pitch angle, or the
effective angle of attack -ydot/U of the plunge), the change from cycle to cycle, and
Theodorsen's answer with Prandtl-Glauert scaling. For steady runs: the final values and
their drift over the last chord transits. Also compares the T/800 time-step check run with
the T/400 run at the same condition, cycle by cycle.

Conventions (design §3): x(t) = Re(X e^{i omega t}); phase > 0 = load leads the motion.
OpenFOAM's CmPitch is about a point FIXED in space (CofR = c/4 of the undisplaced aerofoil).
For plunge the quarter chord moves by y(t) along liftDir, so the moment about the moving
quarter chord is cm = CmPitch - (y/c) Cd (liftDir x dragDir = +pitchAxis); applied here.
"""
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def read_coef(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    a = np.array(rows, dtype=float)
    return {"t": a[:, 0], "cd": a[:, 1], "cl": a[:, 3], "cm": a[:, 5]}


def theodorsen_C(k):
    # C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)), Hankel functions via numpy-free series:
    # use the standard accurate rational approximation is not good enough near k=0.05;
    # evaluate Bessel J and Y by integral representations instead.
    def J(n, x):
        th = np.linspace(0, math.pi, 20001)
        return np.trapz(np.cos(n * th - x * np.sin(th)), th) / math.pi

    def Y(n, x):
        th = np.linspace(0, math.pi, 20001)
        t = np.linspace(0, 30, 300001)
        first = np.trapz(np.sin(x * np.sin(th) - n * th), th) / math.pi
        second = np.trapz((np.exp(n * t) + (-1) ** n * np.exp(-n * t)) * np.exp(-x * np.sinh(t)), t) / math.pi
        return first - second

    H0 = J(0, k) - 1j * Y(0, k)
    H1 = J(1, k) - 1j * Y(1, k)
    return H1 / (H1 + 1j * H0)


def theory(k, motion, mach):
    """cl and cm (about c/4) per radian of pitch angle / effective angle, Theodorsen / beta."""
    C = theodorsen_C(k)
    beta = math.sqrt(1 - mach * mach)
    ik = 1j * k
    Q0 = 2 * math.pi * C + math.pi * ik                 # Q_cl,W0
    Q1 = 2 * math.pi * C + math.pi / 2 * ik             # Q_cl,W1
    M0 = -math.pi / 4 * ik                               # Q_cm,W0
    M1 = -math.pi / 4 - 3 * math.pi / 16 * ik            # Q_cm,W1
    # design: U f = Q h with h = (W0, W1) velocities; cm normalised with 1/2 rho U^2 c^2 and
    # cl with 1/2 rho U^2 c as in the design, so the same Q serve both.
    if motion == "pitch":   # W0 = U alpha, W1 = b alphadot = U ik alpha
        cl, cm = Q0 + ik * Q1, M0 + ik * M1
    else:                   # per effective angle -ydot/U: W0 = U alpha_eff, W1 = 0
        cl, cm = Q0, M0
    return cl / beta, cm / beta


def harmonics(t, x, omega, period, ncyc):
    out = []
    for n in range(ncyc):
        m = (t > n * period + 1e-12) & (t <= (n + 1) * period + 1e-9)
        tt, xx = t[m], x[m]
        out.append(2 * np.mean(xx * np.exp(-1j * omega * tt)))
    return out


def dt_check(a, c):
    """T/800 over the first half cycle against the T/400 run (same initial state)."""
    f800 = os.path.join(HERE, "runs", "M0.50_a00_k0.10_pitch_dt800", "coefficient.dat")
    f400 = os.path.join(HERE, "runs", "M0.50_a00_k0.10_pitch", "coefficient.dat")
    if not (os.path.isfile(f800) and os.path.isfile(f400)):
        return
    A, B = read_coef(f400), read_coef(f800)
    omega = 2 * 0.1 * 0.5 * a / c
    T = 2 * math.pi / omega
    m = A["t"] <= B["t"][-1] + 1e-9
    t = A["t"][m]
    print()
    print(f"Time-step check, k = 0.1 pitch, first {B['t'][-1] / T:.2f} cycle, T/400 vs T/800:")
    print("| load | max abs difference | relative to the load's range | half-cycle 1st harmonic T/400 | T/800 |")
    print("|---|---|---|---|---|")
    for load in ("cl", "cm", "cd"):
        x4, x8 = A[load][m], np.interp(t, B["t"], B[load])
        d = np.abs(x4 - x8).max()
        h4 = 2 * np.mean(x4 * np.exp(-1j * omega * t)) / (-1j)
        h8 = 2 * np.mean(x8 * np.exp(-1j * omega * t)) / (-1j)
        if load == "cd":  # responds at 2 omega: no first harmonic to compare
            print(f"| {load} | {d:.2e} | {100 * d / np.ptp(x4):.2f} % | - | - |")
            continue
        print(f"| {load} | {d:.2e} | {100 * d / np.ptp(x4):.2f} % | {abs(h4):.5f} at {math.degrees(np.angle(h4)):.2f} deg "
              f"| {abs(h8):.5f} at {math.degrees(np.angle(h8)):.2f} deg |")


def main():
    md = "--markdown" in sys.argv
    case = json.load(open(os.path.join(HERE, "case.json")))
    a = case["speed_of_sound_mps"]
    c = case["chord_m"]
    runs = list(case["runs"])
    print("| run | cycle | cl/deg | cl phase (deg) | cm/deg | cm phase (deg) | cl: abs(X_n - X_n-1)/abs(X_n) | cm: same |")
    print("|---|---|---|---|---|---|---|---|")
    summary = []
    for r in runs:
        d = read_coef(os.path.join(HERE, r["file"]))
        U = r["mach"] * a
        name = os.path.basename(os.path.dirname(r["file"]))
        if r["motion"] == "steady":
            tr = d["t"] * U / c
            last = tr >= tr[-1] - 2
            summary.append((name, r["alpha_deg"], d["cl"][-1], d["cm"][-1], d["cd"][-1],
                            np.ptp(d["cl"][last]), tr[-1]))
            continue
        k = r["k"]
        omega = 2 * k * U / c
        T = 2 * math.pi / omega
        ncyc = int(round(d["t"][-1] / T))
        t = d["t"]
        if r["motion"] == "pitch":
            mot = math.radians(r["amplitude_deg"]) * np.sin(omega * t)
            cm = d["cm"]
        else:
            y = r.get("amplitude_c", math.radians(1) / (2 * k)) * c * np.sin(omega * t)
            mot = -(r.get("amplitude_c", math.radians(1) / (2 * k)) * c * omega * np.cos(omega * t)) / U
            cm = d["cm"] - y / c * d["cd"]
        X = harmonics(t, mot, omega, T, ncyc)
        L = harmonics(t, d["cl"], omega, T, ncyc)
        Mm = harmonics(t, cm, omega, T, ncyc)
        prev = None
        for n in range(ncyc):
            h = L[n] / X[n] * math.pi / 180
            g = Mm[n] / X[n] * math.pi / 180
            if prev is None:
                ch = " | "
            else:
                ch = f"{100 * abs(h - prev[0]) / abs(h):.2f} % | {100 * abs(g - prev[1]) / abs(g):.2f} %"
            print(f"| {name} | {n + 1} | {abs(h):.5f} | {math.degrees(np.angle(h)):.2f} | "
                  f"{abs(g):.5f} | {math.degrees(np.angle(g)):.2f} | {ch} |")
            prev = (h, g)
        th_cl, th_cm = theory(k, r["motion"], r["mach"])
        h = L[-1] / X[-1]
        print(f"| {name} | Theodorsen/beta | {abs(th_cl) * math.pi / 180:.5f} | "
              f"{math.degrees(np.angle(th_cl)):.2f} | {abs(th_cm) * math.pi / 180:.5f} | "
              f"{math.degrees(np.angle(th_cm)):.2f} | CFD/theory {abs(h) / abs(th_cl):.3f} | |")
    dt_check(a, c)
    if summary:
        print()
        print("| steady run | alpha | cl | cm | cd | cl peak-to-peak, last 2 transits | transits |")
        print("|---|---|---|---|---|---|---|")
        for s in sorted(summary, key=lambda s: s[1]):
            print(f"| {s[0]} | {s[1]:g} | {s[2]:.5f} | {s[3]:.5f} | {s[4]:.5f} | {s[5]:.2e} | {s[6]:.1f} |")


if __name__ == "__main__":
    main()
