#!/usr/bin/env bash
# The report page in a real browser. On a small simulated cell:
# `robocal calibrate --report` writes the whole report in one go (no DISPLAY,
# own Xvfb), `robocal evaluate` + `robocal report` add the evaluation; then
# headless Chromium opens index.html from file:// and a probe script (added
# to a copy of the page) records every image's naturalWidth and every key
# number; they must all load (naturalWidth > 0), equal report.json, and the
# console must show no error. A negative control (a page with a missing
# image) must be caught by the same checks.
# Without Chromium (Debian package `chromium`, scripts/install-deps.sh) the
# test reports SKIP (exit 77, ctest SKIP_RETURN_CODE), never a pass.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
unset DISPLAY

browser=""
for name in chromium chromium-browser google-chrome; do
  if command -v "$name" > /dev/null; then browser=$(command -v "$name"); break; fi
done
if [[ -z "$browser" ]]; then
  echo "SKIP: chromium is not installed (apt-get install chromium, or bash scripts/install-deps.sh)"
  exit 77
fi

expect_ok simulate "$robocal" simulate --out "$work/sim" --poses 8
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/sim/result.json" \
  --report "$work/report" --quiet
for file in index.html report.json scene.png scene_top.png residual_field.png correlation.png \
            joint_residuals.png radial_profile.png; do
  [[ -s "$work/report/$file" ]] || fail "calibrate --report did not write $file"
done
[[ ! -e "$work/report/evaluation.png" ]] || fail "evaluation.png without an evaluation"
expect_ok evaluate "$robocal" evaluate "$work/sim/dataset.json" --result "$work/sim/result.json" \
  --truth "$work/sim/truth.json" -o "$work/sim/evaluation.json" --poses 4
expect_ok report "$robocal" report "$work/sim/result.json" --out "$work/report"
[[ -s "$work/report/evaluation.png" ]] || fail "robocal report did not draw the evaluation"

# Adds the probe to a copy of PAGE (same folder, so relative images resolve)
# and prints the dumped DOM; Chromium's log (console messages) goes to LOG.
probe_page() {
  local page="$1" log="$2" probe="${1%.html}_probe.html"
  sed 's#</body>#<script>\
var probeErrors = [];\
window.addEventListener("error", function (e) { probeErrors.push(String(e.message || e.type)); }, true);\
window.addEventListener("load", function () {\
  var out = {images: [], values: [], errors: probeErrors};\
  document.querySelectorAll("img").forEach(function (img) {\
    out.images.push({src: img.getAttribute("src"), width: img.naturalWidth});\
  });\
  document.querySelectorAll("[data-key]").forEach(function (e) {\
    out.values.push({key: e.dataset.key, value: e.dataset.value === undefined ? null : e.dataset.value,\
                     scale: e.dataset.scale === undefined ? 1 : Number(e.dataset.scale), text: e.textContent});\
  });\
  var pre = document.createElement("pre"); pre.id = "probe"; pre.textContent = JSON.stringify(out);\
  document.body.appendChild(pre);\
});\
</script></body>#' "$page" > "$probe"
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-extensions \
    --no-first-run --user-data-dir="$work/chromium-profile" --allow-file-access-from-files \
    --enable-logging=stderr --v=0 --virtual-time-budget=10000 --dump-dom "file://$probe" \
    2> "$log"
}

# Checks a probed DOM against report.json; prints what it found, exits 1 on a mismatch.
check_probe() {
  python3 - "$1" "$2" "$3" <<'PY'
import html, json, re, sys
dom, report_file, log_file = sys.argv[1:4]
text = open(dom, encoding="utf-8").read()
match = re.search(r'<pre id="probe">(.*?)</pre>', text, re.S)
if not match:
    sys.exit("FAIL: the probe did not run (no <pre id=probe> in the DOM)")
probe = json.loads(html.unescape(match.group(1)))
report = json.load(open(report_file))
problems = []
if not probe["images"]:
    problems.append("no images on the page")
for image in probe["images"]:
    if image["width"] <= 0:
        problems.append("image %s did not load (naturalWidth %d)" % (image["src"], image["width"]))
figures = [figure["file"] for figure in report["figures"]]
if sorted(i["src"] for i in probe["images"]) != sorted(figures):
    problems.append("images on the page %s != figures of report.json %s" % ([i["src"] for i in probe["images"]], figures))
def at(key):
    node = report
    for part in key.split("."):
        node = node[part]
    return node
numbers = 0
for entry in probe["values"]:
    expected = at(entry["key"])
    if expected is None:
        if entry["value"] is not None:
            problems.append("%s: page has %s, report.json null" % (entry["key"], entry["value"]))
        continue
    if json.loads(entry["value"]) != expected:
        problems.append("%s: data-value %s != report.json %r" % (entry["key"], entry["value"], expected))
    shown = entry["text"].strip()
    if isinstance(expected, bool):
        ok = shown == ("yes" if expected else "no")
    elif isinstance(expected, int):
        ok = shown == str(expected)
    else:
        value = expected * entry["scale"]
        ok = abs(float(shown) - value) <= 1e-5 * max(abs(value), 1e-300)
    if not ok:
        problems.append("%s: shown %r != report.json %r" % (entry["key"], shown, expected))
    numbers += 1
for key in ["summary.sigma0", "summary.redundancy", "summary.rms_px", "summary.converged",
            "summary.iterations"]:
    if key not in [entry["key"] for entry in probe["values"]]:
        problems.append("key number %s not on the page" % key)
console = [line for line in open(log_file, errors="replace") if "CONSOLE" in line]
problems += ["console: " + line.strip() for line in console]
problems += ["page error: " + error for error in probe["errors"]]
print("%d images loaded, %d numbers equal report.json, %d console lines" %
      (sum(1 for i in probe["images"] if i["width"] > 0), numbers, len(console)))
if problems:
    print("\n".join("FAIL: " + p for p in problems))
    sys.exit(1)
PY
}

probe_page "$work/report/index.html" "$work/chromium.log" > "$work/dom.html" ||
  fail "chromium failed on index.html (exit $?): $(tail -3 "$work/chromium.log")"
if check_probe "$work/dom.html" "$work/report/report.json" "$work/chromium.log" > "$work/check.out"; then
  cat "$work/check.out"
else
  cat "$work/check.out"; fail "index.html in Chromium"
fi

# Negative control: a missing image and a wrong number must be caught.
cp -r "$work/report" "$work/broken"
rm "$work/broken/scene.png"
sed -i 's#data-key="summary.redundancy" data-value="\([0-9]*\)">[0-9]*<#data-key="summary.redundancy" data-value="\1">7<#' \
  "$work/broken/index.html"
probe_page "$work/broken/index.html" "$work/chromium_broken.log" > "$work/dom_broken.html" || true
if check_probe "$work/dom_broken.html" "$work/broken/report.json" "$work/chromium_broken.log" \
    > "$work/check_broken.out"; then
  cat "$work/check_broken.out"; fail "the checks did not catch a missing image and a wrong number"
else
  grep -q "scene.png did not load" "$work/check_broken.out" || fail "missing image not caught"
  grep -q "summary.redundancy: shown" "$work/check_broken.out" || fail "wrong number not caught"
  echo "negative control caught: $(grep -c FAIL "$work/check_broken.out") problem(s)"
fi
finish report_page
