#!/usr/bin/env bash
# `robocal report` renders a small synthetic result offscreen without DISPLAY
# (its own Xvfb): the PNGs are not trivial, report.json and index.html.
# Then, when `robocal simulate` works, a report from a result that names a
# simulated dataset draws one camera frustum per capture and the plate.
set -euo pipefail
robocal="$1"
work="$(mktemp -d)"
trap '[[ -n "${KEEP_REPORT:-}" ]] || rm -rf "$work"' EXIT
unset DISPLAY

# Synthetic result: one plate at T_b_w = (0.5, 0, 0), 8 cameras on a circle
# 0.5 m above it looking at its centre, 24 residuals per image (fixed seed).
awk -v seed=7 'BEGIN {
  srand(seed); pi = atan2(0, -1);
  printf "{\n  \"format\": \"robocal-result\", \"sigma0\": 1.02, \"redundancy\": 321,\n";
  printf "  \"iterations\": 6, \"converged\": true, \"rms_px\": 0.98,\n";
  printf "  \"image_width_px\": 1280, \"image_height_px\": 1024,\n";
  printf "  \"parameters\": [\n";
  printf "    {\"name\": \"camera.c\", \"value\": 0.00843, \"std\": 1e-6, \"unit\": \"m\", \"estimated\": true, \"T\": 7.1e7},\n";
  printf "    {\"name\": \"camera.sx\", \"value\": 5.21e-6, \"std\": 1e-9, \"unit\": \"m/px\", \"estimated\": true},\n";
  printf "    {\"name\": \"camera.sy\", \"value\": 5.2e-6, \"unit\": \"m/px\", \"estimated\": false},\n";
  split("tx ty tz alpha beta gamma", names, " ");
  split("0.5 0 0 0 0 0", pose, " ");
  for (k = 1; k <= 6; ++k)
    printf "    {\"name\": \"world_base[0].%s\", \"value\": %s, \"std\": 1e-4, \"estimated\": true},\n", names[k], pose[k];
  split("0.05 0.03 0.1 0.35 0.52 0.70", he, " ");
  for (k = 1; k <= 6; ++k)
    printf "    {\"name\": \"hand_eye.%s\", \"value\": %s, \"std\": 1e-4, \"estimated\": true}%s\n", names[k], he[k], (k < 6 ? "," : "");
  printf "  ],\n  \"captures\": [\n";
  n = 8;
  for (j = 0; j < n; ++j) {
    a = 2 * pi * j / n;
    cx = 0.5 + 0.25 * cos(a); cy = 0.25 * sin(a); cz = 0.5;
    # z_s towards the plate centre, x_s = z_s x up, y_s = z_s x x_s.
    zx = 0.5 - cx; zy = -cy; zz = -cz; l = sqrt(zx*zx + zy*zy + zz*zz); zx /= l; zy /= l; zz /= l;
    xx = zy; xy = -zx; xz = 0; l = sqrt(xx*xx + xy*xy); xx /= l; xy /= l;
    yx = zy*xz - zz*xy; yy = zz*xx - zx*xz; yz = zx*xy - zy*xx;
    printf "    {\"station\": 0, \"T_b_s\": [[%f, %f, %f, %f], [%f, %f, %f, %f], [%f, %f, %f, %f], [0, 0, 0, 1]]}%s\n",
      xx, yx, zx, cx, xy, yy, zy, cy, xz, yz, zz, cz, (j < n - 1 ? "," : "");
  }
  printf "  ],\n  \"residuals\": [\n";
  first = 1;
  for (j = 0; j < n; ++j) for (k = 0; k < 24; ++k) {
    s = 0.3 + 0.2 * j;
    dx = s * (rand() - 0.5) * 2; dy = s * (rand() - 0.5) * 2;
    x = 100 + 1080 * rand(); y = 80 + 860 * rand();
    printf "%s    {\"capture\": %d, \"station\": 0, \"point_id\": %d, \"dx_px\": %f, \"dy_px\": %f, \"x_px\": %f, \"y_px\": %f}",
      (first ? "" : ",\n"), j, k, dx, dy, x, y;
    first = 0;
  }
  printf "\n  ]\n}\n";
}' > "$work/result.json"

"$robocal" report "$work/result.json" --out "$work/report"

for png in scene.png residuals_per_image.png residual_vectors.png residual_field.png; do
  file="$work/report/$png"
  [[ -f "$file" ]] || { echo "FAIL: $png missing" >&2; exit 1; }
  size=$(stat -c %s "$file")
  # A uniform 1280 x 1024 PNG compresses to about 4 kB; drawings need more.
  if (( size < 5000 )); then echo "FAIL: $png is only $size bytes" >&2; exit 1; fi
  [[ "$(head -c 8 "$file" | od -An -tx1 | tr -d ' \n')" == "89504e470d0a1a0a" ]] ||
    { echo "FAIL: $png is not a PNG" >&2; exit 1; }
  echo "$png: $size bytes"
done
report="$work/report/report.json"
grep -q '"camera_poses": 8' "$report" || { echo "FAIL: report.json: camera_poses != 8" >&2; exit 1; }
grep -q '"vectors": 192' "$report" || { echo "FAIL: report.json: vectors != 192" >&2; exit 1; }
grep -q '"display": "own Xvfb :' "$report" || { echo "FAIL: no own Xvfb used" >&2; exit 1; }
[[ -s "$work/report/index.html" ]] || { echo "FAIL: index.html missing" >&2; exit 1; }
ls "$work/report" | grep -q tmp && { echo "FAIL: temporary files left" >&2; exit 1; }

# A broken result.json is refused with exit code 2 and writes nothing.
echo '{"parameters": ' > "$work/broken.json"
set +e
"$robocal" report "$work/broken.json" --out "$work/broken_report" 2> "$work/err.txt"
code=$?
set -e
[[ $code == 2 ]] || { echo "FAIL: broken result.json gave exit code $code" >&2; exit 1; }
grep -q "broken.json: not valid JSON" "$work/err.txt" || { cat "$work/err.txt" >&2; exit 1; }
[[ ! -e "$work/broken_report" ]] || { echo "FAIL: output written for a broken input" >&2; exit 1; }

# With a simulated dataset: frusta from the joints and the plate from its plugin.
if "$robocal" simulate --out "$work/sim" > /dev/null 2>&1; then
  cat > "$work/sim_result.json" <<JSON
{"dataset": "sim/dataset.json", "parameters": [
  {"name": "hand_eye.tx", "value": 0.05}, {"name": "hand_eye.ty", "value": 0.03},
  {"name": "hand_eye.tz", "value": 0.1}, {"name": "hand_eye.alpha", "value": 0.349},
  {"name": "hand_eye.beta", "value": 0.524}, {"name": "hand_eye.gamma", "value": 0.698},
  {"name": "world_base[0].tx", "value": 0.2}, {"name": "world_base[0].ty", "value": 0.2},
  {"name": "world_base[0].tz", "value": 0.4}, {"name": "world_base[0].alpha", "value": 0.175},
  {"name": "world_base[0].beta", "value": 0.349}, {"name": "world_base[0].gamma", "value": 0.524}]}
JSON
  "$robocal" report "$work/sim_result.json" --out "$work/sim_report" 2> "$work/sim_err.txt"
  cat "$work/sim_err.txt"
  captures=$(grep -o '"camera_poses": [0-9]*' "$work/sim_report/report.json" | head -1 | grep -o '[0-9]*$')
  points=$(grep -o '"control_points": [0-9]*' "$work/sim_report/report.json" | head -1 | grep -o '[0-9]*$')
  echo "simulated dataset: $captures camera poses, $points control points drawn"
  (( captures >= 6 )) || { echo "FAIL: frusta from the dataset not drawn" >&2; exit 1; }
  (( points > 0 )) || { echo "FAIL: control points from the dataset not drawn" >&2; exit 1; }
else
  echo "note: robocal simulate failed, dataset part skipped"
fi
echo "OK"
