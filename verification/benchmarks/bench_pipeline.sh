#!/usr/bin/env bash
# End-to-end table of `depostress run` (issue 6): the paper scene with and without stresses, and
# the O(N) check (time per particle-step at 2 000 and 100 000 particles, same stream density).
# Wall time split DEM / stress / output, accepted steps, force evaluations per step (= fixed-point
# iterations), particle-steps/s, force evaluations/s, peak memory (/usr/bin/time).
#   verification/benchmarks/bench_pipeline.sh [build-dir] [--quick]
# --quick skips the 100 000-particle run (about 3 minutes on the reference VM).
set -euo pipefail
build=${1:-build}
quick=${2:-}
here=$(cd "$(dirname "$0")/../.." && pwd)
exe=$build/core/depostress
scene=$here/paper_figures/scenes/zohdi2016.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

row() {  # label, particles, then depostress run arguments
  local label=$1 n=$2
  shift 2
  /usr/bin/time -f 'PEAK_KB %M' "$exe" run "$scene" -q -o "$tmp/run" "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
  awk -v label="$label" -v n="$n" '
    /steps          :/ { steps = $3; evals = $7 }
    /wall time/ { line = $0
                  match(line, /wall time *: [0-9.e+-]+/); wall = substr(line, RSTART, RLENGTH); sub(/.*: /, "", wall)
                  match(line, /DEM [0-9.e+-]+/); dem = substr(line, RSTART + 4, RLENGTH - 4)
                  match(line, /stress [0-9.e+-]+/); stress = substr(line, RSTART + 7, RLENGTH - 7)
                  match(line, /output [0-9.e+-]+/); out = substr(line, RSTART + 7, RLENGTH - 7) }
    /PEAK_KB/ { peak = $2 / 1024 }
    END {
      printf "| %s | %d | %.2f | %.2f | %.2f | %.2f | %d | %.2f | %.3g | %.3g | %.3g | %.0f |\n",
        label, n, wall, dem, stress, out, steps, evals / steps, n * steps / dem, evals / dem, dem / (n * steps) * 1e9, peak
    }' "$tmp/log"
  rm -rf "$tmp/run"
}

echo "depostress end-to-end, $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
echo "| run | particles | wall [s] | DEM [s] | stress [s] | output [s] | steps | evals/step | particle-steps/s | evals/s | ns per particle-step | peak RSS [MB] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
row "paper scene, full pipeline (101 frames, 2 planes 121^2, line, volume)" 2000
row "paper scene, --no-stress" 2000 --no-stress
# O(N): the same stream, its cylinder widened by sqrt(50) for 50x the particles (same density),
# 0.6 s (the first landings), no particle output so only the DEM scales.
scale=(--no-stress --set simulation.duration=0.6 --set output.frame_interval=0.3 --set output.particles=false)
row "O(N) reference, 0.6 s" 2000 "${scale[@]}"
if [ "$quick" != "--quick" ]; then
  row "O(N) 50x, 0.6 s" 100000 "${scale[@]}" --set sources[0].count=100000 --set sources[0].cylinder_radius=3.181980515 \
    --set sources[0].max_attempts=50000000
fi
