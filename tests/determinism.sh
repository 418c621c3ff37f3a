#!/usr/bin/env bash
# Determinism: the ingest thread count changes no dataset or attribute, and two fits of the same
# spectra differ only in their `created` attributes (and the run times of fit_summary). Env: AEROROM (CLI), SRC, WORK.
set -euo pipefail
: "${AEROROM:?}" "${SRC:?}" "${WORK:?}"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK"
case="$SRC/sample_cfd/naca0012_microflap/case.json"
"$AEROROM" ingest "$case" -o s1.h5 --threads 1 -q
"$AEROROM" ingest "$case" -o s2.h5 --threads 2 -q
"$AEROROM" fit s1.h5 -o m1.h5 --threads 2 -q
"$AEROROM" fit s1.h5 -o m2.h5 --threads 2 -q
/usr/bin/python3 - <<'PY'
import h5py, numpy as np, sys

def items(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            for k, v in obj.attrs.items():
                if k != "created":
                    out[f"{name}@{k}"] = v
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        visit("/", f)
        f.visititems(visit)
    return out

bad = 0
for a, b in (("s1.h5", "s2.h5"), ("m1.h5", "m2.h5")):
    x, y = items(a), items(b)
    if set(x) != set(y):
        print(f"{a} vs {b}: objects differ: {sorted(set(x) ^ set(y))[:5]}"); bad += 1
    for k in sorted(set(x) & set(y)):
        u, v = np.asarray(x[k]), np.asarray(y[k])
        if u.dtype.kind == "O" or v.dtype.kind == "O":
            same = u.tolist() == v.tolist()
        else:
            same = u.shape == v.shape and u.tobytes() == v.tobytes()
        if k.endswith("@fit_summary") or k.endswith("@ingest_summary"):
            continue  # run times
        if not same:
            print(f"{a} vs {b}: {k} differs"); bad += 1
    with h5py.File(a, "r") as f, h5py.File(b, "r") as g:
        assert "created" in f.attrs and "created" in g.attrs
print("determinism:", "PASS" if not bad else f"{bad} differences")
sys.exit(1 if bad else 0)
PY
