/* glissando — parameter tables: the per-frame result of an inversion as a
 * CSV file (SPEC §4), which `invert` and `verify` write and `plot` reads
 * back. One list of columns (src/inversion/params.c) serves both directions.
 *
 * The file: '#' comment lines with the title and the metadata side=,
 * method=, converged=, correlation=, simulations=, fs_hz= and
 * steps_per_sample=, and the scale of Ps: ps_scale= (gls_ps_scale_name),
 * ps_scale_rests_on=, ps_scale_factor= and ps_scale_interval=LO,HI (its
 * 95 % range), mass_rule=, calibration=; the header; one row per analysis frame with the
 * columns of gls_params_column in order (the right side's only after a
 * two-sided fit; file units: s, Hz, mm, cm H2O,
 * g, N/m), then flags (ok, or the frame's GLS_FRAME_* names joined by
 * '+'); "nan" where a frame has no value. In memory everything is SI. */
#ifndef GLISSANDO_PARAMS_H
#define GLISSANDO_PARAMS_H

#include <stddef.h>
#include <stdio.h>

#include "glissando/invert.h"
#include "glissando/status.h"
#include "glissando/table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The numeric columns, in file order. */
typedef enum {
    GLS_PARAMS_TIME = 0,   /* time_s: frame centre (s) */
    GLS_PARAMS_F0_EXP,     /* f0_exp_hz: f0 of the recording (Hz) */
    GLS_PARAMS_F0_MODEL,   /* f0_model_hz: f0 of the fitted model (Hz) */
    GLS_PARAMS_ENV_EXP,    /* env_exp_mm: envelope of the recording (m) */
    GLS_PARAMS_ENV_MODEL,  /* env_model_mm: envelope of the model (m) */
    GLS_PARAMS_Q,          /* Q: tension factor (k = k0 Q, m = m0 / Q) */
    GLS_PARAMS_PS,         /* ps_cmH2O: subglottal pressure (Pa) */
    GLS_PARAMS_PS_MEAN,    /* ps_mean_cmH2O: its sliding mean (Pa) */
    GLS_PARAMS_M1,         /* m1_g: lower mass (kg) */
    GLS_PARAMS_M2,         /* m2_g: upper mass (kg) */
    GLS_PARAMS_K1,         /* k1_N_per_m: lower stiffness (N/m) */
    GLS_PARAMS_K2,         /* k2_N_per_m: upper stiffness (N/m) */
    GLS_PARAMS_KC,         /* kc_N_per_m: coupling stiffness (N/m) */
    /* Written only after a two-sided fit (the right side: Q_R = Q q_asym,
     * k = k0 Q_R, m = m0 / Q_R): */
    GLS_PARAMS_Q_RIGHT,    /* Q_right: the right side's tension factor */
    GLS_PARAMS_Q_ASYM,     /* q_asym: Q_right / Q */
    GLS_PARAMS_M1_RIGHT,   /* m1_right_g (kg) */
    GLS_PARAMS_M2_RIGHT,   /* m2_right_g (kg) */
    GLS_PARAMS_K1_RIGHT,   /* k1_right_N_per_m (N/m) */
    GLS_PARAMS_K2_RIGHT,   /* k2_right_N_per_m (N/m) */
    GLS_PARAMS_KC_RIGHT,   /* kc_right_N_per_m (N/m) */
    /* Always written (after the right side's, if any): the rest opening
     * the model ran with, fitted or given (constant over the recording): */
    GLS_PARAMS_A0,         /* a0_mm2: a01, the lower mass's, both sides (m^2) */
    GLS_PARAMS_XI0,        /* xi0_mm: its rest half-width a01 / (2 l) (m) */
    GLS_PARAMS_A02,        /* a02_mm2: the upper mass's rest opening (m^2) */
    GLS_PARAMS_XI02,       /* xi02_mm: its rest half-width a02 / (2 l) (m) */
    /* 95 % intervals (nan at unfitted frames; absent after a
     * method that computes none, the paper method): */
    GLS_PARAMS_Q_LO,       /* Q_lo */
    GLS_PARAMS_Q_HI,       /* Q_hi */
    GLS_PARAMS_PS_LO,      /* ps_lo_cmH2O (Pa) */
    GLS_PARAMS_PS_HI,      /* ps_hi_cmH2O (Pa) */
    /* Only after a two-sided fit, the intervals of q_asym and of the
     * right side's Q: */
    GLS_PARAMS_Q_ASYM_LO,  /* q_asym_lo */
    GLS_PARAMS_Q_ASYM_HI,  /* q_asym_hi */
    GLS_PARAMS_Q_RIGHT_LO, /* Q_right_lo */
    GLS_PARAMS_Q_RIGHT_HI, /* Q_right_hi */
    /* Ps in two parts (every fit): */
    GLS_PARAMS_PS_REL,     /* ps_rel: Ps / its mean over the fitted frames */
    GLS_PARAMS_PS_REL_LO,  /* ps_rel_lo (with intervals) */
    GLS_PARAMS_PS_REL_HI,  /* ps_rel_hi */
    GLS_PARAMS_PS_MODEL,   /* ps_model_cmH2O: the fitted model's own Ps
                              (SH95's tissue, the seed's rule) (Pa) */
    GLS_PARAMS_PS_SCALE,   /* ps_scale: ps_cmH2O / ps_model_cmH2O, the
                              tissue's scale; masses and stiffnesses above
                              are the model's times it */
    GLS_PARAMS_LENGTH,     /* glottal_length_mm: the recording's vibrating
                              length at the frame (m) */
    GLS_PARAMS_COLUMNS     /* how many */
} gls_params_column;

/* Returns the header name of column c (e.g. "env_exp_mm"), or NULL if c
 * is not a column. */
const char *gls_params_column_name(gls_params_column c);

/* What the title and metadata say besides the result itself. */
typedef struct {
    const char *source;    /* the recording's file (all three required) */
    const char *side;      /* left, right or mean */
    const char *method;    /* fast or paper */
    /* Further '# key=value' lines after side= (the recording's calibration
     * and conventions, say): nmeta keys and values, none holding a line
     * break. */
    size_t nmeta;
    const char *const *meta_keys;
    const char *const *meta_values;
} gls_params_info;

/* Writes the parameter table of r to fp (not closed): masses and
 * stiffnesses from Q and the standard model (gls_model_params_standard).
 * Returns GLS_OK, GLS_EINVAL for NULL arguments, or GLS_EIO if the stream
 * reports an error. */
gls_status gls_params_write(FILE *fp, const gls_invert_result *r,
                            const gls_params_info *info);

/* Extra numbers for the summary (verify's comparison with the truth). */
typedef struct {
    size_t n;
    const char *const *keys;
    const double *values;
} gls_params_extra;

/* Returns the summary of r as JSON text (what `glissando invert --summary`
 * writes): method, convergence, iterations, simulations, correlation,
 * errors, timing, frames, info->side, info->source (left out if NULL), the
 * note, info's nmeta keys and values under "recording" (the recording's
 * carried metadata, gls_traj_carried), then extra's numbers (extra may be
 * NULL). info->side and info->method are required. The text is the
 * caller's: free it with gls_params_summary_free. NULL for bad arguments
 * or when out of memory. */
char *gls_params_summary_json(const gls_invert_result *r,
                              const gls_params_info *info,
                              const gls_params_extra *extra);

/* Frees text from gls_params_summary_json; NULL is allowed. */
void gls_params_summary_free(char *text);

/* gls_params_write to the file path, atomically (glissando/output.h:
 * nothing is left on failure). Returns GLS_OK, GLS_EINVAL or GLS_EIO with
 * diag set. */
gls_status gls_params_write_file(const char *path, const gls_invert_result *r,
                                 const gls_params_info *info, gls_diag *diag);

/* Non-zero if the table of r has column c: the right side's columns
 * (Q_right to kc_right_N_per_m, q_asym_lo to Q_right_hi) only after a
 * two-sided fit, the intervals (Q_lo to Q_right_hi) only if r has them
 * (r->q_lo not NULL), every other column always. */
int gls_params_column_present(const gls_invert_result *r, gls_params_column c);

/* Returns the number of numeric columns the table of r has. */
size_t gls_params_columns_of(const gls_invert_result *r);

/* Fills out (r->nframes values) with column c of r in the file's unit (s,
 * Hz, mm, cm H2O, g, N/m): the numbers gls_params_write prints with
 * gls_params_column_format(c); NaN where a frame has none. Returns GLS_OK
 * or GLS_EINVAL (NULL, or r has no column c). */
gls_status gls_params_column_values(const gls_invert_result *r,
                                    gls_params_column c, double *out);

/* Returns the printf conversion column c is written with ("%.6f"), or
 * NULL if c is not a column. */
const char *gls_params_column_format(gls_params_column c);

/* The flags column's text for a frame's GLS_FRAME_* bits: "ok", or their
 * names joined by '+' ("unvoiced+unfit"), into buf of cap bytes
 * (truncated). Returns buf. */
const char *gls_params_flags_text(unsigned flags, char *buf, size_t cap);

/* The fit CSV (invert --fit, SPEC §4): the fitted model's trajectory
 * beside the recording's, per sample. Its columns: time_s, then exp_mm,
 * model_mm for one side, or exp_left_mm, model_left_mm, exp_right_mm,
 * model_right_mm after a two-sided fit (mm). */

/* Returns the number of columns of r's fit CSV, time_s included (0 if r
 * is NULL). */
size_t gls_params_fit_columns(const gls_invert_result *r);

/* Returns the name of column i of r's fit CSV (0: time_s), or NULL if
 * there is no such column. */
const char *gls_params_fit_column_name(const gls_invert_result *r, size_t i);

/* Fills out (r->n values) with column i of r's fit CSV in the file's
 * unit: time in s from 0 at fs_hz, distances in mm. Returns GLS_OK, or
 * GLS_EINVAL for NULL or a column r's fit does not have. */
gls_status gls_params_fit_column_values(const gls_invert_result *r, size_t i,
                                        double *out);

/* Writes the fit CSV of r to fp (not closed): a title naming
 * info->source (its line breaks escaped) and info->side, the metadata
 * fs_hz=, correlation=, side=, info's nmeta keys and values (the
 * recording's carried metadata), per side correlation_left= and
 * correlation_right= after a two-sided fit, the header and one row per
 * sample (time with 9 decimals, distances with 6). info->method is not
 * used. Returns GLS_OK, GLS_EINVAL for NULL arguments (or no source or
 * side), GLS_ENOMEM, or GLS_EIO if the stream reports an error. */
gls_status gls_params_fit_write(FILE *fp, const gls_invert_result *r,
                                const gls_params_info *info);

/* A parameter table read back, in SI. */
typedef struct {
    size_t n;                         /* frames */
    double *col[GLS_PARAMS_COLUMNS];  /* n values each; NULL where the file
                                         has no such column; NaN where a
                                         cell says "nan" */
    const char *side;                 /* the '# side=' metadata, or NULL */
    gls_table *table;                 /* the file as read (metadata) */
} gls_params;

/* Reads the parameter table at path into *out: time_s is required, every
 * other column optional (columns are found by name, in any order; flags
 * and unknown columns are not read). Returns as gls_table_read. Free with
 * gls_params_free. */
gls_status gls_params_read(const char *path, gls_params **out,
                           gls_diag *diag);

/* Frees p; NULL is allowed. */
void gls_params_free(gls_params *p);

#ifdef __cplusplus
}
#endif

#endif
