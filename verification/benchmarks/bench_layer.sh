#!/usr/bin/env bash
# Issue 14 speed targets, end to end: the paper scene with substrate.model = "halfspace" and
# "layer" (bonded, H = 0.5 m; both with the volume metric (24), 2 planes 121^2, the axis line),
# each run 3 times, the minimum wall time kept (the machine is shared: timings are noisy).
#   verification/benchmarks/bench_layer.sh [build-dir] [extra depostress run arguments]
set -euo pipefail
build=${1:-build}
shift || true
here=$(cd "$(dirname "$0")/../.." && pwd)
exe=$build/core/depostress
scene=$here/paper_figures/scenes/zohdi2016.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| substrate.model | wall [s] (min of 3) | stress [s] (same run) | all walls [s] |"
echo "|---|---|---|---|"
for model in halfspace layer; do
  best=""; stress=""; all=""
  for rep in 1 2 3; do
    "$exe" run "$scene" -q -o "$tmp/run" --overwrite --set substrate.model=$model "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
    w=$(sed -n 's/.*wall time *: \([0-9.e+-]*\) s.*/\1/p' "$tmp/log")
    s=$(sed -n 's/.* stress \([0-9.e+-]*\) s.*/\1/p' "$tmp/log")
    all="$all $w"
    if [ -z "$best" ] || awk -v a="$w" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$w; stress=$s; fi
  done
  echo "| $model | $best | $stress |$all |"
done
"$build"/verification/benchmarks/depostress_bench_layer
