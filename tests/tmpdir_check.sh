#!/bin/sh
# The suite's temp-folder check (tests/CMakeLists.txt): `snapshot LIST` runs first and writes what
# $TMPDIR holds to LIST; `check LIST` runs after every other test and fails, naming them, when
# $TMPDIR holds entries LIST does not (a test left them). `make test` gives the suite a fresh
# $TMPDIR; without TMPDIR (the system default, shared with everything else) both skip (77).
set -eu
mode=$1 list=$2
if [ -z "${TMPDIR:-}" ]; then
  echo "TMPDIR is not set: nothing to check (make test runs the suite with a fresh TMPDIR)"
  exit 77
fi
[ -d "$TMPDIR" ] || { echo "TMPDIR=$TMPDIR is not a folder"; exit 1; }
case $mode in
  snapshot)
    ls -A "$TMPDIR" | LC_ALL=C sort > "$list"
    echo "TMPDIR=$TMPDIR holds $(wc -l < "$list") entries before the suite" ;;
  check)
    [ -f "$list" ] || { echo "no snapshot $list (the tmpdir_snapshot test did not run)"; exit 1; }
    left=$(ls -A "$TMPDIR" | LC_ALL=C sort | LC_ALL=C comm -13 "$list" -)
    if [ -n "$left" ]; then
      echo "the suite left $(printf '%s\n' "$left" | wc -l) entries in TMPDIR=$TMPDIR:"
      printf '%s\n' "$left" | while IFS= read -r e; do ls -ld "$TMPDIR/$e"; done
      exit 1
    fi
    echo "TMPDIR=$TMPDIR: nothing left by the suite" ;;
  *) echo "usage: tmpdir_check.sh snapshot|check LIST"; exit 2 ;;
esac
