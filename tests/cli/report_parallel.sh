#!/usr/bin/env bash
# Two reports rendered at the same time, each with its own Xvfb (no DISPLAY),
# 20 rounds (issue 10: "two reports rendered at the same time both succeed,
# 20 of 20 times"): every report succeeds, and every PNG is byte-identical
# to the first round's (the same input gives the same figures, also across
# processes and servers). ROBOCAL_REPORT_ROUNDS overrides the 20; the
# sanitized tree runs 3 rounds (the same code under the sanitizers).
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
unset DISPLAY
default_rounds=20
[[ "$sanitized_tree" == 1 ]] && default_rounds=3
rounds=${ROBOCAL_REPORT_ROUNDS:-$default_rounds}

expect_ok simulate "$robocal" simulate --out "$work/sim" --poses 6
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/sim/result.json" --quiet
succeeded=0
start=$SECONDS
for ((round = 1; round <= rounds; round++)); do
  rm -rf "$work/a" "$work/b"
  "$robocal" report "$work/sim/result.json" --out "$work/a" > "$work/a.out" 2>&1 &
  pid_a=$!
  "$robocal" report "$work/sim/result.json" --out "$work/b" > "$work/b.out" 2>&1 &
  pid_b=$!
  ok=1
  wait "$pid_a" || { ok=0; fail "round $round: first report failed: $(cat "$work/a.out")"; }
  wait "$pid_b" || { ok=0; fail "round $round: second report failed: $(cat "$work/b.out")"; }
  [[ -s "$work/a/index.html" && -s "$work/b/index.html" ]] || { ok=0; fail "round $round: index.html missing"; }
  if (( round == 1 )); then
    mkdir -p "$work/first"
    cp "$work"/a/*.png "$work/first/"
  fi
  count=0
  for png in "$work"/first/*.png; do
    name=$(basename "$png")
    cmp -s "$png" "$work/a/$name" || { ok=0; fail "round $round: $name of the first report differs from round 1"; }
    cmp -s "$png" "$work/b/$name" || { ok=0; fail "round $round: $name differs between the two reports"; }
    count=$((count + 1))
  done
  (( count >= 8 )) || { ok=0; fail "round $round: only $count figures rendered"; }
  succeeded=$((succeeded + ok))
done
echo "two reports rendered at once: $succeeded of $rounds rounds succeeded, $count figures each," \
     "byte-identical across all $((2 * rounds)) reports ($((SECONDS - start)) s)"
finish report_parallel
