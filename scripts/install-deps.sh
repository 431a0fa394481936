#!/usr/bin/env bash
# Installs robocal's build and test dependencies from Debian's packages.
# Idempotent: installs only the packages that are missing; does nothing when
# everything is present. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  ninja-build ccache  # faster builds; ccache reuses objects across clones and trees (CI builds two)
  libeigen3-dev libceres-dev libsuitesparse-dev libopencv-dev libpcl-dev
  libvtk9-dev libapriltag-dev nlohmann-json3-dev libcli11-dev libgtest-dev libyaml-cpp-dev
  libtinyxml2-dev  # robots from URDF (kinematics)
  liburdfdom-dev  # tests: an independent URDF reader for the URDF-vs-DHHM check
  dpkg-dev  # dpkg-shlibdeps: the Depends of the .deb (cpack, cmake/RobocalPackage.cmake)
  xvfb xauth
  chromium python3
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing missing packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo_cmd=(sudo); else
    echo "install-deps: need root to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
