#!/usr/bin/env bash
# `robocal calibrate` end to end on a simulated cell (docs/adjustment.md):
# exit 0, a summary table, result.json with the names of issue 3 item 10;
# --fix takes a parameter out of the estimation; an unknown --fix name and a
# missing dataset exit with 2 and leave no result file.
# Usage: bash calibrate_run.sh PATH/TO/robocal
set -u
robocal="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$robocal" simulate --out "$work/sim" --seed 3 --poses 10 > /dev/null || fail "simulate failed"

"$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json" > "$work/stdout.txt"
rc=$?
[ "$rc" -eq 0 ] || fail "calibrate exit $rc: $(cat "$work/stdout.txt")"
grep -q "^joint2.theta " "$work/stdout.txt" || fail "summary table lacks joint2.theta"
grep -q "sigma0 = " "$work/stdout.txt" || fail "summary lacks sigma0"
for key in '"parameters"' '"sigma0"' '"redundancy"' '"iterations"' '"converged": true' \
           '"rms_px"' '"timings"' '"jacobian_s"' '"residuals"' '"dx_px"' '"state"' \
           '"name": "hand_eye.gamma"' '"name": "world_base\[0\].tx"' '"name": "camera.kappa"' \
           '"name": "joint5.alpha"' '"std"' '"unit"' '"estimated"' '"T"'; do
  grep -q "$key" "$work/result.json" || fail "result.json lacks $key"
done

# --fix: camera.kappa is then not estimated.
"$robocal" calibrate "$work/sim/dataset.json" -o "$work/fixed.json" --fix camera.kappa --quiet
rc=$?
[ "$rc" -eq 0 ] || fail "calibrate --fix exit $rc"
grep -A5 '"name": "camera.kappa"' "$work/fixed.json" | grep -q '"estimated": false' ||
  fail "--fix camera.kappa still estimated"

# Unknown name: exit 2, one line naming it, no output.
"$robocal" calibrate "$work/sim/dataset.json" -o "$work/bad.json" --fix camera.focus \
  > /dev/null 2> "$work/stderr.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "unknown --fix name: exit $rc, expected 2"
grep -q 'camera.focus' "$work/stderr.txt" || fail "unknown --fix name not named: $(cat "$work/stderr.txt")"
[ ! -e "$work/bad.json" ] || fail "result written despite the error"

"$robocal" calibrate "$work/missing.json" -o "$work/bad.json" > /dev/null 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "missing dataset: exit $rc, expected 2"

if [ "$failures" -eq 0 ]; then echo "1 passed, 0 failed"; else echo "0 passed, 1 failed"; exit 1; fi
