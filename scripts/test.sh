#!/usr/bin/env bash
# The test command of the README: installs missing dependencies, builds, and
# runs the whole test suite with ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROBOCAL_BUILD_DIR:-$root/build}
ROBOCAL_BUILD_DIR=$build bash "$root/scripts/build.sh" >/dev/null
cd "$build"
ctest --output-on-failure -j "$(nproc)" --timeout 900
