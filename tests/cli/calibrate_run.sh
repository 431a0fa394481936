#!/usr/bin/env bash
# `robocal calibrate` end to end on a simulated cell (docs/adjustment.md):
# exit 0, a summary table, result.json with the names of issue 3 item 10;
# --fix takes a parameter out of the estimation; an unknown --fix name and a
# missing dataset exit with 2 and leave no result file.
# Usage: bash calibrate_run.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok simulate "$robocal" simulate --out "$work/sim" --seed 3 --poses 10

expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json"
stdout="$work/calibrate.out"
expect_grep "^joint2.theta " "$stdout" "summary table lacks joint2.theta"
expect_grep "sigma0 = " "$stdout" "summary lacks sigma0"
for key in '"parameters"' '"sigma0"' '"redundancy"' '"iterations"' '"converged": true' \
           '"rms_px"' '"timings"' '"jacobian_s"' '"residuals"' '"dx_px"' '"state"' \
           '"name": "hand_eye.gamma"' '"name": "world_base\[0\].tx"' '"name": "camera.kappa"' \
           '"name": "joint5.alpha"' '"std"' '"unit"' '"estimated"' '"T"'; do
  grep -q "$key" "$work/result.json" 2> /dev/null || fail "result.json lacks $key"
done

# --fix: camera.kappa is then not estimated.
expect_ok fix "$robocal" calibrate "$work/sim/dataset.json" -o "$work/fixed.json" \
  --fix camera.kappa --quiet
grep -A5 '"name": "camera.kappa"' "$work/fixed.json" 2> /dev/null | grep -q '"estimated": false' ||
  fail "--fix camera.kappa still estimated"

# Unknown name: exit 2, one line naming it, no output.
expect_fail 2 unknown_fix "$robocal" calibrate "$work/sim/dataset.json" -o "$work/bad.json" \
  --fix camera.focus
expect_grep 'camera\.focus' "$work/unknown_fix.err" "unknown --fix name not named"
[ ! -e "$work/bad.json" ] || fail "result written despite the error"

expect_fail 2 missing_dataset "$robocal" calibrate "$work/missing.json" -o "$work/bad.json"

# -o into folders that do not exist yet: created (docs/cli.md).
expect_ok new_folder "$robocal" calibrate "$work/sim/dataset.json" -o "$work/new/sub/result.json" --quiet
[ -s "$work/new/sub/result.json" ] || fail "result.json in a new folder not written"
# An output that cannot be created fails before any work (no "gross errors" line:
# the adjustment never ran), naming the path and the cause.
touch "$work/plain_file"
expect_fail 2 not_a_folder "$robocal" calibrate "$work/sim/dataset.json" -o "$work/plain_file/x/result.json"
expect_grep 'plain_file is not a folder' "$work/not_a_folder.err" "uncreatable output not explained"
if grep -q "gross errors" "$work/not_a_folder.out" 2> /dev/null; then
  fail "calibrate computed before refusing its output"
fi

finish calibrate_run
