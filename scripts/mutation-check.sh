#!/usr/bin/env bash
# Mutation check of the test suite (issue 7 item 7), a developer tool, not
# part of ctest. For each mutation of the table below: apply it to a copy of
# the tree, build robocal_tests, run the GoogleTest binary (and, with --ctest,
# the command-line tests), count the failing tests, restore the file. Prints
#   mutation | tests failing | caught by >= 2
# and exits non-zero when a mutation is caught by fewer than two tests, when
# the unmutated copy fails any test, or when a pattern no longer matches
# exactly once (so that a moved line cannot make the check pass silently).
#
# Usage: scripts/mutation-check.sh [--only M1,M3] [--ctest] [--list]
# Environment:
#   MUTATION_DIR      where the copy and its build live (default /tmp/robocal-mutation-$USER);
#                     kept between runs, so later runs rebuild only what a mutation touches
#   MUTATION_JOBS     parallel gtest shards and build jobs (default: nproc)
#   MUTATION_FILTER   --gtest_filter for the runs (default: all tests)
#
# The copy's build reuses ccache (CCACHE_BASEDIR is the copy, the build folder
# sits at the same relative place as in the source tree). The copy's
# ../shared is a link to the source tree's ../shared, as the tests expect.
set -euo pipefail

# --- The mutations ----------------------------------------------------------
# id | file (relative to the tree) | fixed|regex | pattern | replacement | what
# fixed: the pattern is a literal string; regex: a Python regular expression
# over the whole file (may span lines; \1 etc. in the replacement). Either way
# the pattern must occur exactly once in the file.
MUTATIONS=(
  'M1|libcal/estimation/src/adjustment_statistics.cc|fixed|statistics.sigma0 = VarianceFactorSigma0(weighted_square_sum, redundancy);|statistics.sigma0 = VarianceFactorSigma0(weighted_square_sum, redundancy + static_cast<int>(N.rows()));|sigma0 with r = n_l instead of n_l - n_x'
  'M2|libcal/scene/src/dataset_sections.cc|regex|\n[ \t]*if \(!plugin\.Exists\(\)\) return plugin\.Expected\("the plugin that reads target\.definition"\);|\n    // mutation M2: check removed|loader: target.definition without target.plugin accepted'
  'M3|libcal/estimation/src/adjustment_statistics.cc|fixed|statistics.covariance = statistics.sigma0 * statistics.sigma0 * analysis.inverse;|statistics.covariance = statistics.sigma0 * analysis.inverse;|C_xx scaled by sigma0 instead of sigma0^2'
  'M4|libcal/estimation/src/adjustment_statistics.cc|fixed|estimate.T = square / variance;|estimate.T = square / std::sqrt(variance);|Gruen T = x^2 / sigma instead of x^2 / sigma^2'
  'M5|libcal/estimation/src/adjustment_statistics.cc|fixed|FDistributionQuantile(1.0 - alpha, 1.0, d2)|FDistributionQuantile(alpha, 1.0, d2)|significance threshold F(alpha) instead of F(1 - alpha)'
  'M6|libcal/kinematics/include/robocal/kinematics.h|regex|RotationX\(alpha\) \*(\s*)RotationY\(beta\);|RotationY(beta) *\1RotationX(alpha);|DHHM joint transform Ry(beta) Rx(alpha) instead of Rx(alpha) Ry(beta)'
  # Issue 27: the newer statistical code.
  'M7|libcal/estimation/src/adjustment_problem.cc|fixed|test.q = std::max(0.0, v_i.dot(ldlt.solve(v_i)));|test.q = v_i.squaredNorm();|Baarda / Pope statistic without the redundancy number (v_i^T v_i instead of v_i^T Q_vv,i^-1 v_i)'
  'M8|libcal/adjustment/src/rejection_order.cc|fixed|return tests[a].T > tests[b].T;|return tests[a].T < tests[b].T;|iterative rejection removes the smallest failing test value first'
  'M9|libcal/discovery/src/score_test.cc|fixed|FDistributionUpperTail(test.T / test.q, test.q, dof)|FDistributionUpperTail(test.T / test.q, test.q + 1, dof)|score test p-value with q + 1 numerator degrees of freedom'
  'M10|libcal/discovery/src/discovery.cc|fixed|if (c.test.identifiable()) c.p_holm = holm[k++];|if (c.test.identifiable()) c.p_holm = c.test.p_value + 0.0 * holm[k++];|Holm correction removed (p_holm = p)'
  'M11|libcal/evaluation/src/scan_evaluation.cc|fixed|const double count = static_cast<double>(evaluation.poses.size());|const double count = static_cast<double>(flange_poses.size());|scan evaluation means divided by the attempted poses instead of the scored ones'
  'M12|libcal/adjustment/src/gauss_helmert.cc|fixed|r.correction_m = points.cofactor[j][k] * points.B[j][k].transpose() * lagrange;|r.correction_m = -(points.cofactor[j][k] * points.B[j][k].transpose() * lagrange);|Gauss-Helmert corrections of the observations with the wrong sign'
  'M13|libcal/adjustment/src/finish_result.cc|fixed|result->redundancy = problem.Redundancy();|result->redundancy = problem.NumObservationRows() + problem.NumUnknowns();|redundancy r = conditions + unknowns (the one end of both adjustments)'
)

only=""
with_ctest=0
list_only=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --only) only="$2"; shift 2 ;;
    --ctest) with_ctest=1; shift ;;
    --list) list_only=1; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "mutation-check: unknown argument $1" >&2; exit 2 ;;
  esac
done

root="$(cd "$(dirname "$0")/.." && pwd)"
base="${MUTATION_DIR:-/tmp/robocal-mutation-${USER:-$(id -u)}}"
tree="$base/tree"
build="$tree/build"
jobs="${MUTATION_JOBS:-$(nproc)}"
filter="${MUTATION_FILTER:-*}"

if [[ "$list_only" -eq 1 ]]; then
  for row in "${MUTATIONS[@]}"; do
    IFS='|' read -r id file kind pattern replacement what <<< "$row"
    echo "$id  $file  ($kind)  $what"
  done
  exit 0
fi

# Applies one mutation to $tree/$file; exits 3 unless the pattern occurs exactly once.
apply_mutation() {
  local file="$1" kind="$2" pattern="$3" replacement="$4"
  python3 - "$tree/$file" "$kind" "$pattern" "$replacement" <<'PY'
import re, sys
path, kind, pattern, replacement = sys.argv[1:5]
text = open(path).read()
if kind == "fixed":
    count = text.count(pattern)
    mutated = text.replace(pattern, replacement)
elif kind == "regex":
    count = len(re.findall(pattern, text))
    mutated = re.sub(pattern, replacement, text)
else:
    sys.exit(f"unknown pattern kind {kind!r}")
if count != 1:
    print(f"mutation-check: pattern found {count} times (expected exactly once) in {path}:\n  {pattern}",
          file=sys.stderr)
    sys.exit(3)
if mutated == text:
    sys.exit(f"mutation-check: replacement leaves {path} unchanged")
open(path, "w").write(mutated)
PY
}

# Runs the gtest binary in $jobs shards; prints the names of the failing tests.
run_gtest() {
  local label="$1"
  local logs="$base/logs/$label"
  rm -rf "$logs"
  mkdir -p "$logs"
  local pids=() shard
  for ((shard = 0; shard < jobs; shard++)); do
    (cd "$build/tests" &&
       ROBOCAL_PLUGIN_PATH= GTEST_TOTAL_SHARDS="$jobs" GTEST_SHARD_INDEX="$shard" \
       timeout "${MUTATION_TIMEOUT:-1200}" ./robocal_tests --gtest_filter="$filter" --gtest_brief=1 > "$logs/shard$shard.txt" 2>&1) &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid" || true; done
  # "[  FAILED  ] Suite.Test" (once per test; the summary repeats them, hence sort -u).
  cat "$logs"/shard*.txt |
    sed -n 's/^\[  FAILED  \] \([A-Za-z_][A-Za-z0-9_/]*\.[A-Za-z0-9_/]*\).*/\1/p' | sort -u
  # A crash or a timeout ends a shard without gtest's final summary: report it.
  for ((shard = 0; shard < jobs; shard++)); do
    if ! grep -qE '^\[==========\] .* ran\.' "$logs/shard$shard.txt"; then
      echo "CRASH:shard$shard"
    fi
  done
}

run_ctest_cli() {
  local label="$1"
  (cd "$build" && ctest -R '^cli\.' -j "$jobs" > "$base/logs/$label/ctest.txt" 2>&1) || true
  sed -n 's/^ *[0-9]* - \(cli\.[A-Za-z0-9_]*\) .*/\1/p' "$base/logs/$label/ctest.txt" | sort -u
}

build_tests() {
  local label="$1"
  mkdir -p "$base/logs/$label"
  CCACHE_BASEDIR="$tree" cmake --build "$build" --target robocal_tests -j "$jobs" \
    > "$base/logs/$label/build.txt" 2>&1
}

# --- The copy of the tree ---------------------------------------------------
mkdir -p "$tree" "$base/logs"
if [[ -d "$root/../shared" && ! -e "$base/shared" ]]; then
  ln -s "$(cd "$root/../shared" && pwd)" "$base/shared"
fi
echo "mutation-check: copying $root to $tree (without build/ and .git)"
if command -v rsync > /dev/null; then
  rsync -a --delete --exclude '/build' --exclude '/.git' "$root/" "$tree/"
else
  (cd "$root" && tar --exclude=./build --exclude=./.git -cf - .) | (cd "$tree" && tar -xf -)
fi
# The copy keeps the source's modification times; files a mutation touched in
# an earlier run must be rebuilt from their restored text.
for row in "${MUTATIONS[@]}"; do
  IFS='|' read -r id file kind pattern replacement what <<< "$row"
  [[ -f "$tree/$file" ]] && touch "$tree/$file"
done
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  generator=()
  command -v ninja > /dev/null && generator=(-G Ninja)
  CCACHE_BASEDIR="$tree" cmake -S "$tree" -B "$build" "${generator[@]}" \
    -DCMAKE_BUILD_TYPE=Release > "$base/logs/configure.txt" 2>&1
fi
# The plugins (dependencies of robocal_tests) and, for --ctest, the CLI.
if [[ "$with_ctest" -eq 1 ]]; then
  CCACHE_BASEDIR="$tree" cmake --build "$build" -j "$jobs" > "$base/logs/build_all.txt" 2>&1
fi

# Check every pattern before spending time on builds.
for row in "${MUTATIONS[@]}"; do
  IFS='|' read -r id file kind pattern replacement what <<< "$row"
  [[ -z "$only" || ",$only," == *",$id,"* ]] || continue
  cp "$tree/$file" "$base/original"
  if ! apply_mutation "$file" "$kind" "$pattern" "$replacement"; then
    cp "$base/original" "$tree/$file"
    echo "mutation-check: FAIL: $id no longer applies to $file; update the table" >&2
    exit 3
  fi
  cp "$base/original" "$tree/$file"
done

# --- Baseline: the unmutated copy must pass. --------------------------------
echo "mutation-check: building the unmutated copy"
build_tests baseline || { echo "mutation-check: the unmutated copy does not build: $base/logs/baseline/build.txt" >&2; exit 1; }
baseline_failures="$(run_gtest baseline)"
if [[ "$with_ctest" -eq 1 ]]; then baseline_failures+="$(run_ctest_cli baseline)"; fi
if [[ -n "$baseline_failures" ]]; then
  echo "mutation-check: the unmutated copy fails:" >&2
  echo "$baseline_failures" >&2
  exit 1
fi
echo "mutation-check: baseline passes"

# --- The mutations ----------------------------------------------------------
results=()
status=0
for row in "${MUTATIONS[@]}"; do
  IFS='|' read -r id file kind pattern replacement what <<< "$row"
  [[ -z "$only" || ",$only," == *",$id,"* ]] || continue
  cp -p "$tree/$file" "$base/original"
  apply_mutation "$file" "$kind" "$pattern" "$replacement"
  echo "mutation-check: $id ($what): building"
  if ! build_tests "$id"; then
    cp -p "$base/original" "$tree/$file"
    echo "mutation-check: FAIL: $id does not compile: $base/logs/$id/build.txt" >&2
    exit 3
  fi
  failing="$(run_gtest "$id")"
  if [[ "$with_ctest" -eq 1 ]]; then
    CCACHE_BASEDIR="$tree" cmake --build "$build" -j "$jobs" >> "$base/logs/$id/build.txt" 2>&1
    failing="$(printf '%s\n%s' "$failing" "$(run_ctest_cli "$id")" | sed '/^$/d')"
  fi
  cp -p "$base/original" "$tree/$file"
  touch "$tree/$file"  # newer than the mutant's objects: the next build restores them
  count=0
  [[ -n "$failing" ]] && count="$(printf '%s\n' "$failing" | sed '/^$/d' | wc -l)"
  caught=yes
  if [[ "$count" -lt 2 ]]; then caught=NO; status=1; fi
  printf '%s\n' "$failing" | sed '/^$/d' > "$base/logs/$id/failing.txt"
  echo "mutation-check: $id: $count failing: $(printf '%s\n' "$failing" | sed '/^$/d' | head -8 | tr '\n' ' ')"
  results+=("$id|$what|$count|$caught")
done

echo
printf '%-4s %-72s | %13s | %s\n' "" "mutation" "tests failing" "caught by >= 2"
printf '%s\n' "-----+--------------------------------------------------------------------------+---------------+---------------"
for result in "${results[@]}"; do
  IFS='|' read -r id what count caught <<< "$result"
  printf '%-4s %-72s | %13s | %s\n' "$id" "$what" "$count" "$caught"
done
echo "(failing tests per mutation: $base/logs/<id>/failing.txt)"
exit "$status"
