#!/usr/bin/env bash
# Fuzzes a reader with libFuzzer, AddressSanitizer and UBSan for a bounded
# time. Targets (tests/fuzz/): fuzz_traj, the trajectory CSV reader (and
# its write/read round trip), seeded with the bad-input corpus and the good
# test files; fuzz_contours, the contour import, seeded with small
# generated clips. Exits non-zero on a finding; the input that triggered
# it is left in build-fuzz/artifacts/.
# Usage: scripts/fuzz.sh [SECONDS [TARGET]]   (defaults: 60, fuzz_traj)
set -eu
seconds="${1:-60}"
target="${2:-fuzz_traj}"
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-fuzz"
case "$target" in
  fuzz_traj) seeds=("$root/tests/data/bad" "$root/tests/data/good") ;;
  fuzz_contours)
    # Two tiny clips (a closed and an opening frame each), made here rather
    # than stored; the real clips are larger than -max_len.
    mkdir -p "$build/seeds_contours"
    row() { awk -v a="$1" -v b="$2" -v x="$3" 'BEGIN { for (r = 0; r < 256; r++) printf "%s%d", r ? " " : "", (r >= a && r <= b) ? x : 0; print "" }'; }
    { echo "# seed"; row 1 0 0; row 1 0 0; row 60 180 118; row 60 180 130; } >"$build/seeds_contours/a.txt"
    { echo "# seed"; row 100 120 50; row 100 120 60; row 90 130 45; row 90 130 66; } >"$build/seeds_contours/b.txt"
    seeds=("$build/seeds_contours") ;;
  *) echo "fuzz.sh: unknown target '$target' (fuzz_traj or fuzz_contours)" >&2; exit 2 ;;
esac
# The plain build's similarity table where there is one (the generator
# instrumented for fuzzing takes a minute; the table is the same).
table=()
[ -f "$root/build/similarity_table.c" ] && table=(-DGLS_SIMILARITY_TABLE="$root/build/similarity_table.c")
CC=clang cmake -S "$root" -B "$build" -DGLS_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "${table[@]+"${table[@]}"}" >/dev/null
cmake --build "$build" --target "$target" -j"$(nproc 2>/dev/null || echo 2)"
# New inputs go to a corpus of our own, never into the source tree.
mkdir -p "$build/corpus_$target" "$build/artifacts"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
exec "$build/tests/fuzz/$target" -max_total_time="$seconds" \
  -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$build/artifacts/" \
  "$build/corpus_$target" "${seeds[@]}"
