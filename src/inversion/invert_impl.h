/* The inversion's private interface: the method type, the workspace every
 * method runs in, and the machinery the methods share (simulation of the
 * knots, measurement of the model against the recording, banded least
 * squares). See glissando/invert.h and docs/inversion.md.
 *
 * Files: invert.c (the driver gls_invert: checks, start, results),
 * methods.c (the table), workspace.c, forward.c (simulation), measure.c
 * (lags, amplitudes, analyses), band.c, analyzer.c (the standard
 * analyzer), and one file per method (fast.c, paper.c). */
#ifndef GLS_INVERSION_INVERT_IMPL_H
#define GLS_INVERSION_INVERT_IMPL_H

#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>
#include <stddef.h>

#include "glissando/invert.h"
#include "glissando/rk4.h"
#include "glissando/schedule.h"
#include "glissando/similarity.h"

/* Least squares through banded normal equations: the rows of the fast
 * step touch only a few neighbouring knots, so X'X is a band matrix and a
 * recording of any length costs O(knots) (GSL's band Cholesky). The
 * storage is allocated for a bandwidth capacity; each solve uses a view of
 * the bandwidth it needs (so the numbers do not depend on the capacity). */
typedef struct {
    size_t n, p;       /* unknowns, lower bandwidth of the current system */
    size_t cap;        /* bandwidth the storage holds */
    gsl_matrix *store; /* n x (cap+1) */
    gsl_matrix_view ab;  /* n x (p+1), contiguous in store:
                            ab(i, j) = (X'X)(i + j, i) */
    gsl_vector *rhs;   /* X'y */
    gsl_vector *sol;
} gls__band_ls;

/* Allocates b for n unknowns and bandwidths up to cap. Returns GLS_OK or
 * GLS_ENOMEM. */
gls_status gls__band_ls_alloc(gls__band_ls *b, size_t n, size_t cap);
void gls__band_ls_free(gls__band_ls *b);
/* Starts a system of bandwidth p (clamped to n - 1): zeroes it; grows the
 * storage only if p exceeds every bandwidth before. Returns GLS_OK or
 * GLS_ENOMEM. */
gls_status gls__band_ls_begin(gls__band_ls *b, size_t p);
/* Adds the row sum_a val[a] u[idx[a]] = y (indices increasing). */
void gls__band_ls_row(gls__band_ls *b, const size_t *idx, const double *val,
                      size_t m, double y);
/* Solves into b->sol. Returns GSL's code (0: solved). */
int gls__band_ls_solve(gls__band_ls *b);
/* After a solve: the diagonal of the inverse of the normal matrix into
 * diag (n values), z an n x (p+1) matrix of work (the inverse's band). */
void gls__band_ls_inv_diag(gls__band_ls *b, gsl_matrix *z, double *diag);

/* The rest opening's fit (rest.c): its value, the bracket the passes
 * have closed, and per knot the closure (open quotient, closure index) of
 * recording and model, per side and their mean. */
typedef struct {
    double a0_m2;              /* current rest opening a01 (the lower mass's) */
    /* The upper mass's a02: tied to a01 (the lower edge, as the seed; or
     * one given rest opening), else a constant of the recording, given or
     * from the stationary fit of a stretch of it (rest.c, rest_a02). */
    double a02_m2;
    int a02_tied;
    /* 95 % intervals of a01, a02 (NaN: none) and their estimates'
     * correlation, from that stationary fit. */
    double a01_lo_m2, a01_hi_m2, a02_lo_m2, a02_hi_m2, a12_corr;
    /* a01's sigma from the last pass's closure errors (their standard
     * error over the knots and the closure index's resolution, through
     * the table's slope); NaN before a pass. */
    double a01_sigma_m2;
    int fit;                   /* fitted (else fixed) */
    double lo_m2, hi_m2;       /* bracket of the fit */
    double best_a0_m2;         /* with the best pass's parameters (fast) */
    double *c_exp, *c_mod;     /* closure index, mean of the sides, per knot */
    double *oq_exp[2], *oq_mod[2], *ci_exp[2], *ci_mod[2]; /* per side */
    double *win;               /* one period's samples */
    size_t win_cap;
    /* The recording's camera (rest.c, camera_of): Gaussian noise (m) and
     * pixel (m; 0: none found), put on the model before its closure is
     * measured, so that both are measured through the same camera; the
     * model's copies (two sides) and the draws' sums (5 nk). */
    double cam_sigma_m, cam_quant_m;
    /* The recording's smoothing residual as measured (m), before the
     * model's own (the signal's share: a pulse sampled a dozen times a
     * cycle is not locally quadratic) is taken off it, at the model's
     * first measurement (cam_signal_off set then). */
    double cam_noise_m;
    int cam_signal_off;
    /* The start's gate kept a0 (the recording's closure near the
     * standard's by the table); the first pass decides, through the
     * camera, whether it is fitted after all. */
    int gated;
    double *cam, *cam_sum;
    double *buf;               /* the one allocation */
} gls__rest;

/* Everything one inversion needs, allocated once by gls__invert_work_alloc
 * (nothing in the passes allocates). */
struct gls_invert_work {
    const gls_invert_input *in;
    const gls_invert_options *o;
    gls_model_params mp;
    gls_similarity *sim;
    gls_schedule *sched;       /* knots at the frame times */
    gls_schedule *warm_sched;  /* one knot: the first knot's values */
    gls_rk4 *rk4, *warm_rk4;
    unsigned sps;
    double h;
    size_t nk;                 /* knots = frames */
    size_t n_model;            /* samples simulated (n plus a margin) */
    double *q, *ps;            /* knot values */
    double *qa;                /* q_asym at the knots (1: symmetric) */
    int two_sided;             /* in->x_right_m given: both sides fitted */
    double *x_model;           /* n_model samples (m) */
    double *x_model_r;         /* the right side (two-sided), n_model */
    double *f0_exp, *env_exp;  /* analysis of the recording */
    double *f0_mod, *env_mod;  /* analysis of the model */
    double *lag_s, *amp_ratio; /* per knot */
    double *amp_se;            /* standard error of ln amp_ratio */
    double *lag_r, *amp_r, *amp_se_r; /* the same on the right (two-sided) */
    double *f0_loc, *env_loc;  /* local measures of the recording */
    double *best;              /* 3 nk: best Q, Ps, q_asym seen (fast) */
    double *scratch;           /* 8 nk: a pass's per-knot work (fast) */
    size_t *rows;              /* nk: knots measured in a pass (fast) */
    size_t *idx;               /* nk + 6: one row's knots (fast) */
    double *val;               /* nk + 6: one row's coefficients (fast) */
    gls__band_ls band_p;       /* the amplitude step's system (fast) */
    gls__band_ls band_q;       /* the phase step's system (fast) */
    int *usable;               /* knot enters the fit */
    unsigned *flags;
    double y_limit[GLS_STATE_DIM]; /* state on the first knot's limit cycle */
    int have_limit;
    double start_shift_s;      /* extra warm-up: the start phase */
    double gain;               /* fast: fraction of the step applied */
    /* Ps at the cycles' resolution and its variance (pressure.c): */
    double *ps_work;           /* 4 nk: one amplitude step's work */
    double *ps_var;            /* nk: variance of ln Ps (last step) */
    double ps_mu;              /* the prior weight GCV chose (last step) */
    gsl_matrix *band_z;        /* nk x 3: the inverse's band */
    double *q_var;             /* nk: variance of ln Q (fast, last step) */
    double *qa_var;            /* nk: variance of ln q_asym (two-sided) */
    double *qr_var;            /* nk: variance of the right side's ln Q */
    gsl_matrix *band_zq;       /* the phase step's inverse band (fast) */
    int *silent;               /* nk: a knot inside a phonation gap (gaps.c) */
    /* The window's Ps step and the choice between it and the cycles'
     * (pressure.c): the window envelope's ratio of recording to model per
     * knot (both sides: the geometric mean of the sides'), 5 nk of the step's work, the resolution chosen
     * (GLS_PS_RESOLUTION_*; 0 before the choice), the steps taken before
     * it, and whether the last step made it for the cycles (fast_run
     * then starts its damping afresh). */
    double *amp_ratio_w;
    double *ps_work_w;
    double *env_exp_r, *env_mod_r; /* nk: the right side's window envelopes */
    double *f0_win_r;          /* nk: their f0 (not used) */
    int ps_resolution;
    unsigned ps_steps;
    int ps_switched;
    unsigned long simulations;
    gls__rest rest;            /* the rest opening (rest.c) */
};
typedef struct gls_invert_work gls_invert_work;

/* An inversion method: what gls_invert_method_type is. */
struct gls_invert_method_type {
    const char *name;
    const char *description;
    const char *iterations_name;   /* what result->iterations counts */
    /* The frame hop (s) for analysis settings sp; NULL: sp->hop_s. */
    double (*frame_hop_s)(const gls_signal_options *sp);
    /* Sets the method's own options in o to their defaults. */
    void (*default_options)(gls_invert_options *o);
    /* Returns non-zero if the method's own options in o are usable. */
    int (*options_ok)(const gls_invert_options *o);
    /* Runs from the closed-form start in w (knot values, flags, usable,
     * schedules and integrators ready) to the parameters to report, and
     * sets res->converged, res->iterations (and what else it measures).
     * gls_invert then simulates and measures those parameters once more. */
    gls_status (*run)(gls_invert_work *w, gls_invert_result *res,
                      gls_diag *diag);
    /* Whether a frame whose model misses the recording's f0 and envelope
     * by these relative errors meets the method's thresholds; NULL: every
     * measured frame does. */
    int (*frame_fitted)(const gls_invert_options *o, double f0_rel_err,
                        double env_rel_err);
};

/* The amplitude step at the cycles' resolution (pressure.c). The rows
 * every per-knot step shares: a small pull of the step to zero (unfit
 * knots keep their value: a strong one), and a prior of weight mu on the
 * second differences of the new value cur + step. */
void gls__invert_prior_rows(gls_invert_work *w, gls__band_ls *bl, const double *cur,
                            double mu);
/* What one smoothing solve measured: the weighted residual sum of
 * squares, the influence matrix's trace, the rows counted, and the
 * residual noise rss / (rows - trace) (1 without residual degrees of
 * freedom). */
typedef struct {
    double rss, trace, s2;
    size_t rows;
} gls__smooth_fit;
/* The smoothing solve the per-knot steps share, in w->band_p: rows
 * step_k = y[k] with standard errors sig[k] at the knots w->rows (a row
 * whose sig is not finite is left out), and gls__invert_prior_rows at
 * weight mu about cur. Leaves the step in w->band_p.sol and the inverse
 * normal matrix's diagonal in diag (nk); returns the modified GCV score
 * and fills *fit; NaN if the system is singular. */
double gls__invert_smooth_solve(gls_invert_work *w, size_t nrows, const double *y,
                                const double *sig, const double *cur, double mu,
                                double *diag, gls__smooth_fit *fit);
/* Newton on ln p through d ln H / d ln p from the amplitude ratios
 * w->amp_ratio (with w->amp_se) at the knots w->rows, a prior on the
 * second differences of ln Ps = lq + lp + step whose weight generalised
 * cross-validation chooses; the step times gain into dlp, the variance of
 * ln Ps into w->ps_var. ashift (NULL: none) is the change of ln amplitude
 * per knot that the pass's other steps make at their full size (two
 * sides: the q_asym step's), which this step leaves to them: its target
 * is ln amp_ratio - ashift / gain, so that the gained step and theirs
 * together move the amplitude by gain ln amp_ratio. Returns GLS_OK or
 * GLS_ENOCONV. */
gls_status gls__invert_ps_step(gls_invert_work *w, size_t nrows, const double *lq,
                               const double *lp, const double *ashift, double gain,
                               double *dlp);

/* Phonation gaps (gaps.c). Flags the knots where the recording does not
 * vibrate (GLS_FRAME_UNVOICED, not usable) and marks those inside the
 * recording in w->silent; returns the usable knots left. Before the run
 * (uses w->scratch). */
size_t gls__invert_find_silence(gls_invert_work *w);
/* Sets the silent knots' Ps below the phonation threshold (after every
 * change of the knots). */
void gls__invert_silence_fill(gls_invert_work *w);
/* Non-zero if a silent knot lies strictly between knots a < b. */
int gls__invert_gap_between(const gls_invert_work *w, size_t a, size_t b);

/* The 95 % intervals of Q and Ps per frame from w->q_var and w->ps_var
 * (and on two sides of q_asym from w->qa_var, of the right side's Q from
 * w->qr_var; NaN where a method gives none), and d ln Ps / d ln(mm per px) (the
 * median over the fitted frames), into res (uncertainty.c). */
void gls__invert_intervals(gls_invert_work *w, gls_invert_result *res);

/* The workspace (workspace.c). Allocates everything for input in and
 * options o into *w (zeroed first); the schedules and integrators come
 * with gls__invert_work_plan, once the knot values are set. */
gls_status gls__invert_work_alloc(gls_invert_work *w, const gls_invert_input *in,
                                  const gls_invert_options *o);
gls_status gls__invert_work_plan(gls_invert_work *w, gls_diag *diag);
void gls__invert_work_free(gls_invert_work *w);
/* Model f0 expected at knot k by the similarity law. */
double gls__invert_knot_f0(const gls_invert_work *w, size_t k);
/* Knots that are not usable take values interpolated (linearly in time)
 * from usable neighbours, or the nearest usable value at the ends. */
void gls__invert_fill_unusable(gls_invert_work *w);
/* Reports progress fraction f through the options' callback. */
void gls__invert_progress(const gls_invert_work *w, double f);

/* The simulation (forward.c): runs the model through the knots into
 * w->x_model (and the right side into w->x_model_r, two-sided), starting on the first knot's limit cycle at the phase
 * set by w->start_shift_s. */
gls_status gls__invert_simulate(gls_invert_work *w, gls_diag *diag);

/* The measurements (measure.c). Lag (s; positive: the model is late) and
 * amplitude ratio (recording / model) with its standard error, per usable
 * knot, into w->lag_s, w->amp_ratio, w->amp_se (NaN where none). */
void gls__invert_measure_lags(gls_invert_work *w);
/* After gls__invert_measure_lags: the amplitude ratios and their errors
 * again, with the model taken at each knot's sub-sample lag (at a few
 * samples per cycle, the whole-sample lag misaligns the cycles by up to
 * half a sample, which biases the slope low). */
void gls__invert_measure_amp_at_lag(gls_invert_work *w);
/* The same on the right (two-sided): right recording against the right
 * model, each knot searched around its left lag, into w->lag_r, w->amp_r,
 * w->amp_se_r. */
void gls__invert_measure_lags_right(gls_invert_work *w);
/* Pearson r of the right model against the right recording. */
double gls__invert_correlation_right(const gls_invert_work *w);
/* The median left/right phase difference (degrees, positive: right
 * leads) of (l, r) over the usable knots, at the model's knot f0. */
double gls__invert_lr_phase_deg(const gls_invert_work *w, const double *l,
                                const double *r, size_t nr);
/* The recording over the model (the left side, or the right if right;
 * at knot k's sub-sample lag)
 * summed over the samples of knot k's lag window where the model is open
 * beyond OPEN_RATIO_LEVEL of its swing there: the amplitude ratio at the
 * cycles' resolution that the Ps step matches (chosen by the model, which
 * has no noise, so the camera's noise does not bias it; the waveform's
 * shape cancels between model and recording; the peak region, where
 * the model changes slowest, makes it insensitive to the lag). NaN if
 * the lag was not measured. */
double gls__invert_open_ratio(const gls_invert_work *w, size_t k, int right);
/* The analyzer on the model, into w->f0_mod, w->env_mod. */
gls_status gls__invert_analyze_model(gls_invert_work *w);
/* The analyzer (the window's) on x, into f0, env. */
gls_status gls__invert_analyze(gls_invert_work *w, const double *x, double *f0,
                               double *env);
/* The local analyzer (or the analyzer) on x, into f0, env. */
gls_status gls__invert_analyze_local(gls_invert_work *w, const double *x,
                                     double *f0, double *env);
/* Pearson r of the model against the recording, raw samples (NaN if
 * undefined). */
double gls__invert_correlation(const gls_invert_work *w);
/* The verdict (status.c), after the final simulation and its analysis:
 * measures the final model's phase error per frame, flags the fitted
 * frames beyond the options' bars (GLS_FRAME_*_MISFIT), sets
 * res->phase_rms_cycles and res->phase_err_cycles, and keeps
 * res->converged (the method's own test) only if no fitted frame is
 * flagged as misfit or unfit; res->status says why not. */
void gls__invert_judge(gls_invert_work *w, gls_invert_result *res);
/* Advances w->start_shift_s by the lag at the first measured knot, scaled
 * by the ratio of that knot's period to the first knot's with scaled. */
void gls__invert_align_start(gls_invert_work *w, int scaled);

/* The rest opening (rest.c). Allocation (by gls_invert, after
 * gls__invert_work_alloc; method_fits: the method searches the rest
 * opening where the options do not give it) and release of w->rest. */
gls_status gls__rest_alloc(gls_invert_work *w, int method_fits);
void gls__rest_free(gls_invert_work *w);
/* Measures the recording's closure at the knots and sets the start: the
 * closed form of the extended similarity law (or the value given). Before
 * the closed-form start of Q and Ps, which then read the tables at it. */
gls_status gls__rest_start(gls_invert_work *w);
/* One step of the rest opening from the last simulation (w->x_model): a
 * safeguarded Newton step on the closure index, times gain; the knots are
 * remapped to keep their steady f0 and amplitude. *step_m2 is the change.
 * With a fixed rest opening it does nothing. */
gls_status gls__rest_step(gls_invert_work *w, double gain, double *step_m2);
/* Gives the fit up: back to the standard rest opening, knots remapped
 * (after a first pass that could not align the model there). Returns
 * GLS_OK, or GLS_ENODATA if there is nothing to give up. */
gls_status gls__rest_abandon(gls_invert_work *w);
/* Non-zero if a step of step_m2 counts as converged. */
int gls__rest_converged(const gls_invert_work *w, double step_m2);
/* Sets the rest opening back to a0_m2 (a pass's best parameters). */
gls_status gls__rest_restore(gls_invert_work *w, double a0_m2);
/* The rest opening and the open quotients of the final simulation into
 * res. */
void gls__rest_report(gls_invert_work *w, gls_invert_result *res);

/* The stationary fit (stationary.c): constant Q, Ps, q_asym, a01, a02 for
 * the whole recording. */
typedef struct {
    size_t n;
    double fs_hz;
    const double *x[2];     /* the sides (x[1] NULL: one side) */
    double *model[2];       /* out: the fitted model's trajectories (n) */
    int observable;         /* GLS_OBSERVABLE_* */
    /* Given rest openings (m^2), NaN: fitted (a02 beside a01 with the gap
     * observable; a02 = a01 with the lower edge, as the seed). */
    double a01_m2, a02_m2;
    unsigned steps_per_sample; /* 0: at most 10 us */
} gls__stationary_input;

typedef struct {
    double q, ps_pa, q_asym, a01_m2, a02_m2;
    /* 95 % intervals (NaN where not fitted). */
    double q_lo, q_hi, ps_lo_pa, ps_hi_pa, q_asym_lo, q_asym_hi;
    double a01_lo_m2, a01_hi_m2, a02_lo_m2, a02_hi_m2, a01_a02_corr;
    double f0_hz;            /* the model's frequency as fitted */
    double f0_exp_hz, f0_model_hz; /* from the openings of recording, model */
    double amp_exp_m, amp_model_m; /* peaks (left) */
    double relative_sse;     /* residual over the recording's sum of squares */
    double correlation[2];
    double oq_exp[2], oq_model[2];
    size_t whole_cycles;     /* opening-to-opening cycles of the recording */
    int limit_cycle;         /* the fitted state checked self-sustained */
    char limit_text[160];    /* why not ("" if it is) */
    double y0[GLS_STATE_DIM]; /* the model's state at t = 0 */
    gls_model_params mp;
    unsigned steps_per_sample;
    unsigned long simulations;
    unsigned long long rk4_steps;
} gls__stationary;

/* Fits in into *out. Returns GLS_OK, GLS_ENODATA (no whole cycle),
 * GLS_ENOCONV (no steady oscillation matches) or GLS_ENOMEM. */
gls_status gls__stationary_fit(const gls__stationary_input *in, gls__stationary *out,
                               gls_diag *diag);
/* GLS_OK if o is NULL or of this library's layout (its struct_size, set
 * by gls_invert_default_options); else GLS_EINVAL with a message
 * (result.c). Every public entry of the inversion calls it first. */
gls_status gls__invert_options_own(const gls_invert_options *o, gls_diag *diag);

/* The result for nframes frames and n samples (one allocation, zeroed;
 * result.c). */
gls_invert_result *gls__invert_result_alloc(size_t nframes, size_t n, int two_sided);

/* Checks the fitted time-dependent state as a self-sustained oscillation
 * (rest.c): res->limit_cycle and res->limit_text. */
void gls__invert_limit_check(gls_invert_work *w, gls_invert_result *res);

/* The recording's camera (camera_estimate.c): the noise (m, a Gaussian
 * sigma from the residual of a 5-point quadratic smoothing) and the pixel
 * (m; 0 if the positive values sit on no grid) of x (n samples); scratch
 * holds n. */
double gls__camera_noise(const double *x, size_t n, double *scratch);
double gls__camera_pixel(const double *x, size_t n, double *scratch);

/* The lowest open quotient the model reaches at any rest opening with
 * observable (camera_estimate.c: the rest tables' pressed end). */
double gls__open_quotient_floor(int observable);

/* The rest shape's share of the uncertainty, per frame: the sigma of ln
 * Ps, of ln(Ps / its mean) and of ln Q between refits with the rest
 * openings one sigma either way along their estimates' main axis (NaN
 * where not computed). */
typedef struct {
    double *ln_ps_sd, *ln_ps_rel_sd, *ln_q_sd;
    /* The noise refits' spread (invert_traj.c, noise_spread): the root
     * mean square of ln Ps and ln ps_rel of fits to the fit's own model
     * with the recording's noise, about the fit; NaN: none. Q keeps the
     * phase step's interval. */
    double *noise_ln_ps_sd, *noise_ln_ps_rel_sd;
} gls__invert_rest_spread;

/* The monotonic clock (s), for the results' elapsed_s. */
double gls__invert_now_s(void);

/* gls_invert without the final model, for refits that need the
 * parameters alone: the result's frame times, Q, Ps, q_asym, flags and
 * simulations are gls_invert's; nothing else of it is filled in (no
 * model trajectory, intervals, rest report or reach). */
gls_status gls__invert_params(const gls_invert_input *in, const gls_invert_options *o,
                              gls_invert_result **out, gls_diag *diag);

/* Splits res's Ps into ps_rel and the absolute scale o->ps_scale asks for
 * (scale.c; docs/inversion.md, "What the trajectories determine"), with
 * the recording's vibrating length length_m (n samples at fs_hz; NULL:
 * none) and the rest shape's spread (NULL: none), and widens the Q and Ps
 * intervals by what they cover besides the noise. Returns GLS_OK,
 * GLS_EINVAL (a scale or rule the recording cannot give; diag says which)
 * or GLS_ENOMEM. */
gls_status gls__invert_scale(gls_invert_result *res, const double *length_m, size_t n,
                             double fs_hz, const gls_invert_options *o,
                             const gls__invert_rest_spread *rest, gls_diag *diag);

#endif
