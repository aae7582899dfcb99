#!/usr/bin/env bash
# The shared library's ABI is fenced: libglissando.so exports only names
# that include/glissando/ declares, every one gls_-prefixed, and every
# declared function is there. Checked with the compiler, not with the
# list the build made (tools/abi_map.sh):
#   1. nm lists the exports; each must start with gls_ and compile as a
#      name the public headers declare (sizeof &name in a C file that
#      includes them: an undeclared name does not compile);
#   2. a program taking the address of every name of the build's export
#      list (tools/abi_map.sh) links against the shared library alone (not
#      the archive), and nm lists each;
#   3. the check has teeth: a private function of the archive
#      (gls__invert_simulate, the inversion's forward run) is not
#      exported, and an undeclared name fails step 1's compile.
#
#     tests/test_abi.sh GLISSANDO BUILD_DIR SOURCE_DIR CC [CFLAGS]
set -euo pipefail
build=$2 src=$3 cc=$4 cflags=${5:-}
so=$build/libglissando.so
command -v nm >/dev/null || { echo "SKIP: no nm (binutils)"; exit 77; }
[ -f "$so" ] || { echo "FAIL: no $so"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }

nm -D --defined-only "$so" | awk '{print $3}' | sed 's/@.*//' |
  grep -v '^GLISSANDO_' | sort -u >"$tmp/exported"
n=$(wc -l <"$tmp/exported")
[ "$n" -gt 100 ] || bad "only $n exported names in $so"
if grep -v '^gls_' "$tmp/exported" >"$tmp/unprefixed"; then
  bad "exported without the gls_ prefix: $(tr '\n' ' ' <"$tmp/unprefixed")"
fi

# 1. Each export is declared by the public headers.
declared_c() {
  echo '#include "glissando/glissando.h"'
  echo '#include "glissando/io.h"'
  echo 'int main(void) {'
  while read -r name; do echo "    (void)sizeof(&$name);"; done <"$1"
  echo '    return 0;'
  echo '}'
}
declared_c "$tmp/exported" >"$tmp/declared.c"
if ! "$cc" -std=c11 -fsyntax-only -I "$src/include" "$tmp/declared.c" 2>"$tmp/cc.err"; then
  bad "exported but not declared in include/glissando/: $(grep -oE "[a-z_0-9]+[’'] undeclared|undeclared identifier '[a-z_0-9]+" "$tmp/cc.err" | grep -oE '[a-z_0-9]{3,}' | grep -v '^undeclared$\|^identifier$' | sort -u | tr '\n' ' ')"
fi
[ "$fail" -ne 0 ] || echo "ok   1: $n exports, all gls_, all declared in include/glissando/"

# 2. Every declared function and object is exported: the build's list of
# them (tools/abi_map.sh, made from the headers) links from the shared
# library alone.
map=$build/glissando.map
[ -f "$map" ] || bad "no export list $map"
grep -oE '^    gls_[a-z0-9_]+;' "$map" | grep -oE 'gls_[a-z0-9_]+' | sort -u >"$tmp/want"
[ "$(wc -l <"$tmp/want")" -gt 100 ] || bad "only $(wc -l <"$tmp/want") names in $map"
{
  echo '#include <stdio.h>'
  echo '#include "glissando/glissando.h"'
  echo '#include "glissando/io.h"'
  echo 'int main(void) {'
  echo '    const void *volatile sink;'
  while read -r name; do echo "    sink = (const void *)(size_t)&$name;"; done <"$tmp/want"
  echo '    (void)sink;'
  echo '    return 0;'
  echo '}'
} >"$tmp/uses.c"
# shellcheck disable=SC2086
if ! "$cc" -std=c11 -w $cflags -I "$src/include" -o "$tmp/uses" "$tmp/uses.c" \
     -L "$build" -Wl,-rpath,"$build" -l:libglissando.so 2>"$tmp/ld.err"; then
  bad "declared but not exported: $(grep -oE "undefined reference to \`[a-z_0-9]+'" "$tmp/ld.err" | sort -u | tr '\n' ' ')$(grep -v 'undefined reference' "$tmp/ld.err" | head -n 2)"
fi
m=$(wc -l <"$tmp/want")
missing=$(comm -23 "$tmp/want" "$tmp/exported" | tr '\n' ' ')
[ -z "$missing" ] || bad "declared, not in nm's list: $missing"
f2=$fail
[ "$f2" -ne 0 ] || echo "ok   2: $m declared names, every one exported"

# 3. Teeth.
nm --defined-only "$build/libglissando.a" >"$tmp/archive" 2>/dev/null || true
if grep -q ' T gls__invert_simulate$' "$tmp/archive"; then
  grep -qx 'gls__invert_simulate' "$tmp/exported" &&
    bad "the private gls__invert_simulate is exported"
else
  bad "the archive lacks gls__invert_simulate: the teeth check has nothing to bite"
fi
echo gls__invert_simulate >"$tmp/private"
declared_c "$tmp/private" >"$tmp/private.c"
"$cc" -std=c11 -fsyntax-only -I "$src/include" "$tmp/private.c" 2>/dev/null &&
  bad "an undeclared name compiled in step 1's check: it cannot fail"
echo "ok   3: a private function is neither exported nor passes the declaration check"
exit $fail
