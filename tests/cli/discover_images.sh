#!/usr/bin/env bash
# Injected effects in rendered images (docs/discovery.md "In rendered
# images"): `simulate --inject joint2.elastic=... --images` renders the
# images from the perturbed poses, `discover` on the image-level dataset
# (detection inside) names joint2.elastic and writes its figures; an effect
# the renderer cannot draw (target.bow) exits 2 and leaves no output.
# Usage: bash discover_images.sh PATH/TO/robocal
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"

"$robocal" simulate --out "$work/sim" --seed 5 --poses 16 --images \
  --supersampling 2 --inject joint2.elastic=3e-5 > /dev/null ||
  { echo "FAIL: simulate --inject --images failed"; exit 1; }
[ -f "$work/sim/dataset_images.json" ] || { echo "FAIL: no dataset_images.json"; exit 1; }
grep -q '"name": "joint_elastic.j2"' "$work/sim/truth.json" || fail "truth.json lacks joint_elastic.j2"

expect_ok discover "$robocal" discover "$work/sim/dataset_images.json" -o "$work/disc" \
  --no-fix-proposals
expect_grep "named: joint2.elastic" "$work/discover.out" "discover on rendered images"
for figure in discovery_scores.png discovery_holdout_rms.png discovery_profiles.png \
              discovery_field_baseline.png discovery_field_final.png; do
  [ -s "$work/disc/$figure" ] || fail "no $figure"
  grep -q "\"$figure\"" "$work/disc/discovery.json" || fail "discovery.json does not list $figure"
done

expect_fail 2 bow "$robocal" simulate --out "$work/bow" --poses 4 --images \
  --inject target.bow=0.05
expect_grep "target_bow" "$work/bow.err" "target.bow with --images: the message"
[ -e "$work/bow/dataset.json" ] && fail "refused --images left a dataset"

finish "discover on rendered images holds"
