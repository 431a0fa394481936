#!/usr/bin/env bash
# robocal bench discover's CSV (docs/discovery.md "Bench"): one line per
# finished run after the header; --summarize prints the table of a whole or
# cut-off CSV (the half line a stop leaves is skipped and counted), with
# Clopper-Pearson intervals; --first-run repeats a run of a bench exactly; a
# file that is not the bench's CSV exits 2 naming it.
# Usage: bash bench_discover_csv.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok bench "$robocal" bench discover --runs 2 --jobs 1 --seed 41 --cases null,absorbed \
  --poses 12 --out "$work/b"
csv="$work/b/discover.csv"
[ "$(wc -l < "$csv")" -eq 3 ] || fail "discover.csv: expected the header and 2 run lines"
head -1 "$csv" | grep -q '^run,type,lambda,truth,named,' || fail "discover.csv: header"
expect_grep "null data: a false effect named in 0 of 1 = 0.0 % \[0.0-97.5 %\]" "$work/bench.out" \
  "the null row with its Clopper-Pearson interval"

# The table again from the file, then from the file cut in the middle of its last line.
expect_ok whole "$robocal" bench discover --summarize "$csv"
expect_grep "runs: 2 finished, 0 failed" "$work/whole.out" "--summarize of the whole CSV"
expect_grep "absorbed by the model's own parameters: no name in" "$work/whole.out" "absorbed row"
head -c $(( $(head -2 "$csv" | wc -c) + 40 )) "$csv" > "$work/cut.csv"
expect_ok cut "$robocal" bench discover --summarize "$work/cut.csv"
expect_grep "skipped 1 incomplete or malformed line" "$work/cut.out" "the half line is skipped"
expect_grep "runs: 1 finished" "$work/cut.out" "the finished run is kept"

# Run 1 again on its own: the same line (but the timings).
expect_ok again "$robocal" bench discover --runs 1 --first-run 1 --jobs 1 --seed 41 \
  --cases null,absorbed --poses 12 --out "$work/again"
strip() { cut -d, -f1-15 "$1" | tail -n +2 | sort; }
[ "$(strip "$work/again/discover.csv")" = "$(grep '^1,' "$csv" | cut -d, -f1-15)" ] ||
  fail "--first-run 1 did not repeat run 1"

printf 'a,b\n1,2\n' > "$work/other.csv"
expect_fail 2 other "$robocal" bench discover --summarize "$work/other.csv"
expect_grep "other.csv: line 1: expected the header of a bench discover CSV" "$work/other.err" \
  "a foreign CSV: the message names the file and the line"
expect_fail 2 missing "$robocal" bench discover --summarize "$work/none.csv"
expect_grep "none.csv: cannot open" "$work/missing.err" "a missing CSV"

finish "bench discover CSV holds"
