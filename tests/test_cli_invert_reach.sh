#!/usr/bin/env bash
# The model's reach: where the recording asks for more closure
# than the two-mass model can give (its open quotient stays above about
# 0.54 at any rest opening: docs/model.md), invert says so on stderr in one
# warning line with the numbers, the summary carries it and the figures'
# caption too. A recording made by the model itself, with a rest opening
# well inside the reach (half the standard; pressed folds at -3 mm^2), gives
# no such warning. The real clip FD003_pre (closed about 60 % of each cycle)
# gives it with the seed's lower-mass edge (--observable lower; skipped
# when ../shared/data/real is absent). And the gap (the default): its own
# recording recovered, and FD003_pre followed at r >= 0.97 per side
# within the reach.
bin="$1"
data="$2/contours"
# $3: synthetic (the model's own recordings) or real (FD003_pre); both
# when absent.
part="${3:-all}"
. "$(dirname "$0")/lib.sh"

json() { sed -n "s/.*\"$1\":[[:space:]]*\([-0-9.e+a-z]*\).*/\1/p" "$2"; }
json_str() { sed -n "s/.*\"$1\":[[:space:]]*\"\([^\"]*\)\".*/\1/p" "$2"; }

if [ "$part" != real ]; then
for a0 in 2.5 -3; do
  "$bin" simulate --duration 0.3 --fs 4000 --q 1:1.4 --ps 8:12 --a0 "$a0" \
    --noise 0.01 --quant 0.02 -o "$tmp/s.csv" 2>/dev/null || { bad "simulate --a0 $a0"; continue; }
  if "$bin" invert "$tmp/s.csv" -o "$tmp/p.csv" --summary "$tmp/j.json" 2>"$tmp/err"; then
    if grep -q "model's reach" "$tmp/err"; then
      bad "a0 $a0: a warning within reach: $(grep "model's reach" "$tmp/err")"
    else
      ok "a0 $a0: no reach warning"
    fi
    [ "$(json within_model_reach "$tmp/j.json")" = true ] &&
      ok "a0 $a0: summary within_model_reach true" || bad "a0 $a0: summary says beyond reach"
    grep -q model_reach_warning "$tmp/j.json" && bad "a0 $a0: summary has a reach warning" ||
      ok "a0 $a0: no model_reach_warning in the summary"
  else
    bad "a0 $a0: invert failed: $(cat "$tmp/err")"
  fi
done

# The experimental observable (--observable gap: the narrower of the two
# masses' openings per side, as a camera sees the glottis from above): a
# recording of that observable made by simulate (the minimum of its lower
# and upper edge columns) is recovered by the fit that compares it, Q and
# Ps within verify's bars (medians 0.3 %, 1.5 % over the frames 20 ms in),
# with the standard rest opening given.
"$bin" simulate --duration 0.3 --fs 4000 --q 1:1.4 --ps 8:12 -o "$tmp/g.csv" 2>/dev/null
awk -F, '/^#/ {print; next} !h {for (i = 1; i <= NF; i++) c[$i] = i; h = 1; print "time_s,left_mm,right_mm"; next}
  { l = $c["left_mm"]; lu = $c["left_upper_mm"]; r = $c["right_mm"]; ru = $c["right_upper_mm"];
    printf "%s,%.6f,%.6f\n", $c["time_s"], (l < lu ? l : lu), (r < ru ? r : ru) }' "$tmp/g.csv" > "$tmp/gap.csv"
if "$bin" invert "$tmp/gap.csv" --observable gap --rest-opening 5 -o "$tmp/p.csv" \
     --summary "$tmp/j.json" 2>"$tmp/err"; then
  [ "$(json_str observable "$tmp/j.json")" = gap ] && ok "gap: summary observable gap" ||
    bad "gap: summary observable $(json_str observable "$tmp/j.json")"
  awk -F, '/^#/ {next} !h {for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next}
    { t = $c["time_s"]; q = $c["Q"]; if (q == "nan" || t < 0.02 || t > 0.28) next;
      u = t / 0.3; eq = q / (1 + 0.4 * u) - 1; ep = $c["ps_cmH2O"] / (8 + 4 * u) - 1;
      print (eq < 0 ? -eq : eq), (ep < 0 ? -ep : ep) }' "$tmp/p.csv" > "$tmp/e"
  med() { cut -d' ' -f"$1" "$tmp/e" | sort -g | awk '{v[NR] = $1} END {print NR ? v[int((NR + 1) / 2)] : ""}'; }
  mq=$(med 1); mp=$(med 2)
  awk -v q="$mq" -v p="$mp" 'BEGIN { exit !(q != "" && q <= 0.003 && p <= 0.015) }' &&
    ok "gap: its own recording recovered, median |dQ|/Q $mq, |dPs|/Ps $mp" ||
    bad "gap: median |dQ|/Q $mq (bar 0.003), |dPs|/Ps $mp (bar 0.015)"
else
  bad "gap: invert failed: $(cat "$tmp/err")"
fi

fi

if [ "$part" != synthetic ] &&
   need_real "$data" "the reach on a real closed clip"; then
  "$bin" import-contours "$data/FD003_pre_segdata.txt" --fps 8000 -o "$tmp/fd.csv" 2>/dev/null
  plot=(); "$bin" help invert | grep -q -- --plot && plot=(--plot "$tmp/fig")
  if "$bin" invert "$tmp/fd.csv" --observable lower -o "$tmp/p.csv" --summary "$tmp/j.json" "${plot[@]}" 2>"$tmp/err"; then
    n=$(grep -c "^glissando: warning: .*beyond the model's reach" "$tmp/err")
    [ "$n" = 1 ] && ok "FD003_pre: one reach warning on stderr" ||
      bad "FD003_pre: $n reach warnings on stderr: $(cat "$tmp/err")"
    line=$(grep "beyond the model's reach" "$tmp/err")
    echo "$line" | grep -Eq 'open quotient of the recording 0\.[0-9]+ left, 0\.[0-9]+ right, the model.s floor 0\.5[0-9]' &&
      ok "FD003_pre: the warning gives the open quotients and the floor" ||
      bad "FD003_pre: the warning lacks the numbers: $line"
    [ "$(json within_model_reach "$tmp/j.json")" = false ] &&
      ok "FD003_pre: summary within_model_reach false" || bad "FD003_pre: summary within reach"
    grep -q '"model_reach_warning":[[:space:]]*"beyond the model' "$tmp/j.json" &&
      ok "FD003_pre: summary carries the warning" || bad "FD003_pre: no model_reach_warning"
    # The claim itself, from the summary's own numbers: both sides closed
    # longer than the model can be, by more than the 0.05 bar.
    awk -v l="$(json open_quotient_exp_left "$tmp/j.json")" \
        -v r="$(json open_quotient_exp_right "$tmp/j.json")" \
        -v f="$(json open_quotient_model_floor "$tmp/j.json")" \
        'BEGIN { exit !(f > 0.45 && f < 0.6 && l < f - 0.05 && r < f - 0.05) }' &&
      ok "FD003_pre: recording's open quotients below the model's floor" ||
      bad "FD003_pre: open quotients not below the floor"
    if [ ${#plot[@]} -gt 0 ] && [ -f "$tmp/fig/fit.pdf" ]; then
      grep -aq "beyond the model's reach" "$tmp/fig/fit.pdf" &&
        ok "FD003_pre: the figures' caption says it" || bad "FD003_pre: caption silent"
    fi
  else
    bad "FD003_pre: invert failed: $(cat "$tmp/err")"
  fi
  # The gap observable (the default) on the same clip: its closed phase
  # is the glottis's, and the fit follows it, within the model's reach,
  # a checked limit cycle (docs/results.md: 0.99 / 0.98 against the
  # lower edge's 0.82 / 0.82).
  if "$bin" invert "$tmp/fd.csv" -o "$tmp/p.csv" --summary "$tmp/j.json" 2>"$tmp/err"; then
    awk -v l="$(json correlation_left "$tmp/j.json")" -v r="$(json correlation_right "$tmp/j.json")" \
      'BEGIN { exit !(l >= 0.97 && r >= 0.97) }' &&
      ok "FD003_pre gap: r $(json correlation_left "$tmp/j.json") / $(json correlation_right "$tmp/j.json") >= 0.97" ||
      bad "FD003_pre gap: r $(json correlation_left "$tmp/j.json") / $(json correlation_right "$tmp/j.json") < 0.97"
    [ "$(json limit_cycle "$tmp/j.json")" = true ] && ! grep -q "beyond the model's reach" "$tmp/err" &&
      ok "FD003_pre gap: within the reach, a checked limit cycle" ||
      bad "FD003_pre gap: limit_cycle $(json limit_cycle "$tmp/j.json"): $(cat "$tmp/err")"
  else
    bad "FD003_pre gap: invert failed: $(cat "$tmp/err")"
  fi
fi
finish
