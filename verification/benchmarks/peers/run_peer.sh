#!/usr/bin/env bash
# Runs the peer comparison on this machine, one thread each: depostress (DEM only, and the whole
# pipeline) and LAMMPS on the same initial stream, the paper scene (2 000 particles, 2 s) and its
# stream widened to 100 000 particles at the same density (0.6 s, DEM only; PEER_LARGE=0 skips it).
# Needs `apt-get install lammps` (binary lmp) and a build.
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
work=$(cd "$work" && pwd)  # absolute: the LAMMPS runs cd there
export OMP_NUM_THREADS=1  # like for like: LAMMPS runs as one serial process
calc() { awk "BEGIN { print $1 }"; }
exe="$build/core/depostress"
scene="$root/paper_figures/scenes/zohdi2016.toml"
# The LAMMPS deck starts the stream at rest (its data file carries positions only): so does
# depostress here, whatever initial velocity the paper scene uses.
at_rest=(--set "sources[0].velocity=[0.0, 0.0, 0.0]")
large=(--set sources[0].count=100000 --set sources[0].cylinder_radius=3.181980515 --set sources[0].max_attempts=50000000
       --set simulation.duration=0.6 --set output.frame_interval=0.3 --set output.particles=false --no-stress)
# "wall cpu" in seconds of a command whose output goes to the file $1 (cpu = user + sys of the
# process: what other sessions on a shared machine move least; both are kept, wall is the target's).
timed() {
  local log=$1; shift
  /usr/bin/time -f '%e %U %S' -o "$work/time.txt" "$@" > "$log"
  awk '{ printf "%s %.2f\n", $1, $2 + $3 }' "$work/time.txt"
}
# Element-wise minimum of two "wall cpu" pairs.
min() { awk -v a="$1" -v b="$2" 'BEGIN { split(a, x, " "); split(b, y, " "); printf "%s %s\n", (x[1] < y[1] ? x[1] : y[1]), (x[2] < y[2] ? x[2] : y[2]) }'; }
"$exe" run "$scene" "${at_rest[@]}" -o "$work/dem" --overwrite --no-stress -q > "$work/dem.txt"
/usr/bin/python3 "$root/verification/benchmarks/peers/make_lammps_data.py" "$work/dem/run.h5" "$work/stream.data" >/dev/null
cp "$root/verification/benchmarks/peers/in.stream" "$work/"
large_on=${PEER_LARGE:-1}
if [ "$large_on" = 1 ]; then
  # Frame 0 of the widened stream (particles written at frame 0 only: the frame interval is 0.3 s).
  "$exe" run "$scene" "${at_rest[@]}" "${large[@]}" --set output.particles=true --set simulation.duration=0.001 \
    -o "$work/large0" --overwrite -q > /dev/null
  /usr/bin/python3 "$root/verification/benchmarks/peers/make_lammps_data.py" "$work/large0/run.h5" "$work/large.data" >/dev/null
  sed 's/read_data       stream.data/read_data       large.data/' "$work/in.stream" > "$work/in.large"
fi
# This VM's speed drifts by tens of per cent within minutes: the runs take turns, three rounds,
# and each keeps its fastest (the least disturbed) time.
# Like for like: LAMMPS as the deck is (no output), and writing the particle state every 80 steps
# (depostress's 0.02 s frames) as a binary dump.
rounds=${PEER_ROUNDS:-3}
inf="1e9 1e9"
dem_s=$inf bare_s=$inf full_s=$inf lmp_s=$inf lmp_frames_s=$inf big_s=$inf lmp_big_s=$inf
for _ in $(seq "$rounds"); do
  dem_s=$(min "$dem_s" "$(timed "$work/dem.txt" "$exe" run "$scene" "${at_rest[@]}" -o "$work/dem" --overwrite --no-stress -q)")
  lmp_frames_s=$(min "$lmp_frames_s" "$(cd "$work" && timed /dev/null lmp -var frames 1 -in in.stream -log lammps_frames.log -screen none)")
  bare_s=$(min "$bare_s" "$(timed "$work/bare.txt" "$exe" run "$scene" "${at_rest[@]}" -o "$work/bare" --overwrite --no-stress -q --set output.particles=false)")
  lmp_s=$(min "$lmp_s" "$(cd "$work" && timed /dev/null lmp -in in.stream -log lammps.log -screen none)")
  full_s=$(min "$full_s" "$(timed "$work/full.txt" "$exe" run "$scene" "${at_rest[@]}" -o "$work/full" --overwrite -q)")
  if [ "$large_on" = 1 ]; then
    big_s=$(min "$big_s" "$(timed "$work/big.txt" "$exe" run "$scene" "${at_rest[@]}" "${large[@]}" -o "$work/big" --overwrite -q)")
    lmp_big_s=$(min "$lmp_big_s" "$(cd "$work" && timed /dev/null lmp -var steps 2400 -in in.large -log lammps_large.log -screen none)")
  fi
done
echo "fastest of $rounds interleaved rounds, one thread each, $(date -u '+%Y-%m-%d %H:%M UTC'), $(lscpu | sed -n 's/^Model name: *//p' | head -1), load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-70s %8s %10s %8s %10s\n" "run" "wall [s]" "/ LAMMPS" "CPU [s]" "/ LAMMPS"
# One line: label, "wall cpu" of the run, "wall cpu" of its LAMMPS reference.
line() { awk -v l="$1" -v a="$2" -v b="$3" 'BEGIN { split(a, x, " "); split(b, y, " "); printf "%-70s %8.2f %10.2f %8.2f %10.2f\n", l, x[1], x[1] / y[1], x[2], x[2] / y[2] }'; }
line "LAMMPS gran/hooke/history, no output" "$lmp_s" "$lmp_s"
line "LAMMPS, particle dump every 80 steps" "$lmp_frames_s" "$lmp_s"
line "depostress --no-stress, particle frames (vs LAMMPS + dump)" "$dem_s" "$lmp_frames_s"
line "depostress --no-stress, no particle frames" "$bare_s" "$lmp_s"
line "depostress full pipeline (vs LAMMPS DEM, no output)" "$full_s" "$lmp_s"
if [ "$large_on" = 1 ]; then
  line "LAMMPS, 100 000 particles, 0.6 s, no output" "$lmp_big_s" "$lmp_big_s"
  line "depostress --no-stress, 100 000 particles, 0.6 s, no particle frames" "$big_s" "$lmp_big_s"
fi
grep -E "Loop time" "$work/lammps.log" || true
