#!/usr/bin/env bash
# Compares two builds of robocal on the same data, in one run:
#   1. the estimates of `calibrate` on the default scenario (paper_camera),
#      on the speed case (paper_camera_speed) and on the 3D scenario
#      (paper_3d), each simulated once by OLD: per parameter
#      |new - old| / sigma_old and |new - old| / |old|; they agree when the
#      first is at most 1e-3 everywhere and, with MAX_RELATIVE set (e.g.
#      MAX_RELATIVE=1e-9), the second at most that;
#   2. the speed of `bench paper-camera --experiments speed`, ROUNDS rounds
#      with the two builds alternating, median of each.
# Usage: scripts/compare-builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [OUT_DIR] [ROUNDS]
# e.g.   git worktree add /tmp/old <rev> && (cd /tmp/old && ROBOCAL_BUILD_DIR=/tmp/old/build bash scripts/build.sh)
#        scripts/compare-builds.sh /tmp/old/build build
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 OLD_BUILD_DIR NEW_BUILD_DIR [OUT_DIR] [ROUNDS]" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
old=$(cd "$1" && pwd)/app/robocal
new=$(cd "$2" && pwd)/app/robocal
out=${3:-$root/out/compare-builds}
rounds=${4:-3}
for exe in "$old" "$new"; do
  [ -x "$exe" ] || { echo "compare-builds: no robocal executable at $exe" >&2; exit 2; }
done
mkdir -p "$out"

max_relative=${MAX_RELATIVE:-}
for scenario in paper_camera paper_camera_speed paper_3d; do
  "$old" simulate --scenario "$root/share/scenarios/$scenario.json" --seed 1 --out "$out/$scenario" >/dev/null
  "$old" calibrate "$out/$scenario/dataset.json" -o "$out/$scenario/old.json" --quiet
  "$new" calibrate "$out/$scenario/dataset.json" -o "$out/$scenario/new.json" --quiet
  python3 - "$scenario" "$out/$scenario/old.json" "$out/$scenario/new.json" "$max_relative" <<'PY'
import json, sys
name, old_path, new_path, max_relative = sys.argv[1:5]
old = {p["name"]: p for p in json.load(open(old_path))["parameters"]}
new = {p["name"]: p for p in json.load(open(new_path))["parameters"]}
if set(old) != set(new):
    sys.exit(f"{name}: parameter sets differ: {sorted(set(old) ^ set(new))}")
worst_sigma, worst_rel = (0.0, ""), (0.0, "")
for key, p in old.items():
    q = new[key]
    if p["estimated"] != q["estimated"]:
        sys.exit(f"{name}: {key} estimated in one build only")
    diff = abs(q["value"] - p["value"])
    if p["estimated"] and p["std"] > 0:
        worst_sigma = max(worst_sigma, (diff / p["std"], key))
        std_rel = abs(q["std"] - p["std"]) / p["std"]
        worst_rel = max(worst_rel, (max(diff / max(abs(p["value"]), 1e-300), std_rel), key))
print(f"{name}: {len(old)} parameters; max |new - old| / sigma = {worst_sigma[0]:.3g} ({worst_sigma[1]}); "
      f"max relative difference of value or sigma = {worst_rel[0]:.3g} ({worst_rel[1]})")
ok = worst_sigma[0] <= 1e-3
print(f"{name}: {'agree' if ok else 'DIFFER'} to within 1e-3 sigma")
if max_relative:
    within = worst_rel[0] <= float(max_relative)
    print(f"{name}: {'agree' if within else 'DIFFER'} to within {max_relative} relative")
    ok = ok and within
sys.exit(0 if ok else 1)
PY
done

echo "speed case (bench paper-camera --experiments speed), $rounds rounds alternating:"
for r in $(seq 1 "$rounds"); do
  for which in old new; do
    exe=$old; [ "$which" = new ] && exe=$new
    "$exe" bench paper-camera --experiments speed --out "$out/speed-$which-$r" >/dev/null
  done
done
python3 - "$out" "$rounds" <<'PY'
import csv, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
for which in ("old", "new"):
    rows = [next(csv.DictReader(open(f"{out}/speed-{which}-{r}/speed.csv"))) for r in range(1, rounds + 1)]
    total = statistics.median(float(x["total_s"]) for x in rows)
    opencv = statistics.median(float(x["opencv_calibrate_camera_s"]) for x in rows)
    print(f"  {which}: robocal Calibrate median {total:.3f} s (runs: "
          + ", ".join(f'{float(x["total_s"]):.3f}' for x in rows)
          + f"), OpenCV calibrateCamera median {opencv:.3f} s, iterations {rows[0]['iterations']}")
PY
