#!/usr/bin/env bash
# One set of checks (docs/cli.md "validate and calibrate"): `validate` runs
# the checks `calibrate` makes before the adjustment (the same code,
# CheckCameraCalibrationInput for cameras, MatchScans for clouds), so on every fixture both give the same
# verdict: bad input (exit 2) for both, or for neither. Fixtures: every
# dataset in tests/data, and bad inputs the loader alone cannot see (a target
# definition with a negative mark diameter, a point id not on a plugin
# target, an unknown name in calibration.fix, a start value that is not a
# parameter of the model, an image that is text, an image of another size).
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
data="$here/../data"
share="$here/../../share"
real="$here/../data/ros-industrial-10x10/0.png"

cases=()
# cloud_dataset.json's clouds hold no object: both run the matching
# (MatchScans, scan_pipeline.h) and refuse it.
for file in "$data"/*.json; do
  cases+=("$file")
done

# Variants of the hand-eye-only fixture.
variant() {  # name, python statement on d (the dataset) and t (a target definition)
  python3 - "$data/hand_eye_only_dataset.json" "$share/targets/ros_circle_grid_10x10.json" \
    "$work/$1.json" "$work/$1.target.json" <<PY
import json, sys
d = json.load(open(sys.argv[1]))
t = json.load(open(sys.argv[2]))
$2
json.dump(t, open(sys.argv[4], "w"))
json.dump(d, open(sys.argv[3], "w"))
PY
  cases+=("$work/$1.json")
}
variant negative_diameter 't["mark_diameter_mm"] = -5; d["target"] = {"plugin": "halcon_circles", "definition": sys.argv[4]}'
variant id_not_on_plugin_target 'd["target"] = {"plugin": "halcon_circles", "definition": sys.argv[4]}; d["stations"][0]["captures"][0]["points"][0][0] = 1000'
variant unknown_fix_name 'd["calibration"] = {"fix": ["camera.kapa"]}'
variant start_not_a_parameter 'd["sensor"]["start"]["K1"] = 0.0'
variant valid_plugin_target 'd["target"] = {"plugin": "halcon_circles", "definition": sys.argv[4]}; d["stations"][0]["captures"][0]["points"] = [[11, 500.0, 600.0], [12, 520.0, 600.0], [13, 540.0, 600.0]]'

# Image captures: text instead of a PNG, a PNG of another size.
echo "not a png" > "$work/text.png"
image_dataset() {  # name, image file
  cat > "$work/$1.json" <<JSON
{"format": "robocal-dataset", "version": 1,
 "sensor": {"plugin": "camera", "image_size_px": [1280, 1024], "distortion": "division",
            "start": {"c": 0.008, "kappa": 0.0, "sx": 5.2e-06, "sy": 5.2e-06}},
 "target": {"plugin": "halcon_circles", "definition": "$share/targets/ros_circle_grid_10x10.json"},
 "stations": [{"captures": [
   {"flange_pose": {"tx": 0.5, "ty": 0.0, "tz": 0.5, "alpha_deg": 180, "beta_deg": 0, "gamma_deg": 0}, "image": "$2"}]}]}
JSON
  cases+=("$work/$1.json")
}
image_dataset image_is_text "$work/text.png"
image_dataset image_of_another_size "$real"

bad=0
for file in "${cases[@]}"; do
  name="$(basename "$file" .json)"
  rc_validate=0
  "$robocal" validate "$file" > "$work/v_$name.out" 2> "$work/v_$name.err" || rc_validate=$?
  rc_calibrate=0
  "$robocal" calibrate "$file" -o "$work/r_$name.json" --quiet > /dev/null 2> "$work/c_$name.err" ||
    rc_calibrate=$?
  verdict_validate=$([[ $rc_validate == 2 ]] && echo bad || echo good)
  verdict_calibrate=$([[ $rc_calibrate == 2 ]] && echo bad || echo good)
  echo "$name: validate $rc_validate, calibrate $rc_calibrate"
  if [[ "$verdict_validate" != "$verdict_calibrate" ]]; then
    fail "$name: validate says $verdict_validate (exit $rc_validate: $(head -c 300 "$work/v_$name.err")), calibrate says $verdict_calibrate (exit $rc_calibrate: $(head -c 300 "$work/c_$name.err"))"
  fi
  [[ $verdict_validate == bad ]] && bad=$((bad + 1))
done
# The fixtures made here to be bad must be refused (and so counted).
for name in negative_diameter id_not_on_plugin_target unknown_fix_name start_not_a_parameter \
            image_is_text image_of_another_size; do
  [[ -s "$work/v_$name.err" ]] || fail "$name: validate accepted it"
done
[[ "$(wc -l < "$work/v_negative_diameter.err")" == 1 ]] || fail "negative_diameter: not one line"
expect_grep "mark_diameter_mm" "$work/v_negative_diameter.err" "validate names the field"
[[ ! -s "$work/v_valid_plugin_target.err" ]] || fail "valid_plugin_target: validate refused it: $(cat "$work/v_valid_plugin_target.err")"
echo "$bad of ${#cases[@]} fixtures are bad input for both"
finish
