#!/usr/bin/env bash
# One run per output (issue 25, item 4; docs/cli.md "Output folders"): two
# runs of the same command into one output at the same time, with different
# inputs (A and B), 20 rounds for every command that writes: each round must
# leave exactly one run's complete output, file for file equal to what A or B
# writes alone (the reference), never a mix. Folder outputs are staged and
# moved in under a lock (app/cli/staged_folder.h); file outputs are written
# atomically. Before the staging, two `report` runs mixed their figures in 4
# of 10 rounds and two `simulate` runs left one seed's dataset beside the
# other seed's truth. And `evaluate` refuses a 3D truth of another seed (the
# fingerprint the 3D truth lacked). ROBOCAL_CONCURRENT_ROUNDS overrides the
# 20; the sanitized tree runs 3 rounds.
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
unset DISPLAY
default_rounds=20
[[ "$sanitized_tree" == 1 ]] && default_rounds=3
rounds=${ROBOCAL_CONCURRENT_ROUNDS:-$default_rounds}

# Which reference OUT equals: prints "a", "b" or "mix: <first difference>".
# JSON files are compared without their timings (the only part of an output
# that changes from run to run).
cat > "$work/whole.py" <<'PY'
import json, os, sys
ref_a, ref_b, out = sys.argv[1:4]
VOLATILE = {"timings", "timings_s", "seconds", "display"}
def clean(value):
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [clean(v) for v in value]
    return value
def content(path):
    data = open(path, "rb").read()
    try:
        return clean(json.loads(data))
    except ValueError:
        return data
def files(root):
    if os.path.isfile(root):
        return {"": root}
    found = {}
    for folder, _, names in os.walk(root):
        for name in names:
            path = os.path.join(folder, name)
            found[os.path.relpath(path, root)] = path
    return found
def difference(ref, out):
    a, b = files(ref), files(out)
    if set(a) != set(b):
        return "files %s" % sorted(set(a) ^ set(b))[:4]
    for name in sorted(a):
        if content(a[name]) != content(b[name]):
            return "%s differs" % name
    return None
da, db = difference(ref_a, out), difference(ref_b, out)
print("a" if da is None else "b" if db is None else "mix: vs a: %s; vs b: %s" % (da, db))
PY

# run_case LABEL KIND COMMAND-A -- COMMAND-B: the commands write to @OUT@.
summary=""
run_case() {
  local label="$1"
  shift
  local -a a=() b=()
  while [[ "$1" != "--" ]]; do a+=("$1"); shift; done
  shift
  b=("$@")
  local out="$work/out_$label"
  local -a run_a=("${a[@]//@OUT@/$out}") run_b=("${b[@]//@OUT@/$out}")
  rm -rf "$out"
  "${run_a[@]}" > "$work/$label.a.log" 2>&1 || { fail "$label: A alone failed: $(head -c 400 "$work/$label.a.log")"; return; }
  mv "$out" "$work/ref_${label}_a"
  "${run_b[@]}" > "$work/$label.b.log" 2>&1 || { fail "$label: B alone failed: $(head -c 400 "$work/$label.b.log")"; return; }
  mv "$out" "$work/ref_${label}_b"
  local verdict
  verdict=$(python3 "$work/whole.py" "$work/ref_${label}_a" "$work/ref_${label}_b" "$work/ref_${label}_a")
  [[ "$verdict" == a ]] || { fail "$label: A and B write the same output, the test cannot tell them apart"; return; }
  local whole=0 wins_a=0 start=$SECONDS
  for ((round = 1; round <= rounds; round++)); do
    rm -rf "$out"
    "${run_a[@]}" > "$work/$label.ra.log" 2>&1 &
    local pid_a=$!
    "${run_b[@]}" > "$work/$label.rb.log" 2>&1 &
    local pid_b=$!
    local ok=1
    wait "$pid_a" || { ok=0; fail "$label round $round: A failed: $(head -c 400 "$work/$label.ra.log")"; }
    wait "$pid_b" || { ok=0; fail "$label round $round: B failed: $(head -c 400 "$work/$label.rb.log")"; }
    verdict=$(python3 "$work/whole.py" "$work/ref_${label}_a" "$work/ref_${label}_b" "$out")
    case "$verdict" in
      a) wins_a=$((wins_a + 1)) ;;
      b) ;;
      *) ok=0; fail "$label round $round: $verdict" ;;
    esac
    whole=$((whole + ok))
  done
  local left
  left=$(find "$work" -maxdepth 1 -name '.robocal-staging-*' | wc -l)
  (( left == 0 )) || fail "$label: $left staging folder(s) left behind"
  summary+="  $label: $whole of $rounds rounds whole (A's output $wins_a times, B's $((rounds - wins_a))), $((SECONDS - start)) s"$'\n'
}

# Inputs: two camera cells, two 3D cells, two image cells.
expect_ok sim_a "$robocal" simulate --out "$work/a" --seed 1 --poses 6
expect_ok sim_b "$robocal" simulate --out "$work/b" --seed 2 --poses 6
expect_ok cal_a "$robocal" calibrate "$work/a/dataset.json" -o "$work/a/result.json" --quiet
expect_ok cal_b "$robocal" calibrate "$work/b/dataset.json" -o "$work/b/result.json" --quiet
expect_ok sim_da "$robocal" simulate --out "$work/da" --seed 5 --poses 12
expect_ok sim_db "$robocal" simulate --out "$work/db" --seed 6 --poses 12
expect_ok sim_3a "$robocal" simulate --scenario paper-3d -o "$work/s3a" --seed 1 --poses 8 --cloud-stride 8
expect_ok sim_3b "$robocal" simulate --scenario paper-3d -o "$work/s3b" --seed 2 --poses 8 --cloud-stride 8
expect_ok cal_3a "$robocal" calibrate "$work/s3a/dataset.json" -o "$work/s3a/result.json" --quiet
expect_ok sim_ia "$robocal" simulate --out "$work/ia" --seed 3 --poses 3 --images
expect_ok sim_ib "$robocal" simulate --out "$work/ib" --seed 4 --poses 3 --images

# A 3D truth of another seed is refused by evaluate (the fingerprint).
expect_fail 2 evaluate_3d_other_truth "$robocal" evaluate "$work/s3a/dataset.json" \
  --result "$work/s3a/result.json" --truth "$work/s3b/truth.json" --poses 2 -o "$work/e3.json"
expect_grep "s3b/truth\.json: dataset_fingerprints: expected" "$work/evaluate_3d_other_truth.err" \
  "the 3D truth of another seed is named"

run_case simulate "$robocal" simulate --out @OUT@ --seed 1 --poses 6 -- \
                  "$robocal" simulate --out @OUT@ --seed 2 --poses 6
run_case simulate_3d "$robocal" simulate --scenario paper-3d -o @OUT@ --seed 1 --poses 3 --cloud-stride 16 -- \
                     "$robocal" simulate --scenario paper-3d -o @OUT@ --seed 2 --poses 3 --cloud-stride 16
run_case simulate_images "$robocal" simulate --out @OUT@ --seed 3 --poses 1 --images --supersampling 1 -- \
                         "$robocal" simulate --out @OUT@ --seed 4 --poses 1 --images --supersampling 1
run_case detect "$robocal" detect "$work/ia/dataset_images.json" --out @OUT@ --quiet -- \
                "$robocal" detect "$work/ib/dataset_images.json" --out @OUT@ --quiet
run_case calibrate "$robocal" calibrate "$work/a/dataset.json" -o @OUT@ --quiet -- \
                   "$robocal" calibrate "$work/b/dataset.json" -o @OUT@ --quiet
run_case evaluate "$robocal" evaluate "$work/a/dataset.json" --result "$work/a/result.json" --truth "$work/a/truth.json" --poses 3 -o @OUT@ -- \
                  "$robocal" evaluate "$work/b/dataset.json" --result "$work/b/result.json" --truth "$work/b/truth.json" --poses 3 -o @OUT@
run_case report "$robocal" report "$work/a/result.json" --out @OUT@ --quiet -- \
                "$robocal" report "$work/b/result.json" --out @OUT@ --quiet
run_case discover "$robocal" discover "$work/da/dataset.json" -o @OUT@ --quiet --max-iterations 1 -- \
                  "$robocal" discover "$work/db/dataset.json" -o @OUT@ --quiet --max-iterations 1
run_case export "$robocal" export urdf "$work/a/result.json" -o @OUT@ -- \
                "$robocal" export urdf "$work/b/result.json" -o @OUT@
echo "two runs at once into one output, $rounds rounds per command:"
printf '%s' "$summary"
finish concurrent_outputs
