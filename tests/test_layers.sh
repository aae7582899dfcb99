#!/usr/bin/env bash
# Dependencies run one way (tools/check_layers.py): the library's and the
# program's objects pass the check, and the check fails on a back-edge
# added on purpose (an object in the io layer that calls the inversion).
#
#     tests/test_layers.sh GLISSANDO SOURCE_DIR BUILD_DIR CC PYTHON OBJECT.o...
set -euo pipefail
src=$2 build=$3 cc=$4 python=$5
shift 5
command -v nm >/dev/null || { echo "SKIP: no nm (binutils)"; exit 77; }
[ -n "$python" ] && command -v "$python" >/dev/null || { echo "SKIP: no python3"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
if "$python" "$src/tools/check_layers.py" "$build" "$@" >"$tmp/ok.out"; then
  echo "ok   the build's objects: $(tail -n 1 "$tmp/ok.out")"
else
  cat "$tmp/ok.out"
  echo "FAIL: the build's objects break the layering"
  fail=1
fi
cat >"$tmp/back.c" <<'C'
#include "glissando/invert.h"
const char *io_asks_the_inversion(void) { return gls_mass_rule_name(0); }
C
"$cc" -c -I "$src/include" -o "$tmp/back.o" "$tmp/back.c"
if "$python" "$src/tools/check_layers.py" "$build" "$@" --object "io:$tmp/back.o" >"$tmp/bad.out"; then
  echo "FAIL: a back-edge from io to the inversion passed the check"
  fail=1
elif grep -q "back-edge: extra/back (io) calls gls_mass_rule_name" "$tmp/bad.out"; then
  echo "ok   a deliberate back-edge fails: $(head -n 1 "$tmp/bad.out")"
else
  cat "$tmp/bad.out"
  echo "FAIL: the check failed without naming the deliberate back-edge"
  fail=1
fi
exit $fail
