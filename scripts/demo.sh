#!/usr/bin/env bash
# The main job on the bundled example: installs what is missing, builds,
# and inverts the pitch-raise recording examples/pitch_raise.csv, writing
# the parameter table, the fit, the summary, the figures and the fitted
# model's voice into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build
mkdir -p out
./build/glissando invert examples/pitch_raise.csv -o out/params.csv \
  --fit out/fit.csv --summary out/summary.json --plot out/figures \
  --wav out/fit_voice.wav
cat out/summary.json
echo "demo: wrote out/params.csv (Q, m, k, Ps per frame), out/fit.csv," \
     "out/summary.json, out/fit_voice.wav and the figures in out/figures" \
     "(docs/figures.md says what each shows)" >&2
