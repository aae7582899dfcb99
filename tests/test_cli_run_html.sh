#!/usr/bin/env bash
# glissando run's index.html: the Ps it shows says its scale (SPEC
# section 1, "Scale"): for the simulations (a stated tissue) Ps in cm H2O
# as the median with its 95 % interval, no more digits than the interval
# allows, and the scale with what it rests on; for the video (whose
# extraction measures the fold's length) first that the absolute Ps is not
# known, with Ps over its mean. Then in a browser: headless Chromium
# (Debian's chromium) renders the page (its screenshot is not blank) and
# every link of the rendered page (its DOM as the browser built it)
# resolves to a file: each ok recording's report.pdf, summary.csv and
# each failed recording's log. The
# browser's part is skipped with a message where Chromium is absent (CI
# installs it).
bin="$1" pngtool="$2"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"

make_batch "$tmp/in" 1 2 1 || finish
"$bin" run "$tmp/in" --out "$tmp/A" --jobs 2 --mm-per-px 0.04 >"$tmp/out" 2>"$tmp/err"
check "run: 3 ok, 2 failed, exit 1: $(cat "$tmp/out")" grep -q ': 3 ok, 2 failed' "$tmp/out"

html="$tmp/A/index.html"
row() { grep "<tr class=\"ok\"><td><a href=\"$1/" "$html"; }
check "index.html labels Ps as median (95 % interval) and has a column of its scale" \
  grep -q '<th>Ps (cm H₂O): median (95 % interval)</th><th>Ps scale</th>' "$html"
for t in t01 t02; do
  row "$t" >"$tmp/row"
  check "$t (a simulation): Ps median (lo–hi) on the stated scale, and what it rests on" \
    grep -Eq "<td class=\"num\">[0-9.]+ \([0-9.]+–[0-9.]+\)</td><td class=\"note\">stated: the recording's stated tissue" "$tmp/row"
done
row v1 >"$tmp/row"
check "v1 (a video, the fold's length measured): absolute Ps not known, Ps / mean shown, the length scale named" \
  grep -Eq "absolute Ps not known \(scale: length, ×[0-9.]+–[0-9.]+\); Ps / mean [0-9.]+–[0-9.]+ over the recording(; Ps scales about [0-9.]+:1 with the calibration \([^<]*\))?<br>on that scale only: [0-9.]+ \([0-9.]+–[0-9.]+\)</td><td class=\"note\">length: the fold's measured length" "$tmp/row"
# Digits: at most one past the first digit of the interval's width
# (8.98 (8.89–9.09) would be one too many; 9.0 (8.9–9.1) is right).
grep -oE '[0-9.]+ \([0-9.]+–[0-9.]+\)' "$html" | sed 's/[()]//g; s/–/ /' >"$tmp/ps"
check "every Ps value has no more digits than its interval allows: $(tr '\n' ';' <"$tmp/ps")" \
  awk '{ d = index($1, ".") ? length($1) - index($1, ".") : 0; w = $3 - $2;
         if (w > 0) { e = log(w) / log(10); f = int(e); if (f > e) f--; if (d > 1 - f) bad = 1 } n++ }
       END { exit bad || n < 3 }' "$tmp/ps"
check "summary.csv names the scale of each ok row" \
  sh -c "[ \$(grep -cE ',(stated|length|prior|reference),(true|false),' '$tmp/A/summary.csv') -eq 3 ]"

browser=""
for b in chromium chromium-browser google-chrome; do
  command -v "$b" >/dev/null && { browser="$b"; break; }
done
if [ -z "$browser" ]; then
  skipped=1
  echo "skip the browser: no chromium (Debian's chromium package; scripts/install-deps.sh installs it)"
  finish
fi

url="file://$tmp/A/index.html"
flags=(--headless --no-sandbox --disable-gpu --no-first-run --hide-scrollbars
       --user-data-dir="$tmp/profile" --window-size=1400,900)
timeout 120 "$browser" "${flags[@]}" --screenshot="$tmp/shot.png" "$url" >/dev/null 2>"$tmp/chrome.err"
if [ -s "$tmp/shot.png" ]; then
  ink=$("$pngtool" ink "$tmp/shot.png")
  awk -v i="$ink" 'BEGIN { exit !(i > 0.005) }' \
    && ok "$browser's screenshot of index.html is not blank ($ink of its pixels inked)" \
    || bad "the screenshot is blank ($ink inked)"
else
  bad "$browser wrote no screenshot: $(tail -3 "$tmp/chrome.err")"
fi
timeout 120 "$browser" "${flags[@]}" --dump-dom "$url" >"$tmp/dom.html" 2>>"$tmp/chrome.err"
rows=$(grep -o '<tr class="[a-z]*"' "$tmp/dom.html" | wc -l)
check "the rendered table has the 5 recordings' rows ($rows)" [ "$rows" -eq 5 ]
links=$(grep -o 'href="[^"]*"' "$tmp/dom.html" | sed 's/^href="//; s/"$//')
n=0 missing=""
for l in $links; do
  n=$((n + 1))
  f=$(printf '%b' "${l//%/\\x}")
  [ -f "$tmp/A/$f" ] || missing="$missing $l"
done
# 3 reports, summary.csv, and each of the 2 failed recordings' log (its
# name and "log" link to it; they failed before a kymogram was drawn).
check "$n links in the rendered page (3 reports, summary.csv, 2 failed rows' logs twice)" [ "$n" -eq 8 ]
check "every link resolves to a file${missing:+; not:$missing}" [ -z "$missing" ]
finish
