/* Synthetic recordings with known Q(t), Ps(t) for the inversion's tests
 * (the time-dependent fit's cases): the truth as a function, sampled into a fine knot schedule,
 * simulated by the library's forward model, made camera-like, inverted,
 * and scored against the truth. Shared by tests/test_invert_status.c (one
 * side) and tests/test_invert_both.c (both sides, the default when a
 * recording has both). */
#ifndef GLISSANDO_INVERT_CASES_H
#define GLISSANDO_INVERT_CASES_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/invert_traj.h"
#include "glissando/schedule.h"
#include "testutil.h"

/* A truth: Q and Ps (cm H2O) at time t (s), with parameters par. */
typedef void (*ic_truth_fn)(const double *par, double t, double *q,
                            double *ps_cmh2o);

/* both: record both sides (the right with its own noise) and invert them
 * jointly, with q_asym (0: 1) the constant right/left tension ratio. */
typedef struct {
    const char *name;
    ic_truth_fn truth;
    double par[6];
    double duration_s, fs_hz, noise_mm, quant_mm;
    int both;
    double q_asym;
} ic_case;

/* The case's q_asym (1 if unset). */
static inline double ic_q_asym(const ic_case *c) { return c->q_asym > 0 ? c->q_asym : 1.0; }

/* The truth as a schedule: knots every 0.5 ms (a Steffen spline through
 * them follows steps of 18 ms and tremor of 10 Hz closely). */
static inline gls_schedule *ic_schedule(const ic_case *c)
{
    const double dt = 5e-4;
    const size_t nk = (size_t)(c->duration_s / dt) + 2;
    double *t = malloc(4 * nk * sizeof *t), *q = t + nk, *ps = t + 2 * nk;
    double *qa = t + 3 * nk;
    for (size_t k = 0; k < nk; k++) {
        double qq, pp;
        t[k] = dt * (double)k;
        c->truth(c->par, t[k], &qq, &pp);
        q[k] = qq;
        ps[k] = pp * GLS_PA_PER_CMH2O;
        qa[k] = ic_q_asym(c);
    }
    gls_schedule *s = NULL;
    gls_diag d;
    if (gls_schedule_alloc_knots(&s, nk, t, q, ps, qa, &d) != GLS_OK)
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

/* The camera's recording of both sides of case c: the left with noise
 * seed (returned, caller frees, and the right after it: *right points
 * into the same block), the right with seed + 1000. */
static inline double *ic_record_both(const ic_case *c, unsigned long seed, size_t *n,
                                     double **right)
{
    gls_schedule *s = ic_schedule(c);
    gls_simulate_output *out = s ? tu_simulate(s, c->fs_hz, c->duration_s, 0.2) : NULL;
    gls_schedule_free(s);
    double *x = out ? malloc(2 * out->n * sizeof *x) : NULL;
    if (x) {
        *n = out->n;
        *right = x + out->n;
        const int obs = tu_observable();
        gls_simulate_observed(out, obs, 0, x);
        gls_simulate_observed(out, obs, 1, *right);
        gls_camera_apply(x, out->n, c->noise_mm * 1e-3, c->quant_mm * 1e-3, seed);
        gls_camera_apply(*right, out->n, c->noise_mm * 1e-3, c->quant_mm * 1e-3,
                         seed + 1000);
    }
    gls_simulate_output_free(out);
    return x;
}

/* Inverts x (left side), and right with it if not NULL (both sides
 * jointly), with options o (NULL: defaults). */
static inline gls_status ic_invert_both(const double *x, const double *right, size_t n,
                                        double fs, const gls_invert_options *o,
                                        gls_invert_result **res, gls_diag *d)
{
    gls_signal_options sp = gls_signal_default_options();
    sp.hop_s = 0.0; /* the method's frames */
    gls_invert_options oo = o ? *o : tu_invert_options();
    oo.observable = tu_observable();
    return gls_invert_signal(fs, n, x, right, &oo, &sp, res, NULL, d);
}

/* Inverts x (left side) with options o (NULL: defaults). */
static inline gls_status ic_invert(const double *x, size_t n, double fs,
                                   const gls_invert_options *o,
                                   gls_invert_result **res, gls_diag *d)
{
    return ic_invert_both(x, NULL, n, fs, o, res, d);
}

/* Records case c (one side or both) with noise seed and inverts it with
 * options o (NULL: the defaults) into *res (NULL on failure, diag says
 * why). */
static inline gls_status ic_run_with(const ic_case *c, unsigned long seed,
                                     const gls_invert_options *o,
                                     gls_invert_result **res, gls_diag *d)
{
    size_t n = 0;
    double *right = NULL;
    double *x = c->both ? ic_record_both(c, seed, &n, &right) : ic_record(c, seed, &n);
    gls_diag_clear(d);
    *res = NULL;
    const gls_status st =
        x ? ic_invert_both(x, right, n, c->fs_hz, o, res, d) : GLS_ENOMEM;
    free(x);
    return st;
}

/* ic_run_with the defaults. */
static inline gls_status ic_run(const ic_case *c, unsigned long seed,
                                gls_invert_result **res, gls_diag *d)
{
    return ic_run_with(c, seed, NULL, res, d);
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
 * their means. Two-sided results also score q_asym and the right side's
 * Q = Q q_asym (medians; NaN on one side). */
typedef struct {
    double med_q, p95_q, med_ps, p95_ps, swing_ps;
    size_t frames;
    double med_qa, med_qr;
} ic_scores;

/* The median of v[0..m) (sorts v); NaN if m is 0. */
static inline double ic_median(double *v, size_t m)
{
    if (m == 0)
        return NAN;
    qsort(v, m, sizeof *v, ic_cmp);
    return v[m / 2];
}

static inline ic_scores ic_score(const ic_case *c, const gls_invert_result *r,
                                 double t0, double t1, double skip0, double skip1)
{
    ic_scores sc = {INFINITY, INFINITY, INFINITY, INFINITY, NAN, 0, NAN, NAN};
    const size_t nf = r->nframes;
    double *eq = malloc(6 * nf * sizeof *eq), *ep = eq + nf;
    double *lt = eq + 2 * nf, *le = eq + 3 * nf, *ea = eq + 4 * nf, *er = eq + 5 * nf;
    const double qa = ic_q_asym(c);
    size_t m = 0, ms = 0;
    for (size_t k = 0; k < nf; k++) {
        const double t = r->t_s[k];
        if (t < t0 || t > t1 || (t > skip0 && t < skip1))
            continue;
        double q, ps;
        c->truth(c->par, t, &q, &ps);
        ps *= GLS_PA_PER_CMH2O;
        eq[m] = isfinite(r->q[k]) ? fabs(r->q[k] / q - 1.0) : INFINITY;
        ep[m] = isfinite(r->ps_pa[k]) ? fabs(r->ps_pa[k] / ps - 1.0) : INFINITY;
        ea[m] = isfinite(r->q_asym[k]) ? fabs(r->q_asym[k] / qa - 1.0) : INFINITY;
        er[m] = isfinite(r->q[k] * r->q_asym[k])
                    ? fabs(r->q[k] * r->q_asym[k] / (q * qa) - 1.0)
                    : INFINITY;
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
        if (r->two_sided) {
            sc.med_qa = ic_median(ea, m);
            sc.med_qr = ic_median(er, m);
        }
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

/* ---- Checks shared by the one- and two-sided tests ---- */

/* A phonation gap (case c, truth ic_gap: Ps falling to 0
 * in par[4] s from par[2] s, 0 for par[3] s, back in par[4] s). The frames
 * without phonation are those where the noise-free truth's swing within
 * half a period of the frame is below a tenth of its median swing (the
 * folds still): each must be flagged, no frame more than 20 ms from the
 * gap may be, and outside the gap +- 20 ms Q and Ps must meet verify's
 * bars (median 0.3 %, 1.5 %; two sides also q_asym within 0.5 %). */
static inline void ic_check_gap(const ic_case *c)
{
    gls_invert_result *r = NULL;
    gls_diag d;
    if (ic_run(c, 1, &r, &d) != GLS_OK) {
        CHECK(0, "%s: inverts (%s)", c->name, d.message);
        return;
    }
    gls_schedule *s = ic_schedule(c);
    gls_simulate_output *truth = s ? tu_simulate(s, c->fs_hz, c->duration_s, 0.2) : NULL;
    const double g0 = c->par[2], g1 = c->par[2] + c->par[3] + 2 * c->par[4];
    size_t still = 0, missed = 0, far = 0;
    if (truth) {
        const double *x = truth->edge_m[0];
        double q0, ps0;
        c->truth(c->par, 0.0, &q0, &ps0);
        /* half a period at the truth's f0 (Q 1.3: 176 Hz) */
        const long half = lround(0.5 * c->fs_hz / (176.0 * q0 / 1.3));
        double *sw = malloc(2 * r->nframes * sizeof *sw), *srt = sw + r->nframes;
        for (size_t k = 0; k < r->nframes; k++) {
            const long i0 = lround(r->t_s[k] * c->fs_hz);
            double lo = INFINITY, hi = -INFINITY;
            for (long i = i0 - half; i <= i0 + half; i++)
                if (i >= 0 && i < (long)truth->n)
                    lo = fmin(lo, x[i]), hi = fmax(hi, x[i]);
            sw[k] = srt[k] = hi - lo;
        }
        qsort(srt, r->nframes, sizeof *srt, ic_cmp);
        const double bar = 0.1 * srt[r->nframes / 2];
        for (size_t k = 0; k < r->nframes; k++) {
            const int flagged = (r->flags[k] & GLS_FRAME_UNVOICED) != 0;
            if (sw[k] < bar) {
                still++;
                missed += !flagged;
            }
            if (flagged && (r->t_s[k] < g0 - 0.02 || r->t_s[k] > g1 + 0.02))
                far++;
        }
        free(sw);
    }
    CHECK(truth && still >= 2 && missed == 0 && far == 0,
          "%s: %zu frames without phonation in the truth, %zu of them not flagged; "
          "%zu frames flagged unvoiced beyond the gap +- 20 ms; note: %s", c->name,
          still, missed, far, r->note);
    const ic_scores sc = ic_score(c, r, 0.05 * c->duration_s, 0.95 * c->duration_s,
                                  g0 - 0.02, g1 + 0.02);
    CHECK(sc.med_q <= 0.003 && sc.med_ps <= 0.015 &&
              (!r->two_sided || (sc.med_qa <= 0.005 && sc.med_qr <= 0.005)),
          "%s: outside the gap +- 20 ms, median |dQ|/Q %.3f %% <= 0.3 %%, |dPs|/Ps "
          "%.2f %% <= 1.5 %% (95th %.2f %%, %.2f %%); q_asym %.3f %%, right Q %.3f %% "
          "(two sides: <= 0.5 %%)", c->name, 100 * sc.med_q, 100 * sc.med_ps,
          100 * sc.p95_q, 100 * sc.p95_ps, 100 * sc.med_qa, 100 * sc.med_qr);
    gls_simulate_output_free(truth);
    gls_schedule_free(s);
    gls_invert_result_free(r);
}

/* A recording whose envelope the model cannot follow: case c (a stationary
 * tremor case, one side or both) whose samples in [t0, t0 + len] are
 * scaled by gain (the edges step from one sample to the next, faster than
 * the limit cycle's amplitude can answer any pressure). Returns the left
 * side (caller frees) and, for both sides, *right (in the same block, else
 * NULL). */
static inline double *ic_burst_record(const ic_case *c, double gain, double t0,
                                      double len, size_t *n, double **right)
{
    *right = NULL;
    double *x = c->both ? ic_record_both(c, 3, n, right) : ic_record(c, 3, n);
    for (size_t i = 0; x && i < *n; i++) {
        const double t = (double)i / c->fs_hz;
        if (t >= t0 && t <= t0 + len) {
            x[i] *= gain;
            if (*right)
                (*right)[i] *= gain;
        }
    }
    return x;
}

/* The intervals' coverage: the fraction of the frames in the central 90 % of case
 * c, over seeds 1..seeds, whose truth lies inside the 95 % interval (a
 * frame without an interval counts as a miss), and the mean relative
 * half-width of the intervals that hold it; for Q, Ps, and (two sides)
 * q_asym and the right side's Q. */
typedef struct {
    double q, ps, qa, qr;                 /* coverage */
    double width_q, width_ps, width_qa, width_qr;
} ic_coverage_scores;

/* One interval [lo, hi] about est against the truth: counts into *n, *in
 * and the half-width into *width. */
static inline void ic_cover(double lo, double hi, double est, double truth, size_t *n,
                            size_t *in, double *width)
{
    (*n)++;
    if (lo <= truth && truth <= hi) {
        (*in)++;
        *width += 0.5 * (hi - lo) / est;
    }
}

static inline ic_coverage_scores ic_coverage(const ic_case *c, unsigned seeds)
{
    size_t n[4] = {0}, in[4] = {0};
    double wd[4] = {0};
    const double qa = ic_q_asym(c);
    for (unsigned seed = 1; seed <= seeds; seed++) {
        gls_invert_result *r = NULL;
        gls_diag d;
        if (ic_run(c, seed, &r, &d) != GLS_OK)
            continue;
        for (size_t k = 0; k < r->nframes; k++) {
            const double t = r->t_s[k];
            if (t < 0.05 * c->duration_s || t > 0.95 * c->duration_s)
                continue;
            double q, ps;
            c->truth(c->par, t, &q, &ps);
            ps *= GLS_PA_PER_CMH2O;
            ic_cover(r->q_lo[k], r->q_hi[k], r->q[k], q, &n[0], &in[0], &wd[0]);
            ic_cover(r->ps_lo_pa[k], r->ps_hi_pa[k], r->ps_pa[k], ps, &n[1], &in[1],
                     &wd[1]);
            if (r->two_sided) {
                ic_cover(r->q_asym_lo[k], r->q_asym_hi[k], r->q_asym[k], qa, &n[2],
                         &in[2], &wd[2]);
                ic_cover(r->q_right_lo[k], r->q_right_hi[k], r->q[k] * r->q_asym[k],
                         q * qa, &n[3], &in[3], &wd[3]);
            }
        }
        gls_invert_result_free(r);
    }
    double f[4], wm[4];
    for (int i = 0; i < 4; i++) {
        f[i] = n[i] ? (double)in[i] / (double)n[i] : NAN;
        wm[i] = in[i] ? wd[i] / (double)in[i] : NAN;
    }
    const ic_coverage_scores sc = {f[0], f[1], f[2], f[3], wm[0], wm[1], wm[2], wm[3]};
    return sc;
}

/* ---- The truths of the time-dependent cases ---- */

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

/* The case called name among the n of cases (NULL if none). */
static inline const ic_case *ic_case_named(const ic_case *cases, size_t n,
                                           const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(cases[i].name, name) == 0)
            return &cases[i];
    return NULL;
}

/* The frames of r with any of bits set in their flags (~0u: any flag). */
static inline size_t ic_count_flags(const gls_invert_result *r, unsigned bits)
{
    size_t c = 0;
    for (size_t k = 0; k < r->nframes; k++)
        c += (r->flags[k] & bits) != 0;
    return c;
}

#endif
