#!/usr/bin/env bash
# glissando run under a real Slurm (a one-node cluster on this machine,
# tests/slurm.sh): examples/slurm/run_array.sh as an array of 4 tasks over
# 13 mixed inputs (a video, 10 trajectories, a corrupt file, a video
# without a glottis) finishes (sbatch --wait exit 0), and the merge equals
# one run --jobs 1 byte for byte (run.log and the shard records aside).
# Then a task cancelled mid-run (scancel) leaves no half-written output,
# the merge names its recordings as not finished, and resubmitting that
# task alone finishes the batch: the merge equals the reference again.
# Skips (exit 77) where Slurm is not installed or its daemons cannot start.
#   test_cli_run_slurm.sh GLISSANDO SOURCE_DIR
bin=$(realpath "$1")
src="$2"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"
. "$(dirname "$0")/slurm.sh"
trap 'slurm_stop; rm -rf "$tmp"' EXIT
script="$src/examples/slurm/run_array.sh"
check "examples/slurm/run_array.sh is there" [ -x "$script" ]

if ! slurm_start "$tmp/slurm"; then
  skipped=$((skipped + 1))
  echo "skip the Slurm array: a one-node Slurm cannot start here: $slurm_why"
  finish
fi
ok "a one-node Slurm: $(sinfo -h -o '%P %D %t %c CPUs %m MB' | head -1)"

make_batch "$tmp/in" 1 10 1 || finish
opts=(--mm-per-px 0.04)
"$bin" run "$tmp/in" --out "$tmp/ref" --jobs 1 "${opts[@]}" >/dev/null 2>&1
check "the reference run --jobs 1 (13 inputs, 2 fail): exit $?" [ -f "$tmp/ref/summary.csv" ]
for i in 1 2 3 4; do
  "$bin" run "$tmp/in" --list --shard "$i/4" "${opts[@]}" >"$tmp/list$i"
done
export GLISSANDO="$bin"
cd "$tmp" || finish

# Waits (up to $2 s) until job $1 has no task left in the queue.
wait_gone() {
  local _
  for _ in $(seq 1 $(($2 * 2))); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  return 1
}

# The whole array.
timeout 600 sbatch --wait --array=1-4 -o "$tmp/A-%a.out" "$script" "$tmp/in" --out "$tmp/A" \
  "${opts[@]}" >"$tmp/sbatch" 2>&1
rc=$?
check "sbatch --wait --array=1-4 run_array.sh: exit $rc ($(cat "$tmp/sbatch"))" [ "$rc" -eq 0 ]
grep -q 'glissando: note: run: shard 2/4 from the Slurm array' "$tmp/A-2.out" \
  && ok "task 2 took shard 2/4 from its array: $(grep -m1 'note: run: shard' "$tmp/A-2.out")" \
  || bad "task 2's output: $(head -3 "$tmp/A-2.out")"
"$bin" run --merge "$tmp/A" >"$tmp/mout" 2>/dev/null
rc=$?
check "the merge exits 1 (two inputs failed): $(cat "$tmp/mout")" [ "$rc" -eq 1 ]
diff -r -x run.log -x 'shard-*-of-4.txt' "$tmp/ref" "$tmp/A" >"$tmp/diff" \
  && ok "4 Slurm tasks merged == run --jobs 1, byte for byte ($(cd "$tmp/A" && find . -type f | wc -l) files, run.log and records aside)" \
  || bad "the array's merge differs from --jobs 1: $(head -5 "$tmp/diff")"
grep -q '^corrupt,.*,failed,extract,.*not a video FFmpeg can read' "$tmp/A/summary.csv" \
  && ok "the merged summary lists the corrupt file with its reason" || bad "corrupt row: $(grep '^corrupt,' "$tmp/A/summary.csv")"

# A task cancelled mid-run: the shard with most trajectories (each takes
# seconds), while its first is being made.
k=1
for i in 2 3 4; do
  [ "$(grep -c '^t' "$tmp/list$i")" -gt "$(grep -c '^t' "$tmp/list$k")" ] && k=$i
done
first=$(grep -m1 '^t' "$tmp/list$k" | cut -f1)
job=$(sbatch --parsable --array=1-4 -o "$tmp/B-%a.out" "$script" "$tmp/in" --out "$tmp/B" "${opts[@]}")
job=${job%%;*}
for _ in $(seq 1 1200); do
  ls -d "$tmp/B/.$first.part-"* >/dev/null 2>&1 && break
  sleep 0.1
done
if ls -d "$tmp/B/.$first.part-"* >/dev/null 2>&1; then
  scancel "${job}_$k"
  ok "task $k ($(wc -l <"$tmp/list$k") recordings) cancelled while $first was being made"
else
  bad "task $k never began $first"
fi
wait_gone "$job" 300 || bad "job $job still queued after 300 s"
shopt -s nullglob; half=""
for d in "$tmp/B"/*/; do [ -f "$d/status.txt" ] || half="$half $d"; done
leftover=$(ls -A "$tmp/B" | grep -e '\.part-' -e 'tmp-')
check "after scancel: no half-written folder, part or temporary (${half:-none}; ${leftover:-none})" \
  [ -z "$half" -a -z "$leftover" ]
"$bin" run --merge "$tmp/B" >/dev/null 2>"$tmp/merr"
rc=$?
grep -q "shard $k/4 did not finish it" "$tmp/merr" && [ "$rc" -eq 1 ] \
  && ok "the merge names the cancelled task's recordings: $(grep -c 'no finished folder' "$tmp/merr") without a finished folder" \
  || bad "merge after scancel (exit $rc): $(head -3 "$tmp/merr")"

# That task alone again (an array of one task needs the shard count).
timeout 600 sbatch --wait --array="$k" --export=ALL,SHARDS=4 -o "$tmp/B-again.out" "$script" \
  "$tmp/in" --out "$tmp/B" "${opts[@]}" >"$tmp/sbatch" 2>&1
rc=$?
check "sbatch --wait --array=$k (SHARDS=4) again: exit $rc" [ "$rc" -eq 0 ]
"$bin" run --merge "$tmp/B" >"$tmp/mout" 2>/dev/null
diff -r -x run.log -x 'shard-*-of-4.txt' "$tmp/ref" "$tmp/B" >"$tmp/diff" \
  && ok "resubmitted, merged == run --jobs 1 again: $(cat "$tmp/mout")" \
  || bad "after the resubmission the merge differs: $(head -5 "$tmp/diff")"
cd / && finish
