/* glissando — the inversion: Q(t) and Ps(t) from an edge trajectory.
 *
 * Two methods (SPEC §3):
 *  - GLS_INVERT_PAPER, the seed's Fig. 2 scheme, faithfully: Q from seed
 *    Eq. 4, Ps = 16 cm H2O, then fixed relative increments (1e-3) of Q
 *    where the model's f0 is off and of Ps where its envelope is off, pitch
 *    re-matched after every envelope phase, until both thresholds hold.
 *  - GLS_INVERT_FAST, the default: the similarity law's closed form per
 *    frame, then a few passes of the full time-dependent simulation that
 *    correct Q for cycle phase (a least-squares step on the measured
 *    model-vs-recording lag at every knot, and the start phase) and Ps for
 *    amplitude (a Newton step through d ln H / d ln p).
 * Q(t) and Ps(t) live at the analysis frames and are interpolated by the
 * schedule's Steffen spline. The model is symmetric (q_asym = 1). */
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

typedef enum { GLS_INVERT_FAST = 0, GLS_INVERT_PAPER = 1 } gls_invert_method;

/* Per-frame flags: why a frame's estimate is not to be trusted. */
enum {
    GLS_FRAME_UNVOICED = 1u << 0, /* no phonation measured in the recording */
    GLS_FRAME_AMP_LOW = 1u << 1,  /* envelope below the model's reach */
    GLS_FRAME_AMP_HIGH = 1u << 2, /* envelope above the model's reach */
    GLS_FRAME_Q_RANGE = 1u << 3,  /* f0 would need Q outside [q_min, q_max] */
    GLS_FRAME_JUMP = 1u << 4,     /* f0 differs > 25 % from a neighbour */
    GLS_FRAME_UNFIT = 1u << 5     /* thresholds not met at this frame */
};

/* Measures, for signal x (n samples at fs_hz, in m), the f0 (Hz; NaN where
 * there is no phonation) and the envelope (m) at nframes frame times t_s.
 * The inversion applies it to the recording and to the model alike, so
 * both are measured the same way. Returns GLS_OK or an error. */
typedef gls_status (*gls_frame_analyzer)(void *user, const double *x,
                                         size_t n, double fs_hz,
                                         size_t nframes, const double *t_s,
                                         double *f0_hz, double *env_m);

typedef struct {
    gls_invert_method method;
    unsigned max_passes;       /* fast: refinement simulations (12) */
    double phase_tol_cycles;   /* fast: RMS phase error to stop (0.01) */
    double amp_tol;            /* fast: RMS relative amplitude error (0.003) */
    unsigned max_iterations;   /* paper: simulations at most (4000) */
    double paper_step;         /* paper: relative increment of Q, Ps (1e-3) */
    double paper_f0_tol;       /* paper: per-frame relative f0 threshold (0.002) */
    double paper_env_tol;      /* paper: per-frame relative envelope (0.01) */
    double q_min, q_max;       /* physiological reach of Q (0.3, 8) */
    unsigned steps_per_sample; /* RK4 steps per sample; 0: at most 10 us */
    double ps_mean_window_s;   /* sliding mean of Ps (seed Fig. 5c)
                                  (GLS_PS_MEAN_WINDOW_S) */
    /* Optional progress report, fraction in [0, 1]; may be NULL. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
} gls_invert_options;

/* Returns the defaults above. */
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
} gls_invert_input;

/* The result: per frame and per sample, plus statistics. One allocation. */
typedef struct {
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
    unsigned iterations;               /* passes (fast) or iterations (paper) */
    unsigned long simulations;         /* forward simulations run */
    unsigned long long rk4_steps;
    double correlation;                /* Pearson r, fit vs recording, raw */
    double f0_rel_rms, env_rel_rms;    /* over usable frames */
    double phase_rms_cycles;           /* fast: last measured phase error */
    double elapsed_s;
    unsigned steps_per_sample;
    char note[512];                    /* frames flagged, as time spans */
} gls_invert_result;

/* Frees r; NULL is allowed. */
void gls_invert_result_free(gls_invert_result *r);

/* Inverts in into *out (free with gls_invert_result_free). Returns GLS_OK
 * (check out->converged), GLS_ENODATA if no frame is voiced (diag says so),
 * GLS_EINVAL for bad options or input, GLS_ENOMEM, or GLS_EDIVERGE. A run
 * that meets its bound without converging still returns GLS_OK with
 * converged = 0 and the frames flagged. */
gls_status gls_invert(const gls_invert_input *in, const gls_invert_options *o,
                      gls_invert_result **out, gls_diag *diag);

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
