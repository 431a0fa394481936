#!/usr/bin/env bash
# Installs the robocal .deb on a clean Debian 12 and runs it there
# (docs/install.md "Check on a clean system"): debootstrap makes a minimal
# bookworm root from the package mirror, apt installs the package with what it
# depends on, then `robocal plugins` must list the five built-in plugins from
# the installed copy, and simulate + calibrate + report must run.
# Needs root, debootstrap and network access to the Debian mirror; takes a few
# minutes (not part of CI).
# Usage: sudo bash scripts/check-deb-clean-install.sh PATH/TO/robocal_*.deb [ROOT_DIR]
set -euo pipefail
deb=${1:?usage: check-deb-clean-install.sh PATH/TO/robocal_VERSION_ARCH.deb [ROOT_DIR]}
root=${2:-$(mktemp -d /tmp/robocal-clean-bookworm.XXXXXX)}
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
[[ -f "$deb" ]] || { echo "check-deb-clean-install: $deb: no such file" >&2; exit 2; }
command -v debootstrap > /dev/null ||
  { echo "check-deb-clean-install: debootstrap missing (apt-get install debootstrap)" >&2; exit 2; }

if [[ ! -x "$root/usr/bin/apt-get" ]]; then
  echo "debootstrap: minimal bookworm in $root"
  debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.debootstrap.log" 2>&1 ||
    { echo "check-deb-clean-install: debootstrap failed, see $root.debootstrap.log" >&2; exit 1; }
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
mountpoint -q "$root/proc" || mount -t proc proc "$root/proc"
trap 'umount "$root/proc" 2> /dev/null || true' EXIT
cp "$deb" "$root/tmp/robocal.deb"

chroot "$root" bash -euo pipefail -c '
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q > /tmp/apt-update.log
  apt-get install -y -q /tmp/robocal.deb > /tmp/apt-install.log
  grep -E "newly installed" /tmp/apt-install.log
  robocal --version | head -n 1
  robocal plugins | tee /tmp/plugins.txt
  for name in camera structured_light halcon_circles apriltag_board cad_frustum; do
    grep -Eq " $name +[0-9.]+ +/usr/lib/robocal/plugins/librobocal_$name\.so$" /tmp/plugins.txt ||
      { echo "FAIL: plugin $name not listed from /usr/lib/robocal/plugins" >&2; exit 1; }
  done
  cd /tmp && rm -rf sim result.json report
  robocal simulate --out sim --poses 8 --seed 1 > /dev/null
  robocal calibrate sim/dataset.json -o result.json --quiet
  robocal report result.json -o report > /dev/null
  test -s report/index.html
  echo "clean bookworm: installed, 5 plugins listed, simulate + calibrate + report ran"
'
