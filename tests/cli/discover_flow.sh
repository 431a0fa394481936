#!/usr/bin/env bash
# `robocal simulate --inject` and `robocal discover` end to end
# (docs/discovery.md): a hidden joint elasticity is named, discovery.json has
# its documented keys, result.json of the extended model is read by
# evaluate; bad input exits with 2 and leaves no output behind.
# Usage: bash discover_flow.sh PATH/TO/robocal
set -u
robocal="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$robocal" simulate --out "$work/sim" --seed 5 --poses 16 --noise-px 0.5 \
  --inject joint2.elastic=3e-5 > /dev/null || fail "simulate --inject failed"
grep -q '"name": "joint_elastic.j2"' "$work/sim/truth.json" || fail "truth.json lacks joint_elastic.j2"

"$robocal" discover "$work/sim/dataset.json" -o "$work/disc" --no-fix-proposals \
  > "$work/stdout.txt" 2> "$work/stderr.txt"
rc=$?
[ "$rc" -eq 0 ] || fail "discover exit $rc: $(cat "$work/stderr.txt")"
grep -q "named: joint2.elastic" "$work/stdout.txt" || fail "joint2.elastic not named: $(cat "$work/stdout.txt")"
grep -q "^baseline: sigma0" "$work/stderr.txt" || fail "no progress lines on stderr"
for key in '"format": "robocal discovery"' '"named"' '"stop_reason"' '"rms_holdout_baseline_px"' \
           '"rms_holdout_final_px"' '"unexplained"' '"unidentifiable"' '"holdout_captures"' \
           '"p_holm"' '"separability"' '"estimates"' '"sigma"' '"class"' '"name": "joint2.elastic"'; do
  grep -q "$key" "$work/disc/discovery.json" || fail "discovery.json lacks $key"
done
grep -q '"joint_elastic"' "$work/disc/result.json" || fail "result.json lacks the extension"
"$robocal" evaluate "$work/sim/dataset.json" --result "$work/disc/result.json" \
  --truth "$work/sim/truth.json" -o "$work/evaluation.json" > /dev/null ||
  fail "evaluate refused the extended result.json"

expect_code() {
  local code="$1"; shift
  "$@" > /dev/null 2> "$work/err.txt"
  local got=$?
  [ "$got" -eq "$code" ] || fail "$* exit $got, expected $code: $(cat "$work/err.txt")"
  [ "$(wc -l < "$work/err.txt")" -eq 1 ] || fail "$*: not one line on stderr: $(cat "$work/err.txt")"
}
expect_code 2 "$robocal" discover "$work/sim/dataset.json" -o "$work/bad1" --holdout 1.5
[ -e "$work/bad1" ] && fail "--holdout 1.5 left $work/bad1"
# Issue 25, item 5: more folds than captures (16) is refused before any
# work; --holdout 0 holds nothing out and the summary says so instead of
# "held-out RMS 0.0000 -> 0.0000 px" (the progress lines still show 0).
expect_code 2 "$robocal" discover "$work/sim/dataset.json" -o "$work/bad11" --folds 50
grep -q "folds: 50 folds for 16 captures" "$work/err.txt" || fail "--folds 50: $(cat "$work/err.txt")"
[ -e "$work/bad11" ] && fail "--folds 50 left $work/bad11"
"$robocal" discover "$work/sim/dataset.json" -o "$work/none_held" --holdout 0 --max-iterations 1 \
  > "$work/none_held.txt" 2>&1 || fail "--holdout 0 failed: $(cat "$work/none_held.txt")"
grep -q "held-out RMS: none (--holdout 0 holds no capture out)" "$work/none_held.txt" ||
  fail "--holdout 0: $(cat "$work/none_held.txt")"
grep -q "^held-out RMS 0.0000" "$work/none_held.txt" && fail "--holdout 0 printed a held-out RMS of 0"
touch "$work/afile"
expect_code 2 "$robocal" discover "$work/sim/dataset.json" -o "$work/afile"
expect_code 2 "$robocal" simulate --out "$work/bad2" --inject joint2.elastic
expect_code 2 "$robocal" simulate --out "$work/bad3" --inject no_such.effect=1
[ -e "$work/bad2/dataset.json" ] && fail "bad --inject left a dataset"
# Bad values of the capture-time options: one line, exit 2, nothing written.
expect_code 2 "$robocal" simulate --out "$work/bad4" --poses 3 --capture-interval-s nan
expect_code 2 "$robocal" simulate --out "$work/bad5" --poses 3 --capture-interval-s -1
expect_code 2 "$robocal" simulate --out "$work/bad6" --poses 3 --inject joint9.drift.theta=1e-4
expect_code 2 "$robocal" simulate --out "$work/bad7" --poses 3 --inject joint2.drift.foo=1e-4
expect_code 2 "$robocal" simulate --out "$work/bad8" --poses 3 --inject joint2.drift.theta=abc
# An amplitude so large that points leave the image: refused, nothing left.
expect_code 2 "$robocal" simulate --out "$work/bad9" --poses 3 --inject joint2.warmup=1e9
grep -q "fails its own checks" "$work/err.txt" || fail "warmup=1e9: $(cat "$work/err.txt")"
expect_code 2 "$robocal" simulate --out "$work/bad10" --poses 3 --inject joint2.drift.theta=1e300
for k in 4 5 6 7 8 9 10; do
  [ -e "$work/bad$k" ] && fail "a refused simulate left $work/bad$k"
done

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "discover flow holds"
