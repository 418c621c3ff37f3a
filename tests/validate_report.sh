#!/bin/bash
# End to end: build a model from a small subset of sample_cfd, `aerorom validate` it, check
# metrics.json, then load index.html in headless Chromium: the page loads, every <img> points to
# an existing file, and a screenshot renders.
set -euo pipefail
: "${AEROROM:?}" "${SRC:?}" "${WORK:?}"
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }

/usr/bin/python3 "$SRC/tests/report_case.py" "$SRC" "$WORK"
"$AEROROM" build case.json -o model.h5 --poles 2 --quiet --reduce-poles > build.log 2>&1 || { cat build.log; fail "aerorom build"; }

# gnuplot missing: a clear error naming the package.
if "$AEROROM" validate model.h5 case.json -o r0 --gnuplot /nonexistent/gnuplot > e.out 2> e.err; then fail "missing gnuplot accepted"; fi
grep -q "apt-get install gnuplot-nox" e.err || { cat e.err; fail "missing-gnuplot message"; }
[ ! -e r0/index.html ] || fail "index.html left behind after an error"

"$AEROROM" validate model.h5 case.json -o report --json --quiet > validate.json || { cat validate.json; fail "aerorom validate"; }
/usr/bin/python3 - <<'PY'
import json, math, os, sys
j = json.load(open("report/metrics.json"))
s = json.load(open("validate.json"))
assert s["status"] in ("ok", "warning"), s
case = json.load(open("case.json"))
assert len(j["runs"]) == len(case["runs"]), (len(j["runs"]), len(case["runs"]))
motions = {r["motion"] for r in j["runs"]}
assert {"pitch", "plunge", "microflap", "steady", "general"} <= motions, motions
worst = 0
for r in j["runs"]:
    for load in ("cl", "cm", "cd"):
        m = r["loads"][load]
        for key in ("mean_error", "amplitude_error_pct", "phase_error_deg", "nrmse_pct", "max_error"):
            assert key in m, (r["file"], load, key)
        if r["motion"] in ("pitch", "plunge", "microflap", "general") and load in ("cl", "cm"):
            # The model is fitted to these very runs. Measured (4 poles, this subset): worst cl/cm
            # NRMSE ~11 % (pitch cm at alpha 6, clamped alpha schedule), plunge cl <= 1.3 %.
            assert m["nrmse_pct"] is not None and math.isfinite(m["nrmse_pct"]), (r["file"], load, m)
            worst = max(worst, m["nrmse_pct"])
            assert m["nrmse_pct"] < 15.0, (r["file"], load, m)
            assert abs(m["phase_error_deg"]) < 10.0, (r["file"], load, m)
            if r["motion"] == "plunge" and load == "cl":
                assert m["nrmse_pct"] < 2.0 and abs(m["phase_error_deg"]) < 1.0, (r["file"], load, m)
for p in j["plots"]:
    for ext in (".svg", ".png"):
        assert os.path.getsize(os.path.join("report", p + ext)) > 1000, p + ext
print("worst oscillatory cl/cm NRMSE %.3f %% over %d runs" % (worst, len(j["runs"])))
PY

# Headless Chromium: the page loads and every image it references exists.
CHROME=/usr/bin/chromium
[ -x "$CHROME" ] || fail "chromium not installed (apt-get install chromium)"
PROFILE=$(mktemp -d)
trap 'rm -rf "$PROFILE"' EXIT
FLAGS=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$PROFILE")
URL="file://$WORK/report/index.html"
timeout 60 "$CHROME" "${FLAGS[@]}" --dump-dom "$URL" > dom.html 2> chrome.err || { tail chrome.err; fail "chromium --dump-dom"; }
/usr/bin/python3 - <<'PY'
import html.parser, os, sys
class P(html.parser.HTMLParser):
    def __init__(s):
        super().__init__(); s.imgs = []; s.title = ""; s.intitle = False; s.rows = 0
    def handle_starttag(s, tag, a):
        a = dict(a)
        if tag == "img": s.imgs.append(a.get("src", ""))
        if tag == "title": s.intitle = True
        if tag == "tr": s.rows += 1
    def handle_endtag(s, tag):
        if tag == "title": s.intitle = False
    def handle_data(s, d):
        if s.intitle: s.title += d
p = P(); p.feed(open("dom.html").read())
assert "aerorom validation" in p.title, p.title
assert len(p.imgs) >= 5, p.imgs
for src in p.imgs:
    assert not src.startswith(("http:", "https:", "/")), "external or absolute image " + src
    assert os.path.isfile(os.path.join("report", src)), "missing image " + src
assert p.rows > 10, p.rows
print("chromium DOM: %d images, all present; %d table rows" % (len(p.imgs), p.rows))
PY
timeout 60 "$CHROME" "${FLAGS[@]}" --window-size=1300,2000 --screenshot="$WORK/screenshot.png" "$URL" > /dev/null 2>> chrome.err \
  || { tail chrome.err; fail "chromium --screenshot"; }
[ "$(stat -c %s screenshot.png)" -gt 20000 ] || fail "screenshot too small (page did not render?)"
echo "validate_report: OK"
