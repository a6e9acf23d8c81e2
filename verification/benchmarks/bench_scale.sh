#!/usr/bin/env bash
# Per-core O(N) of the DEM (issue 23): depostress_bench_scale at 2 000, 100 000 and 1 000 000
# particles on one thread, 100 000 on two, each timed over the same window of the landing
# stream (0.3-0.4 s: the same stream density and the same phase of the run), rows taking turns
# for ROUNDS rounds (default 2), the fastest CPU time of each kept. Ends with the ratios to the
# 2 000-particle figure and the serial fraction of a step at 100 000 (Amdahl). T0, T1 set
# another window.
# Then where a particle-step's time goes at 2 000 and 100 000 particles (bench_scale_passes.sh,
# perf) and, without --quick, the bytes it moves (bench_scale_bytes.sh, callgrind's caches).
#   verification/benchmarks/bench_scale.sh [build-dir] [--quick]   (--quick: no 10^6 row, no callgrind)
set -euo pipefail
build=${1:-build}
quick=${2:-}
exe=$build/verification/benchmarks/depostress_bench_scale
rounds=${ROUNDS:-2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cases=("2000 1" "100000 1" "100000 2")
[ "$quick" = "--quick" ] || cases+=("1000000 1")
echo "DEM per particle-step, window ${T0:-0.3}-${T1:-0.4} s of the paper stream widened to N at the same density;"
echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -1), load average $(cut -d' ' -f1-3 /proc/loadavg),"
echo "fastest of $rounds round(s); command: $0 $build $quick"
echo
for _ in $(seq "$rounds"); do
  for c in "${cases[@]}"; do
    set -- $c
    line=$("$exe" "$1" "$2" "${T0:-0.3}" "${T1:-0.4}")
    key="$1_$2"
    cpu=$(echo "$line" | awk -F'|' '{ print $8 }')
    if [ ! -f "$tmp/$key" ] || awk -v a="$cpu" -v b="$(awk -F'|' '{ print $8 }' "$tmp/$key")" 'BEGIN { exit !(a < b) }'; then
      echo "$line" > "$tmp/$key"
    fi
  done
done
echo "| particles | threads | window | sweep | steps | neighbour builds | ns per particle-step (CPU) | ns per particle-step (wall) | peak RSS [MB] | peak RSS per particle [B] | evaluations per step | pair candidates per particle | touching pairs per particle | wall contacts per particle | CPU ns per candidate evaluated | load average (1 min) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do set -- $c; cat "$tmp/$1_$2"; done
col() { awk -F'|' -v k="$2" '{ print $k }' "$tmp/$1"; }
echo
for k in 100000_1 1000000_1; do
  [ -f "$tmp/$k" ] || continue
  awk -v a="$(col "$k" 8)" -v b="$(col 2000_1 8)" -v wa="$(col "$k" 9)" -v wb="$(col 2000_1 9)" -v k="${k%_1}" \
    'BEGIN { printf "%s particles / 2 000, one thread: %.2f (CPU), %.2f (wall)\n", k, a / b, wa / wb }'
done
# Amdahl from the CPU-clock figures would hide idle waits: the wall figures of 1 and 2 threads.
awk -v t1="$(col 100000_1 9)" -v t2="$(col 100000_2 9)" 'BEGIN {
  s = t1 / t2; printf "100 000 particles, 2 threads: speed-up %.2f (wall), serial fraction of a step 2 / S - 1 = %.2f\n", s, 2 / s - 1 }'
here=$(dirname "$0")
echo
ROUNDS=$rounds bash "$here/bench_scale_passes.sh" "$build"
if [ "$quick" != "--quick" ]; then
  echo
  bash "$here/bench_scale_bytes.sh" "$build"
fi
