#!/usr/bin/env bash
# `robocal detect`: a dataset with images becomes its pre-extracted form (the
# capture without the target is one line and is left out), overlays are
# written, plain images get points files, unreadable images exit with 2.
set -euo pipefail
robocal="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
share="$here/../../share"
real="$here/../data/ros-industrial-10x10/0.png"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/images"
cp "$real" "$work/images/ros_a.png"
cp "$real" "$work/images/ros_b.png"
cp "$here/../data/circles/blank_640x480.png" "$work/images/blank.png"

capture() {  # image file
  cat <<JSON
        {"flange_pose": {"tx": 0.5, "ty": 0.0, "tz": 0.5, "alpha_deg": 180, "beta_deg": 0, "gamma_deg": 0},
         "image": "$1"}
JSON
}
cat > "$work/dataset.json" <<JSON
{
  "format": "robocal-dataset",
  "version": 1,
  "sensor": {"plugin": "camera", "image_size_px": [640, 480], "distortion": "division",
             "start": {"c": 0.008, "kappa": 0.0, "sx": 5.2e-06, "sy": 5.2e-06, "cx": 320.0, "cy": 240.0}},
  "target": {"plugin": "halcon_circles", "definition": "$share/targets/ros_circle_grid_10x10.json"},
  "stations": [{"name": "plate", "captures": [
$(capture images/ros_a.png),
$(capture images/blank.png),
$(capture images/ros_b.png)
  ]}]
}
JSON

out="$("$robocal" detect "$work/dataset.json" --out "$work/out" --jobs 2 2>&1)"
echo "$out"
grep -q "blank.png: no target found (" <<<"$out" || { echo "FAIL: no 'no target found' line" >&2; exit 1; }
grep -q "target found in 2 of 3 images" <<<"$out" || { echo "FAIL: summary" >&2; exit 1; }
result="$work/out/dataset_points.json"
[[ -f "$result" ]] || { echo "FAIL: $result not written" >&2; exit 1; }
if grep -q '"image"' "$result"; then echo "FAIL: images left in the pre-extracted dataset" >&2; exit 1; fi
points="$(grep -o '"points"' "$result" | wc -l)"
[[ "$points" == 2 ]] || { echo "FAIL: $points captures with points, expected 2" >&2; exit 1; }
for f in ros_a ros_b blank; do
  [[ -s "$work/out/$f.overlay.png" ]] || { echo "FAIL: no overlay for $f" >&2; exit 1; }
done
"$robocal" validate "$result" >/dev/null || { echo "FAIL: the written dataset does not load" >&2; exit 1; }

# Plain images with --target: one points file per image.
"$robocal" detect "$work/images/ros_a.png" --target ros_circle_grid_10x10.json --out "$work/plain"
grep -q '"found": true' "$work/plain/ros_a.points.json" || { echo "FAIL: plain image points" >&2; exit 1; }
[[ "$(grep -c '^  \[' "$work/plain/ros_a.points.json")" == 100 ]] || { echo "FAIL: not 100 points" >&2; exit 1; }

# A missing and a corrupt image: one line each run, exit code 2.
set +e
msg="$("$robocal" detect "$work/images/missing.png" --target ros_circle_grid_10x10.json --out "$work/x" 2>&1)"
code=$?
set -e
[[ $code == 2 && "$(wc -l <<<"$msg")" == 1 ]] || { echo "FAIL: missing image: exit $code: $msg" >&2; exit 1; }
echo "not a png" > "$work/images/corrupt.png"
set +e
msg="$("$robocal" detect "$work/images/corrupt.png" --target ros_circle_grid_10x10.json --out "$work/y" 2>&1)"
code=$?
set -e
[[ $code == 2 && "$msg" == *"corrupt.png: cannot read the image"* ]] || { echo "FAIL: corrupt image: exit $code: $msg" >&2; exit 1; }
echo "detect_images: OK"
