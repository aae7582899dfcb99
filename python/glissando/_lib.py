"""The shared library through ctypes: loading it, the C structures the
package reads and writes (mirrors of include/glissando/*.h, checked
field by field against the C compiler's layout by
python/tests/test_layout.py), the prototypes, and glissando.Error.

Nothing here computes: every number comes from libglissando.
"""
import ctypes
import ctypes.util
import os
from ctypes import (POINTER, CFUNCTYPE, Structure, c_char, c_char_p, c_double,
                    c_int, c_size_t, c_ubyte, c_uint, c_ulong, c_ulonglong,
                    c_void_p)

__all__ = ["lib", "Error", "check", "diag", "library_path"]


def _find_library():
    """The library to load: $GLISSANDO_LIBRARY, else the one this package
    was built or installed with (_config.py, written by CMake), else the
    system's (ld.so's search: LD_LIBRARY_PATH, ldconfig)."""
    path = os.environ.get("GLISSANDO_LIBRARY")
    if path:
        return path
    try:
        from . import _config
        if os.path.exists(_config.LIBRARY):
            return _config.LIBRARY
    except ImportError:
        pass
    found = ctypes.util.find_library("glissando")
    if found:
        return found
    raise ImportError(
        "glissando: libglissando.so not found: build it (bash scripts/build.sh) "
        "and use build/python, install it (cmake --install), or set "
        "GLISSANDO_LIBRARY to its path")


library_path = _find_library()
lib = ctypes.CDLL(library_path)

# ---- status and diagnostics (glissando/status.h) -------------------------


class Diag(Structure):
    _c_name_ = "gls_diag"
    _fields_ = [("file", c_char * 512), ("line", c_size_t),
                ("column", c_size_t), ("column_name", c_char * 64),
                ("message", c_char * 512)]


class Error(Exception):
    """A library failure: the library's message (what is wrong and, where
    possible, how to fix it), and where it applies, its file, line and
    column (0 where not applicable) and the column's name. status is the
    gls_status (negative) and status_name its name ("GLS_ERANGE")."""

    def __init__(self, message, status=-1, file="", line=0, column=0,
                 column_name=""):
        self.message = message
        self.status = status
        self.file = file
        self.line = line
        self.column = column
        self.column_name = column_name
        where = file
        if file and line:
            where += ":%d" % line
            if column:
                where += ":%d" % column
        if column_name:
            where += " (%s)" % column_name if where else column_name
        super().__init__("%s: %s" % (where, message) if where else message)

    @property
    def status_name(self):
        return _STATUS_NAMES.get(self.status, str(self.status))


_STATUS_NAMES = {0: "GLS_OK", -1: "GLS_EINVAL", -2: "GLS_ENOMEM",
                 -3: "GLS_ERANGE", -4: "GLS_EIO", -5: "GLS_EFORMAT",
                 -6: "GLS_EDIVERGE", -7: "GLS_ENOCONV", -8: "GLS_ENODATA",
                 -9: "GLS_EUNSUPPORTED"}


def diag():
    """A cleared gls_diag for one call."""
    d = Diag()
    lib.gls_diag_clear(ctypes.byref(d))
    return d


def _text(b):
    return b.decode("utf-8", "replace")


def check(status, d=None, context=None):
    """Raises Error for a failed status, with d's message (or
    gls_strerror's) and place; returns None for GLS_OK."""
    if status == 0:
        return
    message = _text(d.message) if d is not None and d.message else ""
    if not message:
        message = _text(lib.gls_strerror(status))
    file = _text(d.file) if d is not None else ""
    if not file and context:
        file = context
    raise Error(message, status, file, d.line if d is not None else 0,
                d.column if d is not None else 0,
                _text(d.column_name) if d is not None else "")


# ---- structures ----------------------------------------------------------

PROGRESS = CFUNCTYPE(None, c_void_p, c_double)
DP = POINTER(c_double)
STATE_DIM = 8  # GLS_STATE_DIM (model.h)


class ModelParams(Structure):
    _c_name_ = "gls_model_params"
    _fields_ = [(n, c_double) for n in (
        "m1_kg", "m2_kg", "k1_n_per_m", "k2_n_per_m", "kc_n_per_m",
        "c1_n_per_m", "c2_n_per_m", "r1_kg_per_s", "r2_kg_per_s", "d1_m",
        "d2_m", "l_m", "a01_m2", "a02_m2", "rho_kg_per_m3")]


class Rk4Stats(Structure):
    _c_name_ = "gls_rk4_stats"
    _fields_ = [("steps", c_ulonglong), ("rhs_evals", c_ulonglong)]


class SimulateOptions(Structure):
    _c_name_ = "gls_simulate_options"
    _fields_ = [("fs_hz", c_double), ("steps_per_sample", c_uint),
                ("duration_s", c_double), ("warmup_s", c_double),
                ("theta", c_int), ("mass_rate_term", c_int),
                ("y0", c_double * STATE_DIM), ("progress", PROGRESS),
                ("progress_user", c_void_p)]


class SimulateOutput(Structure):
    _c_name_ = "gls_simulate_output"
    _fields_ = [("n", c_size_t), ("fs_hz", c_double), ("t_s", DP),
                ("edge_m", DP * 2), ("edge2_m", DP * 2), ("a1_m2", DP),
                ("a2_m2", DP), ("amin_m2", DP), ("flow_m3_per_s", DP),
                ("q", DP), ("ps_pa", DP)]


class SimulateStats(Structure):
    _c_name_ = "gls_simulate_stats"
    _fields_ = [("rate_hz", c_double), ("step_s", c_double),
                ("steps_per_sample", c_uint), ("work", Rk4Stats)]


class SignalOptions(Structure):
    _c_name_ = "gls_signal_options"
    _fields_ = [(n, c_double) for n in (
        "fmin_hz", "fmax_hz", "window_s", "hop_s", "voicing_threshold",
        "silence_ratio", "min_amplitude", "closed_level", "open_level",
        "oq_level")] + [("harmonics", c_uint), ("remove_trend", c_int),
                        ("progress", PROGRESS), ("progress_user", c_void_p)]


class SignalTrack(Structure):
    _c_name_ = "gls_signal_track"
    _fields_ = [("n", c_size_t), ("cap", c_size_t), ("t_s", DP),
                ("f0_hz", DP), ("env", DP), ("strength", DP), ("rms", DP),
                ("voiced", POINTER(c_ubyte))]


class SignalCycle(Structure):
    _c_name_ = "gls_signal_cycle"
    _fields_ = [("start_s", c_double), ("end_s", c_double),
                ("f0_hz", c_double), ("peak", c_double), ("peak_s", c_double),
                ("trough", c_double), ("open_quotient", c_double),
                ("voiced", c_int)]


class SignalCycles(Structure):
    _c_name_ = "gls_signal_cycles"
    _fields_ = [("n", c_size_t), ("cap", c_size_t),
                ("c", POINTER(SignalCycle))]


class Traj(Structure):
    _c_name_ = "gls_traj"
    _fields_ = [("n", c_size_t), ("fs_hz", c_double), ("t_s", DP),
                ("side_m", DP * 2), ("nmeta", c_size_t),
                ("meta_key", POINTER(c_char_p)),
                ("meta_value", POINTER(c_char_p)), ("meta_cap", c_size_t * 2),
                ("length_m", DP)]


class TrajColumn(Structure):
    _c_name_ = "gls_traj_column"
    _fields_ = [("name", c_char_p), ("values", DP), ("format", c_char_p)]


class Table(Structure):
    _c_name_ = "gls_table"
    _fields_ = [("rows", c_size_t), ("cols", c_size_t),
                ("names", POINTER(c_char_p)), ("present", POINTER(c_int)),
                ("data", DP), ("line", POINTER(c_size_t)),
                ("nmeta", c_size_t), ("meta_key", POINTER(c_char_p)),
                ("meta_value", POINTER(c_char_p)),
                ("file_columns", c_size_t), ("header_line", c_size_t),
                ("column", POINTER(c_size_t)),
                ("meta_line", POINTER(c_size_t))]


class InvertFastOptions(Structure):
    _c_name_ = "gls_invert_fast_options"
    _fields_ = [("max_passes", c_uint), ("phase_tol_cycles", c_double),
                ("amp_tol", c_double)]


class InvertPaperOptions(Structure):
    _c_name_ = "gls_invert_paper_options"
    _fields_ = [("max_iterations", c_uint), ("step", c_double),
                ("f0_tol", c_double), ("env_tol", c_double)]


class PsScaleOptions(Structure):
    _c_name_ = "gls_ps_scale_options"
    _fields_ = [("scale", c_int), ("reference_pa", c_double),
                ("reference_rel_sd", c_double), ("reference_t0_s", c_double),
                ("reference_t1_s", c_double), ("tissue_scale", c_double),
                ("mass_rule", c_int), ("calibration", c_int),
                ("calibration_rel_sd", c_double), ("rest_ensemble", c_int),
                ("noise_refits", c_uint)]


class InvertOptions(Structure):
    _c_name_ = "gls_invert_options"
    _fields_ = [("struct_size", c_size_t), ("method", c_void_p), ("q_min", c_double),
                ("q_max", c_double), ("steps_per_sample", c_uint),
                ("ps_mean_window_s", c_double),
                ("f0_bar", c_double), ("env_bar", c_double),
                ("phase_bar_cycles", c_double),
                ("rest_opening_m2", c_double),
                ("fast", InvertFastOptions), ("paper", InvertPaperOptions),
                ("progress", PROGRESS), ("progress_user", c_void_p),
                ("observable", c_int), ("ps_resolution", c_int),
                ("rest_opening_a02_m2", c_double), ("fit_kind", c_int),
                ("rest_a02_tied", c_int), ("ps_scale", PsScaleOptions)]


class InvertResult(Structure):
    _c_name_ = "gls_invert_result"
    _fields_ = [("struct_size", c_size_t), ("nframes", c_size_t), ("t_s", DP), ("f0_exp_hz", DP),
                ("f0_model_hz", DP), ("env_exp_m", DP), ("env_model_m", DP),
                ("q", DP), ("ps_pa", DP), ("ps_mean_pa", DP),
                ("flags", POINTER(c_uint)), ("n", c_size_t),
                ("fs_hz", c_double), ("exp_m", DP), ("fit_m", DP),
                ("converged", c_int), ("iterations", c_uint),
                ("simulations", c_ulong), ("rk4_steps", c_ulonglong),
                ("correlation", c_double), ("f0_rel_rms", c_double),
                ("env_rel_rms", c_double), ("phase_rms_cycles", c_double),
                ("phase_err_cycles", DP),
                ("elapsed_s", c_double), ("steps_per_sample", c_uint),
                ("two_sided", c_int), ("q_asym", DP), ("exp_right_m", DP),
                ("fit_right_m", DP), ("correlation_left", c_double),
                ("correlation_right", c_double),
                ("phase_lr_exp_deg", c_double),
                ("phase_lr_model_deg", c_double),
                ("rest_opening_m2", c_double), ("rest_fitted", c_int),
                ("open_quotient_exp", c_double * 2),
                ("open_quotient_model", c_double * 2),
                ("q_lo", DP), ("q_hi", DP), ("ps_lo_pa", DP), ("ps_hi_pa", DP),
                ("q_asym_lo", DP), ("q_asym_hi", DP), ("q_right_lo", DP),
                ("q_right_hi", DP),
                ("d_ln_ps_d_ln_mm_per_px", c_double),
                ("note", c_char * 512),
                ("status", c_char * 256),
                ("reach", c_uint), ("rest_pressed_limit_m2", c_double),
                ("open_quotient_floor", c_double),
                ("ps_median_pa", c_double), ("reach_text", c_char * 512),
                ("observable", c_int), ("ps_resolution", c_int),
                ("rest_opening_a02_m2", c_double),
                ("rest_a01_lo_m2", c_double), ("rest_a01_hi_m2", c_double),
                ("rest_a02_lo_m2", c_double), ("rest_a02_hi_m2", c_double),
                ("rest_a01_a02_corr", c_double),
                ("fit_kind", c_int), ("fit_kind_text", c_char * 200),
                ("whole_cycles", c_size_t), ("cycles_per_frame", c_double),
                ("limit_cycle", c_int), ("limit_text", c_char * 200),
                ("ps_rel", DP), ("ps_rel_lo", DP), ("ps_rel_hi", DP),
                ("ps_model_pa", DP), ("ps_scale", DP), ("length_m", DP),
                ("ps_scale_source", c_int), ("mass_rule", c_int),
                ("calibration", c_int), ("calibration_rel_sd", c_double),
                ("ps_scale_factor", c_double), ("ps_scale_lo", c_double),
                ("ps_scale_hi", c_double), ("length_median_m", c_double),
                ("ps_rest_rel_sd", c_double), ("ps_scale_text", c_char * 400),
                ("mass_rule_text", c_char * 240),
                ("length_warning", c_char * 240), ("rest_source", c_int),
                ("noise_refits", c_uint), ("ps_noise_rel_sd", c_double)]


class ParamsInfo(Structure):
    _c_name_ = "gls_params_info"
    _fields_ = [("source", c_char_p), ("side", c_char_p),
                ("method", c_char_p), ("nmeta", c_size_t),
                ("meta_keys", POINTER(c_char_p)),
                ("meta_values", POINTER(c_char_p))]


PARAMS_COLUMNS = 38  # GLS_PARAMS_COLUMNS (params.h)


class Params(Structure):
    _c_name_ = "gls_params"
    _fields_ = [("n", c_size_t), ("col", DP * PARAMS_COLUMNS),
                ("side", c_char_p), ("table", POINTER(Table))]


MEASURE_COUNT = 12  # GLS_MEASURE_COUNT (measures.h)


class MeasuresOptions(Structure):
    _c_name_ = "gls_measures_options"
    _fields_ = [("level", c_double), ("signal", SignalOptions)]


class MeasuresCycle(Structure):
    _c_name_ = "gls_measures_cycle"
    _fields_ = [("t_start_s", c_double), ("t_end_s", c_double),
                ("value", c_double * MEASURE_COUNT)]


class MeasuresResult(Structure):
    _c_name_ = "gls_measures_result"
    _fields_ = [("n", c_size_t), ("cycle", POINTER(MeasuresCycle)),
                ("median", c_double * MEASURE_COUNT),
                ("jitter_percent", c_double), ("shimmer_percent", c_double),
                ("f0_mean_hz", c_double), ("f0_sd_hz", c_double),
                ("f0_min_hz", c_double), ("f0_max_hz", c_double),
                ("jitter_trend_percent", c_double),
                ("jitter_detrended_percent", c_double),
                ("samples_per_cycle", c_double)]


class Clip(Structure):
    _c_name_ = "gls_clip"
    _fields_ = [("width", c_size_t), ("height", c_size_t), ("n", c_size_t),
                ("data", POINTER(c_ubyte)), ("fps_container", c_double),
                ("colour", c_int), ("codec", c_char * 32),
                ("format", c_char * 32)]


class GlottisOptions(Structure):
    _c_name_ = "gls_glottis_options"
    _fields_ = [("have_roi", c_int), ("roi_x", c_size_t),
                ("roi_y", c_size_t), ("roi_w", c_size_t), ("roi_h", c_size_t),
                ("locate_frames", c_size_t), ("edge_level", c_double),
                ("drift_window", c_size_t), ("have_midline", c_int),
                ("midline_x", c_double * 2), ("midline_y", c_double * 2)]


class GlottisSeries(Structure):
    _c_name_ = "gls_glottis_series"
    _fields_ = [("n", c_size_t), ("left_px", DP), ("right_px", DP),
                ("area_px2", DP), ("area_left_px2", DP),
                ("area_right_px2", DP), ("length_px", DP), ("offset_px", DP)]


class GlottisMasksInfo(Structure):
    _c_name_ = "gls_glottis_masks_info"
    _fields_ = [("threshold", c_uint), ("mask_width", c_size_t),
                ("mask_height", c_size_t), ("scale", c_double),
                ("empty_frames", c_size_t), ("multi_blob_frames", c_size_t),
                ("dropped_frames", c_size_t), ("dropped_px", c_size_t),
                ("grey_px", c_size_t), ("subpixel_rows", c_int)]


class GlottisTrajOptions(Structure):
    _c_name_ = "gls_glottis_traj_options"
    _fields_ = [("fs_hz", c_double), ("fps_source", c_char_p),
                ("mm_per_px", c_double), ("mm_per_px_source", c_char_p),
                ("mm_per_px_rel_sd", c_double), ("swap_sides", c_int),
                ("frame_offset", c_size_t), ("source", c_char_p),
                ("masks", c_char_p), ("masks_info", POINTER(GlottisMasksInfo)),
                ("agreement", c_void_p)]


GLOTTIS_TRAJ_MAX_COLUMNS = 7  # GLS_GLOTTIS_TRAJ_MAX_COLUMNS (glottis_traj.h)


class GlottisTraj(Structure):
    _c_name_ = "gls_glottis_traj"
    _fields_ = [("traj", POINTER(Traj)), ("ncolumns", c_size_t),
                ("columns", TrajColumn * GLOTTIS_TRAJ_MAX_COLUMNS),
                ("values", DP)]


# The column ids the package names columns by (gls_column_id,
# glissando/columns.h): their names come from the library (column()).
COLUMN_TIME_S = 0
COLUMN_LEFT_MM = 1
COLUMN_RIGHT_MM = 2
COLUMN_LEFT_PX = 3
COLUMN_RIGHT_PX = 4
COLUMN_VOICED = 41
COLUMN_SIDE = 44
COLUMN_M1_G = 68
COLUMN_M2_G = 69
COLUMN_K1_N_PER_M = 70
COLUMN_K2_N_PER_M = 71
COLUMN_KC_N_PER_M = 72
COLUMN_FLAGS = 96
COLUMN_Q = 26
COLUMN_PS_CMH2O = 27
COLUMN_Q_ASYM = 28
COLUMN_A0_MM2 = 79
COLUMN_A02_MM2 = 81
COLUMN_COUNT = 97  # GLS_COLUMN_COUNT
MEASURE_JITTER_PERCENT = 10  # GLS_MEASURE_JITTER_PERCENT (measures.h)
MEASURE_SHIMMER_PERCENT = 11  # GLS_MEASURE_SHIMMER_PERCENT


# ---- one recording through every stage (glissando/pipeline.h) -----------


class PipelineInput(Structure):
    _c_name_ = "gls_pipeline_input"
    _fields_ = [("input", c_char_p), ("kind", c_int), ("fps", c_double),
                ("mm_per_px", c_double), ("side", c_char_p), ("swap", c_int),
                ("masks", c_char_p)]


class PipelineInvertOptions(Structure):
    _c_name_ = "gls_pipeline_invert_options"
    _fields_ = [("struct_size", c_size_t), ("invert", InvertOptions),
                ("analysis", SignalOptions), ("side", c_int),
                ("observable_given", c_int), ("method", c_char_p),
                ("side_option", c_char_p), ("method_option", c_char_p),
                ("more_passes_option", c_char_p), ("source", c_char_p)]


class PipelineOptions(Structure):
    _c_name_ = "gls_pipeline_options"
    _fields_ = [("struct_size", c_size_t), ("input", PipelineInput),
                ("input_path", c_char_p), ("dir", c_char_p), ("report", c_char_p),
                ("invert", PipelineInvertOptions), ("on_stage", c_void_p),
                ("on_fit", c_void_p), ("ctx", c_void_p)]


class PipelineResult(Structure):
    _c_name_ = "gls_pipeline_result"
    _fields_ = [("failed", c_int), ("status", c_int), ("diag", Diag),
                ("all", c_void_p), ("warnings", c_void_p),
                ("trajectory", c_char * 4200)]


STRUCTURES = [ModelParams, Rk4Stats, SimulateOptions, SimulateOutput,
              SimulateStats, SignalOptions, SignalTrack, SignalCycle,
              SignalCycles, Traj, TrajColumn, Table, InvertFastOptions,
              InvertPaperOptions, PsScaleOptions, InvertOptions, InvertResult, ParamsInfo,
              Params, MeasuresOptions, MeasuresCycle, MeasuresResult, Clip,
              GlottisOptions, GlottisSeries, GlottisMasksInfo,
              GlottisTrajOptions, GlottisTraj, Diag, PipelineInput,
              PipelineInvertOptions, PipelineOptions, PipelineResult]

# ---- prototypes ----------------------------------------------------------

_P = POINTER
_DIAG = _P(Diag)


def _proto(name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)


_STATUS = c_int
# Every function the package calls, with its ctypes signature: checked
# against the prototypes of include/glissando/ by
# python/tests/test_signatures.py.
PROTOTYPES = [
    ("gls_strerror", c_char_p, [c_int]),
    ("gls_diag_clear", None, [_DIAG]),
    ("gls_model_params_standard", ModelParams, []),
    ("gls_ps_scale_name", c_char_p, [c_int]),
    ("gls_mass_rule_name", c_char_p, [c_int]),
    ("gls_calibration_name", c_char_p, [c_int]),
    ("gls_calibration_default_rel_sd", c_double, [c_int]),
    # schedules and simulation
    ("gls_schedule_alloc_ramp", _STATUS,
     [_P(c_void_p), c_double, c_double, c_double, c_double, c_double,
      c_double, c_int, _DIAG]),
    ("gls_schedule_alloc_knots", _STATUS,
     [_P(c_void_p), c_size_t, DP, DP, DP, DP, _DIAG]),
    ("gls_schedule_csv_read", _STATUS, [c_char_p, _P(c_void_p), _DIAG]),
    ("gls_schedule_ramp_parse", _STATUS, [c_char_p, _P(c_int)]),
    ("gls_schedule_end_s", c_double, [c_void_p]),
    ("gls_schedule_kind", c_char_p, [c_void_p]),
    ("gls_schedule_free", None, [c_void_p]),
    ("gls_simulate_default_options", SimulateOptions, []),
    ("gls_simulate_default_steps_per_sample", c_uint, [c_double]),
    ("gls_simulate_options_check", _STATUS, [_P(SimulateOptions), _DIAG]),
    ("gls_simulate_samples", c_size_t, [_P(SimulateOptions)]),
    ("gls_simulate_output_alloc", _STATUS,
     [_P(_P(SimulateOutput)), c_size_t]),
    ("gls_simulate_output_free", None, [_P(SimulateOutput)]),
    ("gls_simulate_observed", None, [_P(SimulateOutput), c_int, c_int, DP]),
    ("gls_simulate", _STATUS,
     [_P(ModelParams), c_void_p, _P(SimulateOptions), _P(SimulateOutput),
      _P(SimulateStats), _DIAG]),
    ("gls_camera_apply", _STATUS, [DP, c_size_t, c_double, c_double,
                                   c_ulong]),
    # signal analysis
    ("gls_signal_default_options", SignalOptions, []),
    ("gls_signal_options_check", _STATUS, [_P(SignalOptions), _DIAG]),
    ("gls_signal_alloc", _STATUS,
     [_P(c_void_p), c_double, c_size_t, _P(SignalOptions), _DIAG]),
    ("gls_signal_free", None, [c_void_p]),
    ("gls_signal_get_options", SignalOptions, [c_void_p]),
    ("gls_signal_frames", c_size_t, [c_void_p, c_size_t]),
    ("gls_signal_frame_time", c_double, [c_void_p, c_size_t]),
    ("gls_signal_max_cycles", c_size_t, [c_void_p, c_size_t]),
    ("gls_signal_track_alloc", _STATUS, [_P(_P(SignalTrack)), c_size_t]),
    ("gls_signal_track_free", None, [_P(SignalTrack)]),
    ("gls_signal_cycles_alloc", _STATUS, [_P(_P(SignalCycles)), c_size_t]),
    ("gls_signal_cycles_free", None, [_P(SignalCycles)]),
    ("gls_signal_analyze", _STATUS,
     [c_void_p, DP, c_size_t, _P(SignalTrack), _P(SignalCycles), _DIAG]),
    ("gls_signal_phase_difference", _STATUS,
     [_P(SignalCycles), _P(SignalCycles), DP, DP, _P(c_size_t)]),
    # column names and the formats' columns
    ("gls_column_name", c_char_p, [c_int]),
    ("gls_column_find", c_int, [c_char_p]),
    ("gls_simulate_csv_columns", c_size_t, []),
    ("gls_simulate_csv_column_name", c_char_p, [c_size_t]),
    ("gls_simulate_csv_column_values", _STATUS,
     [_P(SimulateOutput), c_size_t, DP]),
    ("gls_signal_frames_column_name", c_char_p, [c_size_t, c_int]),
    ("gls_signal_cycles_column_name", c_char_p, [c_size_t, c_int]),
    ("gls_measures_area_column", c_char_p, [c_size_t]),
    ("gls_measures_side_column", c_char_p, [c_size_t, c_int]),
    ("gls_measures_csv_column_name", c_char_p, [c_size_t]),
    ("gls_params_fit_columns", c_size_t, [_P(InvertResult)]),
    ("gls_params_fit_column_name", c_char_p, [_P(InvertResult), c_size_t]),
    ("gls_params_fit_column_values", _STATUS,
     [_P(InvertResult), c_size_t, DP]),
    # trajectories and tables
    ("gls_traj_alloc", _STATUS, [_P(_P(Traj)), c_size_t, c_double, c_int,
                                 c_int]),
    ("gls_traj_free", None, [_P(Traj)]),
    ("gls_traj_meta_set", _STATUS, [_P(Traj), c_char_p, c_char_p]),
    ("gls_traj_carried", c_char_p, [_P(Traj), c_char_p]),
    ("gls_traj_meta", c_char_p, [_P(Traj), c_char_p]),
    ("gls_traj_check", _STATUS, [_P(Traj), _DIAG]),
    ("gls_traj_read", _STATUS, [c_char_p, _P(_P(Traj)), _DIAG]),
    ("gls_traj_write_columns", _STATUS,
     [c_char_p, _P(Traj), _P(c_char_p), c_size_t, _P(TrajColumn), c_size_t,
      c_void_p, _DIAG]),
    ("gls_table_read", _STATUS,
     [c_char_p, _P(c_char_p), _P(c_int), c_size_t, _P(_P(Table)), _DIAG]),
    ("gls_table_free", None, [_P(Table)]),
    # inversion and its tables
    ("gls_invert_default_options", InvertOptions, []),
    ("gls_invert_method_parse", _STATUS, [c_char_p, _P(c_void_p)]),
    ("gls_invert_method_at", c_void_p, [c_size_t]),
    ("gls_invert_method_name", c_char_p, [c_void_p]),
    ("gls_invert_method_iterations_name", c_char_p, [c_void_p]),
    ("gls_invert_side_parse", _STATUS, [c_char_p, _P(c_int)]),
    ("gls_observable_parse", _STATUS, [c_char_p, _P(c_int)]),
    ("gls_observable_name", c_char_p, [c_int]),
    ("gls_invert_side_name", c_char_p, [c_int]),
    ("gls_invert_traj", _STATUS,
     [_P(Traj), c_int, _P(InvertOptions), _P(SignalOptions),
      _P(_P(InvertResult)), _P(c_int), _P(c_int), _DIAG]),
    ("gls_invert_result_free", None, [_P(InvertResult)]),
    ("gls_invert_verdict_text", None,
     [_P(InvertResult), c_char_p, c_char_p, c_char_p, c_char_p, c_size_t]),
    ("gls_params_columns_of", c_size_t, [_P(InvertResult)]),
    ("gls_params_column_present", c_int, [_P(InvertResult), c_int]),
    ("gls_params_column_name", c_char_p, [c_int]),
    ("gls_params_column_format", c_char_p, [c_int]),
    ("gls_params_column_values", _STATUS, [_P(InvertResult), c_int, DP]),
    ("gls_params_flags_text", c_char_p, [c_uint, c_char_p, c_size_t]),
    ("gls_params_summary_json", c_void_p,
     [_P(InvertResult), _P(ParamsInfo), c_void_p]),
    ("gls_params_summary_free", None, [c_void_p]),
    # warnings as data (glissando/warning.h, glissando/pipeline.h)
    ("gls_warning_list_alloc", c_void_p, []),
    ("gls_warning_list_free", None, [c_void_p]),
    ("gls_warning_list_json", c_void_p, [c_void_p, c_size_t]),
    ("gls_warning_json_free", None, [c_void_p]),
    ("gls_pipeline_invert_warnings", _STATUS,
     [_P(InvertResult), _P(Traj), c_char_p, c_char_p, c_char_p, c_void_p]),
    ("gls_params_write_file", _STATUS,
     [c_char_p, _P(InvertResult), _P(ParamsInfo), _DIAG]),
    ("gls_params_read", _STATUS, [c_char_p, _P(_P(Params)), _DIAG]),
    ("gls_params_free", None, [_P(Params)]),
    # measures
    ("gls_measures_default_options", MeasuresOptions, []),
    ("gls_measures_name", c_char_p, [c_int]),
    ("gls_measures_compute", _STATUS,
     [DP, DP, DP, c_size_t, c_double, _P(MeasuresOptions),
      _P(_P(MeasuresResult)), _DIAG]),
    ("gls_measures_free", None, [_P(MeasuresResult)]),
    # video and the glottis
    ("gls_video_read", _STATUS, [c_char_p, c_void_p, _P(_P(Clip)), _DIAG]),
    ("gls_clip_free", None, [_P(Clip)]),
    ("gls_glottis_default_options", GlottisOptions, []),
    ("gls_glottis_options_check", _STATUS,
     [_P(GlottisOptions), c_size_t, c_size_t, _DIAG]),
    ("gls_glottis_extract", _STATUS,
     [_P(Clip), _P(GlottisOptions), _P(c_void_p), _DIAG]),
    ("gls_glottis_from_masks", _STATUS,
     [_P(Clip), _P(Clip), c_void_p, _P(GlottisOptions), c_void_p,
      _P(c_void_p), _DIAG]),
    ("gls_glottis_get_series", GlottisSeries, [c_void_p]),
    ("gls_glottis_traj_default_options", GlottisTrajOptions, []),
    ("gls_glottis_to_traj", _STATUS,
     [c_void_p, _P(Clip), _P(GlottisTrajOptions), _P(_P(GlottisTraj)),
      _DIAG]),
    ("gls_glottis_traj_write", _STATUS,
     [c_char_p, _P(GlottisTraj), c_void_p, _DIAG]),
    ("gls_glottis_traj_free", None, [_P(GlottisTraj)]),
    ("gls_glottis_free", None, [c_void_p]),
    # one recording through every stage
    ("gls_pipeline_kind_of", c_int, [c_char_p]),
    ("gls_pipeline_kind_name", c_char_p, [c_int]),
    ("gls_pipeline_stage_name", c_char_p, [c_int]),
    ("gls_pipeline_default_options", PipelineOptions, []),
    ("gls_pipeline_run", _STATUS, [_P(PipelineOptions), _P(PipelineResult)]),
    ("gls_pipeline_clear", None, [_P(PipelineResult)]),
    ("gls_pipeline_stamp", c_int, [_P(PipelineInput), c_char_p, c_size_t]),
    ("gls_pipeline_status_write", _STATUS,
     [c_char_p, c_char_p, c_char_p, c_char_p, c_char_p, c_void_p, c_void_p, _DIAG]),
    ("gls_version", c_char_p, []),
    ("gls_pipeline_folder_name", None,
     [c_char_p, _P(c_char_p), c_size_t, c_char_p, c_size_t]),
]
for _name, _res, _args in PROTOTYPES:
    _proto(_name, _res, *_args)

# What the glissando program does once in main, for the same reasons: the
# library checks every GSL return itself (GSL's default handler would abort
# the Python process), and FFmpeg's messages are quoted in the library's
# diagnostics instead of printed.
lib.gsl_set_error_handler_off.restype = c_void_p
lib.gsl_set_error_handler_off()
lib.gls_video_log_capture.restype = None
lib.gls_video_log_capture()

CARRIED_KEYS = []
for _k in (c_char_p * 8).in_dll(lib, "gls_traj_carried_keys"):
    if _k is None:
        break
    CARRIED_KEYS.append(_k.decode())


def column(c):
    """The name of column id c (COLUMN_*): the library's spelling."""
    name = lib.gls_column_name(c)
    if name is None:
        raise ValueError("no column id %d" % c)
    return name.decode()
