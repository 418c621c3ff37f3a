#!/usr/bin/python3
"""Validates every case manifest in the repository against schemas/case.schema.json, and checks
that the schema rejects the invalid manifests the C++ reader rejects (lib/src/ingest/case_test.cpp).
A manifest is any *.json file whose top-level "format" starts with "aerorom-case/".
Run: SRC=<source dir> /usr/bin/python3 tests/test_schema.py"""
import copy
import json
import os
import pathlib
import sys

import jsonschema

src = pathlib.Path(os.environ.get("SRC", pathlib.Path(__file__).resolve().parent.parent))
schema = json.loads((src / "schemas" / "case.schema.json").read_text())
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
passed, failed = 0, 0


def report(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAIL:", what)


skip_dirs = {".git", "node_modules"}
manifests = []
for p in sorted(src.rglob("*.json")):
    rel = p.relative_to(src)
    if any(part in skip_dirs or part.startswith("build") for part in rel.parts[:-1]):
        continue
    try:
        text = p.read_text()
    except (UnicodeDecodeError, OSError):
        continue
    if "aerorom-case/" not in text:
        continue
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        report(False, f"{rel}: not JSON ({e})")
        continue
    if isinstance(doc, dict) and str(doc.get("format", "")).startswith("aerorom-case/"):
        manifests.append((rel, doc))

report(len(manifests) > 0, "no manifests found in the repository")
for rel, doc in manifests:
    errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.path))
    for e in errors:
        print(f"  {rel}: {'/'.join(map(str, e.path)) or '(root)'}: {e.message}")
    report(not errors, f"{rel} does not validate")

base = {"format": "aerorom-case/1", "name": "t", "chord_m": 0.5, "speed_of_sound_mps": 340,
        "runs": [{"file": "a.csv", "mach": 0.5, "alpha_deg": 2, "k": 0.1, "motion": "pitch"}]}
report(validator.is_valid(base), "the base manifest of the invalid cases must itself be valid")


def variant(change):
    d = copy.deepcopy(base)
    change(d)
    return d


def set_run(**kw):
    def f(d):
        for k, v in kw.items():
            if v is None:
                d["runs"][0].pop(k, None)
            else:
                d["runs"][0][k] = v
    return f


invalid = {
    "wrong format version": variant(lambda d: d.update(format="aerorom-case/2")),
    "unknown top-level field": variant(lambda d: d.update(colour="red")),
    "missing chord_m": variant(lambda d: d.pop("chord_m")),
    "unknown run field": variant(set_run(amp=1)),
    "missing mach": variant(set_run(mach=None)),
    "mach 1.2": variant(set_run(mach=1.2)),
    "mach 0": variant(set_run(mach=0)),
    "unknown motion": variant(set_run(motion="twist")),
    "oscillatory without k": variant(set_run(k=None, motion="plunge")),
    "negative k": variant(set_run(k=-0.1, motion="W1")),
    "steady with k": variant(set_run(motion="steady")),
    "unknown format": variant(set_run(format="foam", motion="steady", k=None)),
    "microflap motion without control surface": variant(set_run(motion="microflap")),
    "flap motion with a microflap": variant(lambda d: (d.update(control_surface={"type": "microflap", "x_c": 0.9}),
                                                       d["runs"][0].update(motion="flap"))),
    "unknown control surface": variant(lambda d: d.update(control_surface={"type": "gurney", "x_c": 0.9})),
    "plain flap without x_c": variant(lambda d: d.update(control_surface={"type": "plain_flap"})),
    "unknown load": variant(lambda d: d.update(loads=["cl", "cx"])),
    "chm without control surface": variant(lambda d: d.update(loads=["cl", "chm"])),
    "openfoam pitch without amplitude": variant(set_run(format="openfoam")),
    "su2 plunge without amplitude": variant(set_run(format="su2", motion="plunge")),
    "openfoam W0": variant(set_run(format="openfoam", motion="W0")),
    "time_step_s on csv": variant(set_run(time_step_s=0.01)),
    "delta_mean without control surface": variant(set_run(delta_mean=1)),
    "empty runs": variant(lambda d: d.update(runs=[])),
}
for what, doc in invalid.items():
    report(not validator.is_valid(doc), f"schema accepts an invalid manifest: {what}")

valid = {
    "openfoam pitch with amplitude": variant(set_run(format="openfoam", amplitude_deg=1)),
    "su2 with time step": variant(set_run(format="su2", amplitude_deg=1, time_step_s=1e-4)),
    "polar without motion": variant(lambda d: d.update(runs=[{"file": "p.csv", "format": "polar", "mach": 0.5}])),
    "microflap case": variant(lambda d: (d.update(control_surface={"type": "microflap", "x_c": 0.94},
                                                  loads=["cl", "cm", "cd", "chm"]),
                                         d["runs"][0].update(motion="microflap", delta_mean=0.0075))),
}
for what, doc in valid.items():
    errs = [e.message for e in validator.iter_errors(doc)]
    report(not errs, f"schema rejects a valid manifest: {what}: {errs}")

print(f"{passed} passed, {failed} failed ({len(manifests)} manifests in the repository)")
sys.exit(1 if failed else 0)
