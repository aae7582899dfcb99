#!/usr/bin/env bash
# glissando run in shards, without a cluster: 13 mixed inputs (a video,
# 10 trajectories, a corrupt file, a video without a glottis) in 4 shards,
# two at a time into one folder, then --merge: the same files, byte for
# byte, as one run --jobs 1 (run.log and the shard records aside), the
# failures listed with their reasons. The shards are disjoint, cover the
# batch, write only their own recordings' folders and do not depend on
# the order of listing; adding 4 inputs to 12 moves at most 4 + 1 of the
# old ones. A shard stopped by SIGTERM or SIGKILL leaves no half-written
# folder, and the same command finishes it. Bad --shard values and merges
# of folders that are not a sharded run's get one line and exit 2.
bin="$1"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"

make_batch "$tmp/in" 1 10 1 || finish
n=$(ls "$tmp/in" | wc -l)
check "13 inputs ($n)" [ "$n" -eq 13 ]
opts=(--mm-per-px 0.04)

"$bin" run "$tmp/in" --out "$tmp/ref" --jobs 1 "${opts[@]}" >/dev/null 2>&1
check "the reference run --jobs 1 exits 1 (two inputs fail)" [ $? -eq 1 ]

# Each shard's recordings, by --list (no work).
: >"$tmp/all"
for i in 1 2 3 4; do
  "$bin" run "$tmp/in" --list --shard "$i/4" "${opts[@]}" >"$tmp/list$i" 2>"$tmp/err" \
    || bad "--list --shard $i/4: $(cat "$tmp/err")"
  cut -f1 "$tmp/list$i" | sed "s/\$/ $i/" >>"$tmp/all"
done
check "the 4 shards are disjoint and cover the 13 recordings" \
  [ "$(cut -d' ' -f1 "$tmp/all" | sort -u | wc -l)" -eq 13 -a "$(wc -l <"$tmp/all")" -eq 13 ]
"$bin" run "$tmp/in" --list "${opts[@]}" | cut -f1 | sort >"$tmp/names"
check "--list alone names every recording" cmp -s "$tmp/names" <(cut -d' ' -f1 "$tmp/all" | sort)

# A shard writes its recordings' folders and its record, nothing else.
"$bin" run "$tmp/in" --out "$tmp/one" --shard 1/4 "${opts[@]}" >"$tmp/out1" 2>"$tmp/err1"
rc=$?
(cd "$tmp/one" && ls -A) | sort >"$tmp/have1"
(cut -f1 "$tmp/list1"; echo shard-1-of-4.txt) | sort >"$tmp/want1"
check "shard 1/4 alone writes its $(wc -l <"$tmp/list1") folders and shard-1-of-4.txt only (exit $rc): $(tr '\n' ' ' <"$tmp/have1")" \
  cmp -s "$tmp/have1" "$tmp/want1"
check "a shard that finished its recordings exits 0, failed ones included ($rc)" [ "$rc" -eq 0 ]

# Shards 1 and 2 at once into one folder; the merge then names the
# recordings of shards 3 and 4 as without a finished folder.
"$bin" run "$tmp/in" --out "$tmp/S" --shard 1/4 "${opts[@]}" >/dev/null 2>&1 &
p1=$!
"$bin" run "$tmp/in" --out "$tmp/S" --shard 2/4 "${opts[@]}" >/dev/null 2>&1 &
p2=$!
wait "$p1"; r1=$?
wait "$p2"; r2=$?
check "shards 1 and 2 at once: exit $r1 and $r2" [ "$r1" -eq 0 -a "$r2" -eq 0 ]
"$bin" run --merge "$tmp/S" >"$tmp/mout" 2>"$tmp/merr"
rc=$?
cat "$tmp/list3" "$tmp/list4" | cut -f2 | sort >"$tmp/missing_want"
sed -n 's/^glissando: run --merge: \(.*\) has no finished folder.*/\1/p' "$tmp/merr" | sort >"$tmp/missing_have"
check "the merge before shards 3 and 4 exits 1 ($rc) naming their $(wc -l <"$tmp/missing_want") inputs" \
  [ "$rc" -eq 1 ] && cmp -s "$tmp/missing_want" "$tmp/missing_have"
grep -q 'shard [34]/4 has not run (no record)' "$tmp/merr" \
  && ok "... with the shard that has not run: $(grep -m1 'no finished' "$tmp/merr")" \
  || bad "merge's lines: $(head -3 "$tmp/merr")"

# Shard 3, listed the other way round (its part must not change), and 4.
ls "$tmp/in" | sort -r | sed "s|^|$tmp/in/|" >"$tmp/reversed"
mapfile -t rev <"$tmp/reversed"
"$bin" run "${rev[@]}" --list --shard 3/4 "${opts[@]}" | cut -f1 | sort >"$tmp/rev3"
check "the order of listing does not move a recording (shard 3)" cmp -s "$tmp/rev3" <(cut -f1 "$tmp/list3" | sort)
"$bin" run "$tmp/in" --out "$tmp/S" --shard 3/4 "${opts[@]}" >/dev/null 2>&1
"$bin" run "$tmp/in" --out "$tmp/S" --shard 4/4 "${opts[@]}" >/dev/null 2>&1
"$bin" run --merge "$tmp/S" >"$tmp/mout" 2>"$tmp/merr"
rc=$?
check "the merge of all 4 exits 1 (two inputs failed): $(cat "$tmp/mout")" [ "$rc" -eq 1 ]
if diff -r -x run.log -x 'shard-*-of-4.txt' "$tmp/ref" "$tmp/S" >"$tmp/diff"; then
  ok "4 shards merged == run --jobs 1: the same $(cd "$tmp/S" && find . -type f ! -name 'shard-*' ! -name run.log | wc -l) files, byte for byte (run.log aside)"
else
  bad "4 shards merged differ from --jobs 1: $(head -5 "$tmp/diff")"
fi
grep -q '^corrupt,.*,failed,extract,.*not a video FFmpeg can read' "$tmp/S/summary.csv" \
  && ok "the merged summary lists the corrupt file with its reason: $(grep '^corrupt,' "$tmp/S/summary.csv" | cut -d, -f4-6)" \
  || bad "corrupt row: $(grep '^corrupt,' "$tmp/S/summary.csv")"
check "the merge names the 2 failures on stderr" [ "$(grep -c '^glissando: run: ' "$tmp/merr")" -eq 2 ]
check "run.log: each shard's recordings and lines, then the merge's" \
  [ "$(grep -c ' ok \| failed ' "$tmp/S/run.log")" -eq 13 -a "$(grep -c 'run --merge: 13 inputs from 4 of 4' "$tmp/S/run.log")" -eq 1 ]
# A shard again does nothing; the merge again changes no file.
"$bin" run "$tmp/in" --out "$tmp/S" --shard 2/4 "${opts[@]}" >"$tmp/again" 2>/dev/null
grep -q ' 0 worked on' "$tmp/again" && ok "a shard again works on nothing: $(cat "$tmp/again")" \
  || bad "shard again: $(cat "$tmp/again")"

# Adding 4 inputs to a batch of 12: the old ones stay where they were.
mapfile -t twelve < <(ls "$tmp/in"/*.csv "$tmp/in"/*.mp4 | head -12)
for i in 1 2 3 4; do cp "$tmp/in/t01.csv" "$tmp/added$i.csv"; done
: >"$tmp/before"; : >"$tmp/after"
for i in 1 2 3 4; do
  "$bin" run "${twelve[@]}" --list --shard "$i/4" | cut -f2 | sed "s/\$/ $i/" >>"$tmp/before"
  "$bin" run "$tmp"/added*.csv "${twelve[@]}" --list --shard "$i/4" | cut -f2 | sed "s/\$/ $i/" >>"$tmp/after"
done
moved=$(join <(sort "$tmp/before") <(sort "$tmp/after") | awk '$2 != $3' | wc -l)
kept=$(join <(sort "$tmp/before") <(sort "$tmp/after") | wc -l)
check "adding 4 inputs to 12 moved $moved of the $kept old ones (at most 5)" [ "$kept" -eq 12 -a "$moved" -le 5 ]

# Stopped: SIGTERM to the process group of a run of 4 recordings (as
# Ctrl-C or scancel) while one is being made, then SIGKILL (no handler
# runs); no folder is left half made, and the same command finishes them,
# the same bytes as the reference's.
four=("$tmp"/in/t0[1-4].csv)
for sig in TERM KILL; do
  rm -rf "$tmp/K"
  setsid "$bin" run "${four[@]}" --out "$tmp/K" --shard 1/1 "${opts[@]}" >/dev/null 2>"$tmp/kerr" &
  pid=$!
  for _ in $(seq 1 400); do
    ls -d "$tmp/K"/.*.part-* >/dev/null 2>&1 && [ -n "$(ls "$tmp/K" | grep -v shard)" ] && break
    sleep 0.05
  done
  left=$(ls "$tmp/K" | grep -vc shard)
  kill -s "$sig" -- "-$pid"
  wait "$pid" 2>/dev/null
  half=""
  for d in "$tmp/K"/*/; do [ -f "$d/status.txt" ] || half="$half $d"; done
  check "SIG$sig mid-run: every recording folder left is whole ($(ls "$tmp/K" | grep -vc shard) of 4, status.txt in each)" \
    [ -z "$half" -a "$left" -ge 1 -a "$(ls "$tmp/K" | grep -vc shard)" -lt 4 ]
  if [ "$sig" = TERM ]; then
    check "SIGTERM: no part and no temporary left" \
      [ -z "$(ls -A "$tmp/K" | grep -e '\.part-' -e 'tmp-')" ]
  fi
  "$bin" run "${four[@]}" --out "$tmp/K" --shard 1/1 "${opts[@]}" >/dev/null 2>&1
  same=1
  for k in t01 t02 t03 t04; do diff -r "$tmp/ref/$k" "$tmp/K/$k" >/dev/null || same=0; done
  check "after SIG$sig the same command finishes the 4, no part left, the reference's bytes" \
    [ "$same" -eq 1 -a -z "$(ls -A "$tmp/K" | grep -e '\.part-' -e 'tmp-')" ]
done

# In a Slurm array task: the shard from its variables, said on stderr.
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=3 \
  "$bin" run "$tmp/in" --list "${opts[@]}" >"$tmp/slurm2" 2>"$tmp/err"
check "task 1 of an array 0-3 is shard 2/4: $(cat "$tmp/err")" cmp -s "$tmp/slurm2" "$tmp/list2"
grep -q '^glissando: note: run: shard 2/4 from the Slurm array' "$tmp/err" || bad "no note of the Slurm shard: $(cat "$tmp/err")"
SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=4 \
  "$bin" run "$tmp/in" --list "${opts[@]}" >"$tmp/slurm3" 2>/dev/null
check "task 7 of an array of 4 from 5 (_COUNT) is shard 3/4" cmp -s "$tmp/slurm3" "$tmp/list3"

# Bad usage: one line, exit 2, nothing written.
for s in 0/4 5/4 x 1/0 2/ /4 -1/4 2/4/1 1.5/4; do
  expect_fail 2 "shard '$s': give I/N" "$tmp/N" -- "$bin" run "$tmp/in" --out "$tmp/N" --shard "$s"
done
expect_fail 2 'not one of a range without gaps' "$tmp/N" -- env SLURM_ARRAY_TASK_ID=3 \
  SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=9 SLURM_ARRAY_TASK_STEP=2 "$bin" run "$tmp/in" --out "$tmp/N"
expect_fail 2 'give one' "$tmp/N" -- "$bin" run "$tmp/in" --out "$tmp/N" --shard 1/2 --only t01
expect_fail 2 'only nosuch: no recording' "$tmp/N" -- "$bin" run "$tmp/in" --out "$tmp/N" --only nosuch
expect_fail 2 'merge: .*/N: No such file' "$tmp/N" -- "$bin" run --merge "$tmp/N"
mkdir -p "$tmp/E"
expect_fail 2 'holds no shard record' -- "$bin" run --merge "$tmp/E"
mkdir -p "$tmp/F" && echo notes >"$tmp/F/notes.md"
expect_fail 2 'F/notes.md is not glissando.s: not the folder of a run' -- "$bin" run --merge "$tmp/F"
check "... and nothing written there" [ "$(ls "$tmp/F")" = notes.md ]
expect_fail 2 'takes no --out' -- "$bin" run --merge "$tmp/S" --out "$tmp/S"
cp -r "$tmp/S" "$tmp/T"
"$bin" run "$tmp/in" "$tmp/added1.csv" --out "$tmp/T" --shard 2/4 "${opts[@]}" >/dev/null 2>&1
expect_fail 2 'different batches' -- "$bin" run --merge "$tmp/T"
printf '# glissando run: shard 1 of 4\nshard=1/4\ninputs=3\n' >"$tmp/T/shard-1-of-4.txt"
rm "$tmp/T/shard-2-of-4.txt"
expect_fail 2 'not a shard record' -- "$bin" run --merge "$tmp/T"
finish
