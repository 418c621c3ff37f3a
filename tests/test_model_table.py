"""CLI check of model tables: a model file written independently with h5py from the layout in
schemas/model.md is accepted by `aerorom inspect` (text and --json), and a file of an unknown
major version is refused with exit 1 and advice. Env: AEROROM (CLI), WORK (scratch dir)."""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

AEROROM = os.environ["AEROROM"]
WORK = os.environ["WORK"]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)


def s(v):  # fixed-length ASCII attribute, as the C++ writer produces
    return np.bytes_(v)


def write_model(path, fmt="aerorom-model/1.0"):
    mach, alpha = np.array([0.3, 0.5, 0.7]), np.array([-2.0, 0.0, 4.0, 8.0])
    loads, motions, n_poles = ["cl", "cm", "cd"], ["W0", "W1"], 2
    asc = h5py.string_dtype("ascii")
    with h5py.File(path, "w") as f:
        for k, v in [("format", fmt), ("software", "h5py test writer"), ("created", "2024-01-01T00:00:00Z"),
                     ("source_manifest", "case.json"), ("source_manifest_sha256", "0" * 64),
                     ("fit_options", '{"poles": 2}'), ("case_name", "py"), ("airfoil", "NACA 0012"),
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
        p = ds("rom/poles", np.tile([0.02, 0.3], (3, 4, 1)), "1")
        p.attrs["sharing"] = s("grid")
        p.attrs["n_poles"] = np.int64(n_poles)
        ds("rom/coefficients", np.ones((3, 4, n_poles + 2, 3, 2)), "1")
        ds("static/mach", mach, "1")
        ds("static/alpha_deg", alpha, "deg")
        ds("static/delta", np.array([0.0]), "1")
        ds("static/loads", np.array(loads, dtype=object), "1", asc)
        ds("static/values", np.zeros((3, 4, 1, 3)), "1")
        err = np.full((3, 4, 3, 2), 1e-4)
        err[1, 2, 2, 1] = 0.02  # worst: M 0.5, alpha 4, cd/W1
        ds("metrics/max_rel_error", err, "1")
        ds("metrics/rms_rel_error", err / 3, "1")
        f.create_group("provenance").attrs["fit_termination"] = s("CONVERGENCE")


def run(*args):
    return subprocess.run([AEROROM, *args], capture_output=True, text=True)


good = os.path.join(WORK, "model.h5")
write_model(good)
r = run("inspect", good)
assert r.returncode == 0, r.stderr
for want in ["3 Mach x 4 alpha = 12 points", "gamma = 0.02, 0.3", "worst entry cd/W1", "2%"]:
    assert want in r.stdout, (want, r.stdout)
r = run("inspect", good, "--json")
assert r.returncode == 0, r.stderr
j = json.loads(r.stdout)
assert j["format"] == "aerorom-model/1", j
assert j["worst_points"][0]["mach"] == 0.5 and j["worst_points"][0]["alpha_deg"] == 4.0, j["worst_points"][0]
assert j["loads"] == ["cl", "cm", "cd"] and j["motions"] == ["W0", "W1"]

v2 = os.path.join(WORK, "model_v2.h5")
write_model(v2, "aerorom-model/2.0")
r = run("inspect", v2)
assert r.returncode == 1, (r.returncode, r.stdout)
assert "aerorom-model/2.0" in r.stderr and "upgrade aerorom" in r.stderr, r.stderr
print("model table CLI checks passed")
sys.exit(0)
