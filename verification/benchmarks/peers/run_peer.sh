#!/usr/bin/env bash
# Runs the peer comparison on this machine: depostress (DEM only, and the whole pipeline) and
# LAMMPS on the same initial stream. Needs `apt-get install lammps` (binary lmp) and a build.
# Usage: run_peer.sh [work-dir] [build-dir]. Exit 77 (ctest: skipped) when lmp is not installed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
work=${1:-/tmp/depostress_peer}
build=${2:-$root/build}
if ! command -v lmp >/dev/null; then
  echo "run_peer: LAMMPS (lmp) is not installed: apt-get install lammps (skipped)"
  exit 77
fi
mkdir -p "$work"
calc() { awk "BEGIN { print $1 }"; }
exe="$build/core/depostress"
scene="$root/paper_figures/scenes/zohdi2016.toml"
t0=$(date +%s.%N); "$exe" run "$scene" -o "$work/dem" --no-stress -q > "$work/dem.txt"; t1=$(date +%s.%N)
"$exe" run "$scene" -o "$work/full" -q > "$work/full.txt"; t2=$(date +%s.%N)
/usr/bin/python3 "$root/verification/benchmarks/peers/make_lammps_data.py" "$work/dem/run.h5" "$work/stream.data" >/dev/null
cp "$root/verification/benchmarks/peers/in.stream" "$work/"
(cd "$work" && t3=$(date +%s.%N) && lmp -in in.stream -log lammps.log -screen none && t4=$(date +%s.%N) && \
  echo "lammps $(calc "$t4 - $t3")") > "$work/lmp_time.txt"
lmp_s=$(awk '{print $2}' "$work/lmp_time.txt")
dem_s=$(calc "$t1 - $t0"); full_s=$(calc "$t2 - $t1")
printf "%-32s %8s %10s\n" "run" "wall [s]" "/ LAMMPS"
printf "%-32s %8.2f %10.2f\n" "LAMMPS gran/hooke/history" "$lmp_s" 1
printf "%-32s %8.2f %10.2f\n" "depostress --no-stress (DEM)" "$dem_s" "$(calc "$dem_s / $lmp_s")"
printf "%-32s %8.2f %10.2f\n" "depostress full pipeline" "$full_s" "$(calc "$full_s / $lmp_s")"
grep -E "Loop time" "$work/lammps.log" || true
