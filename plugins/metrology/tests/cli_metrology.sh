#!/usr/bin/env bash
# The metrology kind through the top-level commands (docs/dataset-format.md
# "External metrology", docs/plugins.md "Sensor kinds with files of their
# own"): `robocal simulate` both kinds, `calibrate` (with --report),
# `evaluate` against the nominal model, `import metrology-csv`, `discover` a
# hidden joint elasticity; bad input exits 2 with one line naming the file and
# field, and writes nothing.
source "$(dirname "${BASH_SOURCE[0]}")/../../../tests/support/cli_preamble.sh" "$@"

for kind in tracker 6dof; do
  expect_ok "sim_$kind" "$robocal" simulate --scenario "metrology_$kind" --out "$work/$kind" --seed 3
  for file in dataset holdout truth; do
    [[ -f "$work/$kind/$file.json" ]] || fail "simulate $kind wrote no $file.json"
  done
  expect_ok "cal_$kind" "$robocal" calibrate "$work/$kind/dataset.json" -o "$work/$kind/result.json" \
    --report "$work/$kind/report"
  expect_grep "sigma0 = (0\.[89]|1\.[01])" "$work/cal_$kind.out" "$kind: sigma0 near 1"
  grep -q '"functional_model": "gauss_markov"' "$work/$kind/result.json" || fail "$kind: result.json is not gauss_markov"
  grep -q '"dataset_fingerprint": "[0-9a-f]' "$work/$kind/result.json" || fail "$kind: result.json lacks the dataset fingerprint"
  [[ -f "$work/$kind/report/residuals_per_capture.svg" ]] || fail "$kind: calibrate --report wrote no figure"
  [[ -f "$work/$kind/report/index.html" ]] || fail "$kind: calibrate --report wrote no page"
  grep -q 'residuals_per_capture.svg' "$work/$kind/report/index.html" || fail "$kind: the page lacks the kind's figure"
  expect_ok "report_$kind" "$robocal" report "$work/$kind/result.json" -o "$work/$kind/report2"
  ! grep -q "dataset not used" "$work/report_$kind.err" || fail "$kind: report did not read the metrology dataset"
  python3 - "$work/$kind/report2/report.json" <<'PY' || fail "$kind: the cell figure lacks the robot or the captures"
import json, sys
scene = json.load(open(sys.argv[1]))["images"]["scene.png"]
assert scene["robot_joints"] == 6 and scene["camera_poses"] == 20, scene
PY
  expect_ok "eval_$kind" "$robocal" evaluate "$work/$kind/dataset.json" --result "$work/$kind/result.json" \
    --holdout "$work/$kind/holdout.json" -o "$work/$kind/evaluation.json"
  expect_grep "^nominal " "$work/eval_$kind.out" "$kind: the nominal model's row"
  expect_grep "^calibrated " "$work/eval_$kind.out" "$kind: the calibrated model's row"
  grep -q '"E_RMS_mm"' "$work/$kind/evaluation.json" || fail "$kind: evaluation.json lacks E_RMS_mm"
done

# The same seed, the same dataset.
expect_ok again "$robocal" simulate --scenario metrology_tracker --out "$work/again" --seed 3
cmp -s "$work/tracker/dataset.json" "$work/again/dataset.json" || fail "the same seed gave another dataset"

# A CSV import, then a calibration of it.
cat > "$work/cell.csv" <<'CSV'
# robocal-metrology-csv 1
# robot: ur5e
# kind: tracker_6dof
# joints: deg
# positions: mm
# sigma_position_mm: 0.05
# sigma_rotation_deg: 0.005
j1,j2,j3,j4,j5,j6,x,y,z,qw,qx,qy,qz
CSV
python3 - "$work/6dof/dataset.json" >> "$work/cell.csv" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
for s in d["stations"]:
    for c in s["captures"]:
        q = [v * 180 / math.pi for v in c["joints"]]
        p = c["pose"]
        print(",".join(repr(v) for v in q + p["t_mm"] + p["q_wxyz"]))
PY
expect_ok import "$robocal" import metrology-csv "$work/cell.csv" -o "$work/imported.json"
expect_grep "imported 20 captures" "$work/import.out" "import counts the captures"
expect_ok cal_imported "$robocal" calibrate "$work/imported.json" -o "$work/imported_result.json"

# Gross errors: two captures with swapped joint readings are rejected by
# name, and --no-outlier-rejection keeps them (sigma0 far above 1).
python3 - "$work/tracker/dataset.json" "$work/swapped.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = d["stations"][0]["captures"]
c[3]["joints"], c[11]["joints"] = c[11]["joints"], c[3]["joints"]
json.dump(d, open(sys.argv[2], "w"))
PY
expect_ok cal_swapped "$robocal" calibrate "$work/swapped.json" -o "$work/swapped_result.json"
expect_grep "^gross errors: 0 reflector position\(s\) and 2 capture\(s\) rejected" "$work/cal_swapped.out" \
  "the swapped captures are rejected"
expect_grep "^rejected capture stations\[0\]\.captures\[3\]:" "$work/cal_swapped.out" "capture 3 named"
expect_grep "^rejected capture stations\[0\]\.captures\[11\]:" "$work/cal_swapped.out" "capture 11 named"
expect_grep "sigma0 = (0\.[89]|1\.[01])" "$work/cal_swapped.out" "sigma0 near 1 without the swapped captures"
grep -q '"rejected_captures"' "$work/swapped_result.json" || fail "result.json lists no rejected captures"
expect_ok cal_swapped_kept "$robocal" calibrate "$work/swapped.json" -o "$work/swapped_kept.json" --no-outlier-rejection
expect_grep "significantly above the stated" "$work/cal_swapped_kept.out" "--no-outlier-rejection: the sigma0 warning"

# A result of another dataset: report refuses it by its fingerprint.
expect_fail 2 report_other "$robocal" report "$work/tracker/result.json" --dataset "$work/swapped.json" -o "$work/report_other"
expect_grep "fingerprint" "$work/report_other.err" "report names the fingerprint mismatch"
[[ ! -e "$work/report_other" ]] || fail "a refused report wrote something"

# Discovery of a hidden elasticity of joint 2.
expect_ok sim_elastic "$robocal" simulate --scenario metrology_tracker --out "$work/elastic" --poses 40 \
  --inject joint_elastic=0,2e-5,0,0,0,0
expect_ok discover "$robocal" discover "$work/elastic/dataset.json" -o "$work/elastic/discovery"
expect_grep "^named: joint2.elastic" "$work/discover.out" "discover names the elasticity of joint 2"
for file in discovery result; do
  [[ -f "$work/elastic/discovery/$file.json" ]] || fail "discover wrote no $file.json"
done
grep -q '"dataset_fingerprint": "fnv1a64:' "$work/elastic/discovery/result.json" ||
  fail "discover's result.json lacks the dataset fingerprint"
grep -q '"dataset_fingerprint": "fnv1a64:' "$work/elastic/truth.json" || fail "truth.json lacks the dataset fingerprint"
# The model discover found evaluates like any result.
expect_ok eval_discovered "$robocal" evaluate "$work/elastic/dataset.json" --result "$work/elastic/discovery/result.json" \
  --holdout "$work/elastic/holdout.json" -o "$work/elastic/evaluation.json"

# Bad input: exit 2, one line, the file and the field, nothing written.
sed 's/"kind": "tracker_points"/"kind": "tracker_laser"/' "$work/tracker/dataset.json" > "$work/bad_kind.json"
expect_fail 2 bad_kind "$robocal" calibrate "$work/bad_kind.json" -o "$work/bad/result.json"
expect_grep "bad_kind.json: sensor.kind: expected" "$work/bad_kind.err" "names the file and the field"
[[ "$(wc -l < "$work/bad_kind.err")" -eq 1 ]] || fail "bad kind: more than one line on stderr"
[[ ! -e "$work/bad" ]] || fail "a failed calibrate wrote something"
printf '# robocal-metrology-csv 1\n# robot: ur5e\n# kind: tracker_points\n# sigma_xyz_mm: 0.01 0.01 0.01\n# reflectors: r1\nj1,j2,j3,j4,j5,j6,reflector,x,y,z\n0,-90,90,-90,-90,0,r1,2000,0,x300\n' > "$work/bad.csv"
expect_fail 2 bad_csv "$robocal" import metrology-csv "$work/bad.csv" -o "$work/bad_csv.json"
expect_grep "bad.csv:7: column \"z\": expected a number" "$work/bad_csv.err" "names the line and the column"
[[ ! -e "$work/bad_csv.json" ]] || fail "a failed import wrote a dataset"
one_line() { [[ "$(wc -l < "$work/$1.err")" -eq 1 ]] || fail "$1: more than one line on stderr"; }
expect_fail 2 missing "$robocal" calibrate "$work/nothing.json" -o "$work/r.json"
expect_grep "nothing.json" "$work/missing.err" "a missing dataset is named"
one_line missing
[[ ! -e "$work/r.json" ]] || fail "a calibrate of a missing dataset wrote a result"
cp "$work/tracker/dataset.json" "$work/before.json"
expect_fail 2 same_output "$robocal" calibrate "$work/tracker/dataset.json" -o "$work/tracker/dataset.json"
one_line same_output
cmp -s "$work/tracker/dataset.json" "$work/before.json" || fail "calibrate wrote over its input"
expect_fail 2 report_over_input "$robocal" calibrate "$work/tracker/dataset.json" -o "$work/rr/result.json" \
  --report "$work/tracker/dataset.json"
[[ ! -e "$work/rr" ]] || fail "a refused calibrate --report wrote something"
expect_fail 2 inject_syntax "$robocal" simulate --scenario metrology_tracker --out "$work/h" --inject joint_elastic
expect_grep "inject: expected KIND=v1,v2,..." "$work/inject_syntax.err" "names the option and the syntax"
one_line inject_syntax
expect_fail 2 camera_option "$robocal" simulate --scenario metrology_6dof --out "$work/h" --noise-px 0.1
expect_grep "simulate --noise-px: scenario .*metrology_6dof.json is a metrology scenario" "$work/camera_option.err" \
  "a camera option on a metrology scenario is refused"
expect_fail 2 noise_factor_camera "$robocal" simulate --out "$work/h" --noise-factor 2
[[ ! -e "$work/h" ]] || fail "a refused simulate wrote something"
sed 's/"joints": \[/"joints": ["x", /' "$work/tracker/holdout.json" > "$work/bad_holdout.json"
expect_fail 2 bad_holdout "$robocal" evaluate "$work/tracker/dataset.json" --result "$work/tracker/result.json" \
  --holdout "$work/bad_holdout.json" -o "$work/bad_eval.json"
expect_grep "bad_holdout.json: " "$work/bad_holdout.err" "evaluate names the bad held-out file"
one_line bad_holdout
[[ ! -e "$work/bad_eval.json" ]] || fail "a refused evaluate wrote something"
expect_fail 2 eval_over_input "$robocal" evaluate "$work/tracker/dataset.json" --holdout "$work/tracker/holdout.json" \
  -o "$work/tracker/holdout.json"
expect_fail 2 eval_truth "$robocal" evaluate "$work/tracker/dataset.json" --truth "$work/tracker/truth.json" \
  -o "$work/eval_truth.json"
expect_grep "evaluate --truth: .*dataset.json is a metrology dataset" "$work/eval_truth.err" "--truth is refused for a metrology dataset"
[[ ! -e "$work/eval_truth.json" ]] || fail "a refused evaluate wrote something"
expect_fail 2 discover_missing "$robocal" discover "$work/nothing.json" -o "$work/d"
one_line discover_missing
[[ ! -e "$work/d" ]] || fail "a refused discover wrote something"
cp "$work/bad_kind.json" "$work/bad_kind_copy.json"
expect_fail 2 discover_bad "$robocal" discover "$work/bad_kind.json" -o "$work/d"
expect_grep "bad_kind.json: sensor.kind: expected" "$work/discover_bad.err" "discover names the file and the field"
[[ ! -e "$work/d" ]] || fail "a refused discover wrote something"

# validate: the loader's checks and those before the adjustment.
expect_ok validate "$robocal" validate "$work/tracker/dataset.json"
expect_grep "a valid robocal-metrology dataset" "$work/validate.out" "validate summarises a metrology dataset"
expect_fail 2 validate_bad "$robocal" validate "$work/bad_kind.json"
expect_grep "bad_kind.json: sensor.kind: expected" "$work/validate_bad.err" "validate names the file and the field"

# robocal --help shows the kind's examples (from its registry entry).
expect_ok help "$robocal" --help
expect_grep "metrology +robocal simulate --scenario metrology_tracker" "$work/help.out" "--help shows the metrology examples"

# A robocal-dataset (pixels or clouds) with the metrology sensor: refused in
# one line by the camera/3D pipeline, not a failed internal check.
python3 - "$(dirname "${BASH_SOURCE[0]}")/../../../tests/data/cloud_dataset.json" "$work/cloud_metrology.json" <<'PY'
import json, os, sys
source, target = sys.argv[1], sys.argv[2]
d = json.load(open(source))
base = os.path.dirname(os.path.abspath(source))
d["target"]["definition"] = os.path.normpath(os.path.join(base, d["target"]["definition"]))
for station in d["stations"]:
    for capture in station["captures"]:
        capture["cloud"] = os.path.join(base, capture["cloud"])
d["sensor"] = {"plugin": "metrology", "kind": "tracker_6dof", "sigma": {"position_mm": 0.05, "rotation_deg": 0.01}}
json.dump(d, open(target, "w"))
PY
expect_fail 2 wrong_kind "$robocal" calibrate "$work/cloud_metrology.json" -o "$work/wrong_kind/result.json"
expect_grep "cloud_metrology.json: sensor.plugin: expected a camera or a 3D point sensor, got \"metrology\"" \
  "$work/wrong_kind.err" "calibrate names the sensor kind it cannot take"
[[ ! -e "$work/wrong_kind" ]] || fail "a refused calibrate wrote something"

finish
