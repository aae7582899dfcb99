#!/usr/bin/env bash
# The man pages made at build time (cmake/gen_man.cmake) from the option
# tables: one page per command the program lists, each naming every
# option its help names (the help comes from the same table), a page for
# glissando itself naming every command, and each page renders: with
# groff -ww without a warning, and through man -l (when there) with every
# option in the text a reader sees.
bin="$1" mandir="$2"
. "$(dirname "$0")/lib.sh"

commands=$("$bin" help --commands)
check "the program lists its commands" test -n "$commands"

# The options of a command's help: "  -o, --output F  ..." and "  --fs HZ".
options_of() {
  "$bin" help "$1" | sed -n 's/^  \(-[A-Za-z], \)\{0,1\}\(--[A-Za-z0-9-]*\).*/\1\2/p' |
    tr -d ',' | tr ' ' '\n' | grep -v '^$'
}

render() { # the text a reader sees, wide enough that no option is broken
  if command -v man >/dev/null; then
    MANWIDTH=200 man -l "$1" 2>/dev/null | col -b 2>/dev/null || MANWIDTH=200 man -l "$1"
  elif command -v groff >/dev/null; then
    groff -man -Tascii -rLL=200n "$1" | col -b
  else
    sed -e 's/\\f[BIR]//g' -e 's/\\-/-/g' "$1"
  fi
}

for cmd in $commands; do
  page="$mandir/glissando-$cmd.1"
  if [ ! -s "$page" ]; then
    bad "$cmd: no page $page"
    continue
  fi
  missing="" nopt=0
  text=$(render "$page")
  for o in $(options_of "$cmd"); do
    nopt=$((nopt + 1))
    roff=$(printf '%s' "$o" | sed 's/-/\\\\-/g')
    grep -q "^\\\\fB$roff\\\\fR\|, \\\\fB$roff\\\\fR\|^\\\\fB.*\\\\fR, \\\\fB$roff\\\\fR" "$page" || missing="$missing $o(roff)"
    printf '%s\n' "$text" | grep -q -- "$o" || missing="$missing $o(rendered)"
  done
  if [ -z "$missing" ] && [ "$nopt" -gt 0 ]; then
    ok "$cmd: all $nopt options of its help in its page"
  else
    bad "$cmd: $nopt options, missing from the page:$missing"
  fi
  for s in '^\.TH GLISSANDO-' '^\.SH NAME' '^\.SH SYNOPSIS' '^\.SH DESCRIPTION' '^\.SH OPTIONS'; do
    grep -q "$s" "$page" || bad "$cmd: no $s in the page"
  done
  printf '%s\n' "$text" | grep -q "^NAME\|^ *glissando-$cmd" || bad "$cmd: rendered page has no NAME"
  if command -v groff >/dev/null; then
    warnings=$(groff -man -Tutf8 -ww -z "$page" 2>&1)
    check "$cmd: groff -ww renders the page without a warning${warnings:+: $warnings}" test -z "$warnings"
  fi
done

# glissando(1) names every command, and no page is left of a command gone.
main_text=$(render "$mandir/glissando.1")
missing=""
for cmd in $commands; do
  printf '%s\n' "$main_text" | grep -q "^ *$cmd\b" || missing="$missing $cmd"
done
check "glissando.1 lists every command${missing:+ (missing:$missing)}" test -z "$missing"
extra=""
for p in "$mandir"/glissando-*.1; do
  c=${p##*/glissando-}; c=${c%.1}
  printf '%s\n' $commands | grep -qx "$c" || extra="$extra $c"
done
check "no page for a command that is not there${extra:+ (extra:$extra)}" test -z "$extra"
# The page is the help: the same option text, not a copy of it.
"$bin" help --man simulate | grep -q 'output (camera) rate' &&
  "$bin" help simulate | grep -q 'output (camera) rate'
check "help --man prints the table's help text" test $? -eq 0
finish
