"""glissando from Python: the vocal-fold two-mass model, its inversion from
high-speed glottography, and the tools around it, over the C library
libglissando (through ctypes; docs/python.md says why).

The calls mirror the program's subcommands and their options::

    import glissando
    r = glissando.simulate(duration=0.5, fs=20000, q=1.0, ps=8.0)
    r.left_mm, r['time_s'], r.meta['fs_hz']
    a = glissando.analyze(r)                 # f0 contour, envelope, cycles
    p = glissando.invert("examples/pitch_raise.csv")   # or invert(r)
    p.Q, p.ps_cmH2O, p.time_s, p.summary['correlation'], p.fit.model_mm

Every result is a Record: a read-only mapping of column name to a NumPy
array (the names and units of the CSV file the program writes), whose
columns are also attributes, with the file's metadata in .meta. Units are
those of the files: s, Hz, mm, mm^2, cm H2O, g, N/m. Failures raise
glissando.Error with the library's message (and file, line, column where
they apply).
"""
import json
import math
import os
import sys
import warnings
from collections.abc import Mapping
from ctypes import pointer as ctypes_pointer
from ctypes import (POINTER, byref, c_char_p, c_double, c_int, c_size_t,
                    c_void_p, cast, sizeof, string_at, create_string_buffer)

try:
    import numpy as np
except ImportError as _e:
    _why = ("glissando: the Python package needs NumPy, which %s lacks (%s): "
            "install python3-numpy (Debian: apt-get install python3-numpy, "
            "or bash scripts/install-deps.sh) or pip install numpy"
            % (sys.executable or "this python", _e))
    if hasattr(sys, "ps1") or sys.flags.interactive:
        raise ImportError(_why) from None
    # A script: one clear line on stderr and exit status 1, not a
    # traceback of the import.
    raise SystemExit(_why) from None

from . import _lib
from ._lib import Error, lib


class Warning(UserWarning):  # noqa: A001 (glissando.Warning, as the docs say)
    """What the program says as 'glissando: warning: ...' on stderr, said
    through warnings.warn with the same words: the result is written (here:
    returned), and what it rests on is doubtful."""


def _warn(message, depth=1):
    """Warns at the caller's line: depth is the number of the package's
    own calls between it and _warn (1: the public call itself)."""
    warnings.warn(message, Warning, stacklevel=2 + depth)


__all__ = ["Error", "Warning", "Record", "InvertResult", "simulate", "analyze",
           "invert", "extract", "measure", "read_csv", "read_trajectory",
           "write_trajectory", "read_params", "write_params", "methods",
           "library_path", "PA_PER_CMH2O", "report", "run", "Outcome"]

library_path = _lib.library_path
try:
    from ._config import VERSION as __version__
except ImportError:  # the source tree without a build
    __version__ = "unknown"

#: Pa per cm H2O (GLS_PA_PER_CMH2O, glissando/model.h).
PA_PER_CMH2O = 98.0665

_EINVAL, _ERANGE, _EFORMAT, _ENODATA = -1, -3, -5, -8
_SIDES = ("left", "right")
_col = _lib.column
# The columns by the library's names (glissando/columns.h): time, and per
# side the distances in mm and in px.
_TIME = _col(_lib.COLUMN_TIME_S)
_SIDE_MM = (_col(_lib.COLUMN_LEFT_MM), _col(_lib.COLUMN_RIGHT_MM))
_SIDE_PX = (_col(_lib.COLUMN_LEFT_PX), _col(_lib.COLUMN_RIGHT_PX))


class Record(Mapping):
    """Columns of equal length (NumPy arrays) by name, readable as a mapping
    (r['left_mm']) and by attribute (r.left_mm), with metadata in .meta
    (a dict of the file's '# key=value' lines, or what the call reports)."""

    def __init__(self, columns, meta=None):
        object.__setattr__(self, "_columns", dict(columns))
        object.__setattr__(self, "meta", dict(meta or {}))

    def __getitem__(self, name):
        return self._columns[name]

    def __iter__(self):
        return iter(self._columns)

    def __len__(self):
        return len(self._columns)

    def __getattr__(self, name):
        try:
            return self._columns[name]
        except KeyError:
            raise AttributeError(
                "%s has no column %r (columns: %s)"
                % (type(self).__name__, name, ", ".join(self._columns)))

    def __dir__(self):
        return list(super().__dir__()) + list(self._columns)

    def __repr__(self):
        n = len(next(iter(self._columns.values()))) if self._columns else 0
        return "<%s: %d rows, columns %s>" % (type(self).__name__, n,
                                               ", ".join(self._columns))


# ---- helpers -------------------------------------------------------------


def _b(s):
    return None if s is None else os.fsencode(s) if isinstance(
        s, (os.PathLike, bytes)) else str(s).encode()


def _s(b):
    return b.decode("utf-8", "replace") if b is not None else None


def _fail(status, message):
    raise Error(message, status)


def _vector(x, name, n=None):
    """x as a C-contiguous 1-D float64 array (a copy where needed)."""
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        _fail(_EINVAL, "%s: not an array of numbers (%s)" % (name, e))
    if a.ndim != 1:
        _fail(_EINVAL, "%s: a 1-D array is needed, got shape %s"
              % (name, a.shape))
    if n is not None and a.shape[0] != n:
        _fail(_EINVAL, "%s: %d values, but %d are needed (as many as "
              "time_s)" % (name, a.shape[0], n))
    return a


def _ptr(a):
    return a.ctypes.data_as(_lib.DP)


def _copy(p, n):
    """n doubles at p as a new array (NaN for a NULL pointer)."""
    if not p or n == 0:
        return np.full(n, np.nan)
    return np.ctypeslib.as_array(p, shape=(n,)).copy()


def _is_path(x):
    return isinstance(x, (str, bytes, os.PathLike))


def _pair(v, name):
    """A number or (A, B) or 'A:B' (the program's --q A[:B])."""
    if isinstance(v, str):
        parts = v.split(":")
        if len(parts) > 2:
            _fail(_EINVAL, "%s takes A or A:B, got '%s'" % (name, v))
        v = [float(p) for p in parts]
    if np.ndim(v) == 0:
        return float(v), float(v)
    v = list(v)
    if len(v) == 1:
        return float(v[0]), float(v[0])
    if len(v) != 2:
        _fail(_EINVAL, "%s takes a number or a pair (start, end), got %d "
              "values" % (name, len(v)))
    return float(v[0]), float(v[1])


# What a trajectory in pixels needs, in this package's words (the program
# says the same with extract's --mm-per-px).
_PIXELS = ("the distances are in pixels (left_px, right_px), and the model "
           "needs mm: call extract again with mm_per_px=X, the mm per pixel "
           "of the video (from a ruler, grid or laser projection in view)")


class _Traj:
    """A gls_traj for one call: read from a path (checked by the reader) or
    made from a Record or mapping with time_s and left_mm and/or right_mm
    (checked by gls_traj_check). Frees itself on close()."""

    def __init__(self, x):
        self.ptr = POINTER(_lib.Traj)()
        self.source = None
        d = _lib.diag()
        if _is_path(x):
            self.source = os.fsdecode(x)
            head = _header(x)
            if (not any(c in head for c in _SIDE_MM)
                    and any(c in head for c in _SIDE_PX)):
                _fail(_EFORMAT, "%s: %s" % (self.source, _PIXELS))
            _lib.check(lib.gls_traj_read(_b(x), byref(self.ptr), byref(d)), d)
            return
        if not isinstance(x, Mapping):
            _fail(_EINVAL, "a trajectory is a path or a mapping with "
                  "time_s and left_mm and/or right_mm, not %s"
                  % type(x).__name__)
        meta = dict(getattr(x, "meta", {}) or {})
        mm = dict(zip(_SIDES, _SIDE_MM))
        sides = [s for s in _SIDES if mm[s] in x]
        if not sides and any(c in x for c in _SIDE_PX):
            _fail(_EFORMAT, _PIXELS)
        if not sides:
            _fail(_EINVAL, "no %s or %s: at least one side's distance (mm) "
                  "is needed" % _SIDE_MM)
        side = {s: _vector(x[mm[s]], mm[s]) for s in sides}
        n = len(side[sides[0]])
        t = _vector(x[_TIME], _TIME, n) if _TIME in x else None
        for s in sides:
            _vector(side[s], mm[s], n)
        fs = meta.get("fs_hz")
        if n < 2:
            fs = 1.0  # gls_traj_check says what is wrong
        if fs is None and t is not None:
            fs = (n - 1) / (t[-1] - t[0]) if t[-1] != t[0] else float("nan")
        if fs is None:
            _fail(_EINVAL, "no sampling rate: give time_s or meta['fs_hz']")
        fs = float(fs)
        st = lib.gls_traj_alloc(byref(self.ptr), n, fs if n else 0.0,
                                "left" in side, "right" in side)
        if st != 0:
            # The library's own check says what is wrong with n or fs.
            probe = _lib.Traj(n=n, fs_hz=fs)
            dummy = np.zeros(1)
            probe.side_m[0] = _ptr(dummy)
            _lib.check(lib.gls_traj_check(byref(probe), byref(d)), d)
            _lib.check(st, None)
        tr = self.ptr.contents
        for i, s in enumerate(_SIDES):
            if s in side:
                np.ctypeslib.as_array(tr.side_m[i], shape=(n,))[:] = \
                    side[s] * 1e-3
        if t is not None:
            np.ctypeslib.as_array(tr.t_s, shape=(n,))[:] = t
        for k, v in meta.items():
            if k != "fs_hz" and isinstance(v, str):
                lib.gls_traj_meta_set(self.ptr, _b(k), _b(v))
        st = lib.gls_traj_check(self.ptr, byref(d))
        if st != 0:
            self.close()
            _lib.check(st, d)

    @property
    def t(self):
        return self.ptr.contents

    def side_mm(self, i):
        tr = self.t
        return _copy(tr.side_m[i], tr.n) * 1e3 if tr.side_m[i] else None

    def meta(self):
        tr = self.t
        return {_s(tr.meta_key[i]): _s(tr.meta_value[i])
                for i in range(tr.nmeta)}

    def close(self):
        if self.ptr:
            lib.gls_traj_free(self.ptr)
            self.ptr = POINTER(_lib.Traj)()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _signal_options(window=None, hop=0.005, fmin=80.0, fmax=1000.0):
    p = lib.gls_signal_default_options()
    if window is not None:
        if not window > 0:
            _fail(_ERANGE, "window %g s must be > 0 (leave it out for the "
                  "default, 4 periods of fmin)" % window)
        p.window_s = float(window)
    if hop is not None:
        p.hop_s = float(hop)
    p.fmin_hz = float(fmin)
    p.fmax_hz = float(fmax)
    return p


# ---- simulate ------------------------------------------------------------


def _schedule(schedule, duration, q, ps, q_asym, ramp):
    s = c_void_p()
    d = _lib.diag()
    if schedule is None:
        shape = c_int()
        if lib.gls_schedule_ramp_parse(_b(ramp), byref(shape)) != 0:
            _fail(_EINVAL, "ramp '%s': use linear or cosine" % ramp)
        q0, q1 = _pair(q, "q")
        p0, p1 = _pair(ps, "ps")
        _lib.check(lib.gls_schedule_alloc_ramp(
            byref(s), duration, q0, q1, p0 * PA_PER_CMH2O, p1 * PA_PER_CMH2O,
            float(q_asym), shape.value, byref(d)), d)
    elif _is_path(schedule):
        _lib.check(lib.gls_schedule_csv_read(_b(schedule), byref(s),
                                             byref(d)), d)
    else:
        t = _vector(schedule[_TIME], "schedule " + _TIME)
        cq, cps, cqa = (_col(c) for c in (_lib.COLUMN_Q, _lib.COLUMN_PS_CMH2O,
                                          _lib.COLUMN_Q_ASYM))
        qq = _vector(schedule[cq], "schedule " + cq, len(t))
        pp = _vector(schedule[cps], "schedule " + cps, len(t)) * PA_PER_CMH2O
        qa = (_vector(schedule[cqa], "schedule " + cqa, len(t))
              if cqa in schedule else None)
        _lib.check(lib.gls_schedule_alloc_knots(
            byref(s), len(t), _ptr(t), _ptr(qq), _ptr(pp),
            _ptr(qa) if qa is not None else None, byref(d)), d)
    return s


def simulate(duration=None, fs=4000.0, q=1.0, ps=8.0, ramp="linear",
             schedule=None, q_asym=1.0, warmup=0.2, theta="hard", noise=0.0,
             quant=0.0, seed=1, rate=None, observable="gap"):
    """Simulates the time-dependent two-mass model (`glissando simulate`)
    and returns the recording as a Record with the columns of the
    program's CSV: time_s (s), left_mm, right_mm (the observable as the
    camera sees it, mm: observable='gap', the default, the per-side gap,
    the narrower of the two masses' openings; 'lower', the lower mass's
    edge distance from the midline), left_lower_mm, right_lower_mm,
    left_upper_mm,
    right_upper_mm (mm), area1_mm2, area2_mm2, glottal_area_mm2 (mm^2),
    flow_ml_per_s (ml/s), Q and ps_cmH2O (cm H2O); .meta has fs_hz,
    rate_hz, step_s, steps_per_sample, rk4_steps and the settings.

    duration: recorded time (s; None: 0.5, or with a schedule its last
    knot's time).
    fs: output (camera) rate (Hz). rate: the RK4 rate (Hz), an integer
    multiple of fs (None: the smallest with steps of at most 10 us).
    q: the tension factor Q, a number or a ramp (start, end) or 'A:B'.
    ps: the subglottal pressure (cm H2O), the same way. ramp: 'linear' or
    'cosine'. schedule: instead of q, ps and q_asym, a CSV path
    (time_s,Q,ps_cmH2O[,q_asym]) or a mapping with those arrays (knots of
    a monotone Steffen spline). q_asym: right/left tension ratio.
    warmup: seconds simulated before t = 0 and discarded. theta: 'hard' or
    'smooth' unit step (SH95 Eq. 9). noise: Gaussian camera noise (mm).
    quant: pixel size (mm; edges rounded to its multiples). seed: noise
    seed.
    """
    if duration is None and schedule is None:
        duration = 0.5
    s = _schedule(schedule, duration if duration is not None else 0.0, q, ps,
                  q_asym, ramp)
    out = POINTER(_lib.SimulateOutput)()
    try:
        if duration is None:
            duration = lib.gls_schedule_end_s(s)
        o = lib.gls_simulate_default_options()
        if theta not in ("hard", "smooth"):
            _fail(_EINVAL, "theta '%s': use hard or smooth" % theta)
        o.theta = 0 if theta == "hard" else 1
        o.fs_hz = float(fs)
        o.duration_s = float(duration)
        o.warmup_s = float(warmup)
        if rate is not None:
            ratio = float(rate) / float(fs)
            whole = round(ratio) if math.isfinite(ratio) else 0
            if whole < 1 or abs(ratio - whole) > 1e-9 * ratio or whole > 1e6:
                _fail(_ERANGE, "rate %g Hz must be an integer multiple of fs "
                      "%g Hz (for example %g)" % (
                          rate, fs, fs * lib.gls_simulate_default_steps_per_sample(fs)))
            o.steps_per_sample = int(whole)
        d = _lib.diag()
        _lib.check(lib.gls_simulate_options_check(byref(o), byref(d)), d)
        _lib.check(lib.gls_simulate_output_alloc(
            byref(out), lib.gls_simulate_samples(byref(o))))
        p = lib.gls_model_params_standard()
        stats = _lib.SimulateStats()
        _lib.check(lib.gls_simulate(byref(p), s, byref(o), out, byref(stats),
                                    byref(d)), d)
        r = out.contents
        n = r.n
        obs = c_int()
        if lib.gls_observable_parse(_b(observable), byref(obs)) != 0:
            _fail(_EINVAL, "observable '%s': give gap or lower" % observable)
        cols = {_TIME: _copy(r.t_s, n)}
        for i, side in enumerate(_SIDES):
            mm = np.empty(n)
            lib.gls_simulate_observed(out, obs.value, i, _ptr(mm))
            mm *= 1e3
            # The camera: what `glissando simulate` does (seed 2 seed + side).
            _lib.check(lib.gls_camera_apply(_ptr(mm), n, float(noise),
                                            float(quant), 2 * int(seed) + i))
            cols[_SIDE_MM[i]] = mm
        # The file's other columns, named and computed by the library.
        for i in range(lib.gls_simulate_csv_columns()):
            v = np.empty(n)
            _lib.check(lib.gls_simulate_csv_column_values(out, i, _ptr(v)))
            cols[_s(lib.gls_simulate_csv_column_name(i))] = v
        meta = {"fs_hz": r.fs_hz, "rate_hz": stats.rate_hz,
                "step_s": stats.step_s,
                "steps_per_sample": stats.steps_per_sample,
                "duration_s": float(duration), "warmup_s": float(warmup),
                "schedule": (os.fsdecode(schedule) if _is_path(schedule)
                             else _s(lib.gls_schedule_kind(s))),
                "theta": theta, "noise_mm": float(noise),
                "observable": _s(lib.gls_observable_name(obs.value)),
                "quant_mm": float(quant), "seed": int(seed),
                "rk4_steps": stats.work.steps,
                "rhs_evals": stats.work.rhs_evals,
                "mm_per_px_source": "simulation (the model's distances in mm%s)"
                % (", rounded to --quant" if quant > 0 else ""),
                # The tissue simulated, as `glissando simulate` states it:
                # invert takes its scale from these (Ps in two parts).
                _col(_lib.COLUMN_M1_G): "%.6g" % (1e3 * p.m1_kg),
                _col(_lib.COLUMN_M2_G): "%.6g" % (1e3 * p.m2_kg),
                _col(_lib.COLUMN_K1_N_PER_M): "%.6g" % p.k1_n_per_m,
                _col(_lib.COLUMN_K2_N_PER_M): "%.6g" % p.k2_n_per_m,
                _col(_lib.COLUMN_KC_N_PER_M): "%.6g" % p.kc_n_per_m,
                "r_kg_per_s": "%.6g" % p.r1_kg_per_s,
                "fps_source": "simulation (--fs)",
                "left_side": "the model's left fold",
                "segmentation": "none (a simulation: no video)"}
        if schedule is None:
            meta["q"] = "%.10g:%.10g" % _pair(q, "q")
            meta[_col(_lib.COLUMN_PS_CMH2O)] = "%.10g:%.10g" % _pair(ps, "ps")
            meta["ramp"] = ramp
            meta[_col(_lib.COLUMN_Q_ASYM)] = float(q_asym)
        return Record(cols, meta)
    finally:
        lib.gls_simulate_output_free(out)
        lib.gls_schedule_free(s)


# ---- analyze -------------------------------------------------------------


def analyze(x, window=None, hop=0.005, fmin=80.0, fmax=1000.0):
    """The f0 contour, envelope and glottal cycles of a trajectory
    (`glissando analyze`): x is a trajectory CSV path or a Record/mapping
    with time_s and left_mm and/or right_mm (mm).

    Returns a Record of the analysis frames: time_s (s, frame centres),
    f0_left_hz, f0_right_hz (Hz; NaN where unvoiced or the side is
    missing), env_left_mm, env_right_mm (the envelope, mm) and voiced
    (bool, either side); .cycles is a Record of the glottal cycles
    (start_s, end_s, side, f0_hz, peak_mm, open_quotient, voiced); .meta
    has fs_hz, the window_s, hop_s, fmin_hz, fmax_hz as applied and, with
    both sides, phase_difference_cycles (positive: the right fold opens
    later). window: analysis window (s; None: 4 periods of fmin). hop:
    frame step (s). fmin, fmax: the f0 range looked for (Hz). A clip
    shorter than one window has no frames (the program then writes one
    frame per cycle); its cycles are still measured.
    """
    p = _signal_options(window, hop, fmin, fmax)
    d = _lib.diag()
    _lib.check(lib.gls_signal_options_check(byref(p), byref(d)), d)
    with _Traj(x) as tr:
        t = tr.t
        n, fs, t0 = t.n, t.fs_hz, t.t_s[0]
        w = c_void_p()
        _lib.check(lib.gls_signal_alloc(byref(w), fs, n, byref(p), byref(d)),
                   d, tr.source)
        tracks, cycles = [None, None], [None, None]
        try:
            used = lib.gls_signal_get_options(w)
            nf = lib.gls_signal_frames(w, n)
            # The columns of the program's frames and cycles tables, by
            # the library's names (and the cycles' voiced flag).
            fn = [_s(lib.gls_signal_frames_column_name(i, 0)) for i in range(6)]
            cn = [_s(lib.gls_signal_cycles_column_name(i, 0)) for i in range(6)]
            cn.append(_col(_lib.COLUMN_VOICED))
            frames = {fn[0]: np.array(
                [t0 + lib.gls_signal_frame_time(w, k) for k in range(nf)])}
            voiced = np.zeros(nf, dtype=bool)
            cyc = {k: [] for k in cn}
            for i, side in enumerate(_SIDES):
                x_mm = tr.side_mm(i)
                f0 = env = np.full(nf, np.nan)
                if x_mm is not None:
                    tracks[i] = POINTER(_lib.SignalTrack)()
                    cycles[i] = POINTER(_lib.SignalCycles)()
                    _lib.check(lib.gls_signal_track_alloc(byref(tracks[i]), nf))
                    _lib.check(lib.gls_signal_cycles_alloc(
                        byref(cycles[i]), lib.gls_signal_max_cycles(w, n)))
                    _lib.check(lib.gls_signal_analyze(
                        w, _ptr(x_mm), n, tracks[i], cycles[i], byref(d)),
                        d, tr.source)
                    tk = tracks[i].contents
                    f0, env = _copy(tk.f0_hz, nf), _copy(tk.env, nf)
                    if nf:
                        voiced |= np.ctypeslib.as_array(
                            tk.voiced, shape=(nf,)).astype(bool)
                    for c in cycles[i].contents.c[:cycles[i].contents.n]:
                        for k, v in zip(cn, (t0 + c.start_s, t0 + c.end_s,
                                             side, c.f0_hz, c.peak,
                                             c.open_quotient, bool(c.voiced))):
                            cyc[k].append(v)
                frames[fn[1 + i]] = f0
                frames[fn[3 + i]] = env
            frames[fn[5]] = voiced
            meta = {"fs_hz": fs, "window_s": used.window_s,
                    "hop_s": used.hop_s, "fmin_hz": used.fmin_hz,
                    "fmax_hz": used.fmax_hz,
                    "sides": "+".join(s for i, s in enumerate(_SIDES)
                                      if tracks[i])}
            if cycles[0] and cycles[1]:
                phase, pairs = c_double(), c_size_t()
                if lib.gls_signal_phase_difference(
                        cycles[0], cycles[1], byref(phase), None,
                        byref(pairs)) == 0:
                    meta["phase_difference_cycles"] = phase.value
                    meta["phase_pairs"] = pairs.value
            out = Record(frames, meta)
            out.__dict__["cycles"] = Record(
                {k: np.array(v, dtype=object if k == cn[2] else
                             bool if k == cn[6] else float)
                 for k, v in cyc.items()})
            return out
        finally:
            for i in range(2):
                if tracks[i]:
                    lib.gls_signal_track_free(tracks[i])
                if cycles[i]:
                    lib.gls_signal_cycles_free(cycles[i])
            lib.gls_signal_free(w)


# ---- invert --------------------------------------------------------------


def methods():
    """The inversion methods of the library's table, default first."""
    names, i = [], 0
    while True:
        m = lib.gls_invert_method_at(i)
        if not m:
            return names
        names.append(_s(lib.gls_invert_method_name(m)))
        i += 1


class InvertResult(Record):
    """What an inversion found: per analysis frame, the columns of the
    parameter table `glissando invert -o` writes, in its units: time_s (s),
    f0_exp_hz, f0_model_hz (Hz), env_exp_mm, env_model_mm (mm), Q,
    ps_cmH2O, ps_mean_cmH2O (cm H2O), m1_g, m2_g (g), k1_N_per_m,
    k2_N_per_m, kc_N_per_m (N/m), after a two-sided fit also Q_right,
    q_asym and the right side's masses and stiffnesses; flags (per frame:
    'ok' or why it is not to be trusted, as the table's words). .fit is the
    fitted model beside the recording per sample (time_s, exp_mm, model_mm;
    after a two-sided fit exp_left_mm, model_left_mm, exp_right_mm,
    model_right_mm), .summary the summary JSON as a dict, .meta the
    table's metadata (side, method, converged, ...)."""

    def __init__(self, columns, meta, fit, summary, handle):
        super().__init__(columns, meta)
        self.__dict__.update(fit=fit, summary=summary, _handle=handle)

    def __del__(self):
        h = self.__dict__.get("_handle")
        if h and lib is not None:
            lib.gls_invert_result_free(h)
            self.__dict__["_handle"] = None


def _params_info(source, side, method, carried):
    keys = (c_char_p * len(carried))(*[_b(k) for k, _ in carried])
    values = (c_char_p * len(carried))(*[_b(v) for _, v in carried])
    info = _lib.ParamsInfo(_b(source), _b(side), _b(method), len(carried),
                           keys, values)
    return info, (keys, values)


_PS_SCALES = ("auto", "reference", "stated", "length", "prior")
_MASS_RULES = ("auto", "seed", "length")
_CALIBRATIONS = ("auto", "unknown", "assumed", "estimated", "measured", "exact")


def _ps_scale_options(o, ps_reference, ps_scale, mass_rule, calibration):
    """The Ps scale's options of invert() into o.ps_scale."""
    for value, names, what in ((ps_scale, _PS_SCALES, "ps_scale"),
                               (mass_rule, _MASS_RULES, "mass_rule"),
                               (calibration, _CALIBRATIONS, "calibration")):
        if value not in names:
            _fail(_EINVAL, "%s '%s': use %s" % (what, value, ", ".join(names)))
    o.ps_scale.scale = _PS_SCALES.index(ps_scale)
    o.ps_scale.mass_rule = _MASS_RULES.index(mass_rule)
    o.ps_scale.calibration = _CALIBRATIONS.index(calibration)
    if ps_reference is None:
        if ps_scale == "reference":
            _fail(_EINVAL, "ps_scale 'reference' needs ps_reference")
        return
    ref = ps_reference if isinstance(ps_reference, (tuple, list)) else (ps_reference,)
    try:
        vals = [float(v) for v in ref]
    except (TypeError, ValueError):
        vals = []
    if len(vals) not in (1, 2, 4) or not (0 < vals[0] <= 200) or (
            len(vals) > 1 and not (0 <= vals[1] < 1)) or (
            len(vals) == 4 and not vals[3] > vals[2]):
        _fail(_ERANGE, "ps_reference %r: give P (cm H2O, 0-200), (P, rel_sd) or "
              "(P, rel_sd, t0, t1)" % (ps_reference,))
    o.ps_scale.reference_pa = vals[0] * PA_PER_CMH2O
    if len(vals) > 1:
        o.ps_scale.reference_rel_sd = vals[1]
    if len(vals) == 4:
        o.ps_scale.reference_t0_s, o.ps_scale.reference_t1_s = vals[2], vals[3]


def invert(x, method="fast", side=None, max_passes=12, max_iterations=4000,
           window=None, hop=None, fmin=80.0, fmax=1000.0, observable=None,
           rest_opening="fit", fit_kind="auto", ps_reference=None,
           ps_scale="auto", mass_rule="auto", calibration="auto",
           noise_refits=4):
    """Fits the time-dependent two-mass model to a recording (`glissando
    invert`) and returns an InvertResult: Q(t), Ps(t) (cm H2O), the masses
    (g) and stiffnesses (N/m) per analysis frame, the fit and the summary.

    x: a trajectory CSV path, or a Record/mapping with time_s and left_mm
    and/or right_mm (mm), such as simulate's. method: 'fast' (default; the
    similarity-law start and a few least-squares refinements) or 'paper'
    (the seed's scheme). side: None (both sides jointly when the recording
    has both and the method fits both: one Ps(t), Q(t) and q_asym(t); else
    the side there is), or 'left', 'right', 'mean' (one side with the
    symmetric model). max_passes: fast's refinement simulations at most.
    max_iterations: paper's iterations at most. window: analysis window
    (s; None: 4 periods of fmin). hop: frame step (s; None: the method's,
    0.005 s for fast, half the window for paper). fmin, fmax: f0 range
    (Hz). observable: 'gap' (what a camera sees, the default) or 'lower'
    (the seed's lower-mass edge); None: the recording's stated observable
    (its observable= metadata), else the default. rest_opening: 'fit'
    (a01 and, with the gap, a02 fitted), a number A (mm^2: a01 = a02 = A)
    or a pair (A01, A02). fit_kind: 'auto' (stationary for fewer than two
    whole cycles per analysis frame), 'stationary' or 'time-dependent'.

    Ps comes in two parts (columns ps_rel, ps_rel_lo, ps_rel_hi: Ps over
    its mean, which the trajectories determine; ps_cmH2O on the scale the
    summary's ps_scale names). ps_reference: a measured pressure that sets
    the scale: P (cm H2O), (P, rel_sd) or (P, rel_sd, t0, t1). ps_scale:
    'auto' (the reference, else the recording's stated tissue, else the
    fold's measured length, else SH95's with the prior's range),
    'reference', 'stated', 'length' or 'prior'. mass_rule: 'auto', 'seed'
    or 'length'. calibration: where the mm per px came from ('auto': the
    recording's mm_per_px_source; 'unknown', 'assumed', 'estimated',
    'measured', 'exact'). noise_refits: fits to the fit's own model with
    the recording's noise whose spread widens the Ps and ps_rel intervals
    (0 to 32; 0: the noise's analytic variance alone).
    """
    o = lib.gls_invert_default_options()
    _ps_scale_options(o, ps_reference, ps_scale, mass_rule, calibration)
    kinds = ("auto", "stationary", "time-dependent")
    if fit_kind not in kinds:
        _fail(_EINVAL, "fit_kind '%s': use %s" % (fit_kind, ", ".join(kinds)))
    o.fit_kind = kinds.index(fit_kind)
    if rest_opening != "fit":
        pair = rest_opening if isinstance(rest_opening, (tuple, list)) else (
            rest_opening, rest_opening)
        try:
            a01, a02 = (float(v) for v in pair)
        except (TypeError, ValueError):
            a01 = a02 = float("nan")
        if not (abs(a01) <= 50 and abs(a02) <= 50):
            _fail(_ERANGE, "rest_opening %r: give 'fit', a rest opening A or "
                  "(A01, A02) in mm^2 within +-50" % (rest_opening,))
        o.rest_opening_m2 = a01 / 1e6
        o.rest_opening_a02_m2 = a02 / 1e6
    m = c_void_p()
    if lib.gls_invert_method_parse(_b(method), byref(m)) != 0:
        _fail(_EINVAL, "method '%s': use %s" % (method, " or ".join(methods())))
    o.method = m
    for value, lo, hi, what in ((max_passes, 1, 1000, "max_passes"),
                                (max_iterations, 1, 1000000, "max_iterations")):
        if not (isinstance(value, (int, np.integer)) and lo <= value <= hi):
            _fail(_ERANGE, "%s %s: use %d to %d" % (what, value, lo, hi))
    if not (isinstance(noise_refits, (int, np.integer)) and 0 <= noise_refits <= 32):
        _fail(_ERANGE, "noise_refits %s: use 0 to 32" % (noise_refits,))
    o.ps_scale.noise_refits = int(noise_refits)
    o.fast.max_passes = int(max_passes)
    o.paper.max_iterations = int(max_iterations)
    sp = _signal_options(window, 0.005 if hop is None else hop, fmin, fmax)
    d = _lib.diag()
    _lib.check(lib.gls_signal_options_check(byref(sp), byref(d)), d)
    if hop is None:
        sp.hop_s = 0.0  # the method's frames
    want = c_int(-1)
    if side is not None and lib.gls_invert_side_parse(_b(side),
                                                      byref(want)) != 0:
        _fail(_EINVAL, "side '%s': use left, right, mean or both" % side)
    with _Traj(x) as tr:
        stated = lib.gls_traj_meta(tr.ptr, b"observable")
        name = observable if observable is not None else (
            _s(stated) if stated else None)
        if name is not None:
            obs = c_int()
            if lib.gls_observable_parse(_b(name), byref(obs)) != 0:
                _fail(_EINVAL, "observable '%s': give gap or lower" % name)
            o.observable = obs.value
        res = POINTER(_lib.InvertResult)()
        fitted, stage = c_int(), c_int()
        st = lib.gls_invert_traj(tr.ptr, want.value, byref(o), byref(sp),
                                 byref(res), byref(fitted), byref(stage),
                                 byref(d))
        _lib.check(st, d, tr.source)
        if res.contents.struct_size != sizeof(_lib.InvertResult):
            size = res.contents.struct_size
            lib.gls_invert_result_free(res)
            _fail(_EINVAL, "the library's inversion result has %d bytes, this "
                  "package's mirror %d: libglissando and the package come from "
                  "different versions" % (size, sizeof(_lib.InvertResult)))
        carried = [(k, _s(lib.gls_traj_carried(tr.ptr, _b(k))))
                   for k in _lib.CARRIED_KEYS]
        out = _result(res, _s(lib.gls_invert_side_name(fitted.value)),
                      method, tr.source, carried)
        said = _invert_warnings(res, tr.ptr, method, tr.source or "the recording")
        out.summary["warnings"] = said
        for w in said:
            if w["severity"] == "warning":
                _warn(w["message"], depth=2)
        return out


def _invert_warnings(res, traj, method, where):
    """What the inversion's result says of itself, as the library words it
    for `glissando invert` (gls_pipeline_invert_warnings): a list of
    {code, severity, message, t0_s, t1_s}, as the summary's "warnings"."""
    lst = lib.gls_warning_list_alloc()
    if not lst:
        _fail(-2, "out of memory for the warnings")
    try:
        _lib.check(lib.gls_pipeline_invert_warnings(res, traj, _b(where), _b(method),
                                                    b"max_passes=", lst))
        p = lib.gls_warning_list_json(lst, 0)
        if not p:
            _fail(-2, "out of memory for the warnings")
        try:
            return json.loads(string_at(p).decode())
        finally:
            lib.gls_warning_json_free(p)
    finally:
        lib.gls_warning_list_free(lst)


def _result(res, side, method, source, carried):
    r = res.contents
    nf = r.nframes
    cols = {}
    buf = np.empty(nf)
    for c in range(_lib.PARAMS_COLUMNS):
        if not lib.gls_params_column_present(res, c):
            continue
        _lib.check(lib.gls_params_column_values(res, c, _ptr(buf)))
        cols[_s(lib.gls_params_column_name(c))] = buf.copy()
    text = create_string_buffer(128)
    cols[_col(_lib.COLUMN_FLAGS)] = np.array([_s(lib.gls_params_flags_text(r.flags[k], text,
                                                           128))
                              for k in range(nf)], dtype=object)
    n, fs = r.n, r.fs_hz
    # The fit CSV's columns, named and computed by the library.
    fit = {}
    for i in range(lib.gls_params_fit_columns(res)):
        v = np.empty(n)
        _lib.check(lib.gls_params_fit_column_values(res, i, _ptr(v)))
        fit[_s(lib.gls_params_fit_column_name(res, i))] = v
    info, keep = _params_info(source, side, method, carried)
    p = lib.gls_params_summary_json(res, byref(info), None)
    if not p:
        _fail(-2, "out of memory for the summary")
    try:
        summary = json.loads(string_at(p).decode())
    finally:
        lib.gls_params_summary_free(p)
    meta = {"side": side, "method": method, "converged": bool(r.converged),
            "correlation": r.correlation, "simulations": r.simulations,
            "fs_hz": fs, "steps_per_sample": r.steps_per_sample,
            "source": source, "note": _s(r.note)}
    meta.update(carried)
    return InvertResult(cols, meta, Record(fit, {"fs_hz": fs}), summary, res)


def write_params(path, result, source=None):
    """Writes an InvertResult as the parameter table `glissando invert -o`
    writes (atomically: nothing is left on failure). source: the
    recording's name in the title (default: the one inverted)."""
    if not isinstance(result, InvertResult) or not result._handle:
        _fail(_EINVAL, "write_params needs an InvertResult from invert()")
    m = result.meta
    src = source or m.get("source") or "(in memory)"
    src = src.replace("\\", "\\\\").replace("\n", "\\n").replace("\r", "\\r")
    carried = [(k, m[k]) for k in _lib.CARRIED_KEYS if k in m]
    info, keep = _params_info(src, m["side"], m["method"], carried)
    d = _lib.diag()
    _lib.check(lib.gls_params_write_file(_b(path), result._handle,
                                         byref(info), byref(d)), d)


# ---- extract -------------------------------------------------------------


# The metadata keys extract()'s Record keeps, in its order.
_EXTRACT_META = ("source", "fs_hz", "segmentation", "fps_source",
                 "fps_container", "frames", "frame_width_px", "frame_height_px",
                 "units", "mm_per_px", "mm_per_px_source", "left_side",
                 "mm_per_px_rel_sd")


def extract(path, fps=None, mm_per_px=None, roi=None, midline=None,
            swap_sides=False, drift_window=None, calibration="assumed",
            mm_per_px_rel_sd=None, masks=None, output=None):
    """Vocal-fold edge trajectories from a high-speed video (`glissando
    extract`): path is a video FFmpeg reads or an image-sequence pattern.
    masks: glottis masks made elsewhere (`extract --masks`: a mask video or
    a PNG pattern, one mask per frame of path, non-zero = glottis, the
    video's size or scaled to it), read from their pixels; path may then be
    None (give fps). metadata 'segmentation' says which was used.

    Returns a Record: time_s (s), left_mm, right_mm (each fold's edge
    distance from the glottal midline over the medial third), glottal_area_mm2,
    left_area_mm2, right_area_mm2 (mm^2), glottal_length_mm,
    midline_offset_mm (mm); without mm_per_px the same in px (left_px,
    glottal_area_px2, ...). fps: the camera's frame rate (Hz; None: the
    container's). mm_per_px: the calibration (mm per pixel). roi: (x, y, w,
    h) px to search in. midline: (x1, y1, x2, y2) px, a fixed midline.
    swap_sides: left_* is the fold on the image's right. drift_window:
    half-width (frames) of the local fit that follows camera drift.
    calibration: where mm_per_px came from, 'assumed' (default), 'estimated'
    or 'measured' (`extract --calibration`); mm_per_px_rel_sd: its relative
    uncertainty (None: the source's, 35, 15 or 3 %). invert carries both
    into Ps's interval. output: a path to write the trajectory CSV to, the
    program's file (`glissando extract -o`) with all its metadata,
    through the library's writer (atomically).
    """
    cal_names = ("assumed", "estimated", "measured")
    if calibration not in cal_names:
        _fail(_EINVAL, "calibration '%s': use %s" % (calibration, ", ".join(cal_names)))
    if mm_per_px_rel_sd is not None and not (0 <= mm_per_px_rel_sd < 1):
        _fail(_ERANGE, "mm_per_px_rel_sd %g must be >= 0 and below 1" % mm_per_px_rel_sd)
    go = lib.gls_glottis_default_options()
    if roi is not None:
        v = [int(a) for a in roi]
        if len(v) != 4 or min(v) < 0:
            _fail(_EINVAL, "roi needs x, y, w, h (4 whole numbers >= 0)")
        go.have_roi = 1
        go.roi_x, go.roi_y, go.roi_w, go.roi_h = v
    if midline is not None:
        v = [float(a) for a in midline]
        if len(v) != 4:
            _fail(_EINVAL, "midline needs x1, y1, x2, y2 (4 numbers)")
        go.have_midline = 1
        go.midline_x[0], go.midline_y[0], go.midline_x[1], go.midline_y[1] = v
    if drift_window is not None:
        go.drift_window = int(drift_window)
    if mm_per_px is not None and not (0 < mm_per_px <= 1000):
        _fail(_ERANGE, "mm_per_px %g must be > 0 and at most 1000 mm"
              % mm_per_px)
    if masks is not None and roi is not None:
        _fail(_EINVAL, "roi says where to segment; with masks leave it out")
    if path is None and (masks is None or fps is None):
        _fail(_EINVAL, "give a video path, or masks with fps")
    d = _lib.diag()
    clip = POINTER(_lib.Clip)()
    mclip = POINTER(_lib.Clip)()
    g = c_void_p()
    if path is not None:
        _lib.check(lib.gls_video_read(_b(path), None, byref(clip), byref(d)), d)
    try:
        if masks is not None:
            _lib.check(lib.gls_video_read(_b(masks), None, byref(mclip),
                                          byref(d)), d)
        c = clip.contents if path is not None else mclip.contents
        name = os.fsdecode(path if path is not None else masks)
        _lib.check(lib.gls_glottis_options_check(byref(go), c.width, c.height,
                                                 byref(d)), d, name)
        fps_source = "given"
        if fps is None:
            fps, fps_source = c.fps_container, "container"
            if not fps > 0:
                _fail(_ENODATA, "%s: the container states no frame rate; "
                      "give fps" % name)
        minfo = _lib.GlottisMasksInfo()
        if masks is not None:
            _lib.check(lib.gls_glottis_from_masks(
                mclip, clip if path is not None else None, None, byref(go),
                byref(minfo), byref(g), byref(d)), d, os.fsdecode(masks))
        else:
            _lib.check(lib.gls_glottis_extract(clip, byref(go), byref(g),
                                               byref(d)), d, name)
        if fps_source == "container" and fps < 1000.0:
            _warn("%s: the container states %g fps, too slow for high-speed "
                  "video of the vocal folds (1000 fps or more; cameras often "
                  "store a nominal rate): the times assume it; give fps=HZ, "
                  "the camera's recording rate" % (name, fps))
        # The library's conversion: the columns and metadata the program
        # writes (gls_glottis_to_traj), and its writer for output.
        o = lib.gls_glottis_traj_default_options()
        src_name = _b(name)
        fps_src = _b(fps_source)
        masks_name = _b(masks) if masks is not None else None
        cal_name = _b(calibration)
        o.fs_hz = float(fps)
        o.fps_source = fps_src
        if mm_per_px is not None:
            o.mm_per_px = float(mm_per_px)
            o.mm_per_px_source = cal_name
            o.mm_per_px_rel_sd = (
                mm_per_px_rel_sd if mm_per_px_rel_sd is not None
                else lib.gls_calibration_default_rel_sd(
                    _CALIBRATIONS.index(calibration)))
        o.swap_sides = 1 if swap_sides else 0
        o.source = src_name
        if masks is not None:
            o.masks = masks_name
            o.masks_info = ctypes_pointer(minfo)
        x = POINTER(_lib.GlottisTraj)()
        _lib.check(lib.gls_glottis_to_traj(g, byref(c), byref(o), byref(x),
                                           byref(d)), d, name)
        try:
            gt = x.contents
            tr = gt.traj.contents
            n = tr.n
            cols = {_TIME: _copy(tr.t_s, n)}
            for j in range(gt.ncolumns):
                cols[_s(gt.columns[j].name)] = _copy(gt.columns[j].values, n)
            file_meta = {_s(tr.meta_key[j]): _s(tr.meta_value[j])
                         for j in range(tr.nmeta)}
            if output is not None:
                _lib.check(lib.gls_glottis_traj_write(_b(output), x, None,
                                                      byref(d)), d)
        finally:
            lib.gls_glottis_traj_free(x)
        # What the Record has always said of the recording (the file says
        # more: extract(output=...)), in the file's words; numbers as such.
        meta = {k: file_meta[k] for k in _EXTRACT_META if k in file_meta}
        for k in ("fs_hz", "fps_container"):
            meta[k] = float(meta[k])
        for k in ("frames", "frame_width_px", "frame_height_px"):
            meta[k] = int(meta[k])
        if mm_per_px is None:  # the file says why; the Record, "none"
            meta["mm_per_px"] = meta["mm_per_px"].split(" ")[0]
        return Record(cols, meta)
    finally:
        lib.gls_glottis_free(g)
        lib.gls_clip_free(mclip)
        lib.gls_clip_free(clip)


# ---- measure -------------------------------------------------------------

def _names(f, *args):
    """The names f(0, ...), f(1, ...), ... until NULL: a list the library
    holds."""
    out, i = [], 0
    while True:
        name = f(i, *args)
        if name is None:
            return out
        out.append(_s(name))
        i += 1


# The columns `glissando measure` looks for, in its order (the library's:
# gls_measures_area_column, gls_measures_side_column).
_AREA_NAMES = tuple(_names(lib.gls_measures_area_column))
_SIDE_NAMES = tuple(zip(_names(lib.gls_measures_side_column, 0),
                        _names(lib.gls_measures_side_column, 1)))


def measure(x, column=None, level=0.05, fmin=80.0, fmax=1000.0):
    """The glottal area waveform's measures per cycle (`glissando
    measure`): x is a CSV path (an extract, simulate or invert --fit
    output) or a Record/mapping with time_s and an area column.

    Returns a Record per cycle: cycle (1, 2, ...), t_start_s, t_end_s (s),
    f0_hz, open_quotient, closing_quotient, speed_quotient, speed_index,
    rate_quotient, asymmetry_quotient, amplitude_symmetry_index,
    phase_asymmetry_index, glottal_gap_index, jitter_percent,
    shimmer_percent (NaN where not defined); .summary has each measure's
    median under its name and the recording's jitter, shimmer and f0
    statistics under 'recording'. column: the area waveform's column
    (default: the first of glottal_area_mm2, glottal_area_px2, model_mm).
    level: open/closed threshold as a fraction of each cycle's range.
    fmin, fmax: f0 range (Hz).
    """
    t = read_csv(x) if _is_path(x) else x
    if _TIME not in t:
        _fail(_EINVAL, "no %s column" % _TIME)
    name = column or next((a for a in _AREA_NAMES if a in t), None)
    if name is None or name not in t:
        _fail(_EINVAL, "no area column (%s; or give column)"
              % (column or ", ".join(_AREA_NAMES)))
    time = _vector(t[_TIME], _TIME)
    n = len(time)
    if n < 3 or not time[-1] > time[0]:
        _fail(_ENODATA, "fewer than 3 rows or time_s not increasing")
    area = _vector(t[name], name, n)
    pair = next((p for p in _SIDE_NAMES if p[0] in t and p[1] in t), None)
    left = _vector(t[pair[0]], pair[0], n) if pair else None
    right = _vector(t[pair[1]], pair[1], n) if pair else None
    o = lib.gls_measures_default_options()
    o.level = float(level)
    o.signal.fmin_hz = float(fmin)
    o.signal.fmax_hz = float(fmax)
    res = POINTER(_lib.MeasuresResult)()
    d = _lib.diag()
    fs = (n - 1) / (time[-1] - time[0])
    _lib.check(lib.gls_measures_compute(
        _ptr(area), _ptr(left) if pair else None,
        _ptr(right) if pair else None, n, fs, byref(o), byref(res),
        byref(d)), d, os.fsdecode(x) if _is_path(x) else None)
    try:
        r = res.contents
        names = [_s(lib.gls_measures_name(m)) for m in range(_lib.MEASURE_COUNT)]
        cyc = [r.cycle[i] for i in range(r.n)]
        lead = _names(lib.gls_measures_csv_column_name)[:3]
        cols = {lead[0]: np.arange(1, r.n + 1),
                lead[1]: np.array([time[0] + c.t_start_s for c in cyc]),
                lead[2]: np.array([time[0] + c.t_end_s for c in cyc])}
        for m, nm in enumerate(names):
            cols[nm] = np.array([c.value[m] for c in cyc], dtype=float)
        summary = {nm: r.median[m] for m, nm in enumerate(names)}
        whole = (names[_lib.MEASURE_JITTER_PERCENT],
                 names[_lib.MEASURE_SHIMMER_PERCENT], "f0_mean_hz", "f0_sd_hz",
                 "f0_min_hz", "f0_max_hz")
        summary["recording"] = {k: getattr(r, k) for k in whole}
        summary["recording"]["cycles"] = r.n
        out = Record(cols, {"area_column": name, "fs_hz": fs,
                            "side_columns": ",".join(pair) if pair else ""})
        out.__dict__["summary"] = summary
        return out
    finally:
        lib.gls_measures_free(res)


# ---- files ---------------------------------------------------------------

# Columns glissando writes as words, not numbers.
_TEXT_COLUMNS = (_col(_lib.COLUMN_FLAGS), _col(_lib.COLUMN_SIDE))


def _header(path):
    """The header row's names (after the '#' lines), for read_csv."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                s = line.strip()
                if s and not s.startswith("#"):
                    return [c.strip() for c in s.lstrip("\ufeff").split(",")]
    except OSError:
        return []  # the library says why
    return []


def read_csv(path, columns=None):
    """Reads a CSV file glissando writes (any: trajectories, parameter
    tables, frames, cycles, measures) through the library's table reader:
    returns a Record of the numeric columns (default: every column but the
    word columns flags and side; or those named in columns), NaN where a
    cell says nan, with the '# key=value' metadata in .meta."""
    names = list(columns) if columns is not None else [
        c for c in _header(path) if c and c not in _TEXT_COLUMNS]
    cnames = (c_char_p * max(1, len(names)))(*[_b(c) for c in names])
    req = (c_int * max(1, len(names)))(*([2] * len(names)))
    if columns is not None:
        for i in range(len(names)):
            req[i] = 1
    t = POINTER(_lib.Table)()
    d = _lib.diag()
    _lib.check(lib.gls_table_read(_b(path), cnames, req, len(names), byref(t),
                                  byref(d)), d, os.fsdecode(path))
    try:
        tb = t.contents
        data = (np.ctypeslib.as_array(tb.data, shape=(tb.rows * tb.cols,))
                .reshape(tb.rows, tb.cols).copy() if tb.rows and tb.cols
                else np.zeros((0, len(names))))
        cols = {nm: data[:, i] for i, nm in enumerate(names)
                if tb.present[i]}
        meta = {_s(tb.meta_key[i]): _s(tb.meta_value[i])
                for i in range(tb.nmeta)}
        return Record(cols, meta)
    finally:
        lib.gls_table_free(t)


def read_trajectory(path):
    """Reads a trajectory CSV as `glissando invert` and `analyze` do
    (checked: uniform time, finite distances >= 0): a Record with time_s
    (s), left_mm and/or right_mm (mm), .meta with fs_hz and the file's
    metadata. Other columns: read_csv."""
    with _Traj(path) as tr:
        t = tr.t
        cols = {_TIME: _copy(t.t_s, t.n)}
        for i in range(2):
            x = tr.side_mm(i)
            if x is not None:
                cols[_SIDE_MM[i]] = x
        meta = tr.meta()
        meta["fs_hz"] = t.fs_hz
        return Record(cols, meta)


def write_trajectory(path, x, comments=()):
    """Writes a Record or mapping with time_s, left_mm and/or right_mm (mm)
    and any other numeric columns as a trajectory CSV, atomically, with its
    string metadata as '# key=value' lines and comments as '# ' lines; the
    library checks it (finite, distances >= 0, uniform time) and writes
    the time to at least 9 decimals and distances to 1 nm."""
    with _Traj(x) as tr:
        n = tr.t.n
        extra = [k for k in x if k != _TIME and k not in _SIDE_MM]
        arrays = [_vector(x[k], k, n) for k in extra]
        cols = (_lib.TrajColumn * max(1, len(extra)))()
        for i, (k, a) in enumerate(zip(extra, arrays)):
            cols[i].name, cols[i].values, cols[i].format = _b(k), _ptr(a), None
        lines = (c_char_p * max(1, len(comments)))(*[_b(c) for c in comments])
        d = _lib.diag()
        _lib.check(lib.gls_traj_write_columns(_b(path), tr.ptr, lines,
                                              len(comments), cols, len(extra),
                                              None, byref(d)), d)


def read_params(path):
    """Reads a parameter table (`glissando invert -o`) in its units: a
    Record of its numeric columns (time_s, Q, ps_cmH2O, ...; NaN where a
    frame has no value) with the metadata (side, method, converged, ...)
    in .meta."""
    return read_csv(path)


# ---- one recording through every stage: report and run -------------------


class Outcome:
    """What report or run did with one recording: input (as given), folder
    (where its stages' files are: traj.csv, params.csv, fit.csv,
    invert.json, measures.csv, measures.json, figures/, report.pdf, and for
    a video kymogram.png, pvg.csv, pvg.png), report (the PDF written, or
    None), ok, stage (the stage that failed: 'input', 'import-contours',
    'extract', 'invert', 'measure' or 'report'; '' when ok), reason (its
    message) and warnings (a list of dicts: code, severity, message, t0_s,
    t1_s; every stage's, each once, with the folder's files named as the
    input's)."""

    def __init__(self, input, folder, report, stage, reason, warnings):
        self.input, self.folder, self.report = input, folder, report
        self.stage, self.reason, self.warnings = stage, reason, warnings
        self.ok = not stage

    def __repr__(self):
        return "<Outcome %s: %s, %d warnings>" % (
            self.input, "ok" if self.ok else "failed in %s" % self.stage,
            len(self.warnings))


def _pipeline_input(path, fps, mm_per_px, side, swap_sides, masks, keep):
    """The gls_pipeline_input of path (keep holds the bytes it points to)."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError("the recording must be a path, not %s" % type(path).__name__)
    path = os.fspath(path)
    path = path.decode() if isinstance(path, bytes) else path
    if side not in (None, "both", "left", "right", "mean"):
        raise ValueError("side %r: give 'left', 'right', 'mean' or 'both' (None: both)"
                         % (side,))
    for name, v in (("fps", fps), ("mm_per_px", mm_per_px)):
        if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError("%s %r must be a number > 0" % (name, v))
    kind = lib.gls_pipeline_kind_of(_b(path))
    if kind == 0 and mm_per_px is None:  # GLS_PIPELINE_VIDEO
        raise Error("%s: no calibration: give mm_per_px, the mm per pixel of the "
                    "video (from a ruler, grid or laser projection in view): the model "
                    "needs the folds' distances in mm" % path, _EINVAL, path)
    inp = _lib.PipelineInput()
    keep.extend([_b(path), _b(side or "both"), _b(os.path.abspath(masks)) if masks else None])
    inp.input, inp.side, inp.masks = keep[-3], keep[-2], keep[-1]
    inp.kind = kind
    inp.fps = float(fps or 0.0)
    inp.mm_per_px = float(mm_per_px or 0.0)
    inp.swap = 1 if swap_sides else 0
    return path, inp


def _pipeline_run(path, folder, fps, mm_per_px, side, swap_sides, masks, status=False):
    """gls_pipeline_run of path into folder: (path, stage, error, warnings),
    error the glissando.Error of the failing stage (None when all went
    well), its message "STAGE: what is wrong". status: also the folder's
    status.txt, as the program's run writes it (the stamp of what was
    asked, how it went, the warnings)."""
    keep = []
    path, inp = _pipeline_input(path, fps, mm_per_px, side, swap_sides, masks, keep)
    stamp = create_string_buffer(8192)
    if status and lib.gls_pipeline_stamp(byref(inp), stamp, len(stamp)) != 0:
        raise Error(stamp.value.decode("utf-8", "replace"), _EINVAL, path)
    o = lib.gls_pipeline_default_options()
    o.input = inp
    keep.append(_b(folder))
    o.dir = keep[-1]
    r = _lib.PipelineResult()
    status = lib.gls_pipeline_run(byref(o), byref(r))
    try:
        found = []
        if r.warnings:
            p = lib.gls_warning_list_json(r.warnings, 0)
            if p:
                try:
                    found = json.loads(string_at(p).decode())
                finally:
                    lib.gls_warning_json_free(p)
        stage, error = "", None
        if status:
            stage = _s(lib.gls_pipeline_stage_name(r.failed)) or "options"
            d = r.diag
            error = Error("%s: %s" % (stage, _s(d.message) or _s(lib.gls_strerror(status))),
                          status, _s(d.file), d.line, d.column, _s(d.column_name))
        if stamp.value:
            reason = str(error) if error is not None else ""
            if reason.startswith(stage + ": "):  # status.txt's stage= says it
                reason = reason[len(stage) + 2:]
            d = _lib.diag()
            _lib.check(lib.gls_pipeline_status_write(
                _b(os.path.join(folder, "status.txt")), stamp.value,
                b"failed" if error is not None else b"ok", _b(stage), _b(reason),
                r.warnings, None, byref(d)), d)
    finally:
        lib.gls_pipeline_clear(byref(r))
    return path, stage, error, found


def report(path, out, fps=None, mm_per_px=None, side=None, swap_sides=False,
           masks=None, dir=None):
    """The report of one recording (`glissando report`): a video, a
    trajectory CSV or segmented contours (.txt) through every stage
    (extract or import, invert, measure) to a multi-page PDF at out,
    the same PDF as the program's. fps: the camera's frame rate (Hz;
    None: the container's, or the contour file name's convention).
    mm_per_px: the calibration (required for a video). side: 'left',
    'right', 'mean' or None (both sides). swap_sides: the video's sides
    exchanged. masks: glottis masks made elsewhere. dir: a folder to keep
    the stages' files in (made if missing; None: a temporary one, removed).
    A trajectory carries its own rate and calibration (fps, mm_per_px
    left out, with a note). Every warning and note of the run is also
    issued as glissando.Warning. Returns an Outcome; raises glissando.Error
    naming the stage that failed (nothing is written at out then)."""
    import shutil
    import tempfile
    output = os.fspath(out)
    folder = dir
    if folder is None:
        folder = tempfile.mkdtemp(prefix="glissando-report-")
    else:
        folder = os.fspath(folder)
        os.makedirs(folder, exist_ok=True)
    try:
        path, stage, error, found = _pipeline_run(
            path, folder, fps, mm_per_px, side, swap_sides, masks)
        for w in found:
            _warn("%s: %s" % (w["severity"], w["message"]))
        if error is not None:
            raise error
        tmp = "%s.tmp-%d" % (output, os.getpid())
        try:
            shutil.copyfile(os.path.join(folder, "report.pdf"), tmp)
            os.replace(tmp, output)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    finally:
        if dir is None:
            shutil.rmtree(folder, ignore_errors=True)
    return Outcome(path, folder if dir is not None else None, output, "", "", found)


def _run_one(args):
    """One recording of run, in a worker process: its Outcome's fields."""
    path, folder, fps, mm_per_px, side, swap_sides = args
    os.makedirs(folder, exist_ok=True)
    try:
        path, stage, error, found = _pipeline_run(
            path, folder, fps, mm_per_px, side, swap_sides, None, status=True)
    except (Error, ValueError, TypeError) as e:
        return (os.fspath(path), folder, None, "input", str(e), [])
    pdf = os.path.join(folder, "report.pdf") if error is None else None
    return (path, folder, pdf, stage, str(error) if error else "", found)


def run(inputs, out, jobs=1, fps=None, mm_per_px=None, side=None, swap_sides=False):
    """A batch (`glissando run`): each recording of inputs (paths of
    videos, trajectory CSVs or contour files) through every stage into a
    folder of its own in out, named as the program names them (the file's
    name without its extension, made unique with -2, -3, ...), jobs
    recordings at a time in worker processes (a recording that fails or
    crashes does not stop the others). The options as for report, the same
    for every recording. Each folder holds the same files as the program's
    folders, status.txt too (the stamp of what was asked, how it went, the
    warnings), without the program's log.txt (the warnings are in each
    Outcome); the program's run also writes summary.csv and index.html,
    keeps going after an interruption and splits batches over a cluster.
    Returns a list of Outcome, in the
    order of inputs; warnings are not issued (they are in each Outcome)."""
    import concurrent.futures
    import multiprocessing
    if isinstance(inputs, (str, bytes, os.PathLike)):
        inputs = [inputs]
    inputs = [os.fspath(p) for p in inputs]
    if not inputs:
        raise ValueError("run: no inputs")
    if not (isinstance(jobs, int) and jobs >= 1):
        raise ValueError("jobs %r must be an integer >= 1" % (jobs,))
    out = os.fspath(out)
    os.makedirs(out, exist_ok=True)
    names = []
    buf = create_string_buffer(320)
    for p in inputs:
        taken = (c_char_p * max(1, len(names)))(*[_b(n) for n in names])
        lib.gls_pipeline_folder_name(_b(p), taken, len(names), buf, len(buf))
        names.append(buf.value.decode())
    work = [(p, os.path.join(out, n), fps, mm_per_px, side, swap_sides)
            for p, n in zip(inputs, names)]
    if jobs == 1:
        done = [_run_one(w) for w in work]
    else:
        ctx = multiprocessing.get_context("fork")
        with concurrent.futures.ProcessPoolExecutor(jobs, mp_context=ctx) as pool:
            futures = [pool.submit(_run_one, w) for w in work]
            done = []
            for w, f in zip(work, futures):
                try:
                    done.append(f.result())
                except concurrent.futures.process.BrokenProcessPool as e:
                    done.append((w[0], w[1], None, "worker",
                                 "the worker ended without a result: %s" % e, []))
    return [Outcome(*d) for d in done]
