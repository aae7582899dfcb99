/* Synthetic recordings with known Q(t), Ps(t) for the inversion's tests
 * (issue 12): the truth as a function, sampled into a fine knot schedule,
 * simulated by the library's forward model, made camera-like, inverted,
 * and scored against the truth. Shared by tests/test_invert_status.c and
 * the uncertainty test. */
#ifndef GLISSANDO_INVERT_CASES_H
#define GLISSANDO_INVERT_CASES_H

#include <math.h>
#include <stdlib.h>

#include "glissando/invert_traj.h"
#include "glissando/schedule.h"
#include "testutil.h"

/* A truth: Q and Ps (cm H2O) at time t (s), with parameters par. */
typedef void (*ic_truth_fn)(const double *par, double t, double *q,
                            double *ps_cmh2o);

typedef struct {
    const char *name;
    ic_truth_fn truth;
    double par[6];
    double duration_s, fs_hz, noise_mm, quant_mm;
} ic_case;

/* The truth as a schedule: knots every 0.5 ms (a Steffen spline through
 * them follows steps of 18 ms and tremor of 10 Hz closely). */
static inline gls_schedule *ic_schedule(const ic_case *c)
{
    const double dt = 5e-4;
    const size_t nk = (size_t)(c->duration_s / dt) + 2;
    double *t = malloc(3 * nk * sizeof *t), *q = t + nk, *ps = t + 2 * nk;
    for (size_t k = 0; k < nk; k++) {
        double qq, pp;
        t[k] = dt * (double)k;
        c->truth(c->par, t[k], &qq, &pp);
        q[k] = qq;
        ps[k] = pp * GLS_PA_PER_CMH2O;
    }
    gls_schedule *s = NULL;
    gls_diag d;
    if (gls_schedule_alloc_knots(&s, nk, t, q, ps, NULL, &d) != GLS_OK)
        s = NULL;
    free(t);
    return s;
}

/* The camera's recording of case c with noise seed (caller frees). */
static inline double *ic_record(const ic_case *c, unsigned long seed, size_t *n)
{
    gls_schedule *s = ic_schedule(c);
    double *x = s ? tu_record(s, c->fs_hz, c->duration_s, c->noise_mm, c->quant_mm,
                              seed, n)
                  : NULL;
    gls_schedule_free(s);
    return x;
}

/* Inverts x (left side) with options o (NULL: defaults). */
static inline gls_status ic_invert(const double *x, size_t n, double fs,
                                   const gls_invert_options *o,
                                   gls_invert_result **res, gls_diag *d)
{
    gls_signal_options sp = gls_signal_default_options();
    sp.hop_s = 0.0; /* the method's frames */
    return gls_invert_signal(fs, n, x, NULL, o, &sp, res, NULL, d);
}

/* Records case c with noise seed and inverts it with the defaults into
 * *res (NULL on failure, diag says why). */
static inline gls_status ic_run(const ic_case *c, unsigned long seed,
                                gls_invert_result **res, gls_diag *d)
{
    size_t n = 0;
    double *x = ic_record(c, seed, &n);
    gls_diag_clear(d);
    *res = NULL;
    const gls_status st = x ? ic_invert(x, n, c->fs_hz, NULL, res, d) : GLS_ENOMEM;
    free(x);
    return st;
}

static inline int ic_cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Scores of a result against its truth over the frames in [t0, t1] and
 * outside (skip0, skip1): medians and 95th percentiles of |est / truth -
 * 1| (an unfitted frame is a full miss), and the swing of ln Ps kept: the
 * regression slope of the estimate's ln Ps on the truth's, both less
 * their means. */
typedef struct {
    double med_q, p95_q, med_ps, p95_ps, swing_ps;
    size_t frames;
} ic_scores;

static inline ic_scores ic_score(const ic_case *c, const gls_invert_result *r,
                                 double t0, double t1, double skip0, double skip1)
{
    ic_scores sc = {INFINITY, INFINITY, INFINITY, INFINITY, NAN, 0};
    double *eq = malloc(4 * r->nframes * sizeof *eq), *ep = eq + r->nframes;
    double *lt = eq + 2 * r->nframes, *le = eq + 3 * r->nframes;
    size_t m = 0, ms = 0;
    for (size_t k = 0; k < r->nframes; k++) {
        const double t = r->t_s[k];
        if (t < t0 || t > t1 || (t > skip0 && t < skip1))
            continue;
        double q, ps;
        c->truth(c->par, t, &q, &ps);
        ps *= GLS_PA_PER_CMH2O;
        eq[m] = isfinite(r->q[k]) ? fabs(r->q[k] / q - 1.0) : INFINITY;
        ep[m] = isfinite(r->ps_pa[k]) ? fabs(r->ps_pa[k] / ps - 1.0) : INFINITY;
        m++;
        if (isfinite(r->ps_pa[k]) && r->ps_pa[k] > 0.0) {
            lt[ms] = log(ps);
            le[ms] = log(r->ps_pa[k]);
            ms++;
        }
    }
    if (m > 0) {
        qsort(eq, m, sizeof *eq, ic_cmp);
        qsort(ep, m, sizeof *ep, ic_cmp);
        sc.med_q = eq[m / 2];
        sc.med_ps = ep[m / 2];
        sc.p95_q = eq[(size_t)(0.95 * (double)(m - 1))];
        sc.p95_ps = ep[(size_t)(0.95 * (double)(m - 1))];
    }
    if (ms > 2) {
        double mt = 0, me = 0, stt = 0, ste = 0;
        for (size_t i = 0; i < ms; i++)
            mt += lt[i], me += le[i];
        mt /= (double)ms, me /= (double)ms;
        for (size_t i = 0; i < ms; i++) {
            stt += (lt[i] - mt) * (lt[i] - mt);
            ste += (lt[i] - mt) * (le[i] - me);
        }
        sc.swing_ps = stt > 0 ? ste / stt : NAN;
    }
    sc.frames = m;
    free(eq);
    return sc;
}

/* ---- The truths of issue 12 ---- */

/* Ps tremor: Q par[0], Ps par[1] (1 + par[2] sin(2 pi par[3] t)). */
static inline void ic_tremor(const double *par, double t, double *q, double *ps)
{
    *q = par[0];
    *ps = par[1] * (1.0 + par[2] * sin(2.0 * M_PI * par[3] * t));
}

/* Ps step par[1] -> par[2] cm H2O, a raised cosine of par[4] s from
 * par[3] s; Q par[0]. */
static inline void ic_step(const double *par, double t, double *q, double *ps)
{
    *q = par[0];
    const double u = t < par[3] ? 0.0 : t > par[3] + par[4] ? 1.0
                     : 0.5 - 0.5 * cos(M_PI * (t - par[3]) / par[4]);
    *ps = par[1] + (par[2] - par[1]) * u;
}

/* Vibrato: Q par[0] (1 + par[2] sin(2 pi par[3] t)), Ps par[1]. */
static inline void ic_vibrato(const double *par, double t, double *q, double *ps)
{
    *q = par[0] * (1.0 + par[2] * sin(2.0 * M_PI * par[3] * t));
    *ps = par[1];
}

/* A phonation gap: Q par[0], Ps par[1], falling to 0 over par[4] s from
 * par[2] s, staying 0 for par[3] s, rising back over par[4] s. */
static inline void ic_gap(const double *par, double t, double *q, double *ps)
{
    *q = par[0];
    const double a = par[2], hold = par[3], ramp = par[4];
    double u = 1.0;
    if (t > a && t < a + ramp)
        u = 0.5 + 0.5 * cos(M_PI * (t - a) / ramp);
    else if (t >= a + ramp && t <= a + ramp + hold)
        u = 0.0;
    else if (t > a + ramp + hold && t < a + 2 * ramp + hold)
        u = 0.5 - 0.5 * cos(M_PI * (t - a - ramp - hold) / ramp);
    *ps = par[1] * u;
}

/* The Fig. 3 glide: Q 1 -> 2, Ps 8 -> 15 on a cosine over par[0] s. */
static inline void ic_glide(const double *par, double t, double *q, double *ps)
{
    const double u = t <= 0 ? 0 : t >= par[0] ? 1 : 0.5 - 0.5 * cos(M_PI * t / par[0]);
    *q = 1.0 + u;
    *ps = 8.0 + 7.0 * u;
}

#endif
