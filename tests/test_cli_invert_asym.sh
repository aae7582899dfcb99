#!/usr/bin/env bash
# Both sides through the command line's default path (the
# requirements on both sides, as tests/test_invert_asym.c checks them through the library
# on noise-free recordings): a glide Q 1 -> 1.4, Ps 8 -> 12 cm H2O, 0.3 s
# at 4000 Hz, 0.02 mm pixels, with q_asym 0.8 and 1.2, a ramp 1.0 -> 0.85
# and symmetric folds, each with 0.01 mm camera noise and three noise
# seeds (so that a pass that holds at one draw only shows), and q_asym 1.2
# without noise. Medians over the frames 20 ms in from the ends, against
# the schedule that made them: each side's Q within 0.5 %, Ps within 2 %,
# q_asym within 0.5 % (symmetric: 0.3 % of 1).
bin="$1"
. "$(dirname "$0")/lib.sh"

# check PARAMS.csv QA0 QA1 LABEL: the medians against the linear schedule.
check() {
  awk -F, -v a0="$2" -v a1="$3" '/^#/ {next}
    !h {for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next}
    { t = $c["time_s"]; q = $c["Q"]; if (q == "nan" || t < 0.02 || t > 0.28) next;
      u = t / 0.3; tq = 1 + 0.4 * u; tp = 8 + 4 * u; ta = a0 + (a1 - a0) * u;
      e1 = q / tq - 1; e2 = $c["Q_right"] / (tq * ta) - 1; e3 = $c["ps_cmH2O"] / tp - 1;
      e4 = $c["q_asym"] / ta - 1;
      print (e1 < 0 ? -e1 : e1), (e2 < 0 ? -e2 : e2), (e3 < 0 ? -e3 : e3), (e4 < 0 ? -e4 : e4) }' "$1" > "$tmp/e"
  local col m=()
  for col in 1 2 3 4; do
    m+=("$(cut -d' ' -f"$col" "$tmp/e" | sort -g | awk '{v[NR] = $1} END {print NR ? v[int((NR + 1) / 2)] : "nan"}')")
  done
  local qtol=0.005; [ "$2" = 1.0 ] && [ "$3" = 1.0 ] && qtol=0.003
  awk -v q="${m[0]}" -v qr="${m[1]}" -v p="${m[2]}" -v a="${m[3]}" -v t="$qtol" \
    'BEGIN { exit !(q != "nan" && q <= 0.005 && qr <= 0.005 && p <= 0.02 && a <= t) }' &&
    ok "$4: median Q left ${m[0]}, right ${m[1]}, Ps ${m[2]}, q_asym ${m[3]}" ||
    bad "$4: median Q left ${m[0]}, right ${m[1]} (bar 0.005), Ps ${m[2]} (0.02), q_asym ${m[3]} ($qtol)"
}

run() { # QA0 QA1 NOISE SEED
  { echo time_s,Q,ps_cmH2O,q_asym
    awk -v a0="$1" -v a1="$2" 'BEGIN { for (k = 0; k < 7; k++) { u = k / 6;
      printf "%.6f,%.6f,%.6f,%.6f\n", 0.3 * u, 1 + 0.4 * u, 8 + 4 * u, a0 + (a1 - a0) * u } }'
  } > "$tmp/s.csv"
  local label="q_asym $1 -> $2, noise $3 mm, seed $4"
  if ! "$bin" simulate --schedule "$tmp/s.csv" --fs 4000 --noise "$3" --quant 0.02 \
       --seed "$4" -o "$tmp/r.csv" 2>"$tmp/err"; then
    bad "$label: simulate: $(cat "$tmp/err")"; return
  fi
  if ! "$bin" invert "$tmp/r.csv" -o "$tmp/p.csv" 2>"$tmp/err"; then
    bad "$label: invert failed: $(cat "$tmp/err")"; return
  fi
  grep -q '^time_s,.*,Q_right,q_asym,' "$tmp/p.csv" || { bad "$label: not fitted on both sides"; return; }
  check "$tmp/p.csv" "$1" "$2" "$label"
}

for seed in 1 2 3; do
  run 0.8 0.8 0.01 "$seed"
  run 1.2 1.2 0.01 "$seed"
  run 1.0 0.85 0.01 "$seed"
  run 1.0 1.0 0.01 "$seed"
done
run 1.2 1.2 0 1
finish
