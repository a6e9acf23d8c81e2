#!/usr/bin/env bash
# Issue 22 speed targets, end to end: the coated paper scene (paper_figures/scenes/
# zohdi2016_coated.toml: three layers over a half-space) against the same scene on the
# half-space of its base material (the layers and base keys dropped), one thread, each run 3
# times, the minimum wall time kept (scene_bench.sh); then the kernels
# (depostress_bench_stack: the 256^2 plane with 2000 loads, lines and probes per load and point).
#   verification/benchmarks/bench_stack.sh [build-dir] [extra depostress run arguments]
set -euo pipefail
build=${1:-build}
shift || true
source "$(dirname "$0")/scene_bench.sh"  # here, exe, tmp; min_of_three
coated=$here/paper_figures/scenes/zohdi2016_coated.toml
# The half-space twin: [[substrate.layers]] tables and base* keys removed, model = "halfspace".
awk '
  /^\[\[substrate\.layers\]\]/ { skip = 1; next }
  /^\[/ { skip = 0 }
  skip { next }
  /^base(_youngs|_poisson)? *=/ { next }
  /^model *= *"layered"/ { print "model = \"halfspace\""; print "youngs = 20.0e9"; print "poisson = 0.3"; next }
  { print }' "$coated" > "$tmp/halfspace.toml"
echo "| scene (2000 particles, 2 s, 101 frames, 1 thread) | wall [s] (min of 3) | DEM [s] | stress [s] (same run) | all walls [s] |"
echo "|---|---|---|---|---|"
for scene in "$tmp/halfspace.toml" "$coated"; do
  min_of_three "$scene" --threads 1 "$@" || exit 1
  echo "| $(basename "$scene" .toml) | $best | $dem | $stress |$all |"
done
"$build"/verification/benchmarks/depostress_bench_stack
