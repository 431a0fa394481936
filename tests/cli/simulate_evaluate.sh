#!/usr/bin/env bash
# `robocal simulate` and `robocal evaluate` end to end (docs/simulation.md,
# docs/evaluation.md): the files and keys they write, --fixed-at, the
# evaluation of both models, the real-robot `evaluate plan`, and the exit
# codes of bad input (2) and missing features (3), leaving no output behind.
# Usage: bash simulate_evaluate.sh PATH/TO/robocal
set -u
robocal="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$robocal" simulate --out "$work/sim" --seed 4 --poses 12 --noise-px 0.5 --error-factor 2 \
  --fixed-at nominal > "$work/stdout.txt"
rc=$?
[ "$rc" -eq 0 ] || fail "simulate exit $rc: $(cat "$work/stdout.txt")"
[ -f "$work/sim/dataset.json" ] || fail "no dataset.json"
[ -f "$work/sim/truth.json" ] || fail "no truth.json"
grep -q "12 captures" "$work/stdout.txt" || fail "summary lacks 12 captures: $(cat "$work/stdout.txt")"
for key in '"format": "robocal-truth"' '"fixed_at": "nominal"' '"noise_px": 0.5' \
           '"error_factor": 2.0' '"seed": 4' '"name": "joint1.theta"' '"name": "camera.kappa"' \
           '"name": "hand_eye.gamma"' '"name": "world_base\[0\].tz"' '"unit": "m^-2"' \
           '"fixed_parameters"' '"captures"' '"tilt_deg"'; do
  grep -q "$key" "$work/sim/truth.json" || fail "truth.json lacks $key"
done

"$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json" --quiet > /dev/null ||
  fail "calibrate failed"
"$robocal" evaluate "$work/sim/dataset.json" --result "$work/result.json" \
  --truth "$work/sim/truth.json" -o "$work/evaluation.json" --poses 4 > "$work/eval.txt"
rc=$?
[ "$rc" -eq 0 ] || fail "evaluate exit $rc: $(cat "$work/eval.txt")"
grep -q "calibrated" "$work/eval.txt" || fail "evaluate summary lacks the calibrated row"
for key in '"nominal"' '"calibrated"' '"E_RMS_px"' '"E_T_m"' '"E_R_rad"' '"per_pose"' \
           '"joints_start_deg"' '"joints_reference_deg"' '"reduction"' '"poses": 4'; do
  grep -q "$key" "$work/evaluation.json" || fail "evaluation.json lacks $key"
done

"$robocal" evaluate plan "$work/sim/dataset.json" --result "$work/result.json" \
  -o "$work/plan.json" --poses 3 > /dev/null
rc=$?
[ "$rc" -eq 0 ] || fail "evaluate plan exit $rc"
grep -q '"stage": "step4"' "$work/plan.json" || fail "plan.json lacks stage step4"

# Bad input: exit 2, no output written.
"$robocal" simulate --out "$work/bad" --fixed-at sometimes > /dev/null 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "--fixed-at sometimes: exit $rc, expected 2"
[ ! -e "$work/bad/dataset.json" ] || fail "bad simulate left a dataset"
"$robocal" simulate --out "$work/bad" --scenario "$work/none.json" > /dev/null 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "missing scenario: exit $rc, expected 2"
grep -q "none.json" "$work/err.txt" || fail "missing scenario not named: $(cat "$work/err.txt")"
"$robocal" evaluate "$work/sim/dataset.json" --result "$work/missing.json" \
  --truth "$work/sim/truth.json" -o "$work/bad_eval.json" > /dev/null 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "missing result: exit $rc, expected 2"
[ ! -e "$work/bad_eval.json" ] || fail "failed evaluate left an output file"
# Real robot without truth: not implemented in this form (exit 3).
"$robocal" evaluate "$work/sim/dataset.json" --result "$work/result.json" \
  -o "$work/real.json" > /dev/null 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 3 ] || fail "evaluate without --truth: exit $rc, expected 3"
"$robocal" bench paper-camera --experiments 7 --out "$work/bench" > /dev/null 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "bench --experiments 7: exit $rc, expected 2"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "simulate_evaluate: ok"
