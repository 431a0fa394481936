#!/usr/bin/env bash
# The image-level pipeline from the command line (docs/adjustment.md "Image
# datasets and circle-centre bias"): `robocal simulate --images`, then
# `robocal calibrate` on the images (detection runs inside). An image without
# the target is one line and skipped; the circle-centre bias correction is
# reported, and off with --no-bias-correction; pre-extracted points are
# corrected only with --correct-pre-extracted; an unreadable image exits 2
# and names the file, leaving no result.
# Usage: bash image_pipeline.sh PATH/TO/robocal
set -u
robocal="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$robocal" simulate --out "$work/sim" --seed 3 --poses 8 --images --image-noise-grey 2 \
  > /dev/null || { echo "FAIL: simulate --images failed"; exit 1; }
[ -f "$work/sim/dataset_images.json" ] ||
  { echo "FAIL: simulate --images wrote no dataset_images.json"; exit 1; }
cp "$here/../data/circles/blank_320x240.png" "$work/sim/images/blank.png"
printf 'not a png' > "$work/sim/images/broken.png"

# simulate's image-level dataset as it is.
"$robocal" calibrate "$work/sim/dataset_images.json" -o "$work/direct.json" > "$work/direct.txt" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "calibrate on dataset_images.json: exit $rc: $(cat "$work/direct.txt")"
grep -q 'detection: target found in 8 of 8 images' "$work/direct.txt" ||
  fail "dataset_images.json: detection summary: $(grep detection "$work/direct.txt")"

# The same plus one capture (the joints of the first) whose image is $1.
# awk on SaveDataset's layout (one "joints" line per capture, one station),
# to need no JSON tool.
make_dataset() {
  awk -v extra="$1" '
    /"captures": \[/ { in_captures = 1 }
    in_captures && /"joints": \[/ && first_joints == "" { first_joints = $0 }
    in_captures && /^      \]/ {
      print previous ","
      print "        {"
      print first_joints  # ends with "," (an "image" line followed it)
      print "          \"image\": \"" extra "\""
      print "        }"
      in_captures = 0; previous = $0; next
    }
    { if (NR > 1) print previous; previous = $0 }
    END { print previous }
  ' "$work/sim/dataset_images.json"
}
make_dataset images/blank.png > "$work/sim/images.json" || fail "cannot write the image dataset"
make_dataset images/broken.png > "$work/sim/broken.json" || fail "cannot write the broken dataset"

"$robocal" calibrate "$work/sim/images.json" -o "$work/result.json" > "$work/stdout.txt" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "calibrate on images: exit $rc: $(cat "$work/stdout.txt")"
grep -q 'stations\[0\].captures\[8\] (.*blank.png): target not found.*skipped' "$work/stdout.txt" ||
  fail "image without target not reported in one line: $(cat "$work/stdout.txt")"
grep -q 'detection: target found in 8 of 9 images' "$work/stdout.txt" ||
  fail "detection summary missing: $(grep detection "$work/stdout.txt")"
grep -q 'circle-centre bias correction: [0-9]* points corrected, mean 0\.0[0-9]* px' "$work/stdout.txt" ||
  fail "bias correction not reported: $(cat "$work/stdout.txt")"
grep -q '"converged": true' "$work/result.json" || fail "result.json: not converged"
# The detected points carry ~0.02 px noise (2 grey levels of image noise).
sigma0=$(sed -n 's/.*sigma0 = \([0-9.]*\) px.*/\1/p' "$work/stdout.txt")
awk -v s="$sigma0" 'BEGIN { exit !(s > 0 && s < 0.1) }' ||
  fail "sigma0 on rendered images \"$sigma0\" px, expected in (0, 0.1)"

"$robocal" calibrate "$work/sim/images.json" -o "$work/plain.json" --no-bias-correction \
  > "$work/plain.txt" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "--no-bias-correction: exit $rc"
grep -q 'circle-centre bias' "$work/plain.txt" && fail "--no-bias-correction still corrects"

# Pre-extracted points of a simulated dataset are projected circle centres:
# not corrected unless asked for.
"$robocal" calibrate "$work/sim/dataset.json" -o "$work/points.json" > "$work/points.txt" 2>&1 ||
  fail "calibrate on the observation-level dataset failed: $(cat "$work/points.txt")"
grep -q 'circle-centre bias' "$work/points.txt" && fail "pre-extracted points corrected by default"
"$robocal" calibrate "$work/sim/dataset.json" -o "$work/points.json" --correct-pre-extracted \
  > "$work/points.txt" 2>&1 || fail "--correct-pre-extracted failed"
grep -q 'circle-centre bias correction: [0-9]* points corrected' "$work/points.txt" ||
  fail "--correct-pre-extracted did not correct"

"$robocal" calibrate "$work/sim/broken.json" -o "$work/broken_result.json" \
  > /dev/null 2> "$work/stderr.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "unreadable image: exit $rc, expected 2"
grep -q 'broken.png' "$work/stderr.txt" || fail "unreadable image not named: $(cat "$work/stderr.txt")"
[ "$(wc -l < "$work/stderr.txt")" -eq 1 ] || fail "unreadable image: more than one line on stderr"
[ -e "$work/broken_result.json" ] && fail "unreadable image left a result file"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "image_pipeline: all checks passed"
