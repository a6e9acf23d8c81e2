#!/usr/bin/env bash
# The installed package as a user meets it (README "Using depostress as a library"): install the
# build tree into a fresh prefix, check the layout, build examples/consumer against it with
# find_package(depostress) and run it (it checks its numbers against a closed form).
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
for f in bin/depostress include/depostress/substrate/superposition.h include/depostress/common/types.h \
         lib/cmake/depostress/depostress-config.cmake lib/cmake/depostress/depostress-targets.cmake \
         share/depostress/plot_sweep.py; do
  [ -e "$tmp/prefix/$f" ] || { echo "missing from the install: $f"; exit 1; }
done
# No path of the source tree is baked into the installed executable.
if grep -q -a -F "$src/" "$tmp/prefix/bin/depostress"; then
  echo "bin/depostress names the source tree:"; strings "$tmp/prefix/bin/depostress" | grep -F "$src/" | head; exit 1
fi
cmake -S "$src/examples/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/consumer" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }
"$tmp/consumer/point_loads"
# The installed CLI runs from its prefix and validates a scene.
"$tmp/prefix/bin/depostress" validate "$src/tests/golden/small.toml"
echo "consumer: ok"
