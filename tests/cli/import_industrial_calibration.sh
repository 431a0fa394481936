#!/usr/bin/env bash
# `robocal import industrial-calibration` (docs/interop.md "Import"): a data
# folder in the industrial_calibration layout (images rendered by `robocal
# simulate --images`, pose files, cal_data.yaml with the inline configuration)
# imports into a dataset and a target definition that `robocal validate`
# accepts; bad input (missing pose file, malformed quaternion, unknown target
# type, static camera, missing intrinsics, output over an input) exits with 2,
# one line naming the file and the field, and writes nothing.
# The calibration to the simulated truth is tests/test_industrial_calibration_import.cc.
# Then `robocal import poses-csv` on the same images: import, validate, refusals.
# Usage: bash import_industrial_calibration.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
cell="$here/../data/industrial_calibration/cell.json"

expect_ok simulate "$robocal" simulate --scenario "$cell" --out "$work/sim" --poses 3 --seed 4 \
  --images --supersampling 1
ic="$work/ic"
mkdir -p "$ic/images" "$ic/poses"
{
  echo "data:"
  for k in 0 1 2; do
    cp "$work/sim/images/station0_capture00$k.png" "$ic/images/$k.png"
    printf 'x: 0.%d\ny: 0.2\nz: 0.5\nqx: 0.0\nqy: 0.0\nqz: 0.7071068\nqw: 0.7071068\n' "$k" > "$ic/poses/$k.yaml"
    printf '  - pose: poses/%d.yaml\n    image: images/%d.png\n' "$k" "$k"
  done
  cat <<'YAML'
intrinsics:
  fx: 1600.0
  fy: 1620.0
  cx: 640.0
  cy: 512.0
camera_mount_to_camera_guess:
  x: 0.0
  y: 0.0
  z: 0.1
  qx: 0.0
  qy: 0.0
  qz: -0.7071068
  qw: 0.7071068
target_finder:
  type: ModifiedCircleGridTargetFinder
  rows: 7
  cols: 9
  spacing: 0.03
  circle_detector_params:
    minThreshold: 20
homography_threshold: 2.0
static_camera: false
YAML
} > "$ic/cal_data.yaml"

expect_ok import "$robocal" import industrial-calibration "$ic/cal_data.yaml" -o "$work/out/dataset.json"
expect_grep "imported 3 observations of a 7 x 9 modified circle grid \(30 mm\), images 1280 x 1024 px" \
  "$work/import.out" "import summary"
expect_grep "ignored .*target_finder.circle_detector_params.*homography_threshold" "$work/import.out" \
  "ignored fields not listed"
[[ -f "$work/out/dataset_target.json" ]] || fail "no target definition beside the dataset"
expect_grep '"layout": "rect_grid_origin_dot"' "$work/out/dataset_target.json" "target layout"
expect_grep '"marks_per_row": 9' "$work/out/dataset_target.json" "cols -> marks_per_row"
expect_grep '"rows": 7' "$work/out/dataset_target.json" "rows"
expect_grep '"spacing_mm": 30' "$work/out/dataset_target.json" "spacing in mm"
expect_grep '"front": "\+z"' "$work/out/dataset_target.json" "printed side +z"
expect_grep '"flange_pose"' "$work/out/dataset.json" "flange poses"
expect_grep '"tx": 0\.1' "$work/out/dataset.json" "x of pose 1 -> tx"
expect_grep '"gamma_deg": (89\.99999|90\.00000|90\.0,)' "$work/out/dataset.json" "qz = qw -> gamma 90 deg"
# c = fy * 5 um, sx = c / fx.
expect_grep '"c": 0\.0081' "$work/out/dataset.json" "start value c = fy * pixel pitch"
expect_grep '"sx": 5\.062' "$work/out/dataset.json" "start value sx = c / fx"
expect_grep '"image": "\.\./ic/images/0\.png"' "$work/out/dataset.json" "image path relative to the dataset"
expect_ok validate "$robocal" validate "$work/out/dataset.json"
# The target definition detects the grid in the rendered images.
expect_ok detect "$robocal" detect "$work/out/dataset.json" --out "$work/detected"

# The frame convention on the real ROS-Industrial print (tests/data/ros-industrial-10x10, 640 x 480 px, big dot
# bottom left): imported as a 10 x 10, 25 mm grid and detected, id 0 is the big dot (about
# (323, 295) px), id 9 the right end of its row, id 90 the top-left dot, id 99 the top right.
real_image="$here/../data/ros-industrial-10x10/0.png"
if [[ -f "$real_image" ]]; then
  mkdir -p "$work/real/images" "$work/real/poses"
  cp "$real_image" "$work/real/images/0.png"
  printf 'x: 0.0\ny: 0.0\nz: 0.5\nqx: 1.0\nqy: 0.0\nqz: 0.0\nqw: 0.0\n' > "$work/real/poses/0.yaml"
  printf 'data:\n  - pose: poses/0.yaml\n    image: images/0.png\nintrinsics: {fx: 550.0, fy: 550.0, cx: 320.0, cy: 240.0}\ntarget_finder:\n  type: industrial_calibration::ModifiedCircleGridTargetFinderPlugin\n  rows: 10\n  cols: 10\n  spacing: 0.025\n' \
    > "$work/real/cal_data.yaml"
  expect_ok real_import "$robocal" import industrial-calibration "$work/real/cal_data.yaml" \
    -o "$work/real_out/dataset.json"
  expect_ok real_detect "$robocal" detect "$work/real_out/dataset.json" --out "$work/real_det"
  points="$work/real_det/dataset_points.json"
  expect_grep "^ *\[0, 32[0-5]\.[0-9]*, 29[3-8]\.[0-9]*\]" "$points" "real image: id 0 is not the big dot"
  expect_grep "^ *\[9, 48[0-6]\.[0-9]*, 29[3-9]\.[0-9]*\]" "$points" "real image: id 9 is not the end of the big dot's row"
  expect_grep "^ *\[90, 32[0-6]\.[0-9]*, 13[0-7]\.[0-9]*\]" "$points" "real image: id 90 is not the top-left dot"
  expect_grep "^ *\[99, 48[0-6]\.[0-9]*, 13[3-9]\.[0-9]*\]" "$points" "real image: id 99 is not the top-right dot"
else
  echo "note: $real_image not found; the real-image check is skipped"
fi

# The older layout: the bare list, the configuration in files given with --config (one each),
# the target finder file with the finder's keys at its top level.
mkdir -p "$work/old"
for k in 0 1 2; do printf -- '- pose: ../ic/poses/%d.yaml\n  image: ../ic/images/%d.png\n' "$k" "$k"; done \
  > "$work/old/cal_data.yaml"
printf 'intrinsics:\n  fx: 1600.0\n  fy: 1620.0\n  cx: 640.0\n  cy: 512.0\n' > "$work/old/camera_intr.yaml"
printf 'type: industrial_calibration::ModifiedCircleGridTargetFinderPlugin\nrows: 7\ncols: 9\nspacing: 0.03\n' \
  > "$work/old/target_finder.yaml"
expect_ok import_old "$robocal" import industrial-calibration --config "$work/old/camera_intr.yaml" \
  "$work/old/cal_data.yaml" --config "$work/old/target_finder.yaml" -o "$work/old_out/dataset.json"
expect_grep "imported 3 observations of a 7 x 9 modified circle grid" "$work/import_old.out" \
  "older layout with --config"
expect_ok validate_old "$robocal" validate "$work/old_out/dataset.json"

# --target-out and --distortion polynomial.
expect_ok import_poly "$robocal" import industrial-calibration "$ic/cal_data.yaml" \
  -o "$work/poly/cell.json" --target-out "$work/poly/grid.json" --distortion polynomial \
  --mark-diameter-mm 14
expect_grep '"distortion": "polynomial"' "$work/poly/cell.json" "polynomial model"
# The distortion starts at the plugin's zero-effect values, so the dataset
# names only the start values it measured.
if grep -q '"K1"' "$work/poly/cell.json"; then fail "distortion start values written by the importer"; fi
expect_grep '"mark_diameter_mm": 14' "$work/poly/grid.json" "--mark-diameter-mm"

# Bad input: exit 2, one line naming file and field, no output.
bad_import() {  # bad_import FORMAT LABEL PATTERN ARGS...
  local format="$1" label="$2" pattern="$3"
  shift 3
  expect_fail 2 "$label" "$robocal" import "$format" "$@" -o "$work/bad/dataset.json"
  expect_grep "$pattern" "$work/$label.err" "$label: message"
  [[ "$(wc -l < "$work/$label.err")" -eq 1 ]] || fail "$label: not one line on stderr"
  [[ ! -e "$work/bad" ]] || fail "$label: output written despite the error"
}
bad_case() { bad_import industrial-calibration "$@"; }
copy_case() {  # copy_case NAME: a fresh copy of the folder in $work/NAME
  rm -rf "$work/$1"
  cp -r "$ic" "$work/$1"
}

bad_case bad_distortion "--distortion: .*sensor.distortion: expected one of \"division\", \"polynomial\", got the string \"brown\"" \
  "$ic/cal_data.yaml" --distortion brown

copy_case missing_pose
rm "$work/missing_pose/poses/1.yaml"
bad_case missing_pose "cal_data.yaml: data\[1\]\.pose: expected an existing pose file, got \"poses/1.yaml\"" \
  "$work/missing_pose/cal_data.yaml"

copy_case bad_quaternion
printf 'x: 0.1\ny: 0.2\nz: 0.5\nqx: 0.5\nqy: 1.0\nqz: 0.0\nqw: 1.0\n' > "$work/bad_quaternion/poses/2.yaml"
bad_case bad_quaternion "poses/2.yaml: qx, qy, qz, qw: expected a unit quaternion .* got norm 1.5" \
  "$work/bad_quaternion/cal_data.yaml"

copy_case text_quaternion
printf 'x: 0.1\ny: 0.2\nz: 0.5\nqx: 0.0\nqy: 1.0\nqz: 0.0\nqw: one\n' > "$work/text_quaternion/poses/0.yaml"
bad_case text_quaternion "poses/0.yaml: qw: expected a number, got the string \"one\"" \
  "$work/text_quaternion/cal_data.yaml"

copy_case missing_qw
printf 'x: 0.1\ny: 0.2\nz: 0.5\nqx: 0.0\nqy: 1.0\nqz: 0.0\n' > "$work/missing_qw/poses/0.yaml"
bad_case missing_qw "poses/0.yaml: qw: expected a number, got nothing \(the field is missing\)" \
  "$work/missing_qw/cal_data.yaml"

copy_case charuco
sed -i 's/type: ModifiedCircleGridTargetFinder/type: CharucoGridBoardTargetFinder/' "$work/charuco/cal_data.yaml"
bad_case charuco "cal_data.yaml: target_finder.type: expected ModifiedCircleGridTargetFinder .*got the string \"CharucoGridBoardTargetFinder\"" \
  "$work/charuco/cal_data.yaml"

copy_case static
sed -i 's/static_camera: false/static_camera: true/' "$work/static/cal_data.yaml"
bad_case static "cal_data.yaml: static_camera: expected false" "$work/static/cal_data.yaml"

copy_case no_intrinsics
sed -i 's/^intrinsics:/camera:/' "$work/no_intrinsics/cal_data.yaml"
bad_case no_intrinsics "cal_data.yaml: intrinsics: expected the camera intrinsics guess.*--config" \
  "$work/no_intrinsics/cal_data.yaml"

copy_case bad_rows
sed -i 's/rows: 7/rows: seven/' "$work/bad_rows/cal_data.yaml"
bad_case bad_rows "cal_data.yaml: target_finder.rows: expected an integer in \[2, 1000\], got the string \"seven\"" \
  "$work/bad_rows/cal_data.yaml"

copy_case not_yaml
printf 'data: [\n' > "$work/not_yaml/cal_data.yaml"
bad_case not_yaml "cal_data.yaml: not valid YAML: line" "$work/not_yaml/cal_data.yaml"

bad_case absent "cal_data.yaml: cannot open" "$work/absent/cal_data.yaml"

# Never over an input: the dataset and the target path are checked.
expect_fail 2 over_input "$robocal" import industrial-calibration "$ic/cal_data.yaml" -o "$ic/poses/0.yaml"
grep -q "^qw: 0.7071068$" "$ic/poses/0.yaml" || fail "an input was overwritten"
expect_fail 2 target_over_input "$robocal" import industrial-calibration "$ic/cal_data.yaml" \
  -o "$work/t/dataset.json" --target-out "$ic/cal_data.yaml"
[[ ! -e "$work/t/dataset.json" ]] || fail "dataset written although the target path is an input"


# poses-csv (docs/interop.md "Import: poses-csv"): the same three images with
# their poses in a CSV (mm, rotation vector in degrees), imported and
# validated; the calibration to a simulated truth is
# tests/test_poses_csv_import.cc.
{
  echo "# translation: mm"
  echo "# pose: flange_in_base"
  echo "# angles: deg"
  echo "image,x,y,z,rx,ry,rz,stamp"
  for k in 0 1 2; do echo "images/$k.png,${k}00,200,500,0,0,90,$k"; done
} > "$ic/poses.csv"
expect_ok csv_import "$robocal" import poses-csv "$ic/poses.csv" --target-plugin halcon_circles \
  --target-definition "$work/poly/grid.json" -o "$work/csv/dataset.json" --focal-px 1600
expect_grep "imported 3 flange poses \(rotation vector\), images 1280 x 1024 px, focal length guess 1600 px" \
  "$work/csv_import.out" "poses-csv summary"
expect_grep "ignored columns: stamp" "$work/csv_import.out" "poses-csv lists the ignored column"
expect_ok csv_validate "$robocal" validate "$work/csv/dataset.json"
python3 - "$work/csv/dataset.json" <<'PY' || fail "poses-csv: the flange pose is not (0.1, 0.2, 0.5) m, Rz(90 deg)"
import json, sys
pose = json.load(open(sys.argv[1]))["stations"][0]["captures"][1]["flange_pose"]
expected = {"tx": 0.1, "ty": 0.2, "tz": 0.5, "alpha_deg": 0.0, "beta_deg": 0.0, "gamma_deg": 90.0}
assert all(abs(pose[k] - v) < 1e-9 for k, v in expected.items()), pose
PY
csv_bad() { bad_import poses-csv "$@"; }
csv_bad csv_no_target "expected --target-plugin .* and --target-definition FILE" "$ic/poses.csv"
csv_bad csv_config "--target-out, --config and the mark diameters belong to industrial-calibration" \
  "$ic/poses.csv" --target-plugin halcon_circles --target-definition "$work/poly/grid.json" --config "$ic/cal_data.yaml"
sed 's/^images\/1.png,100,/images\/1.png,1O0,/' "$ic/poses.csv" > "$ic/typo.csv"
csv_bad csv_typo "typo.csv:6: x: expected a finite number, got \"1O0\"" \
  "$ic/typo.csv" --target-plugin halcon_circles --target-definition "$work/poly/grid.json"
expect_fail 2 ic_focal "$robocal" import industrial-calibration "$ic/cal_data.yaml" -o "$work/bad/dataset.json" --focal-px 1000
expect_grep "belong to poses-csv" "$work/ic_focal.err" "industrial-calibration refuses the poses-csv options"

finish import_industrial_calibration
