#!/usr/bin/env bash
# Per-frame cost of the analytic superposition against the deal.II solve of the same load at
# matched accuracy (issue 6). One uniform patch, a = 0.01 m, F = 10 N, on the axis below it:
# the FEM at the mesh that reaches ~1 % (cells a/2, verification/fem_convergence) and at ~3 %
# (cells a); the analytic patch kernel (exact to 1e-9) and the point kernel on the same points,
# in two depth bands: near (0.25a-3a, inside the FEM check band) and deep (5a-10a).
# FEM per frame = assemble + solve (the matrix and AMG are built once per mesh, like a run with
# many frames); its setup is listed apart. Analytic time = (time for 200 repetitions of the 40
# points - time for one) / 199, so process start-up cancels.
#   verification/benchmarks/analytic_vs_fem.sh [build-dir]
set -euo pipefail
build=${1:-build}
exe=$build/core/depostress
fem=$build/fem_reference/depostress-fem
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "x,y,fx,fy,fz,a" >"$tmp/loads.csv"
echo "0,0,0,0,10,0.01" >>"$tmp/loads.csv"

points() {  # z0 z1 repetitions -> points.csv
  /usr/bin/python3 - "$1" "$2" "$3" >"$tmp/points.csv" <<'PY'
import sys
z0, z1, reps = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
print("x,y,z")
for _ in range(reps):
    for k in range(40):
        print(f"0,0,{z0 + (z1 - z0) * k / 39}")
PY
}
calc() { awk "BEGIN { print $1 }"; }
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N); calc "$t1 - $t0"; }
analytic_ms() {  # kernel z0 z1 [tolerance] -> ms per 40 points
  local tol=${4:-1e-9}
  points "$2" "$3" 1
  local one; one=$(seconds "$exe" stress --loads "$tmp/loads.csv" --points "$tmp/points.csv" --kernel "$1" --tolerance "$tol" -o "$tmp/o.csv")
  points "$2" "$3" 200
  local many; many=$(seconds "$exe" stress --loads "$tmp/loads.csv" --points "$tmp/points.csv" --kernel "$1" --tolerance "$tol" -o "$tmp/o.csv")
  calc "($many - $one) / 199 * 1000"
}
fem_row() {  # cell size -> "dofs setup per_frame"
  "$fem" single-patch --radius 0.01 --force 10 --refinements 8 --cell-size "$1" -o "$tmp/f.csv" >"$tmp/f.log"
  local dofs setup asm solve
  dofs=$(grep -o '[0-9]* DoFs' "$tmp/f.log" | cut -d' ' -f1)
  setup=$(grep -o 'setup [0-9.e+-]*' "$tmp/f.log" | cut -d' ' -f2)
  asm=$(grep -o 'assemble [0-9.e+-]*' "$tmp/f.log" | cut -d' ' -f2)
  solve=$(grep -o 'solve [0-9.e+-]*' "$tmp/f.log" | tail -1 | cut -d' ' -f2)
  echo "$dofs $setup $(calc "$asm + $solve")"
}

read -r d1 s1 f1 <<<"$(fem_row 0.01)"
read -r d2 s2 f2 <<<"$(fem_row 0.005)"
near_patch=$(analytic_ms patch 0.0025 0.03)
deep_patch=$(analytic_ms patch 0.05 0.1)
near_point=$(analytic_ms point 0.0025 0.03)
deep_point=$(analytic_ms point 0.05 0.1)
printf '| path | accuracy on the axis | per frame | setup once | FEM / analytic |\n|---|---|---|---|---|\n'
printf '| FEM Q2, cells a (%s DoFs) | 3e-2 | %.2f s | %.1f s | 1 |\n' "$d1" "$f1" "$s1"
printf '| FEM Q2, cells a/2 (%s DoFs) | 9e-3 | %.2f s | %.1f s | 1 |\n' "$d2" "$f2" "$s2"
printf '| patch kernel, 40 points at 0.25a-3a | 1e-9 | %.3f ms | - | %.0f (vs cells a/2) |\n' "$near_patch" "$(calc "$f2 * 1000 / $near_patch")"
printf '| patch kernel, 40 points at 5a-10a | 1e-9 | %.3f ms | - | %.0f |\n' "$deep_patch" "$(calc "$f2 * 1000 / $deep_patch")"
printf '| point kernel, 40 points at 0.25a-3a | 1e2 to 0.3 (singular idealization) | %.4f ms | - | - |\n' "$near_point"
printf '| point kernel, 40 points at 5a-10a | 5e-2 to 1.3e-2 | %.4f ms | - | %.0f (at its own accuracy) |\n' "$deep_point" "$(calc "$f2 * 1000 / $deep_point")"
