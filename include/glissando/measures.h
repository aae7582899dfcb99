/* glissando — glottal-area-waveform (GAW) measures per cycle and per
 * recording: open, closing, speed, rate and asymmetry quotients, speed
 * index, left/right amplitude symmetry and phase asymmetry, glottal gap
 * index, jitter and shimmer of the area waveform, f0. The definitions
 * and their sources are in docs/measures.md.
 *
 * The cycles are those of gls_signal_cycles_find (src/analysis/cycles.c)
 * on the area waveform; within each, the opening and closing instants are
 * the crossings of trough + level (peak - trough) before and after the
 * peak, linearly interpolated between samples. The library is
 * unit-agnostic: area in mm^2, px^2 or a displacement (a fitted model's
 * trajectory) gives the same unit-free quotients. */
#ifndef GLISSANDO_MEASURES_H
#define GLISSANDO_MEASURES_H

#include <stddef.h>
#include <stdio.h>

#include "glissando/signal.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The measures, in output order: X(ENUM_SUFFIX, name). The names are the
 * CSV column names and the JSON keys. */
#define GLS_MEASURES_LIST(X)                                                  \
    X(F0_HZ, f0_hz)                                                           \
    X(OPEN_QUOTIENT, open_quotient)                                           \
    X(CLOSING_QUOTIENT, closing_quotient)                                     \
    X(SPEED_QUOTIENT, speed_quotient)                                         \
    X(SPEED_INDEX, speed_index)                                               \
    X(RATE_QUOTIENT, rate_quotient)                                           \
    X(ASYMMETRY_QUOTIENT, asymmetry_quotient)                                 \
    X(AMPLITUDE_SYMMETRY_INDEX, amplitude_symmetry_index)                     \
    X(PHASE_ASYMMETRY_INDEX, phase_asymmetry_index)                           \
    X(GLOTTAL_GAP_INDEX, glottal_gap_index)                                   \
    X(JITTER_PERCENT, jitter_percent)                                         \
    X(SHIMMER_PERCENT, shimmer_percent)

typedef enum {
#define GLS_MEASURE_ENUM_(e, name) GLS_MEASURE_##e,
    GLS_MEASURES_LIST(GLS_MEASURE_ENUM_)
#undef GLS_MEASURE_ENUM_
    GLS_MEASURE_COUNT
} gls_measure;

/* Returns the name of measure m ("open_quotient", ...), or NULL if m is
 * out of range. Static storage. */
const char *gls_measures_name(gls_measure m);

/* Settings. Take gls_measures_default_options() and change fields. */
typedef struct {
    double level;   /* open/closed threshold as a fraction of the cycle's
                       peak-to-trough range above its trough, in [0, 0.5)
                       (default 0.05) */
    gls_signal_options signal; /* cycle detection (f0 range); defaults as
                       gls_signal_default_options, closed_level NaN (a
                       glottal gap is not "open") */
} gls_measures_options;

gls_measures_options gls_measures_default_options(void);

/* One cycle: from its opening instant to one period later. */
typedef struct {
    double t_start_s, t_end_s;          /* s from the first sample */
    double value[GLS_MEASURE_COUNT];    /* NaN where not defined (no
                                           closure found, no sides, first
                                           cycle of a run for jitter and
                                           shimmer) */
} gls_measures_cycle;

/* Per-cycle values and the recording's summary; one allocation. */
typedef struct {
    size_t n;                       /* cycles */
    gls_measures_cycle *cycle;
    double median[GLS_MEASURE_COUNT]; /* median over the cycles' finite
                                       values; NaN if none */
    double jitter_percent;   /* recording: mean |T_i - T_(i-1)| over
                                consecutive cycle pairs / mean T, x 100 */
    double shimmer_percent;  /* same with the amplitudes A (peak - trough) */
    double f0_mean_hz, f0_sd_hz, f0_min_hz, f0_max_hz; /* of 1 / T_i */
    /* What inflates jitter beyond the voice's own: the f0 trend's share
     * (mean |m_i| / mean T x 100, m_i the mean of T_i - T_(i-1) over the
     * 4 pairs on either side of i: a glide's steady change), the
     * jitter about that trend (mean |T_i - T_(i-1) - m_i| / mean T x
     * 100), and the samples per period (fs x median T). */
    double jitter_trend_percent, jitter_detrended_percent, samples_per_cycle;
} gls_measures_result;

/* Measures the area waveform area (n samples at fs_hz). left and right
 * (either may be NULL; both are needed for the left/right measures) are
 * the partial areas of each fold or each edge's distance from the
 * midline, n samples each. Writes a new result to *out (free with
 * gls_measures_free); a signal without cycles gives n = 0 and NaN
 * summaries. Returns GLS_OK; GLS_EINVAL for NULL area/out or fs_hz <= 0;
 * GLS_ERANGE for a bad level or signal option (diag says which) or a
 * non-finite sample (diag->line is its 1-based index); GLS_ENOMEM. */
gls_status gls_measures_compute(const double *area, const double *left,
                                const double *right, size_t n, double fs_hz,
                                const gls_measures_options *o,
                                gls_measures_result **out, gls_diag *diag);

/* Frees r; NULL is allowed. */
void gls_measures_free(gls_measures_result *r);

/* ---- measure's files -----------------------------------------------------
 * The input: a trajectory CSV with an area waveform (the first of the
 * area columns present, unless the caller names one) and, if a pair of
 * side columns is present, the first such pair; without an area column,
 * the glottal width left + right of the edge pairs (import-contours'
 * trajectories). The output: one row per cycle, cycle (1, 2, ...),
 * t_start_s, t_end_s, then the measures under gls_measures_name, "nan"
 * where a measure is not defined. */

/* Returns the name of the i-th area column looked for (glottal_area_mm2,
 * glottal_area_px2, model_mm), or NULL past the last. */
const char *gls_measures_area_column(size_t i);

/* Returns the name of side (0 left, 1 right) of the i-th pair of side
 * columns looked for, partial areas first (left_area_mm2,
 * glottal_area_left_mm2, ... in mm^2 and px^2), then edge distances
 * (left_mm, left_px), or NULL past the last pair. */
const char *gls_measures_side_column(size_t i, int side);

/* Returns non-zero if the i-th pair of side columns are edge distances
 * (whose sum, the glottal width, serves as the waveform without an area
 * column). */
int gls_measures_side_pair_is_edges(size_t i);

/* What the output's metadata says of its input. */
typedef struct {
    const char *source;        /* the input's path, as given */
    const char *area_column;   /* the waveform's column (or the sum used) */
    const char *left_column;   /* the side columns used, or NULL: none */
    const char *right_column;
    double fs_hz;              /* the input's rate (Hz) */
    double level;              /* the open/closed threshold used */
    double t0_s;               /* the input's first time (added to the
                                  cycles' times) */
} gls_measures_csv_info;

/* Returns the name of column i of the output (0 cycle, 1 t_start_s,
 * 2 t_end_s, then the measures), or NULL past the last. */
const char *gls_measures_csv_column_name(size_t i);

/* Writes r as measure's CSV to fp (not closed): the title, the metadata
 * source=, area_column=, sides=, fs_hz=, level=, the header and one row
 * per cycle (times with 9 decimals, measures with 6 significant digits).
 * Returns GLS_OK, GLS_EINVAL for NULL arguments, or GLS_EIO if the stream
 * reports an error. */
gls_status gls_measures_write(FILE *fp, const gls_measures_result *r,
                              const gls_measures_csv_info *info);

#ifdef __cplusplus
}
#endif

#endif
