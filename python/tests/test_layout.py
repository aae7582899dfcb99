"""The ctypes mirrors of the C structures (glissando/_lib.py) against the
compiler's layout: a C program printing sizeof and offsetof of every field
is generated from the mirrors, compiled against include/ and compared, so
that a field added in C without its mirror fails here, not in a user's
program."""
import ctypes
import os
import shutil
import subprocess

import pytest

import glissando._lib as L
from conftest import SOURCE


def test_every_structure_matches_the_header(tmp_path):
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if not cc:
        pytest.skip("no C compiler")
    include = os.path.join(SOURCE, "include")
    lines = ["#include <stddef.h>", "#include <stdio.h>",
             "#include <glissando/glissando.h>", "int main(void) {"]
    for s in L.STRUCTURES:
        c = s._c_name_
        lines.append('printf("%s %%zu\\n", sizeof(%s));' % (c, c))
        for name, _ in s._fields_:
            lines.append('printf("%s.%s %%zu\\n", offsetof(%s, %s));'
                         % (c, name, c, name))
    lines.append("return 0; }")
    src = tmp_path / "layout.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "layout"
    subprocess.run([cc, "-std=c11", "-I", include, "-o", str(exe), str(src)],
                   check=True, capture_output=True)
    got = dict(l.split() for l in subprocess.run(
        [str(exe)], check=True, capture_output=True, text=True).stdout.split("\n") if l)
    wrong = []
    for s in L.STRUCTURES:
        c = s._c_name_
        if int(got[c]) != ctypes.sizeof(s):
            wrong.append("sizeof(%s): C %s, ctypes %d" % (c, got[c], ctypes.sizeof(s)))
        for name, _ in s._fields_:
            off = getattr(s, name).offset
            if int(got[c + "." + name]) != off:
                wrong.append("%s.%s: C offset %s, ctypes %d"
                             % (c, name, got[c + "." + name], off))
    assert not wrong, "\n".join(wrong)


def test_constants_match_the_library():
    import glissando
    # GLS_PARAMS_COLUMNS and GLS_MEASURE_COUNT: the last names exist, the
    # next do not.
    assert L.lib.gls_params_column_name(L.PARAMS_COLUMNS - 1) is not None
    assert L.lib.gls_params_column_name(L.PARAMS_COLUMNS) is None
    assert L.lib.gls_measures_name(L.MEASURE_COUNT - 1) is not None
    assert L.lib.gls_measures_name(L.MEASURE_COUNT) is None
    assert glissando.PA_PER_CMH2O == 98.0665
    assert L.CARRIED_KEYS == ["mm_per_px", "mm_per_px_source", "fps_source",
                              "left_side", "segmentation"]


def test_column_ids_match_the_header(tmp_path):
    """The package names columns by their ids (COLUMN_*, MEASURE_*): each
    is the C enum's value, and the library names it."""
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if not cc:
        pytest.skip("no C compiler")
    consts = sorted(k for k in dir(L) if k.startswith(("COLUMN_", "MEASURE_"))
                    and k != "MEASURE_COUNT")
    include = os.path.join(SOURCE, "include")
    lines = ["#include <stdio.h>", "#include <glissando/glissando.h>",
             "int main(void) {"]
    lines += ['printf("%s %%d\\n", (int)GLS_%s);' % (k, k) for k in consts]
    lines.append("return 0; }")
    src = tmp_path / "ids.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "ids"
    subprocess.run([cc, "-std=c11", "-I", include, "-o", str(exe), str(src)],
                   check=True, capture_output=True)
    got = dict(l.split() for l in subprocess.run(
        [str(exe)], check=True, capture_output=True, text=True).stdout.split("\n") if l)
    wrong = ["%s: C %s, Python %d" % (k, got[k], getattr(L, k))
             for k in consts if int(got[k]) != getattr(L, k)]
    assert not wrong, "\n".join(wrong)
    assert L.column(L.COLUMN_TIME_S) == "time_s"
    assert L.column(L.COLUMN_LEFT_PX) == "left_px"
    assert L.lib.gls_column_name(L.COLUMN_COUNT) is None

