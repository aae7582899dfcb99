#!/usr/bin/env bash
# Checks that every column name of glissando's CSV formats is spelled once:
# as a string literal in src/io/columns.c (the table of
# glissando/columns.h) and in no other C or Python source file outside the
# tests (src/, cli/, python/glissando/). The program and the Python package
# name a column by its id (gls_column_name); a second spelling is how a
# format's two writers, or a writer and a reader, drift apart.
# A few words are column names and also something else: an option's
# placeholder, axis labels and schedule channels (Q, q_asym), a metadata
# or JSON key (side, ps_scale), and the batch summary of `run`
# (cli/run_summary.c), a table of its own whose columns share names with
# the measures and the parameters. Those uses are listed below, each with
# its file, and allowed. The ctypes mirrors of the C structures
# (python/glissando/_lib.py: ("field", type) pairs) name C fields, not
# columns, and are not looked at.
# Prints one line per name spelled elsewhere and a summary; exits 1 if any.
# Usage: tools/check_formats.sh [SOURCE_DIR]
set -u
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
table="$root/src/io/columns.c"
[ -f "$table" ] || { echo "check_formats: no $table" >&2; exit 2; }

# name file: the same word with another meaning there.
allowed="
Q cli/cmd_render.c
Q cli/run_summary.c
Q src/figures/record_figures.c
Q src/figures/seed_figures.c
Q src/model/schedule.c
q_asym src/figures/record_figures.c
q_asym src/model/schedule.c
side cli/cmd_plot.c
side src/pipeline/report.c
side python/glissando/__init__.py
side src/inversion/params.c
side src/inversion/summary.c
ps_scale cli/cmd_plot.c
ps_scale src/pipeline/ps_words.c
ps_scale cli/run_summary.c
ps_scale python/glissando/__init__.py
ps_scale src/inversion/summary.c
open_quotient cli/run_summary.c
amplitude_symmetry_index cli/run_summary.c
phase_asymmetry_index cli/run_summary.c
ps_mean_cmH2O cli/run_summary.c
ps_lo_cmH2O cli/run_summary.c
ps_hi_cmH2O cli/run_summary.c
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
# Every string literal that is a plain word, as "FILE WORD", once per
# file (the ctypes fields of Python files left out).
literals() {
  find src cli python/glissando -type f \( -name '*.c' -o -name '*.h' -o -name '*.py' \) 2>/dev/null |
    sort | while read -r f; do
      [ "$f" = src/io/columns.c ] && continue
      case "$f" in
        *.py) sed -E 's/\("[A-Za-z0-9_]+", *(c_[a-z]|DP|_P\(|POINTER|[A-Z][A-Za-z]+ *[,)*])//g' "$f" ;;
        *) cat "$f" ;;
      esac | grep -oE '"[A-Za-z0-9_]+"' | tr -d '"' | sort -u | sed "s|^|$f |"
    done
}
hits=$(literals | awk 'NR == FNR { name[$1] = 1; next } ($2 in name) { print $2, $1 }' \
         <(printf '%s\n' "$names") -)
while read -r n f; do
  [ -n "$n" ] || continue
  printf '%s\n' "$allowed" | grep -qx "$n $f" && continue
  echo "check_formats: $n spelled in $f (use gls_column_name)"
  bad=1
done <<<"$hits"
echo "check_formats: $count column names, each spelled once in src/io/columns.c: $([ $bad = 0 ] && echo ok || echo FAILED)"
exit $bad
