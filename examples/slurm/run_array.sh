#!/bin/bash
# glissando run over a batch as a Slurm job array: task I of an array
# 1-N works on shard I/N of the batch (glissando takes I and N from
# SLURM_ARRAY_TASK_ID, _MIN and _MAX), writing its recordings' folders into
# the shared --out folder; then one merge makes the summary.
#
#   sbatch --array=1-4 examples/slurm/run_array.sh --manifest batch.csv --out out
#   glissando run --merge out           # summary.csv, index.html, run.log
#
# The arguments are glissando run's (INPUT... or --manifest, --out, and
# the options of the batch: --mm-per-px, --fps, --side). Resume by
# submitting the same again (finished recordings are skipped), or only the
# task that failed, with the shard count in SHARDS (an array of one task
# says nothing of the others):
#   sbatch --array=3 --export=ALL,SHARDS=4 examples/slurm/run_array.sh ...
# GLISSANDO names the program where it is not on PATH. docs/cluster.md says
# how to size the array.
#
# One recording takes one core. Measured with /usr/bin/time -v on this
# machine (docs/cluster.md): a 1 s, 4000 fps, 256 x 256 px video peaks at
# 321 MB resident and takes 3.8 s; a 0.1 s trajectory 35 MB and 1.8 s.
# The video's frames are held at once, so memory grows as frames x width x
# height bytes + about 60 MB: 1G covers 3 s of such video. --time is for a
# shard of up to 500 of those videos; raise both for bigger recordings.
#SBATCH --job-name=glissando
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=01:00:00
#SBATCH --output=glissando-%A_%a.out
set -euo pipefail
glissando="${GLISSANDO:-glissando}"
shard=()
if [ -n "${SHARDS:-}" ] && [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  shard=(--shard "$SLURM_ARRAY_TASK_ID/$SHARDS")
fi
# More cores for a task (--cpus-per-task) work on as many recordings.
exec "$glissando" run --jobs "${SLURM_CPUS_PER_TASK:-1}" "${shard[@]}" "$@"
