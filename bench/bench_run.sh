#!/usr/bin/env bash
# glissando run over ten 1-second 4000 fps videos (256 x 256 px, rendered
# from simulated glides, x264 lossless, no sensor noise): wall time,
# per-recording time and throughput (recordings per minute) with --jobs 1,
# --jobs 2, and an array of 2 Slurm tasks on a one-node Slurm started on
# this machine (tests/slurm.sh; as root, with slurm-wlm and munge; skipped
# otherwise) running examples/slurm/run_array.sh, then the merge. Prints
# figures; not a test.
#   bash bench/bench_run.sh build/glissando [N_VIDEOS]
set -eu
bin=$(realpath "$1")
n="${2:-10}"
src=$(cd "$(dirname "$0")/.." && pwd)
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
# figures WHAT WALL_S LOG: one line of throughput.
figures() {
  awk -v what="$1" -v w="$2" -v n="$n" -v f="$frames" -v logf="$3" 'BEGIN {
    s = 0; k = 0
    while ((getline line < logf) > 0) { split(line, x, " "); if (x[3] == "ok" || x[3] == "failed") { s += x[4]; k++ } }
    printf "%s: %.1f s wall, %.2f s per recording (mean of each worker'"'"'s own time, %d recordings), %.1f recordings/min, %.0f frames/s\n",
           what, w, k ? s / k : 0, k, 60 * n / w, f / w }'
}
for jobs in 1 2; do
  t0=$(date +%s.%N)
  "$bin" run "$tmp/in" --out "$tmp/out$jobs" --jobs "$jobs" --mm-per-px 0.04 >"$tmp/run$jobs.out" 2>&1 || true
  t1=$(date +%s.%N)
  figures "--jobs $jobs" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" "$tmp/out$jobs/run.log"
  tail -1 "$tmp/run$jobs.out"
done
if diff -r -x run.log "$tmp/out1" "$tmp/out2" >/dev/null; then
  echo "bench_run: --jobs 1 and --jobs 2 wrote the same bytes (run.log aside)"
else
  echo "bench_run: --jobs 1 and --jobs 2 DIFFER"
fi

# Two Slurm tasks (one core each), from submission to the merge's end.
tmp_slurm="$tmp/slurm"
. "$src/tests/slurm.sh"
trap 'slurm_stop; rm -rf "$tmp"' EXIT
if slurm_start "$tmp_slurm"; then
  export GLISSANDO="$bin"
  t0=$(date +%s.%N)
  (cd "$tmp" && sbatch --wait --array=1-2 -o "$tmp/task-%a.out" "$src/examples/slurm/run_array.sh" \
     "$tmp/in" --out "$tmp/outS" --mm-per-px 0.04 >/dev/null) || echo "bench_run: sbatch failed"
  "$bin" run --merge "$tmp/outS" >"$tmp/merge.out" 2>&1 || true
  t1=$(date +%s.%N)
  figures "2 Slurm tasks" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" "$tmp/outS/run.log"
  tail -1 "$tmp/merge.out"
  echo "bench_run: the 2 shards: $(for i in 1 2; do "$bin" run "$tmp/in" --list --shard "$i/2" | wc -l; done | paste -sd+) recordings; each task's line:"
  grep -h '^log=.* run: shard' "$tmp"/outS/shard-*-of-2.txt | sed 's/^log=/  /'
  if diff -r -x run.log -x 'shard-*' "$tmp/out1" "$tmp/outS" >/dev/null; then
    echo "bench_run: 2 Slurm tasks, merged, wrote the same bytes as --jobs 1 (run.log and shard records aside)"
  else
    echo "bench_run: 2 Slurm tasks, merged, DIFFER from --jobs 1"
  fi
else
  echo "bench_run: 2 Slurm tasks: skipped ($slurm_why)"
fi
