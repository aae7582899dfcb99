#!/usr/bin/env bash
# Real recordings: the contour clips of ../shared/data/real/contours
# (segmented high-speed videos of sustained vowels, 0.1 mm per pixel
# assumed, frame rate from the naming convention), imported and inverted.
# Each must invert, and its fit must correlate with the recording at 0.75 or
# more (the seed reports 0.91 on its real subject; these clips hold only
# three to five cycles and a real waveform the model does not share).
bin="$1"
data="$2/contours"
. "$(dirname "$0")/lib.sh"
need_real "$data" "real-recording inversions" || finish
for f in "$data"/*_segdata.txt; do
  b=$(basename "$f" _segdata.txt)
  if ! "$bin" import-contours "$f" -o "$tmp/$b.csv" 2>/dev/null; then
    bad "import $b"; continue
  fi
  for side in left right; do
    if "$bin" invert "$tmp/$b.csv" --side "$side" -o "$tmp/p.csv" --summary "$tmp/s.json" 2>/dev/null; then
      r=$(sed -n 's/.*"correlation":[[:space:]]*\([-0-9.]*\).*/\1/p' "$tmp/s.json")
      if awk -v r="$r" 'BEGIN{exit !(r >= 0.75)}'; then
        ok "$b $side: correlation $r"
      else
        bad "$b $side: correlation $r < 0.75"
      fi
    else
      bad "$b $side: invert failed"
    fi
  done
done
finish
