#!/usr/bin/env bash
# `robocal bench detect --part apriltag --quick` (a few seconds): writes the
# AprilTag CSV/JSON with one row per (tilt, tag size), both detectors find
# corners, and the noise-free corner RMS at tilt 0 is within the issue's
# 0.1 px for robocal (docs/targets-apriltag.md "Bench"); the range part
# writes its CSV/JSON with both detectors per tag-size band.
set -euo pipefail
robocal="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$robocal" bench detect --part apriltag --quick --out "$work/out" > "$work/stdout.txt"
grep -q "cornerSubPix from the truth rounded to 0.5 px" "$work/stdout.txt"
grep -q "2448 x 2440" "$work/stdout.txt"
csv="$work/out/bench_detect_apriltag.csv"
test -f "$work/out/bench_detect_apriltag.json"
test ! -e "$work/out/bench_detect.csv"  # --part apriltag skips the circle part
head -1 "$csv" | grep -q "^target,tilt_deg,tag_px,images,found,points,rms_px,bias_px"
test "$(tail -n +2 "$csv" | wc -l)" -eq 2
# tilt 0: columns 6 points, 7 rms_px, 12 opencv_points
awk -F, 'NR > 1 && $2 == 0 {
  if ($5 != 1 || $6 < 100 || $7 > 0.1 || $12 < 100) { print "bad tilt-0 row: " $0; exit 1 }
  ok = 1 }
  END { if (!ok) { print "no tilt-0 row"; exit 1 } }' "$csv"
# The range part: robocal beside OpenCV's ArUco detector, per tag-size band.
grep -q "cv::aruco::detectMarkers (DICT_APRILTAG_36h11" "$work/stdout.txt"
range="$work/out/bench_detect_apriltag_range.csv"
test -f "$work/out/bench_detect_apriltag_range.json"
head -1 "$range" | grep -q "^band,tags,robocal_tags_found,robocal_tags_pct,robocal_corners_pct,robocal_wrong_ids"
# rows ~30, 36-55, >=55, all, time; in "all": tags seen, robocal wrong ids 0
awk -F, '$1 == "all" { if ($2 < 50 || $6 != 0) { print "bad all row: " $0; exit 1 } ok = 1 }
  END { if (!ok) { print "no all row"; exit 1 } }' "$range"
echo "bench_detect_apriltag: ok"
