#!/usr/bin/env bash
# The bytes a particle-step moves (issue 23, target 1), at 2 000 and at 100 000 particles, one
# thread: this VM exposes no hardware counters (`perf stat -e cache-misses` is "not supported"),
# so callgrind simulates the caches over depostress_bench_scale's window only
# (--instr-atstart=no): L1d 48 KiB 12-way, the 1 MiB L2 as the last level, 64 B lines. Per
# particle-step: instructions, data reads and writes, L1d misses (lines from L2) and last-level
# misses (lines from beyond the 1 MiB L2: memory or a shared L3), the latter also in bytes.
# Counts do not depend on the machine's load; valgrind runs the AVX2 clones, not AVX-512.
# Slow (~50x): the 100 000-particle window is 0.3-0.31 s (40 steps) unless T1_LARGE says otherwise.
#   verification/benchmarks/bench_scale_bytes.sh [build-dir]
set -euo pipefail
build=${1:-build}
exe=$build/verification/benchmarks/depostress_bench_scale
if ! command -v valgrind >/dev/null || ! command -v callgrind_annotate >/dev/null; then
  echo "bench_scale_bytes: valgrind is not installed (skipped)"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1
echo "Simulated caches per particle-step (callgrind, L1d 48 KiB, LL = the 1 MiB L2), one thread; $(date -u '+%Y-%m-%d %H:%M UTC'); command: $0 $build"
echo
echo "| particles | window | steps | instructions | data reads | data writes | L1d misses | misses beyond L2 | bytes from beyond L2 |"
echo "|---|---|---|---|---|---|---|---|---|"
for spec in "2000 ${T0:-0.3} ${T1:-0.4}" "100000 ${T0:-0.3} ${T1_LARGE:-0.31}"; do
  set -- $spec
  valgrind --tool=callgrind --instr-atstart=no --cache-sim=yes --D1=49152,12,64 --LL=1048576,16,64 \
    --callgrind-out-file="$tmp/cg.out" "$exe" "$1" 1 "$2" "$3" > "$tmp/row" 2> "$tmp/err"
  steps=$(awk -F'|' '{ print $6 + 0 }' "$tmp/row")
  callgrind_annotate "$tmp/cg.out" 2>/dev/null | awk -v n="$1" -v steps="$steps" -v w="$2-$3 s" '
    /^Events recorded:/ { for (i = 3; i <= NF; ++i) name[i - 2] = $i; k = NF - 2 }
    /PROGRAM TOTALS/ { m = 0  # counts, each followed by its "(100.0%)"
      for (i = 1; i <= NF && m < k; ++i) if ($i ~ /^[0-9,]+$/) { v = $i; gsub(/,/, "", v); c[name[++m]] = v } }
    END { ps = n * steps
      printf "| %d | %s | %d | %.0f | %.0f | %.0f | %.1f | %.2f | %.0f |\n", n, w, steps, c["Ir"] / ps, c["Dr"] / ps, c["Dw"] / ps,
        (c["D1mr"] + c["D1mw"]) / ps, (c["DLmr"] + c["DLmw"]) / ps, 64 * (c["DLmr"] + c["DLmw"]) / ps }'
done
