/* The recording's camera as the inversion estimates it (invert_impl.h):
 * its noise and its pixel, read off the trajectory, and the model's floor
 * of the open quotient that a camera's closure is compared with. The rest
 * opening's search (rest.c) and the stationary fit (stationary.c) both
 * see the model through them. */
#include <math.h>
#include <stdlib.h>

#include "inversion/invert_impl.h"

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The camera noise (m) of x (n samples): the median absolute residual
 * of a 5-point quadratic smoothing, as a Gaussian sigma; scratch holds n. */
double gls__camera_noise(const double *x, size_t n, double *scratch)
{
    if (n < 8)
        return 0.0;
    size_t m = 0;
    for (size_t i = 2; i + 2 < n; i++) {
        const double s = (-3.0 * (x[i - 2] + x[i + 2]) + 12.0 * (x[i - 1] + x[i + 1]) +
                          17.0 * x[i]) / 35.0;
        scratch[m++] = fabs(x[i] - s);
    }
    qsort(scratch, m, sizeof *scratch, cmp_double);
    return 1.4826 * scratch[m / 2] / 0.72;
}

/* The pixel of x (n samples, m): the step of the grid that every positive
 * value sits on (within 1e-6 of a step), if the values' smallest gap
 * gives one; else 0. scratch holds n. */
double gls__camera_pixel(const double *x, size_t n, double *scratch)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (x[i] > 0.0)
            scratch[m++] = x[i];
    if (m < 8)
        return 0.0;
    qsort(scratch, m, sizeof *scratch, cmp_double);
    double q = INFINITY;
    for (size_t i = 1; i < m; i++)
        if (scratch[i] - scratch[i - 1] > 1e-9 * scratch[m - 1])
            q = fmin(q, scratch[i] - scratch[i - 1]);
    if (!isfinite(q))
        return 0.0;
    for (size_t i = 0; i < m; i++)
        if (fabs(scratch[i] / q - nearbyint(scratch[i] / q)) > 1e-6 * fmax(1.0, scratch[i] / q))
            return 0.0;
    return q;
}

/* The lowest open quotient of the rest tables: the model's floor at any
 * rest opening (their pressed end; with the gap, over both openings). */
double gls__open_quotient_floor(int observable)
{
    double m = INFINITY;
    if (observable == GLS_OBSERVABLE_GAP) {
        const gls_similarity_rest2_table *t2 = gls_similarity_rest2_builtin();
        for (size_t i = 0; i < t2->n1 * t2->n2; i++)
            if (isfinite(t2->open_quotient[i]))
                m = fmin(m, t2->open_quotient[i]);
    }
    const gls_similarity_rest_table *t = gls_similarity_rest_builtin_obs(observable);
    for (size_t i = 0; i < t->n; i++)
        m = fmin(m, t->open_quotient[i]);
    return m;
}
