#!/usr/bin/env bash
# Runs every fuzz target of build-fuzz/ for FUZZ_SECONDS (default 60) each, from
# seed corpora made of the project's own files, and fails on any finding (a
# crash, a sanitizer report, a timeout, a memory blow-up). Prints, per target,
# the executions and the coverage reached (docs/benchmarks.md "Fuzzing").
#
#   fuzz/run.sh [BUILD_DIR] [TARGET ...]       (make fuzz)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-fuzz}
shift || true
seconds=${FUZZ_SECONDS:-60}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(tm col config image odometry poses world vision model)
work=$build/fuzz-work
mkdir -p "$work"

# Seeds: the project's own files (fuzz_image's first byte picks the format).
seed() {
  local name=$1 dir=$work/seeds/$1
  rm -rf "$dir" && mkdir -p "$dir"
  case $name in
    tm) cp "$root"/config/tables/*.tm "$dir"/ ;;
    col) cp "$root"/fuzz/corpus/col/* "$dir"/ ;;
    config) cp "$root"/config/*.yaml "$dir"/ ;;
    world) cp "$root"/config/worlds/*.yaml "$dir"/ ;;
    odometry) cp "$root"/fuzz/corpus/odometry/* "$dir"/ ;;
    poses) cp "$root"/fuzz/corpus/poses/* "$dir"/ ;;
    image)
      for f in "$root"/examples/data/*.png "$root"/fuzz/corpus/image/*.png; do
        { printf '\000'; cat "$f"; } > "$dir/$(basename "$f").in"
        { printf '\002'; cat "$f"; } > "$dir/$(basename "$f").yuvpng.in"
      done
      for f in "$root"/fuzz/corpus/image/*.jpg; do  # colour, grey, progressive
        { printf '\001'; cat "$f"; } > "$dir/$(basename "$f").in"
      done ;;
    *) printf '\000' > "$dir/empty" ;;
  esac
}

failed=0
printf '%-10s %10s %8s %8s  %s\n' target executions cov ft result
for t in "${targets[@]}"; do
  bin=$build/bin/fuzz_$t
  [ -x "$bin" ] || { echo "fuzz/run.sh: $bin not built (make fuzz)" >&2; exit 2; }
  seed "$t"
  corpus=$work/corpus/$t findings=$work/findings/$t
  mkdir -p "$corpus" "$findings"
  dict=()
  [ "$t" = config ] && dict=(-dict="$root/fuzz/config.dict")
  log=$work/$t.log
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$findings/" "${dict[@]}" \
    "$corpus" "$work/seeds/$t" > "$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<< "$last")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<< "$last")
  if [ $rc -ne 0 ]; then
    failed=1
    result="FOUND (exit $rc): $(ls "$findings" | head -1); log $log"
  else
    result=ok
  fi
  printf '%-10s %10s %8s %8s  %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$result"
  [ $rc -ne 0 ] && grep -m3 -E 'ERROR|runtime error|property violated|timeout' "$log" | sed 's/^/    /'
done
exit $failed
