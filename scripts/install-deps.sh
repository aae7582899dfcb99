#!/usr/bin/env bash
# Installs what glissando needs from Debian 12's packages, and nothing
# else. Idempotent: packages already present are left alone, and apt is
# only asked when something is missing. Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libgsl-dev          # splines, statistics, optimisation, random numbers
  libfftw3-dev        # short-term Fourier analysis
  libsndfile1-dev     # WAV input and output
  libcjson-dev        # summary JSON
  libcairo2-dev       # figures (PNG, SVG, PDF)
  fonts-dejavu-core   # the figures' typeface
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev  # video
  clang libclang-rt-14-dev  # libFuzzer and sanitizer runtimes (CI)
  python3 python3-numpy     # the Python package (python/, ctypes over libglissando.so)
  python3-pytest            # its tests
  groff-base man-db         # rendering the man pages in their test
  poppler-utils       # tests: pdftoppm, pdfimages, pdfinfo check the reports
  jq                  # tests: the summaries' JSON in the warnings test
  chromium            # tests: index.html rendered headless (large, ~100 MB)
  slurm-wlm munge     # tests: a one-node Slurm runs a sharded batch (docs/cluster.md)
  snakemake           # tests: the workflow/Snakefile of a batch
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done" >&2
