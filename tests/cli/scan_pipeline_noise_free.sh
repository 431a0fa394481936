#!/usr/bin/env bash
# The 3D path without noise (issue 8 acceptance): simulate --scenario paper-3d
# --noise-mm 0 -> calibrate (the matching still runs) -> evaluate. Every
# estimated parameter within 1e-6 (SI: m, rad; angles modulo 2 pi) of the
# truth, and the calibrated E_RMS (eq. 42) below 1e-6 mm = 1e-9 m (the mesh's
# exact corner vertices; docs/scan-pipeline.md "Measured").
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

expect_ok sim "$robocal" simulate --scenario paper-3d -o "$work/sim" --poses 15 --seed 3 \
  --cloud-stride 8 --noise-mm 0
expect_ok calibrate "$robocal" calibrate "$work/sim/dataset.json" -o "$work/result.json"
expect_grep "object found in 15 of 15 scans" "$work/calibrate.out" "every scan matched"
python3 - "$work/result.json" "$work/sim/truth.json" <<'PY' || fail "a parameter is off by more than 1e-6"
import json, math, sys
result = json.load(open(sys.argv[1]))
truth = {p["name"]: (p["value"], p["unit"]) for p in json.load(open(sys.argv[2]))["parameters"]}
worst, name = 0.0, ""
for p in result["parameters"]:
    if not p["estimated"]:
        continue
    value, unit = truth[p["name"]]
    error = p["value"] - value
    if unit == "rad":
        error = math.remainder(error, 2 * math.pi)
    if abs(error) > worst:
        worst, name = abs(error), p["name"]
print(f"largest parameter error {worst:.3g} ({name})")
sys.exit(0 if worst < 1e-6 else 1)
PY
expect_ok evaluate "$robocal" evaluate "$work/sim/dataset.json" --result "$work/result.json" \
  --truth "$work/sim/truth.json" --poses 4 -o "$work/evaluation.json"
python3 - "$work/evaluation.json" <<'PY' || fail "noise-free calibrated E_RMS not below 1e-6 mm (1e-9 m)"
import json, sys
e = json.load(open(sys.argv[1]))
after = e["models"]["calibrated"]["E_RMS_m"]
print(f"calibrated E_RMS {after:.3g} m")
sys.exit(0 if after < 1e-9 else 1)
PY

finish scan_pipeline_noise_free
