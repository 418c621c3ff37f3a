"""Bad-input corpus: every case of cases.txt run against the CLI in one scratch directory.

For each case: the exit status and a message fragment must match; the messages must be short
(<= 4 KiB) and free of raw control characters; the command must finish within 10 s; and no file
may be left behind or changed, apart from the outputs a case declares (writes=FILE), which must
hold no NaN or Inf and are then removed. Further fragments (and="...") must all appear too.
Env: AEROROM (CLI), SRC (source tree), WORK (scratch directory)."""
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import time

AEROROM, SRC, WORK = os.environ["AEROROM"], os.environ["SRC"], os.environ["WORK"]
HERE = os.path.dirname(os.path.abspath(__file__))


def snapshot():
    s = {}
    for root, dirs, files in os.walk(WORK):
        for n in dirs + files:
            p = os.path.join(root, n)
            rel = os.path.relpath(p, WORK)
            if os.path.islink(p):
                s[rel] = "link:" + os.readlink(p)
            elif os.path.isdir(p):
                s[rel] = "dir"
            elif os.path.getsize(p) > (8 << 20):
                st = os.stat(p)
                s[rel] = f"big:{st.st_size}:{st.st_mtime_ns}"
            else:
                s[rel] = hashlib.sha1(open(p, "rb").read()).hexdigest()
    return s


def setup():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    r = subprocess.run([AEROROM, "build", os.path.join(SRC, "sample_cfd/naca0012_microflap/case.json"), "-o",
                        "model.h5", "--spectra", "spectra.h5", "-q"], cwd=WORK, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("setup: build of the sample failed: " + r.stderr)
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_inputs.py"), SRC], cwd=WORK, check=True)


def parse_cases():
    cases = []
    for ln, line in enumerate(open(os.path.join(HERE, "cases.txt")), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        tok = shlex.split(line)
        name, status, fragment, rest = tok[0], int(tok[1]), tok[2], tok[3:]
        writes = [t[len("writes="):] for t in rest if t.startswith("writes=")]
        also = [t[len("and="):] for t in rest if t.startswith("and=")]
        args = [t for t in rest if not t.startswith(("writes=", "and="))]
        cases.append((ln, name, status, [fragment] + also, writes, args))
    return cases


BAD_NUMBER = re.compile(r"(?<![A-Za-z_])(nan|inf)(?![A-Za-z_])", re.I)


def run_case(name, status, fragments, writes, args):
    before = snapshot()
    t0 = time.monotonic()
    try:
        r = subprocess.run([AEROROM] + args, cwd=WORK, capture_output=True, timeout=10)
    except subprocess.TimeoutExpired:
        return ["took more than 10 s"]
    dt = time.monotonic() - t0
    out = r.stdout.decode("utf-8", "replace") + r.stderr.decode("utf-8", "replace")
    problems = []
    if r.returncode != status:
        problems.append(f"exit {r.returncode}, expected {status}")
    for fragment in fragments:
        if fragment not in out:
            problems.append(f"message lacks {fragment!r}")
    if len(r.stderr) > 4096:
        problems.append(f"stderr is {len(r.stderr)} bytes")
    if re.search(rb"[\x00-\x08\x0b-\x1f\x7f]", r.stderr):
        problems.append("raw control characters on stderr")
    for w in writes:
        p = os.path.join(WORK, w)
        if not os.path.exists(p):
            problems.append(f"declared output {w} missing")
            continue
        if w.endswith((".csv", ".c81", ".dat", ".txt")) and BAD_NUMBER.search(open(p, errors="replace").read()):
            problems.append(f"{w} holds NaN or Inf")
        shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    after = snapshot()
    for k in sorted(set(before) | set(after)):
        if before.get(k) != after.get(k):
            problems.append(f"{k}: {'left behind' if k not in before else 'removed' if k not in after else 'changed'}")
    if problems:
        problems.append("output: " + out.strip()[:600])
    return problems, dt


def main():
    setup()
    cases = parse_cases()
    names = [c[1] for c in cases]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        sys.exit(f"duplicate case names: {sorted(dup)}")
    failed = 0
    slowest = (0.0, "")
    for ln, name, status, fragments, writes, args in cases:
        res = run_case(name, status, fragments, writes, args)
        problems, dt = res if isinstance(res, tuple) else (res, 10.0)
        slowest = max(slowest, (dt, name))
        if problems:
            failed += 1
            print(f"FAIL {name} (cases.txt:{ln}): " + "; ".join(problems))
    print(f"bad inputs: {len(cases) - failed} of {len(cases)} cases pass (slowest {slowest[1]}: {slowest[0]:.2f} s)")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
