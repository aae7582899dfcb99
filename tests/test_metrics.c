/* Metrics for comparing model and experiment (src/analysis/metrics.c):
 * correlation, sliding mean, relative RMS error and percentiles, against
 * values known in closed form. */
#include <math.h>
#include <stdio.h>

#include "glissando/signal.h"
#include "testutil.h"

static void test_metrics(void)
{
    printf("metrics:\n");
    enum { N = 200 };
    double a[N], b[N], c[N], work[N];
    for (int i = 0; i < N; i++) {
        a[i] = sin(0.1 * i);
        b[i] = 2.0 * a[i] + 1.0;
        c[i] = 3.0;
    }
    double r = 0.0;
    CHECK(gls_signal_correlation(a, b, N, &r) == GLS_OK && fabs(r - 1.0) < 1e-12,
          "correlation of affine copies %.15f", r);
    for (int i = 0; i < N; i++)
        b[i] = -a[i];
    CHECK(gls_signal_correlation(a, b, N, &r) == GLS_OK && fabs(r + 1.0) < 1e-12,
          "correlation with the negation %.15f", r);
    CHECK(gls_signal_correlation(a, c, N, &r) == GLS_ENODATA,
          "correlation with a constant: ENODATA");
    CHECK(gls_signal_correlation(a, b, 1, &r) == GLS_ENODATA,
          "correlation of one sample: ENODATA");
    CHECK(gls_signal_correlation(NULL, b, N, &r) == GLS_EINVAL,
          "correlation of NULL: EINVAL");
    double e = 0.0;
    for (int i = 0; i < N; i++)
        b[i] = 1.1 * a[i];
    CHECK(gls_signal_rel_rms(b, a, N, &e) == GLS_OK && fabs(e - 0.1) < 1e-12,
          "relative RMS error of a 10 %% gain: %.12f", e);
    b[5] = NAN;
    CHECK(gls_signal_rel_rms(b, a, N, &e) == GLS_OK && fabs(e - 0.1) < 1e-12,
          "relative RMS error skips NaN: %.12f", e);
    for (int i = 0; i < N; i++)
        c[i] = 0.0;
    CHECK(gls_signal_rel_rms(b, c, N, &e) == GLS_ENODATA,
          "relative RMS error against zero: ENODATA");
    double v[7] = {5, NAN, 1, 4, 2, NAN, 3}, med = 0.0, p = 0.0;
    CHECK(gls_signal_median(v, 7, work, &med) == GLS_OK && med == 3.0,
          "median of 1..5 with NaNs: %g", med);
    CHECK(gls_signal_percentile(v, 7, 75.0, work, &p) == GLS_OK && p == 4.0,
          "75th percentile: %g", p);
    CHECK(gls_signal_percentile(v, 7, 100.0, work, &p) == GLS_OK && p == 5.0,
          "100th percentile: %g", p);
    CHECK(v[0] == 5.0 && isnan(v[1]), "percentile leaves its input alone");
    CHECK(gls_signal_percentile(v, 7, 101.0, work, &p) == GLS_ERANGE,
          "percentile 101: ERANGE");
    double nan2[2] = {NAN, NAN};
    CHECK(gls_signal_median(nan2, 2, work, &p) == GLS_ENODATA,
          "median of NaNs: ENODATA");
}

/* The sliding mean (Ps, seed Fig. 5c) and the NaN-skipping correlation. */
static void test_sliding_mean(void)
{
    /* Sliding mean of a line is the line away from the ends; of a
     * constant, the constant everywhere; NaN is skipped. */
    double t[101], x[101], m[101];
    for (int i = 0; i < 101; i++) {
        t[i] = 0.001 * i;
        x[i] = 3.0 + 2.0 * t[i];
    }
    x[50] = NAN;
    CHECK(gls_signal_sliding_mean(t, x, 101, 0.010, m) == GLS_OK, "sliding mean");
    CHECK(fabs(m[30] - x[30]) < 1e-12 && fabs(m[50] - (3.0 + 2.0 * 0.05)) < 1e-12,
          "sliding mean of a line: %.12g at 30, %.12g at the NaN", m[30], m[50]);
    CHECK(fabs(m[0] - (3.0 + 2.0 * 0.0025)) < 1e-12,
          "sliding mean shrinks at the start: %.12g", m[0]);
    t[3] = t[2];
    CHECK(gls_signal_sliding_mean(t, x, 101, 0.01, m) == GLS_EINVAL,
          "sliding mean refuses non-increasing times");
    /* (+1, -1 and a constant: test_metrics.) */
    double r = 0.0;
    /* A NaN pair is skipped, not propagated: (1,2),(3,6),(4,8),(5,10). */
    double an[5] = {1, 2, 3, 4, 5}, bn[5] = {2, NAN, 6, 8, 10};
    CHECK(gls_signal_correlation(an, bn, 5, &r) == GLS_OK && fabs(r - 1.0) < 1e-12,
          "correlation skips the NaN pair: %.15g", r);
}

int main(void)
{
    test_metrics();
    test_sliding_mean();
    return tu_finish();
}
