#!/usr/bin/env bash
# Robots from URDF on the command line (docs/kinematics.md "Robots from
# URDF", docs/dataset-format.md "Robot"): a dataset whose robot is a URDF
# with a mimic joint on its chain is a coupled robot: its captures carry one
# reading less, and the wrong count is refused in one line naming the file and
# the field (validate and calibrate, exit 2); a scenario whose robot is
# {"urdf": ..., "tip_link": ...} simulates, and the dataset calibrates
# noise-free to sub-micropixel residuals; a URDF given as "arm.urdf" beside the
# dataset is read, and the several-leaves error shows the object form.
# Usage: bash urdf_robot.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
share="$here/../../share"

# A two-axis arm whose second joint mimics the first (a coupled gripper-like chain).
cat > "$work/coupled.urdf" <<'XML'
<robot name="coupled">
  <link name="base"/><link name="l1"/><link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="tool0"/>
    <origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/><mimic joint="j1" multiplier="-1"/></joint>
</robot>
XML
write_dataset() {  # $1 file, $2 robot JSON, $3 joints_deg (default [10, -20])
  cat > "$1" <<JSON
{
  "format": "robocal-dataset",
  "version": 1,
  "robot": $2,
  "sensor": {"plugin": "camera", "image_size_px": [1280, 1024], "distortion": "division",
             "start": {"c": 0.008, "kappa": 0, "sx": 5.2e-6, "sy": 5.2e-6, "cx": 640, "cy": 512}},
  "target": {"control_points": [[0, 0, 0, 0], [1, 0.04, 0, 0], [2, 0, 0.04, 0]]},
  "stations": [{"captures": [
    {"joints_deg": ${3:-[10, -20]}, "points": [[0, 516.9, 635.1], [1, 640.0, 635.1], [2, 516.9, 512.6]]}
  ]}]
}
JSON
}
# The mimic joint is a coupling (q2 = -q1): the captures carry one reading.
# Two readings are refused in one line by validate and calibrate; one validates.
write_dataset "$work/mimic.json" '"coupled.urdf"'
mimic_line='stations\[0\]\.captures\[0\]\.joints_deg: expected an array of 1 number \(robot coupled has 1 joint reading for its 2 coupled joints\), got an array of 2 elements'
for command in validate calibrate; do
  args=("$work/mimic.json")
  [[ "$command" == calibrate ]] && args+=(-o "$work/out/result.json" --quiet)
  expect_fail 2 "mimic_$command" "$robocal" "$command" "${args[@]}"
  expect_grep "mimic.json: $mimic_line$" "$work/mimic_$command.err" "mimic: wrong reading count refused by $command"
  lines=$(wc -l < "$work/mimic_$command.err")
  [[ "$lines" -eq 1 ]] || fail "mimic $command: $lines lines on stderr, expected 1: $(cat "$work/mimic_$command.err")"
done
[[ ! -e "$work/out/result.json" ]] || fail "refused calibrate wrote a result"
write_dataset "$work/mimic_ok.json" '"coupled.urdf"' '[10]'
expect_ok mimic_ok "$robocal" validate "$work/mimic_ok.json" --no-plugin-check
expect_grep 'robot: +coupled, 2 joints \(2 revolute, 0 prismatic\), coupled: 1 readings, q = C r \+ q0' \
  "$work/mimic_ok.out" "validate shows the coupled URDF robot"

# Without the mimic the same file is a 2-joint robot; with a second leaf the
# error names the leaves, and the object form picks the tip.
sed -e 's#<mimic joint="j1" multiplier="-1"/>##' \
    -e 's#<link name="tool0"/>#<link name="tool0"/><link name="camera"/>#' \
    -e 's#</robot>#  <joint name="cam" type="fixed"><parent link="l1"/><child link="camera"/></joint>\n</robot>#' \
    "$work/coupled.urdf" > "$work/two_leaves.urdf"
write_dataset "$work/two_leaves.json" '"two_leaves.urdf"'
expect_fail 2 two_leaves "$robocal" validate "$work/two_leaves.json" --no-plugin-check
expect_grep 'the tree has 2 leaf links \("camera", "tool0"\): give the tip, e.g. \{"urdf": ' "$work/two_leaves.err" "leaves listed"
write_dataset "$work/tip.json" '{"urdf": "two_leaves.urdf", "tip_link": "tool0"}'
expect_ok tip "$robocal" validate "$work/tip.json" --no-plugin-check
expect_grep 'robot: +coupled, 2 joints \(2 revolute, 0 prismatic\)' "$work/tip.out" "validate shows the URDF robot"
expect_grep 'offsets: +robot coupled: [0-9]+ of 10 offsets estimated' "$work/tip.out" "validate reports the selection"

# The paper's camera cell with the UR5e from URDF: simulate, calibrate noise-free.
sed -e "s#\"robot\": \"ur5e\"#\"robot\": {\"urdf\": \"$share/robots/ur5e.urdf\", \"tip_link\": \"tool0\"}#" \
    "$share/scenarios/paper_camera.json" > "$work/scenario.json"
grep -q 'ur5e.urdf' "$work/scenario.json" || fail "scenario robot not replaced"
expect_ok simulate "$robocal" simulate --scenario "$work/scenario.json" --out "$work/sim" --seed 3 \
  --poses 10 --noise-px 0
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json" --quiet
if [[ -f "$work/result.json" ]]; then
  python3 - "$work/result.json" <<'PY' || fail "noise-free URDF calibration: rms too large"
import json, sys
result = json.load(open(sys.argv[1]))
rms = result["statistics"]["rms_px"] if "statistics" in result and "rms_px" in result["statistics"] else result.get("rms_px")
print("rms_px", rms)
sys.exit(0 if rms is not None and rms < 1e-6 else 1)
PY
fi
finish
