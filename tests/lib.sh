# Shared by the command-line tests (tests/test_cli_*.sh), as git's
# t/test-lib.sh: source it first, ". "$(dirname "$0")/lib.sh"".
#
# Gives
#   $tmp                   a fresh folder, removed when the script exits
#   ok WHAT / bad WHAT     count a passed / failed check and print it
#   check WHAT CMD...      ok WHAT if CMD succeeds, else bad WHAT
#   expect_fail CODE PATTERN [ABSENT...] -- CMD...
#                          CMD must exit CODE with exactly one stderr line
#                          'glissando: ...PATTERN', leave none of the ABSENT
#                          paths and no temporary 'tmp-' file in $tmp
#   need_real PATH WHAT    true if PATH (real data beside the checkout)
#                          exists; else prints why WHAT is skipped, counts
#                          the skip and is false
#   finish                 prints "N passed, N failed" and exits: 1 if a
#                          check failed, else 77 (CTest's SKIP_RETURN_CODE)
#                          if something was skipped, else 0
set -u
# The tests' own runs are whole batches, also where the suite itself runs
# in a Slurm array task (run takes its shard from these).
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX \
  SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_STEP
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0 skipped=0

ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }

check() {
  local what="$1"
  shift
  if "$@"; then ok "$what"; else bad "$what"; fi
}

expect_fail() {
  local code="$1" pat="$2" absent=() p
  shift 2
  while [ "$#" -gt 0 ] && [ "$1" != "--" ]; do absent+=("$1"); shift; done
  shift
  for p in "${absent[@]+"${absent[@]}"}"; do rm -rf "$p"; done
  "$@" 2>"$tmp/err" >/dev/null
  local rc=$? lines left=""
  lines=$(wc -l <"$tmp/err")
  for p in "${absent[@]+"${absent[@]}"}"; do [ -e "$p" ] && left="$left $p"; done
  [ -n "$(ls -A "$tmp" | grep 'tmp-')" ] && left="$left (temporary files)"
  if [ "$rc" -eq "$code" ] && [ "$lines" -eq 1 ] \
     && grep -q "^glissando: .*$pat" "$tmp/err" && [ -z "$left" ]; then
    ok "exit $code for ${*:2} : $(cat "$tmp/err")"
  else
    bad "[${*:2}]: exit $rc (want $code), $lines lines${left:+, left$left}: $(cat "$tmp/err")"
  fi
}

need_real() {
  [ -e "$1" ] && return 0
  skipped=$((skipped + 1))
  echo "skip $2: $1 not found (the real data, ../shared/data/real beside the checkout, are absent)"
  return 1
}

finish() {
  if [ "$skipped" -gt 0 ]; then
    echo "$pass passed, $fail failed, $skipped skipped"
  else
    echo "$pass passed, $fail failed"
  fi
  [ "$fail" -eq 0 ] || exit 1
  [ "$skipped" -eq 0 ] || exit 77
  exit 0
}
