#!/usr/bin/env bash
# End-to-end table of `depostress run` (issues 6, 23): the paper scene with and without stresses
# on one and two threads, the O(N) check (time per particle-step at 2 000, 100 000 and 1 000 000
# particles, same stream density, one thread; 100 000 also on two threads, with the serial
# fraction of a step by Amdahl's law), and the 10^6-particle scene (verification/benchmarks/
# scenes/stream_1e6.toml, 0.2 s, whole pipeline).
# Wall time split DEM / stress / output, the process's CPU time, accepted steps, force evaluations
# per step (= fixed-point iterations), ns per particle-step (DEM wall time; and CPU time of the
# whole process, which moves less with the machine's load), peak memory (/usr/bin/time).
#   verification/benchmarks/bench_pipeline.sh [build-dir] [--quick]
# --quick skips the 100 000 and 1 000 000-particle runs. ROUNDS=n (default 1) runs every row n
# times, the rows taking turns, and keeps each row's fastest DEM time (this VM's speed drifts).
set -euo pipefail
build=${1:-build}
quick=${2:-}
rounds=${ROUNDS:-1}
here=$(cd "$(dirname "$0")/../.." && pwd)
exe=$build/core/depostress
scene=$here/paper_figures/scenes/zohdi2016.toml
big=$here/verification/benchmarks/scenes/stream_1e6.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One run: label, particles, threads, scene, then depostress run arguments; appends its row to
# $tmp/rows.<label-index> unless an earlier round was faster.
row() {
  local idx=$1 label=$2 n=$3 threads=$4 file=$5
  shift 5
  OMP_NUM_THREADS=$threads /usr/bin/time -f 'PEAK_KB %M CPU_S %U %S' "$exe" run "$file" -q -o "$tmp/run" "$@" \
    >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
  awk -v label="$label" -v n="$n" -v threads="$threads" '
    /steps          :/ { steps = $3; evals = $7 }
    /wall time/ { line = $0
                  match(line, /wall time *: [0-9.e+-]+/); wall = substr(line, RSTART, RLENGTH); sub(/.*: /, "", wall)
                  match(line, /DEM [0-9.e+-]+/); dem = substr(line, RSTART + 4, RLENGTH - 4)
                  match(line, /stress [0-9.e+-]+/); stress = substr(line, RSTART + 7, RLENGTH - 7)
                  match(line, /output [0-9.e+-]+/); out = substr(line, RSTART + 7, RLENGTH - 7) }
    /PEAK_KB/ { peak = $2 / 1024; cpu = $4 + $5 }  # PEAK_KB kB CPU_S user sys
    END {
      printf "%.6f|| %s | %d | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %d | %.2f | %.1f | %.1f | %.0f | %.0f |\n",
        dem, label, n, threads, wall, dem, stress, out, cpu, steps, evals / steps, dem / (n * steps) * 1e9,
        cpu / (n * steps) * 1e9, peak, peak * 1024 * 1024 / n
    }' "$tmp/log" >"$tmp/new"
  if [ ! -f "$tmp/rows.$idx" ] || awk -F'\\|\\|' 'NR == FNR { a = $1; next } { exit !($1 < a) }' "$tmp/rows.$idx" "$tmp/new"; then
    mv "$tmp/new" "$tmp/rows.$idx"
  fi
  rm -rf "$tmp/run"
}

# O(N): the same stream, its cylinder widened by sqrt(k) for k x the particles (same density),
# 0.6 s (the first landings), no particle output so only the DEM scales.
scale=(--no-stress --set simulation.duration=0.6 --set output.frame_interval=0.3 --set output.particles=false)
widen() {  # particles -> the --set arguments of the widened stream
  local r
  r=$(awk -v n="$1" 'BEGIN { printf "%.9f", 0.45 * sqrt(n / 2000) }')
  echo "--set sources[0].count=$1 --set sources[0].cylinder_radius=$r --set sources[0].max_attempts=$((500 * $1))"
}

echo "depostress end-to-end, $(date -u +%Y-%m-%d), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -1)," \
  "load average $(cut -d' ' -f1-3 /proc/loadavg), $rounds round(s), command: $0 $build $quick"
echo
for round in $(seq "$rounds"); do
  row 1 "paper scene, full pipeline (101 frames, 2 planes 121^2, line, volume)" 2000 1 "$scene"
  row 2 "paper scene, full pipeline" 2000 2 "$scene"
  row 3 "paper scene, --no-stress" 2000 1 "$scene" --no-stress
  row 4 "O(N) reference, 0.6 s" 2000 1 "$scene" "${scale[@]}"
  if [ "$quick" != "--quick" ]; then
    # shellcheck disable=SC2046
    row 5 "O(N) 50x, 0.6 s" 100000 1 "$scene" "${scale[@]}" $(widen 100000)
    # shellcheck disable=SC2046
    row 6 "O(N) 50x, 0.6 s" 100000 2 "$scene" "${scale[@]}" $(widen 100000)
    # shellcheck disable=SC2046
    row 7 "O(N) 500x, 0.6 s" 1000000 1 "$scene" "${scale[@]}" $(widen 1000000)
    row 8 "10^6 scene (stream_1e6.toml), 0.2 s, full pipeline (5 frames, 2 planes 121^2, line, volume)" 1000000 2 "$big"
    # Issue 23 target 3: the stress worker beside the DEM at 100 000 particles (two threads).
    # shellcheck disable=SC2046
    row 9 "100 000, 0.6 s, full pipeline (31 frames)" 100000 2 "$scene" --set simulation.duration=0.6 \
      --set output.particles=false $(widen 100000)
  fi
done
echo "| run | particles | threads | wall [s] | DEM [s] | stress [s] | output [s] | CPU [s] | steps | evals/step | ns per particle-step (DEM wall) | ns per particle-step (CPU) | peak RSS [MB] | peak RSS per particle [B] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for f in "$tmp"/rows.*; do sed 's/^[^|]*||/|/' "$f"; done
dem_of() { cut -d'|' -f1 "$tmp/rows.$1"; }
if [ -f "$tmp/rows.5" ] && [ -f "$tmp/rows.6" ]; then
  awk -v t1="$(dem_of 5)" -v t2="$(dem_of 6)" 'BEGIN {
    s = t1 / t2; f = 2 / s - 1
    printf "\n100 000 particles, DEM: 1 thread %.2f s, 2 threads %.2f s: speed-up %.2f, serial fraction of a step (Amdahl, 2 / S - 1) %.2f\n", t1, t2, s, f }'
fi
if [ -f "$tmp/rows.6" ] && [ -f "$tmp/rows.9" ]; then
  awk -F'|' 'NR == FNR { alone = $6; next } { printf "100 000 particles, two threads: whole pipeline %.2f s against the DEM alone (--no-stress) %.2f s (%.2f x); stress on the worker %.2f s = %.2f x its run'"'"'s DEM time\n", $6, alone, $6 / alone, $8, $8 / $7 }' \
    "$tmp/rows.6" "$tmp/rows.9"
fi
if [ -f "$tmp/rows.1" ] && [ -f "$tmp/rows.3" ]; then
  awk -F'|' 'NR == FNR { wall = $6; cpu = $10; next } { printf "paper scene, one thread: whole pipeline / --no-stress = %.2f (wall), %.2f (CPU)\n", $6 / wall, $10 / cpu }' \
    "$tmp/rows.3" "$tmp/rows.1"
fi
if [ -f "$tmp/rows.4" ]; then
  for k in 5 7; do
    [ -f "$tmp/rows.$k" ] || continue
    awk -F'|' -v k="$k" 'NR == FNR { ref = $13; next } { printf "ns per particle-step, one thread, row %d / 2 000: %.2f (DEM wall), ", k, $13 / ref }' \
      "$tmp/rows.4" "$tmp/rows.$k"
    awk -F'|' 'NR == FNR { ref = $14; next } { printf "%.2f (CPU)\n", $14 / ref }' "$tmp/rows.4" "$tmp/rows.$k"
  done
fi
