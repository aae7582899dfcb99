#!/usr/bin/env bash
# Every real high-speed clip beside the checkout (../shared/data/real:
# video-ref/ and video/, not the mask video openhsv_segmentation_mask.mp4),
# extracted and inverted. These clips are 30 frames (47 for openhsv): some
# hold a whole glottal cycle, some do not, and invert must tell them apart:
#   - a clip with at least one whole opening-to-opening cycle inverts
#     (exit 0) and its summary says how (fit_kind stationary or
#     time_dependent);
#   - a clip with less than one whole cycle is refused (exit 1) with "holds
#     0 whole cycles in 7.5 ms: at least one is needed", and leaves no
#     parameter file;
#   - a clip whose count depends on how an opening is defined may do either,
#     but nothing else (no exit 2, no crash, no exit 0 without fit_kind).
# Frame rates from each clip's .meta ("Sampling rate (Hz)"); the containers
# say 10 or 30 fps, which is wrong. openhsv has no .meta: 4000 fps, its
# recording system's rate (the data's README). The calibration is unknown:
# 0.1 mm per pixel assumed (the data's README), as invert needs mm.
# Usage: test_cli_real_clips.sh GLISSANDO SHARED_DATA_DIR [PYTHON [INVERT_ARGS...]]
#   PYTHON reads the JSON (default python3); INVERT_ARGS are passed to
#   every invert (e.g. --observable gap).
set -euo pipefail
bin="$1"
data="$2"
python="${3:-python3}"
shift $(($# < 3 ? $# : 3))
invert_args=("$@")
. "$(dirname "$0")/lib.sh"

# Whole opening-to-opening cycles per clip, counted independently of the
# code under test, on extract's glottal area (upward crossings of levels
# 20-80 % between the clip's minimum and maximum, with hysteresis), by
# `glissando analyze --cycles` on the edges, and, for video-ref, on the
# reference masks' width (NAME.gt.csv):
#   openhsv_oscillating_vocal_folds 6 (about 590 Hz, 6.8 frames a cycle),
#   bagls557 2, bagls390 1-2 (never closes), bagls134 1, bagls221 1,
#   bagls266 1, bagls_0 1.
whole="video/openhsv_oscillating_vocal_folds video-ref/bagls557 video-ref/bagls390
       video-ref/bagls134 video-ref/bagls221 video-ref/bagls266 video/bagls_0"
# Under one cycle by every count: a single opening or none (bagls95 half a
# cycle, bagls143 3 ms, bagls522 a rise and a fall, bagls125 a long closed
# phase, bagls132 one slow opening).
short="video-ref/bagls95 video-ref/bagls143 video-ref/bagls522 video-ref/bagls125
       video-ref/bagls132"
# Either, depending on what an opening is:
#   bagls3: the area (a posterior chink stays open) has troughs at frames
#     11 and 28, one cycle apart, but the medial third is closed in frames
#     10-14 and 26-29: it opens at 15 and not again within the clip (0 by
#     opening instants, 1 by crossings at or above the mid-level; analyze
#     finds none);
#   bagls_42: closed 0-2 and 22-25, opening at 3 and 26 (1 by departures
#     from closure, 0 by mid-level crossings; analyze: one right-side cycle);
#   bagls5: a slit of 1.4-4.2 px whose width swings every 6 frames (667 Hz)
#     in extract and in the reference alike, 4 cycles by troughs, but a
#     swing of 1-3 px within the blur (analyze finds none).
either="video-ref/bagls3 video/bagls_42 video-ref/bagls5"

need_real "$data/video-ref" "real clip inversions" || finish
need_real "$data/video" "real clip inversions" || finish

# Every clip must be in one list: a new one is to be counted, not skipped.
for v in "$data"/video-ref/*.mp4 "$data"/video/*.mp4; do
  c="$(basename "$(dirname "$v")")/$(basename "$v" .mp4)"
  [ "$c" = video/openhsv_segmentation_mask ] && continue
  case " $(echo $whole $short $either) " in
    *" $c "*) ;;
    *) bad "$c: a clip this test does not know; count its cycles and list it" ;;
  esac
done

# fps CLIP: the frame rate from the clip's .meta, or openhsv's 4000.
fps() {
  if [ -f "$data/$1.meta" ]; then
    "$python" -c 'import json, sys; print(json.load(open(sys.argv[1]))["Sampling rate (Hz)"])' \
      "$data/$1.meta"
  else
    echo 4000
  fi
}

# fit_kind S.json: the summary's fit_kind ('-' if absent), then its
# per-side correlations (information only).
fit_kind() {
  "$python" - "$1" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
r = [j.get(k) for k in ("correlation_left", "correlation_right")]
r = "/".join(f"{v:.3f}" if isinstance(v, (int, float)) else "-" for v in r)
print(j.get("fit_kind", "-"), f"r L/R {r}, observable {j.get('observable', '-')}")
PY
}

# cycles T.csv: analyze's whole cycles per side (information only).
cycles() {
  "$bin" analyze "$1" -o "$tmp/a.csv" --cycles "$tmp/c.csv" >/dev/null 2>&1 || { echo "analyze failed"; return; }
  awk -F, '!/^#/ && $3 != "side" { n[$3]++ }
           END { printf "analyze: %d left, %d right cycles", n["left"], n["right"] }' "$tmp/c.csv"
}

SECONDS=0
for group in whole short either; do
  for c in ${!group}; do
    name=$(basename "$c")
    f=$(fps "$c")
    rc=0
    "$bin" extract "$data/$c.mp4" -o "$tmp/$name.csv" --fps "$f" --mm-per-px 0.1 \
      >/dev/null 2>"$tmp/err" || rc=$?
    if [ "$rc" -ne 0 ]; then
      bad "$c ($f fps): extract exit $rc: $(tail -n 1 "$tmp/err")"
      continue
    fi
    info="$f fps, $(cycles "$tmp/$name.csv")"
    rm -f "$tmp/p.csv" "$tmp/s.json"
    rc=0
    "$bin" invert "$tmp/$name.csv" -o "$tmp/p.csv" --summary "$tmp/s.json" \
      "${invert_args[@]+"${invert_args[@]}"}" >/dev/null 2>"$tmp/err" || rc=$?
    msg=$(grep -v -m 1 '^glissando: \(note\|warning\):' "$tmp/err" || true)
    msg=${msg//"$tmp/"/}
    kind=- more=
    if [ "$rc" -eq 0 ]; then
      read -r kind more < <(fit_kind "$tmp/s.json" 2>/dev/null || echo unreadable)
    fi
    said="invert exit $rc, fit_kind $kind${more:+, $more}${msg:+; $msg}"
    case "$group:$rc:$kind" in
      whole:0:stationary | whole:0:time_dependent | either:0:stationary | either:0:time_dependent)
        ok "$c ($info): $said" ;;
      short:1:* | either:1:*)
        if [ -e "$tmp/p.csv" ]; then
          bad "$c ($info): $said, but left $tmp/p.csv"
        elif ! echo "$msg" | grep -Eq 'holds 0 whole cycles in [0-9.]+ ms: at least one is needed'; then
          bad "$c ($info): $said (want the count of whole cycles and the length in ms)"
        else
          ok "$c ($info): $said"
        fi ;;
      whole:*) bad "$c ($info): $said (want exit 0 and fit_kind stationary or time_dependent: a whole cycle)" ;;
      short:*) bad "$c ($info): $said (want exit 1: under one cycle)" ;;
      *) bad "$c ($info): $said (want exit 0 with fit_kind, or exit 1)" ;;
    esac
  done
done
echo "${SECONDS} s for the clips"
finish
