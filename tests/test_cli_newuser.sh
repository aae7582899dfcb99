#!/usr/bin/env bash
# What a new user meets: inputs that are not what they seem, the Python
# package's and the library's safeguards, the README's tour, and what a
# reliability attack found (exit codes, temporaries, determinism). Each
# item_NAME checks one behaviour against what a careful user expects.
# Usage: test_cli_newuser.sh GLISSANDO SOURCE_DIR [PYTHON] [ITEM...]
#   (items: names below; default all)
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$(cd "$2" && pwd)"
py="${3:-python3}"
# A sanitizer build's library needs the sanitizer's runtime loaded first,
# which an uninstrumented python or a plain cc program cannot do (CTest
# sets GLS_SANITIZED there; the plain build of the same CI run runs them).
sanitized="${GLS_SANITIZED:-0}"
shift $(( $# < 3 ? $# : 3 ))
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
# rc_is WANT NAME CMD...: runs CMD (stdout to $tmp/out, stderr to
# $tmp/err), wants exit WANT.
rc_is() {
  local want="$1" name="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then ok "$name: exit $rc: $(head -n 1 "$tmp/err" | head -c 200)"
  else bad "$name: exit $rc (want $want): $(head -n 2 "$tmp/err" | head -c 300)"; fi
}
# err_has NAME PATTERN: the last command's stderr is one line matching
# PATTERN (grep -E).
err_has() {
  if [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -Eq -- "$2" "$tmp/err"; then ok "$1"
  else bad "$1: stderr: $(head -c 400 "$tmp/err")"; fi
}
cd "$tmp" || exit 1
"$bin" simulate --duration 0.1 --fs 4000 --q 1:1.3 --ps 8:9 -o rec.csv 2>/dev/null

# A misspelt column is an error naming the name meant; other columns are
# still ignored.
item_columns() {
  sed 's/^time_s,left_mm,right_mm/time_s,lfet_mm,right_mm/' rec.csv >typo.csv
  rc_is 1 "invert, header lfet_mm" "$bin" invert typo.csv -o p.csv
  err_has "invert names the column and the name meant" "typo.csv:[0-9]+:2: unknown column 'lfet_mm' \(did you mean left_mm\?\)"
  [ ! -e p.csv ] && ok "invert wrote nothing" || bad "invert wrote p.csv"
  rc_is 1 "measure, header lfet_mm" "$bin" measure typo.csv -o m.csv
  err_has "measure names the column" "did you mean left_mm\?"
  rc_is 1 "analyze, header lfet_mm" "$bin" analyze typo.csv -o f.csv
  sed 's/^time_s,left_mm,right_mm/Time_s,left_mm,right_mm/' rec.csv >case.csv
  rc_is 1 "analyze, header Time_s" "$bin" analyze case.csv -o f.csv
  err_has "another case is a slip too" "did you mean time_s\?"
  sed 's/^time_s,left_mm,right_mm/time_s,left_mm,right_mm,frame_no/; /^[0-9]/s/$/,1/' rec.csv >extra.csv
  rc_is 0 "a column of the user's own is still ignored" "$bin" analyze extra.csv -o f.csv
  "$bin" invert rec.csv -o params.csv 2>/dev/null
  sed 's/^time_s,f0_exp_hz,/time_s,f0_exp_Hz,/' params.csv >ptypo.csv
  rc_is 1 "plot --params, header f0_exp_Hz" "$bin" plot --params ptypo.csv --out pf
  err_has "plot names the column" "did you mean f0_exp_hz\?"
}

# scripts/test.sh ends with each skipped test's reason (CTest itself says
# "Skipped" alone): a small CTest project with two skipping tests.
item_skips() {
  mkdir -p ct && cat >ct/CTestTestfile.cmake <<'CT'
add_test(real_egg "bash" "-c" "echo 'ok   one'; echo 'skip real EGG: /x not found'; exit 77")
add_test(fine "bash" "-c" "echo fine")
add_test(no_numpy "bash" "-c" "echo first; echo 'python3 lacks numpy'; exit 77")
set_tests_properties(real_egg no_numpy PROPERTIES SKIP_RETURN_CODE 77)
CT
  local run
  run=$(grep -o 'ctest --[^"]*' "$src/scripts/test.sh" | head -n 1 | sed 's/ -j$//')
  (cd ct && eval "$run" >/dev/null 2>&1)
  local shown
  shown=$(cd ct && bash "$src/scripts/skipped.sh" skipped.xml 2>&1)
  if grep -q "real_egg: skip real EGG: /x not found" <<<"$shown" &&
     grep -q "no_numpy: python3 lacks numpy" <<<"$shown" && ! grep -q fine <<<"$shown"; then
    ok "each skipped test with its reason: $(tr '\n' ' ' <<<"$shown")"
  else bad "skipped tests' reasons: [$shown] (ctest line: $run)"; fi
  grep -q 'scripts/skipped.sh build/skipped.xml' "$src/scripts/test.sh" &&
    ok "test.sh prints them after CTest" || bad "test.sh does not print the reasons"
}

# An option's value out of range is usage (exit 2); no command at all says
# on stderr how to get help; a failing extract prints one line, not a rate
# warning before its error.
item_exits() {
  rc_is 2 "no command" "$bin"
  err_has "no command: how to get help, on stderr" "^glissando: .*glissando help"
  rc_is 2 "invert --fmin 1e-300" "$bin" invert rec.csv -o p.csv --fmin 1e-300
  err_has "invert --fmin 1e-300: one line" "fmin 1e-300 Hz"
  rc_is 2 "analyze --fmin 0.001" "$bin" analyze rec.csv -o f.csv --fmin 0.001
  # An AVI whose header states a rate of 0 (FFmpeg then assumes 25 fps),
  # of frames where no glottis can be found.
  "$bin" render rec.csv -o r64.avi --size 64x64 --length 40 >/dev/null 2>&1
  "$py" - <<'PY'
import struct
b = bytearray(open("r64.avi", "rb").read())
struct.pack_into("<I", b, b.find(b"avih") + 8, 0)
j = b.find(b"strh")
struct.pack_into("<II", b, j + 28, 0, 0)
open("r0.avi", "wb").write(b)
PY
  rc_is 1 "extract of a 0 fps AVI without a glottis" "$bin" extract r0.avi -o e0.csv
  err_has "one error line" "no glottis found"
}

# The same input and options give the same bytes: render's containers
# (no random segment UID, no date of writing) and the figures' PDFs (no
# creation date, or SOURCE_DATE_EPOCH's).
item_same() {
  local f i ext
  for i in 1 2; do
    for ext in mkv mp4 avi; do
      "$bin" render rec.csv -o "same$i.$ext" --size 128x128 --length 80 >/dev/null 2>&1
    done
    rm -rf "fig$i"
    "$bin" invert rec.csv -o "p$i.csv" --plot "fig$i" >/dev/null 2>&1
    sleep 1
  done
  for ext in mkv mp4 avi; do
    cmp -s "same1.$ext" "same2.$ext" && ok "render .$ext twice: the same bytes" ||
      bad "render .$ext twice: the files differ"
  done
  local differ=""
  for f in fig1/*; do cmp -s "$f" "fig2/${f#fig1/}" || differ="$differ ${f#fig1/}"; done
  [ -z "$differ" ] && ls fig1/*.pdf >/dev/null 2>&1 && ok "invert --plot twice: the same figures" ||
    bad "invert --plot twice: differ:$differ"
  rc_is 0 "the bit-exact Matroska still reads back" "$bin" extract same1.mkv --fps 4000 -o same.csv
  rm -rf figd
  SOURCE_DATE_EPOCH=1700000000 "$bin" invert rec.csv -o pd.csv --plot figd >/dev/null 2>&1
  grep -aq "CreationDate (D\{0,1\}:\{0,1\}20231114" figd/*.pdf && ok "SOURCE_DATE_EPOCH dates the figures" ||
    bad "SOURCE_DATE_EPOCH does not date the figures"
}

# SIGKILL (no handler sees it) leaves a temporary; the next glissando
# that writes in that folder removes it, and never a running one's.
# wait_for GLOB: up to 60 s for a file matching GLOB in the folder.
wait_for() {
  local _
  for _ in $(seq 1 600); do compgen -G "$1" >/dev/null && return 0; sleep 0.1; done
  return 1
}
item_killed() {
  mkdir -p k && cd k || return
  "$bin" simulate --duration 300 -o s.csv 2>/dev/null &
  local pid=$!
  wait_for 's.csv.tmp-*' && kill -KILL "$pid"
  wait "$pid" 2>/dev/null
  compgen -G 's.csv.tmp-*' >/dev/null && ok "simulate killed: its temporary is there" ||
    bad "simulate killed: no temporary seen"
  # The temporary of a process that is still running (a sleep stands for
  # a long write, named as the library names its temporaries,
  # NAME.tmp-PID-XXXXXX): the next write must leave it.
  sleep 600 &
  local running=$!
  : >"long.mkv.tmp-$running-AbC123"
  "$bin" render ../rec.csv -o r.mkv --size 128x128 --length 80 >/dev/null 2>&1 &
  local rpid=$!
  wait_for 'r.mkv.tmp-*' && kill -KILL "$rpid"
  wait "$rpid" 2>/dev/null
  "$bin" simulate --duration 0.05 -o next.csv 2>/dev/null
  compgen -G 's.csv.tmp-*' >/dev/null && bad "the next write left simulate's temporary" ||
    ok "the next write removed the killed simulate's temporary"
  compgen -G 'r.mkv.tmp-*' >/dev/null && bad "the next write left render's temporary" ||
    ok "the next write removed the killed render's temporary"
  compgen -G 'long.mkv.tmp-*' >/dev/null && ok "a running process's temporary stays" ||
    bad "a running process's temporary was removed"
  kill -TERM "$running"
  wait "$running" 2>/dev/null
  rm -f "long.mkv.tmp-$running-AbC123"
  [ -z "$(ls -A | grep 'tmp-')" ] && ok "nothing left" || bad "left: $(ls -A | tr '\n' ' ')"
  cd ..
}

# The Python package says what the program says: a container's rate too
# slow for high-speed video as a glissando.Warning, a pixel trajectory's
# fix in its own words (mm_per_px), invert's warnings; a python3 without
# NumPy gets one line.
item_python() {
  if [ "$sanitized" = 1 ]; then ok "(python skipped: a sanitizer build's library)"; return; fi
  local pp
  pp="$(dirname "$bin")/python"
  if ! "$py" -c "import numpy" 2>/dev/null; then
    ok "(skipped: $py lacks NumPy)"
    return
  fi
  "$bin" render rec.csv -o r600.avi --size 128x128 --length 80 >/dev/null 2>&1
  "$bin" extract r600.avi -o px.csv >/dev/null 2>&1
  PYTHONPATH="$pp" "$py" - "$src/examples/pitch_raise.csv" >"$tmp/py.out" 2>&1 <<'PY'
import sys, warnings
import glissando
def warned(call):
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        out = call()
    return out, [str(x.message) for x in w if issubclass(x.category, glissando.Warning)], w
r, said, w = warned(lambda: glissando.extract("r600.avi"))
print("extract-10fps", any("states 600 fps, too slow" in m and "fps=HZ" in m for m in said))
print("warning-at-caller", bool(w) and w[0].filename == "<stdin>")
for x in (r, "px.csv"):
    try:
        glissando.invert(x)
        print("pixels", False)
    except glissando.Error as e:
        print("pixels", "mm_per_px=X" in str(e) and "--" not in str(e))
_, said, w = warned(lambda: glissando.invert(sys.argv[1], fit_kind="stationary"))
print("invert-warns", any("beyond the model's reach: the model's steady cycle misses" in m
                          for m in said))
print("invert-warning-at-caller", bool(w) and all(x.filename == "<stdin>" for x in w))
PY
  local what
  for what in extract-10fps warning-at-caller pixels invert-warns invert-warning-at-caller; do
    if grep -q "^$what " "$tmp/py.out" && ! grep -q "^$what False" "$tmp/py.out"; then ok "python: $what"
    else bad "python: $what: $(tr '\n' ' ' <"$tmp/py.out" | head -c 600)"; fi
  done
  "$bin" invert "$src/examples/pitch_raise.csv" -o cli.csv --fit-kind stationary 2>cli.err >/dev/null
  grep -q "warning: .*beyond the model's reach: the model's steady cycle misses" cli.err &&
    ok "the program warns the same" ||
    bad "the program does not warn: $(cat cli.err)"
  # A python3 whose NumPy is missing (a numpy that cannot be imported).
  mkdir -p nonumpy/numpy && echo 'raise ImportError("No module named numpy")' >nonumpy/numpy/__init__.py
  PYTHONPATH="$tmp/nonumpy:$pp" "$py" -c "import glissando" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "^glissando: .*needs NumPy.*python3-numpy" "$tmp/err"; then
    ok "without NumPy: one line, exit 1: $(cat "$tmp/err")"
  else bad "without NumPy: exit $rc: $(head -c 300 "$tmp/err")"; fi
}

# index.html at 1280 px shows the column of why a recording failed, and a
# failed row links to its log and kymogram.
item_index() {
  local long="inputs_of_the_voice_lab_high_speed_recordings_december/session_one"
  mkdir -p "$long"
  "$bin" simulate --duration 0.006 --fs 4000 --warmup 0.1 -o short.csv 2>/dev/null
  "$bin" render short.csv -o "$long/a_clip_with_less_than_one_whole_cycle.mp4" \
    --size 160x160 --length 100 >/dev/null 2>&1
  "$bin" render rec.csv -o "$long/openhsv_oscillating_vocal_folds_clip.mp4" \
    --size 160x160 --length 100 --noise 1 >/dev/null 2>&1
  cp rec.csv "$long/a_simulated_glide_with_a_long_name.csv"
  "$bin" run "$long" --out idx --mm-per-px 0.04 --jobs 2 >/dev/null 2>&1
  local f="idx/index.html" name="a_clip_with_less_than_one_whole_cycle"
  grep -q "<a href=\"$name/log.txt\">$name</a>" "$f" && ok "a failed row's name links to its log" ||
    bad "a failed row's name links to nothing: $(grep -o "<tr class=\"failed\">.\{0,200\}" "$f")"
  grep -q "<a href=\"$name/kymogram.png\">kymogram</a>" "$f" && [ -f "idx/$name/kymogram.png" ] &&
    ok "a failed row links to its kymogram" || bad "a failed row does not link to its kymogram"
  local browser="" b
  for b in chromium chromium-browser google-chrome; do
    command -v "$b" >/dev/null && { browser="$b"; break; }
  done
  if [ -z "$browser" ]; then ok "(the 1280 px check skipped: no chromium)"; return; fi
  # The page as a browser lays it out at 1280 px: the right edge of each
  # failed row's last cell, written into the page by a script.
  sed 's|</body>|<script>var w = document.documentElement.clientWidth, out = [];\
for (const r of document.querySelectorAll("tr.failed")) { const c = r.cells[r.cells.length - 1].getBoundingClientRect(); out.push(Math.round(c.left) + ":" + Math.round(c.right) + "/" + w); }\
document.body.insertAdjacentHTML("beforeend", "<pre id=edges>EDGES " + out.join(" ") + "</pre>");</script></body>|' "$f" >idx/probe.html
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --no-first-run --hide-scrollbars \
    --user-data-dir="$tmp/profile" --window-size=1280,900 --dump-dom "file://$tmp/idx/probe.html" \
    2>/dev/null | grep -o 'EDGES[^<]*' >edges.txt
  if grep -q 'EDGES [0-9]' edges.txt && awk '/^EDGES [0-9]/ { for (i = 2; i <= NF; i++) { split($i, a, "[:/]"); if (a[2] > a[3] || a[1] > a[3] - 100) bad = 1 } } END { exit bad }' edges.txt; then
    ok "at 1280 px the reason column is in view: $(grep 'EDGES [0-9]' edges.txt)"
  else
    bad "at 1280 px the reason column is out of view (left:right/width): $(cat edges.txt)"
  fi
}

# run DIR takes the files it recognises (videos, trajectory tables by
# their header, contour files by their rows), never its own outputs, and
# refuses an --out holding files it did not write unless --force.
item_run() {
  mkdir -p rin
  cp rec.csv rin/t01.csv
  printf 'frame,x_px,y_px\n1,2,3\n2,3,4\n' >rin/gt.csv
  printf 'These clips are from the lab.\n' >rin/README.txt
  "$bin" run rin --out rout --mm-per-px 0.04 >run.out 2>run.err
  grep -q "^run: 1 input: 1 ok, 0 failed" run.out && ok "run DIR: only the trajectory: $(cat run.out)" ||
    bad "run DIR took more than the trajectory: $(cat run.out) $(head -c 300 run.err)"
  "$bin" run rin --out rin --mm-per-px 0.04 --force >/dev/null 2>&1
  "$bin" run rin --out rin --mm-per-px 0.04 --force >run.out 2>run.err
  grep -q "^run: 1 input:" run.out && ok "run DIR --out DIR does not take its own summary.csv" ||
    bad "run DIR --out DIR: $(cat run.out) $(head -c 300 run.err)"
  mkdir -p foreign && echo '<html>the lab notebook</html>' >foreign/index.html
  rc_is 2 "an --out with a foreign index.html is refused" "$bin" run rin/t01.csv --out foreign --mm-per-px 0.04
  err_has "... saying which file" "foreign/index.html is not glissando's.*--force"
  grep -q "lab notebook" foreign/index.html && ok "... and it is kept" || bad "the foreign index.html was replaced"
  rc_is 0 "with --force it is written" "$bin" run rin/t01.csv --out foreign --mm-per-px 0.04 --force
  rc_is 0 "a run's own --out is taken again" "$bin" run rin/t01.csv --out rout --mm-per-px 0.04
}

# Ctrl-C says what was left as it was (run: that it resumes); a failed or
# interrupted run leaves no empty per-recording or figure folder.
item_interrupt() {
  mkdir -p ci && cd ci || return
  printf 'older\n' >s.csv
  "$bin" simulate --duration 30 -o s.csv 2>sim.err &
  local pid=$!
  wait_for 's.csv.tmp-*' && kill -INT "$pid"
  wait "$pid"
  local rc=$?
  if [ "$rc" -eq 130 ] && [ "$(wc -l <sim.err)" -eq 1 ] && grep -q "^glissando: simulate: interrupted; .*as they were" sim.err &&
     grep -qx older s.csv; then ok "simulate, Ctrl-C: $(cat sim.err)"
  else bad "simulate, Ctrl-C: exit $rc: [$(cat sim.err)]"; fi
  mkdir -p batch
  local i
  for i in 1 2 3 4; do cp ../rec.csv "batch/t$i.csv"; done
  # Ctrl-C signals the whole process group: run and its workers.
  setsid "$bin" run batch --out out --jobs 1 2>run.err >/dev/null &
  pid=$!
  wait_for 'out/t1/status.txt' && kill -INT -- "-$pid"
  wait "$pid"
  rc=$?
  if [ "$rc" -eq 130 ] && grep -q "^glissando: run: interrupted; .*again resumes" run.err &&
     [ "$(grep -c . run.err)" -eq 1 ]; then ok "run, Ctrl-C: $(cat run.err)"
  else bad "run, Ctrl-C: exit $rc: [$(cat run.err)]"; fi
  local empty
  empty=$(find out -mindepth 1 -type d -empty)
  [ -z "$empty" ] && ok "the interrupted run left no empty folder" || bad "empty folders left: $empty"
  "$bin" simulate --duration 0.1 --q 1 --ps 0.1 -o still.csv 2>/dev/null
  "$bin" invert still.csv -o p.csv --plot newfigs >/dev/null 2>&1
  [ ! -e newfigs ] && ok "a failed invert leaves no figure folder" || bad "a failed invert left newfigs/"
  mkdir -p fb && cp still.csv fb/still.csv
  "$bin" run fb --out fbo >/dev/null 2>&1
  empty=$(find fbo -mindepth 1 -type d -empty)
  [ -z "$empty" ] && [ -f fbo/still/status.txt ] && ok "a failed recording leaves no empty figure folder" ||
    bad "a failed recording left: $empty"
  cd ..
}

# A video of something else has no glottis: sensor noise, and a test
# pattern (FFmpeg's testsrc: coloured squares, a scrolling gradient, a
# counter's seven-segment digits) fail with "no glottis found", exit 1.
item_noglottis() {
  if ! "$py" -c "import numpy" 2>/dev/null; then ok "(skipped: $py lacks NumPy)"; return; fi
  mkdir -p noise pattern
  "$py" - <<'PY'
import numpy as np
rng = np.random.default_rng(1)
for k in range(60):
    f = rng.integers(0, 256, (120, 160), dtype=np.uint8)
    open("noise/f_%04d.pgm" % k, "wb").write(b"P5 160 120 255\n" + f.tobytes())
W, H = 320, 240
pal = np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 0],
                [0, 255, 255], [255, 0, 255], [255, 255, 255], [128, 128, 128]], np.uint8)
base = np.zeros((H, W, 3), np.uint8)
for y in range(0, H, 16):
    for x in range(0, W, 16):
        base[y:y + 16, x:x + 16] = pal[(x // 16 + 3 * (y // 16)) % 8]
SEG = {0: "abcdef", 1: "bc", 2: "abged"}
def digit(f, x0, y0, d, s=24, t=5):
    box = {"a": (0, t, 0, s), "g": (s, s + t, 0, s), "d": (2 * s, 2 * s + t, 0, s),
           "f": (0, s, 0, t), "b": (0, s, s - t, s), "e": (s, 2 * s + t, 0, t),
           "c": (s, 2 * s + t, s - t, s)}
    for c in SEG[d]:
        y1, y2, x1, x2 = box[c]
        f[y0 + y1:y0 + y2, x0 + x1:x0 + x2] = 0
for k in range(60):
    f = base.copy()
    f[200:216, :] = ((np.arange(W) + 8 * k) % W * 255 // W).astype(np.uint8)[None, :, None]
    digit(f, 130, 80, 0)
    digit(f, 165, 80, k // 25)
    open("pattern/f_%04d.ppm" % k, "wb").write(b"P6 320 240 255\n" + f.tobytes())
PY
  rc_is 1 "extract of a noise clip" "$bin" extract 'noise/f_%04d.pgm' --fps 4000 -o noise.csv
  err_has "... no glottis found" "no glottis found"
  rc_is 1 "extract of a test pattern" "$bin" extract 'pattern/f_%04d.ppm' --fps 25 -o pattern.csv
  err_has "... no glottis found" "no glottis found"
  [ ! -e noise.csv ] && [ ! -e pattern.csv ] && ok "... and no trajectory written" || bad "a trajectory was written"
  "$bin" render rec.csv -o folds.mp4 --size 160x160 --length 100 --noise 2 >/dev/null 2>&1
  rc_is 0 "a rendered glottis with sensor noise is still found" "$bin" extract folds.mp4 -o folds.csv --mm-per-px 0.04
}

# The README's tour, command by command as written, in a fresh clone of
# the repository with nothing beside it (no ../shared): the build is this
# one (a link named build), the README and examples/ those of the source
# tree (so that uncommitted edits are tried too). Not run: the first two
# lines (scripts/demo.sh and scripts/test.sh install and build: what
# CTest runs from), synopses with [options], and what needs the real
# recordings (../shared), which say so.
item_tour() {
  local clone="$tmp/fresh/glissando"
  mkdir -p "$tmp/fresh"
  if ! git clone -q "$src" "$clone" 2>"$tmp/err"; then
    rm -rf "$clone"; mkdir -p "$clone"
    cp -r "$src/scripts" "$src/docs" "$clone/" 2>/dev/null
  fi
  rm -rf "$clone/examples"
  cp -r "$src/README.md" "$src/examples" "$clone/"
  ln -sfn "$(dirname "$bin")" "$clone/build"
  [ ! -e "$tmp/fresh/shared" ] && ok "tour: a clone with no ../shared beside it"
  # The commands: the README's indented blocks, continuation lines joined,
  # a here-document kept with its command, sample output left out.
  "$py" - "$clone/README.md" >"$tmp/tour.txt" <<'PY'
import sys
lines = open(sys.argv[1], encoding="utf-8").read().split("\n")
cmds, cur, here = [], "", None
for raw in lines:
    if here is not None:
        cur += "\n" + raw.strip()
        if raw.strip() == here:
            cmds.append(cur); cur, here = "", None
        continue
    if not raw.startswith("    ") or raw.startswith("     |"):
        continue
    line = raw[4:]
    if not cur and (line.startswith("glissando:") or line.startswith("run:")):
        continue
    cur += (" " if cur else "") + line.rstrip("\\").strip()
    if "<<'" in line:
        here = line.split("<<'")[1].split("'")[0]
        continue
    if line.endswith("\\"):
        continue
    cmds.append(cur); cur = ""
# And the program's commands in the prose (`build/glissando ...`).
import re
prose = " ".join(l.strip() for l in lines if not l.startswith("    "))
cmds += re.findall(r"`(build/glissando [^`]+)`", prose)
for c in cmds:
    print(c.replace("\n", "\x1f"))
PY
  local ran=0 cmd why
  export PATH="$(dirname "$(command -v "$py")"):$PATH"
  while IFS= read -r cmd; do
    cmd=${cmd//$'\x1f'/$'\n'}
    why=""
    case "$cmd" in
      "bash scripts/"*) why="installs and builds (what CTest runs from)" ;;
      *"[-"*"]"*) why="a synopsis" ;;
      *"../shared"*) why="needs the real recordings, ../shared beside the checkout (the README says so)" ;;
    esac
    if [ -z "$why" ] && [ "$sanitized" = 1 ]; then
      case "$cmd" in
        *python3*|*"cc "*) why="a sanitizer build's library needs its runtime (the plain build runs it)" ;;
      esac
    fi
    if [ -n "$why" ]; then echo "     tour: not run: ${cmd%%$'\n'*}: $why"; continue; fi
    ran=$((ran + 1))
    if (cd "$clone" && DESTDIR="$tmp/root" PKG_CONFIG_PATH="$tmp/root/usr/local/lib/pkgconfig" \
          LD_LIBRARY_PATH="$tmp/root/usr/local/lib" timeout 600 bash -e -c "$cmd") >"$tmp/out" 2>"$tmp/err"; then
      ok "tour: $cmd"
    else
      bad "tour: $cmd: $(tail -n 3 "$tmp/err" | head -c 400)"
    fi
  done <"$tmp/tour.txt"
  [ "$ran" -ge 10 ] && ok "tour: $ran commands run" || bad "tour: only $ran commands found"
}

items="${*:-columns skips exits same killed python index run interrupt noglottis tour}"
for i in $items; do "item_$i"; done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
