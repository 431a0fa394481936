#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (docs/testing.md "Sanitizers"); .ci/run runs it after the normal suite
# (ROBOCAL_CI_SANITIZERS=0 leaves it out). Builds a second
# tree ${ROBOCAL_SANITIZE_BUILD_DIR:-build-asan} with
# -DROBOCAL_SANITIZE=address,undefined (-O2 -g1) and runs the whole ctest
# suite there, except the tests labelled no_sanitizer (tests/CMakeLists.txt
# gives the reason for each). Tests that run the robocal binary run this
# tree's, sanitized, binary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROBOCAL_SANITIZE_BUILD_DIR:-$root/build-asan}
bash "$root/scripts/install-deps.sh"
# Every sanitizer report of the run lands in a file of its own (see
# scripts/sanitizer-env.sh), including those of robocal processes that a cli
# test expected to fail anyway, and those of the build's test discovery:
# any report fails the run.
export ROBOCAL_SANITIZER_LOG_DIR="$build/sanitizer-reports"
rm -rf "$ROBOCAL_SANITIZER_LOG_DIR"
mkdir -p "$ROBOCAL_SANITIZER_LOG_DIR"
# shellcheck source=scripts/sanitizer-env.sh
source "$root/scripts/sanitizer-env.sh"  # the build runs the tests (gtest discovery)
export CCACHE_BASEDIR="$root"
# The tree has debug information (-g1), and ccache then hashes the build
# folder's absolute path too: no clone would ever hit another's objects. The
# folder is only recorded as the compilation directory of the debug
# information (the file names in it stay relative to it), so leave it out.
export CCACHE_NOHASHDIR=1
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DROBOCAL_SANITIZE=address,undefined >/dev/null
fi
cmake --build "$build" -j "$(nproc)" >/dev/null
cd "$build"
status=0
ctest --output-on-failure -j "$(nproc)" --timeout 900 -LE no_sanitizer || status=$?
reports=("$ROBOCAL_SANITIZER_LOG_DIR"/*)
if [ -e "${reports[0]}" ]; then
  echo "test-sanitized: ${#reports[@]} sanitizer report(s) in $ROBOCAL_SANITIZER_LOG_DIR:" >&2
  for report in "${reports[@]:0:10}"; do
    echo "--- $report" >&2
    head -n 40 "$report" >&2
  done
  [ "$status" -ne 0 ] || status=1
fi
exit "$status"
