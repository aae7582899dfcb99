#!/usr/bin/env bash
# glissando report of a 1 s, 4000-frame, 256 x 256 video (a simulated
# glide rendered with x264 lossless): the report's CPU time in all (user +
# system, every process and thread), then each stage alone, run as the
# report runs it (cli/pipeline.c: extract with its kymogram and
# phonovibrogram, invert with and without its figures, measure), so that
# the figures and the PDF stand next to the extraction of the same round.
# The report's own pages (its two figures and the PDF) are the report of
# the extracted trajectory less its invert and measure (no extraction in
# that difference: the extraction's system time, the first touch of the
# clip's 262 MB, varies from run to run by more than the pages take).
# Rounds in turn, medians printed. Prints figures; not a test.
#   bash bench/bench_report.sh build/glissando [ROUNDS]
set -eu
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
rounds="${2:-5}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
echo "bench_report: rendering the video ..." >&2
"$bin" simulate --duration 1 --q 0.92:1.3 --ps 8:10 -o s.csv >/dev/null
"$bin" render s.csv -o v.mp4 --codec x264-lossless --seed 1 >/dev/null
echo "bench_report: $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg); $rounds rounds"

TIMEFORMAT='%U %S'
# cpu NAME CMD...: appends NAME's user + system seconds (children
# included) to times.txt; the command's own output is dropped.
cpu() {
  local name="$1" t
  shift
  t=$( { time "$@" >/dev/null 2>&1; } 2>&1 ) || { echo "bench_report: $name failed" >&2; exit 1; }
  awk -v n="$name" -v t="$t" 'BEGIN { split(t, x, " "); printf "%s %.3f\n%s_sys %.3f\n", n, x[1] + x[2], n, x[2] }' >>"$tmp/times.txt"
}

: >"$tmp/times.txt"
for r in $(seq 1 "$rounds"); do
  rm -rf R S
  cpu report "$bin" report v.mp4 -o r.pdf --dir R --mm-per-px 0.04
  mkdir S
  cd S
  cpu extract "$bin" extract ../v.mp4 -o traj.csv --kymogram kymogram.png --pvg pvg.csv \
    --pvg-plot pvg.png --mm-per-px 0.04
  cpu invert_plain "$bin" invert traj.csv -o params.csv --fit fit.csv --summary invert.json
  mkdir figures
  cpu invert "$bin" invert traj.csv -o params.csv --fit fit.csv --summary invert.json --plot figures
  cpu measure "$bin" measure traj.csv -o measures.csv --summary measures.json
  cd ..
  rm -rf T
  cpu report_traj "$bin" report S/traj.csv -o t.pdf --dir T
done
awk '
  { v[$1, ++n[$1]] = $2 }
  function med(name,   k, m, i, j, t, a) {
    m = n[name]
    for (i = 1; i <= m; i++) a[i] = v[name, i]
    for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
  }
  END {
    rep = med("report"); ex = med("extract"); inv = med("invert"); ip = med("invert_plain"); me = med("measure")
    figs = inv - ip; pages = med("report_traj") - inv - me
    printf "%-52s %8s\n", "what (CPU s, user + system, median)", "CPU s"
    printf "%-52s %8.2f\n", "report of the video, in all", rep
    printf "%-52s %8.2f\n", "  of which system time", med("report_sys")
    printf "%-52s %8.2f\n", "  extract (decode, segment, kymogram, PVG csv+png)", ex
    printf "%-52s %8.2f\n", "    of which system time", med("extract_sys")
    printf "%-52s %8.2f\n", "  invert without figures", ip
    printf "%-52s %8.2f\n", "  invert figures (5 figures x PNG, SVG, PDF)", figs
    printf "%-52s %8.2f\n", "  measure", me
    printf "%-52s %8.2f\n", "  report pages (2 figures x 3 formats, the PDF)", pages
    printf "%-52s %8.2f\n", "figures and PDF (invert figures + report pages)", figs + pages
    printf "figures and PDF / extraction: %.2fx (aim <= 1); report in all: %.2f s (aim <= 1.5 s)\n",
           (figs + pages) / ex, rep
  }' "$tmp/times.txt"
