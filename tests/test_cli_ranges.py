"""Every range a command's help states is enforced, with the flag named: for each option of
ingest, build, fit, export, validate, eval and rotor whose help ends in "(default D; RANGE)" (the
options tables' help), values just outside RANGE, and NaN for a real, exit 1 with
"command line: --flag = VALUE" on stderr, before any input is read (the inputs named here do not
exist) and without writing the output. A flag whose help promises a range the command does not
check, or a check that runs only after the work, fails here. Env: AEROROM (CLI), WORK (scratch)."""
import math
import os
import re
import shutil
import subprocess

AEROROM = os.environ["AEROROM"]
WORK = os.environ["WORK"]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)

# required arguments (files that do not exist: a range error must come first)
COMMANDS = {
    "ingest": ["case.json", "-o", "out.h5"],
    "build": ["case.json", "-o", "out.h5"],
    "fit": ["spectra.h5", "-o", "out.h5"],
    "export": ["openfast", "model.h5", "-o", "out.dat", "--mach", "0.5"],
    "validate": ["model.h5", "case.json", "-o", "out"],
    "eval": ["model.h5", "--motion", "motion.csv", "-o", "out.csv"],
    "rotor": ["rotor.json", "-o", "out"],
}


def ranged_options(help_text):
    """(flag, is_int, range text) of every option whose help states "(default D; RANGE)"."""
    text = " ".join(help_text.split())
    out = []
    for m in re.finditer(r"(--[a-z0-9-]+)(?:,[^ ]+)? (INT|FLOAT)\b", text):
        flag, kind = m.group(1), m.group(2)
        nxt = re.search(r" --?[a-z]", text[m.end():])
        chunk = text[m.end(): m.end() + nxt.start()] if nxt else text[m.end():]
        d = re.search(r"\(default [^;()]*; ((?:[\[(][^\])]*[\])])|(?:>=?|<=?) [-0-9.e+]+)\)\s*$", chunk)
        if not d:
            continue
        rng = d.group(1)
        out.append((flag, kind == "INT", rng))
    return out


def bad_values(rng, is_int):
    """Values just outside the range text: "[a, b]", "(a, b)", "[a, b)", "> a", ">= a"."""
    m = re.fullmatch(r"([\[(])([-0-9.e+]+), ([-0-9.e+]+)([\])])", rng)
    vals = []
    if m:
        lo, hi = float(m.group(2)), float(m.group(3))
        step = 1 if is_int else max(1e-3 * (hi - lo), 1e-9)
        vals += [lo if m.group(1) == "(" else lo - step, hi if m.group(4) == ")" else hi + step]
    else:
        m = re.fullmatch(r"(>=|>) ([-0-9.e+]+)", rng)
        assert m, f"range text not understood: {rng!r}"
        lo = float(m.group(2))
        vals.append(lo if m.group(1) == ">" else lo - (1 if is_int else 0.5))
    if is_int:
        return [str(int(v)) for v in vals]
    return [repr(v) for v in vals] + ["nan"]


checked = 0
for cmd, args in COMMANDS.items():
    h = subprocess.run([AEROROM, cmd, "--help"], capture_output=True, text=True, check=True).stdout
    options = ranged_options(h)
    assert options, f"{cmd}: no ranged option found in its help"
    for flag, is_int, rng in options:
        for v in bad_values(rng, is_int):
            base = list(args)
            if flag in base:  # a required option under test: its value replaced
                del base[base.index(flag): base.index(flag) + 2]
            argv = [AEROROM, cmd] + base + [flag, v]
            r = subprocess.run(argv, capture_output=True, text=True, cwd=WORK)
            assert r.returncode == 1, f"{' '.join(argv[1:])}: exit {r.returncode}: {r.stderr}"
            assert f"command line: {flag} = " in r.stderr, f"{' '.join(argv[1:])}: {r.stderr}"
            assert "expected" in r.stderr, r.stderr
            checked += 1
    left = sorted(os.listdir(WORK))
    assert left == [], f"{cmd}: left {left}"
print(f"test_cli_ranges: {checked} out-of-range values refused by flag over {len(COMMANDS)} commands")
