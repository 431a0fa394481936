#!/usr/bin/env bash
# `robocal bench detect --part apriltag --quick` (a few seconds): writes the
# AprilTag CSV/JSON with one row per (tilt, tag size), both detectors find
# corners, and the noise-free corner RMS at tilt 0 is within the issue's
# 0.1 px for robocal (docs/targets-apriltag.md "Bench").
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
echo "bench_detect_apriltag: ok"
