#!/usr/bin/env bash
# The capture time and the 3D-sensor candidates of `robocal discover`
# (docs/discovery.md "Capture time", "Scan datasets"):
#  - `simulate --capture-interval-s 60 --inject joint3.drift.theta=...` writes
#    time_s per capture and the injected rate in truth.json; discover names
#    joint3.drift.theta;
#  - `simulate --scenario paper-3d --inject sensor.depth_scale=...` measures the
#    clouds with that depth scale; discover on the scan dataset names
#    sensor.depth_scale and writes discovery.json and result.json;
#  - bad --inject items and a negative interval exit with 2, nothing written.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok sim "$robocal" simulate --out "$work/sim" --seed 41 --poses 24 --noise-px 0.3 \
  --capture-interval-s 60 --inject joint3.drift.theta=2e-7
expect_grep '"time_s": 1380' "$work/sim/dataset.json" "the 24th capture at 23 min"
expect_grep '"name": "joint_drift.j3.theta"' "$work/sim/truth.json" "truth.json lists the drift"
expect_ok disc "$robocal" discover "$work/sim/dataset.json" -o "$work/disc" --no-fix-proposals
expect_grep "^named: joint3.drift.theta" "$work/disc.out" "the drift is named"
expect_grep '"name": "unexplained.time"' "$work/disc/discovery.json" "unexplained.time is scored"

expect_ok sim3d "$robocal" simulate --scenario paper-3d -o "$work/sim3d" --poses 16 --seed 3 \
  --noise-mm 0.2 --cloud-stride 8 --inject sensor.depth_scale=4e-3
expect_ok disc3d "$robocal" discover "$work/sim3d/dataset.json" -o "$work/disc3d"
expect_grep "^named: sensor.depth_scale" "$work/disc3d.out" "the depth scale is named"
for key in '"functional_model": "gauss_helmert"' '"name": "sensor.depth_offset"' '"p_holm"' \
           '"rms_holdout_baseline_mm"' '"holdout_captures"'; do
  expect_grep "$key" "$work/disc3d/discovery.json" "discovery.json has $key"
done
expect_grep '"camera.depth_scale"' "$work/disc3d/result.json" "result.json has the depth scale"

expect_fail 2 bad_scan "$robocal" simulate --scenario paper-3d -o "$work/bad1" --inject joint2.elastic=1e-4
[[ ! -e "$work/bad1/dataset.json" ]] || fail "a camera effect on paper-3d wrote a dataset"
expect_fail 2 bad_value "$robocal" simulate --scenario paper-3d -o "$work/bad2" --inject sensor.depth_scale=x
expect_fail 2 bad_drift "$robocal" simulate -o "$work/bad3" --inject joint9.drift.theta=1e-7
expect_fail 2 bad_interval "$robocal" simulate -o "$work/bad4" --capture-interval-s -1
[[ ! -e "$work/bad3" && ! -e "$work/bad4" ]] || fail "bad input left output behind"
finish discover_time_scan
