#!/usr/bin/env bash
# Ps against a model that is not glissando's: the body-cover three-mass
# model of tools/bcm (Story & Titze 1995, Titze & Story 2002 rules, Titze
# 2002 pressures; its own equations and constants, never tuned to
# glissando), 16 recordings with their true Ps(t) (steady Ps male and
# female, glides at constant Ps, Ps ramps, pressed, breathy, asymmetric,
# a glide with a Ps ramp). The camera sees each fold's most medial point,
# and each recording carries the vibrating length L(t) as a camera would
# measure it. tools/bcm/measure.py inverts each and compares with the
# truth. Must hold:
#   - the fold-length scale (no reference): mean absolute Ps error over
#     the cases <= 25 % (the seed's SH95 scale alone: about 37 %), and the
#     95 % intervals of absolute Ps hold the truth at >= 90 % of the
#     frames pooled;
#   - with --ps-reference at the true mean Ps: mean |error| <= 5 % on every
#     case (known miss: m_glide_psramp, a glide with a Ps ramp, <= 8 %);
#   - ps_rel: 95th percentile of |error| <= 5 % on every case but the
#     known misses (KNOWN_REL below, each with its measured bar);
#   - the glide at constant Ps: the length rule leaves a trend of Ps (last
#     quarter over first) within 10 %, where the seed's rule (--mass-rule
#     seed) reads a fall of at least 25 %.
# Usage: test_bcm_scale.sh GLISSANDO BCM_SIM PYTHON
set -uo pipefail
bin="$1"
sim="$2"
python="${3:-python3}"
here="$(cd "$(dirname "$0")/.." && pwd)"
. "$(dirname "$0")/lib.sh"
if ! "$python" -c 'import numpy' 2>/dev/null; then
  echo "skip: $python has no NumPy (tools/bcm/measure.py needs it)"
  skipped=$((skipped + 1))
  finish
fi
bash "$here/tools/bcm/make_cases.sh" "$tmp/cases" "$sim" >/dev/null
"$python" "$here/tools/bcm/measure.py" "$tmp/cases" "$bin" --out "$tmp/inv" \
  --json "$tmp/length.json" >"$tmp/length.txt" 2>&1 || bad "measure.py (length scale): $(tail -3 "$tmp/length.txt")"
"$python" "$here/tools/bcm/measure.py" "$tmp/cases" "$bin" --out "$tmp/inv_ref" \
  --ps-reference-true --json "$tmp/ref.json" >"$tmp/ref.txt" 2>&1 || bad "measure.py (reference): $(tail -3 "$tmp/ref.txt")"
cat "$tmp/length.txt"
"$bin" invert "$tmp/cases/m_glide.csv" --mass-rule seed -o "$tmp/seed.csv" 2>/dev/null ||
  bad "invert --mass-rule seed"

"$python" - "$tmp/length.json" "$tmp/ref.json" "$tmp/inv/m_glide/params.csv" "$tmp/seed.csv" <<'EOF' >"$tmp/verdict" || true
import json, sys
import numpy as np
length, ref = (json.load(open(p)) for p in sys.argv[1:3])
# Known misses of ps_rel's 5 %: (their p95 bar, the coverage their intervals
# must reach). The glides' remaining trend is inside their intervals (the
# mass rule's doubt); f_psramp's error is the window resolution's lag at
# the ramp's start, which its intervals hold on most frames
# (docs/inversion.md).
KNOWN_REL = {"m_glide": (6.0, 0.85), "f_glide": (9.0, 0.85), "f_psramp": (6.0, 0.75),
             "m_glide_psramp": (11.5, 0.85)}
KNOWN_REF = {"m_glide_psramp": 8.0}

def out(ok, text):
    print(("ok   " if ok else "FAIL ") + text)

cases = [c for c in length["cases"] if not c.get("failed")]
out(len(cases) == 16, "%d of 16 cases inverted" % len(cases))
mape = np.mean([c["ps_abs_err_pct"] for c in cases])
out(mape <= 25.0, "fold-length scale: mean |Ps error| over the cases %.1f %% (<= 25)" % mape)
cov = length["pooled"]["coverage_all"]
out(cov >= 0.90, "absolute Ps: 95 %% intervals hold the truth at %.3f of the frames (>= 0.90)" % cov)
rcov = length["pooled"]["ps_rel_coverage_all"]
out(0.90 <= rcov <= 0.98, "ps_rel: 95 %% intervals hold the truth at %.3f of the frames (0.90-0.98)"
    % rcov)
for c in ref["cases"]:
    bar = KNOWN_REF.get(c["case"], 5.0)
    out(c["ps_abs_err_pct"] <= bar, "%s: with the true mean as reference, mean |error| %.2f %% (<= %g)"
        % (c["case"], c["ps_abs_err_pct"], bar))
for c in cases:
    p95 = c["ps_rel_p95_err_pct"]
    if c["case"] in KNOWN_REL:
        rc = c["ps_rel_coverage_all"]
        pb, cb = KNOWN_REL[c["case"]]
        out(p95 <= pb and rc >= cb, "%s: ps_rel p95 %.1f %% (a known miss of 5 %%; <= %g), its "
            "intervals hold the truth at %.2f of the frames (>= %g)" % (c["case"], p95, pb, rc, cb))
    else:
        out(p95 <= 5.0, "%s: ps_rel p95 |error| %.1f %% (<= 5)" % (c["case"], p95))

def trend(path):
    head, rows = None, []
    for line in open(path):
        if line.startswith("#"):
            continue
        if head is None:
            head = line.strip().split(",")
            continue
        rows.append(line.strip().split(","))
    ps = np.array([float(r[head.index("ps_cmH2O")]) for r in rows])
    ps = ps[np.isfinite(ps)]
    q = len(ps) // 4
    return ps[-q:].mean() / ps[:q].mean() - 1.0

tl, ts = trend(sys.argv[3]), trend(sys.argv[4])
out(abs(tl) <= 0.10 and ts <= -0.25,
    "glide at constant Ps: Ps trend %+.1f %% with the length rule (within 10 %%), %+.1f %% "
    "with the seed's (a fall of at least 25 %%)" % (100 * tl, 100 * ts))
EOF
while IFS= read -r line; do
  case "$line" in
    ok*) ok "${line#ok   }" ;;
    FAIL*) bad "${line#FAIL }" ;;
    *) echo "$line" ;;
  esac
done <"$tmp/verdict"
[ -s "$tmp/verdict" ] || bad "the verdict script printed nothing"
finish
