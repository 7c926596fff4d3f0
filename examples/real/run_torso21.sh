#!/usr/bin/env bash
# Visual sonar on two real RoboCup humanoid field images (TORSO-21 examples):
# bootstrap the colour table from a free patch of turf and a stretch of field
# line in the first image, then detect on both. Writes overlays and JSON.
#
#   examples/real/run_torso21.sh [DATA_DIR] [OUT_DIR]
#   DATA_DIR defaults to ../shared/data/real/torso21-bitbots-examples, OUT_DIR to out/real.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
data=${1:-$root/../shared/data/real/torso21-bitbots-examples}
out=${2:-$root/out/real}
vsonar=${VSONAR:-$root/build/bin/vsonar}
[ -d "$data" ] || { echo "run_torso21.sh: no data folder $data" >&2; exit 2; }
[ -x "$vsonar" ] || { echo "run_torso21.sh: build first (make build): $vsonar" >&2; exit 2; }
mkdir -p "$out"
cfg=$here/torso21_turf.yaml
table=$(cd "$out" && pwd)/torso21_turf.tm

# Turf from a patch known to be free, the field line from a polygon along it.
"$vsonar" train --config "$cfg" --image "$data/segmentation_1_1.png" \
  --floor-region 0,330,800,330,800,490,0,490 --region line=0,512,790,538,790,552,0,526 -o "$table"
for step in 5 1; do
  "$vsonar" detect --config "$cfg" --set colors.table="$table" --set scan.angle_increment_deg=$step \
    --image "$data/segmentation_1_1.png" --json "$out/torso21_1_${step}deg.json" \
    --overlay "$out/torso21_1_${step}deg.png"
done
# The second image is 620x480 with strong sun and shadow: same lens, other size.
"$vsonar" detect --config "$cfg" --set colors.table="$table" \
  --set camera.camera_info.image_width=620 --set camera.camera_info.image_height=480 \
  --set 'camera.camera_info.camera_matrix.data=[442.9,0,309.5,0,442.9,239.5,0,0,1]' \
  --image "$data/segmentation_2_1.png" --json "$out/torso21_2.json" --overlay "$out/torso21_2.png"
