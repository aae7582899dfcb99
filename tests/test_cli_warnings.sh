#!/usr/bin/env bash
# Warnings are data: one table (include/glissando/warning.h) gives each
# its code, severity and message, and whoever shows them reads the list.
# The test build's own warning (GLS_WARNING_TEST, raised by invert when
# GLS_TEST_WARNING=1) has no code of its own beyond its table entry and
# the line that raises it, yet shows in all four places: invert's stderr,
# invert's summary JSON ("warnings": code, severity, message, t0_s, t1_s),
# the report's PDF (its "Warnings and notes" page) and a run's index.html
# and summary.csv. Without GLS_TEST_WARNING none of them has it, and the
# program as installed (the second argument: built without GLS_TESTING)
# has no such hook.
# Usage: test_cli_warnings.sh TEST_BUILD_GLISSANDO [GLISSANDO]
bin="$1"
plain="${2:-}"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"

# jq -e, its output aside (the check's line shows).
jqe() { jq -e "$@" >/dev/null; }

make_batch "$tmp/in" 0 1 || finish
traj="$tmp/in/t01.csv"
msg="a test build's own warning over"

GLS_TEST_WARNING=1 "$bin" invert "$traj" -o "$tmp/p.csv" --summary "$tmp/s.json" \
  >/dev/null 2>"$tmp/err"
check "stderr: one line 'glissando: warning: INPUT: $msg ...': $(cat "$tmp/err")" \
  grep -qx "glissando: warning: $traj: $msg 0-0.1 s" "$tmp/err"
check "summary JSON: the warning as data (code, severity, message, span)" \
  jqe --arg m "$traj: $msg 0-0.1 s" \
  '[.warnings[] | select(.code == "test" and .severity == "warning" and .message == $m
     and .t0_s == 0 and (.t1_s | . > 0.09 and . < 0.11))] | length == 1' "$tmp/s.json"
"$bin" invert "$traj" -o "$tmp/p0.csv" --summary "$tmp/s0.json" >/dev/null 2>"$tmp/err0"
none() { # FILE... : none holds the test warning
  ! grep -qF "$msg" "$@"
}
check "without GLS_TEST_WARNING: an empty array, nothing on stderr" \
  jqe '.warnings == []' "$tmp/s0.json"
check "without GLS_TEST_WARNING: nothing on stderr" none "$tmp/err0"
if [ -n "$plain" ]; then
  GLS_TEST_WARNING=1 "$plain" invert "$traj" -o "$tmp/p1.csv" --summary "$tmp/s1.json" \
    >/dev/null 2>"$tmp/err1"
  check "the installed program ignores GLS_TEST_WARNING" none "$tmp/err1" "$tmp/s1.json"
fi

GLS_TEST_WARNING=1 "$bin" report "$traj" -o "$tmp/r.pdf" --dir "$tmp/R" >/dev/null 2>"$tmp/err"
rc=$?
check "report: exit $rc (want 0), the PDF written" test "$rc" = 0 -a -s "$tmp/r.pdf"
check "report's stderr says it" grep -qF "glissando: warning: $traj: $msg" "$tmp/err"
check "report's invert.json carries it" \
  jqe '[.warnings[] | select(.code == "test")] | length == 1' "$tmp/R/invert.json"
if command -v pdftotext >/dev/null; then
  pdftotext "$tmp/r.pdf" "$tmp/r.txt"
  check "report PDF: the warning under 'Warnings and notes of the run'" \
    awk -v m="$msg" '/Warnings and notes of the run/ { h = 1 } h && index($0, m) { f = 1 } END { exit !f }' "$tmp/r.txt"
else
  skipped=$((skipped + 1))
  echo "skip the PDF's text: pdftotext (poppler-utils) not installed"
fi

GLS_TEST_WARNING=1 "$bin" run "$tmp/in" --out "$tmp/A" --jobs 1 >"$tmp/out" 2>"$tmp/err"
check "run: 1 ok: $(cat "$tmp/out")" grep -q ': 1 ok' "$tmp/out"
check "run's index.html shows it" grep -q "warning: [^<]*t01.csv: $msg" "$tmp/A/index.html"
check "run's summary.csv shows it" grep -q "warning: [^<]*t01.csv: $msg" "$tmp/A/summary.csv"
"$bin" run "$tmp/in" --out "$tmp/B" --jobs 1 >/dev/null 2>&1
check "without GLS_TEST_WARNING the run's index.html and summary.csv have none" \
  none "$tmp/B/index.html" "$tmp/B/summary.csv"
finish
