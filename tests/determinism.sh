#!/usr/bin/env bash
# Determinism: the thread count of ingest and of fit changes no dataset or attribute, and two fits of
# the same spectra differ only in their `created` attributes (and the run times of fit_summary).
# Every dataset is compared bit for bit. Env: AEROROM (CLI), SRC, WORK.
set -euo pipefail
: "${AEROROM:?}" "${SRC:?}" "${WORK:?}"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK"
case="$SRC/sample_cfd/naca0012_microflap/case.json"
"$AEROROM" ingest "$case" -o s1.h5 --threads 1 -q
"$AEROROM" ingest "$case" -o s2.h5 --threads 2 -q
"$AEROROM" fit s1.h5 -o m1.h5 --threads 2 -q
"$AEROROM" fit s1.h5 -o m2.h5 --threads 2 -q
"$AEROROM" fit s1.h5 -o m3.h5 --threads 1 -q
/usr/bin/python3 - <<'PY'
import h5py, json, numpy as np, sys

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
for a, b in (("s1.h5", "s2.h5"), ("m1.h5", "m2.h5"), ("m1.h5", "m3.h5")):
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
        if k.endswith("@fit_options") and b == "m3.h5":  # the options record the thread count asked for
            opts = [json.loads(w.decode() if isinstance(w, bytes) else str(w)) for w in (x[k], y[k])]
            assert opts[0].pop("threads") == 2 and opts[1].pop("threads") == 1, opts
            same = opts[0] == opts[1]
        if not same:
            d = (f" (max |difference| {np.max(np.abs(u - v)):.3g})" if u.dtype.kind == "f" and u.shape == v.shape else "")
            print(f"{a} vs {b}: {k} differs{d}"); bad += 1
    with h5py.File(a, "r") as f, h5py.File(b, "r") as g:
        assert "created" in f.attrs and "created" in g.attrs
print("determinism:", "PASS" if not bad else f"{bad} differences")
sys.exit(1 if bad else 0)
PY
