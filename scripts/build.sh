#!/usr/bin/env bash
# Configures and builds glissando into build/ (or $1), warnings as errors.
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build}"
shift || true
cmake -S . -B "$dir" -DGLS_WERROR=ON "$@" >/dev/null
cmake --build "$dir" -j"$(nproc)" >/dev/null
echo "build: $dir/glissando" >&2
