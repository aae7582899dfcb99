#!/usr/bin/env bash
# glissando import-contours from the command line: a real clip gives a
# trajectory with its metadata; every bad input exits 1 with one
# 'glissando: FILE:LINE: ' line and no output; bad usage exits 2.
# Usage: test_cli_import_contours.sh GLISSANDO SHARED_DATA_DIR
bin="$1"
data="$2/contours"
. "$(dirname "$0")/lib.sh"

# expect CODE PATTERN ARGS...: exit code, exactly one stderr line
# 'glissando: ...PATTERN', no output file or temporary left behind.
expect() {
  local code="$1" pat="$2"; shift 2
  expect_fail "$code" "$pat" "$tmp/out.csv" -- \
    "$bin" import-contours "$@" -o "$tmp/out.csv"
}

clip="$data/FN003_segdata.txt"
if need_real "$clip" "the real contour clip"; then
  if "$bin" import-contours "$clip" --fps 10000 -o "$tmp/fn003.csv" 2>"$tmp/err"; then
    rows=$(grep -v '^#' "$tmp/fn003.csv" | tail -n +2 | wc -l)
    if [ "$rows" -eq 127 ] && grep -q '^# fs_hz=10000$' "$tmp/fn003.csv" \
       && grep -q '^# fps_source=given$' "$tmp/fn003.csv" \
       && grep -q '^# mm_per_px=0.1$' "$tmp/fn003.csv" \
       && grep -q '^# mm_per_px_source=assumed_default$' "$tmp/fn003.csv" \
       && grep -q '^# medial_rows=' "$tmp/fn003.csv" \
       && grep -q '^# midline_a_px=' "$tmp/fn003.csv" \
       && grep -q '^time_s,left_mm,right_mm$' "$tmp/fn003.csv" \
       && [ "$(grep -vc 'note: --mm-per-px not given; assumed 0.1' "$tmp/err")" -eq 0 ]; then
      ok "FN003: 127 frames at 10 kHz with geometry metadata, only the assumed calibration noted"
    else
      bad "FN003 output: $rows rows; $(cat "$tmp/err")"
    fi
  else
    bad "FN003 import failed: $(cat "$tmp/err")"
  fi
  # Frame rate from the file name, said on stderr and in the metadata.
  if "$bin" import-contours "$data/FD003_pre_segdata.txt" --mm-per-px 0.05 \
       -o "$tmp/fd.csv" 2>"$tmp/err" \
     && grep -q '^# fs_hz=8000$' "$tmp/fd.csv" \
     && grep -q '^# fps_source=assumed' "$tmp/fd.csv" \
     && grep -q '^# mm_per_px=0.05$' "$tmp/fd.csv" \
     && grep -q '^# mm_per_px_source=given$' "$tmp/fd.csv" \
     && grep -q '^glissando: note: .*8000 Hz' "$tmp/err"; then
    ok "FD003_pre: 8000 fps assumed from the name, noted; --mm-per-px kept"
  else
    bad "FD003_pre: $(cat "$tmp/err")"
  fi
  # Halving the pixel size halves the distances.
  a=$(grep -v '^#' "$tmp/fd.csv" | awk -F, 'NR > 1 { s += $2 + $3 } END { printf "%.4f", s }')
  "$bin" import-contours "$data/FD003_pre_segdata.txt" -o "$tmp/fd1.csv" 2>/dev/null
  b=$(grep -v '^#' "$tmp/fd1.csv" | awk -F, 'NR > 1 { s += $2 + $3 } END { printf "%.4f", s }')
  if awk -v a="$a" -v b="$b" 'BEGIN { exit !(b > 0 && (a / b - 0.5) ^ 2 < 1e-8) }'; then
    ok "distances scale with --mm-per-px ($a vs $b mm summed)"
  else
    bad "scaling: $a vs $b"
  fi
fi
"$bin" help import-contours | grep -q 'usage: glissando import-contours' \
  && ok "help import-contours" || bad "help import-contours"
"$bin" import-contours --help | grep -q -- '--mm-per-px' \
  && ok "import-contours --help" || bad "import-contours --help"

# Bad contour files: exit 1, 'FILE:LINE:'.
zeros=$(printf '0%.0s ' $(seq 256) | sed 's/ $//')
z255=$(printf '0%.0s ' $(seq 255) | sed 's/ $//')
printf '# c\n%s\n%s\n%s\n' "$zeros" "$zeros" "$zeros" >"$tmp/odd.txt"
expect 1 "odd.txt:4: odd number of contour lines" "$tmp/odd.txt" --fps 8000
printf '# c\n%s\n%s\n%s\n%s\n' "$zeros" "$zeros" "$z255" "$zeros" >"$tmp/short.txt"
expect 1 "short.txt:4: 255 values" "$tmp/short.txt" --fps 8000
printf '# c\nx %s\n%s\n' "$z255" "$zeros" >"$tmp/token.txt"
expect 1 "token.txt:2: value 1 'x' is not a whole number" "$tmp/token.txt" --fps 8000
printf '# c\n%s\n%s\n%s\n1.5 %s\n' "$zeros" "$zeros" "$zeros" "$z255" >"$tmp/float.txt"
expect 1 "float.txt:5: .*not a whole number" "$tmp/float.txt" --fps 8000
expect 1 "missing_segdata.txt: cannot open" "$tmp/missing_segdata.txt"
printf '# c\n%s\n%s\n%s\n%s\n' "$zeros" "$zeros" "$zeros" "$zeros" >"$tmp/closed.txt"
expect 1 "closed.txt: .*never open" "$tmp/closed.txt" --fps 8000
: >"$tmp/empty_segdata.txt"
expect 1 "empty_segdata.txt:.* 0 frames" "$tmp/empty_segdata.txt"
printf '# c\n\001\002\000\003\n' >"$tmp/garbage.txt"
expect 1 "garbage.txt:2: binary data" "$tmp/garbage.txt" --fps 8000

# Bad usage: exit 2.
expect 2 "give --fps" "$tmp/odd.txt"
expect 2 "fps" "$tmp/odd.txt" --fps 0
expect 2 "finite number" "$tmp/odd.txt" --fps abc
expect 2 "mm-per-px" "$tmp/odd.txt" --fps 8000 --mm-per-px -1
expect 2 "unknown option" "$tmp/odd.txt" --fps 8000 --frobnicate
expect 2 "one input file only" "$tmp/odd.txt" "$tmp/short.txt" --fps 8000
expect 2 "no input" --fps 8000
rm -f "$tmp/err"
"$bin" import-contours "$tmp/odd.txt" --fps 8000 2>"$tmp/err"
[ $? -eq 2 ] && grep -q 'no output file' "$tmp/err" && ok "no -o: exit 2" || bad "no -o"
cp "$tmp/short.txt" "$tmp/self.txt"
"$bin" import-contours "$tmp/self.txt" --fps 8000 -o "$tmp/self.txt" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q 'is the input' "$tmp/err" && cmp -s "$tmp/short.txt" "$tmp/self.txt" \
  && ok "refuses to write over its input" || bad "wrote over its input"

finish
