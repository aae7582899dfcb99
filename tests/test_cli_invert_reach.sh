#!/usr/bin/env bash
# The model's reach (issue 11): where the recording asks for more closure
# than the two-mass model can give (its open quotient stays above about
# 0.54 at any rest opening: docs/model.md), invert says so on stderr in one
# warning line with the numbers, the summary carries it and the figures'
# caption too. A recording made by the model itself, with a rest opening
# well inside the reach (half the standard; pressed folds at -3 mm^2), gives
# no such warning. The real clip FD003_pre (closed about 60 % of each cycle)
# gives it (skipped when ../shared/data/real is absent).
bin="$1"
data="$2/contours"
. "$(dirname "$0")/lib.sh"

json() { sed -n "s/.*\"$1\":[[:space:]]*\([-0-9.e+a-z]*\).*/\1/p" "$2"; }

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

if need_real "$data" "the reach on a real closed clip"; then
  "$bin" import-contours "$data/FD003_pre_segdata.txt" --fps 8000 -o "$tmp/fd.csv" 2>/dev/null
  plot=(); "$bin" help invert | grep -q -- --plot && plot=(--plot "$tmp/fig")
  if "$bin" invert "$tmp/fd.csv" -o "$tmp/p.csv" --summary "$tmp/j.json" "${plot[@]}" 2>"$tmp/err"; then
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
fi
finish
