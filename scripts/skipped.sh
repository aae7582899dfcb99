#!/usr/bin/env bash
# Prints why each skipped test of a CTest run was skipped, from the JUnit
# file that `ctest --output-junit FILE` wrote: its "skip ..." lines (a
# skipping test says what it could not run and why), or its last line of
# output where it printed none. Prints nothing when nothing was skipped.
# Usage: skipped.sh JUNIT.xml
set -euo pipefail
[ -f "$1" ] || exit 0
python3 - "$1" <<'PY'
import sys
import xml.etree.ElementTree as ET
lines = []
for case in ET.parse(sys.argv[1]).getroot().iter("testcase"):
    if case.find("skipped") is None:
        continue
    out = (case.findtext("system-out") or "").splitlines()
    why = [l for l in out if l.startswith("skip")] or out[-1:] or ["(it printed nothing)"]
    lines += [f"  {case.get('name')}: {w}" for w in why]
n = sum(1 for c in ET.parse(sys.argv[1]).getroot().iter("testcase") if c.find("skipped") is not None)
if n:
    print(f"{n} skipped, and why:")
    print("\n".join(lines))
PY
