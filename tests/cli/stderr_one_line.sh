#!/usr/bin/env bash
# Every failure is exactly one line on stderr (docs/cli.md "Failures and exit
# codes"), also when a library has something to say: libpng on a damaged
# PNG, OpenCV on an image it cannot decode, the hand-eye initialisation on a
# degenerate pose set (reported as "degenerate pose set: ..."). With
# --verbose the library output is let through.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
share="$here/../../share"
real="$here/../data/ros-industrial-10x10/0.png"
data="$here/../data"

# One line on stderr, non-zero exit, the line matching PATTERN.
expect_one_line() {
  local label="$1" pattern="$2"
  shift 2
  expect_fail any "$label" "$@"
  local lines
  lines="$(wc -l < "$work/$label.err")"
  [[ "$lines" == 1 ]] || fail "$label: $lines lines on stderr, expected 1: $(head -c 800 "$work/$label.err")"
  expect_grep "$pattern" "$work/$label.err" "$label"
}

# Damaged PNGs: truncated, a wrong CRC of the first image data chunk (IDAT
# CRC error; flipping a byte inside the compressed data would make zlib
# complain first), a valid header with nothing after it.
size="$(stat -c %s "$real")"
head -c $((size / 2)) "$real" > "$work/truncated.png"
cp "$real" "$work/bad_crc.png"
idat_crc="$(python3 - "$real" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
at = 8  # after the signature: chunks of length, type, data, CRC
while data[at + 4:at + 8] != b"IDAT":
    at += 12 + struct.unpack(">I", data[at:at + 4])[0]
print(at + 8 + struct.unpack(">I", data[at:at + 4])[0])
PY
)"
printf '\xff\xff\xff\xff' | dd of="$work/bad_crc.png" bs=1 seek="$idat_crc" conv=notrunc status=none
head -c 33 "$real" > "$work/header_only.png"
for image in truncated bad_crc header_only; do
  expect_one_line "detect_$image" "^robocal: .*$image\.png" \
    "$robocal" detect "$work/$image.png" --target ros_circle_grid_10x10.json --out "$work/out_$image"
done

# The same images inside a dataset, through validate and calibrate.
capture() {  # image file, gamma_deg
  cat <<JSON
        {"flange_pose": {"tx": 0.5, "ty": 0.0, "tz": 0.5, "alpha_deg": 180, "beta_deg": 0, "gamma_deg": $2},
         "image": "$1"}
JSON
}
cat > "$work/images_dataset.json" <<JSON
{
  "format": "robocal-dataset",
  "version": 1,
  "sensor": {"plugin": "camera", "image_size_px": [640, 480], "distortion": "division",
             "start": {"c": 0.008, "kappa": 0.0, "sx": 5.2e-06, "sy": 5.2e-06, "cx": 320.0, "cy": 240.0}},
  "target": {"plugin": "halcon_circles", "definition": "$share/targets/ros_circle_grid_10x10.json"},
  "stations": [{"name": "plate", "captures": [
$(capture "$real" 0),
$(capture "$work/bad_crc.png" 10),
$(capture "$real" 20)
  ]}]
}
JSON
expect_one_line calibrate_bad_crc "bad_crc\.png" \
  "$robocal" calibrate "$work/images_dataset.json" -o "$work/r1.json"
[[ ! -e "$work/r1.json" ]] || fail "calibrate_bad_crc wrote a result"

# A degenerate pose set: three flange poses of one orientation (pure
# translations). Found in the initialisation, named as such.
python3 - "$data/hand_eye_only_dataset.json" "$work/translations.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for c in d["stations"][0]["captures"]:
    c["flange_pose"].update({"alpha_deg": 180.0, "beta_deg": 0.0, "gamma_deg": 80.0})
json.dump(d, open(sys.argv[2], "w"))
PY
expect_one_line degenerate_translations "^robocal: degenerate pose set: station 0: .*differ by less than 2 deg" \
  "$robocal" calibrate "$work/translations.json" -o "$work/r2.json"

# Rotations about one axis only.
python3 - "$data/hand_eye_only_dataset.json" "$work/one_axis.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k, c in enumerate(d["stations"][0]["captures"]):
    c["flange_pose"].update({"alpha_deg": 180.0, "beta_deg": 0.0, "gamma_deg": 80.0 + 15 * k})
json.dump(d, open(sys.argv[2], "w"))
PY
expect_one_line degenerate_one_axis "^robocal: degenerate pose set: station 0: every flange rotation .* is about one axis" \
  "$robocal" calibrate "$work/one_axis.json" -o "$work/r3.json"

# --verbose lets library output through (it may be more than one line), and
# is accepted anywhere on the command line.
expect_fail any verbose_detect "$robocal" detect "$work/bad_crc.png" --target ros_circle_grid_10x10.json \
  --out "$work/out_verbose" --verbose
expect_grep "^robocal: .*bad_crc\.png" "$work/verbose_detect.err" "verbose keeps the error line"
expect_grep "^libpng error: IDAT: CRC error" "$work/verbose_detect.err" "verbose shows what libpng printed"
finish
