#!/usr/bin/env bash
# Regenerates a golden replay's run file and its text summary (tests/golden/README.md), after an
# intended change of what the run writes. Usage, from the source tree's root:
#   tests/golden/regenerate.sh small|layer_fft [BUILD_DIR]
set -euo pipefail
stem=$1 build=${2:-build}
[ -f "tests/golden/$stem.toml" ] || { echo "error: tests/golden/$stem.toml:0: (input): no such golden scene"; exit 2; }
cmake --build "$build" --target depostress golden_summary >/dev/null
out="$build/golden/$stem"
"$build/core/depostress" run "tests/golden/$stem.toml" -o "$out" --overwrite -q > /dev/null
cp "$out/run.h5" "tests/golden/${stem}_run.h5"
"$build/tests/golden_summary" "tests/golden/${stem}_run.h5" > "tests/golden/${stem}_run.txt"
rm -rf "$out"
echo "tests/golden/${stem}_run.h5 and ${stem}_run.txt regenerated; git diff tests/golden/${stem}_run.txt shows what changed"
