/* Glottal-area-waveform measures (src/analysis/measures.c) against their
 * closed-form values on raised-cosine pulse trains. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "glissando/measures.h"
#include "testutil.h"

#define FS 100000.0 /* Hz: 500 samples a 200 Hz cycle */

/* A train of raised-cosine pulses: cycle i starts at s_i, opens over
 * top_s ((1 - cos) / 2), closes over tcl_s ((1 + cos) / 2), stays at
 * gap until s_i + T_i; amplitude amp_i. The period and amplitude
 * alternate between (T[0], A[0]) and (T[1], A[1]); delay_s shifts it. */
typedef struct {
    double T[2], A[2], top_s, tcl_s, gap, delay_s;
} train;

static double pulse_at(const train *p, double t)
{
    t -= p->delay_s + 0.001; /* first opening 1 ms in */
    if (t < 0.0)
        return p->gap;
    double s = 0.0;
    for (int i = 0;; i++) {
        const double T = p->T[i & 1];
        if (t < s + T) {
            const double tau = t - s, A = p->A[i & 1];
            if (tau < p->top_s)
                return p->gap + A * 0.5 * (1.0 - cos(M_PI * tau / p->top_s));
            if (tau < p->top_s + p->tcl_s)
                return p->gap +
                       A * 0.5 * (1.0 + cos(M_PI * (tau - p->top_s) / p->tcl_s));
            return p->gap;
        }
        s += T;
    }
}

static double *make(const train *p, size_t n)
{
    double *x = malloc(n * sizeof *x);
    for (size_t k = 0; x && k < n; k++)
        x[k] = pulse_at(p, (double)k / FS);
    return x;
}

static gls_measures_result *measure(const double *a, const double *l,
                                    const double *r, size_t n)
{
    gls_measures_result *res = NULL;
    gls_diag d = {0};
    const gls_status st = gls_measures_compute(a, l, r, n, FS, NULL, &res, &d);
    CHECK(st == GLS_OK && res && res->n > 20, "measured %zu cycles (%s)",
          res ? res->n : 0, d.message);
    return res;
}

/* |got - want| <= tol, named. */
static void near(const char *what, double got, double want, double tol)
{
    CHECK(fabs(got - want) <= tol, "%s: %.6f vs closed form %.6f (tol %.2g)",
          what, got, want, tol);
}

/* Open, closing, speed, rate, asymmetry quotients, speed index, glottal
 * gap index on a pulse with a gap: opening 2 ms, closing 1.5 ms, period
 * 5 ms. With the threshold level lambda the measured ramps are the
 * (1 - theta) part above it, theta = acos(1 - 2 lambda) / pi. Tolerances:
 * one sample (10 us) of error in each instant, propagated. */
static void test_quotients(void)
{
    const train p = {{0.005, 0.005}, {1.0, 1.0}, 0.002, 0.0015, 0.25, 0};
    const size_t n = (size_t)(0.2 * FS);
    double *a = make(&p, n);
    gls_measures_result *r = measure(a, NULL, NULL, n);
    if (!r) {
        free(a);
        return;
    }
    const double lam = gls_measures_default_options().level;
    const double th = acos(1.0 - 2.0 * lam) / M_PI, h = 1.0 / FS;
    const double T = 0.005, op = p.top_s * (1 - th), cl = p.tcl_s * (1 - th);
    const double o = op + cl;
    const double *m = r->median;
    near("f0_hz", m[GLS_MEASURE_F0_HZ], 200.0, 200.0 * 2 * h / T);
    near("open_quotient", m[GLS_MEASURE_OPEN_QUOTIENT], o / T, 2 * h / T);
    near("closing_quotient", m[GLS_MEASURE_CLOSING_QUOTIENT], cl / T,
         2 * h / T);
    near("speed_quotient", m[GLS_MEASURE_SPEED_QUOTIENT], op / cl,
         op / cl * (h / op + h / cl));
    near("speed_index", m[GLS_MEASURE_SPEED_INDEX],
         (p.top_s - p.tcl_s) / (p.top_s + p.tcl_s), 2 * h / o);
    near("rate_quotient", m[GLS_MEASURE_RATE_QUOTIENT], (T - cl) / cl,
         2 * h * T / (cl * cl));
    near("asymmetry_quotient", m[GLS_MEASURE_ASYMMETRY_QUOTIENT],
         p.top_s / (p.top_s + p.tcl_s), 2 * h / o);
    near("glottal_gap_index", m[GLS_MEASURE_GLOTTAL_GAP_INDEX],
         p.gap / (p.gap + 1.0), 1e-4);
    near("jitter_percent (none)", r->jitter_percent, 0.0, 100 * 2 * h / T);
    near("shimmer_percent (none)", r->shimmer_percent, 0.0, 0.01);
    CHECK(isnan(m[GLS_MEASURE_AMPLITUDE_SYMMETRY_INDEX]) &&
              isnan(m[GLS_MEASURE_PHASE_ASYMMETRY_INDEX]),
          "no sides: left/right indices are NaN");
    /* Every cycle, not only the median, within the tolerance. */
    size_t bad = 0;
    for (size_t i = 0; i < r->n; i++)
        if (fabs(r->cycle[i].value[GLS_MEASURE_OPEN_QUOTIENT] - o / T) >
            2 * h / T)
            bad++;
    CHECK(bad == 0, "open_quotient of each of %zu cycles (%zu off)", r->n,
          bad);
    gls_measures_free(r);
    free(a);
}

/* Amplitude symmetry and phase asymmetry: the right partial area is the
 * left one times 0.6, 0.4 ms later; ASI = 0.6, PAI = 0.4 / 5. */
static void test_sides(void)
{
    train p = {{0.005, 0.005}, {1.0, 1.0}, 0.002, 0.002, 0.0, 0};
    const size_t n = (size_t)(0.2 * FS);
    double *l = make(&p, n);
    p.A[0] = p.A[1] = 0.6;
    p.delay_s = 0.0004;
    double *r = make(&p, n), *a = malloc(n * sizeof *a);
    for (size_t k = 0; k < n; k++)
        a[k] = l[k] + r[k];
    gls_measures_result *res = measure(a, l, r, n);
    if (res) {
        near("amplitude_symmetry_index",
             res->median[GLS_MEASURE_AMPLITUDE_SYMMETRY_INDEX], 0.6, 1e-4);
        near("phase_asymmetry_index",
             res->median[GLS_MEASURE_PHASE_ASYMMETRY_INDEX], 0.0004 / 0.005,
             2.0 / FS / 0.005);
    }
    gls_measures_free(res);
    free(a);
    free(l);
    free(r);
}

/* Jitter: periods alternate 5.0 / 5.2 ms (the closed phase takes the
 * difference), so every |T_i - T_(i-1)| is 0.2 ms and the local jitter
 * is 0.2 / 5.1 = 3.92 %; shimmer: amplitudes alternate 1.0 / 0.8, so
 * 0.2 / 0.9 = 22.2 %. Tolerance: 2 samples on 0.2 ms for the jitter;
 * over an odd count N of cycles the mean period or amplitude is off by
 * half the alternation / N, which moves the shimmer by up to 0.11 / N of
 * itself. A steady amplitude or period must give 0 within 2 samples. */
static void test_perturbation(void)
{
    const size_t n = (size_t)(0.25 * FS);
    train p = {{0.005, 0.0052}, {1.0, 1.0}, 0.002, 0.0015, 0.0, 0};
    double *a = make(&p, n);
    gls_measures_result *r = measure(a, NULL, NULL, n);
    if (r) {
        const double want = 100.0 * 0.0002 / 0.0051;
        near("jitter_percent (recording)", r->jitter_percent, want,
             want * (2.0 / FS / 0.0002) + 0.05);
        near("jitter_percent (median of cycles)",
             r->median[GLS_MEASURE_JITTER_PERCENT], want,
             want * (2.0 / FS / 0.0002) + 0.05);
        near("shimmer_percent with a steady amplitude", r->shimmer_percent,
             0.0, 0.01);
        near("f0 mean", r->f0_mean_hz, 0.5 * (200.0 + 1.0 / 0.0052), 0.5);
    }
    gls_measures_free(r);
    free(a);
    p.T[1] = 0.005;
    p.A[1] = 0.8;
    a = make(&p, n);
    r = measure(a, NULL, NULL, n);
    if (r) {
        const double want = 100.0 * 0.2 / 0.9;
        const double tol = want * 0.1 / 0.9 / (double)r->n + 0.01;
        near("shimmer_percent (recording)", r->shimmer_percent, want, tol);
        near("shimmer_percent (median of cycles)",
             r->median[GLS_MEASURE_SHIMMER_PERCENT], want, tol);
        near("jitter_percent with a steady period", r->jitter_percent, 0.0,
             100 * 2.0 / FS / 0.005);
    }
    gls_measures_free(r);
    free(a);
}

static void test_errors(void)
{
    double x[64] = {0};
    gls_measures_result *r = NULL;
    gls_diag d = {0};
    CHECK(gls_measures_compute(NULL, NULL, NULL, 64, FS, NULL, &r, &d) ==
              GLS_EINVAL, "NULL area refused");
    CHECK(gls_measures_compute(x, NULL, NULL, 64, 0.0, NULL, &r, &d) ==
              GLS_EINVAL, "fs 0 refused");
    gls_measures_options o = gls_measures_default_options();
    o.level = 0.7;
    CHECK(gls_measures_compute(x, NULL, NULL, 64, FS, &o, &r, &d) ==
              GLS_ERANGE, "level 0.7 refused: %s", d.message);
    x[10] = NAN;
    CHECK(gls_measures_compute(x, NULL, NULL, 64, FS, NULL, &r, &d) ==
              GLS_ERANGE && d.line == 11,
          "NaN sample refused at line %zu: %s", d.line, d.message);
    x[10] = 0.0;
    CHECK(gls_measures_compute(x, NULL, NULL, 64, FS, NULL, &r, &d) ==
              GLS_OK && r && r->n == 0 && isnan(r->median[0]) &&
              isnan(r->jitter_percent),
          "a flat signal: no cycles, NaN summaries");
    gls_measures_free(r);
    gls_measures_free(NULL);
    CHECK(gls_measures_name(GLS_MEASURE_COUNT) == NULL &&
              !strcmp(gls_measures_name(GLS_MEASURE_OPEN_QUOTIENT),
                      "open_quotient"), "names");
}

int main(void)
{
    test_quotients();
    test_sides();
    test_perturbation();
    test_errors();
    return tu_finish();
}
