#!/usr/bin/env bash
# The 95 % intervals of Ps and ps_rel on glissando's own model, pooled
# over independent camera draws: verify's fig3 and female glides (the
# gap observable, 0.01 mm noise, 0.02 mm pixels), seeds 1-10 each. One
# draw's coverage is not a calibration (its errors are a smooth wave over
# the glide, so most draws cover all frames or miss a run of them); the
# pooled fraction is. Must hold: pooled over both cases and all draws,
# Ps's and ps_rel's intervals hold the truth on 90-98 % of the central
# frames, and each case on at least 85 %. (The noise's analytic variance
# alone gave 0.89 and 0.87 pooled, the female glide 0.84 and 0.80: the
# method's own error at a few samples a cycle is not the noise's; the
# noise refits of the fit's own model hold it, docs/inversion.md,
# "Uncertainty".)
bin="$1"
. "$(dirname "$0")/lib.sh"
SEEDS="1 2 3 4 5 6 7 8 9 10"
all_ps=0 all_rel=0 all_n=0
for c in fig3 female; do
  sum_ps=0 sum_rel=0 n=0
  for s in $SEEDS; do
    if ! "$bin" verify --case "$c" --seed "$s" >"$tmp/v" 2>"$tmp/err"; then
      bad "verify --case $c --seed $s: $(tail -n 1 "$tmp/err")"; continue
    fi
    # case, med dQ, p95 dQ, med dPs, p95 dPs, corr, cov Ps, cov rel, ...
    line=$(awk -v c="$c" '$1 == c {print $7, $8}' "$tmp/v")
    set -- $line
    if [ "$#" -ne 2 ]; then bad "verify --case $c --seed $s: no coverage in its table"; continue; fi
    sum_ps=$(awk -v a="$sum_ps" -v b="$1" 'BEGIN {print a + b}')
    sum_rel=$(awk -v a="$sum_rel" -v b="$2" 'BEGIN {print a + b}')
    n=$((n + 1))
  done
  [ "$n" -gt 0 ] || continue
  read -r cps crel < <(awk -v a="$sum_ps" -v b="$sum_rel" -v n="$n" 'BEGIN {printf "%.3f %.3f\n", a / n, b / n}')
  check "$c over $n draws: coverage Ps $cps, ps_rel $crel (at least 0.85 each)" \
    awk -v a="$cps" -v b="$crel" 'BEGIN {exit !(a >= 0.85 && b >= 0.85)}'
  all_ps=$(awk -v a="$all_ps" -v b="$sum_ps" 'BEGIN {print a + b}')
  all_rel=$(awk -v a="$all_rel" -v b="$sum_rel" 'BEGIN {print a + b}')
  all_n=$((all_n + n))
done
if [ "$all_n" -gt 0 ]; then
  read -r pps prel < <(awk -v a="$all_ps" -v b="$all_rel" -v n="$all_n" 'BEGIN {printf "%.3f %.3f\n", a / n, b / n}')
  check "pooled over $all_n draws: coverage Ps $pps, ps_rel $prel (90-98 %)" \
    awk -v a="$pps" -v b="$prel" 'BEGIN {exit !(a >= 0.9 && a <= 0.98 && b >= 0.9 && b <= 0.98)}'
fi
finish
