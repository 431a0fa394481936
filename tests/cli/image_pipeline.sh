#!/usr/bin/env bash
# The image-level pipeline from the command line (docs/adjustment.md "Image
# datasets and circle-centre bias"): `robocal simulate --images`, then
# `robocal calibrate` on the images (detection runs inside). An image without
# the target is one line and skipped; the circle-centre bias correction is
# reported, and off with --no-bias-correction; pre-extracted points are
# corrected only with --correct-pre-extracted; two captures with swapped joint
# readings are rejected by name; an unreadable image exits 2
# and names the file, leaving no result.
# Usage: bash image_pipeline.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

"$robocal" simulate --out "$work/sim" --seed 3 --poses 8 --images --image-noise-grey 2 \
  > /dev/null || { echo "FAIL: simulate --images failed"; exit 1; }
[ -f "$work/sim/dataset_images.json" ] ||
  { echo "FAIL: simulate --images wrote no dataset_images.json"; exit 1; }
cp "$here/../data/circles/blank_1280x1024.png" "$work/sim/images/blank.png"
printf 'not a png' > "$work/sim/images/broken.png"

# simulate's image-level dataset as it is.
expect_ok direct "$robocal" calibrate "$work/sim/dataset_images.json" -o "$work/direct.json"
expect_grep 'detection: target found in 8 of 8 images' "$work/direct.out" \
  "dataset_images.json: detection summary"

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

expect_ok images "$robocal" calibrate "$work/sim/images.json" -o "$work/result.json"
cp "$work/images.out" "$work/stdout.txt"
grep -q 'stations\[0\].captures\[8\] (.*blank.png): target not found.*skipped' "$work/stdout.txt" ||
  fail "image without target not reported in one line: $(cat "$work/stdout.txt")"
grep -q 'detection: target found in 8 of 9 images' "$work/stdout.txt" ||
  fail "detection summary missing: $(grep detection "$work/stdout.txt")"
grep -q 'circle-centre bias correction: [0-9]* points corrected, mean 0\.0[0-9]* px' "$work/stdout.txt" ||
  fail "bias correction not reported: $(cat "$work/stdout.txt")"
grep -q '"converged": true' "$work/result.json" 2> /dev/null || fail "result.json: not converged"
# The detected points carry ~0.02 px noise (2 grey levels of image noise).
sigma0=$(sed -n 's/.*sigma0 = \([0-9.]*\) px.*/\1/p' "$work/stdout.txt")
awk -v s="$sigma0" 'BEGIN { exit !(s > 0 && s < 0.1) }' ||
  fail "sigma0 on rendered images \"$sigma0\" px, expected in (0, 0.1)"

expect_ok plain "$robocal" calibrate "$work/sim/images.json" -o "$work/plain.json" \
  --no-bias-correction
if grep -q 'circle-centre bias' "$work/plain.out"; then fail "--no-bias-correction still corrects"; fi

# Pre-extracted points of a simulated dataset are projected circle centres:
# not corrected unless asked for.
expect_ok points "$robocal" calibrate "$work/sim/dataset.json" -o "$work/points.json"
if grep -q 'circle-centre bias' "$work/points.out"; then
  fail "pre-extracted points corrected by default"
fi
expect_ok corrected "$robocal" calibrate "$work/sim/dataset.json" -o "$work/points.json" \
  --correct-pre-extracted
expect_grep 'circle-centre bias correction: [0-9]* points corrected' "$work/corrected.out" \
  "--correct-pre-extracted did not correct"

# Issue 22 (a): captures 2 and 5 with swapped joint readings (their one-line
# "joints" arrays exchanged) are rejected by name with the bias correction on, as on
# the points dataset (the gross-error tests never ran on images: sigma0
# 122 px, "0 capture(s) rejected").
awk '/"joints": \[[^]]*\]/ { ++n; if (n == 3 || n == 6) { line[n] = $0; held[NR] = n } }
     { text[NR] = $0 }
     END { for (i = 1; i <= NR; ++i) print (i in held ? line[held[i] == 3 ? 6 : 3] : text[i]) }' \
  "$work/sim/dataset_images.json" > "$work/sim/swapped.json" || fail "cannot write the swapped dataset"
expect_ok swapped "$robocal" calibrate "$work/sim/swapped.json" -o "$work/swapped.json"
expect_grep 'circle-centre bias correction: [0-9]* points corrected' "$work/swapped.out" \
  "swapped joints: no bias correction"
expect_grep 'gross errors: [0-9]+ point\(s\), 2 capture\(s\) rejected' "$work/swapped.out" \
  "swapped joints: not both captures rejected"
expect_grep 'rejected capture stations\[0\]\.captures\[2\]:' "$work/swapped.out" \
  "swapped joints: capture 2 not rejected by name"
expect_grep 'rejected capture stations\[0\]\.captures\[5\]:' "$work/swapped.out" \
  "swapped joints: capture 5 not rejected by name"

expect_fail 2 broken "$robocal" calibrate "$work/sim/broken.json" -o "$work/broken_result.json"
expect_grep 'broken\.png' "$work/broken.err" "unreadable image not named"
[ "$(wc -l < "$work/broken.err")" -eq 1 ] || fail "unreadable image: more than one line on stderr"
if [ -e "$work/broken_result.json" ]; then fail "unreadable image left a result file"; fi

finish image_pipeline
