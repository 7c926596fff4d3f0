#!/usr/bin/env bash
# vsonar eval on real, hand-labelled frames: the TORSO-21 (Hamburg Bit-Bots) field
# images and their masks in ../shared/data/real/torso21-bitbots-examples (MIT; not
# part of this repository). The table is bootstrapped from image 1 only, as
# run_torso21.sh does (a patch of turf, a stretch of line); image 2 (strong sun
# and shadow, another size) it has never seen.
#
#   examples/real/eval_torso21.sh [DATA_DIR] [OUT_DIR]
#
# The masks: white (255 and 254) is the field, grey (127) its lines, black (0)
# outside. Robots and people standing on the field are labelled field, so the
# pipeline's (correct) obstacles on them score as false obstacles: read the
# pictures in OUT_DIR/eval_overlays, not only the numbers.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
data=${1:-$root/../shared/data/real/torso21-bitbots-examples}
out=${2:-$root/out/torso21}
vsonar=${VSONAR:-$root/build/bin/vsonar}
[ -d "$data" ] || { echo "eval_torso21.sh: no data folder $data" >&2; exit 2; }
[ -x "$vsonar" ] || { echo "eval_torso21.sh: build first (make build): $vsonar" >&2; exit 2; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
cfg=$here/torso21_turf.yaml
"$vsonar" train --config "$cfg" --image "$data/segmentation_1_1.png" \
  --floor-region 0,330,800,330,800,490,0,490 --region line=0,512,790,538,790,552,0,526 \
  -o "$out/torso21_turf.tm" >/dev/null
# Each image with its mask (NAME_1.png, NAME_0.png), scored one by one: the
# camera of torso21_turf.yaml is scaled to each image's size.
for i in 1 2; do
  mkdir -p "$out/image$i"
  cp "$data/segmentation_${i}_1.png" "$data/segmentation_${i}_0.png" "$out/image$i/"
  echo "== TORSO-21 image $i$([ $i = 1 ] && echo ' (the table was bootstrapped on it)' || echo ' (never seen)')"
  "$vsonar" eval --config "$cfg" --set colors.table="$out/torso21_turf.tm" \
    --image-suffix _1 --labels-suffix _0 \
    --label-color turf=255,255,255 --label-color turf=254,254,254 \
    --label-color line=127,127,127 --label-color obstacle=0,0,0 \
    "$out/image$i" --overlay
done
