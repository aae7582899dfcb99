#!/usr/bin/env bash
# The 95 % intervals of Ps and ps_rel on glissando's own model, pooled
# over independent camera draws: verify's fig3 and female glides (the
# gap observable, 0.01 mm noise, 0.02 mm pixels), ten draws each
# (`verify --draws 10`). One draw's coverage is not a calibration (its
# errors are a smooth wave over the glide, so most draws cover all frames
# or miss a run of them); the pooled fraction is. Must hold: pooled over
# both cases, Ps's and ps_rel's intervals hold the truth on 90-98 % of the
# central frames, and each case on at least 85 %. (The noise's analytic
# variance alone gave 0.89 and 0.87 pooled, the female glide 0.84 and
# 0.80: the method's own error at a few samples a cycle is not the
# noise's; the noise refits of the fit's own model hold it,
# docs/inversion.md, "Uncertainty".) Also: the summary says how many
# refits entered its intervals, and --draws refuses what it cannot do.
bin="$1"
. "$(dirname "$0")/lib.sh"
all_ps=0 all_rel=0 n=0
for c in fig3 female; do
  if ! "$bin" verify --case "$c" --draws 10 >"$tmp/v" 2>"$tmp/err"; then
    bad "verify --case $c --draws 10: $(tail -n 1 "$tmp/err")"; continue
  fi
  # case, med dQ, p95 dQ, med dPs, p95 dPs, corr, cov Ps, cov rel, ...
  read -r cps crel < <(awk -v c="$c" '$1 == c {print $7, $8}' "$tmp/v")
  if [ -z "${crel:-}" ]; then bad "verify --case $c: no coverage in its table"; continue; fi
  check "$c over 10 draws: coverage Ps $cps, ps_rel $crel (at least 0.85 each)" \
    awk -v a="$cps" -v b="$crel" 'BEGIN {exit !(a >= 0.85 && b >= 0.85)}'
  all_ps=$(awk -v a="$all_ps" -v b="$cps" 'BEGIN {print a + b}')
  all_rel=$(awk -v a="$all_rel" -v b="$crel" 'BEGIN {print a + b}')
  n=$((n + 1))
done
if [ "$n" -eq 2 ]; then
  read -r pps prel < <(awk -v a="$all_ps" -v b="$all_rel" 'BEGIN {printf "%.3f %.3f\n", a / 2, b / 2}')
  check "pooled over both cases: coverage Ps $pps, ps_rel $prel (90-98 %)" \
    awk -v a="$pps" -v b="$prel" 'BEGIN {exit !(a >= 0.9 && a <= 0.98 && b >= 0.9 && b <= 0.98)}'
fi
# The summary names the refits behind its intervals.
if "$bin" simulate --duration 0.3 --q 1:1.3 --ps 8:11 --noise 0.01 --quant 0.02 \
     -o "$tmp/g.csv" 2>/dev/null &&
   "$bin" invert "$tmp/g.csv" -o "$tmp/p.csv" --summary "$tmp/s.json" >/dev/null 2>&1; then
  check "the summary says 4 noise refits entered the intervals" \
    grep -q '"ps_noise_refits":[[:space:]]*4' "$tmp/s.json"
  check "and their spread of ln Ps" grep -q '"ps_noise_refits_rel_sd":' "$tmp/s.json"
else
  bad "simulate or invert of a glide failed"
fi
# --noise-refits 0: the noise's analytic variance alone, said so.
if "$bin" invert "$tmp/g.csv" -o "$tmp/p0.csv" --summary "$tmp/s0.json" --noise-refits 0 \
     >/dev/null 2>&1; then
  check "--noise-refits 0: the summary says none entered" \
    grep -q '"ps_noise_refits":[[:space:]]*0' "$tmp/s0.json"
else
  bad "invert --noise-refits 0 failed"
fi
# On a terminal the progress covers the refits: it never falls, and
# reaches past half before 100 % (the fit alone is the first seventh).
if command -v script >/dev/null && [ -s "$tmp/g.csv" ]; then
  script -qec "'$bin' invert '$tmp/g.csv' -o '$tmp/pt.csv'" /dev/null >"$tmp/pt.out" 2>&1
  tr '\r' '\n' <"$tmp/pt.out" | sed -n 's/^invert *\([0-9]*\)%.*/\1/p' >"$tmp/pct"
  check "invert's progress on a terminal rises to 100 % through the refits ($(tr '\n' ' ' <"$tmp/pct" | cut -c1-80))" \
    awk 'BEGIN {prev = -1; ok = 1; past = 0} {if ($1 < prev) ok = 0; if ($1 > 50 && $1 < 100) past = 1; prev = $1}
         END {exit !(ok && past && prev == 100)}' "$tmp/pct"
else
  echo "skip progress: no 'script' to give invert a terminal"
fi
expect_fail 2 "--noise-refits 33: use 0 to 32" "$tmp/p33.csv" -- \
  "$bin" invert "$tmp/g.csv" -o "$tmp/p33.csv" --noise-refits 33
expect_fail 2 "--draws 0: give 1 to 1000" -- "$bin" verify --draws 0
expect_fail 2 "takes no --draws" "$tmp/vo" -- "$bin" verify --draws 2 --out "$tmp/vo"
finish
