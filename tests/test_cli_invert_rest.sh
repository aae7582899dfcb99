#!/usr/bin/env bash
# The rest opening: recordings made by `simulate` with a known
# rest opening a0 (half and twice the standard 5 mm^2, and pressed folds,
# closed for about 40 % of a cycle), a glide Q 1 -> 1.4, Ps 8 -> 12 cm H2O,
# 0.3 s at 4000 Hz, 0.02 mm pixels; inverted one-sided (left) and with
# both sides. The fitted a0 must be within 5 % of the truth, the model's
# open quotient within 0.02 of the recording's, and Q and Ps within
# verify's bars (medians 0.3 % and 1.5 % over the frames 20 ms in from the
# ends, against the linear ramps that made them). On the seed's lower-mass
# edge (simulate --observable lower; invert takes the file's observable),
# where these bars were set; the gap's rest openings are checked by
# test_cli_invert_a02.
bin="$1"
. "$(dirname "$0")/lib.sh"

# json KEY FILE: the number of "KEY": in a summary.
json() { sed -n "s/.*\"$1\":[[:space:]]*\([-0-9.e+]*\).*/\1/p" "$2"; }

# medians PARAMS.csv: the medians of |dQ|/Q and |dPs|/Ps against the ramps.
medians() {
  local col
  for col in 1 2; do
    awk -F, '/^#/ {next} !h {for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next}
      { t = $c["time_s"]; q = $c["Q"]; p = $c["ps_cmH2O"];
        if (q == "nan" || t < 0.02 || t > 0.28) next;
        u = t / 0.3; eq = q / (1 + 0.4 * u) - 1; ep = p / (8 + 4 * u) - 1;
        print (eq < 0 ? -eq : eq), (ep < 0 ? -ep : ep) }' "$1" |
      cut -d' ' -f"$col" | sort -g | awk '{v[NR] = $1} END {print NR ? v[int((NR + 1) / 2)] : "nan"}'
  done | paste -sd' '
}

for a0 in 2.5 10 -5; do
  if ! "$bin" simulate --observable lower --duration 0.3 --fs 4000 --q 1:1.4 --ps 8:12 --a0 "$a0" \
       --quant 0.02 -o "$tmp/r.csv" 2>"$tmp/err"; then
    bad "simulate --a0 $a0: $(cat "$tmp/err")"; continue
  fi
  for side in left both; do
    args=(); [ "$side" = left ] && args=(--side left)
    if ! "$bin" invert "$tmp/r.csv" "${args[@]}" -o "$tmp/p.csv" \
         --summary "$tmp/s.json" 2>"$tmp/err"; then
      bad "a0 $a0 ($side): invert failed: $(cat "$tmp/err")"; continue
    fi
    fit=$(json rest_opening_mm2 "$tmp/s.json")
    if [ "$side" = left ]; then
      oe=$(json open_quotient_exp "$tmp/s.json"); om=$(json open_quotient_model "$tmp/s.json")
    else
      oe=$(json open_quotient_exp_left "$tmp/s.json"); om=$(json open_quotient_model_left "$tmp/s.json")
    fi
    read -r mq mp < <(medians "$tmp/p.csv")
    awk -v f="$fit" -v t="$a0" 'BEGIN { if (f == "") exit 1; d = f / t - 1; exit !(d < 0.05 && d > -0.05) }' &&
      ok "a0 $a0 ($side): fitted $fit mm^2" || bad "a0 $a0 ($side): fitted $fit mm^2, not within 5 %"
    awk -v a="$oe" -v b="$om" 'BEGIN { d = a - b; exit !(a != "" && b != "" && d < 0.02 && d > -0.02) }' &&
      ok "a0 $a0 ($side): open quotient recording $oe, model $om" ||
      bad "a0 $a0 ($side): open quotient recording $oe, model $om (not within 0.02)"
    awk -v q="$mq" -v p="$mp" 'BEGIN { exit !(q != "nan" && q + 0 <= 0.003 && p + 0 <= 0.015) }' &&
      ok "a0 $a0 ($side): median |dQ|/Q $mq, |dPs|/Ps $mp" ||
      bad "a0 $a0 ($side): median |dQ|/Q $mq (bar 0.003), |dPs|/Ps $mp (bar 0.015)"
    grep -Eq '^time_s,.*,a0_mm2,xi0_mm,a02_mm2,xi02_mm,Q_lo,Q_hi,ps_lo_cmH2O,ps_hi_cmH2O,(q_asym_lo,q_asym_hi,Q_right_lo,Q_right_hi,)?ps_rel,ps_rel_lo,ps_rel_hi,ps_model_cmH2O,ps_scale,flags$' "$tmp/p.csv" &&
      ok "a0 $a0 ($side): the table has a0_mm2 and xi0_mm" || bad "a0 $a0 ($side): no a0 columns"
  done
done

# With camera noise (0.01 mm, six seeds, both sides, the default path):
# the closure is then measured on the model through the recording's camera
# (its noise and pixel, estimated from the recording), so the noise does
# not bias a0. Twice the standard is held within 5 % at every seed. Half
# the standard is identified only through the open quotient, whose median
# scatters by about +-0.003 between noise draws at 0.01 mm (a0 by about
# +-7 %): each seed within 15 % (two standard deviations) and the mean
# over the seeds within 5 % (no bias); the open quotients within 0.02
# always.
for a0 in 10 2.5; do
  sum=0 cnt=0
  for seed in 1 2 3 4 5 6; do
    "$bin" simulate --observable lower --duration 0.3 --fs 4000 --q 1:1.4 --ps 8:12 --a0 "$a0" \
      --noise 0.01 --quant 0.02 --seed "$seed" -o "$tmp/r.csv" 2>/dev/null || { bad "simulate seed $seed"; continue; }
    if ! "$bin" invert "$tmp/r.csv" -o "$tmp/p.csv" --summary "$tmp/s.json" 2>"$tmp/err"; then
      bad "noisy a0 $a0 seed $seed: invert failed: $(cat "$tmp/err")"; continue
    fi
    fit=$(json rest_opening_mm2 "$tmp/s.json")
    oe=$(json open_quotient_exp_left "$tmp/s.json"); om=$(json open_quotient_model_left "$tmp/s.json")
    bar=0.05; [ "$a0" = 2.5 ] && bar=0.15
    awk -v f="$fit" -v t="$a0" -v b="$bar" 'BEGIN { d = f / t - 1; exit !(f != "" && d < b && d > -b) }' &&
      ok "noisy a0 $a0 seed $seed: fitted $fit mm^2 (bar $bar)" ||
      bad "noisy a0 $a0 seed $seed: fitted $fit mm^2, not within $bar"
    awk -v a="$oe" -v b="$om" 'BEGIN { d = a - b; exit !(a != "" && b != "" && d < 0.02 && d > -0.02) }' &&
      ok "noisy a0 $a0 seed $seed: open quotient recording $oe, model $om" ||
      bad "noisy a0 $a0 seed $seed: open quotient recording $oe, model $om (not within 0.02)"
    sum=$(awk -v s="$sum" -v f="$fit" -v t="$a0" 'BEGIN { print s + f / t - 1 }'); cnt=$((cnt + 1))
  done
  awk -v s="$sum" -v n="$cnt" 'BEGIN { m = n ? s / n : 1; exit !(m < 0.05 && m > -0.05) }' &&
    ok "noisy a0 $a0: mean relative error over $cnt seeds $(awk -v s="$sum" -v n="$cnt" 'BEGIN{printf "%.4f", s/n}')" ||
    bad "noisy a0 $a0: mean relative error $(awk -v s="$sum" -v n="$cnt" 'BEGIN{printf "%.4f", s/n}') beyond 5 %"
done
finish
