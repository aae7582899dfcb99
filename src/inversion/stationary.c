/* The stationary fit (see glissando/invert.h, gls_invert_stationary, and
 * docs/inversion.md, "The stationary fit"): constant Q, Ps, a01, a02 and
 * q_asym fitted to the whole recording, for clips too short to resolve a
 * change of the parameters, and as the baseline a time-dependent fit must
 * beat.
 *
 * The similarity law makes it cheap. With constant parameters the steady
 * state depends on the shape (u1, u2, q_asym), u_i = a0i Q / Ps, alone: at
 * Q = 1 and a reference pressure p_ref the model's limit cycle g_a(tau)
 * (one period T1 = 1 / F) gives the trajectory of every (Q, Ps) of that
 * shape as x_a(t) = s g_a(f t + phase), with f = Q F the frequency, s =
 * (Ps / Q) / p_ref the amplitude and the rest openings a0i = u_i p_ref s
 * (the equations are homogeneous of degree one in x, a0 and Ps). So one
 * simulation per shape, and the frequency, phase and amplitude are fitted
 * to the samples by Gauss-Newton on the tabulated cycle; the shape by
 * Nelder-Mead (GSL) from the best of a small grid. */
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "glissando/camera.h"
#include "inversion/invert_impl.h"

/* The reference pressure of the shape simulations (Pa). */
#define P_REF_PA (8.0 * GLS_PA_PER_CMH2O)
/* Their step (s at Q = 1; a standard period is about 7 ms). */
#define H_REF_S 5e-6
/* Warm-up periods: from rest, and continuing from a neighbouring shape. */
#define WARM_FIRST 60
#define WARM_NEXT 20
/* A cycle is steady when the peak changes by less than this (relative)
 * between two windows of STEADY_WINDOW periods. */
#define STEADY_WINDOW 5
#define STEADY_TOL 2e-3
/* The longest extra warm-up a shape gets to settle (periods). */
#define SETTLE_MAX 200
/* The check of the fitted state: it persists this many periods, and so
 * does the shape pressed by LIMIT_MARGIN further. */
#define PERSIST_PERIODS 200
#define LIMIT_MARGIN 0.05
/* Tabulated cycle: at most this many points. */
#define CYCLE_MAX 8192
/* The two-sided 95 % point of the normal distribution. */
#define Z95 1.959964

/* One shape's limit cycle at Q = 1, p_ref. */
typedef struct {
    int ok;                       /* a steady oscillation */
    double period_s;              /* T1 */
    double len;                   /* T1 / H_REF_S: steps in the period */
    size_t m;                     /* points tabulated (len < m) */
    double g[2][CYCLE_MAX + 1];   /* the observable per side, periodic */
    double y0[GLS_STATE_DIM];     /* the state at the period's start */
} shape_cycle;

/* The fitting context. */
typedef struct {
    const double *x[2];           /* the recording's sides (m) */
    int sides;
    size_t n;
    double fs_hz;
    int observable;
    int fit_u2, fit_qa;           /* which shape parameters are free */
    double u2_over_u1;            /* tied a02 = a01: NaN when free */
    double u1_fixed, u2_fixed;    /* NaN when fitted */
    gls_model_params mp;
    gls_schedule *sched;
    gls_rk4 *rk4;
    double y_cont[GLS_STATE_DIM]; /* the last steady state: continuation */
    int have_cont;
    double f_start;               /* the recording's frequency (Hz) */
    double amp;                   /* the recording's median peak (m) */
    unsigned long simulations;
    shape_cycle cyc;              /* scratch cycle */
    double qa_start;              /* q_asym from the sides' phase */
    double oq_exp[2];             /* the recording's open quotients */
    double oq_se[2];              /* their standard errors */
    double oq_weight[2];          /* their weights in the objective */
    /* The recording's camera: the smoothing residual (m) and the pixel
     * (m; 0: none), put on the model before its open quotient is
     * measured, so that both are measured through the same camera. */
    double cam_noise, cam_quant;
    double *buf;                  /* 3 n: the model, its camera copy, scratch */
} stat_ctx;

#define CAMERA_DRAWS 4

/* The fitted timing and amplitude of a shape. */
typedef struct {
    double f_hz, phase, s;        /* x = s g(f t + phase) */
    double sse;
} timing;

/* Interpolates the periodic cycle g (len steps a period, linear between
 * the tabulated points) at phase th (cycles); its slope per cycle into
 * *slope if not NULL. */
static double cycle_at(const double *g, double len, double th, double *slope)
{
    const double u = (th - floor(th)) * len;
    size_t i = (size_t)u;
    if ((double)i >= len)
        i = (size_t)len;
    const double fr = u - (double)i;
    const double a = g[i], b = g[i + 1];
    if (slope)
        *slope = (b - a) * len;
    return a + fr * (b - a);
}

/* The sum of squares of the recording against s g(f t + phase) with the
 * best s (linear), into t->s, t->sse. */
static void timing_sse(const stat_ctx *c, const shape_cycle *sc, timing *t)
{
    double sxg = 0.0, sgg = 0.0, sxx = 0.0;
    for (int a = 0; a < c->sides; a++) {
        for (size_t j = 0; j < c->n; j++) {
            const double th = t->f_hz * (double)j / c->fs_hz + t->phase;
            const double g = cycle_at(sc->g[a], sc->len, th, NULL);
            sxg += c->x[a][j] * g;
            sgg += g * g;
            sxx += c->x[a][j] * c->x[a][j];
        }
    }
    t->s = sgg > 0.0 ? sxg / sgg : 0.0;
    t->sse = sgg > 0.0 ? sxx - sxg * sxg / sgg : sxx;
}

/* Gauss-Newton (Levenberg-Marquardt damped) on (f, phase, s) from *t. */
static void timing_refine(const stat_ctx *c, const shape_cycle *sc, timing *t)
{
    double lambda = 1e-3;
    timing_sse(c, sc, t);
    for (int it = 0; it < 40; it++) {
        double A[3][3] = {{0}}, b[3] = {0};
        for (int a = 0; a < c->sides; a++) {
            for (size_t j = 0; j < c->n; j++) {
                const double tj = (double)j / c->fs_hz;
                double dg;
                const double g = cycle_at(sc->g[a], sc->len, t->f_hz * tj + t->phase, &dg);
                const double r = c->x[a][j] - t->s * g;
                const double J[3] = {t->s * dg * tj, t->s * dg, g};
                for (int p = 0; p < 3; p++) {
                    b[p] += J[p] * r;
                    for (int q = 0; q < 3; q++)
                        A[p][q] += J[p] * J[q];
                }
            }
        }
        int improved = 0;
        for (int tries = 0; tries < 8 && !improved; tries++) {
            double M[3][3], d[3];
            for (int p = 0; p < 3; p++) {
                for (int q = 0; q < 3; q++)
                    M[p][q] = A[p][q] + (p == q ? lambda * A[p][p] + 1e-300 : 0.0);
                d[p] = b[p];
            }
            /* Gaussian elimination, 3 x 3. */
            int bad = 0;
            for (int p = 0; p < 3 && !bad; p++) {
                if (!(fabs(M[p][p]) > 0.0)) {
                    bad = 1;
                    break;
                }
                for (int q = p + 1; q < 3; q++) {
                    const double fct = M[q][p] / M[p][p];
                    for (int r = p; r < 3; r++)
                        M[q][r] -= fct * M[p][r];
                    d[q] -= fct * d[p];
                }
            }
            if (bad)
                return;
            for (int p = 2; p >= 0; p--) {
                for (int q = p + 1; q < 3; q++)
                    d[p] -= M[p][q] * d[q];
                d[p] /= M[p][p];
            }
            timing trial = *t;
            trial.f_hz += d[0];
            trial.phase += d[1];
            if (!(trial.f_hz > 0.0)) {
                lambda *= 10.0;
                continue;
            }
            timing_sse(c, sc, &trial);
            if (trial.sse < t->sse) {
                const double gain = t->sse - trial.sse;
                *t = trial;
                lambda = fmax(lambda / 10.0, 1e-9);
                improved = 1;
                if (gain < 1e-12 * (t->sse + 1e-30))
                    return;
            } else {
                lambda *= 10.0;
            }
        }
        if (!improved)
            return;
    }
}

/* The best timing of shape sc for the recording: the frequency from the
 * recording's, the phase from a grid, then Gauss-Newton. */
static timing timing_fit(const stat_ctx *c, const shape_cycle *sc)
{
    timing best = {c->f_start, 0.0, 0.0, INFINITY};
    for (int i = 0; i < 48; i++) {
        timing t = {c->f_start, (double)i / 48.0, 0.0, 0.0};
        timing_sse(c, sc, &t);
        if (t.sse < best.sse && t.s > 0.0)
            best = t;
    }
    timing_refine(c, sc, &best);
    best.phase -= floor(best.phase);
    return best;
}

/* Sets the model to shape (u1, u2, qa) at Q = 1, p_ref. */
static gls_status shape_set(stat_ctx *c, double u1, double u2, double qa)
{
    c->mp.a01_m2 = u1 * P_REF_PA;
    c->mp.a02_m2 = u2 * P_REF_PA;
    const double q = 1.0, ps = P_REF_PA;
    gls_status st = gls_schedule_update(c->sched, &q, &ps, &qa, NULL);
    if (st == GLS_OK)
        st = gls_rk4_set_params(c->rk4, &c->mp, NULL);
    if (st == GLS_OK)
        gls_rk4_set_schedule(c->rk4, c->sched);
    return st;
}

static double observe(const stat_ctx *c, const double *y, int a)
{
    return gls_model_observe_m(&c->mp, c->observable, y[GLS_IDX(a, GLS_STATE_X1)],
                               y[GLS_IDX(a, GLS_STATE_X2)]);
}

/* Runs about nper periods of period_s: the peak of the left observable
 * into *peak and the times of the lower mass's upward crossings of *level
 * (NaN: of the running mean) into tc (at most cap); *level becomes the
 * mean of x1 over the run. Returns the number of crossings. */
static size_t run_periods(stat_ctx *c, double period_s, double nper, double *level,
                          double *peak, double *tc, size_t cap, gls_status *st)
{
    const unsigned long steps = (unsigned long)ceil(nper * period_s / H_REF_S);
    double prev = gls_rk4_state(c->rk4)[GLS_IDX(0, GLS_STATE_X1)];
    double sum = 0.0;
    size_t nc = 0;
    *peak = 0.0;
    *st = GLS_OK;
    for (unsigned long i = 0; i < steps; i++) {
        *st = gls_rk4_advance(c->rk4, 1);
        if (*st != GLS_OK)
            return nc;
        const double *y = gls_rk4_state(c->rk4);
        const double x1 = y[GLS_IDX(0, GLS_STATE_X1)];
        sum += x1;
        const double lev = isfinite(*level) ? *level : sum / (double)(i + 1);
        *peak = fmax(*peak, observe(c, y, 0));
        if (prev < lev && x1 >= lev && nc < cap)
            tc[nc++] = gls_rk4_time(c->rk4) - H_REF_S * (x1 - lev) / (x1 - prev);
        prev = x1;
    }
    *level = steps ? sum / (double)steps : *level;
    return nc;
}

/* The period from crossing times (the mean spacing of the last ones). */
static double crossings_period(const double *tc, size_t nc, double fallback)
{
    if (nc < 3)
        return fallback;
    const size_t use = nc - 1 < 8 ? nc - 1 : 8;
    return (tc[nc - 1] - tc[nc - 1 - use]) / (double)use;
}

/* Simulates shape (u1, u2, qa) to its limit cycle into c->cyc (or *out):
 * from the continuation state if any, else from the folds 0.5 mm apart.
 * extra: periods of warm-up beyond the default. A cycle that keeps
 * changing (a transient: decaying near the pressed limit) is not ok. */
static gls_status shape_cycle_run(stat_ctx *c, double u1, double u2, double qa,
                                  unsigned extra, shape_cycle *out)
{
    out->ok = 0;
    gls_status st = shape_set(c, u1, u2, qa);
    if (st != GLS_OK)
        return st;
    double y[GLS_STATE_DIM] = {0};
    unsigned warm = WARM_NEXT;
    if (c->have_cont) {
        memcpy(y, c->y_cont, sizeof y);
    } else {
        for (int a = 0; a < 2; a++)
            y[GLS_IDX(a, GLS_STATE_X1)] = y[GLS_IDX(a, GLS_STATE_X2)] =
                5e-4 + fmax(0.0, -0.5 * fmin(c->mp.a01_m2, c->mp.a02_m2) / c->mp.l_m);
        warm = WARM_FIRST;
    }
    warm += extra;
    gls_rk4_reset(c->rk4, 0.0, y);
    c->simulations++;
    double period = 1.0 / 136.0, peak_a = 0.0, peak_b = 0.0, tc[64], level = NAN;
    size_t nc = run_periods(c, period, warm, &level, &peak_a, tc, 64, &st);
    if (st != GLS_OK)
        return GLS_OK; /* blew up: not ok */
    period = crossings_period(tc, nc, period);
    if (nc < 3 || !(period > 0.0))
        return GLS_OK;
    /* Steady: the peak over two successive windows. */
    unsigned spent = 0;
    for (;;) {
        nc = run_periods(c, period, STEADY_WINDOW, &level, &peak_a, tc, 64, &st);
        if (st != GLS_OK || nc < 2)
            return GLS_OK;
        period = crossings_period(tc, nc, period);
        nc = run_periods(c, period, STEADY_WINDOW, &level, &peak_b, tc, 64, &st);
        if (st != GLS_OK || nc < 2 || !(peak_b > 1e-7))
            return GLS_OK;
        period = crossings_period(tc, nc, period);
        spent += 2 * STEADY_WINDOW;
        if (fabs(peak_b / peak_a - 1.0) < STEADY_TOL)
            break;
        if (spent >= SETTLE_MAX)
            return GLS_OK;
    }
    /* One period tabulated from here (the phase is arbitrary). */
    const double len = period / H_REF_S;
    const size_t m = (size_t)ceil(len) + 1;
    if (len < 16.0 || m > CYCLE_MAX)
        return GLS_OK;
    memcpy(out->y0, gls_rk4_state(c->rk4), sizeof out->y0);
    for (size_t i = 0; i <= m; i++) {
        const double *yy = gls_rk4_state(c->rk4);
        for (int a = 0; a < 2; a++)
            out->g[a][i] = observe(c, yy, a);
        if (i < m && (st = gls_rk4_advance(c->rk4, 1)) != GLS_OK)
            return GLS_OK;
    }
    out->m = m;
    out->len = len;
    out->period_s = period;
    out->ok = 1;
    memcpy(c->y_cont, out->y0, sizeof c->y_cont);
    c->have_cont = 1;
    return GLS_OK;
}

/* The shape vector of the optimiser: (u1 [, u2] [, ln qa]) in mm^2 per
 * cm H2O (u) so that the steps are of order one. */
#define U_SCALE (1e-6 / GLS_PA_PER_CMH2O)

static void shape_unpack(const stat_ctx *c, const gsl_vector *v, double *u1, double *u2,
                         double *qa)
{
    size_t i = 0;
    *u1 = isfinite(c->u1_fixed) ? c->u1_fixed : gsl_vector_get(v, i++) * U_SCALE;
    if (c->fit_u2)
        *u2 = gsl_vector_get(v, i++) * U_SCALE;
    else
        *u2 = isfinite(c->u2_fixed) ? c->u2_fixed : *u1 * c->u2_over_u1;
    *qa = c->fit_qa ? exp(gsl_vector_get(v, i)) : 1.0;
}

/* The open quotients' mismatch enters the objective as the second part
 * of one least-squares criterion: the relative sum of squares is (up to
 * the recording's scale) sum r^2 / sum x^2, whose noise per sample is
 * about f / N at the best fit, and the open quotient of each side is
 * measured with the standard error of its cycles' scatter. So the
 * mismatch d of side a weighs (f / N) (d / se_a)^2, with f and N from the
 * start's grid (c->oq_weight), and se_a at least OQ_SE_MIN (a clip of two
 * cycles tells little of its scatter). The sum of squares alone hardly
 * sees how long the folds stay closed, which is what identifies the rest
 * openings. */
#define OQ_SE_MIN 0.01
/* At most this weight: where the model fits badly (a large residual) the
 * open quotients must not take over the fit (0.05 of mismatch then costs
 * 0.005, a correlation 0.99 -> 0.985 of a pulse). */
#define OQ_WEIGHT_MAX 2.0

static double open_quotient(const double *x, size_t n, double fs_hz, const double *tc,
                            size_t nc, double *scratch, double *se);
static size_t recording_openings(const double *x, size_t n, double fs_hz, double *tc,
                                 size_t cap, double *amp);

/* The open quotient of side a of shape sc under timing t as the
 * recording's camera would show it: the model at the recording's samples,
 * the camera's Gaussian noise (the recording's smoothing residual less the
 * clean model's own, the signal's share, and the pixel's) and its pixel
 * put on it, the mean over CAMERA_DRAWS fixed draws, each measured as the
 * recording is. */
static double camera_open_quotient(stat_ctx *c, const shape_cycle *sc, const timing *t, int a)
{
    double *mod = c->buf, *cam = c->buf + c->n, *scr = c->buf + 2 * c->n;
    for (size_t j = 0; j < c->n; j++)
        mod[j] = t->s * cycle_at(sc->g[a], sc->len, t->f_hz * (double)j / c->fs_hz + t->phase,
                                 NULL);
    const double sig = gls__camera_noise(mod, c->n, scr);
    const double v = c->cam_noise * c->cam_noise - sig * sig - c->cam_quant * c->cam_quant / 12.0;
    const double sigma = sqrt(fmax(0.0, v));
    double sum = 0.0;
    int m = 0;
    for (int d = 0; d < (sigma > 0.0 ? CAMERA_DRAWS : 1); d++) {
        memcpy(cam, mod, c->n * sizeof *cam);
        if (gls_camera_apply(cam, c->n, sigma, c->cam_quant, 7919u * (unsigned long)(d + 1)) !=
            GLS_OK)
            continue;
        double tc[4096], amp;
        const size_t nc = recording_openings(cam, c->n, c->fs_hz, tc, 4096, &amp);
        const double oq = open_quotient(cam, c->n, c->fs_hz, tc, nc, scr, NULL);
        if (isfinite(oq)) {
            sum += oq;
            m++;
        }
    }
    return m ? sum / m : NAN;
}

/* Is a pressed shape's oscillation kept when pressed LIMIT_MARGIN
 * further (continuing from its cycle)? Shapes with both openings open
 * are far from the pressed limit. The scratch cycle is overwritten. */
static int has_margin(stat_ctx *c, double u1, double u2, double qa)
{
    if (u1 >= 0.0 && u2 >= 0.0)
        return 1;
    const double d1 = u1 < 0.0 ? LIMIT_MARGIN * u1 : 0.0;
    const double d2 = u2 < 0.0 ? LIMIT_MARGIN * u2 : 0.0;
    shape_cycle *sc = &c->cyc;
    double ycont[GLS_STATE_DIM];
    memcpy(ycont, c->y_cont, sizeof ycont);
    const int ok = shape_cycle_run(c, u1 + d1, u2 + d2, qa, 0, sc) == GLS_OK && sc->ok;
    /* Continue the next evaluation from the shape's own cycle. */
    memcpy(c->y_cont, ycont, sizeof ycont);
    c->have_cont = 1;
    return ok;
}

/* The objective: the sum of squares after the best timing, relative to
 * the recording's, plus the open quotients' mismatch; a shape that does
 * not oscillate steadily, or only without a margin from the pressed
 * limit, costs more than any that does. */
static double objective(const gsl_vector *v, void *user)
{
    stat_ctx *c = user;
    double u1, u2, qa;
    shape_unpack(c, v, &u1, &u2, &qa);
    if (!(qa > 0.2 && qa < 5.0))
        return 10.0;
    if (shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) != GLS_OK || !c->cyc.ok)
        return 3.0 + fabs(u1 / U_SCALE) * 0.01;
    const timing t = timing_fit(c, &c->cyc);
    double sxx = 0.0;
    for (int a = 0; a < c->sides; a++)
        for (size_t j = 0; j < c->n; j++)
            sxx += c->x[a][j] * c->x[a][j];
    double f = t.sse / fmax(sxx, 1e-300);
    for (int a = 0; a < c->sides; a++) {
        const double d = camera_open_quotient(c, &c->cyc, &t, a) - c->oq_exp[a];
        if (isfinite(d))
            f += c->oq_weight[a] * d * d;
    }
    if (!has_margin(c, u1, u2, qa))
        f += 1.0;
    return f;
}

/* Whether a signal of range `range` (m) moves beyond its camera's noise
 * and pixel: a swing of at least 3 pixels and 10 noise sigmas (a still
 * glottis on a noisy, quantised camera crosses any level by chance; a
 * pulse sampled a few times a cycle, whose smoothing residual the noise
 * estimate takes for noise, passes by repeating: see repeats). */
static int moves_beyond_noise(const double *x, size_t n, double range)
{
    double *scratch = malloc(n * sizeof *scratch);
    if (!scratch)
        return 1;
    const double noise = gls__camera_noise(x, n, scratch);
    const double pixel = gls__camera_pixel(x, n, scratch);
    free(scratch);
    return range > 3.0 * pixel && range > 10.0 * noise;
}

/* Whether x repeats at the openings' mean spacing (normalised
 * autocorrelation at that lag at least 0.5): a pulse sampled a few times
 * a cycle, whose smoothing residual a noise estimate takes for noise,
 * still does; a still glottis's noise does not. */
static int repeats(const double *x, size_t n, double fs_hz, const double *tc, size_t nc)
{
    if (nc < 2)
        return 0;
    const size_t lag = (size_t)lround((tc[nc - 1] - tc[0]) / (double)(nc - 1) * fs_hz);
    if (lag < 2 || lag + 4 > n)
        return 0;
    double mean = 0.0;
    for (size_t j = 0; j < n; j++)
        mean += x[j] / (double)n;
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (size_t j = 0; j + lag < n; j++) {
        const double a = x[j] - mean, b = x[j + lag] - mean;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    return sxx > 0.0 && syy > 0.0 && sxy / sqrt(sxx * syy) >= 0.5;
}

/* The recording's cycles: upward crossings of 30 % of the robust range
 * (with hysteresis 15 %-45 %) of side 0, into tc (s); the median peak of
 * the whole cycles into *amp. Returns the crossings found. */
static size_t recording_openings(const double *x, size_t n, double fs_hz, double *tc,
                                 size_t cap, double *amp)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; j < n; j++) {
        lo = fmin(lo, x[j]);
        hi = fmax(hi, x[j]);
    }
    *amp = hi;
    if (!(hi > lo))
        return 0;
    const double l_lo = lo + 0.15 * (hi - lo), l_mid = lo + 0.3 * (hi - lo),
                 l_hi = lo + 0.45 * (hi - lo);
    size_t nc = 0;
    /* A clip that starts below the middle level may open at once: the
     * crossing between its first samples counts. */
    int armed = x[0] < l_mid;
    for (size_t j = 1; j < n; j++) {
        if (x[j] < l_lo)
            armed = 1;
        if (armed && x[j] >= l_hi) {
            /* The crossing of l_mid before j. */
            size_t i = j;
            while (i > 0 && x[i - 1] >= l_mid)
                i--;
            if (i > 0 && nc < cap) {
                const double fr = (l_mid - x[i - 1]) / (x[i] - x[i - 1]);
                tc[nc++] = ((double)(i - 1) + fr) / fs_hz;
            }
            armed = 0;
        }
    }
    /* Crossings by chance: a still glottis on a noisy, quantised camera. */
    if (!moves_beyond_noise(x, n, hi - lo) && !repeats(x, n, fs_hz, tc, nc))
        return 0;
    return nc;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of v (m > 0 values; sorted in place). */
static double median_of(double *v, size_t m)
{
    qsort(v, m, sizeof *v, cmp_double);
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

/* The median of the whole cycles' peaks between the openings tc (nc) of
 * x; its largest value without a whole cycle (a camera's noise lifts the
 * largest of many cycles' peaks, not their median). */
static double cycle_peak(const double *x, size_t n, double fs_hz, const double *tc, size_t nc)
{
    double pk[64];
    size_t m = 0;
    for (size_t i = 0; i + 1 < nc && m < 64; i++) {
        const size_t j0 = (size_t)ceil(tc[i] * fs_hz), j1 = (size_t)floor(tc[i + 1] * fs_hz);
        double v = 0.0;
        for (size_t j = j0; j <= j1 && j < n; j++)
            v = fmax(v, x[j]);
        pk[m++] = v;
    }
    if (m == 0) {
        double v = 0.0;
        for (size_t j = 0; j < n; j++)
            v = fmax(v, x[j]);
        return v;
    }
    return median_of(pk, m);
}

/* The open quotient (GLS_SIMILARITY_OQ_LEVEL of each whole cycle's
 * peak, linear between samples), the median over the whole cycles
 * between the openings tc (nc); the whole clip against its peak if there
 * is no whole cycle. */
static double open_quotient(const double *x, size_t n, double fs_hz, const double *tc,
                            size_t nc, double *scratch, double *se)
{
    size_t m = 0;
    for (size_t i = 0; i + 1 < nc || (nc < 2 && i == 0); i++) {
        const size_t j0 = nc >= 2 ? (size_t)ceil(tc[i] * fs_hz) : 0;
        const size_t j1 = nc >= 2 ? (size_t)floor(tc[i + 1] * fs_hz) : n - 1;
        if (j1 <= j0 || j1 >= n)
            continue;
        double pk = 0.0;
        for (size_t j = j0; j <= j1; j++)
            pk = fmax(pk, x[j]);
        const double lev = GLS_SIMILARITY_OQ_LEVEL * pk;
        double open = 0.0;
        for (size_t j = j0; j < j1; j++) {
            const double a = x[j] - lev, b = x[j + 1] - lev;
            if (a > 0.0 && b > 0.0)
                open += 1.0;
            else if (a > 0.0 || b > 0.0)
                open += fmax(a, b) / fabs(a - b);
        }
        scratch[m++] = open / (double)(j1 - j0);
    }
    if (se) {
        /* The standard error of the cycles' mean (NaN for one cycle). */
        double mean = 0.0, ss = 0.0;
        for (size_t i = 0; i < m; i++)
            mean += scratch[i] / (double)m;
        for (size_t i = 0; i < m; i++)
            ss += (scratch[i] - mean) * (scratch[i] - mean);
        *se = m > 1 ? sqrt(ss / (double)(m - 1) / (double)m) : NAN;
    }
    if (m == 0)
        return NAN;
    return median_of(scratch, m);
}

/* The recording's frequency from its openings (least squares of the
 * opening times on their count); NaN without a whole cycle. */
static double openings_frequency(const double *tc, size_t nc)
{
    if (nc < 2)
        return NAN;
    double st = 0.0, si = 0.0, sii = 0.0, sit = 0.0;
    for (size_t i = 0; i < nc; i++) {
        si += (double)i;
        st += tc[i];
        sii += (double)i * (double)i;
        sit += (double)i * tc[i];
    }
    const double nn = (double)nc;
    const double period = (nn * sit - si * st) / (nn * sii - si * si);
    return period > 0.0 ? 1.0 / period : NAN;
}

int gls_invert_count_cycles(const double *x, size_t n, double fs_hz, size_t *whole,
                            double *f0_hz)
{
    double tc[4096], amp;
    const size_t nc = x && n > 1 ? recording_openings(x, n, fs_hz, tc, 4096, &amp) : 0;
    *whole = nc >= 2 ? nc - 1 : 0;
    *f0_hz = openings_frequency(tc, nc);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; x && j < n; j++) {
        lo = fmin(lo, x[j]);
        hi = fmax(hi, x[j]);
    }
    return n > 7 && hi > lo && (moves_beyond_noise(x, n, hi - lo) || nc >= 2);
}

/* Nelder-Mead from start v (its step sizes ss) to the best shape. */
static gls_status shape_minimise(stat_ctx *c, gsl_vector *v, const gsl_vector *ss,
                                 double *fbest)
{
    const size_t dim = v->size;
    gsl_multimin_function fn = {objective, dim, c};
    gsl_multimin_fminimizer *mm =
        gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, dim);
    if (!mm)
        return GLS_ENOMEM;
    if (gsl_multimin_fminimizer_set(mm, &fn, v, ss) != 0) {
        gsl_multimin_fminimizer_free(mm);
        return GLS_ENOCONV;
    }
    for (int it = 0; it < 120; it++) {
        if (gsl_multimin_fminimizer_iterate(mm) != 0)
            break;
        if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(mm), 2e-3) == GSL_SUCCESS)
            break;
    }
    gsl_vector_memcpy(v, gsl_multimin_fminimizer_x(mm));
    *fbest = gsl_multimin_fminimizer_minimum(mm);
    gsl_multimin_fminimizer_free(mm);
    return GLS_OK;
}

/* Packs shape (u1, u2, ln qa) into v (the free ones). */
static void shape_pack(const stat_ctx *c, double u1, double u2, double qa, gsl_vector *v)
{
    size_t i = 0;
    if (!isfinite(c->u1_fixed))
        gsl_vector_set(v, i++, u1 / U_SCALE);
    if (c->fit_u2)
        gsl_vector_set(v, i++, u2 / U_SCALE);
    if (c->fit_qa)
        gsl_vector_set(v, i, log(qa));
}

/* The right side's lead over the left of the recording (cycles, within
 * half a period either way) at frequency f: the lag of the best
 * correlation, parabolic between samples. */
static double sides_phase(const stat_ctx *c, double f_hz)
{
    const long half = lround(0.5 * c->fs_hz / f_hz);
    double best = -INFINITY, cm = 0.0, cp = 0.0;
    long bl = 0;
    double prev = NAN;
    for (long lag = -half - 1; lag <= half + 1; lag++) {
        double sxy = 0.0, sxx = 0.0, syy = 0.0;
        for (size_t j = 0; j < c->n; j++) {
            const long k = (long)j + lag;
            if (k < 0 || k >= (long)c->n)
                continue;
            sxy += c->x[0][k] * c->x[1][j];
            sxx += c->x[0][k] * c->x[0][k];
            syy += c->x[1][j] * c->x[1][j];
        }
        const double r = sxx > 0.0 && syy > 0.0 ? sxy / sqrt(sxx * syy) : -1.0;
        if (lag >= -half && lag <= half && r > best) {
            best = r;
            bl = lag;
            cm = prev;
        }
        if (lag == bl + 1)
            cp = r;
        prev = r;
    }
    double frac = 0.0;
    const double den = cm - 2.0 * best + cp;
    if (isfinite(cm) && den < 0.0)
        frac = 0.5 * (cm - cp) / den;
    /* x_right(t) best matches x_left(t + lag): the right leads by -lag. */
    return -((double)bl + frac) * f_hz / c->fs_hz;
}

/* The best start of a small grid of shapes (u in mm^2 per cm H2O). */
static void shape_grid(stat_ctx *c, gsl_vector *v)
{
    static const double g1[] = {-0.7, -0.45, -0.2, 0.05, 0.35, 0.7, 1.2};
    static const double rat[] = {0.5, 1.0, 2.0};
    double best = INFINITY;
    const size_t n1 = isfinite(c->u1_fixed) ? 1 : sizeof g1 / sizeof g1[0];
    const size_t n2 = c->fit_u2 ? sizeof rat / sizeof rat[0] : 1;
    gsl_vector *t = gsl_vector_alloc(v->size);
    if (!t)
        return;
    for (size_t i = 0; i < n1; i++) {
        const double u1 = isfinite(c->u1_fixed) ? c->u1_fixed : g1[i] * U_SCALE;
        for (size_t k = 0; k < n2; k++) {
            /* Ratios about a small opening are offsets instead. */
            const double u2 = fabs(u1 / U_SCALE) < 0.15
                                  ? u1 + (rat[k] - 1.0) * 0.2 * U_SCALE
                                  : u1 * rat[k];
            c->have_cont = 0;
            shape_pack(c, u1, u2, c->qa_start, t);
            const double f = objective(t, c);
            if (f < best) {
                best = f;
                gsl_vector_memcpy(v, t);
            }
        }
    }
    gsl_vector_free(t);
}

/* The physical state at t = 0 of shape cycle sc under timing tm: the
 * cycle's state advanced by phase / F (Q = 1), scaled to amplitude s and
 * frequency factor Q. */
static gls_status physical_start(stat_ctx *c, const shape_cycle *sc, const timing *tm,
                                 double q, double y[GLS_STATE_DIM])
{
    gls_rk4_reset(c->rk4, 0.0, sc->y0);
    const unsigned long steps = (unsigned long)lround(tm->phase * sc->len);
    const gls_status st = gls_rk4_advance(c->rk4, steps);
    if (st != GLS_OK)
        return st;
    const double *ys = gls_rk4_state(c->rk4);
    for (int a = 0; a < 2; a++) {
        y[GLS_IDX(a, GLS_STATE_X1)] = tm->s * ys[GLS_IDX(a, GLS_STATE_X1)];
        y[GLS_IDX(a, GLS_STATE_X2)] = tm->s * ys[GLS_IDX(a, GLS_STATE_X2)];
        y[GLS_IDX(a, GLS_STATE_V1)] = tm->s * q * ys[GLS_IDX(a, GLS_STATE_V1)];
        y[GLS_IDX(a, GLS_STATE_V2)] = tm->s * q * ys[GLS_IDX(a, GLS_STATE_V2)];
    }
    return GLS_OK;
}

/* Whether the shape's oscillation persists PERSIST_PERIODS from its cycle
 * (a fit near the pressed limit can be a slowly decaying transient), and
 * pressed LIMIT_MARGIN further still oscillates (a margin from the limit).
 * Returns 1 if both hold; *why says which failed. */
static int limit_cycle_check(stat_ctx *c, double u1, double u2, double qa, const char **why)
{
    *why = "";
    c->have_cont = 0;
    shape_cycle *sc = &c->cyc;
    if (shape_cycle_run(c, u1, u2, qa, PERSIST_PERIODS, sc) != GLS_OK || !sc->ok) {
        *why = "the fitted state does not persist as a limit cycle (a decaying transient)";
        return 0;
    }
    if (!has_margin(c, u1, u2, qa)) {
        *why = "the fitted state is within 5 % of the pressed limit, where the "
               "oscillation dies";
        return 0;
    }
    return 1;
}

/* Pearson r of a against b (n); NaN if undefined. */
static double correlation(const double *a, const double *b, size_t n)
{
    double r;
    return gls_signal_correlation(a, b, n, &r) == GLS_OK ? r : NAN;
}

/* The covariance of the free parameters (shape, f, phase, s) by the
 * Jacobian at the optimum, the residual's variance inflated by its
 * correlation from sample to sample; the variances and covariances the
 * reported values need, into the delta-method gradients. */
typedef struct {
    double var_lnq, var_lnps, var_lnqa, var_a01, var_a02;
    double cov_a01_a02;
} stat_var;

/* Builds the Jacobian column of shape parameter i by a central
 * difference (two more shape simulations), into col (sides * n). */
static gls_status shape_column(stat_ctx *c, const gsl_vector *v, size_t i, double h,
                               const timing *tm, double *col, double *dlnf)
{
    double u1, u2, qa;
    gsl_vector *t = gsl_vector_alloc(v->size);
    if (!t)
        return GLS_ENOMEM;
    double per[2] = {NAN, NAN};
    for (int sgn = 0; sgn < 2; sgn++) {
        gsl_vector_memcpy(t, v);
        gsl_vector_set(t, i, gsl_vector_get(v, i) + (sgn ? h : -h));
        shape_unpack(c, t, &u1, &u2, &qa);
        if (shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) != GLS_OK || !c->cyc.ok) {
            gsl_vector_free(t);
            return GLS_ENOCONV;
        }
        per[sgn] = c->cyc.period_s;
        /* The model at the fitted frequency of the recording: the shape's
         * own frequency change is what Q absorbs, so the column is at the
         * same f (d/dshape with Q free is taken by the f column). */
        for (int a = 0; a < c->sides; a++)
            for (size_t j = 0; j < c->n; j++) {
                const double g = cycle_at(c->cyc.g[a], c->cyc.len,
                                          tm->f_hz * (double)j / c->fs_hz + tm->phase, NULL);
                col[(size_t)a * c->n + j] += (sgn ? 1.0 : -1.0) * tm->s * g / (2.0 * h);
            }
    }
    *dlnf = (log(1.0 / per[1]) - log(1.0 / per[0])) / (2.0 * h);
    gsl_vector_free(t);
    return GLS_OK;
}

/* The variances of the reported values. */
static gls_status stat_variance(stat_ctx *c, const gsl_vector *v, const timing *tm,
                                double resid_var, stat_var *out)
{
    const size_t ns = v->size, np = ns + 3, N = (size_t)c->sides * c->n;
    double *J = calloc(np * N, sizeof *J);
    double *dlnf = calloc(ns + 1, sizeof *dlnf);
    gsl_matrix *A = gsl_matrix_calloc(np, np);
    gsl_permutation *perm = gsl_permutation_alloc(np);
    gsl_matrix *Ai = gsl_matrix_alloc(np, np);
    gls_status st = J && dlnf && A && perm && Ai ? GLS_OK : GLS_ENOMEM;
    for (size_t i = 0; i < ns && st == GLS_OK; i++)
        st = shape_column(c, v, i, 0.02, tm, J + i * N, &dlnf[i]);
    /* Re-tabulate the optimum (the columns moved the scratch cycle). */
    double u1, u2, qa;
    shape_unpack(c, v, &u1, &u2, &qa);
    if (st == GLS_OK && (shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) != GLS_OK || !c->cyc.ok))
        st = GLS_ENOCONV;
    if (st == GLS_OK) {
        for (int a = 0; a < c->sides; a++)
            for (size_t j = 0; j < c->n; j++) {
                const double tj = (double)j / c->fs_hz;
                double dg;
                const double g = cycle_at(c->cyc.g[a], c->cyc.len, tm->f_hz * tj + tm->phase, &dg);
                const size_t r = (size_t)a * c->n + j;
                J[ns * N + r] = tm->s * dg * tj * tm->f_hz; /* d / d ln f */
                J[(ns + 1) * N + r] = tm->s * dg;           /* d / d phase */
                J[(ns + 2) * N + r] = tm->s * g;            /* d / d ln s */
            }
        for (size_t p = 0; p < np; p++)
            for (size_t q = 0; q <= p; q++) {
                double s = 0.0;
                for (size_t r = 0; r < N; r++)
                    s += J[p * N + r] * J[q * N + r];
                gsl_matrix_set(A, p, q, s);
                gsl_matrix_set(A, q, p, s);
            }
        /* A little ridge against an unidentified direction. */
        for (size_t p = 0; p < np; p++)
            *gsl_matrix_ptr(A, p, p) *= 1.0 + 1e-9;
        int sgn;
        if (gsl_linalg_LU_decomp(A, perm, &sgn) != 0 || gsl_linalg_LU_invert(A, perm, Ai) != 0)
            st = GLS_ENOCONV;
    }
    if (st == GLS_OK) {
        /* Gradients of ln Q = ln f - ln F(shape), ln Ps = ln Q + ln s,
         * a0i = u_i p_ref s, ln qa, over (shape..., ln f, phase, ln s). */
        double gq[16] = {0}, gps[16] = {0}, gqa[16] = {0}, g1[16] = {0}, g2[16] = {0};
        for (size_t i = 0; i < ns; i++) {
            gq[i] = -dlnf[i];
            gps[i] = -dlnf[i];
        }
        gq[ns] = gps[ns] = 1.0;
        gps[ns + 2] = 1.0;
        size_t i = 0;
        const double p = tm->s * P_REF_PA;
        if (!isfinite(c->u1_fixed)) {
            g1[i] = U_SCALE * p;
            if (!c->fit_u2 && !isfinite(c->u2_fixed))
                g2[i] = U_SCALE * p * c->u2_over_u1;
            i++;
        }
        if (c->fit_u2)
            g2[i++] = U_SCALE * p;
        if (c->fit_qa)
            gqa[i] = 1.0;
        g1[ns + 2] = u1 * p;
        g2[ns + 2] = u2 * p;
        double vq = 0, vps = 0, vqa = 0, v1 = 0, v2 = 0, c12 = 0;
        for (size_t a = 0; a < np; a++)
            for (size_t b = 0; b < np; b++) {
                const double m = gsl_matrix_get(Ai, a, b) * resid_var;
                vq += gq[a] * m * gq[b];
                vps += gps[a] * m * gps[b];
                vqa += gqa[a] * m * gqa[b];
                v1 += g1[a] * m * g1[b];
                v2 += g2[a] * m * g2[b];
                c12 += g1[a] * m * g2[b];
            }
        *out = (stat_var){vq, vps, vqa, v1, v2, c12};
    }
    free(J);
    free(dlnf);
    gsl_matrix_free(A);
    gsl_matrix_free(Ai);
    gsl_permutation_free(perm);
    return st;
}

/* The residual's variance per sample, inflated by (1 + rho) / (1 - rho)
 * for its lag-one correlation rho (the effective number of independent
 * samples), from the model mod against the recording. */
static double residual_variance(const stat_ctx *c, double *const mod[2], size_t npar)
{
    double ss = 0.0, s01 = 0.0;
    size_t N = 0;
    for (int a = 0; a < c->sides; a++) {
        for (size_t j = 0; j < c->n; j++) {
            const double r = c->x[a][j] - mod[a][j];
            ss += r * r;
            if (j > 0)
                s01 += r * (c->x[a][j - 1] - mod[a][j - 1]);
            N++;
        }
    }
    const double rho = ss > 0.0 ? fmin(fmax(s01 / ss, 0.0), 0.95) : 0.0;
    const double dof = (double)N > (double)npar + 1.0 ? (double)N - (double)npar : 1.0;
    return ss / dof * (1.0 + rho) / (1.0 - rho);
}

static void log_iv(double x, double var, double *lo, double *hi)
{
    *lo = *hi = NAN;
    if (isfinite(var) && var >= 0.0 && x > 0.0) {
        *lo = x * exp(-Z95 * sqrt(var));
        *hi = x * exp(Z95 * sqrt(var));
    }
}

static void lin_iv(double x, double var, double *lo, double *hi)
{
    *lo = *hi = NAN;
    if (isfinite(var) && var >= 0.0) {
        *lo = x - Z95 * sqrt(var);
        *hi = x + Z95 * sqrt(var);
    }
}

/* The fit by the waveform alone (no open-quotient term): what the closed
 * phase's weight moves the estimates by is part of what the data do not
 * fix, and enters the intervals. */
typedef struct {
    double q, ps_pa, a01_m2, a02_m2;
} alt_fit;

static gls_status waveform_alone(stat_ctx *c, const gsl_vector *v, const gsl_vector *ss,
                                 alt_fit *alt)
{
    const double w[2] = {c->oq_weight[0], c->oq_weight[1]};
    gsl_vector *t = gsl_vector_alloc(v->size);
    if (!t)
        return GLS_ENOMEM;
    gsl_vector_memcpy(t, v);
    c->oq_weight[0] = c->oq_weight[1] = 0.0;
    double f;
    gls_status st = shape_minimise(c, t, ss, &f);
    c->oq_weight[0] = w[0];
    c->oq_weight[1] = w[1];
    double u1, u2, qa;
    shape_unpack(c, t, &u1, &u2, &qa);
    gsl_vector_free(t);
    if (st == GLS_OK && shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) == GLS_OK && c->cyc.ok) {
        const timing tm = timing_fit(c, &c->cyc);
        const double p = tm.s * P_REF_PA, q = tm.f_hz * c->cyc.period_s;
        *alt = (alt_fit){q, q * p, u1 * p, u2 * p};
    }
    return st;
}

/* Widens the 95 % interval [*lo, *hi] about x by the shift d of another
 * fit (half-widths added in quadrature); log: in the logarithm. */
static void widen(double x, double other, int log_scale, double *lo, double *hi)
{
    if (!isfinite(*lo) || !isfinite(*hi) || !isfinite(other))
        return;
    if (log_scale) {
        const double h = 0.5 * (log(*hi) - log(*lo)), d = fabs(log(other / x));
        const double hw = sqrt(h * h + d * d);
        *lo = x * exp(-hw);
        *hi = x * exp(hw);
    } else {
        const double h = 0.5 * (*hi - *lo), d = fabs(other - x);
        const double hw = sqrt(h * h + d * d);
        *lo = x - hw;
        *hi = x + hw;
    }
}

/* The identification floors of the 95 % intervals (relative half-widths;
 * docs/inversion.md, "The stationary fit"). */
#define IDENT_Q 0.005
#define IDENT_PS 0.04
#define IDENT_A01 0.10
#define IDENT_A02 0.30

/* Makes [*lo, *hi] about x at least rel |x| + abs_m2 wide on either side
 * (in the logarithm if log_scale: rel only); NaN bounds stay NaN. */
static void floor_interval(double x, double rel, double abs_m2, int log_scale, double *lo,
                           double *hi)
{
    if (!isfinite(*lo) || !isfinite(*hi))
        return;
    if (log_scale) {
        const double h = fmax(0.5 * (log(*hi) - log(*lo)), log1p(rel));
        *lo = x * exp(-h);
        *hi = x * exp(h);
    } else {
        const double h = fmax(0.5 * (*hi - *lo), rel * fabs(x) + abs_m2);
        *lo = x - h;
        *hi = x + h;
    }
}

gls_status gls__stationary_fit(const gls__stationary_input *in, gls__stationary *out,
                               gls_diag *diag)
{
    memset(out, 0, sizeof *out);
    stat_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return GLS_ENOMEM;
    c->x[0] = in->x[0];
    c->x[1] = in->x[1];
    c->sides = in->x[1] ? 2 : 1;
    c->n = in->n;
    c->fs_hz = in->fs_hz;
    c->observable = in->observable;
    c->mp = gls_model_params_standard();
    c->u1_fixed = c->u2_fixed = NAN;
    c->u2_over_u1 = NAN;
    double tc[4096];
    size_t nc = recording_openings(in->x[0], in->n, in->fs_hz, tc, 4096, &c->amp);
    if (in->x[1]) {
        /* The side with more openings sets the start's frequency. */
        double tr[4096], amp_r;
        const size_t nr = recording_openings(in->x[1], in->n, in->fs_hz, tr, 4096, &amp_r);
        if (nr > nc) {
            memcpy(tc, tr, nr * sizeof *tc);
            nc = nr;
        }
    }
    c->f_start = openings_frequency(tc, nc);
    c->buf = malloc(3 * in->n * sizeof *c->buf);
    if (!c->buf) {
        free(c);
        return GLS_ENOMEM;
    }
    c->cam_quant = gls__camera_pixel(in->x[0], in->n, c->buf);
    for (int a = 0; a < c->sides; a++)
        c->cam_noise = fmax(c->cam_noise, gls__camera_noise(in->x[a], in->n, c->buf));
    for (int a = 0; a < c->sides; a++) {
        double tca[4096], amp_a, scratch[4096];
        const size_t na = recording_openings(in->x[a], in->n, in->fs_hz, tca, 4096, &amp_a);
        c->oq_exp[a] = open_quotient(in->x[a], in->n, in->fs_hz, tca, na, scratch, &c->oq_se[a]);
        c->oq_se[a] = isfinite(c->oq_se[a]) ? fmax(c->oq_se[a], OQ_SE_MIN) : OQ_SE_MIN;
    }
    gls_status st = GLS_OK;
    if (!isfinite(c->f_start)) {
        gls_diag_set(diag, "no whole opening-to-opening cycle in the recording");
        free(c->buf);
        free(c);
        return GLS_ENODATA;
    }
    /* Which shape parameters are free: given rest openings fix u only
     * once the amplitude is known, so they are fitted in u and pulled to
     * the given values below (a fixed a0 at the fitted p). */
    c->fit_qa = c->sides == 2;
    c->fit_u2 = in->observable == GLS_OBSERVABLE_GAP && !isfinite(in->a01_m2);
    if (!c->fit_u2)
        c->u2_over_u1 = 1.0;
    const double qa_seed = 1.0;
    const double ts[2] = {0.0, 1.0};
    const double q1 = 1.0, p1 = P_REF_PA;
    st = gls_schedule_alloc_knots(&c->sched, 1, ts, &q1, &p1, &qa_seed, diag);
    if (st == GLS_OK)
        st = gls_rk4_alloc(&c->rk4, &c->mp, c->sched, GLS_THETA_HARD, 1, H_REF_S, diag);
    const size_t dim = (isfinite(in->a01_m2) ? 0u : 1u) + (size_t)c->fit_u2 + (size_t)c->fit_qa;
    gsl_vector *v = NULL, *ss = NULL;
    double fbest = INFINITY;
    timing tm = {0};
    double u1 = NAN, u2 = NAN, qa = 1.0;
    alt_fit alt = {NAN, NAN, NAN, NAN};
    if (st == GLS_OK && isfinite(in->a01_m2)) {
        /* Given rest openings: u follows the amplitude (p), which follows
         * u; a fixed point from the standard shape, a few rounds. */
        const double a02 = isfinite(in->a02_m2) ? in->a02_m2 : in->a01_m2;
        double p = P_REF_PA;
        for (int it = 0; it < 6 && st == GLS_OK; it++) {
            c->u1_fixed = in->a01_m2 / p;
            c->u2_fixed = a02 / p;
            c->have_cont = 0;
            if (dim == 0) {
                if (shape_cycle_run(c, c->u1_fixed, c->u2_fixed, 1.0, 0, &c->cyc) != GLS_OK ||
                    !c->cyc.ok)
                    break;
                tm = timing_fit(c, &c->cyc);
                fbest = 0.0;
            } else {
                v = v ? v : gsl_vector_alloc(dim);
                ss = ss ? ss : gsl_vector_alloc(dim);
                if (!v || !ss) {
                    st = GLS_ENOMEM;
                    break;
                }
                gsl_vector_set_all(v, 0.0);
                gsl_vector_set_all(ss, 0.05);
                st = shape_minimise(c, v, ss, &fbest);
                shape_unpack(c, v, &u1, &u2, &qa);
                if (shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) != GLS_OK || !c->cyc.ok)
                    break;
                tm = timing_fit(c, &c->cyc);
            }
            const double p_new = tm.s * P_REF_PA;
            if (!(p_new > 0.0))
                break;
            const int done = fabs(p_new / p - 1.0) < 1e-4;
            p = p_new;
            if (done)
                break;
        }
        u1 = c->u1_fixed;
        u2 = c->u2_fixed;
        if (dim == 0)
            qa = 1.0;
        else
            shape_unpack(c, v, &u1, &u2, &qa);
    } else if (st == GLS_OK) {
        v = gsl_vector_alloc(dim);
        ss = gsl_vector_alloc(dim);
        if (!v || !ss)
            st = GLS_ENOMEM;
        if (st == GLS_OK) {
            gsl_vector_set_all(v, 0.0);
            c->oq_weight[0] = c->oq_weight[1] = 0.0;
            /* q_asym from the sides' phase (0.85 cycles per unit of ln
             * q_asym for the gap, 0.66 for the lower edge: fast.c). */
            c->qa_start = 1.0;
            if (c->fit_qa) {
                const double sens = c->observable == GLS_OBSERVABLE_GAP ? 0.85 : 0.66;
                c->qa_start = exp(fmax(-0.3, fmin(0.3, sides_phase(c, c->f_start) / sens)));
            }
            shape_grid(c, v);
            c->have_cont = 0;
            const double f_grid = objective(v, c);
            for (int a = 0; a < c->sides; a++)
                c->oq_weight[a] = fmin(OQ_WEIGHT_MAX,
                                       f_grid / ((double)c->sides * (double)c->n) /
                                           (c->oq_se[a] * c->oq_se[a]));
            for (size_t i = 0; i < dim; i++)
                gsl_vector_set(ss, i, c->fit_qa && i == dim - 1 ? 0.05 : 0.12);
            c->have_cont = 0;
            st = shape_minimise(c, v, ss, &fbest);
        }
        if (st == GLS_OK)
            st = waveform_alone(c, v, ss, &alt);
        if (st == GLS_OK) {
            shape_unpack(c, v, &u1, &u2, &qa);
            if (shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) != GLS_OK || !c->cyc.ok) {
                c->have_cont = 0;
                if (shape_cycle_run(c, u1, u2, qa, 0, &c->cyc) != GLS_OK || !c->cyc.ok)
                    st = GLS_ENOCONV;
            }
            if (st == GLS_OK)
                tm = timing_fit(c, &c->cyc);
        }
    }
    /* The fit explains some of the recording (the objective's other
     * terms aside: a shape without margin, the open quotients). */
    double sxx = 0.0;
    for (int a = 0; a < c->sides; a++)
        for (size_t j = 0; j < c->n; j++)
            sxx += c->x[a][j] * c->x[a][j];
    if (st == GLS_OK && !(isfinite(fbest) && tm.sse < sxx && tm.s > 0.0)) {
        gls_diag_set(diag, "no steady oscillation of the model matches the recording");
        st = GLS_ENOCONV;
    }
    shape_cycle *best = NULL;
    if (st == GLS_OK) {
        best = malloc(sizeof *best);
        if (!best)
            st = GLS_ENOMEM;
        else
            *best = c->cyc;
    }
    if (st == GLS_OK) {
        const double F = 1.0 / best->period_s;
        const double q = tm.f_hz / F, p = tm.s * P_REF_PA;
        out->q = q;
        out->ps_pa = q * p;
        out->q_asym = qa;
        /* Given rest openings are the model's exactly (the fixed point
         * of u = a0 / p above stops within 1e-4). */
        out->a01_m2 = isfinite(in->a01_m2) ? in->a01_m2 : u1 * p;
        out->a02_m2 = isfinite(in->a01_m2)
                          ? (isfinite(in->a02_m2) ? in->a02_m2 : in->a01_m2)
                          : u2 * p;
        out->f0_hz = tm.f_hz;
        out->relative_sse = tm.sse / sxx;
        out->whole_cycles = nc >= 2 ? nc - 1 : 0;
        out->f0_exp_hz = c->f_start;
        out->amp_exp_m = c->amp;
        st = physical_start(c, best, &tm, q, out->y0);
    }
    /* The model's trajectory at the recording's samples, by the physical
     * simulation of the fitted constants (not the tabulated cycle). */
    if (st == GLS_OK) {
        gls_model_params mp = gls_model_params_standard();
        mp.a01_m2 = out->a01_m2;
        mp.a02_m2 = out->a02_m2;
        out->mp = mp;
        unsigned sps = in->steps_per_sample;
        if (sps == 0)
            sps = (unsigned)ceil(1.0 / (in->fs_hz * 10e-6) - 1e-9);
        out->steps_per_sample = sps;
        gls_schedule *s = NULL;
        gls_rk4 *r = NULL;
        const double tq = out->q, tp = out->ps_pa, tqa = out->q_asym;
        st = gls_schedule_alloc_knots(&s, 1, ts, &tq, &tp, &tqa, diag);
        if (st == GLS_OK)
            st = gls_rk4_alloc(&r, &mp, s, GLS_THETA_HARD, 1, 1.0 / (in->fs_hz * sps), diag);
        if (st == GLS_OK) {
            gls_rk4_reset(r, 0.0, out->y0);
            for (size_t j = 0; j < in->n && st == GLS_OK; j++) {
                if (j > 0)
                    st = gls_rk4_advance(r, sps);
                const double *y = gls_rk4_state(r);
                for (int a = 0; a < c->sides; a++)
                    in->model[a][j] = gls_model_observe_m(&mp, in->observable,
                                                          y[GLS_IDX(a, GLS_STATE_X1)],
                                                          y[GLS_IDX(a, GLS_STATE_X2)]);
            }
            out->rk4_steps = gls_rk4_get_stats(r).steps;
        }
        gls_rk4_free(r);
        gls_schedule_free(s);
        if (st != GLS_OK)
            gls_diag_set(diag, "the fitted stationary model blew up");
    }
    if (st == GLS_OK) {
        for (int a = 0; a < c->sides; a++) {
            out->correlation[a] = correlation(in->x[a], in->model[a], in->n);
            double tca[4096], amp_a, tcm[4096], amp_m;
            const size_t na = recording_openings(in->x[a], in->n, in->fs_hz, tca, 4096, &amp_a);
            const size_t nm =
                recording_openings(in->model[a], in->n, in->fs_hz, tcm, 4096, &amp_m);
            double scratch[4096];
            out->oq_exp[a] = open_quotient(in->x[a], in->n, in->fs_hz, tca, na, scratch, NULL);
            out->oq_model[a] = open_quotient(in->model[a], in->n, in->fs_hz, tcm, nm, scratch, NULL);
            if (a == 0) {
                out->amp_exp_m = cycle_peak(in->x[a], in->n, in->fs_hz, tca, na);
                out->amp_model_m = cycle_peak(in->model[a], in->n, in->fs_hz, tcm, nm);
                out->f0_model_hz = openings_frequency(tcm, nm);
            }
        }
        /* The intervals. */
        double *mod[2] = {in->model[0], in->model[1]};
        const double rv = residual_variance(c, mod, dim + 3);
        stat_var sv;
        if (dim > 0 && stat_variance(c, v, &tm, rv, &sv) == GLS_OK) {
            log_iv(out->q, sv.var_lnq, &out->q_lo, &out->q_hi);
            log_iv(out->ps_pa, sv.var_lnps, &out->ps_lo_pa, &out->ps_hi_pa);
            log_iv(out->q_asym, c->fit_qa ? sv.var_lnqa : NAN, &out->q_asym_lo, &out->q_asym_hi);
            lin_iv(out->a01_m2, isfinite(in->a01_m2) ? NAN : sv.var_a01, &out->a01_lo_m2,
                   &out->a01_hi_m2);
            lin_iv(out->a02_m2, isfinite(in->a01_m2) ? NAN : sv.var_a02, &out->a02_lo_m2,
                   &out->a02_hi_m2);
            out->a01_a02_corr = sv.cov_a01_a02 / sqrt(sv.var_a01 * sv.var_a02);
        } else {
            out->q_lo = out->q_hi = out->ps_lo_pa = out->ps_hi_pa = NAN;
            out->q_asym_lo = out->q_asym_hi = NAN;
            out->a01_lo_m2 = out->a01_hi_m2 = out->a02_lo_m2 = out->a02_hi_m2 = NAN;
            out->a01_a02_corr = NAN;
        }
        if (!c->fit_qa)
            out->q_asym_lo = out->q_asym_hi = NAN;
        /* What the waveform does not fix, measured on synthetic clips
         * (docs/inversion.md, "The stationary fit"): the rest openings
         * within IDENT_A01, IDENT_A02 of their magnitude (plus 0.1 mm^2),
         * Ps within IDENT_PS, Q within IDENT_Q; the intervals are at
         * least that wide. */
        floor_interval(out->q, IDENT_Q, 0.0, 1, &out->q_lo, &out->q_hi);
        floor_interval(out->ps_pa, IDENT_PS, 0.0, 1, &out->ps_lo_pa, &out->ps_hi_pa);
        floor_interval(out->a01_m2, IDENT_A01, 0.1e-6, 0, &out->a01_lo_m2, &out->a01_hi_m2);
        floor_interval(out->a02_m2, IDENT_A02, 0.1e-6, 0, &out->a02_lo_m2, &out->a02_hi_m2);
        widen(out->q, alt.q, 1, &out->q_lo, &out->q_hi);
        widen(out->ps_pa, alt.ps_pa, 1, &out->ps_lo_pa, &out->ps_hi_pa);
        widen(out->a01_m2, alt.a01_m2, 0, &out->a01_lo_m2, &out->a01_hi_m2);
        widen(out->a02_m2, alt.a02_m2, 0, &out->a02_lo_m2, &out->a02_hi_m2);
        /* The model's open quotient as the recording's camera shows it
         * (the recording's is measured through it): what the fit
         * matched, and what the summary reports, as the time-dependent
         * fit does. */
        for (int a = 0; a < c->sides; a++) {
            const double oq = camera_open_quotient(c, best, &tm, a);
            if (isfinite(oq))
                out->oq_model[a] = oq;
        }
        const char *why = "";
        out->limit_cycle = limit_cycle_check(c, u1, u2, qa, &why);
        snprintf(out->limit_text, sizeof out->limit_text, "%s", why);
    }
    out->simulations = c->simulations;
    free(best);
    gsl_vector_free(v);
    gsl_vector_free(ss);
    gls_rk4_free(c->rk4);
    gls_schedule_free(c->sched);
    free(c->buf);
    free(c);
    return st;
}

/* The text of a stationary result's verdict, and converged. */
static void stationary_verdict(const gls__stationary *st, const gls_invert_options *o,
                               gls_invert_result *res)
{
    const double df = st->f0_model_hz / st->f0_exp_hz - 1.0;
    const double de = st->amp_model_m / st->amp_exp_m - 1.0;
    res->flags[0] = 0;
    if (isfinite(df) && fabs(df) > o->f0_bar)
        res->flags[0] |= GLS_FRAME_F0_MISFIT;
    if (isfinite(de) && fabs(de) > o->env_bar)
        res->flags[0] |= GLS_FRAME_ENV_MISFIT;
    if (st->q < o->q_min || st->q > o->q_max)
        res->flags[0] |= GLS_FRAME_Q_RANGE;
    /* The pressure table's reach, p = Ps / Q (the amplitude a pressure
     * within it makes). */
    const gls_similarity_table *t = gls_similarity_builtin();
    if (st->ps_pa / st->q > t->p_pa[t->n - 1])
        res->flags[0] |= GLS_FRAME_AMP_HIGH;
    res->converged = res->flags[0] == 0 && st->limit_cycle;
    res->status[0] = '\0';
    /* Each a case of the model not reaching the recording (the fit has no
     * passes that could settle further: gls_invert_result_verdict). */
    const int f0_miss = (res->flags[0] & GLS_FRAME_F0_MISFIT) != 0;
    if (res->flags[0] & (GLS_FRAME_Q_RANGE | GLS_FRAME_AMP_HIGH))
        snprintf(res->status, sizeof res->status, "%s", res->flags[0] & GLS_FRAME_Q_RANGE
                 ? "f0 needs Q outside its range (Q clipped)"
                 : "its amplitude needs a pressure beyond the tables'");
    else if (!st->limit_cycle)
        snprintf(res->status, sizeof res->status, "%s", st->limit_text);
    else if (res->flags[0])
        snprintf(res->status, sizeof res->status,
                 "the model's steady cycle misses the recording's %s by %.1f %% (bar %.3g %%)",
                 f0_miss ? "f0" : "amplitude", 100.0 * fabs(f0_miss ? df : de),
                 100.0 * (f0_miss ? o->f0_bar : o->env_bar));
}

/* The reach of a stationary fit (as the time-dependent fit's,
 * docs/inversion.md, "The model's reach"): a recorded open quotient below
 * the model's floor, the rest openings at the pressed limit, and Ps beyond
 * physiology with either. After the open quotients are in res. */
static void stationary_reach(const gls__stationary *st, int observable, gls_invert_result *res)
{
    res->reach = 0;
    res->reach_text[0] = '\0';
    res->open_quotient_floor = gls__open_quotient_floor(observable);
    res->rest_pressed_limit_m2 = NAN;
    res->ps_median_pa = st->ps_pa;
    const int sides = res->two_sided ? 2 : 1;
    for (int a = 0; a < sides; a++)
        if (res->open_quotient_exp[a] < res->open_quotient_floor - GLS_REACH_OQ_TOL)
            res->reach |= GLS_REACH_OQ_BELOW;
    if (!st->limit_cycle && fmin(st->a01_m2, st->a02_m2) < 0.0)
        res->reach |= GLS_REACH_REST_PRESSED;
    if (res->reach && st->ps_pa > GLS_REACH_PS_MAX_PA)
        res->reach |= GLS_REACH_PS_HIGH;
    if (!res->reach)
        return;
    char *b = res->reach_text;
    const size_t cap = sizeof res->reach_text;
    size_t len = (size_t)snprintf(b, cap, "beyond the model's reach:");
    const char *sep = " ";
    if (res->reach & GLS_REACH_OQ_BELOW) {
        len += (size_t)snprintf(b + len, cap - len, " open quotient of the recording %.2f",
                                res->open_quotient_exp[0]);
        if (sides == 2 && len < cap)
            len += (size_t)snprintf(b + len, cap - len, " left, %.2f right",
                                    res->open_quotient_exp[1]);
        if (len < cap)
            len += (size_t)snprintf(b + len, cap - len,
                                    ", the model's floor %.2f at any rest opening",
                                    res->open_quotient_floor);
        sep = "; ";
    }
    if ((res->reach & GLS_REACH_REST_PRESSED) && len < cap) {
        len += (size_t)snprintf(b + len, cap - len, "%srest openings %.3g and %.3g mm^2 "
                                "pressed to the limit of the oscillation", sep,
                                st->a01_m2 * 1e6, st->a02_m2 * 1e6);
        sep = "; ";
    }
    if ((res->reach & GLS_REACH_PS_HIGH) && len < cap)
        len += (size_t)snprintf(b + len, cap - len, "%sPs %.0f cm H2O, above %.0f, makes up "
                                "the pressed folds' amplitude", sep,
                                st->ps_pa / GLS_PA_PER_CMH2O,
                                GLS_REACH_PS_MAX_PA / GLS_PA_PER_CMH2O);
    if (len < cap)
        snprintf(b + len, cap - len, "; the closed phase is not matched");
}

/* Fills res (one frame) from the stationary fit st of in. */
static void stationary_result(const gls_invert_input *in, const gls_invert_options *o,
                              const gls__stationary *st, gls_invert_result *res)
{
    res->t_s[0] = 0.5 * (double)(in->n - 1) / in->fs_hz;
    res->f0_exp_hz[0] = st->f0_exp_hz;
    res->f0_model_hz[0] = st->f0_model_hz;
    res->env_exp_m[0] = st->amp_exp_m;
    res->env_model_m[0] = st->amp_model_m;
    res->q[0] = fmin(fmax(st->q, o->q_min), o->q_max);
    res->ps_pa[0] = res->ps_mean_pa[0] = st->ps_pa;
    res->q_asym[0] = st->q_asym;
    res->q_lo[0] = st->q_lo;
    res->q_hi[0] = st->q_hi;
    res->ps_lo_pa[0] = st->ps_lo_pa;
    res->ps_hi_pa[0] = st->ps_hi_pa;
    res->phase_err_cycles[0] = NAN;
    res->phase_rms_cycles = NAN;
    res->fs_hz = in->fs_hz;
    res->steps_per_sample = st->steps_per_sample;
    memcpy(res->exp_m, in->x_m, in->n * sizeof(double));
    res->correlation = st->correlation[0];
    res->correlation_left = res->correlation_right = NAN;
    res->phase_lr_exp_deg = res->phase_lr_model_deg = NAN;
    res->open_quotient_exp[0] = st->oq_exp[0];
    res->open_quotient_model[0] = st->oq_model[0];
    res->open_quotient_exp[1] = res->open_quotient_model[1] = NAN;
    if (res->two_sided) {
        memcpy(res->exp_right_m, in->x_right_m, in->n * sizeof(double));
        res->correlation_left = st->correlation[0];
        res->correlation_right = st->correlation[1];
        res->correlation = 0.5 * (st->correlation[0] + st->correlation[1]);
        res->open_quotient_exp[1] = st->oq_exp[1];
        res->open_quotient_model[1] = st->oq_model[1];
        res->q_asym_lo[0] = st->q_asym_lo;
        res->q_asym_hi[0] = st->q_asym_hi;
        res->q_right_lo[0] = st->q_lo * st->q_asym;
        res->q_right_hi[0] = st->q_hi * st->q_asym;
        res->phase_lr_exp_deg = gls_invert_lr_phase_deg(res, in->x_m, in->x_right_m);
        res->phase_lr_model_deg = gls_invert_lr_phase_deg(res, res->fit_m, res->fit_right_m);
    }
    res->f0_rel_rms = fabs(st->f0_model_hz / st->f0_exp_hz - 1.0);
    res->env_rel_rms = fabs(st->amp_model_m / st->amp_exp_m - 1.0);
    res->iterations = 1;
    res->simulations = st->simulations;
    res->rk4_steps = st->rk4_steps;
    res->rest_opening_m2 = st->a01_m2;
    res->rest_opening_a02_m2 = st->a02_m2;
    res->rest_fitted = !isfinite(o->rest_opening_m2);
    res->rest_source = res->rest_fitted ? GLS_REST_SOURCE_FITTED : GLS_REST_SOURCE_GIVEN;
    res->rest_a01_lo_m2 = st->a01_lo_m2;
    res->rest_a01_hi_m2 = st->a01_hi_m2;
    res->rest_a02_lo_m2 = st->a02_lo_m2;
    res->rest_a02_hi_m2 = st->a02_hi_m2;
    res->rest_a01_a02_corr = st->a01_a02_corr;
    /* Homogeneity: distances, rest openings and Ps scale together, so a
     * calibration error moves Ps by as much. */
    res->d_ln_ps_d_ln_mm_per_px = 1.0;
    res->observable = o->observable;
    res->ps_resolution = 0;
    res->fit_kind = GLS_FIT_KIND_STATIONARY;
    res->whole_cycles = st->whole_cycles;
    res->cycles_per_frame = NAN;
    res->limit_cycle = st->limit_cycle;
    snprintf(res->limit_text, sizeof res->limit_text, "%s", st->limit_text);
    stationary_verdict(st, o, res);
    stationary_reach(st, o->observable, res);
    snprintf(res->note, sizeof res->note,
             "stationary fit: constant parameters over the %zu whole cycles%s", st->whole_cycles,
             res->flags[0] & GLS_FRAME_Q_RANGE    ? "; f0 beyond the model's reach (Q clipped)"
             : res->flags[0] & GLS_FRAME_AMP_HIGH ? "; amplitude above the model's reach"
                                                  : "");
}

gls_status gls_invert_stationary(const gls_invert_input *in, const gls_invert_options *o,
                                 gls_invert_result **out, gls_diag *diag)
{
    *out = NULL;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (gls__invert_options_own(o, diag) != GLS_OK)
        return GLS_EINVAL;
    if (!in || !o || !in->x_m || in->n < 8 || !(in->fs_hz > 0.0) || !isfinite(in->fs_hz)) {
        gls_diag_set(diag, "inversion input is incomplete (need samples and a rate)");
        return GLS_EINVAL;
    }
    gls_invert_result *res = gls__invert_result_alloc(1, in->n, in->x_right_m != NULL);
    if (!res)
        return GLS_ENOMEM;
    gls__stationary_input si = {in->n, in->fs_hz, {in->x_m, in->x_right_m},
                                {res->fit_m, res->fit_right_m}, o->observable,
                                o->rest_opening_m2, o->rest_opening_a02_m2,
                                o->steps_per_sample};
    gls__stationary *st = malloc(sizeof *st);
    gls_status rc = st ? gls__stationary_fit(&si, st, diag) : GLS_ENOMEM;
    if (rc == GLS_OK) {
        stationary_result(in, o, st, res);
        /* One frame, and it beyond the reach: nothing was fitted. */
        if (res->flags[0] & (GLS_FRAME_Q_RANGE | GLS_FRAME_AMP_HIGH)) {
            gls_diag_set(diag, "no frame can be fitted: %s (f0 %.4g Hz needs Q %.3g, "
                         "the reach is %g to %g)",
                         res->flags[0] & GLS_FRAME_Q_RANGE
                             ? "f0 is beyond the model's reach"
                             : "the amplitude is outside the model's reach",
                         st->f0_exp_hz, st->q, o->q_min, o->q_max);
            rc = GLS_ENODATA;
        }
    }
    free(st);
    if (rc != GLS_OK) {
        gls_invert_result_free(res);
        return rc;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    res->elapsed_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    *out = res;
    return GLS_OK;
}
