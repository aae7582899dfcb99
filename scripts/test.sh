#!/usr/bin/env bash
# Set-up and the whole test suite: installs what is missing, builds with
# warnings as errors, runs every test through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build
cd build
ctest --output-on-failure -j"$(nproc)"
