#!/usr/bin/env bash
# `cmake --install` into a temporary prefix gives a robocal that runs from
# there (docs/install.md): the six built-in plugins next to its executable,
# the share files of its own prefix first, simulate + calibrate end to end,
# and the same after the prefix is moved elsewhere (relocatable install).
# Usage: bash install_run.sh PATH/TO/robocal (of the build tree to install)
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
build_dir="$(cd "$(dirname "$robocal")/.." && pwd)"

prefix="$work/prefix"
expect_ok install cmake --install "$build_dir" --prefix "$prefix"
for file in bin/robocal lib/cmake/robocal/robocalConfig.cmake lib/cmake/robocal/robocalTargets.cmake \
            lib/cmake/robocal/RobocalPlugin.cmake include/robocal/interop.h \
            include/robocal/industrial_calibration_import.h share/robocal/robots/ur5e.json \
            share/robocal/scenarios/paper_camera.json share/robocal/targets/halcon_640x500.json; do
  [[ -f "$prefix/$file" ]] || fail "not installed: $file"
done

check_installed() {
  local root="$1" label="$2"
  local exe="$root/bin/robocal"
  expect_ok "${label}_plugins" env ROBOCAL_PLUGIN_PATH= "$exe" plugins
  for name in camera structured_light halcon_circles apriltag_board cad_frustum opencv_boards; do
    expect_grep " $name +[0-9.]+ +$root/lib/robocal/plugins/librobocal_$name\.so$" \
      "$work/${label}_plugins.out" "$label: plugin $name not listed from $root"
  done
  if grep -q "$build_dir/plugins" "$work/${label}_plugins.out"; then
    fail "$label: lists plugins of the build tree"
  fi
  # The share folder of the prefix is searched before the source tree.
  sed 's/"robot": "ur5e"/"robot": "no_such_arm"/' "$root/share/robocal/scenarios/paper_camera.json" \
    > "$work/${label}_cell.json"
  expect_fail 2 "${label}_share" env ROBOCAL_SHARE_DIR= "$exe" simulate \
    --scenario "$work/${label}_cell.json" --out "$work/${label}_none"
  expect_grep "not found in the share folders \($root/share/robocal," "$work/${label}_share.err" \
    "$label: the prefix's share folder is not searched first"
  expect_ok "${label}_simulate" env ROBOCAL_PLUGIN_PATH= ROBOCAL_SHARE_DIR= "$exe" simulate \
    --out "$work/${label}_sim" --seed 5 --poses 8
  expect_ok "${label}_calibrate" env ROBOCAL_PLUGIN_PATH= ROBOCAL_SHARE_DIR= "$exe" calibrate \
    "$work/${label}_sim/dataset.json" -o "$work/${label}_result.json" --quiet
  grep -q '"converged": true' "$work/${label}_result.json" 2> /dev/null ||
    fail "$label: the calibration did not converge"
}

check_installed "$prefix" installed
mv "$prefix" "$work/moved"
check_installed "$work/moved" moved

finish install_run
