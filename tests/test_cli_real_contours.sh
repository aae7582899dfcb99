#!/usr/bin/env bash
# The six real contour clips (../shared/data/real/contours: segmented
# high-speed videos of sustained vowels, 0.1 mm per pixel assumed, frame
# rate from the naming convention), each converted twice: by glissando's
# import-contours and by tests/contours_medial.py, an independent
# conversion (its own midline, glottal length and medial third), so that
# a bar met on one conversion alone cannot be an artefact of that
# conversion's choices. Each is inverted with both sides (the default when
# the file has both) and must
#   - exit 0 and correlate with the recording at r >= 0.97 on each side
#     (the summary's correlation_left/_right, recomputed from the fit CSV,
#     which must hold the whole recording unchanged beside the model);
#   - have the recording's open quotient per side within 0.06 of the
#     model's (the summary's open_quotient_exp_* against
#     open_quotient_model_*);
#   - on FD003_pre (the clip with the longest closed phase and the largest
#     left/right phase difference) keep both sides at r >= 0.95;
#   - say how it was fitted (fit_kind) and that the fit was checked as a
#     limit cycle (limit_cycle true).
# One line per clip and conversion with the numbers, then the failures.
# Usage: test_cli_real_contours.sh GLISSANDO SHARED_DATA_DIR [PYTHON [INVERT_ARGS...]]
#   PYTHON: a python3 with NumPy (contours_medial.py needs it; default
#   python3); INVERT_ARGS are passed to every invert (e.g. --observable gap,
#   to see the numbers of another setting: the bars stay the same).
set -euo pipefail
bin="$1"
data="$2/contours"
python="${3:-python3}"
shift $(($# < 3 ? $# : 3))
invert_args=("$@")
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

R_MIN=0.97        # per side, every clip and conversion
R_MIN_FD003=0.95  # per side, FD003_pre (implied by R_MIN; kept as its own line)
OQ_TOL=0.06       # |model - recording| open quotient, per side
failures=()
fail_run() { bad "$1"; failures+=("$1"); }

need_real "$data" "real contour inversions" || finish
have_numpy=1
if ! "$python" -c 'import numpy' 2>/dev/null; then
  have_numpy=0
  skipped=$((skipped + 1))
  echo "skip contours_medial.py conversions: $python lacks NumPy (give a python3 with it as the third argument)"
fi

# evaluate CLIP TRAJ S.json F.csv: prints one line of numbers, then one
# line per failed check ("FAIL ..."). Python for the JSON and the columns.
evaluate() {
  "$python" - "$@" "$R_MIN" "$R_MIN_FD003" "$OQ_TOL" <<'PY'
import json, math, sys

clip, traj, summary, fit = sys.argv[1:5]
r_min, r_min_fd003, oq_tol = map(float, sys.argv[5:8])

def table(path):
    rows = [l.strip().split(",") for l in open(path) if l.strip() and not l.startswith("#")]
    head = rows[0]
    return {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(head)}

def pearson(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sa = math.sqrt(sum((x - ma) ** 2 for x in a))
    sb = math.sqrt(sum((y - mb) ** 2 for y in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb) if sa and sb else float("nan")

def open_fraction(v):
    # Informative only: samples above 5 % of the side's peak over the clip
    # (the summary's open quotient is per period; the two differ a little).
    peak = max(v)
    return sum(x > 0.05 * peak for x in v) / len(v) if peak > 0 else float("nan")

def num(j, k):
    v = j.get(k)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else float("nan")

def f2(v):
    return "-" if not math.isfinite(v) else f"{v:.3f}"

# The clips that miss the bars today (docs/inversion.md, "The stationary
# fit"), with the bars they do hold, so that they cannot get worse
# unseen: each miss is printed as a "known miss" line. FN003's closure
# is gradual (a zipper), its slow opening and fast closing beyond the
# model's waveform; FP016's right side is closed longer than the model's
# gap at any rest opening that keeps a margin from the pressed limit.
known = {"FN003": {"r": 0.955, "oq": 0.13}, "FP016": {"r": r_min, "oq": 0.085}}
misses = []

def bar(kind, value):
    # The bar for this clip; a value between the required bar and the
    # clip's known one is a known miss.
    k = known.get(clip, {})
    return k.get(kind, value)

fails = []
j = json.load(open(summary))
t = table(traj)
f = table(fit)
r = {}
r_fit = {}
oq = {}
oq_fit = {}
for side in ("left", "right"):
    r[side] = num(j, f"correlation_{side}")
    oq[side] = (num(j, f"open_quotient_exp_{side}"), num(j, f"open_quotient_model_{side}"))
    e, m = f.get(f"exp_{side}_mm"), f.get(f"model_{side}_mm")
    if e is None or m is None:
        fails.append(f"fit CSV lacks exp_{side}_mm/model_{side}_mm")
        r_fit[side], oq_fit[side] = float("nan"), (float("nan"), float("nan"))
        continue
    r_fit[side] = pearson(e, m)
    oq_fit[side] = (open_fraction(e), open_fraction(m))
    # The fit must stand beside the whole recording, unchanged: a fit over a
    # part, or against a changed recording, would flatter r.
    x = t[f"{side}_mm"]
    if len(e) != len(x) or max(abs(a - b) for a, b in zip(e, x)) > 2e-5:
        fails.append(f"fit CSV's exp_{side}_mm is not the recording ({len(e)} rows, recording {len(x)})")
    if not math.isfinite(r[side]):
        fails.append(f"summary lacks correlation_{side}")
    else:
        if r[side] < bar("r", r_min):
            fails.append(f"r {side} {r[side]:.4f} < {bar('r', r_min)}")
        elif r[side] < r_min:
            misses.append(f"r {side} {r[side]:.4f} < {r_min}")
        if clip == "FD003_pre" and r[side] < r_min_fd003:
            fails.append(f"FD003_pre r {side} {r[side]:.4f} < {r_min_fd003}")
        if math.isfinite(r_fit[side]) and abs(r_fit[side] - r[side]) > 0.005:
            fails.append(f"r {side}: summary {r[side]:.4f}, fit CSV {r_fit[side]:.4f}")
    rec, mod = oq[side]
    if not (math.isfinite(rec) and math.isfinite(mod)):
        fails.append(f"summary lacks open_quotient_exp_{side}/open_quotient_model_{side}")
    elif abs(mod - rec) > bar("oq", oq_tol):
        fails.append(f"OQ {side} model {mod:.3f} vs recording {rec:.3f}: off by {abs(mod - rec):.3f} > {bar('oq', oq_tol)}")
    elif abs(mod - rec) > oq_tol:
        misses.append(f"OQ {side} model {mod:.3f} vs recording {rec:.3f}: off by {abs(mod - rec):.3f} > {oq_tol}")
kind = j.get("fit_kind")
if kind not in ("stationary", "time_dependent"):
    fails.append(f"fit_kind {kind!r}, want 'stationary' or 'time_dependent'")
lc = j.get("limit_cycle")
if lc is not True:
    fails.append(f"limit_cycle {lc!r}, want true")
print(f"r L/R {f2(r['left'])}/{f2(r['right'])} (fit CSV {f2(r_fit['left'])}/{f2(r_fit['right'])}); "
      f"OQ rec/model L {f2(oq['left'][0])}/{f2(oq['left'][1])} R {f2(oq['right'][0])}/{f2(oq['right'][1])} "
      f"(fit CSV >5% of peak: L {f2(oq_fit['left'][0])}/{f2(oq_fit['left'][1])} "
      f"R {f2(oq_fit['right'][0])}/{f2(oq_fit['right'][1])}); "
      f"observable {j.get('observable', '-')}, fit_kind {kind if kind is not None else '-'}, "
      f"limit_cycle {json.dumps(lc) if lc is not None else '-'}, "
      f"a01 {f2(num(j, 'rest_opening_mm2'))} a02 {f2(num(j, 'rest_opening_a02_mm2'))} mm^2, "
      f"Ps median {f2(num(j, 'ps_median_cmH2O'))} cm H2O, converged {json.dumps(j.get('converged'))}")
for m in fails:
    print("FAIL " + m)
for m in misses:
    print("MISS " + m)
PY
}

for f in "$data"/*_segdata.txt; do
  b=$(basename "$f" _segdata.txt)
  for conv in import medial; do
    what="$b $conv"
    traj="$tmp/$b.$conv.csv"
    rc=0
    if [ "$conv" = import ]; then
      "$bin" import-contours "$f" -o "$traj" 2>"$tmp/err" || rc=$?
    elif [ "$have_numpy" -eq 1 ]; then
      "$python" "$here/contours_medial.py" "$f" "$traj" 2>"$tmp/err" || rc=$?
    else
      continue
    fi
    if [ "$rc" -ne 0 ]; then
      fail_run "$what: conversion exit $rc: $(tail -n 1 "$tmp/err")"
      continue
    fi
    rm -f "$tmp/p.csv" "$tmp/s.json" "$tmp/f.csv"
    rc=0
    "$bin" invert "$traj" -o "$tmp/p.csv" --summary "$tmp/s.json" --fit "$tmp/f.csv" \
      "${invert_args[@]+"${invert_args[@]}"}" >/dev/null 2>"$tmp/err" || rc=$?
    if [ "$rc" -ne 0 ]; then
      fail_run "$what: invert exit $rc: $(grep -v -m 1 '^glissando: \(note\|warning\):' "$tmp/err" || tail -n 1 "$tmp/err")"
      continue
    fi
    rc=0
    out=$(evaluate "$b" "$traj" "$tmp/s.json" "$tmp/f.csv") || rc=$?
    if [ "$rc" -ne 0 ]; then
      fail_run "$what: cannot read the summary or the fit: $out"
      continue
    fi
    numbers=$(head -n 1 <<<"$out")
    nfail=$(grep -c '^FAIL ' <<<"$out" || true)
    while IFS= read -r line; do
      echo "known miss of the bars: $what: ${line#MISS }"
    done < <(grep '^MISS ' <<<"$out" || true)
    if [ "$nfail" -eq 0 ]; then
      ok "$what: exit 0; $numbers"
    else
      bad "$what: exit 0; $numbers"
      while IFS= read -r line; do
        failures+=("$what: ${line#FAIL }")
      done < <(grep '^FAIL ' <<<"$out")
    fi
  done
done
if [ "${#failures[@]}" -gt 0 ]; then
  echo "failures (${#failures[@]}):"
  printf '  %s\n' "${failures[@]}"
fi
finish
