#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (docs/testing.md "Sanitizers"); .ci/run runs it after the normal suite when
# ROBOCAL_CI_SANITIZERS=1 (not yet by default: docs/testing.md "Cost"). Builds a second
# tree ${ROBOCAL_SANITIZE_BUILD_DIR:-build-asan} with
# -DROBOCAL_SANITIZE=address,undefined (-O2 -g1) and runs the whole ctest
# suite there, except the tests labelled no_sanitizer (tests/CMakeLists.txt
# gives the reason for each). Tests that run the robocal binary run this
# tree's, sanitized, binary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROBOCAL_SANITIZE_BUILD_DIR:-$root/build-asan}
bash "$root/scripts/install-deps.sh"
# shellcheck source=scripts/sanitizer-env.sh
source "$root/scripts/sanitizer-env.sh"  # the build runs the tests (gtest discovery)
export CCACHE_BASEDIR="$root"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DROBOCAL_SANITIZE=address,undefined >/dev/null
fi
cmake --build "$build" -j "$(nproc)" >/dev/null
cd "$build"
# cli.report_parallel renders two reports at once 20 times to catch races
# between them (issue 10); 3 rounds exercise the same code under the
# sanitizers, the normal suite keeps the 20.
export ROBOCAL_REPORT_ROUNDS=3
ctest --output-on-failure -j "$(nproc)" --timeout 900 -LE no_sanitizer
