# Inputs for the tests of 'glissando run' (tests/test_cli_run*.sh), after
# lib.sh. make_batch DIR NVIDEO NTRAJ [BAD] fills DIR with NTRAJ simulated
# trajectories t01.csv ... (0.1 s, each its own Q and Ps glide), NVIDEO
# videos v1.mp4 ... rendered from the first of them (160 x 160 px, MP4
# keeps 4000 fps), and with BAD=1 two that must fail: corrupt.mp4 (the
# first 5000 bytes of a video) and noglottis.mp4 (a clip of folds that do
# not move: no glottis to find). Returns non-zero after a 'bad' line.
make_batch() {
  local dir="$1" nv="$2" nt="$3" badones="${4:-0}" i q0 q1 ps
  mkdir -p "$dir"
  for i in $(seq 1 "$nt"); do
    q0=$(awk -v i="$i" 'BEGIN { printf "%.2f", 0.9 + 0.03 * i }')
    q1=$(awk -v i="$i" 'BEGIN { printf "%.2f", 1.3 - 0.02 * i }')
    ps=$(awk -v i="$i" 'BEGIN { printf "%.1f", 7 + 0.25 * i }')
    "$bin" simulate --duration 0.1 --q "$q0:$q1" --ps "$ps:$((9 + i % 3))" \
      -o "$dir/t$(printf %02d "$i").csv" >/dev/null 2>"$tmp/err" \
      || { bad "simulate: $(cat "$tmp/err")"; return 1; }
  done
  for i in $(seq 1 "$nv"); do
    "$bin" render "$dir/t$(printf %02d "$i").csv" -o "$dir/v$i.mp4" --codec x264-lossless \
      --size 160x160 --length 100 --seed "$i" --noise 1 >/dev/null 2>"$tmp/err" \
      || { bad "render: $(cat "$tmp/err")"; return 1; }
  done
  if [ "$badones" = 1 ]; then
    head -c 5000 "$dir/v1.mp4" >"$dir/corrupt.mp4"
    "$bin" simulate --duration 0.1 --q 1 --ps 0.1 -o "$tmp/still.csv" >/dev/null 2>&1
    "$bin" render "$tmp/still.csv" -o "$dir/noglottis.mp4" --codec x264-lossless \
      --size 128x128 >/dev/null 2>"$tmp/err" || { bad "render: $(cat "$tmp/err")"; return 1; }
  fi
  return 0
}
