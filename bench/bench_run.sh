#!/usr/bin/env bash
# glissando run over ten 1-second 4000 fps videos (256 x 256 px, rendered
# from simulated glides, x264 lossless, no sensor noise): wall time, per-recording time and
# throughput with --jobs 1 and --jobs 2. Prints figures; not a test.
#   bash bench/bench_run.sh build/glissando [N_VIDEOS]
set -eu
bin="$1"
n="${2:-10}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/in"
echo "bench_run: rendering $n one-second 4000 fps videos ..." >&2
for i in $(seq 1 "$n"); do
  q0=$(awk -v i="$i" 'BEGIN { printf "%.2f", 0.9 + 0.02 * i }')
  "$bin" simulate --duration 1 --q "$q0:1.3" --ps "8:$((9 + i % 3))" -o "$tmp/s$i.csv" >/dev/null
  "$bin" render "$tmp/s$i.csv" -o "$tmp/in/v$(printf %02d "$i").mp4" --codec x264-lossless \
    --seed "$i" >/dev/null
done
frames=$((n * 4000))
echo "bench_run: $n videos, $frames frames; $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
for jobs in 1 2; do
  t0=$(date +%s.%N)
  "$bin" run "$tmp/in" --out "$tmp/out$jobs" --jobs "$jobs" --mm-per-px 0.04 >"$tmp/run$jobs.out" 2>&1 || true
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v n="$n" -v j="$jobs" -v f="$frames" -v logf="$tmp/out$jobs/run.log" 'BEGIN {
    w = b - a; s = 0; k = 0
    while ((getline line < logf) > 0) { split(line, x, " "); if (x[3] == "ok" || x[3] == "failed") { s += x[4]; k++ } }
    printf "--jobs %d: %.1f s wall, %.2f s per recording (mean of each worker'"'"'s own time, %d recordings), %.3f recordings/s, %.0f frames/s\n",
           j, w, k ? s / k : 0, k, n / w, f / w }'
  tail -1 "$tmp/run$jobs.out"
done
if diff -r -x run.log "$tmp/out1" "$tmp/out2" >/dev/null; then
  echo "bench_run: --jobs 1 and --jobs 2 wrote the same bytes (run.log aside)"
else
  echo "bench_run: --jobs 1 and --jobs 2 DIFFER"
fi
