#!/usr/bin/env bash
# The main job on the bundled example: installs what is missing, builds,
# and simulates a pitch raise into out/. (The inversion replaces this with
# the full job once it lands.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build
mkdir -p out
./build/glissando simulate --duration 0.27 --fs 3704 --q 1.5:3.7 --ps 8:15 \
  --ramp cosine --warmup 0.1 --noise 0.01 --quant 0.02 -o out/pitch_raise.csv \
  --plot out/figures --wav out/pitch_raise.wav
./build/glissando plot --traj out/pitch_raise.csv -o out/figures >/dev/null
echo "demo: wrote out/pitch_raise.csv, out/pitch_raise.wav and the figures" \
     "in out/figures (docs/figures.md says what each shows)" >&2
