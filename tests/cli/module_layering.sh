#!/usr/bin/env bash
# The libcal module layering (docs/architecture.md) is enforced twice:
#   1. at configure time: robocal_add_module() (cmake/RobocalModules.cmake)
#      refuses a module that depends on a module at or above its own level;
#      checked here on throwaway projects;
#   2. at compile time: a module's include path holds only its own headers and
#      those of the modules it depends on, so a lower module that includes a
#      higher module's header does not compile; checked here on the real
#      modules with their include paths from the build (tests/CMakeLists.txt).
# Usage: module_layering.sh <source dir> <C++ compiler> <folder of <module>.flags files>
set -euo pipefail
source_dir="$1"
cxx="$2"
flags_dir="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# --- 1. configure-time check --------------------------------------------------
# configure_probe <case> <expected: ok|error> <expected message or ""> <module calls...>
configure_probe() {
  local name="$1" expect="$2" message="$3"
  shift 3
  local dir="$work/$name"
  mkdir -p "$dir"
  {
    echo "cmake_minimum_required(VERSION 3.18)"
    echo "project(layering_$name LANGUAGES NONE)"
    echo "include($source_dir/cmake/RobocalModules.cmake)"
    printf '%s\n' "$@"
  } > "$dir/CMakeLists.txt"
  local status=0
  cmake -S "$dir" -B "$dir/build" > "$dir/log" 2>&1 || status=$?
  # CMake wraps long messages; compare with the line breaks removed.
  local log
  log="$(tr -s ' \n' ' ' < "$dir/log")"
  if [[ "$expect" == ok ]]; then
    if ((status != 0)); then cat "$dir/log" >&2; fail "$name: configure failed"; return; fi
  else
    if ((status == 0)); then fail "$name: configure succeeded despite the violation"; return; fi
    if ! grep -qF -- "$message" <<<"$log"; then
      cat "$dir/log" >&2
      fail "$name: configure failed without the message '$message'"
      return
    fi
  fi
  echo "ok: configure $name ($expect)"
}

bottom=(
  "robocal_add_module(NAME util)"
  "robocal_add_module(NAME geometry DEPENDS util)"
  "robocal_add_module(NAME kinematics DEPENDS util geometry)"
  "robocal_add_module(NAME sensor)"
)
configure_probe valid ok "" "${bottom[@]}" \
  "robocal_add_module(NAME plugin DEPENDS util sensor)" \
  "robocal_add_module(NAME scene DEPENDS kinematics sensor plugin)"
configure_probe depends_on_higher error \
  "layering violation: module 'geometry' (level 1) may not depend on 'kinematics' (level 2)" \
  "robocal_add_module(NAME util)" \
  "robocal_add_module(NAME kinematics DEPENDS util)" \
  "robocal_add_module(NAME geometry DEPENDS util kinematics)"
configure_probe depends_on_same_level error \
  "layering violation: module 'kinematics' (level 2) may not depend on 'sensor' (level 2)" \
  "robocal_add_module(NAME util)" \
  "robocal_add_module(NAME geometry DEPENDS util)" \
  "robocal_add_module(NAME sensor)" \
  "robocal_add_module(NAME kinematics DEPENDS geometry sensor)"
configure_probe scene_uses_pipeline error \
  "layering violation: module 'scene' (level 4) may not depend on 'pipeline' (level 12)" \
  "${bottom[@]}" \
  "robocal_add_module(NAME scene DEPENDS kinematics pipeline)"
configure_probe unknown_module error \
  "robocal_add_module(vision): not a libcal module" \
  "robocal_add_module(NAME vision)"

# --- 2. compile-time check on the real modules ---------------------------------
# compile_probe <module> <header> <expected: ok|error>
compile_probe() {
  local module="$1" header="$2" expect="$3"
  local flags_file="$flags_dir/$module.flags"
  [[ -f "$flags_file" ]] || { fail "no $flags_file"; return; }
  local -a flags=()
  local flag
  # /usr/include is the compiler's own system folder; as -I it breaks #include_next.
  while IFS= read -r flag; do
    [[ -n "$flag" && "$flag" != -I/usr/include ]] && flags+=("$flag")
  done < "$flags_file"
  local source="$work/probe_${module}.cc"
  printf '#include "%s"\nint main() { return 0; }\n' "$header" > "$source"
  local status=0
  "$cxx" -std=c++17 -fsyntax-only "${flags[@]}" "$source" > "$work/compile.log" 2>&1 || status=$?
  if [[ "$expect" == ok ]]; then
    if ((status != 0)); then
      cat "$work/compile.log" >&2
      fail "module $module cannot include its own or a lower header $header"
      return
    fi
  else
    if ((status == 0)); then fail "module $module compiles with the higher header $header"; return; fi
    if ! grep -qF "$header: No such file or directory" "$work/compile.log"; then
      cat "$work/compile.log" >&2
      fail "module $module including $header failed for another reason"
      return
    fi
  fi
  echo "ok: $module + $header ($expect)"
}

compile_probe util robocal/status.h ok
compile_probe util robocal/rigid3.h error
compile_probe kinematics robocal/robot_io.h ok
compile_probe kinematics robocal/sensor_model.h error
compile_probe pointcloud robocal/point_cloud_io.h ok
compile_probe pointcloud robocal/rigid3.h error
compile_probe plugin robocal/plugin_registry.h ok
compile_probe plugin robocal/dataset.h error
compile_probe scene robocal/dataset.h ok
compile_probe scene robocal/calibration.h error
compile_probe scene robocal/plugin_context.h error
compile_probe adjustment robocal/calibration.h ok
compile_probe adjustment robocal/simulator.h error
compile_probe simulation robocal/simulator.h ok
compile_probe simulation robocal/plugin_context.h error
compile_probe evaluation robocal/nominal_model.h ok
compile_probe evaluation robocal/plugin_context.h error
compile_probe matching robocal/scan_matching.h ok
compile_probe matching robocal/plugin_context.h error
compile_probe pipeline robocal/plugin_context.h ok

if ((failures > 0)); then echo "$failures failure(s)" >&2; exit 1; fi
echo "OK"
