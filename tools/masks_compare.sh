#!/usr/bin/env bash
# What differs between glissando's own segmentation of a clip and masks of
# the same clip made elsewhere, as docs/extract.md's table has it:
#   tools/masks_compare.sh BUILD REAL
# BUILD: the build folder (glissando, tests/masktool); REAL: the real data
# (../shared/data/real). For the twelve clips of REAL/video-ref it reads
# each clip's reference masks (NAME.mask.png, split into frames) through
# extract --masks and compares the result with the reference's own numbers
# (NAME.gt.csv: the same finishing on the same masks?) and with glissando's
# own segmentation of the clip; then the BAGLS U-Net's mask video of
# BAGLS 0 against glissando's segmentation of that clip. One table row a
# line: area r, area bias, median |dL| / |dR| px, mean dL / dR px, largest
# |dL| / |dR| px, midline difference (deg; gt: none), glottal lengths px.
set -eu
build="$1" real="$2"
G="$build/glissando"
M="$build/tests/masktool"
[ -x "$M" ] || M="$build/masktool"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmp_awk='
BEGIN { FS = "," }
FNR == 1 { file++ }
/^# midline_angle_deg=/ { split($0, q, "="); ang[file] = q[2] }
/^# glottal_length_px=/ { split($0, q, "="); len[file] = q[2] }
/^#/ { next }
!(file in hdr) { hdr[file] = 1
  for (i = 1; i <= NF; i++) { if ($i ~ /^left_(px|mm)$/) l[file] = i; if ($i ~ /^right_(px|mm)$/) r[file] = i
    if ($i ~ /^glottal_area/) a[file] = i }; next }
file == 1 { n1++; A[n1] = $a[1]; L[n1] = $l[1]; R[n1] = $r[1]; next }
file == 2 { n2++; B[n2] = $a[2]; dl[n2] = $l[2] - L[n2]; dr[n2] = $r[2] - R[n2] }
function med(v, n,   i, j, t, w) { for (i = 1; i <= n; i++) w[i] = v[i] < 0 ? -v[i] : v[i]
  for (i = 2; i <= n; i++) { t = w[i]; for (j = i - 1; j >= 1 && w[j] > t; j--) w[j + 1] = w[j]; w[j + 1] = t }
  return n % 2 ? w[(n + 1) / 2] : (w[n / 2] + w[n / 2 + 1]) / 2 }
function mean(v, n,   i, s) { s = 0; for (i = 1; i <= n; i++) s += v[i]; return s / n }
function amax(v, n,   i, m) { m = 0; for (i = 1; i <= n; i++) if ((v[i] < 0 ? -v[i] : v[i]) > m) m = v[i] < 0 ? -v[i] : v[i]; return m }
END { ma = mean(A, n1); mb = mean(B, n1)
  for (i = 1; i <= n1; i++) { sab += (A[i] - ma) * (B[i] - mb); saa += (A[i] - ma)^2; sbb += (B[i] - mb)^2 }
  has = 1 in ang; d = ang[1] - ang[2]; if (d < 0) d = -d
  printf "| %.4f | %+.1f %% | %.2f / %.2f | %+.2f / %+.2f | %.2f / %.2f | %s | %s / %s |\n", sab / sqrt(saa * sbb),
    100 * (mb - ma) / ma, med(dl, n1), med(dr, n1), mean(dl, n1), mean(dr, n1), amax(dl, n1), amax(dr, n1),
    has ? sprintf("%.2f", d) : "-", (1 in len) ? sprintf("%.0f", len[1]) : "-", len[2] + 0 }'
echo "| clip | against | area r | area bias | median dL / dR px | mean dL / dR px | max dL / dR px | midline deg | length px |"
echo "|---|---|---|---|---|---|---|---|---|"
R="$real/video-ref"
for c in bagls3 bagls5 bagls95 bagls125 bagls132 bagls134 bagls143 bagls221 bagls266 bagls390 bagls522 bagls557; do
  [ -e "$R/$c.mask.png" ] || continue
  fps=$(sed -n 's/.*"Sampling rate (Hz)": *\([0-9.]*\).*/\1/p' "$R/$c.meta")
  mkdir -p "$tmp/$c"
  "$M" unstack "$R/$c.mask.png" "$tmp/$c/m_%04d.png" 30
  "$G" extract "$R/$c.mp4" --fps "$fps" -o "$tmp/own.csv" >/dev/null 2>&1
  "$G" extract "$R/$c.mp4" --fps "$fps" --masks "$tmp/$c/m_%04d.png" -o "$tmp/ref.csv" >/dev/null 2>&1
  awk -F, 'NR == 1 { print "time_s,left_px,right_px,glottal_area_px2"; next } { print "0," $3 "," $4 "," $2 }' \
    "$R/$c.gt.csv" >"$tmp/gt.csv"
  echo "| $c | reference's gt.csv | $(awk "$cmp_awk" "$tmp/gt.csv" "$tmp/ref.csv" | cut -c3-)"
  echo "| $c | glissando's own | $(awk "$cmp_awk" "$tmp/own.csv" "$tmp/ref.csv" | cut -c3-)"
done
V="$real/video"
if [ -e "$V/openhsv_segmentation_mask.mp4" ]; then
  "$G" extract "$V/bagls_0.mp4" --fps 4000 -o "$tmp/own.csv" >/dev/null 2>&1
  "$G" extract "$V/bagls_0.mp4" --fps 4000 --masks "$V/openhsv_segmentation_mask.mp4" \
    -o "$tmp/ext.csv" >/dev/null 2>&1
  echo "| bagls_0, U-Net mask video | glissando's own | $(awk "$cmp_awk" "$tmp/own.csv" "$tmp/ext.csv" | cut -c3-)"
fi
