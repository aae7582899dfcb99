#!/usr/bin/env bash
# glissando run over 20 mixed inputs (4 videos, 14 trajectories, a corrupt
# file, a video without a glottis): 18 reports, two rows that name the
# failure, exit 1; a second run does no work and changes no file (names,
# sizes, times of change and checksums of every file); --jobs 2 writes
# the same bytes as --jobs 1 (every file but run.log, the one place of
# time stamps); the manifest's per-recording frame rate is used.
bin="$1"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"

make_batch "$tmp/in" 4 14 1 || finish
check "20 inputs" [ "$(ls "$tmp/in" | wc -l)" -eq 20 ]

"$bin" run "$tmp/in" --out "$tmp/A" --jobs 2 --mm-per-px 0.04 >"$tmp/out" 2>"$tmp/err"
rc=$?
check "run exits 1 when some inputs failed (exit $rc): $(cat "$tmp/out")" [ "$rc" -eq 1 ]
reports=$(find "$tmp/A" -name report.pdf | wc -l)
check "18 reports ($reports)" [ "$reports" -eq 18 ]
rows=$(grep -vc '^#' "$tmp/A/summary.csv")
check "summary.csv: a header and 20 rows ($((rows - 1)))" [ "$rows" -eq 21 ]
check "two failure rows" [ "$(grep -c ',failed,' "$tmp/A/summary.csv")" -eq 2 ]
grep -q '^corrupt,.*,failed,extract,.*not a video FFmpeg can read' "$tmp/A/summary.csv" \
  && ok "the corrupt file's row: $(grep '^corrupt,' "$tmp/A/summary.csv" | cut -d, -f4-6)" \
  || bad "corrupt row: $(grep '^corrupt,' "$tmp/A/summary.csv")"
grep -q '^noglottis,.*,failed,extract,.*no glottis found' "$tmp/A/summary.csv" \
  && ok "the row of the video without a glottis: $(grep '^noglottis,' "$tmp/A/summary.csv" | cut -d, -f4-6)" \
  || bad "noglottis row: $(grep '^noglottis,' "$tmp/A/summary.csv")"
check "stderr names both failures" [ "$(grep -c '^glissando: run: ' "$tmp/err")" -eq 2 ]
# Every ok row has its numbers: f0 in the simulated range, Q around the
# glides' (0.9 to 1.3 +- the fit), Ps mean near the simulated 7 to 12 cm H2O.
awk -F, '/^#/ || /^name,/ { next } $4 == "ok" && !($7 > 80 && $8 < 400 && $9 > 0.7 && $10 < 1.6 && $11 > 5 && $11 < 14 && $15 > 0 && $15 <= 1 && $20 != "") { print; bad = 1 } END { exit bad }' \
  "$tmp/A/summary.csv" >"$tmp/badrows" \
  && ok "every ok row: f0, Q and Ps in the simulated ranges, an open quotient, its report" \
  || bad "rows out of range: $(cat "$tmp/badrows")"

# A second run: nothing to do, no file touched.
snapshot() { (cd "$1" && find . -type f -printf '%p %s %T@\n' | sort && find . -type f -exec md5sum {} + | sort); }
snapshot "$tmp/A" >"$tmp/before"
"$bin" run "$tmp/in" --out "$tmp/A" --jobs 2 --mm-per-px 0.04 >"$tmp/out2" 2>/dev/null
rc=$?
snapshot "$tmp/A" >"$tmp/after"
grep -q ' 0 worked on' "$tmp/out2" && [ "$rc" -eq 1 ] \
  && ok "second run: $(cat "$tmp/out2")" || bad "second run (exit $rc): $(cat "$tmp/out2")"
check "second run changed no file ($(wc -l <"$tmp/before") lines of names, sizes, times, checksums)" \
  cmp -s "$tmp/before" "$tmp/after"

# One input changed: only it is worked on again.
sleep 0.01
touch "$tmp/in/t05.csv"
"$bin" run "$tmp/in" --out "$tmp/A" --jobs 2 --mm-per-px 0.04 >"$tmp/out3" 2>/dev/null
grep -q ' 1 worked on' "$tmp/out3" && ok "a changed input is redone alone: $(cat "$tmp/out3")" \
  || bad "after touching t05.csv: $(cat "$tmp/out3")"

# --jobs 1 writes the same bytes as --jobs 2 (A: every recording worked
# on with --jobs 2).
"$bin" run "$tmp/in" --out "$tmp/B" --jobs 1 --mm-per-px 0.04 >"$tmp/out4" 2>/dev/null
files=$(cd "$tmp/B" && find . -type f | wc -l)
if diff -r -x run.log "$tmp/A" "$tmp/B" >"$tmp/diff"; then
  ok "--jobs 1 and --jobs 2: the same $files files, byte for byte (run.log aside)"
else
  bad "--jobs 1 and 2 differ: $(head -5 "$tmp/diff")"
fi
check "run.log holds the time stamps: 20 recordings and the run's line" \
  [ "$(grep -c 'Z ' "$tmp/B/run.log")" -eq 21 ]
check "no time stamp elsewhere (no 20YY-MM-DD in any other file but the PDFs' dates)" \
  [ -z "$(cd "$tmp/B" && grep -rlE '20[0-9]{2}-[0-9]{2}-[0-9]{2}T' --exclude=run.log . )" ]

# A manifest: its row's frame rate for a Matroska clip whose container
# says 1000 fps (FFmpeg's millisecond time base).
"$bin" render "$tmp/in/t01.csv" -o "$tmp/m.mkv" --codec ffv1 --size 160x160 --length 100 >/dev/null 2>&1
printf 'path,fps,mm_per_px,side\nm.mkv,4000,0.04,\n%s,,,left\n' "$tmp/in/t02.csv" >"$tmp/manifest.csv"
"$bin" run --manifest "$tmp/manifest.csv" --out "$tmp/M" >"$tmp/out5" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 0 ] && grep -q '^# fs_hz=4000$' "$tmp/M/m/traj.csv" && grep -q '^# side=left$' "$tmp/M/t02/params.csv" \
  && ok "manifest: fps 4000 and side left used: $(cat "$tmp/out5")" \
  || bad "manifest (exit $rc): $(cat "$tmp/out5" "$tmp/err")"
printf 'path,fps\nm.mkv,4000\n' >"$tmp/bad_manifest.csv"
expect_fail 2 'header must be path,fps,mm_per_px,side' -- "$bin" run --manifest "$tmp/bad_manifest.csv" --out "$tmp/N"
printf 'path,fps,mm_per_px,side\nm.mkv,fast,,\n' >"$tmp/bad_manifest.csv"
expect_fail 2 "fps 'fast' is not a number" -- "$bin" run --manifest "$tmp/bad_manifest.csv" --out "$tmp/N"
expect_fail 2 'give --out DIR' -- "$bin" run "$tmp/in"
expect_fail 2 'jobs 0' -- "$bin" run "$tmp/in" --out "$tmp/N" --jobs 0
finish
