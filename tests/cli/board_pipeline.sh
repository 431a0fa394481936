#!/usr/bin/env bash
# End to end with an OpenCV board (docs/targets-opencv.md): `robocal simulate
# --images` renders the paper's camera cell with the Kalibr 7 x 6
# checkerboard of share/targets (tests/data/opencv_boards/
# paper_camera_chessboard.json), `robocal calibrate` detects the corners with
# the opencv_boards plugin and calibrates; the camera, the hand-eye pose and
# the joint offsets come back near the simulated truth. `robocal detect
# --target` takes the Kalibr YAML as it is.
# Usage: bash board_pipeline.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
scenario="$here/../data/opencv_boards/paper_camera_chessboard.json"

expect_ok simulate "$robocal" simulate --scenario "$scenario" --out "$work/sim" --seed 5 --poses 12 \
  --images --image-noise-grey 2
[[ -f "$work/sim/dataset_images.json" ]] || fail "simulate --images wrote no dataset_images.json"
expect_grep '"plugin": "opencv_boards"' "$work/sim/dataset_images.json" "target plugin in the dataset"

expect_ok calibrate "$robocal" calibrate "$work/sim/dataset_images.json" -o "$work/result.json"
expect_grep 'detection: target found in 1[12] of 12 images' "$work/calibrate.out" "detection summary"
expect_grep '"converged": true' "$work/result.json" "converged"
# Corners from rendered images with 2 grey levels of noise: sigma0 well below 0.1 px.
sigma0=$(sed -n 's/.*sigma0 = \([0-9.e-]*\) px.*/\1/p' "$work/calibrate.out" | head -1)
awk -v s="$sigma0" 'BEGIN { exit !(s > 0 && s < 0.1) }' || fail "sigma0 \"$sigma0\" px, expected in (0, 0.1)"

# The estimate against the truth: focal length within 0.2 %, principal point
# within 2 px, hand-eye translation within 1 mm.
python3 - "$work/result.json" "$work/sim/truth.json" <<'PY' || fail "estimate far from the truth"
import json, sys
result = json.load(open(sys.argv[1]))
truth = json.load(open(sys.argv[2]))
def values(doc):
    out = {}
    def walk(node):
        if isinstance(node, dict):
            if "name" in node and "value" in node and isinstance(node["value"], (int, float)):
                out[node["name"]] = node["value"]
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)
    walk(doc)
    return out
r, t = values(result), values(truth)
checks = [("camera.c", 0.002 * t["camera.c"]), ("camera.cx", 2.0), ("camera.cy", 2.0),
          ("hand_eye.tx", 1e-3), ("hand_eye.ty", 1e-3), ("hand_eye.tz", 1e-3)]
bad = []
for name, tolerance in checks:
    if name not in r or name not in t:
        bad.append(name + " missing")
    elif abs(r[name] - t[name]) > tolerance:
        bad.append("%s: %.6g vs truth %.6g" % (name, r[name], t[name]))
print("estimate vs truth:", ", ".join("%s %.6g/%.6g" % (n, r.get(n, float("nan")), t.get(n, float("nan"))) for n, _ in checks))
sys.exit(1 if bad else 0)
PY

# `robocal detect` with the Kalibr file as --target.
expect_ok detect "$robocal" detect --target "$here/../../share/targets/checkerboard_7x6.yaml" \
  "$work/sim/images/station0_capture000.png" --out "$work/detected"
expect_grep '^ *\[41,' "$work/detected/station0_capture000.points.json" "last corner id in the points file"

finish board_pipeline
