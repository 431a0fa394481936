#!/usr/bin/env bash
# The report of a 3D sensor (docs/report.md "3D sensors"): calibrate
# --report on a small simulated paper-3d cell writes the figures that apply
# to scans (the cell with the CAD object, a scan and the sensor frusta; the
# scans coloured by residual; the correlation) and index.html, none of the
# camera-only ones; report.json tells the scan figure's RMS, which is near
# the simulated noise; then evaluate + report adds the evaluation in mm.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
unset DISPLAY

expect_ok sim "$robocal" simulate --scenario paper-3d -o "$work/sim" --poses 8 --seed 3 \
  --cloud-stride 8
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/sim/result.json" \
  --report "$work/report" --quiet
for file in scene.png scene_top.png scan_residuals.png correlation.png report.json index.html; do
  [[ -s "$work/report/$file" ]] || fail "calibrate --report: $file missing"
done
for file in residual_vectors.png residual_field.png radial_profile.png residuals_per_image.png \
            joint_residuals.png evaluation.png; do
  [[ ! -e "$work/report/$file" ]] || fail "calibrate --report: camera-only or unasked $file written"
done
python3 - "$work/report/report.json" "$work/sim/result.json" <<'PY' || fail "report.json of the scans"
import json, sys
report = json.load(open(sys.argv[1]))
result = json.load(open(sys.argv[2]))
scene = report["images"]["scene.png"]
residuals = report["images"]["scan_residuals.png"]
print("scene:", scene)
print("scan residuals:", residuals)
ok = scene["camera_poses"] == 8 and scene["mesh_triangles"] > 4 and scene["scan_points"] > 500
ok &= scene["robot_joints"] == 6
# Simulated noise 0.5 mm: the measured points' RMS point-to-plane distance is near it.
ok &= 0.35 < residuals["rms_distance_mm"] < 0.8 and residuals["points"] > 1000
ok &= abs(report["summary"]["rms_distance_mm"] - result["rms_distance_m"] * 1e3) < 1e-9
ok &= report["summary"]["sigma0_unit"] == "m"
sys.exit(0 if ok else 1)
PY
expect_grep 'RMS point-to-plane distance' "$work/report/index.html" "the page shows the RMS distance"

expect_ok evaluate "$robocal" evaluate "$work/sim/dataset.json" --result "$work/sim/result.json" \
  --truth "$work/sim/truth.json" --poses 4 -o "$work/sim/evaluation.json"
expect_ok report "$robocal" report "$work/sim/result.json" --out "$work/report2" --quiet
[[ -s "$work/report2/evaluation.png" ]] || fail "report: evaluation.png missing"
expect_grep '"E_RMS_mm"' "$work/report2/report.json" "E_RMS of the scans in mm"
expect_grep 'E<sub>RMS</sub> \[mm\]' "$work/report2/index.html" "the page shows E_RMS in mm"
finish report_scans
