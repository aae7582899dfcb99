/* Signal analysis: STFT properties, the synthetic-glide acceptance test,
 * cycles, phase difference, voicing, metrics, and real recordings (EGG
 * glide, contour clips). */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/audio.h"
#include "glissando/contours.h"
#include "glissando/signal.h"
#include "glissando/simulate.h"
#include "glissando/traj.h"
#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- synthetic glides ------------------------------------------------ */

typedef enum { GLIDE_EXP, GLIDE_LIN } glide_kind;

typedef struct {
    glide_kind kind;
    double f0_hz, f1_hz, dur_s;
} glide;

static double glide_f(const glide *g, double t)
{
    const double u = fmin(fmax(t / g->dur_s, 0.0), 1.0);
    return g->kind == GLIDE_EXP ? g->f0_hz * pow(g->f1_hz / g->f0_hz, u)
                                : g->f0_hz + (g->f1_hz - g->f0_hz) * u;
}

/* Phase in cycles: the integral of glide_f from 0 to t (0 <= t <= dur). */
static double glide_cycles(const glide *g, double t)
{
    if (g->kind == GLIDE_EXP) {
        const double r = log(g->f1_hz / g->f0_hz) / g->dur_s;
        return g->f0_hz * (exp(r * t) - 1.0) / r;
    }
    return g->f0_hz * t + 0.5 * (g->f1_hz - g->f0_hz) / g->dur_s * t * t;
}

/* Pulse shape: a sinusoid with 2nd and 3rd harmonics, clipped from below
 * (the folds touch for part of the cycle), scaled to a peak of 1. */
static double shape_raw(double ph)
{
    const double s = sin(ph) + 0.35 * sin(2.0 * ph + 0.7) +
                     0.12 * sin(3.0 * ph + 1.9);
    return fmax(0.0, s - 0.3);
}

static double shape_peak(void)
{
    double m = 0.0;
    for (int i = 0; i < 200000; i++)
        m = fmax(m, shape_raw(2.0 * M_PI * i / 200000.0));
    return m;
}

/* Envelope of the synthetic glides (mm): 0.4 rising to 0.7. */
static double glide_amp(const glide *g, double t)
{
    return 0.4 + 0.3 * fmin(fmax(t / g->dur_s, 0.0), 1.0);
}

/* Camera: Gaussian noise for 20 dB SNR against the clean signal's
 * variance, 0.02 mm pixels, clipped at zero. */
static void camera(double *x, size_t n, unsigned long seed)
{
    if (getenv("GLS_TEST_CLEAN"))
        return;
    double m = 0.0, v = 0.0;
    for (size_t i = 0; i < n; i++)
        m += x[i];
    m /= (double)n;
    for (size_t i = 0; i < n; i++)
        v += (x[i] - m) * (x[i] - m);
    const double sigma = sqrt(v / (double)n) * pow(10.0, -20.0 / 20.0);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed);
    const double q = 0.02;
    for (size_t i = 0; i < n; i++) {
        const double y = x[i] + gsl_ran_gaussian(r, sigma);
        x[i] = fmax(0.0, q * nearbyint(y / q));
    }
    gsl_rng_free(r);
}

typedef struct {
    double med, p95, worst, voiced, env_med, env_p95, env_bias;
    size_t octave;
} glide_stats;

/* Runs the analysis on x and compares with the truth at frame times,
 * given as callbacks on time. */
typedef double (*truth_fn)(const void *ctx, double t);

static glide_stats evaluate(const char *label, const double *x, size_t n,
                            double fs,
                            truth_fn f_true, truth_fn env_true,
                            const void *ctx)
{
    glide_stats gs = {NAN, NAN, NAN, 0.0, NAN, NAN, NAN, 0};
    gls_signal_workspace *w = NULL;
    gls_diag d;
    if (gls_signal_alloc(&w, fs, n, NULL, &d) != GLS_OK) {
        printf("alloc failed: %s\n", d.message);
        return gs;
    }
    const size_t K = gls_signal_frames(w, n);
    gls_signal_track *tr = NULL;
    gls_signal_track_alloc(&tr, K);
    if (gls_signal_analyze(w, x, n, tr, NULL, &d) != GLS_OK) {
        printf("analyze failed: %s\n", d.message);
        gls_signal_track_free(tr);
        gls_signal_free(w);
        return gs;
    }
    double *ef = malloc(K * sizeof(double)), *ee = malloc(K * sizeof(double));
    double *work = malloc(K * sizeof(double));
    double *es = malloc(K * sizeof(double));
    size_t nv = 0;
    gs.worst = 0.0;
    for (size_t k = 0; k < K; k++) {
        ef[k] = ee[k] = es[k] = NAN;
        if (!tr->voiced[k])
            continue;
        nv++;
        const double ft = f_true(ctx, tr->t_s[k]);
        ef[k] = fabs(tr->f0_hz[k] - ft) / ft;
        gs.worst = fmax(gs.worst, ef[k]);
        if (ef[k] > 0.2)
            gs.octave++;
        const double et = env_true(ctx, tr->t_s[k]);
        es[k] = (tr->env[k] - et) / et;
        ee[k] = fabs(es[k]);
    }
    gs.voiced = K ? (double)nv / (double)K : 0.0;
    gls_signal_median(ef, K, work, &gs.med);
    gls_signal_percentile(ef, K, 95.0, work, &gs.p95);
    gls_signal_median(ee, K, work, &gs.env_med);
    gls_signal_percentile(ee, K, 95.0, work, &gs.env_p95);
    gls_signal_median(es, K, work, &gs.env_bias);
    /* GLS_TEST_DUMP=TEXT prints the frames of the cases whose label
     * contains TEXT. */
    const char *dump = getenv("GLS_TEST_DUMP");
    if (dump && strstr(label, dump)) {
        for (size_t k = 0; k < K; k++)
            printf("  %.4f %d f %.3f true %.3f err %.5f env %.4f true %.4f\n",
                   tr->t_s[k], tr->voiced[k], tr->f0_hz[k],
                   f_true(ctx, tr->t_s[k]), ef[k], tr->env[k],
                   env_true(ctx, tr->t_s[k]));
    }
    free(ef);
    free(ee);
    free(es);
    free(work);
    gls_signal_track_free(tr);
    gls_signal_free(w);
    return gs;
}

static void report(const char *name, const glide_stats *gs)
{
    printf("  %-44s f0 err median %.4f %% p95 %.4f %% worst %.3f %% voiced "
           "%.1f %% env err median %.2f %% p95 %.2f %% (bias %+.2f %%)\n",
           name, 100 * gs->med, 100 * gs->p95, 100 * gs->worst,
           100 * gs->voiced, 100 * gs->env_med, 100 * gs->env_p95,
           100 * gs->env_bias);
    CHECK(gs->med <= 1e-3, "%s: median f0 error %.4f %% <= 0.1 %%", name,
          100 * gs->med);
    CHECK(gs->p95 <= 5e-3, "%s: 95th percentile f0 error %.4f %% <= 0.5 %%",
          name, 100 * gs->p95);
    CHECK(gs->octave == 0, "%s: %zu octave errors (frames off by > 20 %%)",
          name, gs->octave);
    CHECK(gs->voiced >= 0.95, "%s: voiced fraction %.1f %% >= 95 %%", name,
          100 * gs->voiced);
    CHECK(gs->env_p95 <= 0.03, "%s: envelope error p95 %.2f %% <= 3 %%",
          name, 100 * gs->env_p95);
}

typedef struct {
    const glide *g;
} glide_ctx;

static double gt_f(const void *c, double t)
{
    return glide_f(((const glide_ctx *)c)->g, t);
}

static double gt_env(const void *c, double t)
{
    return glide_amp(((const glide_ctx *)c)->g, t);
}

static void test_clipped_glide(const char *name, glide g, double fs,
                               unsigned long seed)
{
    const double P = shape_peak();
    const size_t n = (size_t)floor(g.dur_s * fs);
    double *x = malloc(n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
        const double t = (double)i / fs;
        x[i] = glide_amp(&g, t) * shape_raw(2.0 * M_PI * glide_cycles(&g, t)) /
               P;
    }
    camera(x, n, seed);
    glide_ctx c = {&g};
    char label[128];
    snprintf(label, sizeof label, "%s at %.0f Hz", name, fs);
    const glide_stats gs = evaluate(label, x, n, fs, gt_f, gt_env, &c);
    report(label, &gs);
    free(x);
}

/* Truth of a model trajectory from a dense (8x) simulation: per cycle,
 * rising crossings of the mid level give the period (f at the cycle's
 * middle) and the maximum gives the envelope (at its time). */
typedef struct {
    size_t n;
    double *tf, *f, *te, *e;
} model_truth;

static double interp(const double *t, const double *v, size_t n, double at)
{
    if (at <= t[0])
        return v[0];
    if (at >= t[n - 1])
        return v[n - 1];
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (t[mid] <= at)
            lo = mid;
        else
            hi = mid;
    }
    const double u = (at - t[lo]) / (t[hi] - t[lo]);
    return (1.0 - u) * v[lo] + u * v[hi];
}

static double mt_f(const void *c, double t)
{
    const model_truth *m = c;
    return interp(m->tf, m->f, m->n, t);
}

static double mt_env(const void *c, double t)
{
    const model_truth *m = c;
    return interp(m->te, m->e, m->n, t);
}

static void model_truth_of(const double *y, size_t n, double fs,
                           model_truth *m)
{
    const size_t half = (size_t)(0.005 * fs);
    double *tc = malloc(n / 4 * sizeof(double));
    size_t nc = 0;
    for (size_t i = 1; i < n && nc < n / 4; i++) {
        const size_t a = i > half ? i - half : 0,
                     b = i + half < n ? i + half : n - 1;
        double lo = y[a], hi = y[a];
        for (size_t j = a; j <= b; j++) {
            lo = fmin(lo, y[j]);
            hi = fmax(hi, y[j]);
        }
        const double lv = 0.5 * (lo + hi);
        if (y[i - 1] < lv && y[i] >= lv)
            tc[nc++] = ((double)(i - 1) + (lv - y[i - 1]) / (y[i] - y[i - 1])) /
                       fs;
    }
    m->n = nc > 1 ? nc - 1 : 0;
    m->tf = malloc(m->n * sizeof(double));
    m->f = malloc(m->n * sizeof(double));
    m->te = malloc(m->n * sizeof(double));
    m->e = malloc(m->n * sizeof(double));
    for (size_t c = 0; c + 1 < nc; c++) {
        m->tf[c] = 0.5 * (tc[c] + tc[c + 1]);
        m->f[c] = 1.0 / (tc[c + 1] - tc[c]);
        const size_t a = (size_t)ceil(tc[c] * fs),
                     b = (size_t)floor(tc[c + 1] * fs);
        size_t im = a;
        for (size_t j = a; j <= b && j < n; j++)
            if (y[j] > y[im])
                im = j;
        m->te[c] = (double)im / fs;
        m->e[c] = y[im];
    }
    free(tc);
}

static void test_model_glide(double fs, unsigned long seed)
{
    const unsigned over = 8;
    const gls_model_params p = gls_model_params_standard();
    gls_schedule *s = NULL;
    gls_diag d;
    gls_schedule_alloc_ramp(&s, 1.0, 0.8, 4.4, 16 * GLS_PA_PER_CMH2O,
                            16 * GLS_PA_PER_CMH2O, 1.0, GLS_RAMP_LINEAR, &d);
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = fs * over;
    o.duration_s = 1.0;
    o.warmup_s = 0.2;
    gls_simulate_output *out = NULL;
    gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
    const gls_status st = gls_simulate(&p, s, &o, out, NULL, &d);
    CHECK(st == GLS_OK, "model glide simulated (%s)", d.message);
    if (st != GLS_OK)
        return;
    double *dense = malloc(out->n * sizeof(double));
    for (size_t i = 0; i < out->n; i++)
        dense[i] = out->edge_m[0][i] * 1e3;
    model_truth m;
    model_truth_of(dense, out->n, o.fs_hz, &m);
    const size_t n = out->n / over;
    double *x = malloc(n * sizeof(double));
    for (size_t i = 0; i < n; i++)
        x[i] = dense[i * over];
    camera(x, n, seed);
    char label[128];
    snprintf(label, sizeof label, "model Q 0.8->4.4 (140->580 Hz) at %.0f Hz",
             fs);
    const glide_stats gs = evaluate(label, x, n, fs, mt_f, mt_env, &m);
    report(label, &gs);
    free(x);
    free(dense);
    free(m.tf);
    free(m.f);
    free(m.te);
    free(m.e);
    gls_simulate_output_free(out);
    gls_schedule_free(s);
}

static void test_acceptance(void)
{
    printf("synthetic glides (20 dB SNR, 0.02 mm pixels):\n");
    const double rates[2] = {3704.0, 4000.0};
    for (int r = 0; r < 2; r++) {
        const double fs = rates[r];
        /* GLS_TEST_SEED varies the noise, for checking robustness. */
        const char *env = getenv("GLS_TEST_SEED");
        const unsigned long seed =
            11 + (unsigned long)r + (env ? strtoul(env, NULL, 10) * 100 : 0);
        test_clipped_glide("clipped, exp 100->600 Hz in 1 s",
                           (glide){GLIDE_EXP, 100, 600, 1.0}, fs, seed);
        test_clipped_glide("clipped, linear 600->150 Hz in 0.8 s",
                           (glide){GLIDE_LIN, 600, 150, 0.8}, fs, seed + 10);
        test_clipped_glide("clipped, exp 200->500 Hz in 0.27 s",
                           (glide){GLIDE_EXP, 200, 500, 0.27}, fs, seed + 20);
        test_model_glide(fs, seed + 30);
    }
}

/* ---- STFT properties ------------------------------------------------- */

static gls_signal_track *analyse(const double *x, size_t n, double fs,
                                 const gls_signal_options *p,
                                 gls_signal_cycles **cyc)
{
    gls_signal_workspace *w = NULL;
    gls_diag d;
    if (gls_signal_alloc(&w, fs, n, p, &d) != GLS_OK) {
        printf("alloc failed: %s\n", d.message);
        return NULL;
    }
    gls_signal_track *t = NULL;
    gls_signal_track_alloc(&t, gls_signal_frames(w, n));
    if (cyc)
        gls_signal_cycles_alloc(cyc, gls_signal_max_cycles(w, n));
    const gls_status st =
        gls_signal_analyze(w, x, n, t, cyc ? *cyc : NULL, &d);
    CHECK(st == GLS_OK, "analysis of %zu samples at %g Hz (%s)", n, fs,
          st == GLS_OK ? "ok" : d.message);
    gls_signal_free(w);
    return t;
}

static void test_pure_tone(void)
{
    printf("pure tones:\n");
    const double fs_list[3] = {4000.0, 3704.0, 20000.0};
    const double f_list[4] = {97.3, 233.0, 412.7, 801.1};
    double worst = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 4; j++) {
            const double fs = fs_list[i], f = f_list[j];
            if (f > 0.4 * fs)
                continue;
            const size_t n = (size_t)(0.5 * fs);
            double *x = malloc(n * sizeof(double));
            for (size_t k = 0; k < n; k++)
                x[k] = 0.5 + 0.3 * sin(2.0 * M_PI * f * (double)k / fs + 0.4);
            gls_signal_track *t = analyse(x, n, fs, NULL, NULL);
            size_t unvoiced = 0;
            for (size_t k = 0; t && k < t->n; k++) {
                if (!t->voiced[k]) {
                    unvoiced++;
                    continue;
                }
                worst = fmax(worst, fabs(t->f0_hz[k] - f) / f);
            }
            CHECK(t && unvoiced == 0, "tone %.1f Hz at %.0f Hz: all %zu frames "
                  "voiced", f, fs, t ? t->n : 0);
            /* A pure sinusoid's envelope is its peak, 0.8. */
            double ew = 0.0;
            for (size_t k = 0; t && k < t->n; k++)
                ew = fmax(ew, fabs(t->env[k] - 0.8) / 0.8);
            CHECK(ew < 5e-3, "tone %.1f Hz at %.0f Hz: envelope 0.8 within "
                  "0.5 %% (worst %.4f %%)", f, fs, 100 * ew);
            gls_signal_track_free(t);
            free(x);
        }
    }
    CHECK(worst <= 1e-4, "pure tones: f0 exact within 0.01 %% (worst %.5f %%)",
          100 * worst);
}

/* Delaying the signal by whole hops shifts the contour by whole frames;
 * scaling it scales the envelope and leaves f0 alone. */
static void test_shift_scale(void)
{
    printf("shift and scale invariance:\n");
    const double fs = 4000.0;
    const glide g = {GLIDE_EXP, 150, 400, 1.0};
    const size_t n = 4000, shift = 20 * 10; /* 10 hops of 20 samples */
    const double P = shape_peak();
    double *x = malloc((n + shift) * sizeof(double));
    double *y = malloc(n * sizeof(double));
    for (size_t i = 0; i < n + shift; i++) {
        const double t = (double)i / fs;
        x[i] = 0.5 * shape_raw(2.0 * M_PI * glide_cycles(&g, t)) / P;
    }
    gls_signal_track *a = analyse(x, n, fs, NULL, NULL);
    gls_signal_track *b = analyse(x + shift, n, fs, NULL, NULL);
    for (size_t i = 0; i < n; i++)
        y[i] = 3.0 * x[i];
    gls_signal_track *c = analyse(y, n, fs, NULL, NULL);
    double dshift = 0.0, dscale_f = 0.0, dscale_e = 0.0;
    size_t compared = 0;
    /* Frames away from the ends (the contour's end frames see one-sided
     * neighbours in stage 3 and the envelope's span shortens there). */
    for (size_t k = 12; a && b && k + 12 + 10 < b->n; k++) {
        dshift = fmax(dshift, fabs(b->f0_hz[k] - a->f0_hz[k + 10]) /
                                  a->f0_hz[k + 10]);
        compared++;
    }
    for (size_t k = 0; a && c && k < a->n; k++) {
        dscale_f = fmax(dscale_f, fabs(c->f0_hz[k] - a->f0_hz[k]) / a->f0_hz[k]);
        dscale_e = fmax(dscale_e, fabs(c->env[k] - 3.0 * a->env[k]) / c->env[k]);
    }
    CHECK(compared > 100 && dshift < 1e-6,
          "shift by 10 hops: f0 of %zu interior frames equal (worst rel. "
          "diff %.2g)", compared, dshift);
    CHECK(dscale_f < 1e-9, "scale x3: f0 unchanged (worst rel. diff %.2g)",
          dscale_f);
    CHECK(dscale_e < 1e-9, "scale x3: envelope x3 (worst rel. diff %.2g)",
          dscale_e);
    gls_signal_track_free(a);
    gls_signal_track_free(b);
    gls_signal_track_free(c);
    free(x);
    free(y);
}

/* ---- cycles ------------------------------------------------------------ */

/* Half-sine pulses of duty d (fraction of the period open), peak amp,
 * closed (0) between pulses, starting at phase offset ph (cycles). */
static double pulse(double t, double f, double d, double amp, double ph)
{
    double u = t * f + ph;
    u -= floor(u);
    return u < d ? amp * sin(M_PI * u / d) : 0.0;
}

static void test_cycles(void)
{
    printf("cycles of known pulse trains:\n");
    const double rates[2] = {20000.0, 4000.0};
    for (int r = 0; r < 2; r++) {
        const double fs = rates[r], f = 211.0, d = 0.4, amp = 0.8;
        const size_t n = (size_t)(0.3 * fs);
        double *x = malloc(n * sizeof(double));
        for (size_t i = 0; i < n; i++)
            x[i] = pulse((double)i / fs, f, d, amp, 0.3);
        gls_signal_workspace *w = NULL;
        gls_diag dg;
        gls_signal_alloc(&w, fs, n, NULL, &dg);
        gls_signal_cycles *c = NULL;
        gls_signal_cycles_alloc(&c, gls_signal_max_cycles(w, n));
        const gls_status st = gls_signal_cycles_find(w, x, n, c, &dg);
        const gls_signal_options p = gls_signal_get_options(w);
        /* Open while above oq_level of the peak: asin(oq_level) of each
         * half-sine's ends are closed. */
        const double oq = d * (1.0 - 2.0 * asin(p.oq_level) / M_PI);
        double wf = 0.0, wp = 0.0, wo = 0.0, mo = 0.0;
        for (size_t i = 0; i < c->n; i++) {
            wf = fmax(wf, fabs(c->c[i].f0_hz - f) / f);
            wp = fmax(wp, fabs(c->c[i].peak - amp) / amp);
            wo = fmax(wo, fabs(c->c[i].open_quotient - oq));
            mo += c->c[i].open_quotient / (double)c->n;
        }
        /* Opening instants and the open time are interpolated between
         * samples: at 20 kHz (95 samples a cycle) exact; at 4 kHz (19
         * samples a cycle) the cycle length is within a fiftieth of a
         * sample, exact on average, and the open time within a quarter of
         * a sample, a fifth on average. */
        const int dense = fs > 10000;
        const size_t expect = (size_t)(0.3 * f) - 1;
        CHECK(st == GLS_OK && c->n + 1 >= expect && c->n <= expect + 1,
              "%.0f Hz: %zu cycles found (expect %zu +- 1)", fs, c->n, expect);
        CHECK(wf < (dense ? 1e-4 : 2e-3), "%.0f Hz: cycle f0 %.1f Hz within "
              "%s (worst %.5f %%)", fs, f, dense ? "0.01 %" : "0.2 %",
              100 * wf);
        CHECK(wp < (dense ? 1e-3 : 5e-3),
              "%.0f Hz: cycle peak %.2f (worst rel. err %.4f %%)", fs, amp,
              100 * wp);
        CHECK(wo < (dense ? 2e-3 : 0.25 * f / fs),
              "%.0f Hz: open quotient %.4f of duty %.2f (worst abs. err %.4f)",
              fs, oq, d, wo);
        CHECK(fabs(mo - oq) < (dense ? 1e-3 : 0.2 * f / fs),
              "%.0f Hz: mean open quotient %.4f (want %.4f)", fs, mo, oq);
        double f0 = 0.0;
        CHECK(gls_signal_cycles_f0(c, &f0) == GLS_OK &&
                  fabs(f0 - f) / f < 1e-4,
              "%.0f Hz: mean cycle f0 %.4f Hz", fs, f0);
        free(x);

        /* An always-open side (sinusoid above the midline): OQ = 1. */
        x = malloc(n * sizeof(double));
        for (size_t i = 0; i < n; i++)
            x[i] = 0.2 + 0.3 * (1.0 + sin(2.0 * M_PI * f * (double)i / fs));
        gls_signal_cycles_find(w, x, n, c, &dg);
        double oqmin = 1.0;
        for (size_t i = 0; i < c->n; i++)
            oqmin = fmin(oqmin, c->c[i].open_quotient);
        CHECK(c->n > 50 && oqmin == 1.0,
              "%.0f Hz: always-open side: %zu cycles, open quotient 1 (min %g)",
              fs, c->n, oqmin);
        free(x);
        gls_signal_cycles_free(c);
        gls_signal_free(w);
    }

    /* A clip of 4 cycles, shorter than one STFT window: cycles still work. */
    const double fs = 10000.0, f = 233.0;
    const size_t n = 180; /* 18 ms: 4.2 cycles */
    double x[180];
    for (size_t i = 0; i < n; i++)
        x[i] = pulse((double)i / fs, f, 0.6, 1.0, 0.8);
    gls_signal_workspace *w = NULL;
    gls_diag dg;
    gls_signal_alloc(&w, fs, n, NULL, &dg);
    gls_signal_cycles *c = NULL;
    gls_signal_cycles_alloc(&c, gls_signal_max_cycles(w, n));
    gls_signal_track *t = NULL;
    gls_signal_track_alloc(&t, gls_signal_frames(w, n));
    const gls_status st = gls_signal_analyze(w, x, n, t, c, &dg);
    double f0 = 0.0;
    gls_signal_cycles_f0(c, &f0);
    CHECK(st == GLS_OK && t->n == 0 && c->n >= 3 && fabs(f0 - f) / f < 1e-3,
          "4-cycle clip (no STFT frame): %zu cycles, f0 %.2f Hz", c->n, f0);
    gls_signal_track_free(t);
    gls_signal_cycles_free(c);
    gls_signal_free(w);
}

static void test_phase_difference(void)
{
    printf("left/right phase difference:\n");
    const double fs = 4000.0, f = 187.0;
    const size_t n = 2000;
    const double shifts[3] = {0.1, -0.15, 0.0};
    gls_signal_workspace *w = NULL;
    gls_diag dg;
    gls_signal_alloc(&w, fs, n, NULL, &dg);
    gls_signal_cycles *cl = NULL, *cr = NULL;
    gls_signal_cycles_alloc(&cl, gls_signal_max_cycles(w, n));
    gls_signal_cycles_alloc(&cr, gls_signal_max_cycles(w, n));
    double *l = malloc(n * sizeof(double)), *r = malloc(n * sizeof(double));
    for (int i = 0; i < 3; i++) {
        /* The right side opens shifts[i] cycles after the left. */
        for (size_t k = 0; k < n; k++) {
            const double t = (double)k / fs;
            l[k] = pulse(t, f, 0.5, 0.7, 0.0);
            r[k] = pulse(t, f, 0.5, 0.6, -shifts[i]);
        }
        gls_signal_cycles_find(w, l, n, cl, &dg);
        gls_signal_cycles_find(w, r, n, cr, &dg);
        double ph = NAN, sp = NAN;
        size_t pairs = 0;
        const gls_status st =
            gls_signal_phase_difference(cl, cr, &ph, &sp, &pairs);
        CHECK(st == GLS_OK && fabs(ph - shifts[i]) < 2e-3 && pairs > 80,
              "right lags by %+.2f cycle: measured %+.4f cycle (%+.1f deg) "
              "from %zu pairs", shifts[i], ph, 360 * ph, pairs);
    }
    free(l);
    free(r);
    gls_signal_cycles_free(cl);
    gls_signal_cycles_free(cr);
    gls_signal_free(w);
}

/* Octave-error protection: pulse trains whose spectra invite f0 / 2 or
 * 2 f0 (the second harmonic twice as strong as the fundamental; narrow
 * pulses with a flat comb of harmonics), gliding 150 -> 450 Hz. */
static void test_octaves(void)
{
    printf("octave errors:\n");
    const double fs = 4000.0, f0 = 150.0, f1 = 450.0, r = log(f1 / f0);
    const size_t n = 4000;
    double *x = malloc(n * sizeof(double));
    for (int kind = 0; kind < 3; kind++) {
        for (size_t i = 0; i < n; i++) {
            const double t = (double)i / fs;
            const double ph = 2.0 * M_PI * f0 * (exp(r * t) - 1.0) / r;
            if (kind < 2) {
                const double a1 = kind == 0 ? 0.5 : 0.2;
                x[i] = fmax(0.0, a1 * sin(ph) + sin(2.0 * ph + 0.3) -
                                     (kind == 0 ? 0.3 : 0.0));
            } else {
                x[i] = pulse(t, 0.0, 0.15, 1.0, ph / (2.0 * M_PI));
            }
        }
        gls_signal_track *t = analyse(x, n, fs, NULL, NULL);
        size_t oct = 0, nv = 0;
        double worst = 0.0;
        for (size_t k = 0; t && k < t->n; k++) {
            if (!t->voiced[k])
                continue;
            nv++;
            const double ft = f0 * exp(r * t->t_s[k]);
            const double e = fabs(t->f0_hz[k] - ft) / ft;
            oct += e > 0.2;
            worst = fmax(worst, e);
        }
        const char *what[3] = {"2nd harmonic 2x the fundamental, clipped",
                               "2nd harmonic 5x the fundamental",
                               "narrow pulses (duty 0.15)"};
        CHECK(t && nv == t->n && oct == 0 && worst < 5e-3,
              "%s: %zu of %zu frames voiced, %zu octave errors, worst error "
              "%.3f %%", what[kind], nv, t ? t->n : 0, oct, 100 * worst);
        gls_signal_track_free(t);
    }
    free(x);
}

/* ---- voicing ---------------------------------------------------------- */

static size_t voiced_count(const gls_signal_track *t)
{
    size_t v = 0;
    for (size_t k = 0; t && k < t->n; k++) {
        if (t->voiced[k])
            v++;
        else if (!isnan(t->f0_hz[k]) || !isnan(t->env[k]))
            return (size_t)-1; /* an unvoiced frame with a value: invented */
    }
    return v;
}

static void test_unvoiced(void)
{
    printf("voicing:\n");
    const double fs = 4000.0;
    const size_t n = 4000;
    double *x = malloc(n * sizeof(double));
    for (size_t i = 0; i < n; i++)
        x[i] = 0.1786;
    gls_signal_cycles *c = NULL;
    gls_signal_track *t = analyse(x, n, fs, NULL, &c);
    CHECK(t && t->n > 100 && voiced_count(t) == 0 && c->n == 0,
          "flat signal: %zu frames, none voiced, no cycles",
          t ? t->n : 0);
    gls_signal_track_free(t);
    gls_signal_cycles_free(c);

    /* Camera noise only, at the glides' noise level, on a constant
     * distance; and white noise of unit variance. */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    for (int kind = 0; kind < 2; kind++) {
        for (size_t i = 0; i < n; i++)
            x[i] = kind == 0 ? fmax(0.0, 0.02 * nearbyint((0.5 +
                                   gsl_ran_gaussian(rng, 0.02)) / 0.02))
                             : gsl_ran_gaussian(rng, 1.0);
        t = analyse(x, n, fs, NULL, &c);
        size_t vc = 0;
        for (size_t i = 0; i < c->n; i++)
            vc += c->c[i].voiced != 0;
        CHECK(t && voiced_count(t) == 0 && vc == 0,
              "%s: none of %zu frames voiced (%zu), no voiced cycle (%zu)",
              kind ? "white noise" : "quantised camera noise", t ? t->n : 0,
              voiced_count(t), vc);
        gls_signal_track_free(t);
        gls_signal_cycles_free(c);
    }
    gsl_rng_free(rng);

    /* Silence, then phonation: only the phonation is voiced. */
    const glide g = {GLIDE_EXP, 180, 260, 0.5};
    for (size_t i = 0; i < n; i++) {
        const double tt = (double)i / fs - 0.5;
        x[i] = tt < 0.0 ? 0.0 : 0.6 * shape_raw(2.0 * M_PI * glide_cycles(&g, tt));
    }
    t = analyse(x, n, fs, NULL, NULL);
    size_t wrong = 0, voiced = 0;
    double worst = 0.0;
    for (size_t k = 0; t && k < t->n; k++) {
        const double tt = t->t_s[k] - 0.5;
        if (tt < -0.03 && t->voiced[k])
            wrong++;
        if (tt > 0.03) {
            if (!t->voiced[k]) {
                wrong++;
            } else {
                voiced++;
                worst = fmax(worst,
                             fabs(t->f0_hz[k] - glide_f(&g, tt)) / glide_f(&g, tt));
            }
        }
    }
    CHECK(wrong == 0 && voiced > 80 && worst < 2e-3,
          "silence then phonation: %zu frames misclassified, %zu voiced, "
          "worst f0 error %.3f %%", wrong, voiced, 100 * worst);
    gls_signal_track_free(t);
    free(x);
}

/* ---- metrics and errors ------------------------------------------------ */

static void test_errors(void)
{
    printf("error paths:\n");
    gls_signal_workspace *w = NULL;
    gls_diag d;
    gls_signal_options p = gls_signal_default_options();
    CHECK(gls_signal_alloc(&w, 0.0, 100, &p, &d) == GLS_ERANGE && !w,
          "fs 0: ERANGE (%s)", d.message);
    p.fmin_hz = 900.0;
    CHECK(gls_signal_alloc(&w, 1500.0, 100, &p, &d) == GLS_ERANGE && !w,
          "fmin above 0.45 fs: ERANGE (%s)", d.message);
    p = gls_signal_default_options();
    p.window_s = 0.01;
    CHECK(gls_signal_alloc(&w, 4000.0, 100, &p, &d) == GLS_ERANGE,
          "window of 0.8 periods of fmin: ERANGE (%s)", d.message);
    p = gls_signal_default_options();
    p.hop_s = 0.0;
    CHECK(gls_signal_alloc(&w, 4000.0, 100, &p, &d) == GLS_ERANGE,
          "hop 0: ERANGE (%s)", d.message);
    p = gls_signal_default_options();
    p.harmonics = 0;
    CHECK(gls_signal_alloc(&w, 4000.0, 100, &p, &d) == GLS_ERANGE,
          "no harmonics: ERANGE (%s)", d.message);
    CHECK(gls_signal_alloc(&w, 4000.0, 0, NULL, &d) == GLS_ERANGE,
          "zero capacity: ERANGE (%s)", d.message);
    CHECK(gls_signal_alloc(NULL, 4000.0, 10, NULL, &d) == GLS_EINVAL,
          "NULL out: EINVAL");

    CHECK(gls_signal_alloc(&w, 4000.0, 1000, NULL, &d) == GLS_OK, "alloc");
    const gls_signal_options q = gls_signal_get_options(w);
    CHECK(fabs(q.window_s - 201.0 / 4000.0) < 1e-12 &&
              fabs(q.hop_s - 0.005) < 1e-12 && q.fmax_hz == 1000.0,
          "applied window %.6f s (4 periods of 80 Hz, odd samples), hop "
          "%.4f s", q.window_s, q.hop_s);
    CHECK(gls_signal_frames(w, 200) == 0 && gls_signal_frames(w, 201) == 1 &&
              gls_signal_frames(w, 221) == 2,
          "frames of 200, 201, 221 samples: 0, 1, 2");
    CHECK(fabs(gls_signal_frame_time(w, 3) - (60.0 + 100.0) / 4000.0) < 1e-12,
          "frame 3 centred at %.5f s", gls_signal_frame_time(w, 3));
    double x[1001];
    for (int i = 0; i < 1001; i++)
        x[i] = sin(0.3 * i);
    gls_signal_track *t = NULL, *small = NULL;
    gls_signal_cycles *c = NULL;
    gls_signal_track_alloc(&t, 100);
    gls_signal_track_alloc(&small, 2);
    gls_signal_cycles_alloc(&c, 1);
    CHECK(gls_signal_analyze(w, x, 1001, t, NULL, &d) == GLS_ERANGE,
          "more samples than the capacity: ERANGE (%s)", d.message);
    CHECK(gls_signal_analyze(w, x, 1000, small, NULL, &d) == GLS_ERANGE,
          "track too small: ERANGE (%s)", d.message);
    CHECK(gls_signal_analyze(w, x, 1000, t, c, &d) == GLS_ERANGE,
          "cycle array too small: ERANGE (%s)", d.message);
    CHECK(gls_signal_cycles_find(w, x, 1000, c, &d) == GLS_ERANGE,
          "cycles: array too small: ERANGE");
    x[417] = NAN;
    CHECK(gls_signal_analyze(w, x, 1000, t, NULL, &d) == GLS_ERANGE &&
              d.line == 418,
          "NaN sample: ERANGE at sample %zu (%s)", d.line, d.message);
    CHECK(gls_signal_analyze(w, NULL, 10, t, NULL, &d) == GLS_EINVAL,
          "NULL signal: EINVAL");
    gls_signal_track_free(t);
    gls_signal_cycles_free(c);
    CHECK(gls_signal_track_alloc(&t, (size_t)-1 / 2) == GLS_ERANGE && !t,
          "huge track: ERANGE");
    CHECK(gls_signal_cycles_alloc(&c, (size_t)-1 / 2) == GLS_ERANGE && !c,
          "huge cycle array: ERANGE");
    gls_signal_cycles empty = {0, 0, NULL};
    double f0 = 0.0, ph = 0.0;
    CHECK(gls_signal_cycles_f0(&empty, &f0) == GLS_ENODATA,
          "f0 of no cycles: ENODATA");
    CHECK(gls_signal_phase_difference(&empty, &empty, &ph, NULL, NULL) ==
              GLS_ENODATA,
          "phase difference of no cycles: ENODATA");
    gls_signal_track_free(small);
    gls_signal_free(w);
    gls_signal_free(NULL);
    gls_signal_track_free(NULL);
    gls_signal_cycles_free(NULL);
}

/* ---- real recordings -------------------------------------------------- */

/* The EGG glide of the Saarbruecken Voice Database (/a/, about 215 ->
 * 303 -> 233 Hz, 50 kHz): EGG is AC and not clipped, so the analysis
 * removes the running mean and measures open quotients against each
 * cycle's minimum. */
static void test_egg(void)
{
    printf("real EGG glide:\n");
    const char *path = GLS_SHARED_DATA "/egg/svd_1022-a_lhl-egg.wav";
    if (!tu_have_real(path, "real EGG glide"))
        return;
    double *x = NULL, fs = 0.0;
    size_t n = 0;
    gls_diag d;
    const gls_status st = gls_audio_read(path, &x, &n, &fs, &d);
    CHECK(st == GLS_OK, "read %s (%s)", path, st == GLS_OK ? "ok" : d.message);
    if (st != GLS_OK)
        return;
    gls_signal_options p = gls_signal_default_options();
    p.remove_trend = 1;
    p.closed_level = NAN;
    gls_signal_track *t = analyse(x, n, fs, &p, NULL);
    if (!t) {
        free(x);
        return;
    }
    size_t first = t->n, last = 0, voiced = 0;
    double fhigh = 0.0, tmax = 0.0, jump = 0.0;
    for (size_t k = 0; k < t->n; k++) {
        if (!t->voiced[k])
            continue;
        voiced++;
        if (first == t->n)
            first = k;
        last = k;
        if (t->f0_hz[k] > fhigh) {
            fhigh = t->f0_hz[k];
            tmax = t->t_s[k];
        }
        if (k > 0 && t->voiced[k - 1])
            jump = fmax(jump, fabs(t->f0_hz[k] / t->f0_hz[k - 1] - 1.0));
    }
    printf("  %zu samples at %.0f Hz: %zu of %zu frames voiced; f0 %.1f Hz at "
           "%.3f s, max %.1f Hz at %.3f s, %.1f Hz at %.3f s\n", n, fs, voiced,
           t->n, t->f0_hz[first], t->t_s[first], fhigh, tmax, t->f0_hz[last],
           t->t_s[last]);
    CHECK((double)voiced >= 0.9 * (double)t->n, "EGG: %zu of %zu frames voiced", voiced,
          t->n);
    CHECK_REL(t->f0_hz[first], 215.0, 0.05, "EGG: f0 at the start ~215 Hz");
    CHECK_REL(fhigh, 303.0, 0.05, "EGG: highest f0 ~303 Hz");
    CHECK_REL(t->f0_hz[last], 233.0, 0.05, "EGG: f0 at the end ~233 Hz");
    CHECK(tmax > t->t_s[first] + 0.2 && tmax < t->t_s[last] - 0.2,
          "EGG: the peak (%.3f s) lies inside the glide", tmax);
    CHECK(jump <= 0.05, "EGG: largest step between neighbouring voiced "
          "frames %.2f %% <= 5 %%", 100 * jump);
    gls_signal_track_free(t);
    free(x);
}

/* Frequency of a short clip by an independent method: the normalised
 * autocorrelation of the glottal width (left + right), its largest peak
 * between 80 and 1000 Hz, parabolically interpolated. */
static double acf_f0(const double *a, const double *b, size_t n, double fs)
{
    double *x = malloc(n * sizeof(double)), m = 0.0;
    for (size_t k = 0; k < n; k++)
        m += (x[k] = a[k] + b[k]) / (double)n;
    for (size_t k = 0; k < n; k++)
        x[k] -= m;
    const size_t lo = (size_t)(fs / 1000.0), hi = (size_t)(fs / 80.0);
    double r[1024] = {0}, best = -2.0;
    size_t lb = 0;
    for (size_t L = lo; L <= hi && L < n / 2 && L < 1023; L++) {
        double s = 0, e0 = 0, e1 = 0;
        for (size_t k = 0; k + L < n; k++) {
            s += x[k] * x[k + L];
            e0 += x[k] * x[k];
            e1 += x[k + L] * x[k + L];
        }
        r[L] = s / sqrt(e0 * e1);
        if (r[L] > best) {
            best = r[L];
            lb = L;
        }
    }
    free(x);
    if (lb <= lo || lb + 1 >= 1023)
        return NAN;
    const double c = r[lb - 1] - 2.0 * r[lb] + r[lb + 1];
    const double dl = c < 0.0 ? 0.5 * (r[lb - 1] - r[lb + 1]) / c : 0.0;
    return fs / ((double)lb + dl);
}

/* The contour clips (three to five cycles, too short for an STFT window):
 * f0 by cycle analysis, and the left/right phase difference. Frame rates
 * from the README (8 kHz for _pre/_adapt, 10 kHz otherwise), 0.1 mm per
 * pixel (distances only scale; f0 and phase do not depend on it). */
static void test_clips(void)
{
    printf("real contour clips:\n");
    const struct {
        const char *name;
        double fps, f0_readme;
        int check_f0; /* else f0 is only reported */
        int phase;    /* report the phase difference */
    } clips[] = {
        {"FN003", 10000.0, 233.0, 1, 0},     {"FD003_pre", 8000.0, 235.0, 1, 1},
        {"MN003_adapt", 8000.0, 148.0, 1, 0}, {"FN007", 10000.0, 233.0, 0, 1},
        {"FP016", 10000.0, 270.0, 0, 1},
    };
    for (size_t i = 0; i < sizeof clips / sizeof clips[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/contours/%s_segdata.txt",
                 GLS_SHARED_DATA, clips[i].name);
        if (!tu_have_real(path, clips[i].name))
            continue;
        gls_contours *c = NULL;
        gls_traj *tr = NULL;
        gls_diag d;
        gls_status st = gls_contours_read(path, &c, &d);
        if (st == GLS_OK)
            st = gls_contours_to_traj(c, clips[i].fps, 0.1, &tr, NULL, &d);
        CHECK(st == GLS_OK, "%s: contours to trajectory (%s)", clips[i].name,
              st == GLS_OK ? "ok" : d.message);
        if (st != GLS_OK) {
            gls_contours_free(c);
            continue;
        }
        gls_signal_workspace *w = NULL;
        gls_signal_alloc(&w, tr->fs_hz, tr->n, NULL, &d);
        gls_signal_cycles *cy[2] = {NULL, NULL};
        double f0[2] = {NAN, NAN}, *mm = malloc(tr->n * sizeof(double));
        for (int side = 0; side < 2; side++) {
            gls_signal_cycles_alloc(&cy[side], gls_signal_max_cycles(w, tr->n));
            for (size_t k = 0; k < tr->n; k++)
                mm[k] = tr->side_m[side][k] * 1e3;
            gls_signal_cycles_find(w, mm, tr->n, cy[side], &d);
            gls_signal_cycles_f0(cy[side], &f0[side]);
        }
        const double fa = acf_f0(tr->side_m[0], tr->side_m[1], tr->n, tr->fs_hz);
        printf("  %-12s %zu frames at %.0f fps: %zu + %zu cycles, f0 left "
               "%.1f right %.1f Hz (autocorrelation %.1f Hz, README ~%.0f)\n",
               clips[i].name, tr->n, tr->fs_hz, cy[0]->n, cy[1]->n, f0[0],
               f0[1], fa, clips[i].f0_readme);
        CHECK(gls_signal_frames(w, tr->n) == 0,
              "%s: shorter than one STFT window (cycle analysis only)",
              clips[i].name);
        for (int side = 0; side < 2; side++) {
            char what[96];
            CHECK(cy[side]->n >= 1, "%s %s: %zu cycles", clips[i].name,
                  side ? "right" : "left", cy[side]->n);
            if (!clips[i].check_f0)
                continue;
            /* The README's figures come from whole-frame autocorrelation
             * lags (+-0.5 frame, +-1.5 %); the interpolated autocorrelation
             * is the sharper reference. */
            snprintf(what, sizeof what, "%s %s f0 vs the README's",
                     clips[i].name, side ? "right" : "left");
            CHECK_REL(f0[side], clips[i].f0_readme, 0.02, what);
            snprintf(what, sizeof what, "%s %s f0 vs autocorrelation",
                     clips[i].name, side ? "right" : "left");
            CHECK_REL(f0[side], fa, 0.01, what);
        }
        if (clips[i].phase) {
            double ph = NAN, sp = NAN;
            size_t pairs = 0;
            st = gls_signal_phase_difference(cy[0], cy[1], &ph, &sp, &pairs);
            printf("  %-12s left/right phase difference %+.3f cycle (%+.1f "
                   "deg; right %s), spread %.3f, %zu pairs\n", clips[i].name,
                   ph, 360.0 * ph, ph > 0 ? "lags" : "leads", sp, pairs);
            CHECK(st == GLS_OK && pairs >= 2, "%s: phase difference from %zu "
                  "cycle pairs", clips[i].name, pairs);
        }
        free(mm);
        gls_signal_cycles_free(cy[0]);
        gls_signal_cycles_free(cy[1]);
        gls_signal_free(w);
        gls_traj_free(tr);
        gls_contours_free(c);
    }
}

int main(int argc, char **argv)
{
    if (tu_real_part(argc, argv)) {
        test_egg();
        test_clips();
        return tu_finish();
    }
    test_pure_tone();
    test_shift_scale();
    test_cycles();
    test_phase_difference();
    test_octaves();
    test_unvoiced();
    test_errors();
    test_acceptance();
    return tu_finish();
}
