#!/usr/bin/env bash
# glissando run's index.html in a browser: headless Chromium (Debian's
# chromium) renders the page (its screenshot is not blank) and every link
# of the rendered page (its DOM as the browser built it) resolves to a
# file: each ok recording's report.pdf and summary.csv. Skipped with a
# message where Chromium is absent (CI installs it).
bin="$1" pngtool="$2"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/batch.sh"

browser=""
for b in chromium chromium-browser google-chrome; do
  command -v "$b" >/dev/null && { browser="$b"; break; }
done
if [ -z "$browser" ]; then
  skipped=1
  echo "skip: no chromium (Debian's chromium package; scripts/install-deps.sh installs it)"
  finish
fi

make_batch "$tmp/in" 1 2 1 || finish
"$bin" run "$tmp/in" --out "$tmp/A" --jobs 2 --mm-per-px 0.04 >"$tmp/out" 2>"$tmp/err"
check "run: 3 ok, 2 failed, exit 1: $(cat "$tmp/out")" grep -q ': 3 ok, 2 failed' "$tmp/out"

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
check "$n links in the rendered page (3 reports and summary.csv)" [ "$n" -eq 4 ]
check "every link resolves to a file${missing:+; not:$missing}" [ -z "$missing" ]
finish
