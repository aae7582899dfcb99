"""The ctypes signatures of the package (glissando/_lib.py, PROTOTYPES)
against the prototypes of include/glissando/: the headers go through the
C compiler's preprocessor, each function's return and parameter types are
read off its prototype and compared with the ctypes types, so that a
parameter added, removed or retyped in C without its mirror fails here,
not as a wrong number in a user's program (ctypes itself checks nothing).

What is compared: the base type and the number of '*' of each parameter
and of the result, qualifiers (const) and parameter names aside. c_void_p
stands for any pointer (the package passes handles and callbacks as
opaque pointers) and POINTER(c_void_p) for any pointer to a pointer; enum
types are int."""
import ctypes
import os
import re
import shutil
import subprocess

import pytest

import glissando._lib as L
from conftest import SOURCE

QUALIFIERS = {"const", "volatile", "restrict", "struct", "enum", "extern",
              "static", "inline"}
# Names that are types, so that a parameter's last word is its name only
# when it is none of these.
BUILTIN_TYPES = {"void", "char", "short", "int", "long", "unsigned", "signed",
                 "float", "double", "size_t", "uint8_t", "uint16_t",
                 "uint32_t", "uint64_t", "int64_t", "int32_t", "FILE",
                 "_Bool", "bool", "cJSON"}


def preprocessed():
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if not cc:
        pytest.skip("no C compiler")
    include = os.path.join(SOURCE, "include")
    out = subprocess.run(
        [cc, "-E", "-P", "-I", include,
         os.path.join(include, "glissando", "glissando.h"),
         os.path.join(include, "glissando", "io.h")],
        check=True, capture_output=True, text=True).stdout
    return " ".join(out.split())


def split_top(text):
    """text split at the commas outside parentheses."""
    parts, depth, cur = [], 0, ""
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    return [p.strip() for p in parts if p.strip()]


def c_type(decl, enums, named):
    """(base, stars) of a declaration: a return type (named False) or a
    parameter with or without its name. A function pointer is ('fn', 1)."""
    if "(" in decl:
        return ("fn", 1)
    stars = decl.count("*") + decl.count("[")
    words = [w for w in re.findall(r"[A-Za-z_][A-Za-z0-9_]*", decl)
             if w not in QUALIFIERS]
    if named and len(words) > 1 and words[-1] not in BUILTIN_TYPES and \
            not words[-1].startswith("gls_"):
        words = words[:-1]
    base = " ".join(words)
    base = {"unsigned": "unsigned int", "long unsigned int": "unsigned long",
            "unsigned long int": "unsigned long"}.get(base, base)
    if base in enums:
        base = "int"
    return (base, stars)


def prototypes(text):
    """name -> (result, [parameters]) of every gls_ function declared."""
    enums = set(re.findall(r"typedef enum[^{;]*\{[^}]*\}\s*(\w+)\s*;", text))
    found = {}
    for m in re.finditer(r"([^;{}]*?)\b(gls_\w+)\s*\(([^*])", text):
        ret, name = m.group(1), m.group(2)
        if "typedef" in ret or "=" in ret or not ret.strip():
            continue
        # The parameter list: from the "(" to its matching ")".
        i, depth = m.start(3) - 1, 0
        for j in range(i, len(text)):
            depth += {"(": 1, ")": -1}.get(text[j], 0)
            if depth == 0:
                break
        params = text[i + 1:j]
        if text[j + 1:].lstrip()[:1] not in (";", "_"):  # a definition
            continue
        args = [] if params.strip() == "void" else \
            [c_type(p, enums, True) for p in split_top(params)]
        found[name] = (c_type(ret, enums, False), args)
    return found


CTYPES = {ctypes.c_int: ("int", 0), ctypes.c_uint: ("unsigned int", 0),
          ctypes.c_ulong: ("unsigned long", 0),
          ctypes.c_ulonglong: ("unsigned long long", 0),
          ctypes.c_double: ("double", 0), ctypes.c_size_t: ("size_t", 0),
          ctypes.c_char_p: ("char", 1), ctypes.c_ubyte: ("uint8_t", 0)}


def py_type(t):
    """(base, stars) of a ctypes type; base None: any (c_void_p)."""
    if t is None:
        return ("void", 0)
    if t is ctypes.c_void_p:
        return (None, 1)
    if t in CTYPES:
        return CTYPES[t]
    if hasattr(t, "_c_name_"):
        return (t._c_name_, 0)
    if hasattr(t, "_type_") and issubclass(t, ctypes._Pointer):
        base, stars = py_type(t._type_)
        return (base, stars + 1)
    raise AssertionError("no C counterpart known for ctypes type %r" % (t,))


def same(py, c):
    base, stars = py
    if base is None:  # c_void_p: any pointer of at least that depth
        return c[1] >= stars
    if c == ("fn", 1):
        return False
    if base == "size_t" and c[0] in ("size_t", "unsigned long"):
        return stars == c[1]
    return (base, stars) == c or (base == "char" and c[0] == "char" and stars == c[1])


def test_every_prototype_matches_the_header():
    found = prototypes(preprocessed())
    wrong = []
    for name, res, args in L.PROTOTYPES:
        if name not in found:
            wrong.append("%s: not declared in include/glissando/" % name)
            continue
        cres, cargs = found[name]
        if not same(py_type(res), cres):
            wrong.append("%s: returns %s in C, %s in ctypes" % (name, cres, py_type(res)))
        if len(cargs) != len(args):
            wrong.append("%s: %d parameters in C, %d in ctypes" % (name, len(cargs), len(args)))
            continue
        for k, (a, ca) in enumerate(zip(args, cargs)):
            if not same(py_type(a), ca):
                wrong.append("%s: parameter %d is %s in C, %s in ctypes"
                             % (name, k + 1, ca, py_type(a)))
    assert not wrong, "\n".join(wrong)


def test_the_check_has_teeth():
    """A mirror with a parameter too few, or a double for a size_t, is
    caught (the comparison above can fail)."""
    found = prototypes(preprocessed())
    assert len(found) > 200
    cres, cargs = found["gls_camera_apply"]
    assert cres == ("int", 0)  # gls_status
    assert [ca[0] for ca in cargs] == ["double", "size_t", "double", "double",
                                       "unsigned long"]
    assert cargs[0][1] == 1
    assert not same(py_type(ctypes.c_double), cargs[1])
    assert not same(py_type(ctypes.POINTER(ctypes.c_double)), cargs[2])
    assert same(py_type(ctypes.c_void_p), found["gls_traj_free"][1][0])
