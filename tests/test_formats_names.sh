#!/usr/bin/env bash
# Every column name of the CSV formats is spelled once (tools/check_formats.sh):
# the source tree passes, and a copy of the table with a name spelled in a
# second file, added on purpose, fails and is named.
#
#     tests/test_formats_names.sh GLISSANDO SOURCE_DIR
set -uo pipefail
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
if bash "$src/tools/check_formats.sh" "$src" >"$tmp/ok.out"; then
  echo "ok   the source tree: $(tail -n 1 "$tmp/ok.out")"
else
  cat "$tmp/ok.out"
  echo "FAIL: a column name is spelled outside src/io/columns.c"
  fail=1
fi
mkdir -p "$tmp/tree/src/io" "$tmp/tree/cli" "$tmp/tree/python/glissando"
cp "$src/src/io/columns.c" "$tmp/tree/src/io/"
printf 'static const char *const names[] = {"time_s", "glottal_area_mm2"};\n' \
  >"$tmp/tree/cli/cmd_new.c"
printf 'cols = {"left_mm": x}\nclass S:\n    _fields_ = [("left_px", c_double)]\n' \
  >"$tmp/tree/python/glissando/new.py"
if bash "$src/tools/check_formats.sh" "$tmp/tree" >"$tmp/bad.out"; then
  echo "FAIL: names spelled in a second file passed the check"
  fail=1
elif grep -q "glottal_area_mm2 spelled in cli/cmd_new.c" "$tmp/bad.out" &&
     grep -q "left_mm spelled in python/glissando/new.py" "$tmp/bad.out" &&
     ! grep -q "left_px" "$tmp/bad.out"; then
  echo "ok   names spelled in a second file fail, and are named (a ctypes field is not a column)"
else
  cat "$tmp/bad.out"
  echo "FAIL: the check did not name the second spellings"
  fail=1
fi
exit $fail
