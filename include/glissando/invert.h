/* glissando — the inversion: Q(t) and Ps(t) from an edge trajectory.
 *
 * The methods (SPEC §3) are types in a table, as GSL's ODE steppers
 * (gsl_odeiv2_step_type): each is one gls_invert_method_type, exported by
 * its own source file, and gls_invert() runs whichever the options name.
 * The table has, in this order:
 *  - gls_invert_method_fast, the default: the similarity law's closed form
 *    per frame, then a few passes of the full time-dependent simulation
 *    that correct Q for cycle phase (a least-squares step on the measured
 *    model-vs-recording lag at every knot, and the start phase) and Ps for
 *    amplitude (a Newton step through d ln H / d ln p).
 *  - gls_invert_method_paper, the seed's Fig. 2 scheme, faithfully: Q from
 *    seed Eq. 4, Ps = 16 cm H2O, then fixed relative increments (1e-3) of
 *    Q where the model's f0 is off and of Ps where its envelope is off,
 *    pitch re-matched after every envelope phase, until both thresholds
 *    hold.
 * Q(t) and Ps(t) live at the analysis frames and are interpolated by the
 * schedule's Steffen spline. Given one trajectory the model is symmetric
 * (q_asym = 1); given both sides (gls_invert_input.x_right_m), the fast
 * method fits them jointly: one Ps(t), the left factor Q(t) and the ratio
 * q_asym(t) (SPEC §1: Q_R = Q q_asym), q_asym from the right side's phase
 * relative to the left (docs/inversion.md).
 *
 * GSL errors: the inversion checks the return of every GSL call it makes
 * (a banded Cholesky that fails ends the run with GLS_ENOCONV), and never
 * touches GSL's process-wide error handler. GSL's default handler aborts
 * the process on such an error before the library sees the return, so a
 * host program calls gsl_set_error_handler_off() once, at start-up (the
 * glissando program does, in main). */
#ifndef GLISSANDO_INVERT_H
#define GLISSANDO_INVERT_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/signal.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The window of Ps's sliding mean (seed Fig. 5c), in s: the inversion's
 * default and the pressure figure's when a table lacks the mean. */
#define GLS_PS_MEAN_WINDOW_S 0.05

/* An inversion method (opaque; read it with the gls_invert_method_*
 * accessors below). The library owns them; they are constant, so threads
 * may share them. */
typedef struct gls_invert_method_type gls_invert_method_type;

/* The methods, one per source file of src/inversion/. */
extern const gls_invert_method_type *const gls_invert_method_fast;
extern const gls_invert_method_type *const gls_invert_method_paper;

/* Returns the number of methods in the table. */
size_t gls_invert_method_count(void);

/* Returns the i-th method of the table (0 is the default), or NULL for
 * i >= gls_invert_method_count(): for (i = 0; (m = ..._at(i)); i++). */
const gls_invert_method_type *gls_invert_method_at(size_t i);

/* Sets *out to the method named name ("fast", "paper"). Returns GLS_OK, or
 * GLS_EINVAL (and *out = NULL) for a name not in the table. */
gls_status gls_invert_method_parse(const char *name,
                                   const gls_invert_method_type **out);

/* Returns the method's name, as gls_invert_method_parse takes it. */
const char *gls_invert_method_name(const gls_invert_method_type *m);

/* Returns a one-line description of the method (static string). */
const char *gls_invert_method_description(const gls_invert_method_type *m);

/* Returns what gls_invert_result.iterations counts for the method
 * ("passes", "iterations"), for messages. */
const char *gls_invert_method_iterations_name(const gls_invert_method_type *m);

/* Returns the frame hop (s) the method wants with analysis settings sp:
 * the fast method takes sp->hop_s; the paper method overlaps its windows
 * by half (seed §2.4), so that each knot spans several cycles (its
 * per-knot sign rules are unstable with knots closer than the
 * amplitude's response time). A caller that chose its own hop keeps it. */
double gls_invert_method_hop_s(const gls_invert_method_type *m,
                               const gls_signal_options *sp);

/* Per-frame flags: why a frame's estimate is not to be trusted. */
enum {
    GLS_FRAME_UNVOICED = 1u << 0, /* no phonation measured in the recording */
    GLS_FRAME_AMP_LOW = 1u << 1,  /* envelope below the model's reach */
    GLS_FRAME_AMP_HIGH = 1u << 2, /* envelope above the model's reach */
    GLS_FRAME_Q_RANGE = 1u << 3,  /* f0 would need Q outside [q_min, q_max] */
    GLS_FRAME_JUMP = 1u << 4,     /* f0 differs > 25 % from a neighbour */
    GLS_FRAME_UNFIT = 1u << 5,    /* the method's own thresholds not met */
    /* The fit's bars (gls_invert_options.f0_bar, env_bar, phase_bar_cycles;
     * every method): the fitted model misses the recording here. */
    GLS_FRAME_F0_MISFIT = 1u << 6,    /* |f0 model / f0 recording - 1| */
    GLS_FRAME_ENV_MISFIT = 1u << 7,   /* |env model / env recording - 1| */
    GLS_FRAME_PHASE_MISFIT = 1u << 8  /* |phase error| (cycles) */
};

/* Measures, for signal x (n samples at fs_hz, in m), the f0 (Hz; NaN where
 * there is no phonation) and the envelope (m) at nframes frame times t_s.
 * The inversion applies it to the recording and to the model alike, so
 * both are measured the same way. Returns GLS_OK or an error. */
typedef gls_status (*gls_frame_analyzer)(void *user, const double *x,
                                         size_t n, double fs_hz,
                                         size_t nframes, const double *t_s,
                                         double *f0_hz, double *env_m);

/* The fast method's own options. */
typedef struct {
    unsigned max_passes;       /* refinement simulations at most (12) */
    double phase_tol_cycles;   /* RMS phase error to stop (0.01) */
    double amp_tol;            /* RMS relative amplitude step to stop (0.003) */
} gls_invert_fast_options;

/* The paper method's own options. */
typedef struct {
    unsigned max_iterations;   /* simulations at most (4000) */
    double step;               /* relative increment of Q, Ps (1e-3; < 0.5) */
    double f0_tol;             /* per-frame relative f0 threshold (0.002) */
    double env_tol;            /* per-frame relative envelope (0.01) */
} gls_invert_paper_options;

/* What sets the absolute scale of Ps (SPEC section 1, "Scale": edge
 * trajectories fix Ps only relative to the tissue's scale, and in
 * proportion to the calibration). gls_ps_scale_options.scale and
 * gls_invert_result.ps_scale_source. */
#define GLS_PS_SCALE_AUTO 0      /* the first of the below that applies */
#define GLS_PS_SCALE_REFERENCE 1 /* a measured pressure (reference_pa) */
#define GLS_PS_SCALE_STATED 2    /* the recording states its tissue (a
                                    simulation: tissue_scale) */
#define GLS_PS_SCALE_LENGTH 3    /* the fold's measured length with the
                                    published depths and density */
#define GLS_PS_SCALE_PRIOR 4     /* SH95's tissue, the prior range of human
                                    folds as its interval */
/* How mass and stiffness follow tension (gls_ps_scale_options.mass_rule
 * and gls_invert_result.mass_rule). */
#define GLS_MASS_RULE_AUTO 0     /* LENGTH where the recording measures the
                                    vibrating length, else SEED */
#define GLS_MASS_RULE_SEED 1     /* the seed's m = m0 / Q, k = k0 Q */
#define GLS_MASS_RULE_LENGTH 2   /* Titze & Story 2002: the fold thins as
                                    it lengthens, mass per area ~ 1 /
                                    (1 + 0.2 strain), from L(t) */
/* Where the calibration (mm per px) came from. */
#define GLS_CALIBRATION_AUTO 0      /* the recording's metadata says */
#define GLS_CALIBRATION_UNKNOWN 1   /* not stated */
#define GLS_CALIBRATION_ASSUMED 2   /* a typical value */
#define GLS_CALIBRATION_ESTIMATED 3 /* from anatomy or the endoscope */
#define GLS_CALIBRATION_MEASURED 4  /* a ruler, grid or laser in view */
#define GLS_CALIBRATION_EXACT 5     /* a simulation's own mm */
/* "auto", "reference", "stated", "length", "prior" (NULL beyond). */
const char *gls_ps_scale_name(int scale);
/* "auto", "seed", "length" (NULL beyond); and the parser (GLS_EINVAL). */
const char *gls_mass_rule_name(int rule);
gls_status gls_mass_rule_parse(const char *name, int *rule);
/* "auto", "unknown", "assumed", "estimated", "measured", "exact" (NULL
 * beyond); and the parser (GLS_EINVAL). */
const char *gls_calibration_name(int source);
gls_status gls_calibration_parse(const char *name, int *source);
/* The relative uncertainty (one sigma) a calibration of that source has
 * when none is given: exact 0, measured 3 %, estimated 15 %, assumed and
 * unknown 35 %. */
double gls_calibration_default_rel_sd(int source);

typedef struct {
    int scale;                 /* GLS_PS_SCALE_* (AUTO) */
    double reference_pa;       /* a measured Ps (Pa) over the span below;
                                  NaN: none */
    double reference_rel_sd;   /* its relative uncertainty, one sigma (0.05) */
    double reference_t0_s, reference_t1_s; /* its span (NaN: the recording) */
    double tissue_scale;       /* the recording's tissue relative to SH95's
                                  (masses, stiffnesses and damping divided by
                                  SH95's); NaN: not stated */
    int mass_rule;             /* GLS_MASS_RULE_* (AUTO) */
    int calibration;           /* GLS_CALIBRATION_* (AUTO) */
    double calibration_rel_sd; /* one sigma, relative; NaN: the source's */
    int rest_ensemble;         /* non-zero (default): refit with the rest
                                  openings at their interval's ends so that
                                  Q and Ps intervals cover the rest shape */
    unsigned noise_refits;     /* time-dependent fits to the fit's own model
                                  with the recording's noise (4 by default;
                                  0: none), whose spread about the fit
                                  widens the Q, Ps and ps_rel intervals by
                                  what the method makes of the noise
                                  (docs/inversion.md, "Uncertainty"); at
                                  most GLS_NOISE_REFITS_MAX */
} gls_ps_scale_options;

/* The most noise refits an inversion takes (each is a whole fit). */
#define GLS_NOISE_REFITS_MAX 32

typedef struct {
    /* sizeof(gls_invert_options) as this library was built, set by
     * gls_invert_default_options (never by the caller): the inversion
     * refuses options of another layout (a program or binding built
     * against another version of glissando) with GLS_EINVAL. */
    size_t struct_size;
    /* The method (gls_invert_method_fast by default). Each method reads
     * the options common to all below, and its own sub-struct. */
    const gls_invert_method_type *method;
    double q_min, q_max;       /* physiological reach of Q (0.3, 8) */
    unsigned steps_per_sample; /* RK4 steps per sample; 0: at most 10 us */
    double ps_mean_window_s;   /* sliding mean of Ps (seed Fig. 5c)
                                  (GLS_PS_MEAN_WINDOW_S) */
    /* The fit's bars, per fitted frame, for every method: relative f0
     * misfit (0.05), relative envelope misfit (0.05, or three standard
     * errors of the frame's amplitude if more) and phase error of the
     * model against the recording (0.15 cycles). A frame beyond one is flagged
     * (GLS_FRAME_*_MISFIT), and a run converges only when its method's
     * own test holds and no fitted frame is beyond a bar
     * (docs/inversion.md). */
    double f0_bar, env_bar, phase_bar_cycles;
    /* The rest opening a0 = a01 = a02 (m^2, both sides together; zero or
     * negative: closed or pressed at rest): NaN (the default) fits it, one
     * value for the recording, to the closed phase (fast method; the
     * paper method keeps the standard 5 mm^2); a number fixes it. */
    double rest_opening_m2;
    gls_invert_fast_options fast;   /* used by gls_invert_method_fast */
    gls_invert_paper_options paper; /* used by gls_invert_method_paper */
    /* Optional progress report, fraction in [0, 1]; may be NULL. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
    /* What of the model is compared with the recording: the lower mass's
     * edge (GLS_OBSERVABLE_EDGE, SPEC §1, the default) or the glottal gap
     * a camera sees from above, per side the narrower of the two masses'
     * openings, max(0, min(a_1a, a_2a)) / l (GLS_OBSERVABLE_GAP: SH95
     * Eq. 10's per-side term of a_min). Not SPEC's observable: an
     * experiment (docs/inversion.md, "The model's reach"); the similarity
     * tables are the edge's, so the start is approximate and the passes
     * correct it. */
    int observable;
    /* How finely the fast method resolves Ps(t) (docs/inversion.md,
     * "Window or cycles"): GLS_PS_RESOLUTION_AUTO (the default) tries the
     * window and takes the cycles where cross-validation on the cycles'
     * amplitudes says the recording changes faster; _WINDOW or _CYCLES
     * force one. */
    int ps_resolution;
    /* The upper mass's rest opening a02 (m^2, both sides together): NaN
     * (the default) fits it beside a01 (one constant per recording; with
     * the gap observable) or, when rest_opening_m2 is given, takes a02 =
     * a01; a number fixes it (with rest_opening_m2 given too). With the
     * lower observable a02 = a01 (the seed's). */
    double rest_opening_a02_m2;
    /* Stationary (constant parameters) or time-dependent:
     * GLS_FIT_KIND_AUTO (the default) fits a recording with fewer than
     * GLS_FIT_STATIONARY_CYCLES whole cycles per analysis frame
     * stationary, any other time-dependent, and keeps the stationary fit
     * where it matches the recording better; _STATIONARY or
     * _TIME_DEPENDENT force one. */
    int fit_kind;
    /* Non-zero: a fitted a02 follows a01 (the symmetric rest shape) in a
     * time-dependent fit. gls_invert_signal fits so first, and then with
     * a02 apart only where the rest opening moved from the standard, and
     * keeps a02 apart only where it matches clearly better. */
    int rest_a02_tied;
    /* What sets Ps's absolute scale and what the intervals cover besides
     * the noise (docs/inversion.md, "What the trajectories determine"). */
    gls_ps_scale_options ps_scale;
} gls_invert_options;

/* gls_invert_options.fit_kind and gls_invert_result.fit_kind. */
#define GLS_FIT_KIND_AUTO 0
#define GLS_FIT_KIND_STATIONARY 1
#define GLS_FIT_KIND_TIME_DEPENDENT 2
/* Fewer whole cycles than this in an analysis frame cannot resolve a
 * change of the parameters: the fit is stationary. */
#define GLS_FIT_STATIONARY_CYCLES 2.0
/* "auto", "stationary", "time_dependent" for GLS_FIT_KIND_* (NULL
 * beyond). */
const char *gls_invert_fit_kind_name(int kind);

/* gls_invert_options.observable: GLS_OBSERVABLE_* (glissando/model.h). */
/* gls_invert_options.ps_resolution (and the result's, without _AUTO). */
#define GLS_PS_RESOLUTION_AUTO 0

/* Returns the defaults above, for every method in the table. */
gls_invert_options gls_invert_default_options(void);

/* What the inversion is given: one trajectory (a side or the mean of both)
 * and the analysis frames. */
typedef struct {
    size_t n;            /* samples */
    double fs_hz;
    const double *x_m;   /* edge distance from the midline (m) */
    size_t nframes;
    const double *t_s;   /* frame centres (s), increasing */
    gls_frame_analyzer analyze; /* how f0 and envelope are measured */
    void *analyze_user;
    /* Optional (may be NULL: analyze is used): a local measurement at each
     * knot, over the glottal cycles around it, for the paper method's
     * matching loop (see docs/inversion.md: per-knot sign rules against
     * long-window measurements are unstable). Same user pointer. */
    gls_frame_analyzer local;
    /* Optional (may be NULL: one side, symmetric model): the right side's
     * trajectory (m), n samples like x_m, which is then the left side.
     * The fast method fits both sides jointly; the paper method refuses
     * it (GLS_EINVAL). */
    const double *x_right_m;
} gls_invert_input;

/* The result: per frame and per sample, plus statistics. One allocation. */
/* Where a result's rest opening came from: the options (given), the
 * closed phase (fitted), or the model's standard, kept because the
 * recording's closed phase matches it. */
enum {
    GLS_REST_SOURCE_GIVEN = 0,
    GLS_REST_SOURCE_FITTED = 1,
    GLS_REST_SOURCE_STANDARD = 2
};

typedef struct {
    /* sizeof(gls_invert_result) of the library that made it: a binding
     * that mirrors the structure checks it against its mirror's size. */
    size_t struct_size;
    size_t nframes;
    double *t_s;
    double *f0_exp_hz, *f0_model_hz;  /* NaN where unvoiced */
    double *env_exp_m, *env_model_m;
    double *q;                         /* tension factor Q */
    double *ps_pa;                     /* subglottal pressure */
    double *ps_mean_pa;                /* its sliding mean */
    unsigned *flags;                   /* GLS_FRAME_* */
    size_t n;                          /* samples of the trajectories */
    double fs_hz;
    double *exp_m;                     /* the recording, as given */
    double *fit_m;                     /* the fitted model's trajectory */
    /* statistics */
    int converged;
    unsigned iterations;               /* what the method counts (see
                                          gls_invert_method_iterations_name) */
    unsigned long simulations;         /* forward simulations run */
    unsigned long long rk4_steps;
    double correlation;                /* Pearson r, fit vs recording, raw */
    double f0_rel_rms, env_rel_rms;    /* over usable frames */
    double phase_rms_cycles;           /* RMS phase error of the final model
                                          over the fitted frames (cycles);
                                          NaN if no frame's was measured */
    double *phase_err_cycles;          /* per frame: the final model's phase
                                          error (cycles, positive: the model
                                          is late); NaN where not measured */
    double elapsed_s;
    unsigned steps_per_sample;
    /* Both sides (the input had x_right_m): the ratio q_asym per frame
     * (NaN where not fitted; 1 everywhere after a one-sided fit), the
     * right recording and its model (NULL after a one-sided fit), each
     * side's correlation and the left/right phase difference (degrees,
     * positive: the right side leads; the median over the fitted frames)
     * of the recording and of the model. correlation is then the mean of
     * the two sides'. After a one-sided fit these are NaN. */
    int two_sided;
    double *q_asym;
    double *exp_right_m, *fit_right_m;
    double correlation_left, correlation_right;
    double phase_lr_exp_deg, phase_lr_model_deg;
    /* The rest opening the model ran with (m^2; fitted or as given) and
     * whether it was fitted; the open quotient (fraction of a period with
     * xi above GLS_SIMILARITY_OQ_LEVEL of the period's peak; median over
     * the fitted frames) of the recording and the model, [0] left (or the
     * one side), [1] right (NaN after a one-sided fit). */
    double rest_opening_m2;
    int rest_fitted; /* rest_source == GLS_REST_SOURCE_FITTED */
    double open_quotient_exp[2], open_quotient_model[2];
    /* 95 % intervals per frame (NaN at unfitted frames; all NULL, and
     * the note says so, after a method that computes none: the paper
     * method): Q from the phase step's and Ps from
     * the amplitude step's least-squares system, each its Bayesian
     * (Wahba) posterior variance with the residual noise measured on the
     * recording (docs/inversion.md, "Uncertainty"). After a two-sided fit
     * also q_asym (the q_asym step's system) and the right side's Q =
     * Q q_asym; NULL after a one-sided fit. */
    double *q_lo, *q_hi, *ps_lo_pa, *ps_hi_pa;
    double *q_asym_lo, *q_asym_hi, *q_right_lo, *q_right_hi;
    /* How Ps answers the spatial calibration: d ln Ps / d ln(mm per px),
     * the median over the fitted frames (from the similarity law). */
    double d_ln_ps_d_ln_mm_per_px;
    char note[512];                    /* frames flagged, as time spans */
    /* Why converged is 0, in words ("" when converged): the method's own
     * test, and/or how many frames miss which bar. */
    char status[256];
    /* The model's reach (docs/inversion.md, "The model's reach"): the
     * GLS_REACH_* bits that hold (0: the fit is within it), the pressed
     * limit of the rest opening at the fitted pressures (m^2: the most
     * pressed a0 at which every fitted knot still oscillates, with the
     * fit's margin; NaN if none), the lowest open quotient the model
     * reaches at any rest opening, the median Ps over the fitted frames
     * (Pa), and all of it in words with the numbers ("" within reach). */
    unsigned reach;
    double rest_pressed_limit_m2;
    double open_quotient_floor;
    double ps_median_pa;
    char reach_text[512];
    /* The observable the fit compared (gls_invert_options.observable). */
    int observable;
    /* How finely Ps(t) was resolved (GLS_PS_RESOLUTION_*; the fast
     * method; docs/inversion.md, "Window or cycles"): by the window
     * envelope with Ps / Q assumed to change slowly, or cycle by cycle;
     * 0 when the method does not choose (the paper method). */
    int ps_resolution;
    /* The upper mass's rest opening (m^2) the model ran with (a02; the
     * lower's is rest_opening_m2), and 95 % intervals of both (NaN where
     * given or not computed) with the correlation of their estimates. */
    double rest_opening_a02_m2;
    double rest_a01_lo_m2, rest_a01_hi_m2, rest_a02_lo_m2, rest_a02_hi_m2;
    double rest_a01_a02_corr;
    /* GLS_FIT_KIND_STATIONARY (one frame: constant Q, Ps, q_asym, a01,
     * a02) or _TIME_DEPENDENT, and why that kind was kept, in words. */
    int fit_kind;
    char fit_kind_text[200];
    /* The recording's whole opening-to-opening cycles, and per analysis
     * frame (NaN for a stationary fit without frames). */
    size_t whole_cycles;
    double cycles_per_frame;
    /* 1 if the fitted state was checked as a self-sustained oscillation
     * (it persists, with a margin from the pressed limit), 0 if it exists
     * only as a transient or at the limit (limit_text says which). */
    int limit_cycle;
    char limit_text[200];
    /* Ps in two parts (docs/inversion.md, "What the trajectories
     * determine"). ps_pa above is the absolute Ps on the scale
     * ps_scale_source says, ps_lo_pa/ps_hi_pa its 95 % interval with the
     * noise, the rest shape, the mass rule, the calibration and the scale;
     * per frame: */
    double *ps_rel, *ps_rel_lo, *ps_rel_hi; /* Ps / its mean over the fitted
                                               frames, and 95 % interval */
    double *ps_model_pa;   /* the fitted model's own Ps (SH95's tissue, the
                              seed's rule): what the fit simulated */
    double *ps_scale;      /* ps_pa / ps_model_pa: the tissue's scale at the
                              frame (the rule's change times the absolute) */
    double *length_m;      /* the recording's vibrating length at the frame
                              (m; NaN where not measured) */
    int ps_scale_source;   /* GLS_PS_SCALE_* (never AUTO) */
    int mass_rule;         /* GLS_MASS_RULE_* (never AUTO) */
    int calibration;       /* GLS_CALIBRATION_* (never AUTO) */
    double calibration_rel_sd;
    double ps_scale_factor;  /* the absolute scale at the recording's mean */
    double ps_scale_lo, ps_scale_hi; /* its 95 % range */
    double length_median_m;  /* the recording's vibrating length (NaN) */
    double ps_rest_rel_sd;   /* the rest shape's share of ln Ps (median) */
    char ps_scale_text[400]; /* what absolute Ps rests on, in words */
    char mass_rule_text[240];
    /* Non-empty where the recording's vibrating length contradicts its
     * calibration (outside GLS_LENGTH_MIN_M..GLS_LENGTH_MAX_M), in words. */
    char length_warning[240];
    /* Where the rest opening came from: GLS_REST_SOURCE_*. */
    int rest_source;
    /* The noise refits (gls_ps_scale_options.noise_refits) that entered
     * the intervals, and their spread of ln Ps (the median over the
     * frames; NaN: none). */
    unsigned noise_refits;
    double ps_noise_rel_sd;
} gls_invert_result;

/* How far the calibration moves r's absolute Ps, in words, into buf (cap
 * bytes): "Ps scales about 1.7:1 with the calibration (0.02 mm/px,
 * assumed, +-35 %)", mm_per_px the recording's (NULL or not a number: left
 * out); "" where the calibration is exact, a measured pressure sets the
 * scale, or the leverage is not known. */
void gls_invert_calibration_words(const gls_invert_result *r, const char *mm_per_px,
                                  char *buf, size_t cap);

/* The vibrating length of human folds as a camera measures it: from a
 * newborn's membranous fold (about 3 mm), or the visible gap of a short
 * fold whose ends stay closed, to a long male fold stretched (Titze &
 * Story 2002: L0 10 mm female, 16 mm male, strains -0.2 to 0.5). */
#define GLS_LENGTH_MIN_M 0.003
#define GLS_LENGTH_MAX_M 0.025

/* gls_invert_result.ps_resolution: the 150 ms window's envelope with a
 * strong prior on the second differences of ln(Ps / Q) (the recording
 * showed no faster change than that), or the cycles' own amplitudes with
 * a prior on ln Ps whose weight generalised cross-validation chose. */
#define GLS_PS_RESOLUTION_WINDOW 1
#define GLS_PS_RESOLUTION_CYCLES 2
/* "auto", "window", "cycles" for GLS_PS_RESOLUTION_* (NULL beyond). */
const char *gls_invert_ps_resolution_name(int resolution);

/* Why a fit is beyond the model's reach (gls_invert_result.reach). */
/* The fitted rest opening is pressed as far as the fit took it: within
 * 5 % of its pressed limit, or pressed with the model still open longer
 * than the recording by more than GLS_REACH_OQ_TOL on a side. */
#define GLS_REACH_REST_PRESSED 1u
/* A side's recorded open quotient is below the model's floor by more
 * than GLS_REACH_OQ_TOL (no rest opening matches its closed phase). */
#define GLS_REACH_OQ_BELOW 2u
/* With one of the above, the median Ps exceeds GLS_REACH_PS_MAX_PA: the
 * amplitude of folds held pressed is made up by pressure. */
#define GLS_REACH_PS_HIGH 4u
/* The open quotient's tolerance: the bar for model against
 * recording. */
#define GLS_REACH_OQ_TOL 0.05
/* 30 cm H2O: above loud speech (normal conversational phonation runs at
 * 3-10 cm H2O, loud voice up to about 20-30). */
#define GLS_REACH_PS_MAX_PA (30.0 * GLS_PA_PER_CMH2O)

/* Frees r; NULL is allowed. */
void gls_invert_result_free(gls_invert_result *r);

/* What a fit's converged = 0 means (gls_invert_result_verdict). */
typedef enum {
    GLS_VERDICT_CONVERGED = 0, /* the method's test held, every bar met */
    GLS_VERDICT_UNSETTLED,     /* the method's own test did not hold within
                                  its bound: the parameters still moved */
    GLS_VERDICT_BEYOND_REACH   /* the parameters settled, and still the
                                  model misses the recording: a bar
                                  missed, the reach (reach_text) or the
                                  limit cycle (limit_text) */
} gls_invert_verdict;

/* Returns the verdict of r: converged, not settled, or settled where the
 * model cannot reach the recording (r->status says how). */
gls_invert_verdict gls_invert_result_verdict(const gls_invert_result *r);

/* "converged", "not settled", "beyond reach" for GLS_VERDICT_* (NULL
 * beyond). */
const char *gls_invert_verdict_name(gls_invert_verdict v);

/* The verdict of r in one line, as the warning that glissando prints and
 * the Python package warns (no "glissando: warning: " prefix), into buf
 * (cap bytes); "" where r converged within the model's reach. input names
 * the recording, method the method; more_passes, where not NULL, is the
 * caller's way to ask for more passes ("--max-passes"), named where the
 * passes did not settle. */
void gls_invert_verdict_text(const gls_invert_result *r, const char *input,
                             const char *method, const char *more_passes, char *buf,
                             size_t cap);

/* Inverts in into *out (free with gls_invert_result_free) with the method
 * o->method. Returns GLS_OK (check out->converged), GLS_ENODATA if no frame
 * is voiced (diag says so), GLS_EINVAL for bad options or input, GLS_ENOMEM,
 * GLS_ENOCONV if a least-squares system is singular, or GLS_EDIVERGE. A run
 * that meets its bound without converging still returns GLS_OK with
 * converged = 0 and the frames flagged. */
gls_status gls_invert(const gls_invert_input *in, const gls_invert_options *o,
                      gls_invert_result **out, gls_diag *diag);

/* Fits constant Q, Ps, q_asym and rest openings a01, a02 to the whole
 * recording in (both sides if in->x_right_m; in->nframes, in->t_s and the
 * analyzers are not used): the model's steady oscillation, started on its
 * limit cycle at the fitted phase (docs/inversion.md, "The stationary
 * fit"). The result has one frame at the recording's middle. Returns
 * GLS_OK, GLS_ENODATA (no whole opening-to-opening cycle: diag says how
 * many), GLS_ENOCONV (no steady oscillation of the model matches),
 * GLS_EINVAL or GLS_ENOMEM. */
gls_status gls_invert_stationary(const gls_invert_input *in, const gls_invert_options *o,
                                 gls_invert_result **out, gls_diag *diag);

/* Counts the whole opening-to-opening cycles of x (n samples at fs_hz:
 * upward crossings of 30 % of its range, with hysteresis) into *whole,
 * and their frequency (Hz; NaN without a whole cycle) into *f0_hz.
 * Returns 1 if x moves beyond its camera's noise and pixel (10 noise
 * sigmas, 3 pixels), else 0 (no cycle is then counted). */
int gls_invert_count_cycles(const double *x, size_t n, double fs_hz, size_t *whole,
                            double *f0_hz);

/* Returns the left/right phase difference (degrees, positive: the right
 * side leads) of the recording (left, right; res->n samples each) at the
 * frames of res with a measured f0: the median of the cross-correlation
 * lag over each frame's window, times f0. NaN if no frame gives one (or
 * out of memory). For the warning that a one-sided fit ignores an
 * asymmetry. */
double gls_invert_lr_phase_deg(const gls_invert_result *res, const double *left,
                               const double *right);

/* The standard analyzer, built on the signal module (glissando/signal.h):
 * f0 and envelope from the STFT track at its frames, and from the glottal
 * cycles at the extra knots before the first and after the last frame,
 * where no whole window fits (so Q(t) and Ps(t) are fitted to the ends of
 * the recording). One per signal length and rate. */
typedef struct gls_invert_analyzer gls_invert_analyzer;

/* Allocates an analyzer in *out for signals of at most n samples at fs_hz
 * with signal parameters p (NULL: defaults). Returns GLS_OK, GLS_ERANGE
 * (diag says which setting), GLS_ENODATA (the recording is shorter than
 * one analysis window) or GLS_ENOMEM. Free with gls_invert_analyzer_free. */
gls_status gls_invert_analyzer_alloc(gls_invert_analyzer **out, double fs_hz,
                                     size_t n, const gls_signal_options *p,
                                     gls_diag *diag);

/* Frees a; NULL is allowed. */
void gls_invert_analyzer_free(gls_invert_analyzer *a);

/* The analysis window a uses (s). */
double gls_invert_analyzer_window_s(const gls_invert_analyzer *a);

/* The knot times for an n-sample recording: the analysis frames, extended
 * at the frame spacing towards both ends. Returns a pointer owned by a and
 * the count in *nk. */
const double *gls_invert_analyzer_knots(const gls_invert_analyzer *a,
                                        size_t *nk);

/* A gls_frame_analyzer over the cycles around each knot: f0 = cycles /
 * their total length and envelope = their mean peak, for the cycles whose
 * middle lies within half a knot spacing of the knot (at least the cycle
 * containing it). user is the gls_invert_analyzer. */
gls_status gls_invert_analyzer_local(void *user, const double *x, size_t n,
                                     double fs_hz, size_t nframes,
                                     const double *t_s, double *f0_hz,
                                     double *env_m);

/* A gls_frame_analyzer: user is the gls_invert_analyzer. */
gls_status gls_invert_analyzer_run(void *user, const double *x, size_t n,
                                   double fs_hz, size_t nframes,
                                   const double *t_s, double *f0_hz,
                                   double *env_m);

#ifdef __cplusplus
}
#endif

#endif
