#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds robocal (Release)
# into ${ROBOCAL_BUILD_DIR:-build}. Prints the build folder on its last line.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROBOCAL_BUILD_DIR:-$root/build}
bash "$root/scripts/install-deps.sh"
# Lets ccache (when installed) reuse objects across clones of the tree.
export CCACHE_BASEDIR="$root"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
# ROBOCAL_BUILD_TARGET: one target instead of all (scripts/demo.sh:
# robocal_with_plugins, the command line and its plugins without the tests).
target=()
[ -n "${ROBOCAL_BUILD_TARGET:-}" ] && target=(--target "$ROBOCAL_BUILD_TARGET")
cmake --build "$build" -j "$(nproc)" "${target[@]}"
echo "$build"
