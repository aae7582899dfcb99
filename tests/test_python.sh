#!/usr/bin/env bash
# The Python package's tests (python/tests, pytest) against the build tree
# (MODE build: PYTHONPATH=build/python) or against a temporary prefix that
# `cmake --install` filled (MODE installed: PYTHONPATH=PREFIX/lib/python3.X/
# dist-packages, nothing of the build tree on the path), after a plain
# `python3 -c "import glissando; ..."` in the same place. Skips (77) when
# the Python has no NumPy or pytest (bash scripts/install-deps.sh).
# Usage: test_python.sh GLISSANDO PYTHON BUILD SOURCE MODE (build or
# installed; MODE:sanitized skips: see below)
bin="$1" python="$2" build="$3" src="$4" mode="$5"
. "$(dirname "$0")/lib.sh"

case "$mode" in *:sanitized)
  echo "skip: a sanitizer build's libglissando.so needs the sanitizer runtime loaded first, which an uninstrumented python cannot do (the plain build runs these tests)"
  exit 77 ;;
esac
if [ -z "$python" ] || ! "$python" -c "import numpy, pytest" 2>/dev/null; then
  echo "skip: $python lacks numpy or pytest (python3-numpy, python3-pytest: bash scripts/install-deps.sh)"
  exit 77
fi
if [ "$mode" = installed ]; then
  prefix="$tmp/prefix"
  cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 \
    || { bad "cmake --install: $(tail -3 "$tmp/install.log")"; finish; }
  pypath=$(ls -d "$prefix"/lib/python3*/*-packages | head -1)
  export GLISSANDO_EXPECT_PREFIX="$prefix"
else
  pypath="$build/python"
  export GLISSANDO_EXPECT_PREFIX="$build"
fi
export PYTHONPATH="$pypath" GLISSANDO_CLI="$bin" GLISSANDO_SOURCE_DIR="$src"
unset GLISSANDO_LIBRARY
cd "$tmp" || exit 1
if out=$("$python" -c "import glissando; r = glissando.simulate(duration=0.5, fs=20000, q=1.0, ps=8.0); print(glissando.__file__, glissando.library_path, r.left_mm.max())" 2>&1); then
  ok "python3 -c 'import glissando; ...' ($mode): $out"
else
  bad "python3 -c 'import glissando' ($mode): $out"
fi
case "$out" in "$GLISSANDO_EXPECT_PREFIX"*) ok "the $mode package and library are the ones imported" ;;
  *) bad "imported from elsewhere: $out" ;; esac
if "$python" -m pytest -q -p no:cacheprovider "$src/python/tests" >"$tmp/pytest.log" 2>&1; then
  ok "pytest ($mode): $(tail -1 "$tmp/pytest.log")"
else
  cat "$tmp/pytest.log"
  bad "pytest ($mode)"
fi
finish
