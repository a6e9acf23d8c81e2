#!/usr/bin/env bash
# Where a particle-step's time goes at 2 000 and at 100 000 particles (issue 23, target 1), and
# how much of the difference is more work per particle (a wider pile has more candidates and
# contacts per particle) and how much is each unit of work costing more (the state out of cache).
# `perf record -e cpu-clock` (this VM has no hardware counters) over the timed window only
# (depostress_bench_scale's BENCH_WINDOW_MARKS), the passes grouped by the work they scale with:
#   candidates  list_touching (the distance test over every pair candidate, every evaluation)
#   contacts    pair_contacts, the reduction of their loads (walk_entries), scatter_bonds
#   particles   phi_update, spin_update, body loads, kinetic energy, drift (per particle, every
#               evaluation or step)
#   rebuilds    NeighborList::build, ContactHistory::rebuild (per particle, per rebuild)
# Each group's share of the CPU samples times the row's CPU ns per particle-step (the run
# without perf, fastest of ROUNDS) gives its ns per particle-step; divided by its work per
# particle-step (candidates x evaluations per step, ...), its ns per unit of work.
#   verification/benchmarks/bench_scale_passes.sh [build-dir]   (T0, T1: the window; N_SMALL, N_LARGE)
set -euo pipefail
build=${1:-build}
exe=$build/verification/benchmarks/depostress_bench_scale
t0=${T0:-0.3} t1=${T1:-0.4} small=${N_SMALL:-2000} large=${N_LARGE:-100000} rounds=${ROUNDS:-3}
if ! perf record -q -e cpu-clock -o /dev/null true 2>/dev/null; then
  echo "bench_scale_passes: perf record -e cpu-clock does not run here (skipped)"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1
echo "Passes of a particle-step, one thread, window $t0-$t1 s; $(date -u '+%Y-%m-%d %H:%M UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg); command: $0 $build"
# Times without perf: rows taking turns, the fastest CPU figure of each.
for _ in $(seq "$rounds"); do
  for n in "$small" "$large"; do "$exe" "$n" 1 "$t0" "$t1" >> "$tmp/rows.$n"; done
done
# Samples: the small run repeated (its window is short), the large once.
for n in "$small" "$large"; do
  reps=$((n < 20000 ? 12 : 1))
  BENCH_WINDOW_MARKS=1 perf record -q -k CLOCK_MONOTONIC -e cpu-clock -F 4000 -o "$tmp/perf.$n" -- \
    bash -c "for i in \$(seq $reps); do '$exe' $n 1 $t0 $t1; done" 2> "$tmp/marks.$n" > /dev/null
  windows=$(sed -n 's/^window //p' "$tmp/marks.$n" | paste -sd' ')
  perf report -i "$tmp/perf.$n" --time "$windows" --stdio --no-children --sort symbol -g none --percent-limit 0 2>/dev/null |
    tee "$tmp/symbols.$n" |
    awk '/%/ && $2 ~ /^\[/ { p = $1; sub(/%/, "", p); $1 = ""; $2 = ""; g = "other"
      if ($0 ~ /list_touching/) g = "candidates"
      else if ($0 ~ /pair_contacts|walk_entries|scatter_bonds|add_rows/) g = "contacts"
      else if ($0 ~ /NeighborList::build|ContactHistory::rebuild/) g = "rebuilds"
      else if ($0 ~ /phi_update|spin_update|body_loads|add_body_lanes|kinetic_energy|NeighborList::drift|wall_contacts|add_body/) g = "particles"
      s[g] += p }
      END { for (g in s) print g, s[g] }' > "$tmp/share.$n"
done
# Row columns (awk -F'|'): 6 steps, 7 builds, 8 CPU ns per particle-step, 12 evaluations per step,
# 13 candidates per particle, 14 pair contacts per particle.
best() { sort -t'|' -k8,8g "$tmp/rows.$1" | head -1; }
echo
echo "| pass group | work unit | work per particle-step, $small | work per particle-step, $large | ns per particle-step, $small | ns per particle-step, $large | ns per unit, $small | ns per unit, $large | unit cost ratio |"
echo "|---|---|---|---|---|---|---|---|---|"
awk -F'|' -v small="$small" -v large="$large" -v rs="$(best "$small")" -v rl="$(best "$large")" \
    -v ss="$(cat "$tmp/share.$small" | paste -sd';')" -v sl="$(cat "$tmp/share.$large" | paste -sd';')" '
  function parse(row, arr) { split(row, arr, "|") }
  function shares(str, arr,   n, i, kv, parts) { n = split(str, parts, ";"); for (i = 1; i <= n; ++i) { split(parts[i], kv, " "); arr[kv[1]] = kv[2] / 100 } }
  BEGIN {
    parse(rs, a); parse(rl, b); shares(ss, sa); shares(sl, sb)
    # work per particle-step of each group
    wa["candidates"] = a[13] * a[12]; wb["candidates"] = b[13] * b[12]
    wa["contacts"] = a[14] * a[12];   wb["contacts"] = b[14] * b[12]
    wa["particles"] = a[12];          wb["particles"] = b[12]
    wa["rebuilds"] = a[7] / a[6];     wb["rebuilds"] = b[7] / b[6]
    wa["other"] = 1;                  wb["other"] = 1
    unit["candidates"] = "candidate x evaluation"; unit["contacts"] = "touching pair x evaluation"
    unit["particles"] = "particle x evaluation"; unit["rebuilds"] = "particle x rebuild"; unit["other"] = "particle-step"
    split("candidates contacts particles rebuilds other", order, " ")
    ta = a[8] + 0; tb = b[8] + 0; same_cost = 0
    for (o = 1; o <= 5; ++o) {
      g = order[o]; na = sa[g] * ta; nb = sb[g] * tb
      ua = na / wa[g]; ub = nb / wb[g]; same_cost += ua * wb[g]
      printf "| %s | %s | %.3f | %.3f | %.1f | %.1f | %.2f | %.2f | %.2f |\n", g, unit[g], wa[g], wb[g], na, nb, ua, ub, ub / ua
    }
    printf "| all | particle-step | | | %.1f | %.1f | | | |\n", ta, tb
    printf "\n%s / %s particles, CPU ns per particle-step: %.2f (the issue'"'"'s ratio) = %.2f (more work per particle: the %s-particle run'"'"'s work priced at the %s-particle unit costs) x %.2f (the same work costing more: the fair ratio)\n",
      large, small, tb / ta, same_cost / ta, large, small, tb / same_cost
  }'
# The functions behind the groups, with their shares of the window's samples. Serial at any
# thread count (Amdahl's serial sections): NeighborList::build outside its sweep lambda (cell
# binning, the rows' counting sort, the wall list) and ContactHistory::rebuild.
for n in "$small" "$large"; do
  echo
  echo "$n particles, the window's CPU samples by function (top 14):"
  awk '/%/ && $2 ~ /^\[/ { line = $0; sub(/^ */, "", line); sub(/\(std::vector.*\)::\{lambda\(int\)#2\}::operator\(\)/, " sweep lambda", line); sub(/<depostress::ContactLaws.*/, "<laws>", line); sub(/\(std::vector.*/, "", line); print "    " substr(line, 1, 110) }' "$tmp/symbols.$n" | head -14
done
