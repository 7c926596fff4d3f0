#!/usr/bin/env bash
# Visual sonar on the MSL (Falcons) robot-camera frames, 20 JPEGs of five halls and
# robots in ../shared/data/real/msl-robocup (Apache-2.0; not part of this repository),
# scored against their YOLO boxes. The table is bootstrapped from the first frame only
# (De Locht, 2019): a free patch of carpet, a stretch of the side line, and the bases
# and one cone of two robots as what is not floor; the other 19 frames (two of them
# from that hall, the rest from Bangkok, Bordeaux and De Locht five years on) it has
# never seen. Writes OUT_DIR/NAME.json and NAME.png (1° scan lines, every third
# drawn) per frame and prints examples/real/score_msl.py's table.
#
#   examples/real/run_msl.sh [DATA_DIR] [OUT_DIR]     (~1 min)
#   DATA_DIR defaults to ../shared/data/real/msl-robocup, OUT_DIR to out/msl.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
data=${1:-$root/../shared/data/real/msl-robocup}
out=${2:-$root/out/msl}
vsonar=${VSONAR:-$root/build/bin/vsonar}
[ -d "$data" ] || { echo "run_msl.sh: no data folder $data" >&2; exit 2; }
[ -x "$vsonar" ] || { echo "run_msl.sh: build first (make build): $vsonar" >&2; exit 2; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
cfg=$here/msl_fisheye.yaml
first=20190606_r2_cam0_20190606_204236
"$vsonar" train --config "$cfg" --image "$data/$first.jpg" \
  --floor-region 150,600,560,600,560,740,150,740 \
  --region white=0,597,230,422,240,425,0,615 \
  --region unknown=390,515,485,515,485,570,390,570 \
  --region unknown=410,420,460,420,460,505,410,505 \
  --region unknown=140,475,205,475,205,510,140,510 \
  -o "$out/msl_turf.tm"
n=0
for f in "$data"/*.jpg; do
  name=$(basename "$f" .jpg)
  "$vsonar" detect --config "$cfg" --set colors.table="$out/msl_turf.tm" \
    --set scan.angle_increment_deg=1 --image "$f" --json "$out/$name.json" \
    --overlay "$out/$name.png" --overlay-every 3 >/dev/null
  n=$((n + 1))
  printf '\rdetect: %d frames' "$n" >&2
done
echo >&2
python3 "$here/score_msl.py" "$cfg" "$out" "$data"
