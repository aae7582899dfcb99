#!/usr/bin/env bash
# Runs two glissando binaries on the same jobs and compares what they
# write, to show that a refactoring changed no output:
#   - the bundled example (examples/pitch_raise.csv): invert with --fit and
#     --summary, and analyze with --cycles;
#   - every verify case: the fast method (all cases) and the paper method
#     (fig3), each with --out (parameters, fit, summary, recording);
#   - simulate with a ramp (Q 1 -> 2, Ps 8 -> 15 cm H2O, camera noise);
#   - one extract clip: a synthetic clip made with 'glissando render' (each
#     binary renders its own; the videos are compared too) and extracted;
#     and, if the real data are beside the checkout, the first
#     ../shared/data/real/video/*.mp4 with --fps from its .meta file (or the
#     data README);
#   - report of a trajectory, a rendered video and rendered contours (each
#     with --dir, so that every file of the folder is compared), and run on
#     the README's batch (the video and the contours, --jobs 2), with the
#     inputs made by the old binary and dated alike (the PDFs' dates are the
#     inputs').
# Each job runs in the same folder for both binaries (so that paths written
# into the outputs agree); its exit status, stdout, stderr and every file it
# writes are compared, ignoring only timing fields: "elapsed_s" in JSON
# summaries, the "time ms" column of verify's table, the times of a run's
# run.log and of its closing line.
# Prints per output "same" or the first differing line; exits 1 if any
# output differs, 2 on bad usage.
# Usage: tools/compare_builds.sh OLD_GLISSANDO NEW_GLISSANDO
set -u
if [ "$#" -ne 2 ] || [ ! -x "$1" ] || [ ! -x "$2" ]; then
  echo "usage: $0 OLD_GLISSANDO NEW_GLISSANDO (two executables)" >&2
  exit 2
fi
old=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
new=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
root=$(cd "$(dirname "$0")/.." && pwd)
real="${GLS_SHARED_DATA:-$root/../shared/data/real}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
differ=0 compared=0

# Timing fields out; everything else as written.
normalise() { # FILE
  case "$1" in
    *.json) sed -E 's/("elapsed_s"[[:space:]]*:[[:space:]]*)[-+0-9.eE]+/\1T/' "$1" ;;
    */stdout)
      # verify's table: case, 4 errors, corr, 2 coverages, sims, time ms,
      # result.
      awk '$1 ~ /^(fig3|female|stationary|coarse)$/ && NF >= 11 { $10 = "T" } { print }' "$1" |
        sed -E 's/\([0-9.]+ s, --jobs/(T s, --jobs/' ;;
    */run.log) sed -E 's/^[0-9T:-]+Z //; s/[0-9.]+ s$/T s/; s/in [0-9.]+ s$/in T s/' "$1" ;;
    *) sed -E 's/\([0-9.]+ s, --jobs/(T s, --jobs/' "$1" ;;
  esac
}

# compare JOB: every output of JOB in $work/old/JOB and $work/new/JOB.
compare() {
  local job="$1" f a b line
  for f in $( (cd "$work/old/$job" && find . -type f; cd "$work/new/$job" && find . -type f) \
              | sed 's|^\./||' | sort -u); do
    compared=$((compared + 1))
    a="$work/old/$job/$f" b="$work/new/$job/$f"
    if [ ! -e "$a" ] || [ ! -e "$b" ]; then
      differ=$((differ + 1))
      echo "$job/$f: written by the $([ -e "$a" ] && echo old || echo new) binary only"
      continue
    fi
    case "$f" in
      *.png|*.wav|*.pdf)
        if cmp -s "$a" "$b"; then echo "$job/$f: same"
        else differ=$((differ + 1)); echo "$job/$f: differs ($(cmp "$a" "$b" 2>&1 | head -1))"; fi
        continue ;;
    esac
    if cmp -s <(normalise "$a") <(normalise "$b"); then
      echo "$job/$f: same"
    else
      differ=$((differ + 1))
      line=$(diff <(normalise "$a") <(normalise "$b") | head -1 | sed 's/[acd].*//; s/,.*//')
      echo "$job/$f: differs from line $line"
      echo "  old: $(normalise "$a" | sed -n "${line}p" | cut -c 1-200)"
      echo "  new: $(normalise "$b" | sed -n "${line}p" | cut -c 1-200)"
    fi
  done
}

# job NAME ARGS...: runs both binaries with ARGS in the folder $work/run
# (ARGS name their outputs relative to it), keeps what each wrote. With
# NAME's input files in $work/in/NAME, copied in first (and not compared).
# job NAME sh -c SCRIPT: SCRIPT runs with the binary as "$G".
job() {
  local name="$1" side bin
  shift
  for side in old new; do
    bin=$old
    [ "$side" = new ] && bin=$new
    rm -rf "$work/run"
    mkdir -p "$work/run"
    [ -d "$work/in/$name" ] && cp -rp "$work/in/$name/." "$work/run/"
    if [ "$1" = sh ]; then
      (cd "$work/run" && G="$bin" "$@" >"$work/run.stdout" 2>"$work/run.stderr"
       echo "$?" >"$work/run.exit")
    else
      (cd "$work/run" && "$bin" "$@" >"$work/run.stdout" 2>"$work/run.stderr"
       echo "$?" >"$work/run.exit")
    fi
    [ -d "$work/in/$name" ] && (cd "$work/in/$name" && find . -type f) | while read -r f; do
      rm -f "$work/run/$f"; done
    mkdir -p "$work/$side"
    mv "$work/run" "$work/$side/$name"
    mv "$work/run.stdout" "$work/$side/$name/stdout"
    mv "$work/run.stderr" "$work/$side/$name/stderr"
    mv "$work/run.exit" "$work/$side/$name/exit"
  done
  compare "$name"
}

example="$root/examples/pitch_raise.csv"
job invert_example invert "$example" -o params.csv --fit fit.csv --summary summary.json
job analyze_example analyze "$example" -o frames.csv --cycles cycles.csv
job verify_fast verify --out v
job verify_paper_fig3 verify --method paper --case fig3 --out v
job simulate_ramp simulate --duration 0.3 --fs 4000 --q 1:2 --ps 8:15 --ramp cosine \
  --noise 0.01 --quant 0.02 -o sim.csv

# A synthetic clip: one trajectory (made by the old binary, the same input
# for both), rendered by each as PNG frames (compared by their checksums)
# and as Matroska (whose bytes are not compared: the muxer writes a random
# segment UID and the date), each extracted.
mkdir -p "$work/in/render_extract"
"$old" simulate --duration 0.05 --fs 4000 --q 1.2 --ps 10 \
  -o "$work/in/render_extract/traj_in.csv" 2>/dev/null
job render_extract sh -c 'mkdir frames &&
  "$G" render traj_in.csv -o frames/f_%04d.png --codec png --noise 2 --seed 3 &&
  "$G" extract frames/f_%04d.png -o traj_png.csv --fps 4000 --mm-per-px 0.04 &&
  md5sum frames/* >frames.md5 && rm -r frames &&
  "$G" render traj_in.csv -o clip.mkv --noise 2 --seed 3 &&
  "$G" extract clip.mkv -o traj_mkv.csv --fps 4000 --mm-per-px 0.04 &&
  rm clip.mkv'

if [ -d "$real/video" ]; then
  clip=$(ls "$real/video"/*.mp4 2>/dev/null | head -1)
  if [ -n "$clip" ]; then
    base=$(basename "$clip" .mp4)
    fps=""
    [ -f "$real/video/$base.meta" ] && fps=$(sed -n 's/.*"Sampling rate (Hz)":[[:space:]]*\([0-9.]*\).*/\1/p' "$real/video/$base.meta")
    [ -z "$fps" ] && fps=$(grep -A3 "$base" "$real/README.md" | grep -o '[0-9]\+ fps' | tail -1 | cut -d' ' -f1)
    if [ -n "$fps" ]; then
      job extract_real extract "$clip" -o traj.csv --fps "$fps"
    else
      echo "extract_real: no frame rate for $base in its .meta or the README; skipped"
    fi
  fi
else
  echo "extract_real: $real/video not found; skipped"
fi

# report and run: one recording to a folder and a PDF, and a batch.
mkdir -p "$work/in/pipeline"
cp "$example" "$work/in/pipeline/pitch_raise.csv"
"$old" simulate --duration 0.3 --fs 3704 --q 1:2 --ps 8:15 --ramp cosine --noise 0.01 \
  --quant 0.02 -o "$work/in/pipeline/raise.csv" 2>/dev/null
"$old" render "$work/in/pipeline/raise.csv" -o "$work/in/pipeline/clip.mp4" >/dev/null 2>&1
"$old" render "$work/in/pipeline/raise.csv" -o "$work/in/pipeline/glide_segdata.txt" \
  >/dev/null 2>&1
touch -d 2026-01-01T00:00:00Z "$work/in/pipeline"/*
for j in report_trajectory report_video report_contours run_batch; do
  cp -rp "$work/in/pipeline" "$work/in/$j"
done
job report_trajectory report pitch_raise.csv -o r.pdf --dir d
job report_video report clip.mp4 --mm-per-px 0.04 -o r.pdf --dir d
job report_contours report glide_segdata.txt --fps 3704 --mm-per-px 0.04 -o r.pdf --dir d
job run_batch run clip.mp4 glide_segdata.txt --fps 3704 --mm-per-px 0.04 --out batch --jobs 2

echo "compare_builds: $compared outputs compared, $differ differ"
[ "$differ" -eq 0 ]
