#!/usr/bin/env bash
# `robocal bench paper-3d-real` (docs/evaluation.md "The real 3D cell,
# replicated"): one seed of the replica of the paper's real 3D experiment.
# Issue 8's acceptance bound: the calibrated E_RMS at least 85 % below the
# nominal model's, on evaluation scans with and without the sensor's noise;
# the nominal error of the replica in the range of the paper's real robot
# (1.90 mm); sigma0 the simulated 0.13 mm. Then the bad options.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok bench "$robocal" bench paper-3d-real --repeats 1 --evaluation-poses 5 --out "$work/bench"
csv="$work/bench/replica.csv"
[[ -f "$csv" ]] || fail "no replica.csv"
expect_grep "paper, real UR3e \(Table 4\)" "$work/bench.out" "the paper's figures beside ours"
rows=$(awk -F, 'NR > 1' "$csv" | wc -l)
[[ "$rows" == 2 ]] || fail "expected 2 rows (noise-free, with noise), got $rows"
awk -F, 'NR > 1 {
  if ($5 < 0.8 || $5 > 3.0) { print "nominal E_RMS " $5 " mm outside 0.8-3 mm (" $4 ")"; bad = 1 }
  if ($11 < 85.0) { print "E_RMS reduction " $11 " % below 85 % (" $4 ")"; bad = 1 }
  if ($3 < 0.12 || $3 > 0.14) { print "sigma0 " $3 " mm, simulated 0.13 mm"; bad = 1 }
} END { exit bad }' "$csv" || fail "replica outside the bounds (above)"

expect_fail 2 two_d "$robocal" bench paper-3d-real --repeats 1 --scenario paper-camera \
  --out "$work/two_d"
expect_grep "expected a 3D scenario" "$work/two_d.err" "a camera scenario is refused"
[[ ! -e "$work/two_d" ]] || fail "a refused run left its output folder"
expect_fail 2 missing "$robocal" bench paper-3d-real --scenario "$work/none.json" --out "$work/m"
expect_grep "none.json" "$work/missing.err" "a missing scenario is named"
finish bench_paper_3d_real
