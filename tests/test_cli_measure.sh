#!/usr/bin/env bash
# glissando measure from the command line: the cycles CSV and the JSON
# summary of a simulated recording; the model's own open quotient (the
# fraction of samples with a positive glottal area) against the measured
# one; partial-area columns and --column; bad inputs give one
# 'glissando: ' line, exit 1 or 2 and no output file.
bin="$1"
. "$(dirname "$0")/lib.sh"

# Steady phonation at 20 kHz (about 136 Hz, 147 samples a cycle).
"$bin" simulate --duration 0.3 --fs 20000 -o "$tmp/sim.csv" 2>"$tmp/err" \
  || bad "simulate: $(cat "$tmp/err")"

if "$bin" measure "$tmp/sim.csv" -o "$tmp/m.csv" --summary "$tmp/m.json" \
   2>"$tmp/err"; then
  ok "measure runs"
else
  bad "measure failed: $(cat "$tmp/err")"
fi
head='cycle,t_start_s,t_end_s,f0_hz,open_quotient,closing_quotient,speed_quotient,speed_index,rate_quotient,asymmetry_quotient,amplitude_symmetry_index,phase_asymmetry_index,glottal_gap_index,jitter_percent,shimmer_percent'
check "CSV header names every measure" grep -qx "$head" "$tmp/m.csv"
check "CSV says the columns used" grep -q '^# area_column=glottal_area_mm2$' "$tmp/m.csv"
# 0.3 s at ~136 Hz: ~40 whole cycles, each about 1/136 s long, in order.
if awk -F, '!/^#/ && $1 != "cycle" { n++; d = $3 - $2;
     if (d < 0.0070 || d > 0.0077 || ($2 < last)) bad = 1; last = $2 }
     END { exit !(n >= 38 && n <= 41 && !bad) }' "$tmp/m.csv"; then
  ok "about 40 cycles of ~7.4 ms"
else
  bad "cycles: $(grep -vc '^#' "$tmp/m.csv") rows"
fi
# The symmetric model: equal sides, in phase.
if python3 - "$tmp/m.json" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
names = ["open_quotient", "closing_quotient", "speed_quotient", "speed_index",
         "rate_quotient", "asymmetry_quotient", "amplitude_symmetry_index",
         "phase_asymmetry_index", "glottal_gap_index", "jitter_percent",
         "shimmer_percent", "f0_hz"]
assert all(n in j for n in names), [n for n in names if n not in j]
assert abs(j["amplitude_symmetry_index"] - 1) < 1e-3
assert abs(j["phase_asymmetry_index"]) < 1e-3
assert j["glottal_gap_index"] < 1e-3
assert 120 < j["f0_hz"] < 150 and j["recording"]["jitter_percent"] < 0.5
EOF
then ok "summary: every name, symmetric sides, no gap, f0 ~136 Hz"
else bad "summary values"; fi

# The model's own open quotient: with --level 0 the open phase is where
# glottal_area_mm2 > 0. Counted over the measured cycles' span directly
# from the area column; tolerance 2 samples a cycle (2 / 147).
"$bin" measure "$tmp/sim.csv" --level 0 -o "$tmp/m0.csv" --summary "$tmp/m0.json" \
  2>"$tmp/err" || bad "measure --level 0: $(cat "$tmp/err")"
if python3 - "$tmp/sim.csv" "$tmp/m0.csv" "$tmp/m0.json" <<'EOF'
import csv, json, sys
rows = [l for l in open(sys.argv[1]) if not l.startswith("#")]
r = list(csv.DictReader(rows))
cyc = [l for l in open(sys.argv[2]) if not l.startswith("#")]
c = list(csv.DictReader(cyc))
t0, t1 = float(c[0]["t_start_s"]), float(c[-1]["t_end_s"])
inside = [float(x["glottal_area_mm2"]) for x in r
          if t0 <= float(x["time_s"]) < t1]
direct = sum(a > 0 for a in inside) / len(inside)
oq = json.load(open(sys.argv[3]))["open_quotient"]
print("model OQ from the area column %.4f, measured %.4f" % (direct, oq))
assert abs(direct - oq) <= 2 / 147, (direct, oq)
EOF
then ok "open quotient matches the model's open phase"
else bad "open quotient against the model's open phase"; fi

# Partial-area columns win over edges: left = 0.5 area, right = 0.3 area,
# so the amplitude symmetry index is 0.6; an invert --fit style file
# through --column.
awk -F, 'BEGIN { OFS = "," } /^#/ { next }
  !h { h = 1; print "time_s,glottal_area_mm2,left_area_mm2,right_area_mm2,left_mm,right_mm,model_mm"; for (i = 1; i <= NF; i++) col[$i] = i; next }
  { a = $col["glottal_area_mm2"]; print $1, a, 0.5 * a, 0.3 * a, $col["left_mm"], $col["right_mm"], $col["left_mm"] }' \
  "$tmp/sim.csv" >"$tmp/parts.csv"
"$bin" measure "$tmp/parts.csv" -o "$tmp/p.csv" --summary "$tmp/p.json" 2>"$tmp/err" \
  || bad "measure parts: $(cat "$tmp/err")"
check "partial areas chosen" grep -q "^# sides=left_area_mm2,right_area_mm2$" "$tmp/p.csv"
check "amplitude symmetry index 0.6" python3 -c "
import json, sys; j = json.load(open('$tmp/p.json'))
sys.exit(abs(j['amplitude_symmetry_index'] - 0.6) > 1e-3)"
"$bin" measure "$tmp/parts.csv" --column model_mm -o "$tmp/f.csv" 2>"$tmp/err" \
  || bad "measure --column: $(cat "$tmp/err")"
check "--column model_mm used" grep -q '^# area_column=model_mm$' "$tmp/f.csv"

# Edges without an area (import-contours' output): the glottal width
# left + right is the waveform, and its f0 is the area's.
awk -F, '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; print "time_s,left_mm,right_mm"; next }
         { print $c["time_s"] "," $c["left_mm"] "," $c["right_mm"] }' "$tmp/sim.csv" >"$tmp/edges.csv"
if "$bin" measure "$tmp/edges.csv" -o "$tmp/e.csv" --summary "$tmp/e.json" 2>"$tmp/err" \
   && "$bin" measure "$tmp/sim.csv" -o "$tmp/a.csv" --summary "$tmp/a.json" 2>>"$tmp/err"; then
  check "edges only: the waveform is left_mm+right_mm" grep -q '^# area_column=left_mm+right_mm$' "$tmp/e.csv"
  check "edges only: the width's f0 is the area's within 1 %" python3 -c "
import json, sys; e = json.load(open('$tmp/e.json')); a = json.load(open('$tmp/a.json'))
sys.exit(abs(e['f0_hz'] - a['f0_hz']) > 0.01 * a['f0_hz'])"
else
  bad "measure of edges only: $(cat "$tmp/err")"
fi

# Bad input.
printf 'time_s,x\n0,1\n0.001,1\n0.002,1\n' >"$tmp/noarea.csv"
expect_fail 1 'no area column' "$tmp/o.csv" -- "$bin" measure "$tmp/noarea.csv" -o "$tmp/o.csv"
awk 'BEGIN { print "time_s,glottal_area_mm2"; for (k = 0; k < 2000; k++) print k / 20000 ",1" }' >"$tmp/flat.csv"
expect_fail 1 'no glottal cycle' "$tmp/o.csv" -- "$bin" measure "$tmp/flat.csv" -o "$tmp/o.csv"
expect_fail 1 'missing.csv' "$tmp/o.csv" -- "$bin" measure "$tmp/missing.csv" -o "$tmp/o.csv"
expect_fail 2 'no output' -- "$bin" measure "$tmp/sim.csv"
expect_fail 2 'level' "$tmp/o.csv" -- "$bin" measure "$tmp/sim.csv" --level 0.7 -o "$tmp/o.csv"
expect_fail 1 'nope' "$tmp/o.csv" -- "$bin" measure "$tmp/sim.csv" --column nope -o "$tmp/o.csv"
finish
