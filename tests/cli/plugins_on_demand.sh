#!/usr/bin/env bash
# Plugins are loaded on demand (docs/plugins.md): with a plugin that crashes
# in its entry point on ROBOCAL_PLUGIN_PATH, `simulate` and `calibrate` (which
# do not use it) still work, and `robocal plugins` lists it as refused (each
# file is probed in a child process) with the built-in plugins beside it.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
build_dir="$(cd "$(dirname "$robocal")/.." && pwd)"
crashing="$build_dir/tests/crashing_plugin"
[[ -f "$crashing/librobocal_crashing.so" ]] || { echo "FAIL: $crashing/librobocal_crashing.so not built"; exit 1; }
export ROBOCAL_PLUGIN_PATH="$crashing"

expect_ok simulate "$robocal" simulate --out "$work/sim" --seed 5 --poses 8
expect_ok validate "$robocal" validate "$work/sim/dataset.json"
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json"
[[ -s "$work/result.json" ]] || fail "calibrate wrote no result"

expect_ok plugins "$robocal" plugins
expect_grep "librobocal_crashing.so" "$work/plugins.out" "the crashing plugin is listed"
expect_grep "crashed while loading \(SIGSEGV" "$work/plugins.out" "the crash is the reason"
expect_grep "^sensor +camera " "$work/plugins.out" "camera listed beside it"
expect_grep "^target +halcon_circles " "$work/plugins.out" "halcon_circles listed beside it"

expect_ok plugins_json "$robocal" plugins --json
expect_grep '"reason": "crashed while loading' "$work/plugins_json.out" "--json lists the crash"

# Asking for the crashing plugin by name is what may crash: the probe itself
# dies by the signal, and only that process.
rc=0
"$robocal" plugins --probe "$crashing/librobocal_crashing.so" > /dev/null 2>&1 || rc=$?
[[ "$rc" -gt 128 ]] || fail "plugins --probe of the crashing plugin: exit $rc, expected death by a signal"
finish
