#!/usr/bin/env bash
# The real-robot evaluation flow (docs/evaluation.md "Real robot"), with
# `robocal simulate capture` playing the robot and the camera:
#   evaluate plan -> capture at q1 -> evaluate retarget -> capture at q2 ->
#   evaluate score,
# checked against the simulated path `robocal evaluate --truth` on the same
# poses and seed (noise-free evaluation images): on a noise-free cell both
# give the same E_RMS, E_T, E_R for both models (|difference| < 1e-6 px,
# 1e-9 m, 1e-9 rad); on a 1 px cell they agree to 0.02 px; the calibrated
# E_RMS is far below the nominal one; the same through rendered images and
# the plugin's detection. Then the bad inputs:
# exit 2, one line naming the file and field, no output written.
# Usage: bash evaluate_real_flow.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
run() {  # run CMD...: must exit 0
  "$@" > "$work/out.txt" 2>&1 || fail "$* -> exit $?: $(cat "$work/out.txt")"
}

# run_flow DIR NOISE_PX: simulate a 6-pose cell (seed 3), calibrate, score it
# with the simulated path, then run the three-stage real flow on the same
# poses (3, d = 0.5 m, seed 7) with noise-free evaluation images.
run_flow() {  # run_flow DIR NOISE_PX [SIMULATE OPTIONS...]
  local dir="$1" noise="$2"
  shift 2
  run "$robocal" simulate --out "$dir/sim" --poses 6 --seed 3 --noise-px "$noise" "$@"
  run "$robocal" calibrate "$dir/sim/dataset.json" -o "$dir/result.json" --quiet
  run "$robocal" evaluate "$dir/sim/dataset.json" --result "$dir/result.json" \
    --truth "$dir/sim/truth.json" -o "$dir/evaluation_sim.json" --poses 3 --distance-m 0.5 --seed 7
  local cell=(--truth "$dir/sim/truth.json" --dataset "$dir/sim/dataset.json")
  run "$robocal" evaluate plan "$dir/sim/dataset.json" --result "$dir/result.json" \
    -o "$dir/plan.json" --poses 3 --distance-m 0.5 --seed 7 --model both
  run "$robocal" simulate capture "${cell[@]}" --joints "$dir/plan.json" --out "$dir/q1"
  run "$robocal" evaluate retarget "$dir/plan.json" --images "$dir/q1" -o "$dir/plan2.json"
  run "$robocal" simulate capture "${cell[@]}" --joints "$dir/plan2.json" --out "$dir/q2"
  run "$robocal" evaluate score "$dir/plan2.json" --images "$dir/q2" -o "$dir/evaluation.json"
  grep -q calibrated "$work/out.txt" || fail "score summary lacks the calibrated row"
}

# compare SIMULATED REAL E_RMS_TOL METRIC_TOL: both models' metrics agree.
compare() {
  python3 - "$@" <<'PY'
import json, sys
simulated = json.load(open(sys.argv[1]))["models"]
real = json.load(open(sys.argv[2]))
rms_tolerance, metric_tolerance = float(sys.argv[3]), float(sys.argv[4])
assert real["mode"] == "real", real["mode"]
bad = 0
for model in ("nominal", "calibrated"):
    for key, tolerance in (("E_RMS_px", rms_tolerance), ("E_T_m", metric_tolerance),
                           ("E_R_rad", metric_tolerance)):
        a, b = simulated[model][key], real["models"][model][key]
        print(f"{model:10s} {key:8s} simulated {a:.9g} real flow {b:.9g} diff {b - a:.3g}")
        if abs(a - b) > tolerance:
            bad += 1
    assert real["models"][model]["poses_evaluated"] == 3, model
calibrated = real["models"]["calibrated"]["E_RMS_px"]
nominal = real["models"]["nominal"]["E_RMS_px"]
if not calibrated < 0.5 * nominal:
    print(f"calibrated E_RMS {calibrated} not far below nominal {nominal}")
    bad += 1
sys.exit(1 if bad else 0)
PY
}

# Noise-free calibration data: the calibrated model equals the truth, so the
# plan draws the simulated path's flange poses and both paths agree exactly
# (the nominal model's E_RMS is ~7 px, so this compares real numbers).
run_flow "$work/exact" 0
compare "$work/exact/evaluation_sim.json" "$work/exact/evaluation.json" 1e-6 1e-9 ||
  fail "noise-free: the real flow differs from the simulated path"
# A coupled robot (docs/kinematics.md "Coupled joints"): the UR5e's
# controller reporting J3 relative to J2 (q3 = r3 - r2). The plan holds what
# the robot is moved by, the readings: r3 = q3 + q2 of the uncoupled cell's
# plan (the same cell and seed, so the same joint angles); and the flow
# agrees with the simulated path as above.
mkdir -p "$work/coupled"
python3 - "$(dirname "${BASH_SOURCE[0]}")/../../share" "$work/coupled" <<'PY'
import json, sys
share, out = sys.argv[1], sys.argv[2]
robot = json.load(open(share + "/robots/ur5e.json"))
n = len(robot["joints"])
matrix = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
matrix[2][1] = -1.0
robot["name"] = "ur5e_j3_relative"
robot["joint_coupling"] = {"matrix": matrix}
json.dump(robot, open(out + "/ur5e_j3_relative.json", "w"), indent=1)
scenario = json.load(open(share + "/scenarios/paper_camera.json"))
scenario["robot"] = "ur5e_j3_relative.json"
json.dump(scenario, open(out + "/scenario.json", "w"), indent=1)
PY
run_flow "$work/coupled" 0 --scenario "$work/coupled/scenario.json"
compare "$work/coupled/evaluation_sim.json" "$work/coupled/evaluation.json" 1e-6 1e-9 ||
  fail "coupled robot: the real flow differs from the simulated path"
python3 - "$work/exact/plan2.json" "$work/coupled/plan2.json" <<'PY' || fail "coupled robot: the plan does not hold the readings"
import json, sys
plain, coupled = (json.load(open(path))["models"] for path in sys.argv[1:3])
worst = 0.0
for model_plain, model_coupled in zip(plain, coupled):
    for a, b in zip(model_plain["targets"], model_coupled["targets"]):
        for key in ("joints_start_deg", "joints_reference_deg"):
            q, r = a[key], b[key]
            expected = q[:2] + [q[2] + q[1]] + q[3:]
            worst = max(worst, max(abs(x - y) for x, y in zip(expected, r)))
print(f"coupled plan: largest |r - (q3 + q2 | q)| = {worst:.3g} deg")
sys.exit(0 if worst < 1e-6 else 1)
PY

# 1 px noise in the calibration data: the plan draws its poses with the
# calibrated model (the truth is unknown), so the poses differ by the
# calibration error and the metrics agree to ~1e-3 px only.
run_flow "$work" 1
compare "$work/evaluation_sim.json" "$work/evaluation.json" 0.02 1e-5 ||
  fail "1 px: the real flow differs from the simulated path"
cell=(--truth "$work/sim/truth.json" --dataset "$work/sim/dataset.json")
for key in '"stage": "step4"' '"joints_start_deg"' '"image": "calibrated_pose01"' \
           '"image": "nominal_pose03"'; do
  grep -q "$key" "$work/plan.json" || fail "plan.json lacks $key"
done
grep -q '"stage": "step7"' "$work/plan2.json" || fail "plan2.json lacks stage step7"
grep -q '"joints_reference_deg"' "$work/plan2.json" || fail "plan2.json lacks joints_reference_deg"
[ -f "$work/q1/nominal_pose02.points.json" ] || fail "capture wrote no nominal_pose02.points.json"

# Through rendered images and the target plugin's detection (one pose, the
# calibrated model only, d = 0.6 m): the detected ellipse centres carry the
# detector error and the circle-centre bias, so E_RMS is small, not 0.
img=(--truth "$work/exact/sim/truth.json" --dataset "$work/exact/sim/dataset.json")
run "$robocal" evaluate plan "$work/exact/sim/dataset.json" --result "$work/exact/result.json" \
  -o "$work/img_plan.json" --poses 1 --distance-m 0.6 --seed 7 --model calibrated
run "$robocal" simulate capture "${img[@]}" --joints "$work/img_plan.json" --out "$work/img1" --images
[ -f "$work/img1/calibrated_pose01.png" ] || fail "capture --images wrote no calibrated_pose01.png"
run "$robocal" evaluate retarget "$work/img_plan.json" --images "$work/img1" -o "$work/img_plan2.json"
run "$robocal" simulate capture "${img[@]}" --joints "$work/img_plan2.json" --out "$work/img2" --images
run "$robocal" evaluate score "$work/img_plan2.json" --images "$work/img2" -o "$work/img_evaluation.json"
python3 - "$work/img_evaluation.json" <<'PY' || fail "image flow: calibrated E_RMS not below 0.5 px"
import json, sys
models = json.load(open(sys.argv[1]))["models"]
assert list(models) == ["calibrated"], list(models)
rms = models["calibrated"]["E_RMS_px"]
print(f"images: calibrated E_RMS {rms:.4f} px, E_T {models['calibrated']['E_T_m'] * 1e3:.4f} mm")
sys.exit(0 if rms < 0.5 else 1)
PY

# --- Bad input: exit 2, one line naming the file and field, no output. ---
expect_bad() {  # expect_bad OUTPUT NEEDLE CMD...
  local output="$1" needle="$2"
  shift 2
  local rc=0
  "$@" > /dev/null 2> "$work/err.txt" || rc=$?
  [ "$rc" -eq 2 ] || fail "$* -> exit $rc, expected 2: $(cat "$work/err.txt")"
  grep -q -- "$needle" "$work/err.txt" || fail "$*: message lacks '$needle': $(cat "$work/err.txt")"
  [ "$(wc -l < "$work/err.txt")" -eq 1 ] || fail "$*: not one line: $(cat "$work/err.txt")"
  [ ! -e "$output" ] || fail "$*: left $output behind"
}
# A missing image.
mkdir -p "$work/q1_missing"
cp "$work"/q1/*.points.json "$work/q1_missing/"
rm "$work/q1_missing/calibrated_pose02.points.json"
expect_bad "$work/bad_plan2.json" "calibrated_pose02.png.*models\[0\].targets\[1\]" \
  "$robocal" evaluate retarget "$work/plan.json" --images "$work/q1_missing" -o "$work/bad_plan2.json"
# No target in an image (a points file with found = false, and an empty PNG).
sed -i 's/"found": true/"found": false/' "$work/q1_missing/nominal_pose01.points.json"
cp "$work/q1/calibrated_pose02.points.json" "$work/q1_missing/"
expect_bad "$work/bad_plan2.json" "nominal_pose01.points.json.*target not found" \
  "$robocal" evaluate retarget "$work/plan.json" --images "$work/q1_missing" -o "$work/bad_plan2.json"
mkdir -p "$work/q2_blank"
cp "$work"/q2/*.points.json "$work/q2_blank/"
rm "$work/q2_blank/calibrated_pose01.points.json"
python3 -c "
import zlib, struct, sys
w, h = 64, 48
raw = b''.join(b'\x00' + bytes([128]) * w for _ in range(h))
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
open(sys.argv[1], 'wb').write(png)" "$work/q2_blank/calibrated_pose01.png"
expect_bad "$work/bad_evaluation.json" "calibrated_pose01.png (.*models\[0\].targets\[0\]): target not found" \
  "$robocal" evaluate score "$work/plan2.json" --images "$work/q2_blank" -o "$work/bad_evaluation.json"
# Malformed plans.
printf '{"format": "robocal-evaluation-plan", "version": 2' > "$work/truncated.json"
expect_bad "$work/bad_plan2.json" "truncated.json: not valid JSON" \
  "$robocal" evaluate retarget "$work/truncated.json" --images "$work/q1" -o "$work/bad_plan2.json"
python3 -c "
import json, sys
plan = json.load(open(sys.argv[1]))
plan['models'][1]['targets'][2]['joints_start_deg'] = 'up'
json.dump(plan, open(sys.argv[2], 'w'))" "$work/plan.json" "$work/bad_joints.json"
expect_bad "$work/bad_plan2.json" "bad_joints.json: models\[1\].targets\[2\].joints_start_deg: expected" \
  "$robocal" evaluate retarget "$work/bad_joints.json" --images "$work/q1" -o "$work/bad_plan2.json"
expect_bad "$work/bad_evaluation.json" "plan.json: stage: expected \"step7\"" \
  "$robocal" evaluate score "$work/plan.json" --images "$work/q2" -o "$work/bad_evaluation.json"
expect_bad "$work/bad_plan2.json" "nowhere: --images" \
  "$robocal" evaluate retarget "$work/plan.json" --images "$work/nowhere" -o "$work/bad_plan2.json"
expect_bad "$work/bad_capture/calibrated_pose01.points.json" "plan_missing.json" \
  "$robocal" simulate capture "${cell[@]}" --joints "$work/plan_missing.json" --out "$work/bad_capture"

finish evaluate_real_flow
