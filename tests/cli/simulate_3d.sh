#!/usr/bin/env bash
# `robocal simulate --scenario paper-3d` (docs/simulation.md "3D scenarios"):
# a dataset of "cloud" captures with PLY files and truth.json that validate
# accepts, deterministic per seed; camera-only options are refused with
# exit 2 and nothing written.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok sim3d "$robocal" simulate --scenario paper-3d -o "$work/sim" --poses 2 --seed 5 \
  --noise-mm 0.2 --cloud-stride 8 --fixed-at nominal
expect_grep "2 scans" "$work/sim3d.out" "summary names the scans"
[[ -f "$work/sim/clouds/station0_scan000.ply" && -f "$work/sim/clouds/station0_scan001.ply" ]] ||
  fail "no clouds/station0_scan00{0,1}.ply"
head -c 200 "$work/sim/clouds/station0_scan000.ply" | grep -aq "binary_little_endian" ||
  fail "clouds are not binary little-endian PLY"
for key in '"cloud": "clouds/station0_scan000.ply"' '"sigma_mm": 0.2' '"plugin": "structured_light"' \
           '"plugin": "cad_frustum"'; do
  grep -q "$key" "$work/sim/dataset.json" || fail "dataset.json lacks $key"
done
for key in '"noise_mm": 0.2' '"fixed_at": "nominal"' '"scenario": "paper_3d"' '"cloud_points"' \
           '"T_s_w"' '"name": "camera.depth_scale"'; do
  grep -q "$key" "$work/sim/truth.json" || fail "truth.json lacks $key"
done
expect_ok validate "$robocal" validate "$work/sim/dataset.json"
expect_grep "2 clouds" "$work/validate.out" "validate counts the clouds"

# Same seed, same files.
expect_ok again "$robocal" simulate --scenario paper-3d -o "$work/again" --poses 2 --seed 5 \
  --noise-mm 0.2 --cloud-stride 8 --fixed-at nominal
cmp -s "$work/sim/clouds/station0_scan001.ply" "$work/again/clouds/station0_scan001.ply" ||
  fail "the same seed gave a different cloud"
cmp -s "$work/sim/truth.json" "$work/again/truth.json" || fail "the same seed gave another truth"

# Camera options on a 3D scenario and 3D options on a camera scenario.
expect_fail 2 noise_px "$robocal" simulate --scenario paper-3d -o "$work/bad1" --noise-px 1
expect_grep "use --noise-mm" "$work/noise_px.err" "names the 3D option"
[[ ! -e "$work/bad1/dataset.json" ]] || fail "--noise-px on paper-3d wrote a dataset"
expect_fail 2 noise_mm "$robocal" simulate -o "$work/bad2" --noise-mm 1
expect_grep "use --noise-px" "$work/noise_mm.err" "names the camera option"
[[ ! -e "$work/bad2" ]] || fail "--noise-mm on the camera cell wrote something"
expect_fail 2 images "$robocal" simulate --scenario paper-3d -o "$work/bad3" --images
[[ ! -e "$work/bad3/dataset.json" ]] || fail "--images on paper-3d wrote a dataset"

finish simulate_3d
