#!/usr/bin/env bash
# Issue 11 items 4, 3 (exit code) and 7: nothing destroyed and limits.
#   - -o / --out onto the input dataset, a FIFO, a symlink, /dev/null, a
#     folder where a file is expected: exit 2, one line naming the path and
#     why, the input unchanged (checksum), the FIFO / symlink still there;
#   - a failed detect leaves no output folder;
#   - calibrate --max-iterations 1 (no convergence): exit 1, result written
#     and marked "converged": false;
#   - simulate --poses / evaluate --poses / marks of a target above the
#     limits: exit 2 at once;
#   - validate says "invalid" (exit 2) for a point far outside the image.
# Usage: bash output_safety.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok simulate "$robocal" simulate --out "$work/sim" --seed 3 --poses 10
dataset="$work/sim/dataset.json"
truth="$work/sim/truth.json"
sum_before=$(sha256sum "$dataset" "$truth")

refused() {  # LABEL PATTERN CMD...: exit 2 and PATTERN in the one line on stderr
  local label="$1" pattern="$2"
  shift 2
  expect_fail 2 "$label" "$@"
  expect_grep "$pattern" "$work/$label.err" "$label: reason not given"
  [[ $(wc -l < "$work/$label.err") -eq 1 ]] || fail "$label: not one line on stderr"
}

# calibrate -o onto its own dataset (same path, and another name of it).
refused onto_input "refusing to write: it is the input file" \
  "$robocal" calibrate "$dataset" -o "$dataset"
ln "$dataset" "$work/hard_link.json"
refused onto_hard_link "hard_link.json: refusing to write: it is the input file" \
  "$robocal" calibrate "$dataset" -o "$work/hard_link.json"

# FIFO: refused before any work (a writer would block; timeout guards it).
mkfifo "$work/fifo"
refused onto_fifo "fifo: refusing to write: it is a FIFO" \
  timeout 60 "$robocal" calibrate "$dataset" -o "$work/fifo"
[[ -p "$work/fifo" ]] || fail "the FIFO was replaced"

# Symlink, even to a harmless file.
echo keep > "$work/kept.json"
ln -s "$work/kept.json" "$work/link.json"
refused onto_symlink "link.json: refusing to write: it is a symlink" \
  "$robocal" calibrate "$dataset" -o "$work/link.json"
[[ -L "$work/link.json" && $(cat "$work/kept.json") == keep ]] || fail "the symlink or its file changed"

# Devices and folders.
refused onto_dev_null "/dev/null: refusing to write: it is a character device" \
  "$robocal" calibrate "$dataset" -o /dev/null
[[ -c /dev/null ]] || fail "/dev/null is no longer a device"
mkdir "$work/folder"
refused onto_folder "folder: refusing to write: it is a directory" \
  "$robocal" calibrate "$dataset" -o "$work/folder"

# evaluate -o onto the truth, simulate --out onto a file, report into a FIFO.
refused evaluate_onto_truth "refusing to write: it is the input file" \
  "$robocal" evaluate "$dataset" --result "$truth" --truth "$truth" -o "$truth"
refused simulate_onto_file "kept.json: refusing to write: it is a regular file, expected a folder" \
  "$robocal" simulate --out "$work/kept.json"

sum_after=$(sha256sum "$dataset" "$truth")
[[ "$sum_before" == "$sum_after" ]] || fail "an input changed: $sum_before / $sum_after"

# A failed detect (unreadable image) leaves no output folder.
echo "not an image" > "$work/broken.png"
expect_fail 2 detect_fails "$robocal" detect "$work/broken.png" \
  --target "$here/../../share/targets/halcon_160x120.json" --out "$work/detected"
[[ ! -e "$work/detected" ]] || fail "failed detect left $work/detected"

# No convergence: exit 1, the result written and marked.
expect_fail 1 not_converged "$robocal" calibrate "$dataset" -o "$work/result.json" \
  --max-iterations 1 --quiet
expect_grep "did not converge" "$work/not_converged.err" "no convergence message"
expect_grep '"converged": false' "$work/result.json" "result not marked not converged"

# Limits: refused at once (a timeout guards against a run that allocates).
refused simulate_poses "poses" timeout 20 "$robocal" simulate --out "$work/big" --poses 2000000000
[[ ! -e "$work/big" ]] || fail "simulate --poses 2e9 created its folder"
sed 's/"per_station": [0-9]*/"per_station": 2000000000/' "$here/../../share/scenarios/paper_camera.json" \
  > "$work/huge_scenario.json"
grep -q '"per_station": 2000000000' "$work/huge_scenario.json" || fail "could not edit the scenario"
refused scenario_poses "poses.per_station: expected a positive integer of at most 10000" \
  timeout 20 "$robocal" simulate --out "$work/big" --scenario "$work/huge_scenario.json"
refused evaluate_poses "poses" timeout 20 "$robocal" evaluate "$dataset" --result "$truth" \
  --truth "$truth" -o "$work/evaluation.json" --poses 100000000

# A target definition with 1e10 marks (or 4e10 tag corners) is refused at once.
sed -e 's/"marks_per_row": 31/"marks_per_row": 100000/' -e 's/"rows": 27/"rows": 100000/' \
  "$here/../../share/targets/halcon_160x120.json" > "$work/huge_plate.json"
refused huge_plate "expected at most 1000000 marks" \
  timeout 20 "$robocal" detect "$work/broken.png" --target "$work/huge_plate.json" --out "$work/huge"
sed -e 's/^tagCols: 6/tagCols: 100000/' -e 's/^tagRows: 6/tagRows: 100000/' \
  "$here/../../share/targets/aprilgrid_6x6.yaml" > "$work/huge_grid.yaml"
refused huge_grid "expected at most 1000000 tag corners" \
  timeout 20 "$robocal" detect "$work/broken.png" --target "$work/huge_grid.yaml" --out "$work/huge"
[[ ! -e "$work/huge" ]] || fail "a refused detect left its output folder"

# validate rejects what calibrate rejects at load: a point far outside the image.
sed 's/\[0, \([0-9.e+-]*\), \([0-9.e+-]*\)\]/[0, -5000, 99999]/' "$dataset" > "$work/sim/outside.json"
if cmp -s "$dataset" "$work/sim/outside.json"; then fail "could not move a point in the fixture"; fi
refused validate_outside "expected a point inside the image" \
  "$robocal" validate --no-plugin-check "$work/sim/outside.json"
refused calibrate_outside "expected a point inside the image" \
  "$robocal" calibrate "$work/sim/outside.json" -o "$work/outside_result.json"
[[ ! -e "$work/outside_result.json" ]] || fail "result written for a bad dataset"

finish output_safety
