#!/usr/bin/env bash
# The installed Python package as a user meets it: cmake --install of the "python" component
# into a fresh prefix, then `import depostress` from PREFIX/lib/python3/dist-packages in a clean
# environment (no build tree on the path) and one stress evaluation.
# Usage: install_test.sh BUILD_DIR PYTHON PACKAGE_DIR (relative to the prefix)
set -euo pipefail
build=$1 python=$2 pkgdir=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" --component python > "$tmp/install.log"
site="$tmp/prefix/$pkgdir"
for f in __init__.py __init__.pyi py.typed _errors.py _scene.py _run.py _arrays.py; do
  [ -e "$site/depostress/$f" ] || { echo "missing from the install: $pkgdir/depostress/$f"; exit 1; }
done
ls "$site"/depostress/_core*.so > /dev/null || { echo "missing from the install: the extension _core*.so"; exit 1; }
cd "$tmp"
env -u PYTHONPATH PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 "$python" -c "
import depostress, numpy as np
assert depostress.__file__.startswith('$site/'), depostress.__file__
s = depostress.stress(np.array([[0.0, 0.0, 0.0, 0.0, 1.0]]), np.array([[0.0, 0.0, 1.0]]), {'poisson': 0.3})
# Boussinesq on the axis: szz = -3 F / (2 pi z^2) (compression negative).
assert abs(s[0, 2] + 3.0 / (2.0 * np.pi)) < 1e-12, s
print('python package: ok', depostress.__version__, depostress.__file__)
"
