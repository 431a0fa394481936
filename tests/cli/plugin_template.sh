#!/usr/bin/env bash
# The out-of-tree plugin template builds against the INSTALLED package and is
# listed by `robocal plugins` when its build folder is on ROBOCAL_PLUGIN_PATH;
# the installed robocal finds its own plugins next to its executable.
set -euo pipefail
robocal="$1"
build_dir="$(cd "$(dirname "$robocal")/.." && pwd)"
source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

prefix="$work/prefix"
cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log"
[[ -f "$prefix/lib/cmake/robocal/robocalConfig.cmake" ]] ||
  { echo "FAIL: no robocalConfig.cmake installed" >&2; exit 1; }

launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
generator=()
if command -v ninja > /dev/null; then generator=(-G Ninja); fi
if ! cmake -S "$source_dir/examples/plugin-template" -B "$work/template-build" \
       "${generator[@]}" "${launcher[@]}" -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" 2>&1; then
  cat "$work/configure.log" >&2
  echo "FAIL: the template does not configure against the installed package" >&2
  exit 1
fi
if ! cmake --build "$work/template-build" > "$work/build.log" 2>&1; then
  cat "$work/build.log" >&2
  echo "FAIL: the template does not build" >&2
  exit 1
fi
plugin="$work/template-build/librobocal_grid3x3.so"
[[ -f "$plugin" ]] || { echo "FAIL: $plugin not built" >&2; exit 1; }

# The installed robocal, with the template's build folder on the path.
listing="$(ROBOCAL_PLUGIN_PATH="$work/template-build" "$prefix/bin/robocal" plugins)"
echo "$listing"
grep -Eq "^target +grid3x3 +1\.0\.0 +$plugin$" <<<"$listing" ||
  { echo "FAIL: grid3x3 not listed" >&2; exit 1; }
for name in camera structured_light halcon_circles apriltag_board cad_frustum opencv_boards; do
  grep -Eq " $name +[0-9.]+ +$prefix/lib/robocal/plugins/librobocal_$name\.so$" <<<"$listing" ||
    { echo "FAIL: installed robocal does not list its own $name plugin" >&2; exit 1; }
done
if grep -q "^refused:" <<<"$listing"; then echo "FAIL: files refused" >&2; exit 1; fi

# Without the folder on the path the template plugin is not found.
if ROBOCAL_PLUGIN_PATH= "$prefix/bin/robocal" plugins | grep -q grid3x3; then
  echo "FAIL: grid3x3 listed without ROBOCAL_PLUGIN_PATH" >&2
  exit 1
fi
echo "OK"
