#!/usr/bin/env bash
# glissando invert from the command line: outputs, summary, and bad input.
bin="$1"
. "$(dirname "$0")/lib.sh"

"$bin" simulate --duration 0.27 --fs 3704 --q 1:2 --ps 8:15 --ramp cosine \
  --noise 0.01 --quant 0.02 -o "$tmp/rec.csv" 2>/dev/null || bad "simulate"
if "$bin" invert "$tmp/rec.csv" -o "$tmp/params.csv" --fit "$tmp/fit.csv" \
     --summary "$tmp/sum.json" 2>"$tmp/err"; then
  head=$(grep -v '^#' "$tmp/params.csv" | head -1)
  # Both sides in the recording: fitted jointly by default.
  want="time_s,f0_exp_hz,f0_model_hz,env_exp_mm,env_model_mm,Q,ps_cmH2O,ps_mean_cmH2O,m1_g,m2_g,k1_N_per_m,k2_N_per_m,kc_N_per_m,Q_right,q_asym,m1_right_g,m2_right_g,k1_right_N_per_m,k2_right_N_per_m,kc_right_N_per_m,a0_mm2,xi0_mm,a02_mm2,xi02_mm,Q_lo,Q_hi,ps_lo_cmH2O,ps_hi_cmH2O,q_asym_lo,q_asym_hi,Q_right_lo,Q_right_hi,ps_rel,ps_rel_lo,ps_rel_hi,ps_model_cmH2O,ps_scale,flags"
  [ "$head" = "$want" ] && ok "PARAMS header (both sides)" || bad "PARAMS header: $head"
  [ "$(grep -v '^#' "$tmp/fit.csv" | head -1)" = "time_s,exp_left_mm,model_left_mm,exp_right_mm,model_right_mm" ] \
    && ok "FIT header (both sides)" || bad "FIT header: $(grep -v '^#' "$tmp/fit.csv" | head -1)"
  for key in correlation_left correlation_right phase_lr_exp_deg phase_lr_model_deg; do
    grep -q "\"$key\"" "$tmp/sum.json" || bad "summary lacks $key"
  done
  rows=$(grep -v '^#' "$tmp/params.csv" | tail -n +2 | wc -l)
  [ "$rows" -ge 40 ] && ok "PARAMS has $rows frames" || bad "PARAMS rows $rows"
  [ "$(grep -vc '^#' "$tmp/fit.csv")" -eq 1001 ] && ok "FIT has 1000 samples" || bad "FIT rows"
  for key in method converged iterations simulations correlation f0_rel_rms env_rel_rms elapsed_s samples fs_hz; do
    grep -q "\"$key\"" "$tmp/sum.json" || bad "summary lacks $key"
  done
  corr=$(sed -n 's/.*"correlation":[[:space:]]*\([0-9.]*\).*/\1/p' "$tmp/sum.json")
  awk -v c="$corr" 'BEGIN{exit !(c >= 0.98)}' && ok "summary correlation $corr >= 0.98" \
    || bad "correlation $corr"
  # Q at mid-glide against the cosine ramp's truth 1 + (1 - cos(pi t / T)) / 2.
  line=$(awk -F, '!/^#/ && $1+0 > 0.13 && $1+0 < 0.14 {print $1, $6; exit}' "$tmp/params.csv")
  if awk -v l="$line" 'BEGIN { split(l, a, " "); q0 = 1 + (1 - cos(3.14159265358979 * a[1] / 0.27)) / 2;
         printf "     t %s s: Q %s, truth %.5f\n", a[1], a[2], q0;
         exit !(a[2] / q0 > 0.997 && a[2] / q0 < 1.003) }'; then
    ok "Q at mid-glide within 0.3 % of the truth"
  else
    bad "Q at mid-glide: $line"
  fi
else
  bad "invert failed: $(cat "$tmp/err")"
fi

# Honest status: stopped after one pass, the run is not
# converged, and the warning's count of flagged frames is the summary's
# frames_flagged and the flags column's.
if "$bin" invert "$tmp/rec.csv" --side left --max-passes 1 -o "$tmp/p1.csv" \
     --summary "$tmp/s1.json" 2>"$tmp/err1"; then
  warn=$(grep 'did not converge' "$tmp/err1")
  n_warn=$(echo "$warn" | sed -n 's/.* \([0-9]*\) of [0-9]* frames flagged.*/\1/p')
  n_sum=$(sed -n 's/.*"frames_flagged":[[:space:]]*\([0-9]*\).*/\1/p' "$tmp/s1.json")
  n_col=$(grep -v '^#' "$tmp/p1.csv" | tail -n +2 | awk -F, '$NF != "ok"' | wc -l)
  conv=$(sed -n 's/.*"converged":[[:space:]]*\([a-z]*\).*/\1/p' "$tmp/s1.json")
  if [ "$conv" = false ] && [ -n "$n_warn" ] && [ "$n_warn" = "$n_sum" ] && [ "$n_sum" = "$n_col" ] \
     && grep -q '"status"' "$tmp/s1.json"; then
    ok "one pass: not converged; warning, summary and flags all count $n_sum frames"
  else
    bad "one pass: converged=$conv, warning '$warn', frames_flagged $n_sum, flags column $n_col"
  fi
else
  bad "invert --max-passes 1 failed: $(cat "$tmp/err1")"
fi

# One side asked for: the symmetric model, SPEC's columns.
if "$bin" invert "$tmp/rec.csv" --side left -o "$tmp/p1.csv" --fit "$tmp/f1.csv" 2>"$tmp/err"; then
  want="time_s,f0_exp_hz,f0_model_hz,env_exp_mm,env_model_mm,Q,ps_cmH2O,ps_mean_cmH2O,m1_g,m2_g,k1_N_per_m,k2_N_per_m,kc_N_per_m,a0_mm2,xi0_mm,a02_mm2,xi02_mm,Q_lo,Q_hi,ps_lo_cmH2O,ps_hi_cmH2O,ps_rel,ps_rel_lo,ps_rel_hi,ps_model_cmH2O,ps_scale,flags"
  [ "$(grep -v '^#' "$tmp/p1.csv" | head -1)" = "$want" ] && ok "PARAMS header (--side left)" \
    || bad "PARAMS header (--side left): $(grep -v '^#' "$tmp/p1.csv" | head -1)"
  [ "$(grep -v '^#' "$tmp/f1.csv" | head -1)" = "time_s,exp_mm,model_mm" ] && ok "FIT header (--side left)" \
    || bad "FIT header (--side left)"
  grep -q "warning.*degrees" "$tmp/err" && bad "a symmetric recording warned: $(cat "$tmp/err")" \
    || ok "no asymmetry warning on a symmetric recording"
else
  bad "invert --side left failed: $(cat "$tmp/err")"
fi
"$bin" simulate --duration 0.27 --fs 3704 --q 1:1.3 --ps 8:12 --q-asym 0.85 \
  -o "$tmp/asym.csv" 2>/dev/null || bad "simulate --q-asym"
if "$bin" invert "$tmp/asym.csv" --side right -o "$tmp/p3.csv" 2>"$tmp/err"; then
  grep -q "warning.*the right side lags the left by" "$tmp/err" \
    && ok "one side of an asymmetric recording: warned" || bad "no asymmetry warning: $(cat "$tmp/err")"
else
  bad "invert --side right failed: $(cat "$tmp/err")"
fi

# Figures and voice of the fit.
if "$bin" invert "$tmp/rec.csv" -o "$tmp/p2.csv" --plot "$tmp/fig" --wav "$tmp/v.wav" 2>/dev/null; then
  for f in trajectories f0 mass_tension pressure fit; do
    for ext in png svg pdf; do
      [ -s "$tmp/fig/$f.$ext" ] || bad "no figure $f.$ext"
    done
    head -c 8 "$tmp/fig/$f.png" | od -An -c | grep -q 'P   N   G' || bad "$f.png is not a PNG"
  done
  ok "invert --plot writes trajectories, f0, mass_tension, pressure, fit (PNG, SVG, PDF)"
  [ "$(head -c 4 "$tmp/v.wav")" = "RIFF" ] && ok "invert --wav writes a WAV" || bad "no WAV"
else
  bad "invert --plot --wav failed"
fi
# plot redraws from invert's own tables, 'nan' cells included (an
# unfitted frame's, as invert writes them: the last frame made one).
awk -F, -v OFS=, '/^#/ || /^time_s/ { print; next } { rows[++n] = $0 }
  END { for (i = 1; i < n; i++) print rows[i]; nc = split(rows[n], c, ",");
        line = c[1]; for (j = 2; j < nc; j++) line = line ",nan"; print line ",unvoiced" }' \
  "$tmp/params.csv" >"$tmp/params_nan.csv"
grep -q ',nan,' "$tmp/params_nan.csv" || bad "expected nan cells in the edited PARAMS"
if "$bin" plot --params "$tmp/params_nan.csv" --fit "$tmp/fit.csv" -o "$tmp/replot" >/dev/null 2>&1 \
   && [ -s "$tmp/replot/pressure.png" ] && [ -s "$tmp/replot/fit.png" ]; then
  ok "plot redraws invert's PARAMS (with nan cells) and FIT"
else
  bad "plot --params on invert's output"
fi
if "$bin" verify --case stationary --out "$tmp/ver" --plot >/dev/null 2>&1 \
   && [ -s "$tmp/ver/stationary/verify_truth_vs_estimate.png" ] && [ -s "$tmp/ver/stationary/summary.json" ]; then
  ok "verify --out --plot writes the truth-vs-estimate figure and the summary"
else
  bad "verify --out --plot"
fi

# The time-dependent fit through the defaults, both columns as simulate writes them
# (the two-sided fit): Ps tremor +-20 % at 5 Hz while Q glides 1 -> 1.5
# over 1 s. Median |dPs|/Ps and |dQ|/Q over the central 90 % against the
# schedule's formulas; converged; the intervals of both sides written.
awk 'BEGIN { print "time_s,Q,ps_cmH2O"; for (i = 0; i <= 2000; i++) { t = i * 0.0005;
  printf "%.5f,%.6f,%.6f\n", t, 1 + 0.5 * t, 8 * (1 + 0.2 * sin(2 * 3.14159265358979 * 5 * t)) } }' \
  >"$tmp/trem_s.csv"
if "$bin" simulate --schedule "$tmp/trem_s.csv" -o "$tmp/trem.csv" 2>/dev/null &&
   "$bin" invert "$tmp/trem.csv" -o "$tmp/trem_p.csv" --summary "$tmp/trem.json" 2>"$tmp/err"; then
  awk -F, '/^#/ {next} !h {for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next}
    { t = $c["time_s"]; if (t < 0.05 || t > 0.95) next;
      p = $c["ps_cmH2O"]; q = $c["Q"]; if (p == "nan") { print 1, 1; next }
      ep = p / (8 * (1 + 0.2 * sin(2 * 3.14159265358979 * 5 * t))) - 1; eq = q / (1 + 0.5 * t) - 1;
      print (ep < 0 ? -ep : ep), (eq < 0 ? -eq : eq) }' "$tmp/trem_p.csv" >"$tmp/trem_e"
  median_of() { cut -d' ' -f"$1" "$tmp/trem_e" | sort -g | awk '{v[NR] = $1} END {print NR ? v[int((NR + 1) / 2)] : ""}'; }
  mp=$(median_of 1); mq=$(median_of 2)
  conv=$(sed -n 's/.*"converged":[[:space:]]*\([a-z]*\).*/\1/p' "$tmp/trem.json" | head -1)
  awk -v p="$mp" -v q="$mq" 'BEGIN { exit !(p != "" && p + 0 <= 0.03 && q + 0 <= 0.003) }' &&
    [ "$conv" = true ] && grep -q ',q_asym_lo,q_asym_hi,Q_right_lo,Q_right_hi,ps_rel,' "$tmp/trem_p.csv" &&
    ok "both sides by default, Ps tremor 5 Hz +-20 %: median |dPs|/Ps $mp (<= 0.03), |dQ|/Q $mq, converged $conv, intervals of both sides" ||
    bad "both sides by default, Ps tremor 5 Hz +-20 %: median |dPs|/Ps $mp (bar 0.03), |dQ|/Q $mq (bar 0.003), converged '$conv'; $(cat "$tmp/err")"
else
  bad "simulate/invert of the tremor: $(cat "$tmp/err")"
fi
# The paper method computes no intervals: no columns, and it says so.
if "$bin" invert "$tmp/rec.csv" --method paper --side left --max-iterations 40 \
     -o "$tmp/pp.csv" 2>"$tmp/err"; then
  ! grep -v '^#' "$tmp/pp.csv" | head -1 | grep -q 'Q_lo' &&
    grep -q '^# no 95 % intervals' "$tmp/pp.csv" && grep -q 'no 95 % intervals' "$tmp/err" &&
    ok "paper: no interval columns, and the table and stderr say so" ||
    bad "paper: interval columns or no word of them: $(grep -v '^#' "$tmp/pp.csv" | head -1); $(cat "$tmp/err")"
else
  bad "invert --method paper: $(cat "$tmp/err")"
fi

expect() { # code pattern -- args
  local code="$1" pat="$2"; shift 3
  expect_fail "$code" "$pat" "$tmp/out.csv" -- "$bin" invert "$@"
}
expect 2 "give an input" -- -o "$tmp/out.csv"
expect 2 "method" -- "$tmp/rec.csv" -o "$tmp/out.csv" --method best
expect 2 "side" -- "$tmp/rec.csv" -o "$tmp/out.csv" --side both
expect 2 "is the input" -- "$tmp/rec.csv" -o "$tmp/rec.csv"
expect 1 "cannot open" -- "$tmp/none.csv" -o "$tmp/out.csv"
printf 'time_s,left_mm\n0,0.2\n0.00025,0.2\n0.0005,0.2\n' >"$tmp/short.csv"
expect 1 "no phonation" -- "$tmp/short.csv" -o "$tmp/out.csv"
awk 'BEGIN{print "time_s,left_mm"; for(i=0;i<1000;i++) printf "%.6f,0.2\n", i/4000}' >"$tmp/flat.csv"
expect 1 "no phonation" -- "$tmp/flat.csv" -o "$tmp/out.csv"
awk 'BEGIN{print "time_s,right_mm"; for(i=0;i<1000;i++) printf "%.6f,0.2\n", i/4000}' >"$tmp/right.csv"
expect 1 "no left trajectory" -- "$tmp/right.csv" -o "$tmp/out.csv" --side left

# Ps's scale: the options' errors, and scales the recording cannot give.
ex=examples/pitch_raise.csv
[ -f "$ex" ] || ex="$(dirname "$0")/../examples/pitch_raise.csv"
expect 2 "--ps-reference '-3': give a measured pressure" -- "$ex" -o "$tmp/out.csv" --ps-reference -3
expect 2 "--ps-reference '8+-x'" -- "$ex" -o "$tmp/out.csv" --ps-reference 8+-x
expect 2 "--ps-reference '8@0.3:0.1'" -- "$ex" -o "$tmp/out.csv" --ps-reference 8@0.3:0.1
expect 2 "--ps-scale reference: give the pressure" -- "$ex" -o "$tmp/out.csv" --ps-scale reference
expect 2 "--calibration 'bogus'" -- "$ex" -o "$tmp/out.csv" --calibration bogus
expect 1 "length scale needs the vibrating length" -- "$ex" -o "$tmp/out.csv" --ps-scale length
expect 1 "length mass rule needs the vibrating length" -- "$ex" -o "$tmp/out.csv" --mass-rule length
expect 1 "span 5-6 s holds no fitted frame" -- "$ex" -o "$tmp/out.csv" --ps-reference 8@5:6
# A reference sets the absolute scale: the mean of Ps over the frames is it,
# and ps_rel is the same as without it.
"$bin" invert "$ex" -o "$tmp/ref.csv" --ps-reference 20+-2% 2>/dev/null &&
  "$bin" invert "$ex" -o "$tmp/noref.csv" 2>/dev/null &&
  awk -F, 'FNR == 1 { f++ } /^#/ { next } !(f in h) { h[f] = 1; for (i = 1; i <= NF; i++) c[f, $i] = i; next }
    f == 1 { p = $c[1, "ps_cmH2O"]; if (p != "nan") { s += p; n++ }; r1[FNR] = $c[1, "ps_rel"] }
    f == 2 { d = r1[FNR] - $c[2, "ps_rel"]; if (d < 0) d = -d; if (d > dm) dm = d }
    END { exit !(n > 0 && (s / n) / 20 - 1 < 1e-4 && 1 - (s / n) / 20 < 1e-4 && dm < 1e-5) }' \
    "$tmp/ref.csv" "$tmp/noref.csv" && grep -q '^# ps_scale=reference$' "$tmp/ref.csv" &&
  ok "--ps-reference 20: the frames' mean Ps is 20 cm H2O, ps_rel unchanged, the scale named" ||
  bad "--ps-reference 20: the mean Ps or ps_rel off, or the scale not named"
# A measured length no human fold has contradicts the calibration: warned,
# with the factor; a plausible one is not.
for L in 2 14; do
  awk -F, -v L="$L" '/^#/ { print; next } !h { print $0 ",glottal_length_mm"; h = 1; next }
    { print $0 "," L }' "$ex" >"$tmp/len$L.csv"
  "$bin" invert "$tmp/len$L.csv" -o "$tmp/len$L.p.csv" --summary "$tmp/len$L.json" 2>"$tmp/len$L.err" ||
    bad "invert with glottal_length_mm $L: $(cat "$tmp/len$L.err")"
done
grep -q "warning: .*the vibrating length 2.0 mm is outside human folds' 3-25 mm: the calibration .* too small by at least x1.50" "$tmp/len2.err" &&
  grep -q '"glottal_length_warning"' "$tmp/len2.json" && ! grep -q 'vibrating length' "$tmp/len14.err" &&
  ! grep -q '"glottal_length_warning"' "$tmp/len14.json" &&
  ok "a 2 mm fold is warned of (the calibration looks x1.5 too small), a 14 mm one is not" ||
  bad "the length's plausibility: $(cat "$tmp/len2.err")"
finish
