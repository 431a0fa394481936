#!/usr/bin/env bash
# Fuzzes one reader: scripts/fuzz.sh TARGET SECONDS [libFuzzer options...]
# (docs/testing.md "Fuzzing"). TARGET is one of fuzz/corpus/*/ (dataset,
# robot, point_cloud, halcon_circles, aprilgrid, cad_mesh, mesh_file,
# industrial_calibration), or
# "list". Builds robocal_fuzz_TARGET with clang-14, libFuzzer, ASan and UBSan
# into ${ROBOCAL_FUZZ_BUILD_DIR:-build-fuzz} (only what the target needs),
# then runs it for SECONDS on a working copy of the seed corpus fuzz/corpus/
# TARGET (new inputs stay in the build folder; the repository's corpus holds
# the seeds and every crash found, as regressions). A crash leaves its input
# as BUILD/fuzz-artifacts/TARGET/crash-* and exits non-zero.
# Needs: apt-get install -y --no-install-recommends clang-14 libclang-rt-14-dev
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROBOCAL_FUZZ_BUILD_DIR:-$root/build-fuzz}
usage="usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer options...]  (TARGET: list to list them)"
targets=$(cd "$root/fuzz/corpus" && ls -d */ | tr -d / | tr '\n' ' ')
target=${1:?$usage}
if [ "$target" = list ]; then echo "$targets"; exit 0; fi
seconds=${2:?$usage}
shift 2
case " $targets " in *" $target "*) ;; *)
  echo "fuzz.sh: unknown target '$target'; the targets: $targets" >&2; exit 2;;
esac
case "$seconds" in ''|*[!0-9]*)
  echo "fuzz.sh: SECONDS: expected a whole number of seconds, got '$seconds'" >&2; exit 2;;
esac
for tool in clang-14 clang++-14; do
  command -v "$tool" >/dev/null || {
    echo "fuzz.sh: $tool not found; apt-get install -y --no-install-recommends clang-14 libclang-rt-14-dev" >&2
    exit 2; }
done

export CCACHE_BASEDIR="$root"
if [ ! -f "$build/CMakeCache.txt" ]; then
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" "${generator[@]}" \
    -DCMAKE_BUILD_TYPE=Release -DROBOCAL_SANITIZE=address,undefined -DROBOCAL_FUZZ=ON >/dev/null
fi
cmake --build "$build" -j "${ROBOCAL_FUZZ_JOBS:-2}" --target "robocal_fuzz_$target" >/dev/null

work_corpus="$build/fuzz-corpus/$target"
artifacts="$build/fuzz-artifacts/$target"
mkdir -p "$work_corpus" "$artifacts"
# The sanitizer settings of the sanitizer test run (scripts/test-sanitized.sh).
# shellcheck source=scripts/sanitizer-env.sh
source "$root/scripts/sanitizer-env.sh"
cd "$artifacts"
exec "$build/fuzz/robocal_fuzz_$target" -max_total_time="$seconds" -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$@" "$work_corpus" "$root/fuzz/corpus/$target"
