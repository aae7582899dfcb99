#!/usr/bin/env bash
# Item by item: what a new user trips over and what an attack
# found. Each item_N checks one numbered item of that list against the
# behaviour a careful user expects (not against numbers printed before).
# Usage: test_cli_ux.sh GLISSANDO SOURCE_DIR [SHARED_DATA] [ITEM...]
#   (items: numbers; default all)
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$(cd "$2" && pwd)"
shared="${3:-}"
shift $(( $# < 3 ? $# : 3 ))
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
# check NAME COMMAND...: ok if the command succeeds.
check() { local name="$1"; shift; if "$@"; then ok "$name"; else bad "$name"; fi; }
# rc_is WANT NAME CMD...: runs CMD (stderr to $tmp/err), wants exit WANT.
rc_is() {
  local want="$1" name="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then ok "$name: exit $rc: $(head -c 200 "$tmp/err" | head -n 1)"
  else bad "$name: exit $rc (want $want): $(head -c 300 "$tmp/err" | head -n 1)"; fi
}
no_tmp() { ! find "$1" -name '*tmp-*' | grep -q .; }
# y_extent SVG COLOUR WIDTH [BELOW]: the vertical extent (px) of the curves
# drawn with stroke COLOUR and WIDTH (round joins: series, not legend
# swatches), counting points below row BELOW only (a lower panel).
y_extent() {
  python3 - "$@" <<'PY'
import re, sys
svg, colour, width = open(sys.argv[1]).read(), sys.argv[2], sys.argv[3]
below = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
ys = []
for style, d in re.findall(r'<path style="([^"]*)" d="([^"]*)"', svg):
    if f'stroke-width:{width};' in style and f'stroke:{colour}' in style and 'linejoin:round' in style:
        ys += [y for y in map(float, re.findall(r'-?[0-9.]+', d)[1::2]) if y > below]
print(f'{max(ys) - min(ys):.1f}' if ys else -1)
PY
}
# interrupt SIG PATH -- CMD...: runs CMD in the background and sends it SIG
# as soon as a file whose path matches PATH (find -path, from .) exists:
# while it writes a temporary. Returns 0 if caught so ($tmp/caught says
# what was seen), 1 if CMD ended first, 2 if the temporary was seen but
# CMD had finished (renamed it and exited) before the signal arrived.
interrupt() {
  local sig="$1" pat="$2" seen="" rc=1
  shift 3
  "$@" >/dev/null 2>&1 &
  local pid=$!
  while kill -0 "$pid" 2>/dev/null; do
    seen=$(find . -path "$pat" -print -quit 2>/dev/null)
    if [ -n "$seen" ]; then
      if kill -s "$sig" "$pid" 2>/dev/null; then rc=0; else rc=2; fi
      break
    fi
    sleep 0.02
  done
  local st=0
  wait "$pid" 2>/dev/null || st=$?
  # Exit 0 after a signal: the run had finished (a zombie takes signals).
  [ $rc -eq 0 ] && [ $st -eq 0 ] && rc=2
  echo "$seen" >"$tmp/caught"
  return $rc
}
# interrupt_writer WHAT OUT PATTERN CMD...: with an older OUT in place, CMD
# is interrupted (SIGTERM, then SIGINT) while a temporary named PATTERN
# exists: none may stay, OUT must stay the older one.
interrupt_writer() {
  local what="$1" out="$2" pat="$3" sig
  shift 3
  for sig in TERM INT; do
    # A signal that came too late (the run had just finished) says
    # nothing: try again, a few times.
    local try=0 rc=2
    while [ $rc -eq 2 ] && [ $try -lt 5 ]; do
      printf 'older\n' >"$out"
      rc=0
      interrupt "$sig" "$pat" -- "$@" || rc=$?
      try=$((try + 1))
    done
    if [ $rc -eq 0 ]; then
      ok "17 $what SIG$sig: caught while writing $(cat "$tmp/caught")"
    else
      bad "17 $what SIG$sig: the run ended before a temporary was seen"
    fi
    check "17 $what SIG$sig: no temporary left" no_tmp .
    check "17 $what SIG$sig: the older $out intact" grep -qx older "$out"
  done
}

cd "$tmp" || exit 1
# A short recording, phonating throughout (0.1 s at 4000 Hz).
"$bin" simulate --duration 0.1 --fs 4000 --q 1.5 --ps 10 -o rec.csv 2>/dev/null \
  || { echo "FAIL simulate"; exit 1; }

# skip_shared WHAT: true (and says so) when the shared real data is absent.
skip_shared() {
  [ -n "$shared" ] && [ -d "$shared/$1" ] && return 1
  echo "skip $1: no shared data at '${shared:-(none given)}/$1'"
  return 0
}

item_1() {
  skip_shared contours && return
  "$bin" import-contours "$shared/contours/FN003_segdata.txt" -o fn.csv 2>imp.err
  check "1 import-contours notes the assumed calibration" grep -q 'assumed 0.1 mm per pixel' imp.err
  "$bin" invert fn.csv -o fnp.csv --summary fns.json --fit fnf.csv --plot fnfig 2>inv.err
  for f in fnp.csv fnf.csv; do
    check "1 $f: mm_per_px=0.1" grep -qx '# mm_per_px=0.1' $f
    check "1 $f: mm_per_px_source=assumed_default" grep -qx '# mm_per_px_source=assumed_default' $f
    check "1 $f: fps_source assumed from the file name" grep -q '^# fps_source=assumed_from_file_name' $f
    check "1 $f: the side convention" grep -q '^# left_side=image_left' $f
  done
  check "1 summary.json: recording.mm_per_px_source" grep -q '"mm_per_px_source":[[:space:]]*"assumed_default"' fns.json
  check "1 summary.json: recording.fps_source" grep -q '"fps_source":[[:space:]]*"assumed_from_file_name' fns.json
  check "1 summary.json: recording.left_side" grep -q '"left_side":[[:space:]]*"image_left' fns.json
  check "1 invert notes the assumed calibration and Ps's leverage" \
    grep -Eq 'Ps scales about [0-9.]+:1 with the calibration \(0.1 mm/px, assumed, \+-35 %\)' inv.err
  # (pressure's caption says the scale of Ps first: figures.md)
  for fig in fit trajectories f0 pressure mass_tension; do
    check "1 figure $fig's caption: calibration, fps and side with sources" \
      grep -aq 'Subject (\([^()]*; \)\{0,1\}Recording: 0.1 mm/px \[assumed default\]; 10000 fps \[assumed from the file name\]; left = image left' fnfig/$fig.pdf
  done
  # The same with the calibration given: the figures say it was given.
  "$bin" import-contours "$shared/contours/FN003_segdata.txt" --fps 10000 --mm-per-px 0.05 -o fn5.csv 2>/dev/null
  "$bin" invert fn5.csv -o fn5p.csv 2>inv5.err
  check "1 given calibration carried" grep -qx '# mm_per_px_source=given' fn5p.csv
  check "1 given calibration without its source: noted as assumed" \
    grep -Eq 'with the calibration \(0.05 mm/px, assumed' inv5.err
}

item_2() {
  "$bin" simulate --duration 0.01 --fs 4000 --q 1.5 --ps 10 -o short.csv 2>/dev/null
  mkdir -p fr
  "$bin" render short.csv --codec png -o 'fr/f_%04d.png' >/dev/null 2>&1
  "$bin" extract 'fr/f_%04d.png' --mm-per-px 0.04 -o e2.csv >/dev/null 2>e2.err
  check "2 extract warns about a container rate under 1000 fps" grep -q 'warning: .*fps' e2.err
  check "2 ... and names --fps" grep -q -- '--fps' e2.err
  "$bin" extract 'fr/f_%04d.png' --fps 4000 --mm-per-px 0.04 -o e3.csv >/dev/null 2>e3.err
  check "2 no warning with --fps given" sh -c "! grep -q warning e3.err"
  check "2 fps_source=given" grep -qx '# fps_source=given' e3.csv
}

item_3() {
  mkdir -p fr
  [ -e fr/f_0001.png ] || { "$bin" simulate --duration 0.01 --fs 4000 --q 1.5 --ps 10 -o short.csv 2>/dev/null;
    "$bin" render short.csv --codec png -o 'fr/f_%04d.png' >/dev/null 2>&1; }
  "$bin" extract 'fr/f_%04d.png' --fps 4000 -o px.csv >/dev/null 2>&1
  rc_is 1 "3 invert on a pixel trajectory fails" "$bin" invert px.csv -o ppx.csv
  check "3 ... saying it is in pixels" grep -q 'pixels' "$tmp/err"
  check "3 ... and how to calibrate (--mm-per-px)" grep -q -- '--mm-per-px' "$tmp/err"
  check "3 ... not 'no column named left_mm'" sh -c "! grep -q 'no column named' '$tmp/err'"
}

item_4() {
  # The bundled example phonates throughout: the demo's inversion says
  # nothing on stderr (no note, no warning), and its last frame is fitted.
  "$bin" invert "$src/examples/pitch_raise.csv" -o d4.csv --fit d4f.csv \
    --summary d4.json --plot d4fig --wav d4.wav 2>d4.err
  check "4 the demo's inversion prints no note or warning" test ! -s d4.err
  [ -s d4.err ] && echo "     stderr: $(cat d4.err)"
  last=$(grep -v '^#' d4.csv | tail -1)
  case "$last" in *nan*|*unvoiced*) bad "4 last frame not fitted: $last" ;;
    *) ok "4 last frame fitted: $last" ;; esac
  "$bin" invert rec.csv -o d4r.csv 2>d4r.err
  check "4 a short phonating clip: no 'no phonation' note" sh -c "! grep -q 'no phonation' d4r.err"
  skip_shared contours && return
  for f in "$shared"/contours/*_segdata.txt; do
    b=$(basename "$f" _segdata.txt)
    "$bin" import-contours "$f" -o "c4_$b.csv" 2>/dev/null
    "$bin" invert "c4_$b.csv" -o "c4p_$b.csv" 2>c4.err
    if grep -q 'no phonation' c4.err; then bad "4 $b: $(grep -o 'no phonation[^;]*' c4.err)"
    else ok "4 $b: no spurious 'no phonation' note"; fi
  done
}

item_5() {
  # invert --plot draws the trajectories figure once, with both sides: the
  # same inversion of the left side alone must give another figure.
  awk -F, '/^#/ { print; next } { print $1 "," $2 }' rec.csv >left_only.csv
  "$bin" invert rec.csv -o p5.csv --plot f5both 2>/dev/null
  "$bin" invert left_only.csv -o p5l.csv --plot f5left 2>/dev/null
  check "5 both trajectory figures written" test -s f5both/trajectories.svg -a -s f5left/trajectories.svg
  check "5 the figure of a two-sided recording shows the right side too" \
    sh -c "! cmp -s f5both/trajectories.svg f5left/trajectories.svg"
  check "5 the demo draws each figure once (no second plot --traj)" \
    sh -c "! grep -q 'plot --traj' '$src/scripts/demo.sh'"
}

item_6() {
  # Usage is checked before any work: a ROI that does not fit the frames is
  # refused from the first frame, before a clip whose end is damaged is
  # decoded (which would fail as bad data, exit 1, after all the work).
  "$bin" render rec.csv -o v6.avi >/dev/null 2>&1
  head -c $(( $(stat -c %s v6.avi) * 2 / 3 )) v6.avi >t6.avi
  rc_is 2 "6 extract --roi outside the frames: usage error before decoding" \
    "$bin" extract t6.avi --fps 4000 -o e6.csv --roi 1000,1000,16,16
  check "6 ... naming the ROI" grep -q 'ROI' "$tmp/err"
  rc_is 2 "6 verify --plot without --out: at once" timeout 5 "$bin" verify --plot
  rc_is 2 "6 invert --fmin 0 before reading the file" "$bin" invert missing.csv -o p6.csv --fmin 0
  rc_is 2 "6 render --tilt 1e308 before reading the file" "$bin" render missing.csv -o v6b.mkv --tilt 1e308
  # A PNG sequence into a missing folder: refused at once, not after the
  # 8000 frames are drawn.
  [ -e long.csv ] || "$bin" simulate --duration 2 --fs 4000 -o long.csv 2>/dev/null
  start=$(date +%s)
  rc_is 1 "6 render into a missing folder fails" "$bin" render long.csv --codec png -o 'nodir6/f_%04d.png'
  [ $(( $(date +%s) - start )) -le 2 ] && ok "6 ... at once, before drawing" || bad "6 ... after $(( $(date +%s) - start )) s of work"
}

item_7() {
  "$bin" help verify >hv.txt
  check "7 help verify has no '%%'" sh -c "! grep -q '%%' hv.txt"
  for c in simulate analyze extract render invert verify plot import-contours; do
    "$bin" help $c | grep -q '%%' && bad "7 help $c prints '%%'"
  done
  mkdir -p fr
  [ -e fr/f_0001.png ] || { "$bin" simulate --duration 0.01 --fs 4000 --q 1.5 --ps 10 -o short.csv 2>/dev/null;
    "$bin" render short.csv --codec png -o 'fr/f_%04d.png' >/dev/null 2>&1; }
  "$bin" extract 'fr/f_%04d.png' --fps 4000 --mm-per-px 0.04 -o e7.csv >/dev/null 2>&1
  check "7 extract metadata free of '-n'/'+n' jargon" sh -c "! grep -q '[-+]n (image' e7.csv"
  check "7 extract metadata say the fold on the image's left" grep -q "fold on the image's left" e7.csv
  "$bin" simulate --duration 0.3 --q 1.3 --ps 10 -o v7.csv --wav v7.wav 2>/dev/null
  "$bin" analyze v7.wav -o a7.csv --cycles c7.csv 2>/dev/null
  head7=$(grep -v '^#' a7.csv | head -1); headc=$(grep -v '^#' c7.csv | head -1)
  case "$head7" in *_mm*) bad "7 analyze on audio: frames columns in mm: $head7" ;;
    *) ok "7 analyze on audio: frames columns $head7" ;; esac
  case "$headc" in *peak_mm*|*open_quotient*) bad "7 analyze on audio: cycle columns $headc" ;;
    *) ok "7 analyze on audio: cycle columns $headc" ;; esac
  "$bin" analyze rec.csv -o a7t.csv --cycles c7t.csv 2>/dev/null
  check "7 analyze on a trajectory keeps mm and open_quotient" grep -q '^start_s,end_s,side,f0_hz,peak_mm,open_quotient$' c7t.csv
}

item_14() {
  { echo 'time_s,left_mm'; for k in $(seq 0 99); do echo "$((k * 1000)),0.$((k % 7))"; done; } >slow.csv
  rc_is 1 "14 invert: 1000 s steps are bad data" "$bin" invert slow.csv -o p14.csv
  check "14 ... the message speaks of the file's rate" grep -q 'slow.csv' "$tmp/err"
  rc_is 1 "14 analyze: 1000 s steps are bad data" "$bin" analyze slow.csv -o a14.csv
  { echo 'time_s,left_mm'; for k in $(seq 1 50); do echo "${k}e300,0.$((k % 7))"; done; } >huge.csv
  rc_is 1 "14 invert: times near 1e300 are bad data" "$bin" invert huge.csv -o p14.csv
  awk 'BEGIN { print "time_s,left_mm"; for (k = 0; k < 2000; k++) printf "%.12e,%.3f\n", k * 1e-9, 0.1 + 0.05 * sin(k / 5) }' >ns.csv
  rc_is 1 "14 invert: 1 ns steps are bad data" "$bin" invert ns.csv -o p14.csv
  rc_is 1 "14 analyze: 1 ns steps are bad data" "$bin" analyze ns.csv -o a14.csv
  python3 - <<'PY'
import struct
def wav(name, rate, n=4000):
    data = b''.join(struct.pack('<h', int(8000 * ((k // 20) % 2))) for k in range(n))
    hdr = b'RIFF' + struct.pack('<I', 36 + len(data)) + b'WAVEfmt ' + struct.pack('<IHHIIHH', 16, 1, 1, rate, (rate * 2) & 0xffffffff, 2, 16) + b'data' + struct.pack('<I', len(data))
    open(name, 'wb').write(hdr + data)
wav('hz1.wav', 1)
wav('hz2g.wav', 2**31)
PY
  rc_is 1 "14 analyze: a WAV at 1 Hz is bad data" "$bin" analyze hz1.wav -o a14.csv
  rc_is 1 "14 analyze: a WAV at 2^31 Hz is bad data" "$bin" analyze hz2g.wav -o a14.csv
  mkdir -p tiny
  for k in 1 2 3 4 5 6; do printf 'P5\n1 1\n255\n\x80' >"tiny/t_00$k.pgm"; done
  rc_is 1 "14 extract: 1x1 frames are bad data" "$bin" extract 'tiny/t_%03d.pgm' --fps 4000 -o e14.csv
  { echo 'time_s,left_mm,right_mm'; for k in $(seq 0 9); do echo "0.000$k,1e308,0.1"; done; } >far.csv
  rc_is 1 "14 render: distances of 1e308 mm are bad data" "$bin" render far.csv -o far.mkv
  rc_is 2 "14 invert --fmin 0 is a usage error" "$bin" invert rec.csv -o p14.csv --fmin 0
  rc_is 2 "14 invert --window 0 is refused" "$bin" invert rec.csv -o p14.csv --window 0
  rc_is 2 "14 analyze --window 0 is refused the same way" "$bin" analyze rec.csv -o a14.csv --window 0
  rc_is 2 "14 analyze --fmax below --fmin" "$bin" analyze rec.csv -o a14.csv --fmin 300 --fmax 200
}

item_8() {
  rc_is 0 "8 render -o clip.mp4 without --codec works (codec follows the container)" \
    "$bin" render rec.csv -o clip.mp4
  check "8 ... clip.mp4 written" test -s clip.mp4
  (umask 002; "$bin" render rec.csv -o um.mkv >/dev/null 2>&1)
  mode=$(stat -c %a um.mkv 2>/dev/null)
  [ "$mode" = 664 ] && ok "8 rendered files follow the umask (002 -> $mode)" \
    || bad "8 rendered file mode $mode under umask 002 (want 664)"
  # Progress of a long render (8000 frames) on a terminal (script gives
  # the command a pseudo-terminal), and none into a file.
  [ -e long.csv ] || "$bin" simulate --duration 2 --fs 4000 -o long.csv 2>/dev/null
  if command -v script >/dev/null; then
    script -qec "'$bin' render long.csv --size 32x32 -o pr.mkv" /dev/null >pr.out 2>&1
    n=$(tr '\r' '\n' <pr.out | grep -c '^render *[0-9]*%')
    [ "$n" -ge 50 ] && ok "8 render of 8000 frames on a terminal: $n progress updates ($(tr '\r' '\n' <pr.out | grep '^render' | sed -n '2p;$p' | tr '\n' ' '))" \
      || bad "8 render of 8000 frames on a terminal: $n progress updates"
  else
    echo "skip 8 progress: no 'script' to give render a terminal"
  fi
  "$bin" render long.csv --size 32x32 -o pr2.mkv >/dev/null 2>pr2.err
  check "8 ... no progress when stderr is a file" sh -c "! grep -q '%' pr2.err"
  check "8 ... the video written" test -s pr2.mkv
}

item_18() {
  # A full disk: a PNG-sequence render leaves no frame (not a 0-byte one).
  mkdir -p full
  if ! mount -t tmpfs -o size=200k tmpfs full 2>/dev/null; then
    echo "skip 18: cannot mount a small tmpfs here (needs root)"; return
  fi
  rc_is 1 "18 render --codec png onto a full disk fails" "$bin" render rec.csv --codec png -o 'full/f_%04d.png'
  n=$(find full -type f | wc -l)
  [ "$n" -eq 0 ] && ok "18 ... and leaves no frame behind" || bad "18 left $n files: $(ls -la full | head -3 | tr '\n' ' ')"
  umount full
}

item_9() {
  # A short clip (80 frames, 4 cycles): frames from its cycles.
  "$bin" simulate --observable lower --duration 0.02 --q 1.5 -o sc.csv 2>/dev/null
  "$bin" analyze sc.csv -o scf.csv --cycles scc.csv 2>sc.err
  nf=$(grep -vc '^#' scf.csv); nc=$(grep -v '^#' scc.csv | grep -c ',left,')
  [ "$nf" -ge 3 ] && [ "$nf" -eq $((nc + 1)) ] && ok "9 short clip: $((nf - 1)) frames, one per left cycle" \
    || bad "9 short clip: $((nf - 1)) frames for $nc cycles"
  check "9 ... f0 near the model's 198 Hz" awk -F, '!/^#/ && $1 != "time_s" { if ($2 < 190 || $2 > 206) exit 1 }' scf.csv
  check "9 ... the metadata say so" grep -q '^# frames_from=cycles' scf.csv
  # 30 frames (7.5 ms, one whole cycle): one frame, from that cycle.
  "$bin" simulate --observable lower --duration 0.0075 --fs 4000 --q 1.5 -o c30.csv 2>/dev/null
  "$bin" analyze c30.csv -o c30f.csv --cycles c30c.csv 2>c30.err
  nf=$(grep -v '^#' c30f.csv | grep -vc '^time_s'); nc=$(grep -v '^#' c30c.csv | grep -c ',left,')
  [ "$nc" -ge 1 ] && [ "$nf" -eq "$nc" ] && ok "9 30-frame clip: $nf frame for its $nc cycle" \
    || bad "9 30-frame clip: $nf frames for $nc cycles"
  # Less than a cycle (16 frames): no frame, and the note says why.
  "$bin" simulate --observable lower --duration 0.004 --fs 4000 --q 1.5 -o c16.csv 2>/dev/null
  "$bin" analyze c16.csv -o c16f.csv 2>c16.err
  check "9 16-frame clip: the note says it holds no whole cycle" grep -q 'no whole glottal cycle' c16.err
  # analyze --plot: the analysis figure set.
  rc_is 0 "9 analyze --plot on the short clip" "$bin" analyze sc.csv -o scp.csv --plot a9fig
  for f in trajectories f0; do for e in png svg pdf; do
    check "9 ... a9fig/$f.$e written" test -s a9fig/$f.$e
  done; done
  check "9 ... the caption names the analysis" grep -aq 'Subject (Analysis of sc.csv, sampled at 4000 Hz; the clip is shorter than one analysis window' a9fig/f0.pdf
  rc_is 0 "9 analyze --plot on a 100 ms recording" "$bin" analyze rec.csv -o recf.csv --cycles recc.csv --plot a9rec
  check "9 ... its figures" test -s a9rec/trajectories.png -a -s a9rec/f0.png
  rc_is 2 "9 analyze --plot over its own input refused" "$bin" analyze a9fig/f0.png -o x9.csv --plot a9fig
  # plot --params reads analyze's frames: the same figure set.
  rc_is 0 "9 plot --params FRAMES.csv (analyze's frames)" "$bin" plot --params scp.csv -o p9fig
  check "9 ... trajectories (envelopes) and f0 drawn" test -s p9fig/trajectories.png -a -s p9fig/f0.png
  rc_is 0 "9 plot --params FRAMES.csv --traj INPUT" "$bin" plot --params scp.csv --traj sc.csv -o p9t
  for f in trajectories f0; do
    check "9 ... $f: the same caption as analyze --plot" sh -c \
      "[ \"\$(grep -ao 'Subject ([^)]*)' a9fig/$f.pdf)\" = \"\$(grep -ao 'Subject ([^)]*)' p9t/$f.pdf)\" ]"
  done
  rc_is 0 "9 plot --params of a 100 ms analysis" "$bin" plot --params recf.csv -o p9rec
  "$bin" simulate --duration 0.3 --q 1.3 -o v9.csv --wav v9.wav 2>/dev/null
  rc_is 0 "9 analyze --plot of an audio file" "$bin" analyze v9.wav -o v9f.csv --plot a9wav
  rc_is 0 "9 plot --params of its frames (full scale)" "$bin" plot --params v9f.csv -o p9wav
  rc_is 2 "9 plot --params FRAMES --truth: a usage error" "$bin" plot --params scp.csv --truth sc.csv -o p9x
}

item_10() {
  "$bin" invert rec.csv -o p10.csv --fit f10.csv 2>/dev/null
  rc_is 2 "10 plot --zoom 300:400 on a 100 ms recording is refused" "$bin" plot --fit f10.csv --zoom 300:400 -o fig10
  check "10 ... saying the recording's span" grep -q 'spans 0 to 99.75 ms' "$tmp/err"
  check "10 ... and drawing nothing" test ! -e fig10/fit.png
  rc_is 2 "10 a zoom half outside is refused too" "$bin" plot --fit f10.csv --zoom 80:120 -o fig10
  rc_is 0 "10 a zoom inside is drawn" "$bin" plot --fit f10.csv --zoom 20:40 -o fig10
}

item_11() {
  # Figures of short clips (7 to 20 ms): a real one (FN003, 15.9 ms of
  # contours) when the shared data is here, else a simulated 15 ms clip.
  if skip_shared contours; then
    "$bin" simulate --duration 0.015 --fs 10000 --q 1.5 -o s11.csv 2>/dev/null
  else
    "$bin" import-contours "$shared/contours/FN003_segdata.txt" --fps 10000 --mm-per-px 0.1 -o s11.csv 2>/dev/null
  fi
  rc_is 0 "11 invert --plot of a short clip" "$bin" invert s11.csv -o p11.csv --fit f11.csv --plot fig11
  # The zoom span (shaded orange, E69F00) of the fit figure: none on a
  # short clip (it would be the whole clip again), one on 100 ms.
  zoom='fill:rgb(90.196078%,62.352941%,0%)'
  check "11 short clip: no zoom panel repeating the whole one" sh -c "! grep -q '$zoom' fig11/fit.svg"
  "$bin" invert rec.csv -o p11r.csv --fit f11r.csv --plot fig11r 2>/dev/null
  check "11 100 ms recording: the zoom is drawn" grep -q "$zoom" fig11r/fit.svg
  rc_is 0 "11 plot --fit --zoom inside a short clip" "$bin" plot --fit f11.csv --zoom 2:6 -o fig11z
  check "11 ... draws that zoom" grep -q "$zoom" fig11z/fit.svg
  # The sliding mean of Ps (black, 3 px) is not drawn on a clip shorter
  # than two of its 50 ms windows, and the panel says why; it is on 270 ms.
  mean='stroke-width:3;stroke-linecap:round;stroke-linejoin:round;stroke:rgb(0%,0%,0%)'
  check "11 short clip: no flat sliding mean of Ps" sh -c "! grep -q '$mean' fig11/pressure.svg"
  "$bin" invert "$src/examples/pitch_raise.csv" -o p11e.csv --plot fig11e 2>/dev/null
  check "11 the bundled 270 ms example: the sliding mean drawn" grep -q "$mean" fig11e/pressure.svg
  # Minimum spans of the f0 and Ps axes (12 % of the mean f0, 2 cm H2O;
  # test_plot checks the axis ranges): a steady 20 ms voice, whose f0 and
  # Ps wobble by 0.1 %, is drawn as a nearly flat line, not across the
  # whole frame (about 600 px; 250 px in the trajectories' f0 panel).
  "$bin" simulate --duration 0.02 --fs 10000 --q 1.5 --ps 10 -o st11.csv 2>/dev/null
  "$bin" invert st11.csv -o st11p.csv --plot fig11s --fit-kind time-dependent 2>/dev/null
  blue='rgb(0%,44.705882%,69.803922%)' verm='rgb(83.529412%,36.862745%,0%)'
  for f in "f0 $blue 2.6 0" "pressure $verm 1.4 0" "trajectories $blue 2.2 420"; do
    set -- $f
    e=$(y_extent "fig11s/$1.svg" "$2" "$3" "$4")
    awk -v e="$e" 'BEGIN { exit !(e >= 0 && e < 60) }' && ok "11 steady short voice: $1 curve spans $e px (axis has a minimum span)" \
      || bad "11 steady short voice: $1 curve spans $e px of the frame"
  done
  # The kymogram of a 2 s clip: at most 3000 px wide (8000 frames).
  [ -e long.csv ] || "$bin" simulate --duration 2 --fs 4000 -o long.csv 2>/dev/null
  "$bin" render long.csv --size 128x128 --length 80 -o long128.mkv >/dev/null 2>&1
  rc_is 0 "11 extract --kymogram of a 2 s clip" "$bin" extract long128.mkv --fps 4000 --mm-per-px 0.04 -o k11.csv --kymogram k11.png
  w=$(od -An -tu1 -j16 -N4 k11.png | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
  [ "$w" -le 3000 ] && [ "$w" -ge 1000 ] && ok "11 ... $w px wide (8000 frames)" || bad "11 ... $w px wide (want 1000 to 3000)"
}

item_12() {
  # The tests that read the real data skip (exit 77, CTest's skip) when it
  # is absent, saying why.
  for t in test_cli_real_invert test_cli_import_contours test_cli_analyze; do
    bash "$src/tests/$t.sh" "$bin" "$tmp/no-shared-data" >t12.out 2>&1
    rc=$?
    if [ "$rc" -eq 77 ] && grep -q '^skip' t12.out; then ok "12 $t without the real data: skipped (77)"
    else bad "12 $t without the real data: exit $rc: $(grep -m1 -i 'fail\|skip' t12.out)"; fi
  done
}

item_13() {
  mkdir -p fig
  cp rec.csv fig/f0.png; cp fig/f0.png keep
  rc_is 2 "13 plot --params fig/f0.png -o fig refused" "$bin" plot --params fig/f0.png -o fig
  check "13 the input fig/f0.png intact" cmp -s fig/f0.png keep
  cp rec.csv fig/trajectories.svg
  rc_is 2 "13 plot --traj fig/trajectories.svg -o fig refused" "$bin" plot --traj fig/trajectories.svg -o fig
  check "13 fig/trajectories.svg intact" cmp -s fig/trajectories.svg keep
  cp rec.csv fig/fit.png
  rc_is 2 "13 invert fig/fit.png --plot fig refused" "$bin" invert fig/fit.png -o p.csv --plot fig
  check "13 fig/fit.png intact" cmp -s fig/fit.png keep
  printf 'time_s,Q,ps_cmH2O\n0,1,8\n0.05,1.2,9\n' >fig/simulation.pdf
  cp fig/simulation.pdf keep_s
  rc_is 2 "13 simulate --schedule fig/simulation.pdf --plot fig refused" \
    "$bin" simulate --schedule fig/simulation.pdf --plot fig -o s.csv
  check "13 fig/simulation.pdf intact" cmp -s fig/simulation.pdf keep_s
  mkdir -p ov
  for k in 0 1 2; do printf 'P5\n4 4\n255\n0123456789abcdef' >"ov/overlay_00000$k.png"; done
  cp ov/overlay_000001.png keep_o
  rc_is 2 "13 extract 'ov/overlay_%06d.png' --overlay ov refused" \
    "$bin" extract 'ov/overlay_%06d.png' --fps 4000 -o t.csv --overlay ov
  check "13 the input frames intact" cmp -s ov/overlay_000001.png keep_o
  rm -f p.csv
  rc_is 2 "13 invert -o p.csv --summary p.csv refused" "$bin" invert rec.csv -o p.csv --summary p.csv
  check "13 ... before any work (no p.csv)" test ! -e p.csv
  rc_is 2 "13 extract -o t.csv --kymogram t.csv refused" \
    "$bin" extract rec.csv -o t.csv --kymogram t.csv
  rc_is 2 "13 analyze -o same as --cycles via ./ refused" \
    "$bin" analyze rec.csv -o a.csv --cycles ./a.csv
  rc_is 0 "13 outputs beside the figures are fine" "$bin" invert rec.csv -o fig/params.csv --plot fig
}

item_15() {
  # render refuses the time columns invert and analyze refuse.
  printf 'time_s,left_mm,right_mm\n0,0.1,0.1\n0.00025,0.2,0.2\n0.0002,0.1,0.1\n0.00075,0.1,0.1\n' >dec.csv
  printf 'time_s,left_mm,right_mm\n0,0.1,0.1\n0.00025,0.2,0.2\n0.00025,0.1,0.1\n0.00075,0.1,0.1\n' >dup.csv
  printf 'time_s,left_mm,right_mm\n0,0.1,0.1\n0.00025,0.2,0.2\n0.0005,0.1,0.1\n0.0010,0.1,0.1\n' >gap.csv
  printf 'time_s,left_mm,right_mm\n0,0.1,0.1\n0.00025,0.2,0.2\n0.00049,0.1,0.1\n0.00075,0.1,0.1\n' >irr.csv
  for f in dec dup gap irr; do
    rc_is 1 "15 render of a $f time column is bad data" "$bin" render $f.csv -o $f.mkv
    "$bin" analyze $f.csv -o $f.a.csv >/dev/null 2>&1
    [ $? -eq 1 ] && ok "15 ... as analyze says" || bad "15 analyze took $f"
    check "15 ... no video written" test ! -e $f.mkv
  done
}

item_16() {
  "$bin" help simulate >help.txt
  check "16 help simulate states the work bound" grep -q "1e9 RK4 steps" help.txt
  rc_is 2 "16 simulate --warmup 1e7 refused" timeout 20 "$bin" simulate --warmup 1e7 -o w.csv
  grep -q "limit" "$tmp/err" && ok "16 ... naming the limit" || bad "16 no limit named"
  rc_is 2 "16 simulate --rate 4e9 refused" timeout 20 "$bin" simulate --rate 4e9 -o w.csv
  rc_is 2 "16 simulate --duration 1e6 refused" timeout 20 "$bin" simulate --duration 1e6 -o w.csv
  rc_is 0 "16 a 2 s recording at 20 kHz still runs" timeout 120 "$bin" simulate --duration 2 --fs 20000 -o w.csv
}

item_19() {
  # Under -fsanitize=float-cast-overflow these were undefined; in any build
  # they must be refused as usage errors, not run.
  rc_is 2 "19 simulate --fs 1e-6 --duration 1e6 refused" timeout 20 "$bin" simulate --fs 1e-6 --duration 1e6 -o u.csv
  rc_is 2 "19 render --tilt 1e308 refused" timeout 60 "$bin" render rec.csv --tilt 1e308 -o u.mkv
  rc_is 2 "19 render --lens 1e300 refused" timeout 60 "$bin" render rec.csv --lens 1e300 -o u.mkv
  check "19 nothing written" test ! -e u.mkv -a ! -e u.csv
}

item_20() {
  [ -e short.csv ] || "$bin" simulate --duration 0.01 --fs 4000 --q 1.5 --ps 10 -o short.csv 2>/dev/null
  # All outputs of a run or none: a failed --wav leaves no trajectory.
  rm -f a20.csv
  rc_is 1 "20 simulate with a --wav that cannot be written fails" \
    "$bin" simulate --duration 0.05 -o a20.csv --wav nodir/v.wav
  check "20 ... and leaves no -o file" test ! -e a20.csv
  rc_is 1 "20 invert with a --wav that cannot be written fails" \
    "$bin" invert rec.csv -o p20.csv --summary s20.json --wav nodir/v.wav
  check "20 ... and leaves no params or summary" test ! -e p20.csv -a ! -e s20.json
  mkfifo fifo
  rc_is 2 "20 a FIFO as -o refused" timeout 20 "$bin" invert rec.csv -o fifo
  check "20 ... and stays a FIFO" test -p fifo
  long=$(printf 'n%.0s' $(seq 1 245)).csv
  rc_is 0 "20 a 249-byte output name works" "$bin" analyze rec.csv -o "$long"
  check "20 ... written, no temporary left" test -s "$long"
  nl_name=$'new\nline.csv'
  cp rec.csv "$nl_name"
  rc_is 0 "20 invert of a file named with a newline" "$bin" invert "$nl_name" -o pn.csv --fit fn.csv
  rc_is 0 "20 ... its params are readable by plot" "$bin" plot --params pn.csv --fit fn.csv -o fign
  rc_is 0 "20 analyze of it" "$bin" analyze "$nl_name" -o an.csv
  if awk '/^#/ { next } { if (!h) { h = 1; ok = ($0 ~ /^time_s,/) } } END { exit !ok }' an.csv; then
    ok "20 ... its frames: metadata lines then the header"
  else
    bad "20 ... its frames: a metadata line broken: $(grep -v '^#' an.csv | head -1)"
  fi
  rc_is 0 "20 render to a name with a colon" "$bin" render rec.csv -o 'a:b.mkv'
  rc_is 0 "20 extract from a name with a colon" "$bin" extract 'a:b.mkv' --fps 4000 --mm-per-px 0.04 -o 'c:d.csv'
  mkdir -p 'x:y'
  rc_is 0 "20 a PNG sequence in a folder with a colon" "$bin" render short.csv --codec png -o 'x:y/f_%04d.png'
  rc_is 0 "20 ... extracted" "$bin" extract 'x:y/f_%04d.png' --fps 4000 --mm-per-px 0.04 -o xy.csv
  "$bin" >stdout.txt 2>stderr.txt
  rc=$?
  if [ "$rc" -eq 2 ] && grep -q "usage: glissando" stdout.txt && [ "$(wc -l <stderr.txt)" -eq 1 ] &&
     grep -q "^glissando: .*glissando help" stderr.txt; then
    ok "20 glissando with no arguments: usage on stdout, how to get help on stderr, exit 2"
  else
    bad "20 glissando with no arguments: exit $rc, stdout $(wc -l <stdout.txt) lines, stderr $(wc -l <stderr.txt)"
  fi
  check "20 no temporaries left" no_tmp .
}

item_17() {
  # A long run with an output held while the voice is simulated: interrupt
  # it with SIGTERM and SIGINT; no temporary may stay, the older output must.
  for sig in TERM INT; do
    printf 'older\n' >o17.csv
    "$bin" simulate --duration 30 --fs 4000 -o o17.csv --wav o17.wav 2>/dev/null &
    pid=$!
    for _ in $(seq 1 600); do
      ls | grep -q 'o17.csv.tmp-' && break
      sleep 0.1
    done
    ls | grep -q 'o17.csv.tmp-' && ok "17 SIG$sig: temporary seen while running" \
      || bad "17 SIG$sig: no temporary seen"
    kill -s "$sig" "$pid"
    wait "$pid" 2>/dev/null
    sleep 0.2
    check "17 SIG$sig: no temporary left" no_tmp .
    check "17 SIG$sig: the older output intact" grep -qx older o17.csv
    check "17 SIG$sig: no voice written" test ! -e o17.wav
  done
  # render's own temporary (the video is encoded into it).
  "$bin" simulate --duration 2 --fs 4000 -o long.csv 2>/dev/null
  printf 'older\n' >r17.mkv
  "$bin" render long.csv -o r17.mkv >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do ls | grep -q 'r17.mkv.tmp-' && break; sleep 0.1; done
  ls | grep -q 'r17.mkv.tmp-' && ok "17 render: temporary seen while encoding" || bad "17 render: no temporary seen"
  kill -s TERM "$pid"; wait "$pid" 2>/dev/null; sleep 0.2
  check "17 render SIGTERM: no temporary left" no_tmp .
  check "17 render SIGTERM: the older video intact" grep -qx older r17.mkv
  # A PNG sequence is written into a temporary folder: interrupted, the
  # folder and its frames go, the older frames stay as they were.
  [ -e short.csv ] || "$bin" simulate --duration 0.01 --fs 4000 --q 1.5 --ps 10 -o short.csv 2>/dev/null
  for sig in TERM INT; do
    rm -rf seq; mkdir seq
    "$bin" render short.csv --codec png -o 'seq/f_%04d.png' >/dev/null 2>&1
    old=$(cat seq/f_*.png | md5sum); nold=$(ls seq | wc -l)
    if interrupt "$sig" './seq/.gls-tmp-*/f_*.png' -- "$bin" render long.csv --codec png -o 'seq/f_%04d.png'; then
      ok "17 render PNG SIG$sig: caught while frames were written ($(cat "$tmp/caught"))"
    else
      bad "17 render PNG SIG$sig: the run ended before a frame was written"
    fi
    check "17 render PNG SIG$sig: no temporary folder or frame left" no_tmp seq
    [ "$(ls seq | wc -l)" -eq "$nold" ] && [ "$(cat seq/f_*.png | md5sum)" = "$old" ] \
      && ok "17 render PNG SIG$sig: the older $nold frames intact" || bad "17 render PNG SIG$sig: the older frames changed: $(ls seq | wc -l) files"
  done
  # Every other writer: interrupted while its temporaries exist (a 0.5 s
  # clip of 128x128 frames, to keep the test short).
  "$bin" simulate --duration 0.5 --fs 4000 -o mid.csv 2>/dev/null
  "$bin" render mid.csv --size 128x128 --length 80 -o mid.mkv >/dev/null 2>&1
  interrupt_writer "render mp4" r17.mp4 './r17.mp4.tmp-*' "$bin" render mid.csv -o r17.mp4
  interrupt_writer "extract (PNG mask sequence)" x17.csv './.gls-tmp-*/x17m_*' \
    "$bin" extract mid.mkv --fps 4000 -o x17.csv --mask 'x17m_%04d.png'
  interrupt_writer "extract (kymogram and trajectory)" x17b.csv './x17b.*tmp-*' \
    "$bin" extract mid.mkv --fps 4000 -o x17b.csv --kymogram x17b.png
  interrupt_writer "invert (params, summary, figures)" i17.csv '*tmp-*' \
    "$bin" invert rec.csv -o i17.csv --summary i17.json --fit i17f.csv --plot i17fig
  interrupt_writer "analyze (frames, cycles, figures)" a17.csv '*tmp-*' \
    "$bin" analyze rec.csv -o a17.csv --cycles a17c.csv --plot a17fig
  interrupt_writer "simulate" s17.csv './s17.csv.tmp-*' "$bin" simulate --duration 10 -o s17.csv
}

items="${*:-1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20}"
for i in $items; do "item_$i"; done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
