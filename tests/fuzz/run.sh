#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan + UBSan) and runs each on its seed corpus and
# dictionary.
#   usage: tests/fuzz/run.sh [--build DIR] [--seconds S | --cpu-seconds S] [--smoke] [HARNESS...]
# --seconds: wall-clock time per harness (libFuzzer's -max_total_time).
# --cpu-seconds: CPU time per harness, read from /proc and ended with SIGINT, so that a budget
#   such as one CPU-hour holds on a shared machine (run it under `nice`).
# --smoke: a short run that starts from the seeds only (CI); otherwise the grown corpus in
# DIR/fuzz-out/NAME/corpus is kept between runs.  Crashes go to DIR/fuzz-out/NAME/.
set -euo pipefail
cd "$(dirname "$0")/../.."
src=$PWD
build=build-fuzz
seconds=300
cpu_seconds=0
smoke=0
harnesses=()
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --cpu-seconds) cpu_seconds=$2; shift 2 ;;
    --smoke) smoke=1; shift ;;
    *) harnesses+=("$1"); shift ;;
  esac
done
[ ${#harnesses[@]} -gt 0 ] || harnesses=(lua set sweep sidecar csv npy plot)
flags="-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow,integer -fno-sanitize-recover=all"
flags="$flags -fsanitize-ignorelist=$src/tests/ubsan_ignore.txt -fno-omit-frame-pointer"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHERTZ_FUZZ=ON "-DCMAKE_C_FLAGS=$flags" >/dev/null
fi
targets=()
for h in "${harnesses[@]}"; do targets+=(--target "fuzz_$h"); done
cmake --build "$build" -j2 "${targets[@]}" >/dev/null
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for h in "${harnesses[@]}"; do
  out=$build/fuzz-out/$h
  mkdir -p "$out/corpus"
  corpus=$out/corpus
  if [ $smoke -eq 1 ]; then corpus=$(mktemp -d); fi
  log=$out/log.txt
  wall=$seconds
  [ "$cpu_seconds" -gt 0 ] && wall=$((cpu_seconds * 100))
  start=$(date +%s)
  "$build/tests/fuzz/fuzz_$h" "$corpus" "$src/tests/fuzz/seeds/$h" -dict="$src/tests/fuzz/$h.dict" \
    -max_total_time="$wall" -timeout=30 -rss_limit_mb=2048 -max_len=16384 \
    -artifact_prefix="$out/" -print_final_stats=1 >"$log" 2>&1 &
  pid=$!
  cpu=0
  if [ "$cpu_seconds" -gt 0 ]; then
    tick=$(getconf CLK_TCK)
    # fields 14 and 15 of /proc/PID/stat are user and system time in clock ticks; the command
    # name (field 2) has no spaces here
    while kill -0 "$pid" 2>/dev/null; do
      cpu=$(awk -v t="$tick" '{print int(($14 + $15) / t)}' "/proc/$pid/stat" 2>/dev/null || echo 0)
      if [ "$cpu" -ge "$cpu_seconds" ]; then kill -INT "$pid"; break; fi
      sleep 5
    done
  fi
  rc=0
  wait "$pid" || rc=$?
  # 72 is libFuzzer's exit code after SIGINT: the CPU budget ran out, not a finding
  if [ $rc -eq 0 ] || { [ "$cpu_seconds" -gt 0 ] && [ $rc -eq 72 ]; }; then
    echo "fuzz $h: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') runs in" \
         "$(( $(date +%s) - start )) s wall$([ "$cpu_seconds" -gt 0 ] && echo ", $cpu s CPU")," \
         "$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1), corpus $(ls "$corpus" | wc -l), no crash"
  else
    echo "fuzz $h: FAILED (exit $rc), see $log:"; grep -E "ERROR|SUMMARY|runtime error" "$log" | head -5
    status=1
  fi
  [ $smoke -eq 1 ] && rm -rf "$corpus"
done
exit $status
