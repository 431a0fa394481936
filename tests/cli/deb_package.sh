#!/usr/bin/env bash
# CPack builds the Debian package from the build tree (docs/install.md): name
# robocal, the project version, Depends on Debian runtime libraries; its
# contents unpacked with `dpkg -x` into a temporary root run from there and
# list the six built-in plugins of the package.
# Usage: bash deb_package.sh PATH/TO/robocal (of the build tree to package)
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
build_dir="$(cd "$(dirname "$robocal")/.." && pwd)"
version="$("$robocal" --version | awk '{print $2}')"

expect_ok cpack cpack -G DEB --config "$build_dir/CPackConfig.cmake" -B "$work/package"
deb="$(ls "$work"/package/robocal_*.deb 2> /dev/null | head -n 1)"
[[ -n "$deb" ]] || { fail "no robocal_*.deb made: $(tail -n 5 "$work/cpack.out")"; finish deb_package; }
[[ "$(basename "$deb")" == "robocal_${version}_$(dpkg --print-architecture).deb" ]] ||
  fail "package file name $(basename "$deb"), expected robocal_${version}_<arch>.deb"

expect_ok info dpkg-deb --field "$deb" Package Version Architecture Depends Recommends Suggests
expect_grep "^Package: robocal$" "$work/info.out" "wrong package name"
expect_grep "^Version: ${version//./\\.}$" "$work/info.out" "wrong version"
for library in libopencv-core libyaml-cpp libtinyxml2 libcholmod3 libgoogle-glog libc6 libstdc\\+\\+6; do
  expect_grep "^Depends: .*$library" "$work/info.out" "Depends lacks $library"
done
expect_grep "^Suggests: .*libceres-dev" "$work/info.out" "Suggests lacks libceres-dev"
expect_grep "^Recommends: .*xvfb" "$work/info.out" "Recommends lacks xvfb (robocal report needs an X server)"

expect_ok contents dpkg-deb --contents "$deb"
for file in ./usr/bin/robocal ./usr/lib/robocal/plugins/librobocal_camera.so \
            ./usr/lib/cmake/robocal/robocalConfig.cmake ./usr/share/robocal/robots/ur5e.json \
            ./usr/share/robocal/robots/franka_panda.urdf \
            ./usr/include/robocal/dataset.h; do
  grep -q " $file$" "$work/contents.out" || fail "package lacks $file"
done

root="$work/root"
expect_ok unpack dpkg -x "$deb" "$root"
expect_ok plugins env ROBOCAL_PLUGIN_PATH= "$root/usr/bin/robocal" plugins
for name in camera structured_light halcon_circles apriltag_board cad_frustum opencv_boards; do
  expect_grep " $name +[0-9.]+ +$root/usr/lib/robocal/plugins/librobocal_$name\.so$" \
    "$work/plugins.out" "plugin $name not listed from the unpacked package"
done
expect_ok validate env ROBOCAL_SHARE_DIR= "$root/usr/bin/robocal" simulate --out "$work/sim" \
  --poses 4 --seed 2

finish deb_package
