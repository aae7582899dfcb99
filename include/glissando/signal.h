/* glissando — signal analysis of vocal-fold trajectories: the f0 contour,
 * the envelope, glottal cycles, the left/right phase difference, and the
 * metrics the inversion compares model and experiment with.
 *
 * Plan once, execute many times (as FFTW): a gls_signal_workspace is made
 * for one sampling rate, one set of parameters (window, hop, f0 range) and
 * a largest signal length; it holds the FFTW plans and every buffer, so
 * gls_signal_analyze and gls_signal_cycles_find never allocate. A workspace
 * is used by one thread at a time; different workspaces are independent.
 * (FFTW's planner is not thread-safe: create workspaces from one thread, or
 * serialise gls_signal_alloc with the program's other FFTW planning.)
 *
 * The library is unit-agnostic: the signal may be in mm, m or the sample
 * values of a WAV file; peaks and envelopes come back in the same unit.
 * Times are in s from the first sample. Methods and the reasons for the
 * defaults are in docs/analysis.md. */
#ifndef GLISSANDO_SIGNAL_H
#define GLISSANDO_SIGNAL_H

#include <stddef.h>
#include <stdio.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Analysis settings. Take gls_signal_default_options() and change fields. */
typedef struct {
    double fmin_hz;     /* lowest f0 looked for (Hz; default 80) */
    double fmax_hz;     /* highest f0 (Hz; default 1000, and at most
                           0.45 fs whatever is asked) */
    double window_s;    /* STFT window length (s); 0 (default): 4 periods
                           of fmin_hz, 50 ms at 80 Hz */
    double hop_s;       /* frame step (s; default 0.005) */
    double voicing_threshold; /* a frame is voiced when the normalised
                           autocorrelation at its period reaches this
                           (default 0.45) ... */
    double silence_ratio; /* ... and its AC rms is at least this fraction
                           of the 90th percentile over the signal's frames
                           (default 0.05) ... */
    double min_amplitude; /* ... and at least this (signal unit; default 0) */
    double closed_level; /* signal value meaning "glottis closed" for the
                           open quotient: 0 for distances from the midline
                           (default); NaN: each cycle's minimum (AC signals
                           such as EGG) */
    double open_level;  /* opening instant: rising crossing of trough +
                           open_level (peak - trough) (default 0.25) */
    double oq_level;    /* open while above closed + oq_level (peak - closed)
                           (default 0.05) */
    unsigned harmonics; /* harmonics used by the f0 estimators (default 8) */
    int remove_trend;   /* non-zero: cycles and envelope are measured on the
                           signal minus its running mean over one period of
                           fmin (for AC signals such as EGG; default 0) */
    void (*progress)(void *user, double fraction); /* called now and then
                           with the fraction done, or NULL (default) */
    void *progress_user;  /* passed to progress */
} gls_signal_options;

/* Returns the defaults described above (HGG trajectories: distances from
 * the glottal midline sampled at 2 to 20 kHz, f0 80 to 1000 Hz). */
gls_signal_options gls_signal_default_options(void);

/* The lowest fmin_hz taken: below any voice's f0, and low enough that
 * no sampling rate up to 1e7 Hz makes a period of fmin too long. */
#define GLS_SIGNAL_FMIN_LOWEST_HZ 10.0

/* Returns GLS_OK if p's settings are usable at some sampling rate (f0
 * range from GLS_SIGNAL_FMIN_LOWEST_HZ, window, hop, levels), else
 * GLS_ERANGE with diag saying which: the checks of gls_signal_alloc that
 * do not depend on the data. */
gls_status gls_signal_options_check(const gls_signal_options *p, gls_diag *diag);

typedef struct gls_signal_workspace gls_signal_workspace;

/* Allocates a workspace in *out for signals sampled at fs_hz of at most
 * max_samples samples, with parameters p (NULL: defaults; copied). Returns
 * GLS_OK; GLS_ERANGE with diag saying which setting is wrong (for example
 * a window shorter than two periods of fmin_hz, or fmin_hz >= fmax_hz);
 * GLS_ENOMEM. Free with gls_signal_free. */
gls_status gls_signal_alloc(gls_signal_workspace **out, double fs_hz,
                            size_t max_samples, const gls_signal_options *p,
                            gls_diag *diag);

/* Frees w; NULL is allowed. */
void gls_signal_free(gls_signal_workspace *w);

/* Returns the parameters in use, with window_s, hop_s and fmax_hz as
 * actually applied (window rounded to an odd number of samples, hop to a
 * whole number of samples). */
gls_signal_options gls_signal_get_options(const gls_signal_workspace *w);

/* Returns the sampling rate (Hz) and the largest signal length. */
double gls_signal_fs_hz(const gls_signal_workspace *w);
size_t gls_signal_capacity(const gls_signal_workspace *w);

/* Returns the number of analysis frames of an n-sample signal: windows
 * that fit wholly inside it (0 when n is shorter than one window). */
size_t gls_signal_frames(const gls_signal_workspace *w, size_t n);

/* Returns the centre time (s from the first sample) of frame k. */
double gls_signal_frame_time(const gls_signal_workspace *w, size_t k);

/* Returns the most cycles gls_signal_cycles_find can report for an
 * n-sample signal (cycles are at least 1/fmax_hz long). */
size_t gls_signal_max_cycles(const gls_signal_workspace *w, size_t n);

/* Frame-wise results: f0 contour and envelope. One allocation. */
typedef struct {
    size_t n;             /* frames filled in */
    size_t cap;           /* frames the arrays hold */
    double *t_s;          /* frame centre times (s from the first sample) */
    double *f0_hz;        /* f0 (Hz); NaN where unvoiced: never invented */
    double *env;          /* envelope, signal unit: the peak of the
                             average cycle around the frame (synchronous
                             folding, docs/analysis.md); NaN where
                             unvoiced */
    double *strength;     /* normalised autocorrelation at the period,
                             about 0 (noise) to 1 (periodic) */
    double *rms;          /* AC rms in the window (signal unit) */
    unsigned char *voiced;/* 1 voiced, 0 unvoiced */
} gls_signal_track;

/* Allocates a track of cap frames in *out (cap may be 0). Returns GLS_OK,
 * GLS_ENOMEM or GLS_ERANGE (too large). Free with gls_signal_track_free. */
gls_status gls_signal_track_alloc(gls_signal_track **out, size_t cap);

/* Frees t; NULL is allowed. */
void gls_signal_track_free(gls_signal_track *t);

/* One glottal cycle, from one opening instant to the next. */
typedef struct {
    double start_s, end_s; /* opening instants (s): rising crossings of
                              trough + open_level (peak - trough),
                              linearly interpolated */
    double f0_hz;          /* 1 / (end_s - start_s) */
    double peak;           /* cycle maximum, signal unit: a least-squares
                              parabola through the top of the cycle, or a
                              cosine through the largest sample and its
                              neighbours when the cycle has few samples */
    double peak_s;         /* its time (s) */
    double trough;         /* cycle minimum, signal unit */
    double open_quotient;  /* fraction of the cycle above closed +
                              oq_level (peak - closed); 1 if never closed */
    int voiced;            /* 1 unless gls_signal_analyze found the cycle
                              in unvoiced frames */
} gls_signal_cycle;

/* Cycles of a signal; one allocation. */
typedef struct {
    size_t n;              /* cycles filled in */
    size_t cap;            /* cycles the array holds */
    gls_signal_cycle *c;
} gls_signal_cycles;

/* Allocates room for cap cycles in *out. Returns GLS_OK, GLS_ENOMEM or
 * GLS_ERANGE. Free with gls_signal_cycles_free. */
gls_status gls_signal_cycles_alloc(gls_signal_cycles **out, size_t cap);

/* Frees c; NULL is allowed. */
void gls_signal_cycles_free(gls_signal_cycles *c);

/* Finds the glottal cycles of x (n samples, n <= capacity) into out, which
 * must hold gls_signal_max_cycles(w, n). Works on clips of a few cycles,
 * shorter than one STFT window. Cycles whose length is outside
 * [1/fmax_hz, 1/fmin_hz] or whose peak-to-trough range is below the
 * amplitude floors are left out. Returns GLS_OK (possibly with no cycles);
 * GLS_EINVAL for NULL arguments; GLS_ERANGE if n exceeds the capacity or
 * out is too small, or a sample is not finite (diag->line is its 1-based
 * index). */
gls_status gls_signal_cycles_find(gls_signal_workspace *w, const double *x,
                                  size_t n, gls_signal_cycles *out,
                                  gls_diag *diag);

/* Analyses x (n samples, n <= capacity): fills track (which must hold
 * gls_signal_frames(w, n) frames; track->n is set) with the f0 contour,
 * voicing and envelope, and, if cycles is not NULL (room for
 * gls_signal_max_cycles(w, n)), with the cycles, marked unvoiced where the
 * frames are. Returns GLS_OK; GLS_EINVAL for NULL arguments; GLS_ERANGE as
 * gls_signal_cycles_find. A signal with no voiced frame is not an error:
 * every f0 is then NaN. */
gls_status gls_signal_analyze(gls_signal_workspace *w, const double *x,
                              size_t n, gls_signal_track *track,
                              gls_signal_cycles *cycles, gls_diag *diag);

/* Mean f0 of the voiced cycles: (cycles) / (their total length), in Hz, in
 * *f0_hz. Returns GLS_OK or GLS_ENODATA if there is no voiced cycle. */
gls_status gls_signal_cycles_f0(const gls_signal_cycles *c, double *f0_hz);

/* Left/right phase difference from the opening instants: for each voiced
 * left cycle, the right opening nearest to its start (within half a
 * period) gives d = (t_right - t_left) / period_left; *mean_cycles is the
 * circular mean of d, in cycles, in (-0.5, 0.5]: positive when the right
 * fold opens after the left (lags), negative when it leads. Multiply by
 * 360 for degrees. *spread_cycles (may be NULL) is the circular standard
 * deviation (cycles) and *pairs (may be NULL) the number of pairs used.
 * Returns GLS_OK or GLS_ENODATA if no cycle pairs up. */
gls_status gls_signal_phase_difference(const gls_signal_cycles *left,
                                       const gls_signal_cycles *right,
                                       double *mean_cycles,
                                       double *spread_cycles, size_t *pairs);

/* Metrics for comparing model and experiment. */

/* Pearson correlation of a and b in *r over the n points where both are
 * finite (non-finite pairs are skipped, so gaps in a recording or frames
 * without a value do not poison it). Returns GLS_OK, GLS_ENODATA if fewer
 * than two finite pairs remain or either is constant there, GLS_EINVAL
 * for NULL. */
gls_status gls_signal_correlation(const double *a, const double *b, size_t n,
                                  double *r);

/* Centred sliding mean of x over a window of window_s seconds (at least
 * the point itself), skipping non-finite values, on strictly increasing
 * times t_s; writes n values to out (NaN where the window holds no finite
 * value). O(n): the window's ends only move forward. Returns GLS_OK or
 * GLS_EINVAL. Used for Ps (seed Fig. 5c) with GLS_PS_MEAN_WINDOW_S. */
gls_status gls_signal_sliding_mean(const double *t_s, const double *x,
                                   size_t n, double window_s, double *out);

/* Relative RMS error of est against ref: sqrt(sum (est - ref)^2 /
 * sum ref^2) in *err, over the indices where both are finite (NaN entries,
 * such as unvoiced frames, are skipped). Returns GLS_OK, or GLS_ENODATA if
 * nothing is left or ref is all zero. */
gls_status gls_signal_rel_rms(const double *est, const double *ref, size_t n,
                              double *err);

/* The pct-th percentile (0..100, linear interpolation between order
 * statistics, as gsl_stats_quantile_from_sorted_data) of the finite values
 * of x (n values) in *out. work must hold n doubles (it is overwritten;
 * x is not changed). Returns GLS_OK, GLS_ENODATA if no value is finite,
 * GLS_ERANGE if pct is outside [0, 100]. */
gls_status gls_signal_percentile(const double *x, size_t n, double pct,
                                 double *work, double *out);

/* The median, as gls_signal_percentile with pct = 50. */
gls_status gls_signal_median(const double *x, size_t n, double *work,
                             double *out);

/* ---- analyze's files ----------------------------------------------------
 * The frames table: time_s, f0_left_hz, f0_right_hz, env_left_mm,
 * env_right_mm (env_*_fs, full scale, for audio), voiced; "nan" where a
 * side is missing or unvoiced. The cycles table: start_s, end_s, side
 * (left, right), f0_hz, peak_mm (peak_fs), open_quotient
 * (contact_quotient for audio such as an EGG), the voiced cycles only.
 * Both start with a title and the metadata fs_hz=, window_s=, hop_s=,
 * fmin_hz=, fmax_hz=, source=, unit= (mm or full_scale), sides= and,
 * with both sides, phase_difference_cycles=, phase_difference_deg=,
 * phase_pairs=. */

/* What both tables say of their input and analysis. */
typedef struct {
    const char *source;        /* the input's path (line breaks escaped) */
    double fs_hz;              /* its sampling rate (Hz) */
    gls_signal_options options;/* the options as applied
                                  (gls_signal_get_options) */
    int audio;                 /* non-zero: an audio signal (full scale) */
    int has_side[2];           /* which sides were analysed */
    int have_phase;            /* non-zero: both sides' phase difference */
    double phase_cycles;       /* it, in cycles (positive: right lags) */
    size_t phase_pairs;        /* the cycle pairs it rests on */
} gls_signal_csv_info;

/* The frames table's values. */
typedef struct {
    size_t n;                  /* frames */
    const double *t_s;         /* n frame times (s) */
    const double *f0_hz[2];    /* per side n values (NaN: unvoiced), NULL
                                  where the side is missing */
    const double *env[2];      /* per side, in the input's unit (mm or
                                  full scale) */
    const unsigned char *voiced; /* n flags: 1 where a side is voiced */
    int from_cycles;           /* non-zero: one frame per glottal cycle
                                  (the clip is shorter than one window) */
} gls_signal_frames_table;

/* Returns the name of column i of the frames table (0 time_s, ...,
 * 5 voiced) for a trajectory's (audio zero) or an audio signal's
 * envelopes, or NULL past the last. */
const char *gls_signal_frames_column_name(size_t i, int audio);

/* Returns the name of column i of the cycles table (0 start_s, ...,
 * 5 open_quotient or contact_quotient), or NULL past the last. */
const char *gls_signal_cycles_column_name(size_t i, int audio);

/* Writes the frames table f to fp (not closed): time with 7 decimals, f0
 * with 4, envelopes with 6, voiced 0 or 1. Returns GLS_OK, GLS_EINVAL for
 * NULL arguments, or GLS_EIO if the stream reports an error. */
gls_status gls_signal_frames_write(FILE *fp, const gls_signal_frames_table *f,
                                   const gls_signal_csv_info *info);

/* Writes the voiced cycles of each side's cycles[s] (NULL: none) to fp
 * (not closed), left's first, times offset by t0_s (the input's first
 * time): times with 7 decimals, f0 and quotient with 4, peak with 6.
 * Returns GLS_OK, GLS_EINVAL for NULL arguments, or GLS_EIO if the stream
 * reports an error. */
gls_status gls_signal_cycles_write(FILE *fp,
                                   const gls_signal_cycles *const cycles[2],
                                   double t0_s, const gls_signal_csv_info *info);

#ifdef __cplusplus
}
#endif

#endif
