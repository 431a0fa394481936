#!/usr/bin/env bash
# The 3D path end to end (docs/cli.md, docs/adjustment.md "Gauss-Helmert"):
# simulate --scenario paper-3d -> calibrate -> evaluate on a small cell
# (15 scans as in the paper, every 8th ray): the calibrated Ebar_RMS (eq. 42),
# mean over four seeds, at least 75 % below the nominal model's (a regression
# bound: issue 8 asks 85 % on the paper's cell, which these four seeds at every
# 8th ray give only in part, 81-87 % depending on which points the matcher
# hands on; `robocal bench paper-3d` measures it, docs/scan-pipeline.md); a scan
# without the object is left out by name; bad clouds (empty, truncated, in millimetres, no object anywhere) give exit 2,
# one line naming the file, and no result.json.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok sim "$robocal" simulate --scenario paper-3d -o "$work/sim" --poses 15 --seed 3 \
  --cloud-stride 8
expect_ok validate "$robocal" validate "$work/sim/dataset.json"
expect_grep "cloud points: [0-9]+" "$work/validate.out" "validate reads the clouds"

expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json"
expect_grep "object found in 15 of 15 scans" "$work/calibrate.out" "every scan matched"
expect_grep "correspondences: [0-9]+ re-assigned" "$work/calibrate.out" "re-assignment reported"
expect_grep '"functional_model": "gauss_helmert"' "$work/result.json" "Gauss-Helmert result"
expect_grep '"name": "hand_eye.tx"' "$work/result.json" "camera-path parameter names"
# Issue 22 (b), (c): the dataset's fingerprint and --sigma-step-tolerance
# reach the scan path as they reach the camera path.
expect_grep '"dataset_fingerprint": "fnv1a64:[0-9a-f]{16}"' "$work/result.json" \
  "scan result.json has the dataset fingerprint"
expect_ok tolerance "$robocal" calibrate "$work/sim/dataset.json" -o "$work/tolerance.json" \
  --sigma-step-tolerance 0.25
# The looser stopping rule ends the outer iterations' solves sooner (seed 3:
# 11 iterations against 13; 13 either way when the option is dropped).
iterations() { sed -n 's/^ *"iterations": \([0-9]*\),.*/\1/p' "$1"; }
[[ "$(iterations "$work/tolerance.json")" -lt "$(iterations "$work/result.json")" ]] ||
  fail "--sigma-step-tolerance 0.25 does not reach the scan adjustment: $(iterations \
    "$work/tolerance.json") iterations, $(iterations "$work/result.json") with the default"

expect_ok evaluate "$robocal" evaluate "$work/sim/dataset.json" --result "$work/result.json" \
  --truth "$work/sim/truth.json" --poses 6 -o "$work/evaluation.json"
# The Ebar_RMS reduction is judged on the mean over four cells (seeds 3-6),
# not on one seed's luck. The sanitized tree runs seed 3 only and leaves the
# mean to the normal tree.
more_seeds="4 5 6"
[[ "$sanitized_tree" == 1 ]] && more_seeds=""
for seed in $more_seeds; do
  expect_ok "sim$seed" "$robocal" simulate --scenario paper-3d -o "$work/sim$seed" --poses 15 \
    --seed "$seed" --cloud-stride 8
  expect_ok "calibrate$seed" "$robocal" calibrate "$work/sim$seed/dataset.json" \
    -o "$work/result$seed.json"
  expect_ok "evaluate$seed" "$robocal" evaluate "$work/sim$seed/dataset.json" \
    --result "$work/result$seed.json" --truth "$work/sim$seed/truth.json" --poses 6 \
    -o "$work/evaluation$seed.json"
done
[[ "$sanitized_tree" == 1 ]] || python3 - "$work"/evaluation.json "$work"/evaluation[456].json <<'PY' || fail "mean calibrated E_RMS not 75 % below the nominal's"
import json, sys
before, after = [], []
for path in sys.argv[1:]:
    e = json.load(open(path))
    before.append(e["models"]["nominal"]["E_RMS_m"])
    after.append(e["models"]["calibrated"]["E_RMS_m"])
    print(f"{path}: E_RMS nominal {before[-1]*1e3:.4f} mm, calibrated {after[-1]*1e3:.4f} mm")
mean_before, mean_after = sum(before) / len(before), sum(after) / len(after)
print(f"mean over {len(before)} seeds: nominal {mean_before*1e3:.4f} mm, calibrated "
      f"{mean_after*1e3:.4f} mm, {100 * (1 - mean_after / mean_before):.1f} % lower")
sys.exit(0 if mean_after <= 0.25 * mean_before else 1)
PY

# Helpers: a copy of the dataset whose cloud k is replaced.
copy_cell() {  # NAME
  cp -r "$work/sim" "$work/$1"
}
ply_rewrite() {  # FILE MODE: mm (coordinates x 1000) | plane (a flat patch, no object)
  python3 - "$1" "$2" <<'PY'
import struct, sys
path, mode = sys.argv[1], sys.argv[2]
data = open(path, "rb").read()
end = data.index(b"end_header\n") + len(b"end_header\n")
n = (len(data) - end) // 24
xyz = struct.unpack("<%dd" % (3 * n), data[end:end + 24 * n])
if mode == "mm":
    xyz = [v * 1000.0 for v in xyz]
else:
    xyz = []
    for i in range(120):
        for j in range(120):
            xyz += [-0.15 + 0.0025 * i, -0.15 + 0.0025 * j, 0.45]
    n = len(xyz) // 3
header = (b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % n +
          b"property double x\nproperty double y\nproperty double z\nend_header\n")
open(path, "wb").write(header + struct.pack("<%dd" % len(xyz), *xyz))
PY
}

# One scan without the object: left out by name, the calibration goes on.
copy_cell one_empty
ply_rewrite "$work/one_empty/clouds/station0_scan002.ply" plane
expect_ok one_empty "$robocal" calibrate "$work/one_empty/dataset.json" -o "$work/one_empty.json"
expect_grep "station0_scan002.ply: object not found.*left out" "$work/one_empty.out" \
  "the scan without the object is named"
expect_grep "object found in 14 of 15 scans" "$work/one_empty.out" "14 scans used"
expect_ok validate_one_empty "$robocal" validate "$work/one_empty/dataset.json"
expect_grep "station0_scan002.ply: object not found.*left out" "$work/validate_one_empty.out" \
  "validate names the scan without the object too"
expect_grep "found in 14 of 15 scans" "$work/validate_one_empty.out" "validate matches every scan"

# Bad clouds: exit 2, one line naming the file, nothing written.
copy_cell bad
: > "$work/bad/clouds/station0_scan001.ply"
expect_fail 2 empty "$robocal" calibrate "$work/bad/dataset.json" -o "$work/empty.json"
expect_grep "station0_scan001.ply: empty file" "$work/empty.err" "empty cloud named"
[[ ! -e "$work/empty.json" ]] || fail "an empty cloud wrote a result"
expect_fail 2 validate_empty "$robocal" validate "$work/bad/dataset.json"
expect_grep "station0_scan001.ply" "$work/validate_empty.err" "validate names the empty cloud"

cp "$work/sim/clouds/station0_scan001.ply" "$work/bad/clouds/station0_scan001.ply"
head -c 5000 "$work/sim/clouds/station0_scan004.ply" > "$work/bad/clouds/station0_scan004.ply"
expect_fail 2 truncated "$robocal" calibrate "$work/bad/dataset.json" -o "$work/truncated.json"
expect_grep "station0_scan004.ply: .*truncated" "$work/truncated.err" "truncated cloud named"
expect_fail 2 validate_truncated "$robocal" validate "$work/bad/dataset.json"
expect_grep "station0_scan004.ply: .*truncated" "$work/validate_truncated.err" "validate names the truncated cloud"
[[ ! -e "$work/truncated.json" ]] || fail "a truncated cloud wrote a result"

cp "$work/sim/clouds/station0_scan004.ply" "$work/bad/clouds/station0_scan004.ply"
ply_rewrite "$work/bad/clouds/station0_scan005.ply" mm
expect_fail 2 millimetres "$robocal" calibrate "$work/bad/dataset.json" -o "$work/mm.json"
expect_grep "station0_scan005.ply: .*expected metres" "$work/millimetres.err" "mm cloud named"
expect_fail 2 validate_millimetres "$robocal" validate "$work/bad/dataset.json"
expect_grep "station0_scan005.ply: .*expected metres" "$work/validate_millimetres.err" "validate names the mm cloud"
[[ ! -e "$work/mm.json" ]] || fail "a cloud in mm wrote a result"

copy_cell none
for file in "$work"/none/clouds/*.ply; do ply_rewrite "$file" plane; done
expect_fail 2 no_object "$robocal" calibrate "$work/none/dataset.json" -o "$work/none.json"
expect_grep "found in none of the 15 clouds" "$work/no_object.err" "no object anywhere"
expect_fail 2 validate_no_object "$robocal" validate "$work/none/dataset.json"
expect_grep "found in none of the 15 clouds" "$work/validate_no_object.err" "validate: no object anywhere"
[[ ! -e "$work/none.json" ]] || fail "clouds without the object wrote a result"
for label in empty truncated millimetres no_object validate_empty validate_truncated \
             validate_millimetres validate_no_object; do
  [[ "$(wc -l < "$work/$label.err")" -eq 1 ]] || fail "$label: expected one line: $(cat "$work/$label.err")"
done

finish scan_pipeline
