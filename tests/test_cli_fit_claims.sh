#!/usr/bin/env bash
# What a user sees must not claim more than the fit knows:
#   figures  the Q(t) figure has one y axis per panel (q_asym on a panel
#            of its own, no second axis at the right), a stationary fit's Q
#            is one value drawn across the recording (not a dot for a
#            trend), and the report says a band only where there is one;
#   verdict  a real clip whose passes settle is converged (not "did not
#            converge" beside "0 of 5 frames flagged"), a clip the model
#            cannot reach says so in one line, and the run's index says
#            "beyond reach" for it, not "ok";
#   cycles   a clip with less than one whole cycle is refused with the
#            count and its length in ms (invert, report, run), and one
#            with a whole cycle gets the stationary fit;
#   reports  a real clip's report with long words on page 1 is written;
#   calibration  report and run refuse a video without --mm-per-px at
#            once, naming their own option, never extract's, and run
#            before it works on any input.
# Usage: test_cli_fit_claims.sh GLISSANDO PNGTOOL SHARED_DATA_DIR
bin="$1" pngtool="$2" data="${3:-}"
[ -d "$data" ] && data=$(cd "$data" && pwd)
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"
json() { sed -n "s/.*\"$1\":[[:space:]]*\"\{0,1\}\([^\",]*\).*/\1/p" "$2" | head -1; }

make_batch "$tmp/in" 1 1 0 || finish

# ---- calibration: refused before any work, with the command's option.
expect_fail 2 'report: .*v1.mp4: no calibration: give --mm-per-px X' "$tmp/v.pdf" "$tmp/V" -- \
  "$bin" report "$tmp/in/v1.mp4" -o "$tmp/v.pdf" --dir "$tmp/V"
check "report's refusal names no other command (no 'extract', no traj.csv)" \
  sh -c "! grep -Eq 'extract|traj\.csv' '$tmp/err'"
expect_fail 2 'run: 1 of 2 inputs is a video without a calibration (v1.mp4): give --mm-per-px X' \
  "$tmp/R" -- "$bin" run "$tmp/in" --out "$tmp/R"
check "run's refusal names no other command" sh -c "! grep -Eq 'extract|traj\.csv' '$tmp/err'"
printf 'path,fps,mm_per_px,side\n%s,4000,,\n' "$tmp/in/v1.mp4" >"$tmp/m.csv"
expect_fail 2 "give --mm-per-px X (or the manifest's mm_per_px)" "$tmp/R" -- \
  "$bin" run --manifest "$tmp/m.csv" --out "$tmp/R"

# ---- cycles: less than one whole cycle (Q 1: about 136 Hz, 7.4 ms a
# cycle) in 5 ms, and one whole cycle in 12 ms.
"$bin" simulate --duration 0.005 --q 1 --ps 8 -o "$tmp/short.csv" >/dev/null 2>&1
"$bin" simulate --duration 0.012 --q 1 --ps 8 -o "$tmp/one.csv" >/dev/null 2>&1
want='holds 0 whole cycles in 5 ms: at least one is needed'
expect_fail 1 "$want" "$tmp/p.csv" -- "$bin" invert "$tmp/short.csv" -o "$tmp/p.csv"
"$bin" report "$tmp/short.csv" -o "$tmp/s.pdf" >/dev/null 2>"$tmp/err"
check "report of the 5 ms clip: $(tail -1 "$tmp/err")" grep -q "$want" "$tmp/err"
mkdir -p "$tmp/sh" && cp "$tmp/short.csv" "$tmp/sh/"
"$bin" run "$tmp/sh" --out "$tmp/S" >/dev/null 2>"$tmp/err"
check "run's row of the 5 ms clip says it: $(cat "$tmp/err")" grep -q "$want" "$tmp/S/summary.csv"
if "$bin" invert "$tmp/one.csv" -o "$tmp/p1.csv" 2>"$tmp/err"; then
  check "a clip with one whole cycle: the stationary fit" grep -q '^# fit_kind=stationary$' "$tmp/p1.csv"
else
  bad "a clip with one whole cycle: $(cat "$tmp/err")"
fi

# ---- figures on a synthetic two-sided glide: Q and q_asym each on a
# panel and an axis of their own (the right margin, beyond the frame,
# holds no axis).
if "$bin" report "$tmp/in/t01.csv" -o "$tmp/t.pdf" --dir "$tmp/T" >/dev/null 2>"$tmp/err"; then
  png="$tmp/T/figures/tension.png"
  ink=$("$pngtool" inkbox "$png" 1165 1200 90 800)
  check "Q(t): no second y axis (ink $ink right of the frame)" awk -v i="$ink" 'BEGIN { exit !(i == 0) }'
  g=$("$pngtool" cols "$png" 009E73 0 1200 90 800)
  check "Q(t): q_asym drawn on its own panel ($g columns)" [ "$g" -gt 800 ]
else
  bad "report of a glide: $(cat "$tmp/err")"
fi

# ---- real clips: the verdict, the index and the stationary figure.
if need_real "$data/video/bagls_0.mp4" "the real clips' verdicts and figures"; then
  printf 'path,fps,mm_per_px,side\n%s,4000,0.05,\n' "$data/video/bagls_0.mp4" >"$tmp/real.csv"
  [ -e "$data/video-ref/bagls390.mp4" ] &&
    printf '%s,6000,0.05,\n' "$data/video-ref/bagls390.mp4" >>"$tmp/real.csv"
  "$bin" run --manifest "$tmp/real.csv" --out "$tmp/B" >/dev/null 2>"$tmp/err"
  row=$(grep '^bagls_0,' "$tmp/B/summary.csv")
  echo "$row" | grep -q ',beyond reach (1 of 1 frames),' &&
    ok "index: bagls_0 (its one frame flagged) is 'beyond reach', not ok" ||
    bad "index: bagls_0's row: $(echo "$row" | cut -c1-200)"
  # Its report's page 1 has long words (a word wider than the line is
  # cut between whole UTF-8 characters, never inside one).
  if [ -e "$data/video-ref/bagls390.mp4" ]; then
    row=$(grep '^bagls390,' "$tmp/B/summary.csv")
    echo "$row" | grep -q ',failed,' && bad "bagls390: $(echo "$row" | cut -d, -f4-6)" ||
      ok "bagls390: its report is written ($(echo "$row" | cut -d, -f4))"
  fi
  log="$tmp/B/bagls_0/log.txt"
  n=$(grep -c "^glissando: warning: .*beyond the model's reach" "$log")
  check "bagls_0: one line says the model cannot reach it ($n)" [ "$n" = 1 ]
  check "bagls_0: no 'did not converge' beside it" sh -c "! grep -q 'did not converge' '$log'"
  png="$tmp/B/bagls_0/figures/tension.png"
  b=$("$pngtool" cols "$png" 0072B2 0 1200 90 800)
  check "bagls_0 (stationary): Q drawn across the recording ($b columns)" [ "$b" -gt 900 ]
  ink=$("$pngtool" inkbox "$png" 1165 1200 90 800)
  check "bagls_0: no second y axis (ink $ink)" awk -v i="$ink" 'BEGIN { exit !(i == 0) }'
fi
if need_real "$data/contours/FD003_pre_segdata.txt" "a real clip whose passes settle"; then
  "$bin" import-contours "$data/contours/FD003_pre_segdata.txt" --fps 8000 -o "$tmp/fd.csv" 2>/dev/null
  "$bin" invert "$tmp/fd.csv" -o "$tmp/fd_p.csv" --summary "$tmp/fd.json" 2>"$tmp/err"
  check "FD003_pre: converged ($(json fit_verdict "$tmp/fd.json"))" [ "$(json converged "$tmp/fd.json")" = true ]
  check "FD003_pre: no 'did not converge' warning" sh -c "! grep -q 'did not converge' '$tmp/err'"
  if command -v pdftotext >/dev/null; then
    "$bin" report "$tmp/fd.csv" -o "$tmp/fd.pdf" --dir "$tmp/FD" >/dev/null 2>&1
    q_lo=$(grep -v '^#' "$tmp/FD/params.csv" | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_lo") c = i; next } c && $c != "nan" { n++ } END { print n + 0 }')
    text=$(pdftotext "$tmp/fd.pdf" - 2>/dev/null)
    if [ "$q_lo" = 0 ]; then
      echo "$text" | grep -q 'no interval for Q' && ! echo "$text" | grep -q 'uncertainty band\.' &&
        ok "FD003_pre: no Q interval, and the report says so (no band claimed)" ||
        bad "FD003_pre: Q_lo all nan, the report says: $(echo "$text" | grep -i 'band\|interval' | head -3)"
    else
      ok "FD003_pre: Q has an interval ($q_lo frames)"
    fi
  fi
fi
finish
