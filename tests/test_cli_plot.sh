#!/usr/bin/env bash
# Figures and voice from the command line: simulate --plot/--wav, and
# glissando plot from saved CSVs; every bad option or file gives the right
# exit code, one 'glissando: ' line and no partial output.
bin="$1"
. "$(dirname "$0")/lib.sh"

is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
is_svg() { head -c 5 "$1" | grep -q '<?xml' && grep -q '<svg' "$1"; }
is_pdf() { [ "$(head -c 5 "$1")" = "%PDF-" ]; }
three() { # DIR NAME: the PNG, SVG and PDF of a figure
  is_png "$1/$2.png" && is_svg "$1/$2.svg" && is_pdf "$1/$2.pdf"
}
no_tmp() { [ -z "$(ls -A "$1" | grep 'tmp-')" ]; }

# expect CODE PATTERN -- ARGS: exit code, one stderr line matching PATTERN.
expect() {
  local code="$1" pat="$2"; shift 3
  expect_fail "$code" "$pat" -- "$bin" "$@"
}

# simulate --plot --wav
if "$bin" simulate --duration 0.1 --q 1:1.5 --ps 8:10 -o "$tmp/sim.csv" \
     --plot "$tmp/figs" --wav "$tmp/voice.wav" 2>"$tmp/err"; then
  three "$tmp/figs" simulation && ok "simulate --plot writes simulation.png/.svg/.pdf" \
    || bad "simulate --plot files: $(ls "$tmp/figs")"
  # 0.1 s at 44.1 kHz, 2 channels of 16 bits: 17640 bytes of samples.
  size=$(stat -c %s "$tmp/voice.wav")
  if [ "$(head -c 4 "$tmp/voice.wav")" = "RIFF" ] \
     && [ "$(dd if="$tmp/voice.wav" bs=1 skip=8 count=4 2>/dev/null)" = "WAVE" ] \
     && [ "$size" -ge 17684 ] && [ "$size" -le 17800 ]; then
    ok "simulate --wav writes a WAV of $size bytes (4410 stereo 16-bit frames)"
  else
    bad "simulate --wav: $size bytes"
  fi
  [ "$(grep -vc '^#' "$tmp/sim.csv")" -eq 401 ] && ok "the CSV is as without --plot" \
    || bad "CSV rows changed"
  no_tmp "$tmp/figs" && no_tmp "$tmp" && ok "no temporary files left" || bad "temporary files left"
else
  bad "simulate --plot --wav failed: $(cat "$tmp/err")"
fi
"$bin" help simulate | grep -q -- '--plot DIR' && "$bin" help simulate | grep -q -- '--wav FILE' \
  && ok "help simulate lists --plot and --wav" || bad "help simulate"

# glissando plot --traj: trajectories, and simulation for simulate's CSV
mkdir -p "$tmp/re"
if "$bin" plot --traj "$tmp/sim.csv" -o "$tmp/re" >"$tmp/out" 2>"$tmp/err"; then
  three "$tmp/re" trajectories && three "$tmp/re" simulation \
    && ok "plot --traj redraws trajectories and simulation" \
    || bad "plot --traj files: $(ls "$tmp/re")"
else
  bad "plot --traj failed: $(cat "$tmp/err")"
fi

# A parameter CSV, a truth schedule and a fit CSV, as invert/verify write.
awk 'BEGIN {
  print "# side=left"; print "time_s,f0_exp_hz,f0_model_hz,env_exp_mm,env_model_mm,Q,ps_cmH2O,m1_g,m2_g,k1_N_per_m,k2_N_per_m,kc_N_per_m";
  for (i = 0; i < 25; i++) { t = 0.01 + 0.01 * i; q = 1.5 + 2.2 * t / 0.27;
    printf "%.4f,%.3f,%.3f,%.4f,%.4f,%.5f,%.4f,%.6f,%.6f,%.4f,%.4f,%.4f\n", t, 127.3 * q, 127.3 * q * (1 + 0.003 * sin(i)),
      0.5, 0.49, q, 8 + 7 * t / 0.27 + 0.5 * sin(3 * i), 0.125 / q, 0.025 / q, 80 * q, 8 * q, 25 * q } }' >"$tmp/params.csv"
printf 'time_s,Q,ps_cmH2O\n0,1.5,8\n0.135,2.6,11.5\n0.27,3.7,15\n' >"$tmp/truth.csv"
awk 'BEGIN { print "# correlation=0.912"; print "# side=left"; print "time_s,exp_mm,model_mm";
  for (i = 0; i < 1000; i++) { t = i / 3704; f = 200 + 1100 * t; x = 0.25 + 0.25 * sin(6.2832 * f * t);
    printf "%.6f,%.4f,%.4f\n", t, x + 0.02 * sin(17 * i), x } }' >"$tmp/fit.csv"
mkdir -p "$tmp/p"
if "$bin" plot --params "$tmp/params.csv" --truth "$tmp/truth.csv" --fit "$tmp/fit.csv" \
     --traj "$tmp/sim.csv" -o "$tmp/p" >"$tmp/out" 2>"$tmp/err"; then
  okall=1
  for f in trajectories f0 mass_tension pressure verify_truth_vs_estimate fit simulation; do
    three "$tmp/p" "$f" || { okall=0; bad "plot: $f missing or malformed"; }
  done
  [ "$okall" -eq 1 ] && ok "plot --params --truth --fit --traj writes all seven figures"
  grep -q 'wrote .*/fit' "$tmp/out" && ok "plot says what it wrote" || bad "plot output: $(cat "$tmp/out")"
else
  bad "plot with params, truth, fit failed: $(cat "$tmp/err")"
fi

# --formats
mkdir -p "$tmp/fm"
"$bin" plot --fit "$tmp/fit.csv" --formats png -o "$tmp/fm" >/dev/null 2>&1
[ -e "$tmp/fm/fit.png" ] && [ ! -e "$tmp/fm/fit.svg" ] && [ ! -e "$tmp/fm/fit.pdf" ] \
  && ok "--formats png writes only the PNG" || bad "--formats png: $(ls "$tmp/fm")"
# The output folder is created.
"$bin" plot --fit "$tmp/fit.csv" --zoom 100:120 -o "$tmp/new" >/dev/null 2>&1 && three "$tmp/new" fit \
  && ok "plot creates its output folder; --zoom accepted" || bad "plot into a new folder"

# Usage errors: exit 2.
expect 2 "no output folder" -- plot --fit "$tmp/fit.csv"
expect 2 "nothing to draw" -- plot -o "$tmp/p"
expect 2 "unknown option" -- plot --frobnicate -o "$tmp/p"
expect 2 "needs --params" -- plot --truth "$tmp/truth.csv" --fit "$tmp/fit.csv" -o "$tmp/p"
expect 2 "formats" -- plot --fit "$tmp/fit.csv" --formats gif -o "$tmp/p"
expect 2 "zoom" -- plot --fit "$tmp/fit.csv" --zoom 30:10 -o "$tmp/p"
expect 2 "same file" -- simulate --duration 0.05 -o "$tmp/x.csv" --wav "$tmp/x.csv"

# Data errors: exit 1, nothing written.
expect 1 "cannot open" -- plot --traj "$tmp/missing.csv" -o "$tmp/e1"
printf 'time_s,exp_mm\n0,1\n0.001,2\n' >"$tmp/nofit.csv"
expect 1 "needs columns exp_mm and model_mm" -- plot --fit "$tmp/nofit.csv" -o "$tmp/e2"
[ -z "$(ls -A "$tmp/e2" 2>/dev/null)" ] && ok "a failed plot writes no figure" || bad "e2 not empty"
printf 'time_s,Q\n0,1\n' >"$tmp/noside.csv"
expect 1 "no column left_mm or right_mm" -- plot --traj "$tmp/noside.csv" -o "$tmp/e3"
printf 'time_s,f0_exp_hz\n0,abc\n' >"$tmp/badp.csv"
# The 95 % interval of Ps (ps_lo_cmH2O, ps_hi_cmH2O): drawn as two more
# dotted curves in the pressure figure, and not drawn without the columns.
awk -F, 'NR == 2 { print $0 ",ps_lo_cmH2O,ps_hi_cmH2O"; next }
  NR > 2 { printf "%s,%.4f,%.4f\n", $0, $7 - 0.3, $7 + 0.3; next } { print }' \
  "$tmp/params.csv" >"$tmp/params_band.csv"
dotted() { grep -o '<path style="[^"]*stroke-dasharray[^"]*"' "$1" | wc -l; }
if "$bin" plot --params "$tmp/params_band.csv" -o "$tmp/pband" >/dev/null 2>"$tmp/err" &&
   "$bin" plot --params "$tmp/params.csv" -o "$tmp/pnoband" >/dev/null 2>>"$tmp/err"; then
  nb=$(dotted "$tmp/pband/pressure.svg"); n0=$(dotted "$tmp/pnoband/pressure.svg")
  [ "$nb" -ge $((n0 + 2)) ] && ok "plot --params: the Ps interval drawn ($nb dotted paths, $n0 without the columns)" \
    || bad "plot --params: the Ps interval not drawn ($nb dotted paths, $n0 without the columns)"
else
  bad "plot --params with the Ps interval failed: $(cat "$tmp/err")"
fi
expect 1 "badp.csv:2:2: column f0_exp_hz: not a number" -- plot --params "$tmp/badp.csv" -o "$tmp/e4"
: >"$tmp/afile"
rm -f "$tmp/y.csv"
expect 1 "not a folder" -- simulate --duration 0.05 -o "$tmp/y.csv" --plot "$tmp/afile"
[ ! -e "$tmp/y.csv" ] && ok "a bad --plot fails before simulating (no CSV)" || bad "CSV written despite bad --plot"
expect 1 "not a folder" -- plot --fit "$tmp/fit.csv" -o "$tmp/afile"

finish
