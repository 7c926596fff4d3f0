#!/usr/bin/env bash
# The vision's accuracy on hard scenes it was never tuned on (docs/benchmarks.md,
# "Accuracy"): a colour table trained on 10 labelled frames of other scenes, scored
# on the held-out set (seed 20261215, 200 random fields) at 176x144 and 640x480, and
# on the same scenes with one effect of the renderer switched off at a time (which
# error each effect causes). Prints the tables of docs/benchmarks.md.
#
#   bench/accuracy.sh [OUT_DIR]        (default out/accuracy; ~12 min)
#
# The held-out seed is used for nothing else: never train or tune on it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/accuracy}
vsonar=${VSONAR:-$root/build/bin/vsonar}
config=$root/config/robocup_aibo.yaml
[ -x "$vsonar" ] || { echo "accuracy.sh: build first (make build): $vsonar" >&2; exit 2; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
heldout_seed=20261215
train_seed=1000
scenes=${SCENES:-200}

for size in 176x144 640x480; do
  d=$out/$size
  rm -rf "$d" && mkdir -p "$d"
  "$vsonar" dataset --config "$config" --scenes 10 --seed $train_seed --size $size -o "$d/train" >/dev/null
  "$vsonar" train --config "$config" --dataset "$d/train" -o "$d/table.tm" >/dev/null
  "$vsonar" dataset --config "$config" --scenes "$scenes" --seed $heldout_seed --size $size \
    -o "$d/heldout" >/dev/null
  "$vsonar" eval --config "$config" --set colors.table="$d/table.tm" "$d/heldout" --overlay \
    -o "$d/eval.json" >/dev/null
  "$vsonar" eval --config "$config" --set colors.table="$d/table.tm" --set scan.max_range_m=3 \
    "$d/heldout" -o "$d/eval_3m.json" >/dev/null
done

# What the floor's shades (colors.classes[].shade_min/max, off in the preset) do,
# with 10 training frames and with one (a user's single labelled frame).
d=$out/176x144
shades="--set colors.classes.1.shade_min=0.4 --set colors.classes.1.shade_max=1.25"
mkdir -p "$d/train1"
cp "$d/train/scene_0000"* "$d/train1/"
for n in 10 1; do
  src=$d/train; [ $n = 1 ] && src=$d/train1
  "$vsonar" train --config "$config" --dataset "$src" -o "$d/table_${n}_noshades.tm" >/dev/null
  "$vsonar" train --config "$config" $shades --dataset "$src" -o "$d/table_$n.tm" >/dev/null
  "$vsonar" eval --config "$config" --set colors.table="$d/table_$n.tm" "$d/heldout" \
    -o "$d/eval_${n}frames.json" >/dev/null
  "$vsonar" eval --config "$config" --set colors.table="$d/table_${n}_noshades.tm" \
    "$d/heldout" -o "$d/eval_${n}frames_noshades.json" >/dev/null
done

# The same held-out scenes (176x144) with one effect off: what each one costs.
d=$out/176x144
for effect in shadows lights sun brightness colour texture mats lines tape hard-colours auto-camera \
    antialias blur noise all; do
  "$vsonar" dataset --config "$config" --scenes "$scenes" --seed $heldout_seed --without $effect \
    -o "$d/without_$effect" >/dev/null
  "$vsonar" eval --config "$config" --set colors.table="$d/table.tm" "$d/without_$effect" \
    -o "$d/eval_without_$effect.json" >/dev/null
done
python3 "$root/bench/make_accuracy_table.py" "$out"
