#!/usr/bin/python3
"""Read an aerorom model table with numpy + h5py only and evaluate its fitted transfer matrix

    Q~(ik) = C0 + C1 ik + sum_n ik / (ik + gamma_n) C_{n+2}        (U f = Q~ h)

at one grid point (Mach, alpha) of the schedule, for reduced frequencies k = omega b / U (b the
semichord stored in /reference). Layout: schemas/model.md. Prints CSV k,load,motion,re,im, the
same columns as `aerorom freq`.

    read_model.py MODEL.h5 --mach 0.3 --alpha 2 --k 0.05,0.1,0.2 [--info]
"""
import argparse
import sys

import h5py
import numpy as np


def text(v):
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)


def grid_index(axis, value, name):
    i = int(np.argmin(np.abs(axis - value)))
    if abs(axis[i] - value) > 1e-9 * max(1.0, abs(value)):
        sys.exit("%s %g is not a grid node (nodes: %s); between nodes the table is PCHIP-scheduled, see "
                 "`aerorom freq`" % (name, value, ", ".join("%g" % a for a in axis)))
    return i


def q_tilde(f, mach, alpha_deg, k):
    """Q~ at the grid node (mach, alpha_deg): complex array [k][load][motion]."""
    iM = grid_index(f["/grid/mach"][()], mach, "Mach")
    iA = grid_index(f["/grid/alpha_deg"][()], alpha_deg, "alpha")
    C = f["/rom/coefficients"][iM, iA]  # [term][load][motion]: C0, C1, then one per pole
    gamma = f["/rom/poles"][iM, iA]     # per semichord
    s = 1j * np.asarray(k, dtype=float)[:, None, None]
    Q = C[0][None] + s * C[1][None]
    for n, g in enumerate(gamma):
        Q = Q + s / (s + g) * C[2 + n][None]
    return Q


def info(f):
    out = ["format %s, written %s by %s" % (text(f.attrs["format"]), text(f.attrs["created"]), text(f.attrs["software"]))]
    if "reference" in f:
        for name, ds in f["reference"].items():
            if ds.dtype.kind == "f":
                out.append("%s = %g %s (%s)" % (name, ds[0], text(ds.attrs["units"]), text(ds.attrs["description"])))
        for n, d in zip(f["/names/motions"][()], f["/reference/motion_definitions"][()]):
            out.append("motion %s: %s" % (text(n), text(d)))
        for n, d in zip(f["/names/loads"][()], f["/reference/load_definitions"][()]):
            out.append("load %s: %s" % (text(n), text(d)))
    return "\n".join(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("model")
    p.add_argument("--mach", type=float, required=True)
    p.add_argument("--alpha", type=float, required=True, help="deg")
    p.add_argument("--k", required=True, help="comma-separated reduced frequencies")
    p.add_argument("--info", action="store_true", help="also print the reference quantities and definitions (stderr)")
    a = p.parse_args()
    k = [float(x) for x in a.k.split(",")]
    with h5py.File(a.model, "r") as f:
        if a.info:
            print(info(f), file=sys.stderr)
        loads = [text(x) for x in f["/names/loads"][()]]
        motions = [text(x) for x in f["/names/motions"][()]]
        Q = q_tilde(f, a.mach, a.alpha, k)
    print("k,load,motion,re,im")
    for q, kq in enumerate(k):
        for l, ln in enumerate(loads):
            for m, mn in enumerate(motions):
                print("%.17g,%s,%s,%.17g,%.17g" % (kq, ln, mn, Q[q, l, m].real, Q[q, l, m].imag))


if __name__ == "__main__":
    main()
