#!/usr/bin/env bash
# glissando analyze from the command line: the frames and cycles files
# (columns, metadata, values of a simulated glide), WAV input, a clip
# shorter than one window, and every bad option or input gives the right
# exit code, one 'glissando: ' line and no output file.
bin="$1"
shared="$2"
. "$(dirname "$0")/lib.sh"

# A simulated glide, Q 1 -> 2 (about 145 -> 260 Hz), with camera noise.
"$bin" simulate --duration 0.5 --fs 4000 --q 1:2 --ps 12 --noise 0.01 \
  --quant 0.02 -o "$tmp/traj.csv" 2>"$tmp/err" || bad "simulate: $(cat "$tmp/err")"

if "$bin" analyze "$tmp/traj.csv" -o "$tmp/frames.csv" --cycles "$tmp/cycles.csv" \
   2>"$tmp/err"; then
  ok "analyze runs"
else
  bad "analyze failed: $(cat "$tmp/err")"
fi
if grep -qx 'time_s,f0_left_hz,f0_right_hz,env_left_mm,env_right_mm,voiced' "$tmp/frames.csv" \
   && grep -q '^# fs_hz=4000$' "$tmp/frames.csv" && grep -q '^# window_s=' "$tmp/frames.csv" \
   && grep -q '^# hop_s=0.005$' "$tmp/frames.csv" \
   && grep -q "^# source=$tmp/traj.csv$" "$tmp/frames.csv"; then
  ok "frames: header and metadata"
else
  bad "frames: header or metadata missing"
fi
# 0.5 s, 50 ms window, 5 ms hop: 90 frames, all voiced, f0 rising from
# about 145 to 260 Hz on both sides, envelope in mm.
if awk -F, '!/^#/ && NR > 1 && $1 != "time_s" {
      n++; if ($6 != 1) bad++;
      if (n == 1) { f1 = $2; }
      fl = $2; if ($2 - $3 > 0.01 * $2 || $3 - $2 > 0.01 * $2) bad++;
      if ($4 < 0.1 || $4 > 2) bad++ }
    END { exit !(n == 90 && !bad && f1 > 130 && f1 < 160 && fl > 240 && fl < 280) }' \
    "$tmp/frames.csv"; then
  ok "frames: 90 voiced frames, f0 glides up, sides agree, envelope in mm"
else
  bad "frames: unexpected values: $(grep -v '^#' "$tmp/frames.csv" | sed -n '2p;$p' | tr '\n' ' ')"
fi
if grep -qx 'start_s,end_s,side,f0_hz,peak_mm,open_quotient' "$tmp/cycles.csv" \
   && grep -q '^# phase_difference_cycles=' "$tmp/cycles.csv" \
   && awk -F, '!/^#/ && $1 != "start_s" { n[$3]++; if ($4 < 120 || $4 > 280 || $6 <= 0 || $6 > 1) bad++ }
        END { exit !(n["left"] > 80 && n["right"] > 80 && !bad) }' "$tmp/cycles.csv"; then
  ok "cycles: header, phase difference, plausible cycles on both sides"
else
  bad "cycles file: $(sed -n '1,3p' "$tmp/cycles.csv" | tr '\n' ' ')"
fi
# The symmetric model: no phase difference.
ph=$(sed -n 's/^# phase_difference_cycles=//p' "$tmp/cycles.csv")
if awk -v p="$ph" 'BEGIN { exit !(p > -0.02 && p < 0.02) }'; then
  ok "symmetric model: phase difference $ph cycle"
else
  bad "symmetric model: phase difference $ph"
fi

# One side only: the other side's columns are nan.
awk -F, '/^#/ { print; next } { print $1 "," $2 }' "$tmp/traj.csv" >"$tmp/left.csv"
if "$bin" analyze "$tmp/left.csv" -o "$tmp/lf.csv" 2>"$tmp/err" \
   && awk -F, '!/^#/ && $1 != "time_s" { if ($3 != "nan" || $5 != "nan" || $2 == "nan") bad++; n++ }
        END { exit !(n == 90 && !bad) }' "$tmp/lf.csv"; then
  ok "left side only: right columns are nan"
else
  bad "left side only: $(cat "$tmp/err") $(grep -v '^#' "$tmp/lf.csv" | sed -n 2p)"
fi

# Flat input: all frames unvoiced, f0 and envelope nan.
awk 'BEGIN { print "time_s,left_mm,right_mm"; for (i = 0; i < 2000; i++) printf "%.6f,0.178600,0.178600\n", i / 4000 }' >"$tmp/flat.csv"
if "$bin" analyze "$tmp/flat.csv" -o "$tmp/ff.csv" 2>"$tmp/err" \
   && awk -F, '!/^#/ && $1 != "time_s" { if ($2 != "nan" || $4 != "nan" || $6 != 0) bad++; n++ }
        END { exit !(n > 50 && !bad) }' "$tmp/ff.csv"; then
  ok "flat input: every frame unvoiced, f0 and envelope nan"
else
  bad "flat input: $(cat "$tmp/err")"
fi

# A clip shorter than one window: one frame per cycle (a note on stderr),
# as many as the left cycles measured.
head -n 200 "$tmp/traj.csv" >"$tmp/clip.csv"
if "$bin" analyze "$tmp/clip.csv" -o "$tmp/cf.csv" --cycles "$tmp/cc.csv" 2>"$tmp/err" \
   && [ "$(grep -vc '^#' "$tmp/cf.csv")" -eq $(( $(grep -v '^#' "$tmp/cc.csv" | grep -c ',left,') + 1 )) ] \
   && grep -q 'shorter than one analysis window' "$tmp/err" \
   && [ "$(grep -v '^#' "$tmp/cc.csv" | grep -c ',left,')" -ge 2 ]; then
  ok "short clip: one frame per cycle, a note, cycles measured"
else
  bad "short clip: $(cat "$tmp/err")"
fi

# WAV input (EGG glide): one signal as left, right nan.
wav="$shared/egg/svd_1022-a_lhl-egg.wav"
if need_real "$wav" "WAV input"; then
  if "$bin" analyze "$wav" -o "$tmp/egg.csv" 2>"$tmp/err" && grep -q '^# unit=full_scale$' "$tmp/egg.csv" \
     && awk -F, '!/^#/ && $1 != "time_s" { n++; if ($3 != "nan") bad++; if ($6 == 1) v++ }
          END { exit !(n > 200 && v > 0.9 * n && !bad) }' "$tmp/egg.csv"; then
    ok "WAV input: frames of the EGG glide"
  else
    bad "WAV input: $(cat "$tmp/err")"
  fi
fi

# expect CODE PATTERN -- ARGS: exit code, one stderr line matching PATTERN,
# no output file.
expect() {
  local code="$1" pat="$2"; shift 3
  expect_fail "$code" "$pat" "$tmp/out.csv" "$tmp/outc.csv" -- "$bin" analyze "$@"
}
t="$tmp/traj.csv"
expect 2 "no output" -- "$t"
expect 2 "no input" -- -o "$tmp/out.csv"
expect 2 "unknown option" -- "$t" -o "$tmp/out.csv" --frobnicate
expect 2 "one input only" -- "$t" "$t" -o "$tmp/out.csv"
expect 2 "finite number" -- "$t" -o "$tmp/out.csv" --hop abc
expect 2 "two periods" -- "$t" -o "$tmp/out.csv" --window 0.01
expect 2 "must exceed fmin" -- "$t" -o "$tmp/out.csv" --fmin 500 --fmax 300
expect 2 "hop" -- "$t" -o "$tmp/out.csv" --hop 0
expect 2 "the input" -- "$t" -o "$t"
expect 2 "the input" -- "$t" -o "$tmp/out.csv" --cycles "$t"
expect 2 "same file" -- "$t" -o "$tmp/out.csv" --cycles "$tmp/out.csv"
expect 1 "cannot" -- "$tmp/missing.csv" -o "$tmp/out.csv" --cycles "$tmp/outc.csv"
printf 'time_s,left_mm\n0,0.1\n0.00025,x\n' >"$tmp/badcell.csv"
expect 1 "badcell.csv:3" -- "$tmp/badcell.csv" -o "$tmp/out.csv" --cycles "$tmp/outc.csv"
printf 'RIFF....WAVEjunk' >"$tmp/bad.wav"
expect 1 "bad.wav" -- "$tmp/bad.wav" -o "$tmp/out.csv"
expect 1 "" -- "$t" -o "$tmp/no/such/dir/out.csv"
cp "$tmp/frames.csv" "$tmp/keep.csv"
expect 1 "" -- "$t" -o "$tmp/keep2.csv" --cycles "$tmp/no/such/dir/c.csv"
if [ ! -e "$tmp/keep2.csv" ]; then
  ok "a failed --cycles output leaves no frames file either"
else
  bad "frames file written although the cycles file failed"
fi

finish
