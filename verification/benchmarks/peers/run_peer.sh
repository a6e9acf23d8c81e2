#!/usr/bin/env bash
# Runs the peer comparison on this machine: depostress (DEM only, and the whole pipeline) and
# LAMMPS on the same initial stream. Needs `apt-get install lammps` (binary lmp) and a build.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
work=${1:-/tmp/depostress_peer}
mkdir -p "$work"
exe="$root/build/core/depostress"
scene="$root/paper_figures/scenes/zohdi2016.toml"
t0=$(date +%s.%N); "$exe" run "$scene" -o "$work/dem" --no-stress -q > "$work/dem.txt"; t1=$(date +%s.%N)
"$exe" run "$scene" -o "$work/full" -q > "$work/full.txt"; t2=$(date +%s.%N)
/usr/bin/python3 "$root/verification/benchmarks/peers/make_lammps_data.py" "$work/dem/run.h5" "$work/stream.data" >/dev/null
cp "$root/verification/benchmarks/peers/in.stream" "$work/"
(cd "$work" && t3=$(date +%s.%N) && lmp -in in.stream -log lammps.log -screen none && t4=$(date +%s.%N) && \
  echo "lammps $(echo "$t4 - $t3" | bc)") > "$work/lmp_time.txt"
lmp_s=$(awk '{print $2}' "$work/lmp_time.txt")
dem_s=$(echo "$t1 - $t0" | bc); full_s=$(echo "$t2 - $t1" | bc)
printf "%-32s %8s %10s\n" "run" "wall [s]" "/ LAMMPS"
printf "%-32s %8.2f %10.2f\n" "LAMMPS gran/hooke/history" "$lmp_s" 1
printf "%-32s %8.2f %10.2f\n" "depostress --no-stress (DEM)" "$dem_s" "$(echo "$dem_s / $lmp_s" | bc -l)"
printf "%-32s %8.2f %10.2f\n" "depostress full pipeline" "$full_s" "$(echo "$full_s / $lmp_s" | bc -l)"
grep -E "Loop time" "$work/lammps.log" || true
