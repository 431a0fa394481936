#!/usr/bin/env bash
# Acceptance of issue 2 for bad datasets: for each bad dataset, `robocal
# validate` and `robocal calibrate ... -o OUT/result.json` print exactly one
# line on stderr naming the file and the field, exit with code 2, and leave
# OUT/ empty. Usage: bash dataset_errors.sh PATH/TO/robocal
set -u
robocal="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A valid dataset with one spot replaced: $1 = robot pose of capture 0,
# $2 = rest of capture 0 (observation), $3 = extra capture (or empty), $4 = sensor plugin line.
write_dataset() {
  local file="$1" pose0="$2" observation0="$3" extra="$4" plugin="${5-\"plugin\": \"camera\",}"
  cat > "$file" <<JSON
{
  "format": "robocal-dataset",
  "version": 1,
  "robot": "ur5e",
  "sensor": {$plugin "image_size_px": [1280, 1024], "distortion": "division",
             "start": {"c": 0.008, "kappa": 0, "sx": 5.2e-6, "sy": 5.2e-6, "cx": 640, "cy": 512}},
  "target": {"control_points": [[0, 0, 0, 0], [1, 0.04, 0, 0], [2, 0, 0.04, 0]]},
  "stations": [{"captures": [
    {$pose0, $observation0}$extra
  ]}]
}
JSON
}

good_pose='"joints_deg": [10, -100, -80, -90, 90, 0]'
good_points='"points": [[0, 516.9, 635.1], [1, 640.0, 635.1], [2, 516.9, 512.6]]'

# name | expected field (JSON path, or a fixed part of the message) | how to build it
make_case() {
  local name="$1" file="$work/$1.json"
  case "$name" in
    valid) write_dataset "$file" "$good_pose" "$good_points" "" ;;
    missing_field) write_dataset "$file" "$good_pose" "$good_points" "" "" ;;
    wrong_type) write_dataset "$file" '"joints_deg": "10, -100, -80, -90, 90, 0"' "$good_points" "" ;;
    missing_file) write_dataset "$file" "$good_pose" '"image": "images/missing.png"' "" ;;
    not_json) printf '{\n  "format": "robocal-dataset",\n  "version": 1,,\n}\n' > "$file" ;;
    wrong_joint_count) write_dataset "$file" '"joints_deg": [10, -100, -80, -90, 90]' "$good_points" "" ;;
    two_sources) write_dataset "$file" "$good_pose" "$good_points, \"image\": \"$name.json\"" "" ;;
    mixed_pose_kinds)
      write_dataset "$file" "$good_pose" "$good_points" \
        ", {\"flange_pose\": {\"tx\": 0.5, \"ty\": 0, \"tz\": 0.5, \"alpha_deg\": 180, \"beta_deg\": 0, \"gamma_deg\": 0}, $good_points}" ;;
    missing_dataset) ;;  # no file at all
  esac
  echo "$file"
}

declare -A field=(
  [missing_field]="sensor.plugin"
  [wrong_type]="stations[0].captures[0].joints_deg"
  [missing_file]="stations[0].captures[0].image"
  [not_json]="not valid JSON"
  [wrong_joint_count]="stations[0].captures[0].joints_deg"
  [two_sources]="stations[0].captures[0]"
  [mixed_pose_kinds]="stations[0].captures[1].flange_pose"
  [missing_dataset]="cannot open"
)

# Runs one robocal command on a bad dataset and checks the acceptance criteria.
check() {
  local label="$1" file="$2" expected_field="$3"; shift 3
  local out="$work/out_$label" err="$work/stderr_$label"
  rm -rf "$out"
  "$@" > /dev/null 2> "$err"
  local code=$?
  local lines; lines=$(wc -l < "$err")
  [ "$code" -eq 2 ] || fail "$label: exit code $code, expected 2 (stderr: $(head -c 300 "$err"))"
  [ "$lines" -eq 1 ] || fail "$label: $lines lines on stderr, expected 1: $(head -c 300 "$err")"
  grep -qF "$(basename "$file")" "$err" || fail "$label: stderr does not name $(basename "$file"): $(cat "$err")"
  grep -qF "$expected_field" "$err" || fail "$label: stderr does not name '$expected_field': $(cat "$err")"
  grep -q '^robocal: ' "$err" || fail "$label: stderr does not start with 'robocal: ': $(cat "$err")"
  if [ -d "$out" ] && [ -n "$(ls -A "$out")" ]; then
    fail "$label: $out is not empty: $(ls -A "$out")"
  fi
  [ "$code" -eq 2 ] && [ "$lines" -eq 1 ] && echo "ok: $label: $(cat "$err")"
}

# The valid dataset passes validate, so the bad cases fail for their fault only.
valid="$(make_case valid)"
if ! "$robocal" validate "$valid" > "$work/valid.txt" 2>&1; then
  fail "validate rejects the valid dataset: $(cat "$work/valid.txt")"
fi
grep -q "captures: 1" "$work/valid.txt" || fail "validate summary lacks the capture count: $(cat "$work/valid.txt")"

for name in "${!field[@]}"; do
  file="$(make_case "$name")"
  check "validate.$name" "$file" "${field[$name]}" "$robocal" validate "$file"
  check "calibrate.$name" "$file" "${field[$name]}" \
    "$robocal" calibrate "$file" -o "$work/out_calibrate.$name/result.json"
done

# validate also checks that the named plugins are installed.
unknown_plugin="$work/unknown_plugin.json"
write_dataset "$unknown_plugin" "$good_pose" "$good_points" "" '"plugin": "kamera",'
check "validate.unknown_plugin" "$unknown_plugin" "sensor.plugin" "$robocal" validate "$unknown_plugin"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all bad datasets rejected with one line, exit code 2, no output"
