#!/usr/bin/env bash
# Checks that every column name of glissando's CSV formats is spelled once:
# as a string literal in src/io/columns.c (the table of
# glissando/columns.h) and in no other C or Python source file outside the
# tests (src/, cli/, python/glissando/). The program and the Python package
# name a column by its id (gls_column_name); a second spelling is how a
# format's two writers, or a writer and a reader, drift apart.
# A few words are column names and also something else: axis labels and
# schedule channels (Q, q_asym), a JSON key or metadata key (side,
# ps_scale). Those uses are listed below, each with its file, and allowed.
# Prints one line per name spelled elsewhere and a summary; exits 1 if any.
# Usage: tools/check_formats.sh [SOURCE_DIR]
set -u
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
table="$root/src/io/columns.c"
[ -f "$table" ] || { echo "check_formats: no $table" >&2; exit 2; }

# name file: the same word with another meaning there.
allowed="
Q src/figures/record_figures.c
Q src/figures/seed_figures.c
Q src/model/schedule.c
q_asym src/figures/record_figures.c
q_asym src/model/schedule.c
side src/inversion/summary.c
side src/inversion/params.c
ps_scale src/inversion/summary.c
"

names=$(sed -n 's/^ *X([A-Z0-9_]*, "\([^"]*\)").*/\1/p' "$table")
count=$(printf '%s\n' "$names" | grep -c .)
[ "$count" -gt 0 ] || { echo "check_formats: no names in $table" >&2; exit 2; }
dups=$(printf '%s\n' "$names" | sort | uniq -d)
bad=0
if [ -n "$dups" ]; then
  echo "check_formats: spelled twice in the table: $dups"
  bad=1
fi
cd "$root" || exit 2
files=$(find src cli python/glissando -type f \( -name '*.c' -o -name '*.h' -o -name '*.py' \) | sort)
for n in $names; do
  where=$(grep -l -F "\"$n\"" $files 2>/dev/null | grep -v '^src/io/columns.c$')
  for f in $where; do
    if printf '%s\n' "$allowed" | grep -qx "$n $f"; then
      continue
    fi
    echo "check_formats: $n spelled in $f (use gls_column_name)"
    bad=1
  done
done
echo "check_formats: $count column names, each spelled once in src/io/columns.c: $([ $bad = 0 ] && echo ok || echo FAILED)"
exit $bad
