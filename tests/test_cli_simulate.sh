#!/usr/bin/env bash
# glissando simulate from the command line: output format, and every bad
# option or schedule gives the right exit code, one 'glissando: ' line and
# no output file.
bin="$1"
. "$(dirname "$0")/lib.sh"

# expect CODE PATTERN -- ARGS: exit code, one stderr line matching PATTERN,
# no output file.
expect() {
  local code="$1" pat="$2"; shift 3
  expect_fail "$code" "$pat" "$tmp/out.csv" -- "$bin" simulate -o "$tmp/out.csv" "$@"
}

# A good run.
if "$bin" simulate --duration 0.1 --q 1:1.5 --ps 8:10 -o "$tmp/good.csv" 2>"$tmp/err"; then
  rows=$(grep -vc '^#' "$tmp/good.csv")
  if [ "$rows" -eq 401 ] && grep -q '^# fs_hz=4000$' "$tmp/good.csv" \
     && grep -q '^# rate_hz=100000$' "$tmp/good.csv" \
     && grep -q '^time_s,left_mm,right_mm,' "$tmp/good.csv"; then
    ok "simulate writes 400 samples with header and metadata"
  else
    bad "good run output: $rows rows"
  fi
else
  bad "good run failed: $(cat "$tmp/err")"
fi
"$bin" help simulate | grep -q 'usage: glissando simulate' && ok "help simulate" || bad "help simulate"
"$bin" simulate --help | grep -q -- '--q-asym' && ok "simulate --help" || bad "simulate --help"

expect 2 "duration" -- --duration 0
expect 2 "duration" -- --duration -1
expect 2 "finite number" -- --duration nan
expect 2 "fs" -- --fs 0
expect 2 "rate" -- --rate 0
expect 2 "integer multiple" -- --rate 90000
expect 2 "Q must be > 0" -- --q 0
expect 2 "Q must be > 0" -- --q 1:-2
expect 2 "pressure" -- --ps -1
expect 2 "finite number" -- --ps 8:nan
expect 2 "finite number" -- --q abc
expect 2 "q-asym" -- --q-asym 0
expect 2 "ramp" -- --ramp sine
expect 2 "theta" -- --theta soft
expect 2 "warmup" -- --warmup -1
expect 2 "noise" -- --noise -0.1
expect 2 "unknown option" -- --frobnicate 1
expect 2 "needs a value" -- --duration
expect 2 "replaces" -- --schedule x.csv --q 2

# Schedules with bad data: exit 1.
expect 1 "cannot open" -- --schedule "$tmp/missing.csv"
printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.1,1.2,9\n0.05,1.3,10\n' >"$tmp/dec.csv"
expect 1 "dec.csv:4: .*does not increase" -- --schedule "$tmp/dec.csv"
printf 'time_s,Q\n0,1\n0.1,1.2\n' >"$tmp/nocol.csv"
expect 1 "no column named ps_cmH2O" -- --schedule "$tmp/nocol.csv"
printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.1,abc,9\n' >"$tmp/text.csv"
expect 1 "text.csv:3:2: column Q: not a number" -- --schedule "$tmp/text.csv"
printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.1,1.2,NaN\n' >"$tmp/nan.csv"
expect 1 "nan.csv:3:3: column ps_cmH2O: not a finite number" -- --schedule "$tmp/nan.csv"
printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.1,0,9\n' >"$tmp/q0.csv"
expect 1 "q0.csv:3: Q = 0" -- --schedule "$tmp/q0.csv"
printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.1,1.1,-3\n' >"$tmp/neg.csv"
expect 1 "neg.csv:3: ps_cmH2O = -3" -- --schedule "$tmp/neg.csv"
printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.1,1.1\n' >"$tmp/short.csv"
expect 1 "short.csv:3:3: row has 2 cells" -- --schedule "$tmp/short.csv"
: >"$tmp/empty.csv"
expect 1 "empty file" -- --schedule "$tmp/empty.csv"

# A schedule that works, with q_asym, and a blow-up that writes nothing.
printf '# a glide\ntime_s,Q,ps_cmH2O,q_asym\n0,1,8,0.9\n0.05,1.4,10,0.9\n0.1,2,12,0.9\r\n' >"$tmp/good_sched.csv"
if "$bin" simulate --schedule "$tmp/good_sched.csv" -o "$tmp/s.csv" 2>"$tmp/err" \
   && [ "$(grep -vc '^#' "$tmp/s.csv")" -eq 401 ]; then
  ok "schedule run spans the knots (0.1 s)"
else
  bad "schedule run: $(cat "$tmp/err")"
fi
expect 1 "blew up .*model time" -- --q 60 --fs 100 --rate 100 --warmup 0
# Never over an input.
expect_in() {
  "$bin" simulate --schedule "$tmp/good_sched.csv" -o "$tmp/good_sched.csv" 2>"$tmp/err"
  [ $? -eq 2 ] && grep -q 'is the input' "$tmp/err" && grep -q '^time_s' "$tmp/good_sched.csv" \
    && ok "refuses to write over its input" || bad "wrote over its input"
}
expect_in
finish
