/* The 95 % intervals of Q(t), Ps(t) (and q_asym(t), the right side's Q
 * on two sides) and the calibration's leverage on
 * Ps (see invert_impl.h and docs/inversion.md,
 * "Uncertainty"). */
#include <math.h>
#include <stdlib.h>

#include "inversion/invert_impl.h"

/* The two-sided 95 % point of the normal distribution. */
#define Z95 1.959964

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The 95 % interval of a positive value x whose logarithm has variance
 * var, into *lo, *hi (left as they are if var is not a variance). */
static void log_interval(double x, double var, double *lo, double *hi)
{
    if (!(isfinite(var) && var >= 0.0))
        return;
    const double h = Z95 * sqrt(var);
    *lo = x * exp(-h);
    *hi = x * exp(h);
}

void gls__invert_intervals(gls_invert_work *w, gls_invert_result *res)
{
    double *lever = w->scratch; /* free after the run */
    size_t m = 0;
    for (size_t k = 0; k < w->nk; k++) {
        res->q_lo[k] = res->q_hi[k] = res->ps_lo_pa[k] = res->ps_hi_pa[k] = NAN;
        if (w->two_sided)
            res->q_asym_lo[k] = res->q_asym_hi[k] = res->q_right_lo[k] =
                res->q_right_hi[k] = NAN;
        if (!w->usable[k])
            continue;
        /* Intervals in the logarithm (Q and Ps are positive, their steps
         * relative), so they are asymmetric about the estimate. */
        log_interval(w->q[k], w->q_var[k], &res->q_lo[k], &res->q_hi[k]);
        log_interval(w->ps[k], w->ps_var[k], &res->ps_lo_pa[k], &res->ps_hi_pa[k]);
        if (w->two_sided) {
            /* q_asym from its own step; the right side's Q = Q q_asym
             * from the phase step's with q_asym's share (fast.c). */
            log_interval(w->qa[k], w->qa_var[k], &res->q_asym_lo[k], &res->q_asym_hi[k]);
            log_interval(w->q[k] * w->qa[k], w->qr_var[k], &res->q_right_lo[k],
                         &res->q_right_hi[k]);
        }
        /* A calibration c (mm per px) scales every amplitude: p = H^-1(env)
         * moves by 1 / (d ln H / d ln p) per ln c, Q = f0 / F(p) by minus
         * d ln F / d ln p of that, so Ps = Q p by (1 - d ln F / d ln p) /
         * (d ln H / d ln p). */
        const double p = w->ps[k] / w->q[k];
        const double sh = gls_similarity_dlnh_dlnp(w->sim, p);
        const double f1 = gls_similarity_f0_hz(w->sim, p * 1.01);
        const double f2 = gls_similarity_f0_hz(w->sim, p / 1.01);
        const double sf = (log(f1) - log(f2)) / (2.0 * log(1.01));
        if (sh > 0.0)
            lever[m++] = (1.0 - sf) / sh;
    }
    /* A method that gives no variances (the paper method) has no
     * intervals: the columns are left out, not written as nan. */
    size_t given = 0;
    for (size_t k = 0; k < w->nk; k++)
        given += isfinite(res->q_lo[k]) || isfinite(res->ps_lo_pa[k]);
    if (given == 0) {
        res->q_lo = res->q_hi = res->ps_lo_pa = res->ps_hi_pa = NULL;
        res->q_asym_lo = res->q_asym_hi = res->q_right_lo = res->q_right_hi = NULL;
    }
    if (m > 0) {
        qsort(lever, m, sizeof *lever, cmp_double);
        res->d_ln_ps_d_ln_mm_per_px = m % 2 ? lever[m / 2]
                                            : 0.5 * (lever[m / 2 - 1] + lever[m / 2]);
    } else {
        res->d_ln_ps_d_ln_mm_per_px = NAN;
    }
}
