#!/usr/bin/env bash
# FEM reference cost at about 1e5 and 1e6 DoFs (issue 5): one patch on a 20a x 10a block meshed
# with uniform Q2 cells (no local refinement, so the DoF count is set by --base-cells alone),
# on 1 and 2 MPI ranks. Prints DoFs, setup (mesh + matrix + AMG), per-frame solve, CG iterations
# and peak memory per rank. Usage: verification/benchmarks/fem_dofs.sh [build-dir]
set -euo pipefail
build=${1:-build}
exe=$build/fem_reference/depostress-fem
mpi="mpirun --allow-run-as-root --oversubscribe"
printf '| ranks | base cells | DoFs | setup [s] | (mesh+matrix) | solve/frame [s] | CG its | peak RSS/rank [MB] |\n|---|---|---|---|---|---|---|---|\n'
for cells in 19 44; do
  for np in 1 2; do
    log=$(mktemp)
    /usr/bin/time -f 'RSS %M' $mpi -np $np /usr/bin/time -f 'RSS %M' "$exe" single-patch --radius 0.01 --force 10 \
      --refinements 0 --base-cells $cells --points 10 -o /tmp/fem_dofs.csv >"$log" 2>&1 || { cat "$log"; exit 1; }
    dofs=$(grep -o '[0-9]* DoFs' "$log" | cut -d' ' -f1)
    setup=$(grep -o 'setup [0-9.e+-]*' "$log" | cut -d' ' -f2)
    matrix=$(grep -o 'mesh + matrix [0-9.e+-]*' "$log" | awk '{print $4}')
    solve=$(grep -o 'solve [0-9.e+-]*' "$log" | tail -1 | cut -d' ' -f2)
    its=$(grep -o 'CG iterations  : [0-9]*' "$log" | awk '{print $4}')
    rss=$(grep '^RSS' "$log" | head -n $np | awk '{m = $2 > m ? $2 : m} END {printf "%.0f", m / 1024}')
    printf '| %d | %d | %d | %.1f | %.1f | %.2f | %d | %s |\n' $np $cells $dofs $setup $matrix $solve $its $rss
    rm -f "$log"
  done
done
