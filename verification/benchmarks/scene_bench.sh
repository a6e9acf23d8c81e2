# Sourced by bench_layer.sh and bench_stack.sh after they set `build` (the build folder): sets
# `here` (the source tree), `exe` (its depostress) and `tmp` (a scratch folder removed at exit),
# and defines min_of_three: one scene's `depostress run`, 3 times, the minimum wall time kept (the
# machine is shared: timings are noisy).
#   min_of_three SCENE [depostress run arguments]
# sets `best` (wall [s]), `dem` and `stress` (the DEM and stress seconds of that same run) and
# `all` (every run's wall time); a run that fails prints its log and returns 1.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
exe=$build/core/depostress
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

min_of_three() {
  local scene=$1 rep w d s
  shift
  best="" dem="" stress="" all=""
  for rep in 1 2 3; do
    "$exe" run "$scene" -q -o "$tmp/run" --overwrite "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log"; return 1; }
    w=$(sed -n 's/.*wall time *: \([0-9.e+-]*\) s.*/\1/p' "$tmp/log")
    d=$(sed -n 's/.*(DEM \([0-9.e+-]*\) s.*/\1/p' "$tmp/log")
    s=$(sed -n 's/.* stress \([0-9.e+-]*\) s.*/\1/p' "$tmp/log")
    all="$all $w"
    if [ -z "$best" ] || awk -v a="$w" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$w dem=$d stress=$s; fi
  done
}
