"""Write a small aerorom-model/1 table with h5py (layout: schemas/model.md), for the runtime
tests (tests/examples.sh, tests/eval_cli.sh): thin-airfoil theory in Roger form with
R. T. Jones's approximation C(k) ~ 1 - 0.165 ik/(ik + 0.0455) - 0.335 ik/(ik + 0.3), so
Q_cl,W0 = 2 pi C + pi ik, Q_cl,W1 = 2 pi C + pi/2 ik, Q_cm,W0 = -pi/4 ik, Q_cm,W1 = -pi/4 - 3 pi/16 ik
(design §3), with static polars cl = 2 pi alpha / beta, cm = -0.01 alpha, cd = 0.008 + 0.1 alpha^2.
Usage: /usr/bin/python3 rom_model.py OUT.h5"""
import sys

import h5py
import numpy as np


def s(v):
    return np.bytes_(v)


def write(path):
    mach, alpha = np.array([0.3, 0.5]), np.array([-4.0, 0.0, 4.0, 8.0])
    loads, motions, poles = ["cl", "cm", "cd"], ["W0", "W1"], [0.0455, 0.3]
    nM, nA, nP = len(mach), len(alpha), len(poles)
    pi = np.pi
    C = np.zeros((nP + 2, 3, 2))  # [term][load][motion]
    for m in (0, 1):
        C[0, 0, m] = 2 * pi
        C[2, 0, m] = -2 * pi * 0.165
        C[3, 0, m] = -2 * pi * 0.335
    C[1, 0, 0], C[1, 0, 1] = pi, pi / 2
    C[1, 1, 0] = -pi / 4
    C[0, 1, 1], C[1, 1, 1] = -pi / 4, -3 * pi / 16
    coeffs = np.tile(C, (nM, nA, 1, 1, 1))
    sa = np.arange(-10.0, 12.01, 2.0)
    vals = np.zeros((nM, len(sa), 1, 3))
    for i, M in enumerate(mach):
        a = np.radians(sa)
        vals[i, :, 0, 0] = 2 * pi * a / np.sqrt(1 - M * M)
        vals[i, :, 0, 1] = -0.01 * a
        vals[i, :, 0, 2] = 0.008 + 0.1 * a * a
    write_table(path, case_name="jones", airfoil="thin airfoil", software="tests/rom_model.py",
                source_manifest="none", fit_options="{}", mach=mach, alpha=alpha, loads=loads, motions=motions,
                poles=np.tile(poles, (nM, nA, 1)), coefficients=coeffs, static_alpha=sa, static_values=vals,
                max_rel_error=np.full((nM, nA, 3, 2), 1e-4))


def write_table(path, *, case_name, airfoil, software, source_manifest, fit_options, mach, alpha, loads, motions,
                poles, coefficients, static_alpha, static_values, max_rel_error, fmt="aerorom-model/1.0"):
    """Write an aerorom-model/1 file (schemas/model.md) of the given content: grid (mach, alpha),
    poles [M][alpha][pole] (grid-shared), coefficients [M][alpha][term][load][motion], static
    polars on (mach, static_alpha, delta = {0}), max_rel_error [M][alpha][load][motion] (rms = max / 3).
    Attributes are fixed-length ASCII, as the C++ writer produces; `fmt` is the format attribute."""
    asc = h5py.string_dtype("ascii")
    with h5py.File(path, "w") as f:
        for k, v in [("format", fmt), ("software", software), ("created", "2024-01-01T00:00:00Z"),
                     ("source_manifest", source_manifest), ("source_manifest_sha256", "0" * 64),
                     ("fit_options", fit_options), ("case_name", case_name), ("airfoil", airfoil),
                     ("control_surface", "none")]:
            f.attrs[k] = s(v)
        for k, v in [("control_x_c", 0.0), ("chord_m", 0.5), ("speed_of_sound_mps", 340.0)]:
            f.attrs[k] = np.float64(v)

        def ds(name, data, units, dtype=None):
            d = f.create_dataset(name, data=data, dtype=dtype)
            d.attrs["units"] = s(units)
            d.attrs["description"] = s(name)
            return d

        ds("grid/mach", mach, "1")
        ds("grid/alpha_deg", alpha, "deg")
        ds("names/loads", np.array(loads, dtype=object), "1", asc)
        ds("names/motions", np.array(motions, dtype=object), "1", asc)
        p = ds("rom/poles", poles, "1")
        p.attrs["sharing"] = s("grid")
        p.attrs["n_poles"] = np.int64(np.shape(poles)[-1])
        ds("rom/coefficients", coefficients, "1")
        ds("static/mach", mach, "1")
        ds("static/alpha_deg", static_alpha, "deg")
        ds("static/delta", np.array([0.0]), "1")
        ds("static/loads", np.array(loads, dtype=object), "1", asc)
        ds("static/values", static_values, "1")
        ds("metrics/max_rel_error", max_rel_error, "1")
        ds("metrics/rms_rel_error", max_rel_error / 3, "1")
        f.create_group("provenance").attrs["fit_termination"] = s("CONVERGENCE")

if __name__ == "__main__":
    write(sys.argv[1])
