/* The envelope (see glissando/signal.h; docs/analysis.md): the samples
 * around each frame are folded onto the phase of the refined f0 contour
 * and the peak of the average cycle is fitted; where that fails, the
 * cycle peaks are interpolated. */
#include "analysis_impl.h"

#include <math.h>
#include <string.h>

#include "common/linsolve.h"

/* Envelope of frame k by synchronous folding. The samples within
 * +-FOLD_WINDOWS/2 analysis windows of the frame centre (fewer near the
 * ends of a voiced run, keeping the span symmetric so that a linear change
 * of amplitude cancels) are mapped to the phase of the contour (cycles,
 * mod 1): the cycles, sampled at different phases, fill one average cycle
 * densely. Its peak is fitted by least squares with a cubic in phase over
 * the stretch around the best of FOLD_BINS phase bins where the bin means
 * stay within the top 1 - FOLD_LEVEL of the cycle's range (on each side
 * separately: glottal pulses are skewed, and the cubic takes up the skew).
 * The envelope is the cubic's maximum, less the upward bias of maximising
 * a noisy curve, var(c1) / (4 |c2|). Unlike the largest sample of each
 * cycle, which noise biases upwards by about one noise standard deviation
 * at 6 samples per cycle, this is close to unbiased (docs/analysis.md).
 * Returns NaN if the fit is degenerate. */
static double fold_peak(const gls_signal_workspace *w, const double *y,
                        size_t k, size_t s0, size_t s1)
{
    enum { BINS = FOLD_BINS, MAX_OUT = FOLD_BINS / 4 };
    double bs[BINS], bn[BINS];
    const size_t c = k * w->hop_n + (w->win_n - 1) / 2;
    size_t hf = FOLD_WINDOWS * (w->win_n - 1) / 2;
    if (c - s0 < hf)
        hf = c - s0;
    if (s1 - 1 - c < hf)
        hf = s1 - 1 - c;
    const size_t a = c - hf, nspan = 2 * hf + 1;
    const double inv2pi = 1.0 / (2.0 * M_PI);
    for (unsigned b = 0; b < BINS; b++)
        bs[b] = bn[b] = 0.0;
    for (size_t j = 0; j < nspan; j++) {
        double u = w->ph_phi[a + j] * inv2pi;
        u -= floor(u);
        unsigned b = (unsigned)(u * BINS);
        if (b >= BINS)
            b = BINS - 1;
        bs[b] += y[a + j];
        bn[b] += 1.0;
    }
    unsigned best = BINS;
    double lo = INFINITY;
    for (unsigned b = 0; b < BINS; b++) {
        if (!(bn[b] > 0.0))
            continue;
        const double m = bs[b] / bn[b];
        lo = fmin(lo, m);
        if (best == BINS || m > bs[best] / bn[best])
            best = b;
    }
    if (best == BINS)
        return NAN;
    const double level = lo + FOLD_LEVEL * (bs[best] / bn[best] - lo);
    unsigned left = 1, right = 1;
    while (left < MAX_OUT) {
        const unsigned b = (best + BINS - left) % BINS;
        if (bn[b] > 0.0 && bs[b] / bn[b] < level)
            break;
        left++;
    }
    while (right < MAX_OUT) {
        const unsigned b = (best + right) % BINS;
        if (bn[b] > 0.0 && bs[b] / bn[b] < level)
            break;
        right++;
    }
    const double centre = ((double)best + 0.5) / BINS;
    const double rl = ((double)left - 0.5) / BINS;
    const double rr = ((double)right - 0.5) / BINS;
    const double reach = fmax(rl, rr); /* scales the basis */
    double A[4][4] = {{0}}, r[4] = {0}, svv = 0.0, cnt = 0.0;
    for (size_t j = 0; j < nspan; j++) {
        double u = w->ph_phi[a + j] * inv2pi - centre;
        u -= nearbyint(u);
        if (u < -rl || u > rr)
            continue;
        const double x1 = u / reach, v = y[a + j];
        const double f[4] = {1.0, x1, x1 * x1, x1 * x1 * x1};
        for (int p = 0; p < 4; p++) {
            r[p] += f[p] * v;
            for (int q = 0; q < 4; q++)
                A[p][q] += f[p] * f[q];
        }
        svv += v * v;
        cnt += 1.0;
    }
    double Acopy[4][4], rhs[4], e1[4] = {0.0, 1.0, 0.0, 0.0};
    memcpy(Acopy, A, sizeof A);
    memcpy(rhs, r, sizeof r);
    if (cnt < 6.0 || gls_linsolve_small(&A[0][0], r, 4, 1e-13) != 0 ||
        gls_linsolve_small(&Acopy[0][0], e1, 4, 1e-13) != 0)
        return NAN;
    const double c0 = r[0], c1 = r[1] / reach, c2 = r[2] / (reach * reach);
    const double c3 = r[3] / (reach * reach * reach);
    if (!(c2 < 0.0))
        return NAN;
    /* Maximum of the cubic: the root of c1 + 2 c2 u + 3 c3 u^2 nearest 0,
     * in the stable form c1 / (-c2 + sqrt(c2^2 - 3 c1 c3)). */
    const double disc = c2 * c2 - 3.0 * c3 * c1;
    if (disc < 0.0)
        return NAN;
    const double u = c1 / (-c2 + sqrt(disc));
    const double curv = c2 + 3.0 * c3 * u; /* half the second derivative */
    if (u < -rl || u > rr || !(curv < 0.0))
        return NAN;
    /* var(c1) from the residuals: s^2 (A^-1)_11, rescaled to u. */
    double rss = svv;
    for (int p = 0; p < 4; p++)
        rss -= r[p] * rhs[p];
    const double var_c1 =
        rss > 0.0 ? rss / (cnt - 4.0) * e1[1] / (reach * reach) : 0.0;
    return c0 + u * (c1 + u * (c2 + u * c3)) + var_c1 / (4.0 * curv);
}

void gls_analysis_env_fold(gls_signal_workspace *w, const double *y,
                           size_t n, size_t a, size_t b)
{
    size_t s0, s1;
    gls_analysis_run_span(w, n, a, b, &s0, &s1);
    for (size_t k = a; k <= b; k++)
        w->fr_env[k] = fold_peak(w, y, k, s0, s1);
}

/* Envelope at time t from the cycle peaks: local linear regression with
 * Hann weights over the cycles whose peaks lie within the analysis window
 * around t; with fewer than three such cycles, linear interpolation
 * between the neighbouring peaks. */
double gls_analysis_env_from_cycles(const gls_signal_workspace *w, double t,
                          size_t *cursor)
{
    const gls_signal_cycle *c = w->cyc;
    const size_t nc = w->ncyc;
    if (!nc)
        return NAN;
    const double half = 0.5 * (double)(w->win_n + 1) / w->fs_hz;
    size_t i = *cursor;
    while (i < nc && c[i].peak_s < t - half)
        i++;
    *cursor = i;
    double s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
    size_t used = 0;
    for (size_t j = i; j < nc && c[j].peak_s <= t + half; j++) {
        if (!c[j].voiced)
            continue;
        const double u = c[j].peak_s - t;
        const double wt = 0.5 * (1.0 + cos(M_PI * u / half));
        s0 += wt;
        s1 += wt * u;
        s2 += wt * u * u;
        t0 += wt * c[j].peak;
        t1 += wt * c[j].peak * u;
        used++;
    }
    const double det = s0 * s2 - s1 * s1;
    if (used >= 3 && det > 1e-12 * s0 * s2)
        return (t0 * s2 - t1 * s1) / det;
    /* Neighbouring peaks around t. */
    size_t j = 0;
    while (j < nc && c[j].peak_s < t)
        j++;
    if (j == 0)
        return c[0].peak;
    if (j == nc)
        return c[nc - 1].peak;
    const double u = (t - c[j - 1].peak_s) / (c[j].peak_s - c[j - 1].peak_s);
    return (1.0 - u) * c[j - 1].peak + u * c[j].peak;
}
