#!/usr/bin/env bash
# Issue 14 speed targets, end to end: the paper scene with substrate.model = "halfspace" and
# "layer" (bonded, H = 0.5 m; both with the volume metric (24), 2 planes 121^2, the axis line),
# each run 3 times, the minimum wall time kept (scene_bench.sh).
#   verification/benchmarks/bench_layer.sh [build-dir] [extra depostress run arguments]
set -euo pipefail
build=${1:-build}
shift || true
source "$(dirname "$0")/scene_bench.sh"  # here, exe, tmp; min_of_three
scene=$here/paper_figures/scenes/zohdi2016.toml
echo "| substrate.model | wall [s] (min of 3) | stress [s] (same run) | all walls [s] |"
echo "|---|---|---|---|"
for model in halfspace layer; do
  min_of_three "$scene" --set substrate.model=$model "$@" || exit 1
  echo "| $model | $best | $stress |$all |"
done
"$build"/verification/benchmarks/depostress_bench_layer
