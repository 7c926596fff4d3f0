#!/usr/bin/env bash
# Regenerates this folder: 10 s of the simulator's closed loop (seed 3, the
# default arena, hard light), recorded as vsonar run reads a real robot's log.
#
#   examples/recording/make_recording.sh     (after make build)
#
# Keeps camera.avi, poses.jsonl, odometry.csv and the colour table the run was
# calibrated with (table.tm); the raw YUYV frames and sonar.jsonl of
# `vsonar sim --record` stay out of git (13 MB; README: Replay a simulated run).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
vsonar=${VSONAR:-$root/build/bin/vsonar}
[ -x "$vsonar" ] || { echo "make_recording.sh: build first (make build): $vsonar" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$vsonar" sim --seconds 10 --seed 3 --video 0 --record -o "$tmp/sim"
for f in camera.avi poses.jsonl odometry.csv table.tm; do cp "$tmp/sim/record/$f" "$here/$f"; done
echo "wrote $here/{camera.avi,poses.jsonl,odometry.csv,table.tm}"
