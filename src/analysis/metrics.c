/* Metrics for comparing model and experiment (see glissando/signal.h):
 * correlation, sliding mean, relative RMS error, percentiles. */
#include "analysis_impl.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>

double gls_analysis_percentile(const double *x, size_t n, double pct,
                            double *work)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]))
            work[m++] = x[i];
    if (!m)
        return NAN;
    gsl_sort(work, 1, m);
    return gsl_stats_quantile_from_sorted_data(work, 1, m, pct / 100.0);
}
gls_status gls_signal_correlation(const double *a, const double *b, size_t n,
                                  double *r)
{
    if (!a || !b || !r)
        return GLS_EINVAL;
    /* Two passes over the finite pairs: the means, then the centred sums
     * (no cancellation for signals far from zero, such as areas). */
    double ma = 0.0, mb = 0.0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(a[i]) && isfinite(b[i])) {
            ma += a[i];
            mb += b[i];
            m++;
        }
    }
    if (m < 2)
        return GLS_ENODATA;
    ma /= (double)m;
    mb /= (double)m;
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(a[i]) && isfinite(b[i])) {
            sab += (a[i] - ma) * (b[i] - mb);
            saa += (a[i] - ma) * (a[i] - ma);
            sbb += (b[i] - mb) * (b[i] - mb);
        }
    }
    if (!(saa > 0.0) || !(sbb > 0.0))
        return GLS_ENODATA;
    *r = sab / sqrt(saa * sbb);
    return isfinite(*r) ? GLS_OK : GLS_ENODATA;
}

gls_status gls_signal_sliding_mean(const double *t_s, const double *x, size_t n,
                                 double window_s, double *out)
{
    if (!t_s || !x || !out || !isfinite(window_s) || window_s < 0.0)
        return GLS_EINVAL;
    for (size_t i = 1; i < n; i++)
        if (!(t_s[i] > t_s[i - 1]))
            return GLS_EINVAL;
    const double half = 0.5 * window_s;
    size_t lo = 0, hi = 0; /* window [lo, hi) */
    double sum = 0.0;
    size_t cnt = 0;
    for (size_t i = 0; i < n; i++) {
        while (hi < n && t_s[hi] <= t_s[i] + half * (1.0 + 1e-12)) {
            if (isfinite(x[hi])) {
                sum += x[hi];
                cnt++;
            }
            hi++;
        }
        while (lo < i && t_s[lo] < t_s[i] - half * (1.0 + 1e-12)) {
            if (isfinite(x[lo])) {
                sum -= x[lo];
                cnt--;
            }
            lo++;
        }
        out[i] = cnt ? sum / (double)cnt : NAN;
    }
    return GLS_OK;
}

gls_status gls_signal_rel_rms(const double *est, const double *ref, size_t n,
                              double *err)
{
    if (!est || !ref || !err)
        return GLS_EINVAL;
    double se = 0.0, sr = 0.0;
    size_t used = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(est[i]) || !isfinite(ref[i]))
            continue;
        const double d = est[i] - ref[i];
        se += d * d;
        sr += ref[i] * ref[i];
        used++;
    }
    if (!used || !(sr > 0.0))
        return GLS_ENODATA;
    *err = sqrt(se / sr);
    return GLS_OK;
}

gls_status gls_signal_percentile(const double *x, size_t n, double pct,
                                 double *work, double *out)
{
    if (!x || !work || !out)
        return GLS_EINVAL;
    if (!(pct >= 0.0 && pct <= 100.0))
        return GLS_ERANGE;
    const double v = gls_analysis_percentile(x, n, pct, work);
    if (isnan(v))
        return GLS_ENODATA;
    *out = v;
    return GLS_OK;
}

gls_status gls_signal_median(const double *x, size_t n, double *work,
                             double *out)
{
    return gls_signal_percentile(x, n, 50.0, work, out);
}
