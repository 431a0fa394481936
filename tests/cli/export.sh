#!/usr/bin/env bash
# `robocal export FORMAT RESULT.json -o FILE` end to end (docs/interop.md):
# simulate, calibrate, export every format; each file has its key fields;
# the camera formats print the fit error; bad input exits 2 with one line
# and writes nothing; -o equal to the input is refused.
# Usage: bash export.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok help "$robocal" export --help
for format in hand-eye urdf ur-kinematics opencv-camera ros-camera-info; do
  expect_grep "$format" "$work/help.out" "export --help does not list $format"
done

expect_ok simulate "$robocal" simulate --out "$work/sim" --seed 5 --poses 10
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json" --quiet

expect_ok hand_eye "$robocal" export hand-eye "$work/result.json" -o "$work/out/hand_eye.yaml"
expect_grep '^quaternion_xyzw: \[' "$work/out/hand_eye.yaml" "hand-eye lacks the quaternion"
expect_grep '^static_transform_publisher: "' "$work/out/hand_eye.yaml" "hand-eye lacks the tf line"

expect_ok urdf "$robocal" export urdf "$work/result.json" -o "$work/out/robot.urdf"
expect_grep '<joint name="joint_6" type="revolute">' "$work/out/robot.urdf" "urdf lacks joint_6"
expect_grep '<joint name="hand_eye" type="fixed">' "$work/out/robot.urdf" "urdf lacks the hand-eye"
if command -v xmllint > /dev/null; then
  xmllint --noout "$work/out/robot.urdf" || fail "urdf is not well-formed XML"
fi

# The simulated nominal robot has a6, alpha6, beta6 != 0: refused, then allowed with a comment.
expect_fail 2 ur_rest "$robocal" export ur-kinematics "$work/result.json" -o "$work/out/ur.yaml"
expect_grep 'joint6\.a/alpha/beta' "$work/ur_rest.err" "ur-kinematics rest not named"
expect_ok ur "$robocal" export ur-kinematics "$work/result.json" -o "$work/out/ur.yaml" \
  --allow-flange-rest
expect_grep '^# NOT in this file: the rest after wrist_3' "$work/out/ur.yaml" "rest comment missing"
for frame in shoulder upper_arm forearm wrist_1 wrist_2 wrist_3; do
  expect_grep "^  $frame:" "$work/out/ur.yaml" "ur-kinematics lacks $frame"
done
expect_grep '^  hash: calib_' "$work/out/ur.yaml" "ur-kinematics lacks the hash"

expect_ok opencv "$robocal" export opencv-camera "$work/result.json" -o "$work/out/camera.yaml"
expect_grep 'max error [0-9.e-]+ px' "$work/opencv.out" "opencv-camera does not print the fit error"
expect_grep '^camera_matrix: !!opencv-matrix' "$work/out/camera.yaml" "no camera_matrix"
expect_grep '^fit_max_error_px: ' "$work/out/camera.yaml" "no stored fit error"

expect_ok ros "$robocal" export ros-camera-info "$work/result.json" -o "$work/out/camera_info.yaml" \
  --name wrist_cam
for key in image_width image_height camera_name camera_matrix distortion_model \
           distortion_coefficients rectification_matrix projection_matrix; do
  expect_grep "^$key:" "$work/out/camera_info.yaml" "camera_info lacks $key"
done
expect_grep '^distortion_model: plumb_bob' "$work/out/camera_info.yaml" "not plumb_bob"
expect_grep '^camera_name: "wrist_cam"' "$work/out/camera_info.yaml" "--name not used"

# Failures: exit 2, one line, nothing written.
expect_fail 2 unknown_format "$robocal" export dh "$work/result.json" -o "$work/bad.txt"
expect_fail 2 missing_result "$robocal" export urdf "$work/missing.json" -o "$work/bad.txt"
expect_grep 'missing\.json' "$work/missing_result.err" "missing result not named"
printf '{"format": "robocal-result", "version": 1}\n' > "$work/broken.json"
expect_fail 2 broken_result "$robocal" export urdf "$work/broken.json" -o "$work/bad.txt"
[ "$(wc -l < "$work/broken_result.err")" -eq 1 ] || fail "broken result: not one line"
[ ! -e "$work/bad.txt" ] || fail "output written despite an error"
cp "$work/result.json" "$work/copy.json"
expect_fail 2 same_file "$robocal" export hand-eye "$work/copy.json" -o "$work/copy.json"
cmp -s "$work/result.json" "$work/copy.json" || fail "-o equal to the input overwrote it"

finish export
