#!/usr/bin/env bash
# Set-up and the whole test suite: installs what is missing, builds with
# warnings as errors, runs every test through CTest, and prints why each
# skipped test was skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build
status=0
(cd build && ctest --output-on-failure --output-junit skipped.xml -j"$(nproc)") || status=$?
# CTest says "Skipped" alone; each skipping test printed why.
bash scripts/skipped.sh build/skipped.xml
exit "$status"
