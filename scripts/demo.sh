#!/usr/bin/env bash
# The main job of the README: installs missing dependencies, builds, then on
# the built-in default scenario (the paper's UR5e camera cell) simulates a
# dataset, calibrates it, evaluates nominal vs calibrated and writes the
# report (OUT/report: index.html, the figures, report.json; offscreen, its
# own Xvfb, no display needed). Prints the output folder.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROBOCAL_BUILD_DIR:-$root/build}
out=${1:-$root/out/default}
# Only the command line and its plugins: the tests are not built for the demo.
ROBOCAL_BUILD_DIR=$build ROBOCAL_BUILD_TARGET=robocal_with_plugins bash "$root/scripts/build.sh" >/dev/null
robocal="$build/app/robocal"
"$robocal" simulate --out "$out"
"$robocal" calibrate "$out/dataset.json" -o "$out/result.json"
"$robocal" evaluate "$out/dataset.json" --result "$out/result.json" --truth "$out/truth.json" -o "$out/evaluation.json"
"$robocal" report "$out/result.json" --out "$out/report"
echo "robocal: results written to $out; open $out/report/index.html"
