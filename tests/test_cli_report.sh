#!/usr/bin/env bash
# glissando report: a video's and a trajectory's report open (pdftoppm
# renders every page), have the pages their contents need (the facts and
# measures on page 1, then two figures a page: 9 figures for a video, 7
# for a trajectory), no page is blank, every figure of the folder is drawn
# into it as vectors (its title in the page text, no image of it), and
# every image in the PDF (the kymogram and the phonovibrogram, raster by
# nature) is, pixel for pixel, a PNG written beside it; a bad input
# gives exit 1, one error line and no PDF; two reports of the same input
# are the same bytes.
bin="$1" pngtool="$2"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"

make_batch "$tmp/in" 1 1 1 || finish
if "$bin" report "$tmp/in/v1.mp4" -o "$tmp/v.pdf" --dir "$tmp/V" --mm-per-px 0.04 >"$tmp/out" 2>"$tmp/err"; then
  ok "report of a video: $(tail -1 "$tmp/out")"
else
  bad "report of a video: $(cat "$tmp/err")"
fi
if "$bin" report "$tmp/in/t01.csv" -o "$tmp/t.pdf" --dir "$tmp/T" >"$tmp/out" 2>"$tmp/err"; then
  ok "report of a trajectory: $(tail -1 "$tmp/out")"
else
  bad "report of a trajectory: $(cat "$tmp/err")"
fi
check "the report is the folder's report.pdf" cmp -s "$tmp/v.pdf" "$tmp/V/report.pdf"
"$bin" report "$tmp/in/v1.mp4" -o "$tmp/v2.pdf" --mm-per-px 0.04 >/dev/null 2>&1
check "two reports of the same video are the same bytes" cmp -s "$tmp/v.pdf" "$tmp/v2.pdf"
expect_fail 1 'not a video FFmpeg can read' "$tmp/c.pdf" -- "$bin" report "$tmp/in/corrupt.mp4" -o "$tmp/c.pdf" --mm-per-px 0.04
expect_fail 1 'no glottis found' "$tmp/c.pdf" -- "$bin" report "$tmp/in/noglottis.mp4" -o "$tmp/c.pdf" --mm-per-px 0.04
expect_fail 2 'give INPUT and -o' -- "$bin" report "$tmp/in/t01.csv"

if ! command -v pdftoppm >/dev/null || ! command -v pdfimages >/dev/null; then
  skipped=$((skipped + 1))
  echo "skip the PDF checks: pdftoppm and pdfimages (poppler-utils) not installed; scripts/install-deps.sh installs them"
  finish
fi
# pdf_checks PDF DIR PAGES FIGURES IMAGES WHAT
pdf_checks() {
  local pdf="$1" dir="$2" want="$3" nfig="$4" nimg="$5" what="$6" pages p n=0 blank="" img miss=""
  local f title nvec=0 novec=""
  pages=$(pdfinfo "$pdf" 2>/dev/null | awk '/^Pages:/ { print $2 }')
  check "$what: $pages pages (1 + $nfig figures two a page = $want)" [ "$pages" = "$want" ]
  rm -rf "$tmp/pages" && mkdir "$tmp/pages"
  pdftoppm -r 24 -png "$pdf" "$tmp/pages/p" 2>"$tmp/err" || bad "pdftoppm $pdf: $(cat "$tmp/err")"
  for p in "$tmp/pages"/p-*.png; do
    n=$((n + 1))
    ink=$("$pngtool" ink "$p" 200 0.93)  # the footer left out
    awk -v i="$ink" 'BEGIN { exit !(i > 0.003) }' || blank="$blank $(basename "$p"):$ink"
  done
  check "$what: pdftoppm renders all $n pages" [ "$n" = "$pages" ]
  check "$what: no page blank (over 0.3 % of each page above its footer inked at 24 dpi)${blank:+; blank:$blank}" [ -z "$blank" ]
  rm -rf "$tmp/img" && mkdir "$tmp/img"
  pdfimages -png "$pdf" "$tmp/img/i" 2>"$tmp/err" || bad "pdfimages: $(cat "$tmp/err")"
  find "$dir" -name "*.png" -exec "$pngtool" sum {} + | awk '{ print $1 }' | sort -u >"$tmp/figsums"
  n=0
  for img in "$tmp/img"/i-*.png; do
    [ -e "$img" ] || continue  # none (a trajectory's report)
    n=$((n + 1))
    grep -qx "$("$pngtool" sum "$img" | awk '{ print $1 }')" "$tmp/figsums" || miss="$miss $(basename "$img")"
  done
  check "$what: $n images in the PDF (the $nimg raster ones of its $nfig figures)" [ "$n" = "$nimg" ]
  check "$what: each image is pixel for pixel a PNG of the folder${miss:+; not:$miss}" [ -z "$miss" ]
  # The figures as vectors: each figure's title (its PDF's) in the text.
  pdftotext "$pdf" "$tmp/text" 2>/dev/null
  for f in "$dir"/figures/*.pdf; do
    title=$(pdfinfo "$f" 2>/dev/null | sed -n 's/^Title: *//p')
    if [ -n "$title" ] && grep -qF "$title" "$tmp/text"; then
      nvec=$((nvec + 1))
    else
      novec="$novec $(basename "$f")"
    fi
  done
  check "$what: $nvec figures drawn as vectors, each titled in the text ($((nfig - nimg)) wanted)${novec:+; missing:$novec}" \
    [ "$nvec" = "$((nfig - nimg))" ] && [ -z "$novec" ]
}
pdf_checks "$tmp/v.pdf" "$tmp/V" 6 9 2 "video report"
pdf_checks "$tmp/t.pdf" "$tmp/T" 5 7 0 "trajectory report"
check "the page text names the frame rate and its source" \
  sh -c "pdftotext '$tmp/v.pdf' - | grep -q 'source: container'"
# Page 1 says the scale Ps is on and what it rests on (SPEC section 1,
# "Scale"): a simulation's stated tissue gives Ps in cm H2O with its
# interval; a recording that measures the fold's length (glottal_length_mm
# from 14 to 18 mm as Q rises, the stated tissue left out) has its
# absolute Ps only on the fold-length prior, which page 1 says before any
# cm H2O value. The facts and the measures still fit on page 1 (the
# page counts above).
page1() { pdftotext -f 1 -l 1 "$1" - | tr '\n' ' '; }
page1 "$tmp/t.pdf" >"$tmp/p1"
check "stated tissue: page 1 gives Ps in cm H2O as median (95 % interval) on the stated scale" \
  grep -Eq 'subglottal pressure Ps [0-9.]+ \([0-9.]+–[0-9.]+\) cm H₂O.*scale: +stated' "$tmp/p1"
check "stated tissue: page 1 says what the scale rests on" \
  grep -Eq "scale: +stated; +it +rests +on +the +recording's +stated +tissue" "$tmp/p1"
awk -F, '/^# m1_g=/ { next } /^#/ { print; next }
  !h { for (i = 1; i <= NF; i++) if ($i == "Q") q = i; print $0 ",glottal_length_mm"; h = 1; next }
  { printf "%s,%.4f\n", $0, 14 + 10 * ($q - 0.9) }' "$tmp/in/t01.csv" >"$tmp/len.csv"
if "$bin" report "$tmp/len.csv" -o "$tmp/len.pdf" --dir "$tmp/L" >/dev/null 2>"$tmp/err"; then
  page1 "$tmp/len.pdf" >"$tmp/p1"
  check "measured length: page 1 says the absolute Ps is not known, on the length scale, with its range" \
    grep -Eq 'subglottal pressure Ps +absolute Ps not known \(scale: +length, +×[0-9.]+–[0-9.]+\); +Ps +/ +mean +[0-9.]+–[0-9.]+' "$tmp/p1"
  check "measured length: page 1 names what the scale rests on" \
    grep -Eq "it +rests +on +the +fold's +measured +length" "$tmp/p1"
else
  bad "report of a recording with glottal_length_mm: $(cat "$tmp/err")"
fi
finish
