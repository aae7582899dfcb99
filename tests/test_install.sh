#!/usr/bin/env bash
# `cmake --install` into a temporary prefix: the program, the shared
# library with its SONAME, the headers, glissando.pc, the CMake package,
# the man pages and the Python package where GNUInstallDirs puts them; a
# C program outside the tree (tests/install/f0_check.c) built through
# `pkg-config --cflags --libs glissando` and through find_package(glissando)
# runs against the installed library and gives the standard set's f0 as
# the installed program does (simulate, then analyze: the mean f0 of the
# voiced frames) and as SPEC says (135.8 Hz, within 0.3 %); examples/c's
# program built by its own line, and in a fresh root's /usr/local without
# an rpath (the install runs ldconfig there).
bin="$1" build="$2" src="$3" cc="${4:-cc}" cflags="${5:-}"
. "$(dirname "$0")/lib.sh"

prefix="$tmp/prefix"
if cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1; then
  ok "cmake --install --prefix $prefix"
else
  bad "cmake --install: $(tail -3 "$tmp/install.log")"
  finish
fi
libdir=$(sed -n 's/^libdir=${prefix}\///p' "$build/glissando.pc")
check "the program is installed" test -x "$prefix/bin/glissando"
check "the headers are installed" test -f "$prefix/include/glissando/glissando.h"
check "glissando.pc is installed" test -f "$prefix/$libdir/pkgconfig/glissando.pc"
check "the CMake package is installed" test -f "$prefix/$libdir/cmake/glissando/glissandoConfig.cmake" \
  -a -f "$prefix/$libdir/cmake/glissando/glissandoConfigVersion.cmake" \
  -a -f "$prefix/$libdir/cmake/glissando/glissandoTargets.cmake"
check "glissando.1 and a page per command are installed" test -f "$prefix/share/man/man1/glissando.1" \
  -a "$(ls "$prefix"/share/man/man1/glissando-*.1 | wc -l)" -eq "$("$bin" help --commands | wc -l)"
check "the Python package is installed" sh -c "ls '$prefix'/lib/python3*/*-packages/glissando/__init__.py >/dev/null"
check "no static archive is installed" test -z "$(find "$prefix" -name '*.a')"
so=$(ls "$prefix/$libdir"/libglissando.so.*.*.* 2>/dev/null | head -1)
if [ -n "$so" ] && command -v readelf >/dev/null; then
  soname=$(readelf -d "$so" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
  version=$("$bin" --version | sed 's/^glissando //')
  check "SONAME $soname: the version's ${version%.*}, a link of that name beside it" \
    test "$soname" = "libglissando.so.${version%.*}" -a -L "$prefix/$libdir/$soname" \
    -a -L "$prefix/$libdir/libglissando.so"
else
  bad "no versioned libglissando.so.X.Y.Z in $prefix/$libdir (or no readelf)"
fi

# The C program, through pkg-config against the installed prefix only.
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
flags=$(pkg-config --cflags --libs glissando 2>"$tmp/err")
check "pkg-config --cflags --libs glissando: $flags" test -n "$flags"
# shellcheck disable=SC2086
if "$cc" -std=c11 -Wall -Wextra -Werror $cflags -o "$tmp/f0_check" "$src/tests/install/f0_check.c" \
     $flags -lm -Wl,-rpath,"$prefix/$libdir" 2>"$tmp/err"; then
  ok "f0_check builds through pkg-config"
else
  bad "f0_check does not build: $(cat "$tmp/err")"
fi
check "f0_check loads the installed library" sh -c \
  "ldd '$tmp/f0_check' | grep -q '$prefix/$libdir/libglissando.so'"
lib_f0=$("$tmp/f0_check" 2>"$tmp/err") || bad "f0_check: $(cat "$tmp/err")"

# The installed program on the same parameter set.
"$prefix/bin/glissando" simulate --duration 0.5 --fs 20000 --q 1 --ps 8 \
  -o "$tmp/std.csv" 2>"$tmp/err" || bad "simulate: $(cat "$tmp/err")"
"$prefix/bin/glissando" analyze "$tmp/std.csv" -o "$tmp/frames.csv" 2>"$tmp/err" \
  || bad "analyze: $(cat "$tmp/err")"
cli_f0=$(awk -F, '/^#/ { next } $1 == "time_s" { for (i = 1; i <= NF; i++) if ($i == "f0_left_hz") c = i; next }
  c && $c != "nan" { s += $c; n++ } END { if (n) printf "%.6f\n", s / n }' "$tmp/frames.csv")
echo "f0 of the standard set: library through pkg-config $lib_f0 Hz, CLI $cli_f0 Hz"
# The CLI's trajectory is written to 1 nm (6 decimals in mm); what that
# changes in f0 is far below 1e-5.
if awk -v a="$lib_f0" -v b="$cli_f0" 'BEGIN { exit !(a > 0 && b > 0 && (a - b) / b < 1e-5 && (b - a) / b < 1e-5) }'; then
  ok "the library's f0 is the CLI's (within 1e-5)"
else
  bad "the library's f0 $lib_f0 Hz differs from the CLI's $cli_f0 Hz"
fi
check "f0 $lib_f0 Hz is SPEC's 135.8 Hz within 0.3 %" \
  awk -v a="$lib_f0" 'BEGIN { exit !(a > 135.8 * 0.997 && a < 135.8 * 1.003) }'

# The same program through the CMake package.
if cmake -S "$src/tests/install" -B "$tmp/pkg" -DCMAKE_PREFIX_PATH="$prefix" \
     -DCMAKE_C_COMPILER="$cc" -DCMAKE_C_FLAGS="$cflags" \
     -DCMAKE_EXE_LINKER_FLAGS="$cflags" \
     -DCMAKE_BUILD_RPATH="$prefix/$libdir" >"$tmp/cmake.log" 2>&1 &&
   cmake --build "$tmp/pkg" >>"$tmp/cmake.log" 2>&1; then
  cmake_f0=$("$tmp/pkg/f0_check")
  check "find_package(glissando): the same f0 ($cmake_f0 Hz)" test "$cmake_f0" = "$lib_f0"
else
  bad "find_package(glissando): $(tail -5 "$tmp/cmake.log")"
fi

# examples/c/glide.c, the README's first program, built by its own line
# against the installed prefix.
# shellcheck disable=SC2086
if (cd "$src/examples/c" && "$cc" $cflags glide.c $(pkg-config --cflags --libs glissando) \
      -Wl,-rpath,"$prefix/$libdir" -o "$tmp/glide") 2>"$tmp/err" &&
   "$tmp/glide" >"$tmp/glide.out" 2>"$tmp/err"; then
  ok "examples/c/glide.c builds by its line and runs: $(cat "$tmp/glide.out")"
else
  bad "examples/c/glide.c: $(head -c 400 "$tmp/err")"
fi

# A fresh root: the Debian libraries the program needs and the machine's
# linker configuration, glissando installed into its /usr/local with
# DESTDIR, then examples/c/glide built without an rpath must start there
# (the install ran ldconfig for that root).
root="$tmp/root"
mkdir -p "$root/etc"
cp -r /etc/ld.so.conf /etc/ld.so.conf.d "$root/etc/" 2>/dev/null
if [ -n "$cflags" ]; then
  echo "skip the fresh root: a sanitizer build's program needs the sanitizer runtime there too (the plain build runs it)"
  skipped=$((skipped + 1))
elif ! DESTDIR="$root" cmake --install "$build" --prefix /usr/local >"$tmp/root.log" 2>&1; then
  bad "DESTDIR=$root cmake --install --prefix /usr/local: $(tail -3 "$tmp/root.log")"
else
  rlib=$(sed -n 's/^libdir=${prefix}\///p' "$root/usr/local/$libdir/pkgconfig/glissando.pc")
  rlib=${rlib:-$libdir}
  # shellcheck disable=SC2086
  (cd "$src/examples/c" && "$cc" glide.c \
     $(PKG_CONFIG_PATH="$root/usr/local/$rlib/pkgconfig" pkg-config --cflags --libs glissando) \
     -o "$root/usr/local/bin/glide") 2>"$tmp/err" || bad "glide in the fresh root: $(cat "$tmp/err")"
  # The Debian libraries libglissando and glide need (ldd resolves them on
  # this machine), copied to the same places, and the loader.
  for f in $( (ldd "$root/usr/local/$rlib/libglissando.so"; ldd "$root/usr/local/bin/glide") |
              sed -n 's/.*=> \(\/[^ ]*\) .*/\1/p; s/^[[:space:]]*\(\/[^ ]*\) (.*/\1/p' | sort -u); do
    case "$f" in "$root"/*) continue ;; esac
    mkdir -p "$root$(dirname "$f")" && cp -L "$f" "$root$f"
  done
  if chroot "$root" /usr/local/bin/glide >"$tmp/glide.out" 2>"$tmp/err"; then
    ok "installed to /usr/local of a fresh root, glide starts there without an rpath: $(cat "$tmp/glide.out")"
  elif grep -q "Operation not permitted" "$tmp/err"; then
    echo "skip the fresh root: chroot is not permitted here ($(cat "$tmp/err"))"
    skipped=$((skipped + 1))
  else
    bad "glide in the fresh root does not start: $(head -c 300 "$tmp/err")"
  fi
  # Without the cache that the install made, it would not.
  rm -f "$root/etc/ld.so.cache"
  chroot "$root" /usr/local/bin/glide >/dev/null 2>"$tmp/err" &&
    bad "glide started without the linker's cache (the check above proves nothing)" ||
    ok "without the install's ldconfig it would not start: $(head -c 160 "$tmp/err")"
fi
finish
