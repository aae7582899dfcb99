#!/usr/bin/env bash
# Every file of the bad-input corpus (tests/data/bad, listed with what it
# must give in tests/data/bad_expect.txt), given to each subcommand named on
# the command line as 'glissando CMD FILE -o OUT', must exit 1 with exactly
# one stderr line 'glissando: ' naming the file (and 'FILE:LINE:' where a
# line applies) and saying what is wrong, and must leave no output file.
# Usage: test_cli_bad_input.sh GLISSANDO SOURCE_DIR CMD [CMD...]
#   e.g. test_cli_bad_input.sh build/glissando . analyze invert
bin="$1"
src="$2"
shift 2
if [ "$#" -eq 0 ]; then
  echo "usage: $0 GLISSANDO SOURCE_DIR CMD [CMD...]" >&2
  exit 2
fi
manifest="$src/tests/data/bad_expect.txt"
corpus="$src/tests/data/bad"
. "$(dirname "$0")/lib.sh"

# The corpus files too large to commit, as tests/test_traj.c makes them.
mkdir -p "$tmp/gen"
{ printf 'time_s,left_mm,right_mm\n0.0000000,0.1,0.2\n0.0002500,1'
  head -c 3000000 /dev/zero | tr '\0' '0'
  printf ',0.2\n'; } >"$tmp/gen/long_line.csv"
{ printf 'time_s,left_mm,right_mm'
  seq 4 100000 | sed 's/^/,c/' | tr -d '\n'
  printf '\n0,0.1,0.2\n'; } >"$tmp/gen/many_columns.csv"
{ printf 'time_s,left_mm,right_mm\n0.0000000,0.1,0.2\n0.0002500'
  yes ',0.1' | head -n 99999 | tr -d '\n'
  printf '\n'; } >"$tmp/gen/wide_row.csv"

for cmd in "$@"; do
  count=0
  while read -r name status line col gen words; do
    case "$name" in ''|'#'*) continue ;; esac
    count=$((count + 1))
    if [ "$gen" = gen ]; then file="$tmp/gen/$name"; else file="$corpus/$name"; fi
    out="$tmp/out_$name"
    rm -f "$out"
    "$bin" "$cmd" "$file" -o "$out" >/dev/null 2>"$tmp/err"
    rc=$?
    nl=$(wc -l <"$tmp/err")
    first=$(head -n 1 "$tmp/err" | cut -c 1-300)
    where="$file:"
    [ "$line" -gt 0 ] && where="$file:$line:"
    if [ "$rc" -ne 1 ]; then
      bad "$cmd $name: exit $rc (want 1): $first"
    elif [ "$nl" -ne 1 ]; then
      bad "$cmd $name: $nl stderr lines (want 1): $first"
    elif ! head -n 1 "$tmp/err" | grep -q "^glissando: "; then
      bad "$cmd $name: stderr does not start 'glissando: ': $first"
    elif ! grep -qF -- "$where" "$tmp/err"; then
      bad "$cmd $name: stderr does not name '$where': $first"
    elif ! grep -qF -- "$words" "$tmp/err"; then
      bad "$cmd $name: stderr does not say '$words': $first"
    elif [ -e "$out" ] || ls "$tmp" | grep -q 'tmp-'; then
      bad "$cmd $name: an output file was left behind"
    else
      ok "$cmd $name: $first"
    fi
  done <"$manifest"
  stored=$(ls "$corpus" | wc -l)
  if [ "$count" -ge "$stored" ]; then
    ok "$cmd: $count corpus files tried ($stored stored)"
  else
    bad "$cmd: only $count of $stored stored corpus files are in the manifest"
  fi
done
finish
