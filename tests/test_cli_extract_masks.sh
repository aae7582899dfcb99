#!/usr/bin/env bash
# glissando extract --masks: trajectories from a segmentation made
# elsewhere. Masks written by extract --mask read back give the same
# trajectories to the printed digit; masks from their pixels alone (a
# network's), a BAGLS folder, masks at half the size and masks starting
# later agree with glissando's own segmentation; every bad mask (not
# binary, empty, another size or frame count, outside the video's glottis)
# gives exit 1, one 'glissando: ' line and no output; several blobs a
# warning. With the real data: the BAGLS U-Net's masks of BAGLS clip 0
# against glissando's own segmentation of it.
bin="$1"
masktool="$2"
real="$3"
. "$(dirname "$0")/lib.sh"

# rows A B: the data rows of A and B are the same, to the printed digit.
rows() { cmp -s <(grep -v '^#' "$1") <(grep -v '^#' "$2"); }

# agree A B RMIN MEDMAX: glottal area r >= RMIN and the median |difference|
# of the left and of the right edges <= MEDMAX (px) between the data rows
# of A and B (the same frames), printed as "r L R".
agree() {
  awk -F, -v rmin="$3" -v med="$4" '
    FNR == 1 { file++ }
    /^#/ { next }
    !(file in hdr) { hdr[file] = 1; for (i = 1; i <= NF; i++) { if ($i ~ /^left_(px|mm)$/) l[file] = i
                     if ($i ~ /^right_(px|mm)$/) r[file] = i; if ($i ~ /^glottal_area/) a[file] = i }; next }
    file == 1 { n1++; A[n1] = $a[1]; L[n1] = $l[1]; R[n1] = $r[1]; next }
    file == 2 { n2++; B[n2] = $a[2]; dl[n2] = L[n2] - $l[2]; dr[n2] = R[n2] - $r[2]
                if (dl[n2] < 0) dl[n2] = -dl[n2]; if (dr[n2] < 0) dr[n2] = -dr[n2] }
    function median(v, n,   i, j, t) {
      for (i = 2; i <= n; i++) { t = v[i]; for (j = i - 1; j >= 1 && v[j] > t; j--) v[j + 1] = v[j]; v[j + 1] = t }
      return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2 }
    END { if (n1 != n2 || n1 < 2) { print "frames " n1 " and " n2; exit 1 }
          for (i = 1; i <= n1; i++) { ma += A[i]; mb += B[i] }; ma /= n1; mb /= n1
          for (i = 1; i <= n1; i++) { sab += (A[i] - ma) * (B[i] - mb); saa += (A[i] - ma)^2; sbb += (B[i] - mb)^2 }
          rr = sab / sqrt(saa * sbb); ml = median(dl, n1); mr = median(dr, n1)
          printf "r %.4f, edges %.3f / %.3f px median\n", rr, ml, mr
          exit !(rr >= rmin && ml <= med && mr <= med) }' "$1" "$2"
}

# meta FILE KEY: the value of '# KEY=' in FILE.
meta() { sed -n "s/^# $2=//p" "$1" | head -1; }

# expect CODE PATTERN ARGS...: extract ARGS -o out.csv fails so, no output.
expect() {
  local code="$1" pat="$2"; shift 2
  expect_fail "$code" "$pat" "$tmp/out.csv" -- "$bin" extract "$@" -o "$tmp/out.csv"
}

"$bin" simulate --duration 0.05 --q 1:1.2 --ps 8:10 -o "$tmp/sim.csv" 2>"$tmp/err" \
  || bad "simulate: $(cat "$tmp/err")"
"$bin" render "$tmp/sim.csv" -o "$tmp/v.mkv" --tilt 12 --noise 2 >/dev/null 2>"$tmp/err" \
  || bad "render: $(cat "$tmp/err")"

# glissando's own masks, written and read back: the same trajectories.
mkdir -p "$tmp/m" "$tmp/p" "$tmp/b"
if "$bin" extract "$tmp/v.mkv" --fps 4000 --mm-per-px 0.04 -o "$tmp/own.csv" \
     --mask "$tmp/m/m_%04d.png" >/dev/null 2>"$tmp/err"; then
  ok "extract --mask: $(ls "$tmp/m" | wc -l) PNG masks"
else
  bad "extract --mask: $(cat "$tmp/err")"
fi
"$bin" extract --masks "$tmp/m/m_%04d.png" --fps 4000 --mm-per-px 0.04 \
  -o "$tmp/rt.csv" >"$tmp/out" 2>"$tmp/err" || bad "extract --masks: $(cat "$tmp/err")"
check "masks read back: the same trajectories to the printed digit" rows "$tmp/own.csv" "$tmp/rt.csv"
check "segmentation=external:PATH" grep -qx "# segmentation=external:$tmp/m/m_%04d.png" "$tmp/rt.csv"
check "own extraction: segmentation=glissando" grep -qx '# segmentation=glissando' "$tmp/own.csv"
check "the rows glissando's masks carry were used" \
  grep -q '^# segmentation_mask_edges=subpixel' "$tmp/rt.csv"
"$bin" extract "$tmp/v.mkv" --masks "$tmp/m/m_%04d.png" --fps 4000 --mm-per-px 0.04 \
  -o "$tmp/rtv.csv" >"$tmp/out" 2>"$tmp/err" || bad "extract VIDEO --masks: $(cat "$tmp/err")"
check "with the video: the same trajectories" rows "$tmp/own.csv" "$tmp/rtv.csv"
check "with the video: compared with its own segmentation ($(sed -n 2p "$tmp/out"))" \
  grep -q '^# segmentation_vs_glissando_area_r=1.0000$' "$tmp/rtv.csv"

# The same masks' pixels alone (as a network's): close, not identical.
"$masktool" copy "$tmp/m/m_%04d.png" "$tmp/p/p_%04d.png" || bad "masktool copy"
"$bin" extract --masks "$tmp/p/p_%04d.png" --fps 4000 --mm-per-px 0.04 \
  -o "$tmp/px.csv" >/dev/null 2>"$tmp/err" || bad "extract --masks pixels: $(cat "$tmp/err")"
check "pixels alone: read from the pixels" grep -qx '# segmentation_mask_edges=pixels' "$tmp/px.csv"
out=$(agree "$tmp/own.csv" "$tmp/px.csv" 0.999 0.012) # mm: 0.3 px
check "pixels alone against the segmentation that drew them: $out" test $? -eq 0
# A frame whose text is another frame's: the pixels are read.
cp "$tmp/m"/m_*.png "$tmp/b/" && cp "$tmp/m/m_0002.png" "$tmp/b/m_0001.png"
"$bin" extract --masks "$tmp/b/m_%04d.png" --fps 4000 -o "$tmp/sw.csv" >/dev/null 2>&1
check "a mask's text out of place: read from the pixels" \
  grep -qx '# segmentation_mask_edges=pixels' "$tmp/sw.csv"
rm -rf "$tmp/b" && mkdir -p "$tmp/b"

# A BAGLS-style folder of N_seg.png files.
"$masktool" copy "$tmp/m/m_%04d.png" "$tmp/b/%d_seg.png" || bad "masktool copy to N_seg.png"
"$bin" extract --masks "$tmp/b" --fps 4000 --mm-per-px 0.04 -o "$tmp/bagls.csv" \
  >/dev/null 2>"$tmp/err" || bad "extract --masks FOLDER: $(cat "$tmp/err")"
check "a folder of N_seg.png: as the same pixels in a pattern" rows "$tmp/px.csv" "$tmp/bagls.csv"

# Masks at half the size, scaled to the video.
"$masktool" half "$tmp/m/m_%04d.png" "$tmp/half.mkv" || bad "masktool half"
"$bin" extract "$tmp/v.mkv" --masks "$tmp/half.mkv" --fps 4000 --mm-per-px 0.04 \
  -o "$tmp/half.csv" >/dev/null 2>"$tmp/err" || bad "extract --masks half: $(cat "$tmp/err")"
check "half-size masks: scale 2" grep -qx '# segmentation_mask_scale=2' "$tmp/half.csv"
out=$(agree "$tmp/own.csv" "$tmp/half.csv" 0.99 0.04) # 1 px
check "half-size masks against the full ones: $out" test $? -eq 0

# Masks from frame 5 on.
"$masktool" drop "$tmp/m/m_%04d.png" "$tmp/drop.mkv" 5 || bad "masktool drop"
"$bin" extract "$tmp/v.mkv" --masks "$tmp/drop.mkv" --mask-offset 5 --fps 4000 \
  -o "$tmp/off.csv" >/dev/null 2>"$tmp/err" || bad "extract --mask-offset: $(cat "$tmp/err")"
check "--mask-offset 5: the first row at 5 / 4000 s" \
  test "$(grep -v '^#' "$tmp/off.csv" | sed -n 2p | cut -d, -f1)" = "0.001250000"
check "--mask-offset 5: in the metadata" grep -qx '# segmentation_mask_offset_frames=5' "$tmp/off.csv"

# Several blobs in every frame: a warning, the glottis kept.
"$masktool" disc "$tmp/p/p_%04d.png" "$tmp/disc.mkv" 10 30 30 || bad "masktool disc"
"$bin" extract "$tmp/v.mkv" --masks "$tmp/disc.mkv" --fps 4000 --mm-per-px 0.04 \
  -o "$tmp/disc.csv" >/dev/null 2>"$tmp/err"
rc=$?
check "several blobs: exit 0" test "$rc" -eq 0
check "several blobs: one warning ($(cat "$tmp/err"))" \
  grep -q '^glissando: warning: .*several disconnected blobs; the largest elongated one was taken' "$tmp/err"
check "several blobs: the disc left out, the glottis as without it" rows "$tmp/px.csv" "$tmp/disc.csv"

# Bad masks: exit 1, one line, no output.
expect 1 "the masks are not binary" --masks "$tmp/v.mkv" --fps 4000
"$masktool" invert "$tmp/p/p_%04d.png" "$tmp/inv.mkv" || bad "masktool invert"
expect 1 "are they inverted" --masks "$tmp/inv.mkv" --fps 4000
"$masktool" empty "$tmp/p/p_%04d.png" "$tmp/empty.mkv" || bad "masktool empty"
expect 1 "the masks are empty in every frame" --masks "$tmp/empty.mkv" --fps 4000
"$masktool" crop "$tmp/p/p_%04d.png" "$tmp/crop.mkv" 200 256 || bad "masktool crop"
expect 1 "neither the same size nor the same shape scaled" "$tmp/v.mkv" --masks "$tmp/crop.mkv" --fps 4000
expect 1 "195 masks for the 200 frames.*--mask-offset" "$tmp/v.mkv" --masks "$tmp/drop.mkv" --fps 4000
expect 1 "run past the 200 frames" "$tmp/v.mkv" --masks "$tmp/drop.mkv" --mask-offset 6 --fps 4000
"$masktool" shift "$tmp/p/p_%04d.png" "$tmp/shift.mkv" 90 60 || bad "masktool shift"
expect 1 "do not mark this video's glottis" "$tmp/v.mkv" --masks "$tmp/shift.mkv" --fps 4000
expect 1 "no BAGLS-style N_seg.png" --masks "$tmp/m" --fps 4000
expect 1 "no image matches" --masks "$tmp/none_%04d.png" --fps 4000
# Bad usage: exit 2.
expect 2 "give the recording's frame rate with --fps" --masks "$tmp/p/p_%04d.png"
expect 2 "--mask-offset places masks" "$tmp/v.mkv" --mask-offset 3 --fps 4000
expect 2 "leave it out" "$tmp/v.mkv" --masks "$tmp/p/p_%04d.png" --roi 0,0,100,100
expect 2 "draw on the video" --masks "$tmp/p/p_%04d.png" --fps 4000 --kymogram "$tmp/k.png"

# run and its manifest: a masks column (relative to the manifest's folder).
cp "$tmp/v.mkv" "$tmp/b/v.mkv"
mkdir -p "$tmp/b/mk" && cp "$tmp/p"/p_*.png "$tmp/b/mk/"
printf 'path,fps,mm_per_px,side,masks\nv.mkv,4000,0.04,,mk/p_%%04d.png\n' >"$tmp/b/man.csv"
"$bin" run --manifest "$tmp/b/man.csv" --out "$tmp/run" >"$tmp/out" 2>"$tmp/err"
check "run --manifest with masks: ok ($(tail -1 "$tmp/out"))" grep -qx 'status=ok' "$tmp/run/v/status.txt"
check "run: the trajectory from the masks" \
  grep -qx "# segmentation=external:$tmp/b/mk/p_%04d.png" "$tmp/run/v/traj.csv"
check "run: summary.json carries the segmentation" \
  grep -q "\"segmentation\":[[:space:]]*\"external:$tmp/b/mk/p_%04d.png\"" "$tmp/run/v/invert.json"
check "run: params.csv carries it" grep -q '^# segmentation=external:' "$tmp/run/v/params.csv"
if command -v pdftotext >/dev/null; then
  check "run: the report's recording table names the masks" \
    grep -q "external:$tmp/b/mk/p_%04d.png" <(pdftotext "$tmp/run/v/report.pdf" - 2>/dev/null)
fi
printf 'path,fps,mm_per_px,masks\nv.mkv,4000,0.04,mk/p_%%04d.png\n' >"$tmp/b/bad.csv"
expect_fail 2 "the header must be path,fps,mm_per_px,side" -- \
  "$bin" run --manifest "$tmp/b/bad.csv" --out "$tmp/run2"

# The real clip: the BAGLS U-Net's masks of BAGLS clip 0 (OpenHSV's mask
# video, lossy H.264) against glissando's own segmentation of the clip.
V="$real/video"
if need_real "$V/openhsv_segmentation_mask.mp4" "the U-Net masks of BAGLS 0"; then
  "$bin" extract "$V/bagls_0.mp4" --fps 4000 -o "$tmp/b0.csv" >/dev/null 2>"$tmp/err" \
    || bad "extract bagls_0: $(cat "$tmp/err")"
  "$bin" extract "$V/bagls_0.mp4" --masks "$V/openhsv_segmentation_mask.mp4" --fps 4000 \
    -o "$tmp/b0m.csv" >"$tmp/out" 2>"$tmp/err" || bad "extract --masks: $(cat "$tmp/err")"
  out=$(agree "$tmp/b0.csv" "$tmp/b0m.csv" 0.98 1.0)
  check "U-Net masks against glissando's own: $out (r >= 0.98, <= 1 px)" test $? -eq 0
  d=$(awk -v a="$(meta "$tmp/b0.csv" midline_angle_deg)" -v b="$(meta "$tmp/b0m.csv" midline_angle_deg)" \
      'BEGIN { d = a - b; if (d < 0) d = -d; printf "%.3f", d; exit !(d <= 1) }')
  check "U-Net masks: midline within 1 degree of glissando's own ($d deg)" test $? -eq 0
  check "the comparison in the metadata" grep -q '^# segmentation_vs_glissando_area_r=0\.9[89]' "$tmp/b0m.csv"
fi

finish
