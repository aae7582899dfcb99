#!/usr/bin/env bash
# Set-up and the whole test suite: installs what is missing, builds with
# warnings as errors, runs every test through CTest, and prints why each
# skipped test was skipped.
#
#     bash scripts/test.sh          # everything (the README's command, CI)
#     bash scripts/test.sh --fast   # all but the tests labelled slow
#
# CTest labels the tests by kind (tests/CMakeLists.txt): unit, cli, real,
# slow; `cd build && ctest -L unit` (or -L real, -LE slow) picks a kind.
set -euo pipefail
cd "$(dirname "$0")/.."
select=()
case "${1:-}" in
  "") ;;
  --fast) select=(-LE slow) ;;
  *) echo "scripts/test.sh: unknown option '$1' (use --fast or nothing)" >&2; exit 2 ;;
esac
bash scripts/install-deps.sh
bash scripts/build.sh build
status=0
(cd build && ctest --output-on-failure --output-junit skipped.xml -j"$(nproc)" "${select[@]+"${select[@]}"}") || status=$?
# CTest says "Skipped" alone; each skipping test printed why.
bash scripts/skipped.sh build/skipped.xml
exit "$status"
