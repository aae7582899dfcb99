#!/usr/bin/env bash
# workflow/Snakefile with Snakemake (Debian 12's 7.21): over a manifest of
# 8 mixed inputs (a video, 5 trajectories, a corrupt file, a video without
# a glottis), 'snakemake --cores 2' writes the same files, byte for byte,
# as one run --jobs 1 (run.log aside), the failures listed with their
# reasons; a second call does no work ("Nothing to be done"); touching one
# input reruns that recording alone (and the merge), every other folder
# untouched. Skips (exit 77) where snakemake is not installed.
#   test_cli_run_snakemake.sh GLISSANDO SOURCE_DIR
bin=$(realpath "$1")
src="$2"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"
snakefile="$src/workflow/Snakefile"
check "workflow/Snakefile is there" [ -f "$snakefile" ]
if ! command -v snakemake >/dev/null 2>&1; then
  skipped=$((skipped + 1))
  echo "skip the Snakefile: snakemake not found (scripts/install-deps.sh installs it)"
  finish
fi

make_batch "$tmp/in" 1 5 1 || finish
cd "$tmp" || finish
{ echo path,fps,mm_per_px,side; for f in in/*; do echo "$f,,,"; done; } >batch.csv
"$bin" run --manifest batch.csv --out ref --jobs 1 --mm-per-px 0.04 >/dev/null 2>&1
check "the reference run --jobs 1 (8 inputs, 2 fail): exit $?" [ -f ref/summary.csv ]
cat >config.yaml <<EOF
manifest: batch.csv
out: out
glissando: $bin
options: "--mm-per-px 0.04"
EOF
sm() { snakemake -s "$snakefile" --configfile config.yaml --cores 2 "$@"; }

sm >sm1.log 2>&1
rc=$?
check "snakemake --cores 2: exit $rc ($(grep -m1 'steps (100%) done' sm1.log))" [ "$rc" -eq 0 ]
check "... one job per recording and the merge" \
  [ "$(grep -c '^rule recording:' sm1.log)" -eq 8 -a "$(grep -c '^rule merge:' sm1.log)" -eq 1 ]
diff -r -x run.log ref out >diff.txt \
  && ok "Snakemake's batch == run --jobs 1, byte for byte ($(cd out && find . -type f | wc -l) files, run.log aside)" \
  || bad "Snakemake's batch differs from --jobs 1: $(head -5 diff.txt)"
grep -q '^corrupt,.*,failed,extract,.*not a video FFmpeg can read' out/summary.csv \
  && ok "the summary lists the corrupt file with its reason" || bad "corrupt row: $(grep '^corrupt,' out/summary.csv)"

snapshot() { (cd out && find . -type f ! -name run.log -printf '%p %s %T@\n' | sort); }
snapshot >before
sm >sm2.log 2>&1
rc=$?
grep -q 'Nothing to be done' sm2.log && [ "$rc" -eq 0 ] \
  && ok "a second call: $(grep 'Nothing to be done' sm2.log)" || bad "second call (exit $rc): $(tail -3 sm2.log)"
snapshot >after
check "... and no file changed" cmp -s before after

sleep 0.01
touch in/t03.csv
sm >sm3.log 2>&1
rc=$?
check "after touching in/t03.csv: exit $rc, one recording job ($(grep -c '^rule recording:' sm3.log)) and the merge" \
  [ "$rc" -eq 0 -a "$(grep -c '^rule recording:' sm3.log)" -eq 1 -a "$(grep -c '^rule merge:' sm3.log)" -eq 1 ]
grep -A6 '^rule recording:' sm3.log | grep -q 'wildcards: name=t03' \
  && ok "... the job is t03's" || bad "the rerun job: $(grep -A6 '^rule recording:' sm3.log)"
snapshot >touched
comm -23 before touched | cut -d' ' -f1 >changed
others=$(grep -v -e '^\./t03/' -e '^\./summary\.csv$' -e '^\./index\.html$' changed | tr '\n' ' ')
check "only t03's folder ($(grep -c '^\./t03/' changed) files) and the summary changed${others:+; also $others}" \
  [ -z "$others" ] && grep -q '^\./t03/status\.txt$' changed
grep -q "mtime=$(stat -c %Y in/t03.csv)\." out/t03/status.txt \
  && ok "t03's folder is of the touched input" || bad "t03's status: $(grep mtime out/t03/status.txt)"
cd / && finish
