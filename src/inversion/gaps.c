/* Onsets, offsets and gaps of phonation (see
 * invert_impl.h and docs/inversion.md, "Gaps"): knots where the recording
 * does not vibrate are found from its own swing, flagged, left out of the
 * fit, and inside the recording given a pressure below the phonation
 * threshold, so that the model stops there and restarts after; the
 * steps do not reach across them. */
#include <math.h>
#include <stdlib.h>

#include "inversion/invert_impl.h"

/* A knot is silent when the recording's swing (maximum - minimum) within
 * SILENT_HALF_PERIODS of a period of it is below SILENT_FRAC of the
 * median swing over the voiced knots: a quarter of the typical swing is
 * well above a camera's noise (0.01-0.03 mm against swings of 0.5-0.8
 * mm) and below the decaying or growing cycles around a gap, which the
 * model makes too and which are fitted. */
#define SILENT_FRAC 0.25
#define SILENT_HALF_PERIODS 0.6
/* The pressure of a silent knot inside the recording, as a fraction of
 * the similarity table's lowest (the phonation threshold, about 2.4 cm
 * H2O at Q = 1): below it the model's oscillation dies out. */
#define SILENT_P_FRAC 0.3

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The swing of the recording around knot k, f0_hz its f0. */
static double swing_at(const gls_invert_work *w, size_t k, double f0_hz)
{
    const gls_invert_input *in = w->in;
    const long c = lround(in->t_s[k] * in->fs_hz);
    const long hw = lround(SILENT_HALF_PERIODS / f0_hz * in->fs_hz) + 1;
    double lo = INFINITY, hi = -INFINITY;
    for (long i = c - hw; i <= c + hw; i++) {
        if (i < 0 || i >= (long)in->n)
            continue;
        lo = fmin(lo, in->x_m[i]);
        hi = fmax(hi, in->x_m[i]);
    }
    return hi > lo ? hi - lo : 0.0;
}

size_t gls__invert_find_silence(gls_invert_work *w)
{
    const size_t nk = w->nk;
    double *sw = w->scratch, *sorted = w->scratch + nk; /* free before the run */
    size_t m = 0;
    double f_last = NAN;
    /* Each knot at its own f0, or the nearest voiced knot's before it (the
     * first voiced one's at the start). */
    for (size_t k = 0; k < nk && !isfinite(f_last); k++)
        if (isfinite(w->f0_exp[k]) && w->f0_exp[k] > 0.0)
            f_last = w->f0_exp[k];
    if (!isfinite(f_last))
        return 0;
    for (size_t k = 0; k < nk; k++) {
        if (isfinite(w->f0_exp[k]) && w->f0_exp[k] > 0.0)
            f_last = w->f0_exp[k];
        sw[k] = swing_at(w, k, f_last);
        if (!(w->flags[k] & GLS_FRAME_UNVOICED))
            sorted[m++] = sw[k];
        w->silent[k] = 0;
    }
    if (m == 0)
        return 0;
    qsort(sorted, m, sizeof *sorted, cmp_double);
    const double bar = SILENT_FRAC * sorted[m / 2];
    size_t usable = 0;
    for (size_t k = 0; k < nk; k++) {
        if (sw[k] < bar) {
            w->flags[k] |= GLS_FRAME_UNVOICED;
            w->usable[k] = 0;
        }
        usable += (size_t)w->usable[k];
    }
    /* Inside the recording (a usable knot on either side), a run of
     * knots without phonation is a gap: the model is to stop there. */
    size_t first = nk, last = 0;
    for (size_t k = 0; k < nk; k++)
        if (w->usable[k]) {
            first = k < first ? k : first;
            last = k;
        }
    /* 1: Q still to be set from the neighbours (then 2, its own). */
    for (size_t k = first; k < last && first < nk; k++)
        w->silent[k] = !w->usable[k] && (w->flags[k] & GLS_FRAME_UNVOICED) != 0;
    return usable;
}

void gls__invert_silence_fill(gls_invert_work *w)
{
    const double p = SILENT_P_FRAC * gls_similarity_p_min_pa(w->sim);
    for (size_t k = 0; k < w->nk; k++)
        if (w->silent[k])
            w->ps[k] = w->q[k] * p;
}

int gls__invert_gap_between(const gls_invert_work *w, size_t a, size_t b)
{
    for (size_t k = a + 1; k < b && k < w->nk; k++)
        if (w->silent[k])
            return 1;
    return 0;
}
