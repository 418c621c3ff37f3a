"""CLI check of model tables: a model file written independently with h5py (tests/rom_model.py) from the layout in
schemas/model.md is accepted by `aerorom inspect` (text and --json), and a file of an unknown
major version is refused with exit 1 and advice. Env: AEROROM (CLI), WORK (scratch dir)."""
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


def write_model(path, fmt="aerorom-model/1.0"):
    mach, alpha = np.array([0.3, 0.5, 0.7]), np.array([-2.0, 0.0, 4.0, 8.0])
    n_poles = 2
    err = np.full((3, 4, 3, 2), 1e-4)
    err[1, 2, 2, 1] = 0.02  # worst: M 0.5, alpha 4, cd/W1
    rom_model.write_table(path, fmt=fmt, case_name="py", airfoil="NACA 0012", software="h5py test writer",
                          source_manifest="case.json", fit_options='{"poles": 2}', mach=mach, alpha=alpha,
                          loads=["cl", "cm", "cd"], motions=["W0", "W1"], poles=np.tile([0.02, 0.3], (3, 4, 1)),
                          coefficients=np.ones((3, 4, n_poles + 2, 3, 2)), static_alpha=alpha,
                          static_values=np.zeros((3, 4, 1, 3)), max_rel_error=err)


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
