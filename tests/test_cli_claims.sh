#!/usr/bin/env bash
# What the program says must fit what the user did and what the file
# holds: advice names only the options of the command that was run, the
# provenance words say what the recording states, and jitter says what
# inflates it. Each check is a fact about the words, not a saved output.
# Usage: test_cli_claims.sh GLISSANDO SOURCE_DIR
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$(cd "$2" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
# has FILE TEXT NAME / lacks FILE TEXT NAME: fixed-string checks.
has() { if grep -aqF -- "$2" "$1"; then ok "$3"; else bad "$3: no '$2' in: $(head -c 400 "$1")"; fi; }
lacks() { if grep -aqF -- "$2" "$1"; then bad "$3: '$2' in: $(grep -aF -- "$2" "$1" | head -c 400)"; else ok "$3"; fi; }

# A PNG image (8x8 grey) written here, not a recording.
python3 - "$tmp/image.png" <<'PY'
import struct, sys, zlib
def chunk(t, d):
    return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
raw = b''.join(b'\x00' + bytes([128] * 8) for _ in range(8))
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n'
    + chunk(b'IHDR', struct.pack('>IIBBBBB', 8, 8, 8, 0, 0, 0, 0))
    + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
PY

# An image given to invert: what it is, not its bytes.
"$bin" invert "$tmp/image.png" -o "$tmp/p.csv" 2>"$tmp/err"
rc=$?
[ "$rc" -ne 0 ] && ok "invert image.png exits $rc" || bad "invert image.png exits 0"
has "$tmp/err" "PNG image" "invert image.png: says it is a PNG image"
lacks "$tmp/err" "PNG'" "invert image.png: no header bytes quoted"
[ "$(wc -l <"$tmp/err")" -eq 1 ] && ok "invert image.png: one line" || bad "invert image.png: $(wc -l <"$tmp/err") lines"
[ ! -e "$tmp/p.csv" ] && ok "invert image.png: no output" || bad "invert image.png: wrote output"

# An image given to extract: one image is not a clip; no --roi advice.
"$bin" extract "$tmp/image.png" -o "$tmp/t.csv" 2>"$tmp/err"
rc=$?
[ "$rc" -ne 0 ] && ok "extract image.png exits $rc" || bad "extract image.png exits 0"
has "$tmp/err" "one image, not a clip" "extract image.png: says one image is not a clip"
lacks "$tmp/err" "--roi" "extract image.png: no --roi advice"
lacks "$tmp/err" "fps" "extract image.png: no frame-rate warning for an image"

# The paper method fits one side; with no --side given, the advice must
# not be to leave --side out.
"$bin" simulate --q 1.2 --q-asym 1.3 --ps 10 --duration 0.3 -o "$tmp/asym.csv" 2>/dev/null ||
  bad "simulate asym"
"$bin" invert "$tmp/asym.csv" --method paper -o "$tmp/ap.csv" 2>"$tmp/err" >/dev/null ||
  bad "invert --method paper"
has "$tmp/err" "leads the left" "paper method on asymmetric folds: the phase warning"
lacks "$tmp/err" "leave out --side" "paper method without --side: no 'leave out --side'"
has "$tmp/err" "--method fast" "paper method: names the option that fits both sides"
"$bin" invert "$tmp/asym.csv" --side left -o "$tmp/al.csv" 2>"$tmp/err" >/dev/null ||
  bad "invert --side left"
has "$tmp/err" "leave out --side" "--side left given: 'leave out --side' stays"

# Provenance: a trajectory that states fs_hz (and has mm columns, no
# calibration) is not "not stated", and a rest opening nobody gave is not
# "given".
{
  echo "# fs_hz=4000"
  "$bin" simulate --q 1.2 --ps 10 --duration 0.3 --fs 4000 --noise 0.005 --quant 0.01 \
    -o "$tmp/sim.csv" 2>/dev/null
  grep -v '^#' "$tmp/sim.csv" | cut -d, -f1-3
} >"$tmp/plain.csv"
"$bin" invert "$tmp/plain.csv" -o "$tmp/pp.csv" --summary "$tmp/ps.json" --plot "$tmp/fig" \
  2>"$tmp/err" >/dev/null || bad "invert plain.csv: $(head -c 300 "$tmp/err")"
python3 - "$tmp/ps.json" >"$tmp/rec" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print("fps_source=" + j["recording"]["fps_source"])
print("mm_per_px=" + j["recording"]["mm_per_px"])
print("rest_opening_source=" + j.get("rest_opening_source", "absent"))
PY
has "$tmp/rec" "fps_source=stated in the file" "summary: fs_hz stated in the file is said so"
lacks "$tmp/rec" "not stated" "summary: nothing the file states is 'not stated'"
has "$tmp/rec" "mm_per_px=none (the file's distances are in mm)" "summary: mm columns need no calibration"
if grep -q "rest_opening_source=given" "$tmp/rec"; then
  bad "rest opening nobody gave is 'given'"
else
  ok "rest opening source: $(grep rest_opening_source "$tmp/rec")"
fi
lacks "$tmp/pp.csv" "as given" "params.csv: the rest opening is not 'as given'"
# The figures' caption is in each PDF's Subject (plain text).
for f in "$tmp"/fig/*.pdf; do
  strings "$f" | grep -a '/Subject' >"$tmp/subject"
  has "$tmp/subject" "Recording:" "$(basename "$f"): its caption is readable"
  has "$tmp/subject" "fps [stated in the file]" "$(basename "$f"): the frame rate's source"
done
"$bin" invert "$tmp/plain.csv" --rest-opening 5 -o "$tmp/pg.csv" --summary "$tmp/pg.json" \
  2>/dev/null >/dev/null || bad "invert --rest-opening 5"
has "$tmp/pg.csv" "as given" "params.csv with --rest-opening: 'as given'"
grep -q '"rest_opening_source":[[:space:]]*"given"' "$tmp/pg.json" &&
  ok "summary with --rest-opening: given" || bad "summary with --rest-opening: not 'given'"

# report names the files it keeps where they are, and none it removes.
if "$bin" render "$src/examples/pitch_raise.csv" -o "$tmp/clip.mkv" >/dev/null 2>&1; then
  "$bin" report "$tmp/clip.mkv" --fps 3704 --mm-per-px 0.02 -o "$tmp/r.pdf" >"$tmp/out" 2>"$tmp/err" ||
    bad "report: $(head -c 300 "$tmp/err")"
  cat "$tmp/err" >>"$tmp/out"
  lacks "$tmp/out" "-> traj.csv" "report: no '-> traj.csv' for a file it removes"
  lacks "$tmp/out" " traj.csv:" "report: no message about traj.csv"
  "$bin" report "$tmp/clip.mkv" --fps 3704 --mm-per-px 0.02 -o "$tmp/r2.pdf" --dir "$tmp/keep" \
    >"$tmp/out" 2>&1 || bad "report --dir"
  has "$tmp/out" "-> $tmp/keep/traj.csv" "report --dir: the trajectory named where it is"
  [ -f "$tmp/keep/traj.csv" ] && ok "report --dir: the named file exists" || bad "report --dir: no traj.csv"
  # How far the calibration moves Ps, in words: the summary, page 1, the index.
  has "$tmp/keep/invert.json" '"calibration_sensitivity":' "summary: the calibration's leverage in words"
  has "$tmp/keep/invert.json" "with the calibration (0.02 mm/px, assumed" "summary: names the calibration and its source"
  if command -v pdftotext >/dev/null; then
    pdftotext -l 1 "$tmp/r2.pdf" - | tr '\n' ' ' >"$tmp/page1"
    has "$tmp/page1" "with the calibration (0.02 mm/px, assumed" "report page 1: the calibration's leverage"
  else
    echo "skip: report page 1's words (no pdftotext)"
  fi
  "$bin" run "$tmp/clip.mkv" --fps 3704 --mm-per-px 0.02 --out "$tmp/run" >/dev/null 2>&1 || bad "run"
  has "$tmp/run/index.html" "with the calibration (0.02 mm/px, assumed" "index.html: the calibration's leverage"
  lacks "$tmp/run/index.html" " traj.csv" "index.html: the stages' messages name no traj.csv"
  has "$tmp/run/index.html" "clip.mkv's trajectory" "index.html: the stages' messages name the input"
else
  echo "skip: report's words (render failed: no FFmpeg encoder?)"
fi

# A clip whose glottis turns halfway (two renders, 10 degrees apart, as
# one image sequence): extract advises its own --midline; report, which
# has no such option, says what to look at instead, and takes the
# sequence as its input.
mkdir -p "$tmp/ta" "$tmp/tb" "$tmp/seq"
if "$bin" render "$src/examples/pitch_raise.csv" -o "$tmp/ta/f_%04d.png" >/dev/null 2>&1 &&
   "$bin" render "$src/examples/pitch_raise.csv" -o "$tmp/tb/f_%04d.png" --tilt 10 >/dev/null 2>&1; then
  for i in $(seq 1 1000); do
    n=$(printf %04d "$i")
    if [ "$i" -le 500 ]; then ln -s "$tmp/ta/f_$n.png" "$tmp/seq/f_$n.png"
    else ln -s "$tmp/tb/f_$n.png" "$tmp/seq/f_$n.png"; fi
  done
  "$bin" extract "$tmp/seq/f_%04d.png" --fps 3704 --mm-per-px 0.04 -o "$tmp/seq.csv" 2>"$tmp/err" >/dev/null ||
    bad "extract the turning sequence: $(head -c 300 "$tmp/err")"
  has "$tmp/err" "consider --midline" "extract: a turning midline, its own --midline advised"
  "$bin" report "$tmp/seq/f_%04d.png" --fps 3704 --mm-per-px 0.04 -o "$tmp/seq.pdf" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ "$rc" -eq 0 ] && ok "report takes an image sequence" || bad "report of an image sequence: exit $rc: $(head -c 300 "$tmp/err")"
  has "$tmp/err" "tilted midline (check the kymogram)" "report: a turning midline, what to look at"
  lacks "$tmp/err" "--midline" "report: no --midline (report has none)"
else
  echo "skip: the turning midline (render failed: no PNG encoder?)"
fi

# A video whose container states a rate too slow for any f0 (a camera's
# nominal rate): report and run refuse it before any work, naming --fps.
python3 - "$tmp/slow.csv" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("# fs_hz=100\ntime_s,left_mm,right_mm\n")
    for k in range(60):
        x = 0.3 * max(0.0, math.sin(2 * math.pi * 7 * k / 100))
        f.write("%.4f,%.4f,%.4f\n" % (k / 100, x, x))
PY
if "$bin" render "$tmp/slow.csv" -o "$tmp/slow.mp4" >/dev/null 2>&1; then
  "$bin" report "$tmp/slow.mp4" --mm-per-px 0.04 -o "$tmp/slow.pdf" 2>"$tmp/err"
  rc=$?
  [ "$rc" -eq 2 ] && ok "report of a 100 fps container: exit 2" || bad "report of a 100 fps container: exit $rc"
  has "$tmp/err" "states 100 fps" "report: says the rate the video states"
  has "$tmp/err" "give --fps HZ" "report: names --fps"
  lacks "$tmp/err" "time in seconds" "report: no advice about time columns"
  [ ! -e "$tmp/slow.pdf" ] && ok "report: no PDF" || bad "report: wrote a PDF"
  "$bin" run "$tmp/slow.mp4" --mm-per-px 0.04 --out "$tmp/slowrun" 2>"$tmp/err"
  rc=$?
  [ "$rc" -eq 2 ] && ok "run of a 100 fps container: exit 2" || bad "run of a 100 fps container: exit $rc"
  has "$tmp/err" "slow.mp4 100 fps" "run: names the video and its rate"
  has "$tmp/err" "nothing was worked on" "run: says nothing was worked on"
  [ ! -e "$tmp/slowrun" ] && ok "run: no output folder" || bad "run: made $tmp/slowrun"
else
  echo "skip: the slow container's refusal (render failed: no FFmpeg encoder?)"
fi

# Jitter on a glide sampled at 9 samples per period says what inflates it;
# a sustained tone at 49 samples per period says nothing.
"$bin" measure "$src/examples/pitch_raise.csv" -o "$tmp/m.csv" --summary "$tmp/m.json" 2>"$tmp/err" ||
  bad "measure glide"
has "$tmp/err" "f0 trend (a glide)" "measure glide: the trend's share of jitter on stderr"
has "$tmp/err" "samples per period" "measure glide: the sampling on stderr"
has "$tmp/m.json" "jitter_note" "measure glide: jitter_note in the summary"
python3 - "$tmp/m.json" <<'PY' && ok "measure glide: trend share and detrended jitter below jitter" || bad "measure glide: trend numbers"
import json, sys
r = json.load(open(sys.argv[1]))["recording"]
j, t, d = r["jitter_percent"], r["jitter_trend_percent"], r["jitter_detrended_percent"]
print("jitter %.2f, trend %.2f, detrended %.2f, samples/period %.1f" % (j, t, d, r["samples_per_cycle"]))
sys.exit(0 if 0.3 < t < j and d < j and 8 < r["samples_per_cycle"] < 11 else 1)
PY
"$bin" simulate --q 1.2 --ps 10 --fs 8000 --noise 0.002 -o "$tmp/tone.csv" 2>/dev/null || bad "simulate tone"
"$bin" measure "$tmp/tone.csv" -o "$tmp/m2.csv" --summary "$tmp/m2.json" 2>"$tmp/err" || bad "measure tone"
lacks "$tmp/err" "jitter" "measure sustained tone: no jitter note"
lacks "$tmp/m2.json" "jitter_note" "measure sustained tone: no jitter_note"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
