#!/usr/bin/env bash
# The soak (issue 15, make soak; outside make test): under ASan + UBSan, one
# vsonar run over 20,000 frames and one 300 s simulated run with two walking
# robots. Prints wall time and resident memory near the start and at the end of
# each (docs/benchmarks.md "Soak"); fails on a sanitizer report, an error, or
# memory that grows (end > 1.25 x start + 32 MB).
#
#   bench/soak.sh [OUT_DIR]       (default out/soak; VSONAR: the ASan build's binary)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/soak}
vsonar=${VSONAR:-$root/build-asan/bin/vsonar}
frames=${SOAK_FRAMES:-20000}
seconds=${SOAK_SECONDS:-300}
[ -x "$vsonar" ] || { echo "soak.sh: build the ASan binary first (make asan): $vsonar" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out"
# A small quarantine (ASan keeps freed memory for a while, 256 MB by default):
# otherwise its filling up reads as growth.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:quarantine_size_mb=16
export UBSAN_OPTIONS=print_stacktrace=1

# Runs "$@" in the background; RSS (MB) WARM seconds in (after set-up) and at
# its end; wall seconds.
measure() {
  local log=$1 warm=$2; shift 2
  local t0=$SECONDS start=0 last=0 rss
  "$@" > "$log" 2>&1 &
  local pid=$!
  while kill -0 "$pid" 2>/dev/null; do
    rss=$(awk '/VmRSS/ {print int($2 / 1024)}' "/proc/$pid/status" 2>/dev/null || true)
    if [ -n "$rss" ]; then
      last=$rss
      [ "$start" = 0 ] && [ $((SECONDS - t0)) -ge "$warm" ] && start=$rss
    fi
    sleep 0.5
  done
  wait "$pid" || { echo "soak.sh: failed: $* (log $log)" >&2; tail -5 "$log" >&2; exit 1; }
  [ "$start" = 0 ] && start=$last
  echo "$((SECONDS - t0)) $start $last"
}

# 20,000 frames: 100 rendered ones of a simulated run (its recording), cycled.
"$root/build/bin/vsonar" sim --seconds 4 --record --video 0 -o "$out/rec" > /dev/null 2>&1 ||
  "$vsonar" sim --seconds 4 --record --video 0 -o "$out/rec" > /dev/null
mkdir -p "$out/frames"
src=("$out"/rec/record/frames/*)
for ((i = 0; i < frames; i++)); do
  ln -s "${src[i % ${#src[@]}]}" "$(printf '%s/frames/%06d.yuyv' "$out" "$i")"
done

read -r wall1 a1 b1 < <(measure "$out/run.log" 3 "$vsonar" run --config "$out/rec/record/config.yaml" \
  --input "$out/frames" --size 176x144 --fps 25 -o "$out/run.jsonl" --model-png none)
lines=$(wc -l < "$out/run.jsonl")
read -r wall2 a2 b2 < <(measure "$out/sim.log" 30 "$vsonar" sim --seconds "$seconds" \
  --moving-robots 2 --video 0 --seed 7 -o "$out/sim")

echo "| soak (ASan + UBSan) | length | wall | RSS after set-up (3 s / 30 s in) | RSS at the end |"
echo "|---|---:|---:|---:|---:|"
echo "| vsonar run | $lines frames | $wall1 s | $a1 MB | $b1 MB |"
echo "| vsonar sim, 2 walkers | $seconds s | $wall2 s | $a2 MB | $b2 MB |"
[ "$lines" -eq "$frames" ] || { echo "soak.sh: $lines lines for $frames frames" >&2; exit 1; }
for pair in "$a1 $b1" "$a2 $b2"; do
  set -- $pair
  [ "$2" -le $(($1 * 5 / 4 + 32)) ] || { echo "soak.sh: memory grew from $1 to $2 MB" >&2; exit 1; }
done
