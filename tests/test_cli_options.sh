#!/usr/bin/env bash
# The command line's option parser (cli/opts.c) on every subcommand: help
# from the option table ('help CMD' and 'CMD --help' alike, every option
# listed with its text); every value option given without a value, an
# unknown option and a bad number each exit 2 with one 'glissando: ' line
# before any work; "--name=VALUE" is "--name VALUE"; the version is the
# one CMakeLists.txt's project() states.
# Usage: test_cli_options.sh GLISSANDO SOURCE_DIR
bin="$1"
src="$2"
. "$(dirname "$0")/lib.sh"

commands=$("$bin" --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ && $1 != "help" { print $1 }')
check "the overview lists the eleven subcommands" [ "$(echo "$commands" | wc -w)" -eq 11 ]

for cmd in $commands; do
  "$bin" help "$cmd" >"$tmp/help1" 2>"$tmp/err1"
  rc1=$?
  "$bin" "$cmd" --help >"$tmp/help2" 2>"$tmp/err2"
  rc2=$?
  if [ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] && cmp -s "$tmp/help1" "$tmp/help2" \
     && grep -q "^usage: glissando $cmd" "$tmp/help1" && [ ! -s "$tmp/err1" ]; then
    ok "$cmd: 'help $cmd' and '$cmd --help' exit 0 and print the same usage"
  else
    bad "$cmd: help: exit $rc1 and $rc2, $(head -c 200 "$tmp/err1")"
  fi
  # The option lines: "  [-o, ]--name [VALUE]  text".
  opts=$(grep -oE '^  (-[a-z], )?--[a-z0-9-]+( [^ ]+)?' "$tmp/help1" | sed 's/^  //; s/^-[a-z], //')
  check "$cmd: help lists options" [ -n "$opts" ]
  while read -r name value; do
    [ -n "$name" ] || continue
    if [ -n "$value" ]; then
      expect_fail 2 "$name needs a value" -- "$bin" "$cmd" "$name"
    else
      # A flag: takes no "=VALUE".
      expect_fail 2 "$name takes no value" -- "$bin" "$cmd" "$name=1"
    fi
  done <<<"$opts"
  expect_fail 2 "$cmd: unknown option '--frobnicate'" -- "$bin" "$cmd" --frobnicate
done

# Numbers: what is not one is refused, whichever way it is written.
expect_fail 2 "--fs needs a finite number, got '4k'" -- "$bin" simulate --fs 4k -o "$tmp/x.csv"
expect_fail 2 "--fs needs a finite number, got '4k'" -- "$bin" simulate --fs=4k -o "$tmp/x.csv"
expect_fail 2 "--seed needs a non-negative whole number" -- "$bin" verify --seed -1
expect_fail 2 "--q takes A or A:B" -- "$bin" simulate --q 1:2:3 -o "$tmp/x.csv"
expect_fail 2 "--roi needs x,y,w,h in whole pixels, got '1,2,3'" -- \
  "$bin" extract v.mkv -o "$tmp/x.csv" --roi 1,2,3
expect_fail 2 "--theta 'soft': use hard or smooth" -- "$bin" simulate --theta soft -o "$tmp/x.csv"
expect_fail 2 "--side 'up': use left, right or mean" -- "$bin" invert a.csv -o "$tmp/x.csv" --side up
expect_fail 2 "invert: one input trajectory only ('b.csv' is extra)" -- \
  "$bin" invert a.csv b.csv -o "$tmp/x.csv"
expect_fail 2 "verify: unknown argument 'fig3'" -- "$bin" verify fig3
[ ! -e "$tmp/x.csv" ] && ok "no output written by a usage error" || bad "output written"

# "--name=VALUE" is "--name VALUE": the same recording either way.
"$bin" simulate --duration=0.02 --q=1:1.2 -o "$tmp/a.csv" 2>/dev/null
"$bin" simulate --duration 0.02 --q 1:1.2 --output "$tmp/b.csv" 2>/dev/null
check "--name=VALUE and --name VALUE, -o and --output, give the same file" \
  cmp -s "$tmp/a.csv" "$tmp/b.csv"

# The version, from project(glissando VERSION X.Y.Z).
want=$(sed -n 's/^project(glissando VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
got=$("$bin" --version)
check "--version says 'glissando $want' ($got)" [ "$got" = "glissando $want" ]

finish
