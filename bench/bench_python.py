#!/usr/bin/env python3
"""What the Python package adds to an inversion: inside glissando.invert()
of the bundled recording, the time in the library's calls (the trajectory
read and gls_invert_traj) against the whole call, and, side by side, the
library's own calls for the same work made directly through ctypes.
Prints them and the overhead; a benchmark, never a test.

    PYTHONPATH=build/python python3 bench/bench_python.py [REPEATS]

The inversion itself is the same C code either way; what differs is the
package's own work: the options, the result's columns copied into NumPy
arrays (per frame and per sample), the flags' words and the summary JSON.
"""
import ctypes
import os
import statistics
import sys
import time

import glissando
from glissando import _lib

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "examples", "pitch_raise.csv")


def library_call(path):
    """The C calls `glissando invert` makes, with no Python result."""
    lib = _lib.lib
    d = _lib.diag()
    traj = ctypes.POINTER(_lib.Traj)()
    _lib.check(lib.gls_traj_read(path.encode(), ctypes.byref(traj),
                                 ctypes.byref(d)), d)
    o = lib.gls_invert_default_options()
    sp = lib.gls_signal_default_options()
    sp.hop_s = 0.0
    res = ctypes.POINTER(_lib.InvertResult)()
    fitted, stage = ctypes.c_int(), ctypes.c_int()
    st = lib.gls_invert_traj(traj, -1, ctypes.byref(o), ctypes.byref(sp),
                             ctypes.byref(res), ctypes.byref(fitted),
                             ctypes.byref(stage), ctypes.byref(d))
    _lib.check(st, d)
    lib.gls_invert_result_free(res)
    lib.gls_traj_free(traj)


def interleaved(fs, repeats):
    """Each function's times over repeats rounds, run in turn within each
    round, so that a change in the machine's load falls on both."""
    times = [[] for _ in fs]
    for _ in range(repeats):
        for i, f in enumerate(fs):
            t0 = time.perf_counter()
            f()
            times[i].append(time.perf_counter() - t0)
    return [(min(t), statistics.median(t)) for t in times]


class _Timed:
    """The library, with the time spent in its read and inversion calls
    summed (the package calls them through glissando.lib)."""

    def __init__(self, real, names):
        self.real, self.names, self.spent = real, names, 0.0

    def __getattr__(self, name):
        f = getattr(self.real, name)
        if name not in self.names:
            return f

        def timed(*args):
            t0 = time.perf_counter()
            try:
                return f(*args)
            finally:
                self.spent += time.perf_counter() - t0
        return timed


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    library_call(EXAMPLE)  # warm the caches and FFTW's planner
    glissando.invert(EXAMPLE)
    print("invert of examples/pitch_raise.csv, %d runs each (library: %s)"
          % (repeats, glissando.library_path))
    # 1. Inside each glissando.invert() call: the time in the library's
    # calls against the whole call; what is left is the package's.
    timed = _Timed(_lib.lib, ("gls_traj_read", "gls_invert_traj"))
    glissando.lib = timed
    inside, whole = [], []
    for _ in range(repeats):
        timed.spent = 0.0
        t0 = time.perf_counter()
        glissando.invert(EXAMPLE)
        whole.append(time.perf_counter() - t0)
        inside.append(timed.spent)
    glissando.lib = _lib.lib
    extra = [w - i for w, i in zip(whole, inside)]
    med_lib = statistics.median(inside)
    print("  within glissando.invert(): library calls median %.1f ms, the "
          "package's own work median %.2f ms (min %.2f ms)"
          % (1e3 * med_lib, 1e3 * statistics.median(extra), 1e3 * min(extra)))
    print("  overhead: %+.1f %% of the library call (median); the aim is at "
          "most 10 %%" % (100 * statistics.median(extra) / med_lib))
    # 2. The two side by side, in turn (load on a shared machine moves
    # both; the numbers above are the steadier).
    (lib_min, lib_med), (py_min, py_med) = interleaved(
        [lambda: library_call(EXAMPLE), lambda: glissando.invert(EXAMPLE)],
        repeats)
    print("  side by side: library calls alone (ctypes, no result object) "
          "min %.1f ms, median %.1f ms; glissando.invert() min %.1f ms, "
          "median %.1f ms" % (1e3 * lib_min, 1e3 * lib_med, 1e3 * py_min,
                              1e3 * py_med))


if __name__ == "__main__":
    main()
