#!/usr/bin/env bash
# Two reports rendered at the same time, each with its own Xvfb (no DISPLAY):
# both succeed, and their PNGs are byte-identical (the same input gives the
# same figures, also across processes).
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
unset DISPLAY

expect_ok simulate "$robocal" simulate --out "$work/sim" --poses 6
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/sim/result.json" --quiet
"$robocal" report "$work/sim/result.json" --out "$work/a" > "$work/a.out" 2>&1 &
pid_a=$!
"$robocal" report "$work/sim/result.json" --out "$work/b" > "$work/b.out" 2>&1 &
pid_b=$!
wait "$pid_a" || fail "first report failed: $(cat "$work/a.out")"
wait "$pid_b" || fail "second report failed: $(cat "$work/b.out")"
count=0
for png in "$work"/a/*.png; do
  name=$(basename "$png")
  cmp -s "$png" "$work/b/$name" || fail "$name differs between the two reports"
  count=$((count + 1))
done
(( count >= 8 )) || fail "only $count figures rendered"
[[ -s "$work/a/index.html" && -s "$work/b/index.html" ]] || fail "index.html missing"
echo "two reports rendered at once: $count figures each, byte-identical"
finish report_parallel
