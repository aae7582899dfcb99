/* Glottal cycles (see glissando/signal.h; docs/analysis.md): rising
 * crossings of a level between the running minimum and maximum, found
 * independently of the f0 contour; their peaks, open quotients, mean f0
 * and the left/right phase difference. */
#include "analysis_impl.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <string.h>

/* Running minimum and maximum of y over a centred window of w->run_n
 * samples (clipped at the ends), by monotone deques: O(n). */
static void running_minmax(gls_signal_workspace *w, const double *y, size_t n)
{
    const size_t half = w->run_n / 2, cap = w->run_n + 1;
    size_t *dq = w->dq;
    for (int pass = 0; pass < 2; pass++) {
        double *out = pass ? w->hi : w->lo;
        const double sign = pass ? -1.0 : 1.0; /* minimum of sign * y */
        size_t head = 0, count = 0, next = 0;
        for (size_t i = 0; i < n; i++) {
            const size_t end = i + half < n ? i + half : n - 1;
            while (next <= end) {
                while (count &&
                       sign * y[dq[(head + count - 1) % cap]] >= sign * y[next])
                    count--;
                dq[(head + count) % cap] = next;
                count++;
                next++;
            }
            const size_t begin = i >= half ? i - half : 0;
            while (dq[head] < begin) {
                head = (head + 1) % cap;
                count--;
            }
            out[i] = y[dq[head]];
        }
    }
}

/* Time (samples) where d (the signal minus a threshold) crosses zero
 * upwards between samples i - 1 (d < 0) and i (d >= 0): the chord
 * between them, except at a corner. Glottal trajectories have corners
 * where the folds part (the flat closed phase meets a steep flank); a
 * chord from the last closed sample cuts the corner and opens the glottis
 * early by up to a sample. A corner shows as a slope before i - 1 much
 * smaller than after i; then the line through the first two samples of
 * the flank, i and i + 1, is extended back to zero instead. */
static double rise_time(const double *d, size_t n, size_t i)
{
    const double chord = (double)(i - 1) + d[i - 1] / (d[i - 1] - d[i]);
    if (i >= 2 && i + 1 < n) {
        const double before = d[i - 1] - d[i - 2], after = d[i + 1] - d[i];
        if (after > 0.0 && before < 0.3 * after) {
            const double t = (double)i - d[i] / after;
            if (t >= (double)(i - 1) && t <= (double)i)
                return t;
        }
    }
    return chord;
}

/* The same for a downward crossing between i (d > 0) and i + 1 (d <= 0):
 * at a corner (the flank ends in a flat closed phase after i + 1), the
 * line through i - 1 and i is extended forwards. */
static double fall_time(const double *d, size_t n, size_t i)
{
    const double chord = (double)i + d[i] / (d[i] - d[i + 1]);
    if (i >= 1 && i + 2 < n) {
        const double before = d[i] - d[i - 1], after = d[i + 2] - d[i + 1];
        if (before < 0.0 && fabs(after) < 0.3 * fabs(before)) {
            const double t = (double)i - d[i] / before;
            if (t >= (double)i && t <= (double)(i + 1))
                return t;
        }
    }
    return chord;
}

/* Measure of {t in [a, b] : y(t) > thr} (times in samples), with the
 * crossings placed by rise_time and fall_time. work holds the signal
 * minus thr over [a, b] and two samples either side. */
static double time_above(double *work, const double *y, size_t n, double a,
                         double b, double thr)
{
    if (b <= a || n < 2)
        return 0.0;
    const size_t i0 = a >= 1.0 ? (size_t)floor(a) - 1 : 0;
    size_t i1 = (size_t)ceil(b) + 1;
    if (i1 > n - 1)
        i1 = n - 1;
    const size_t m = i1 - i0 + 1;
    double *d = work;
    for (size_t j = 0; j < m; j++)
        d[j] = y[i0 + j] - thr;
    double total = 0.0;
    double open_at = d[0] > 0.0 ? (double)i0 - 1.0 : NAN; /* open since */
    for (size_t j = 1; j < m; j++) {
        if (d[j - 1] <= 0.0 && d[j] > 0.0) {
            open_at = (double)i0 + rise_time(d, m, j);
        } else if (d[j - 1] > 0.0 && d[j] <= 0.0 && !isnan(open_at)) {
            const double close_at = (double)i0 + fall_time(d, m, j - 1);
            total += fmax(0.0, fmin(close_at, b) - fmax(open_at, a));
            open_at = NAN;
        }
    }
    if (!isnan(open_at))
        total += fmax(0.0, b - fmax(open_at, a));
    return total;
}

/* Peak of a cycle around its largest sample m: a least-squares parabola
 * over the contiguous samples within the top 20 % of the cycle's range
 * when there are at least five (noise averages out); otherwise a cosine
 * through m - 1, m, m + 1 at the cycle's own frequency, which is exact
 * for a sinusoidal peak however coarse the sampling (6 samples a cycle at
 * 600 Hz and 3.7 kHz). Falls back to the sample itself. */
static void cycle_peak(const double *y, size_t n, size_t m, double trough,
                       double period_samples, double *peak, double *at)
{
    *peak = y[m];
    *at = (double)m;
    const double level = trough + 0.8 * (y[m] - trough);
    size_t a = m, b = m;
    const size_t reach = (size_t)(0.25 * period_samples) + 1;
    while (a > 0 && m - a < reach && y[a - 1] >= level)
        a--;
    while (b + 1 < n && b - m < reach && y[b + 1] >= level)
        b++;
    if (b - a + 1 >= 5) {
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0;
        for (size_t j = a; j <= b; j++) {
            const double u = (double)j - (double)m, u2 = u * u;
            s0 += 1;
            s1 += u;
            s2 += u2;
            s3 += u2 * u;
            s4 += u2 * u2;
            t0 += y[j];
            t1 += y[j] * u;
            t2 += y[j] * u2;
        }
        /* Solve [s0 s1 s2; s1 s2 s3; s2 s3 s4] [c0 c1 c2] = [t0 t1 t2]. */
        const double det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s3 * s2) +
                           s2 * (s1 * s3 - s2 * s2);
        if (fabs(det) > 0.0) {
            const double c0 = (t0 * (s2 * s4 - s3 * s3) -
                               s1 * (t1 * s4 - s3 * t2) +
                               s2 * (t1 * s3 - s2 * t2)) / det;
            const double c1 = (s0 * (t1 * s4 - t2 * s3) -
                               t0 * (s1 * s4 - s3 * s2) +
                               s2 * (s1 * t2 - t1 * s2)) / det;
            const double c2 = (s0 * (s2 * t2 - s3 * t1) -
                               s1 * (s1 * t2 - s2 * t1) +
                               t0 * (s1 * s3 - s2 * s2)) / det;
            if (c2 < 0.0) {
                const double u = -c1 / (2.0 * c2);
                if (u >= (double)a - (double)m && u <= (double)b - (double)m) {
                    *peak = c0 + c1 * u + c2 * u * u;
                    *at = (double)m + u;
                }
            }
        }
        return;
    }
    if (m == 0 || m + 1 >= n)
        return;
    const double ym = y[m - 1], y0 = y[m], yp = y[m + 1];
    const double theta = 2.0 * M_PI / period_samples; /* rad per sample */
    double pk, u;
    if (theta > 0.3 && theta < 2.5) {
        const double alpha = (y0 - 0.5 * (ym + yp)) / (1.0 - cos(theta));
        const double beta = (yp - ym) / (2.0 * sin(theta));
        if (!(alpha > 0.0))
            return;
        pk = y0 - alpha + hypot(alpha, beta);
        u = atan2(beta, alpha) / theta;
    } else {
        const double curv = ym - 2.0 * y0 + yp;
        if (!(curv < 0.0))
            return;
        u = 0.5 * (ym - yp) / curv;
        pk = y0 - 0.25 * (ym - yp) * u;
    }
    if (fabs(u) <= 1.0 && pk >= y0 && pk <= y0 + 0.5 * (y0 - trough)) {
        *peak = pk;
        *at = (double)m + u;
    }
}

/* Signal the cycles are measured on: x itself, or x minus its running
 * mean over run_n samples (remove_trend). */
const double *gls_analysis_cycle_signal(gls_signal_workspace *w, const double *x,
                                  size_t n)
{
    if (!w->p.remove_trend)
        return x;
    const size_t half = w->run_n / 2;
    /* A running sum, updated incrementally and summed afresh every 4096
     * samples so that rounding cannot drift. */
    double sum = 0.0;
    size_t a = 0, b = 0; /* window [a, b) */
    for (size_t i = 0; i < n; i++) {
        const size_t lo = i >= half ? i - half : 0;
        const size_t hi = i + half + 1 < n ? i + half + 1 : n;
        if ((i & 4095u) == 0) {
            sum = 0.0;
            for (size_t j = lo; j < hi; j++)
                sum += x[j];
            a = lo;
            b = hi;
        }
        while (b < hi)
            sum += x[b++];
        while (a < lo)
            sum -= x[a++];
        w->ybuf[i] = x[i] - sum / (double)(hi - lo);
    }
    return w->ybuf;
}

/* The cycle finder on y (already validated), into w->cyc. */
void gls_analysis_find_cycles(gls_signal_workspace *w, const double *y, size_t n)
{
    const gls_signal_options *p = &w->p;
    const double fs = w->fs_hz;
    w->ncyc = 0;
    if (n < 3)
        return;
    running_minmax(w, y, n);
    /* Reference range: 90th percentile of the running range, sampled a
     * few times a period. */
    const size_t step = w->run_n / 4 + 1;
    size_t m = 0;
    for (size_t i = 0; i < n; i += step)
        w->sortbuf[m++] = w->hi[i] - w->lo[i];
    gsl_sort(w->sortbuf, 1, m);
    const double ref = gsl_stats_quantile_from_sorted_data(w->sortbuf, 1, m,
                                                           0.9);
    const double floor_range = fmax(fmax(p->silence_ratio * ref,
                                         2.0 * p->min_amplitude), 1e-300);
    const double ol = p->open_level;
    const double rise = 0.5 + 0.5 * ol;
    /* Hysteresis: an upward crossing of the opening level counts only if
     * the signal has risen above `rise` of the range since the last one,
     * so noise on the flank cannot open the glottis twice. (A separate,
     * lower re-arming level would miss cycles whose sampled trough stays
     * above it, as at 6 samples a cycle with noise.) */
    int risen = 1;
    double last_open = -1.0; /* sample time of the previous opening */
    for (size_t i = 0; i < n; i++) {
        const double lo = w->lo[i], range = w->hi[i] - lo;
        if (!risen && y[i] >= lo + rise * range)
            risen = 1;
        if (!risen || i == 0 || range < floor_range)
            continue;
        const double d1 = y[i] - (lo + ol * range);
        const double d0 = y[i - 1] - (w->lo[i - 1] +
                                      ol * (w->hi[i - 1] - w->lo[i - 1]));
        if (!(d0 < 0.0 && d1 >= 0.0))
            continue;
        /* The chord between the samples: the opening threshold lies on
         * the flank, where (unlike at the corner of the closed phase, see
         * rise_time) a chord is the better interpolant. */
        const double t_open = (double)(i - 1) + d0 / (d0 - d1);
        risen = 0;
        if (last_open >= 0.0) {
            const double per = t_open - last_open; /* samples */
            const double f0 = fs / per;
            if (f0 >= 0.95 * p->fmin_hz && f0 <= p->fmax_hz / 0.95 &&
                w->ncyc < w->max_cyc) {
                const size_t i0 = (size_t)ceil(last_open);
                size_t i1 = (size_t)floor(t_open);
                if (i1 >= n)
                    i1 = n - 1;
                size_t im = i0;
                double tr = y[i0];
                for (size_t j = i0; j <= i1; j++) {
                    if (y[j] > y[im])
                        im = j;
                    if (y[j] < tr)
                        tr = y[j];
                }
                /* The interpolated ends belong to the cycle too. */
                tr = fmin(tr, fmin(y[i - 1], y[i0 > 0 ? i0 - 1 : 0]));
                if (y[im] - tr >= floor_range) {
                    gls_signal_cycle *c = &w->cyc[w->ncyc++];
                    double pk, at;
                    cycle_peak(y, n, im, tr, per, &pk, &at);
                    c->start_s = last_open / fs;
                    c->end_s = t_open / fs;
                    c->f0_hz = f0;
                    c->peak = pk;
                    c->peak_s = at / fs;
                    c->trough = tr;
                    const double closed =
                        isnan(p->closed_level) ? tr : p->closed_level;
                    if (pk <= closed) {
                        c->open_quotient = 0.0;
                    } else {
                        const double thr = closed + p->oq_level * (pk - closed);
                        c->open_quotient =
                            fmin(1.0, time_above(w->sortbuf, y, n, last_open,
                                                 t_open, thr) / per);
                    }
                    c->voiced = 1;
                }
            }
        }
        last_open = t_open;
    }
}

gls_status gls_signal_cycles_find(gls_signal_workspace *w, const double *x,
                                  size_t n, gls_signal_cycles *out,
                                  gls_diag *diag)
{
    if (!w || !x || !out)
        return GLS_EINVAL;
    out->n = 0;
    const gls_status st = gls_analysis_check_input(w, x, n, NULL, out, diag);
    if (st != GLS_OK)
        return st;
    gls_analysis_find_cycles(w, gls_analysis_cycle_signal(w, x, n), n);
    memcpy(out->c, w->cyc, w->ncyc * sizeof *w->cyc);
    out->n = w->ncyc;
    return GLS_OK;
}


void gls_analysis_cycles_mark_voiced(gls_signal_workspace *w, size_t K)
{
    if (!K)
        return;
    const double t0 = gls_signal_frame_time(w, 0);
    const double hop = (double)w->hop_n / w->fs_hz;
    for (size_t i = 0; i < w->ncyc; i++) {
        const double mid = 0.5 * (w->cyc[i].start_s + w->cyc[i].end_s);
        double kk = nearbyint((mid - t0) / hop);
        kk = fmin(fmax(kk, 0.0), (double)(K - 1));
        w->cyc[i].voiced = w->fr_voiced[(size_t)kk];
    }
}

/* ---- cycle summaries ------------------------------------------------- */

gls_status gls_signal_cycles_f0(const gls_signal_cycles *c, double *f0_hz)
{
    if (!c || !f0_hz)
        return GLS_EINVAL;
    double span = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < c->n; i++) {
        if (!c->c[i].voiced)
            continue;
        span += c->c[i].end_s - c->c[i].start_s;
        count++;
    }
    if (!count || !(span > 0.0))
        return GLS_ENODATA;
    *f0_hz = (double)count / span;
    return GLS_OK;
}

gls_status gls_signal_phase_difference(const gls_signal_cycles *left,
                                       const gls_signal_cycles *right,
                                       double *mean_cycles,
                                       double *spread_cycles, size_t *pairs)
{
    if (!left || !right || !mean_cycles)
        return GLS_EINVAL;
    double sc = 0.0, ss = 0.0;
    size_t count = 0, j = 0;
    for (size_t i = 0; i < left->n; i++) {
        const gls_signal_cycle *l = &left->c[i];
        if (!l->voiced)
            continue;
        const double per = l->end_s - l->start_s;
        while (j < right->n && right->c[j].start_s < l->start_s - 0.5 * per)
            j++;
        /* Nearest right opening among the right cycles' starts and ends
         * (the last cycle's end is an opening too). */
        double best = INFINITY;
        for (size_t q = j; q < right->n; q++) {
            const gls_signal_cycle *r = &right->c[q];
            if (r->start_s > l->start_s + 0.5 * per)
                break;
            if (!r->voiced)
                continue;
            const double d = r->start_s - l->start_s;
            if (fabs(d) < fabs(best))
                best = d;
        }
        if (!(fabs(best) <= 0.5 * per))
            continue;
        const double ang = 2.0 * M_PI * best / per;
        sc += cos(ang);
        ss += sin(ang);
        count++;
    }
    if (pairs)
        *pairs = count;
    if (!count)
        return GLS_ENODATA;
    *mean_cycles = atan2(ss, sc) / (2.0 * M_PI);
    if (*mean_cycles <= -0.5)
        *mean_cycles += 1.0;
    if (spread_cycles) {
        const double R = fmin(1.0, hypot(sc, ss) / (double)count);
        spread_cycles[0] =
            R > 0.0 ? sqrt(-2.0 * log(R)) / (2.0 * M_PI) : INFINITY;
    }
    return GLS_OK;
}
