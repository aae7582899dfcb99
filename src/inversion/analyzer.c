/* The standard analyzer of the inversion (see glissando/invert.h): f0 and
 * envelope at the knots from the signal module's STFT track and glottal
 * cycles, and the knot times themselves. */
#include <math.h>
#include <stdlib.h>

#include "glissando/invert.h"

struct gls_invert_analyzer {
    gls_signal_workspace *ws;
    gls_signal_track *track;
    gls_signal_cycles *cycles;
    size_t n;           /* samples */
    double fs_hz;
    size_t nframes;     /* STFT frames */
    size_t first;       /* knots before the first frame */
    size_t nk;          /* knots */
    double *knots;      /* nk knot times (s) */
};

gls_status gls_invert_analyzer_alloc(gls_invert_analyzer **out, double fs_hz,
                                     size_t n, const gls_signal_options *p,
                                     gls_diag *diag)
{
    *out = NULL;
    gls_invert_analyzer *a = calloc(1, sizeof *a);
    if (!a)
        return GLS_ENOMEM;
    a->n = n;
    a->fs_hz = fs_hz;
    /* A recording's voicing needs some motion: at least a micrometre of AC
     * rms, far below the smallest swing the model can make (about 10 um
     * at threshold) and what a camera resolves, so an exactly flat or
     * rounding-noise signal is not taken for phonation. */
    gls_signal_options sp = p ? *p : gls_signal_default_options();
    if (!(sp.min_amplitude > 0.0))
        sp.min_amplitude = 1e-6;
    /* A clip shorter than the automatic window (4 periods of fmin, 50 ms
     * at 80 Hz) is analysed with a window of 90 % of its length, and fmin
     * raised to what that window resolves (two periods), so the few
     * cycles of a short high-speed clip still give frames. */
    const double dur_s = (double)n / fs_hz;
    gls_status st = GLS_OK;
    if (!(sp.window_s > 0.0) && 4.0 / sp.fmin_hz > 0.9 * dur_s) {
        sp.window_s = 0.9 * dur_s;
        sp.fmin_hz = fmax(sp.fmin_hz, 2.05 / sp.window_s);
        if (sp.hop_s > 0.25 * sp.window_s)
            sp.hop_s = 0.25 * sp.window_s;
        if (sp.fmin_hz >= 0.9 * fmin(sp.fmax_hz, 0.45 * fs_hz)) {
            gls_diag_set(diag, "the recording (%.4f s) is too short to "
                         "analyse: a window needs two periods of the lowest "
                         "f0, and %.0f Hz is above the highest f0 analysed "
                         "(fmax_hz)",
                         dur_s, sp.fmin_hz);
            st = GLS_ENODATA;
        }
    }
    if (st == GLS_OK)
        st = gls_signal_alloc(&a->ws, fs_hz, n, &sp, diag);
    if (st == GLS_OK) {
        a->nframes = gls_signal_frames(a->ws, n);
        if (a->nframes == 0) {
            gls_diag_set(diag, "the recording (%.4f s) is shorter than one "
                         "analysis window (%.4f s): a shorter window or a "
                         "longer recording is needed", (double)n / fs_hz,
                         gls_signal_get_options(a->ws).window_s);
            st = GLS_ENODATA;
        }
    }
    if (st == GLS_OK)
        st = gls_signal_track_alloc(&a->track, a->nframes);
    if (st == GLS_OK)
        st = gls_signal_cycles_alloc(&a->cycles, gls_signal_max_cycles(a->ws, n));
    if (st == GLS_OK) {
        /* Knots at the frame spacing beyond the frames, down to half a
         * spacing from either end of the recording. */
        const double t0 = gls_signal_frame_time(a->ws, 0);
        const double t1 = gls_signal_frame_time(a->ws, a->nframes - 1);
        const double hop = a->nframes > 1
                               ? gls_signal_frame_time(a->ws, 1) - t0
                               : gls_signal_get_options(a->ws).hop_s;
        const double t_end = (double)(n - 1) / fs_hz;
        const size_t before = (size_t)floor(t0 / hop + 0.5);
        const size_t after = (size_t)floor((t_end - t1) / hop + 0.5);
        a->first = before;
        a->nk = before + a->nframes + after;
        a->knots = malloc(a->nk * sizeof *a->knots);
        if (!a->knots) {
            st = GLS_ENOMEM;
        } else {
            for (size_t k = 0; k < before; k++)
                a->knots[k] = t0 - (double)(before - k) * hop;
            for (size_t k = 0; k < a->nframes; k++)
                a->knots[before + k] = gls_signal_frame_time(a->ws, k);
            for (size_t k = 0; k < after; k++)
                a->knots[before + a->nframes + k] = t1 + (double)(k + 1) * hop;
            /* The outermost knots sit at least a few samples inside. */
            const double margin = 2.0 / fs_hz;
            for (size_t k = 0; k < a->nk; k++)
                a->knots[k] = fmin(fmax(a->knots[k], margin), t_end - margin);
            for (size_t k = 1; k < a->nk; k++)
                if (!(a->knots[k] > a->knots[k - 1]))
                    a->knots[k] = a->knots[k - 1] + 1e-6;
        }
    }
    if (st != GLS_OK) {
        gls_invert_analyzer_free(a);
        return st;
    }
    *out = a;
    return GLS_OK;
}

void gls_invert_analyzer_free(gls_invert_analyzer *a)
{
    if (!a)
        return;
    gls_signal_free(a->ws);
    gls_signal_track_free(a->track);
    gls_signal_cycles_free(a->cycles);
    free(a->knots);
    free(a);
}

const double *gls_invert_analyzer_knots(const gls_invert_analyzer *a,
                                        size_t *nk)
{
    *nk = a->nk;
    return a->knots;
}

/* Non-zero if knot k of nk lies beyond the frames, on the side of a
 * voiced outermost frame: the recording phonates there, and the knot
 * lacks only a whole cycle of its own (the edge cuts it). */
static int edge_knot_voiced(const gls_invert_analyzer *a, size_t nk, size_t k)
{
    if (nk != a->nk || a->nframes == 0)
        return 0;
    if (k < a->first)
        return a->track->voiced[0] != 0;
    if (k >= a->first + a->nframes)
        return a->track->voiced[a->nframes - 1] != 0;
    return 0;
}

/* f0 and envelope of an edge knot at t from the nearest voiced cycle: its
 * f0, and the mean peak of the cycles within one of its periods. Leaves
 * both NaN if there is no voiced cycle. */
static void nearest_cycles(const gls_signal_cycles *cy, double t,
                           double *f0_hz, double *env_m)
{
    *f0_hz = *env_m = NAN;
    double best = INFINITY, at = 0.0;
    for (size_t c = 0; c < cy->n; c++) {
        const double d = fabs(cy->c[c].peak_s - t);
        if (cy->c[c].voiced && d < best) {
            best = d;
            at = cy->c[c].peak_s;
            *f0_hz = cy->c[c].f0_hz;
        }
    }
    if (!isfinite(*f0_hz))
        return;
    double s = 0.0;
    size_t m = 0;
    for (size_t c = 0; c < cy->n; c++) {
        if (cy->c[c].voiced && fabs(cy->c[c].peak_s - at) <= 1.0 / *f0_hz) {
            s += cy->c[c].peak;
            m++;
        }
    }
    *env_m = s / (double)m; /* m >= 1: the nearest cycle itself */
}

gls_status gls_invert_analyzer_run(void *user, const double *x, size_t n,
                                   double fs_hz, size_t nframes,
                                   const double *t_s, double *f0_hz,
                                   double *env_m)
{
    gls_invert_analyzer *a = user;
    if (n > a->n || fs_hz != a->fs_hz)
        return GLS_EINVAL;
    gls_status st = gls_signal_analyze(a->ws, x, n, a->track, a->cycles, NULL);
    if (st != GLS_OK)
        return st;
    const gls_signal_cycles *cy = a->cycles;
    for (size_t k = 0; k < nframes; k++) {
        const double t = t_s[k];
        f0_hz[k] = env_m[k] = NAN;
        /* A knot on a frame takes the frame's values. */
        if (nframes == a->nk && k >= a->first && k < a->first + a->nframes) {
            const size_t f = k - a->first;
            if (a->track->voiced[f]) {
                f0_hz[k] = a->track->f0_hz[f];
                env_m[k] = a->track->env[f];
            }
            continue;
        }
        /* Beyond the frames: the cycle around t (or, before the first
         * opening and after the last, the nearest cycle within 1.5 of its
         * periods), and the mean peak of the cycles whose peaks lie within
         * a period of t. */
        double best = INFINITY;
        for (size_t c = 0; c < cy->n; c++) {
            if (!cy->c[c].voiced)
                continue;
            const double d = t < cy->c[c].start_s ? cy->c[c].start_s - t
                             : t >= cy->c[c].end_s ? t - cy->c[c].end_s
                                                   : 0.0;
            if (d < best && d <= 1.5 / cy->c[c].f0_hz) {
                best = d;
                f0_hz[k] = cy->c[c].f0_hz;
            }
        }
        double s = 0.0;
        size_t m = 0;
        for (size_t c = 0; isfinite(f0_hz[k]) && c < cy->n; c++) {
            if (cy->c[c].voiced && fabs(cy->c[c].peak_s - t) <= 1.0 / f0_hz[k]) {
                s += cy->c[c].peak;
                m++;
            }
        }
        if (m > 0)
            env_m[k] = s / (double)m;
        else if (edge_knot_voiced(a, nframes, k))
            nearest_cycles(cy, t, &f0_hz[k], &env_m[k]);
        else
            f0_hz[k] = NAN;
    }
    return GLS_OK;
}

gls_status gls_invert_analyzer_local(void *user, const double *x, size_t n,
                                     double fs_hz, size_t nframes,
                                     const double *t_s, double *f0_hz,
                                     double *env_m)
{
    gls_invert_analyzer *a = user;
    if (n > a->n || fs_hz != a->fs_hz)
        return GLS_EINVAL;
    gls_status st = gls_signal_cycles_find(a->ws, x, n, a->cycles, NULL);
    if (st != GLS_OK)
        return st;
    const gls_signal_cycles *cy = a->cycles;
    size_t c0 = 0;
    for (size_t k = 0; k < nframes; k++) {
        const double t = t_s[k];
        const double lo = k > 0 ? 0.5 * (t_s[k - 1] + t) : t - 0.5 * (t_s[1 < nframes ? 1 : 0] - t_s[0]);
        const double hi = k + 1 < nframes ? 0.5 * (t + t_s[k + 1]) : t + (t - lo);
        double len = 0.0, peak = 0.0;
        size_t m = 0;
        while (c0 < cy->n && cy->c[c0].end_s < lo - 0.05)
            c0++;
        for (size_t c = c0; c < cy->n && cy->c[c].start_s <= hi + 0.05; c++) {
            const double mid = 0.5 * (cy->c[c].start_s + cy->c[c].end_s);
            const int inside = mid >= lo && mid < hi;
            const int around = cy->c[c].start_s <= t && t < cy->c[c].end_s;
            if (inside || (m == 0 && around && !(mid >= lo && mid < hi))) {
                if (!inside && m > 0)
                    continue;
                len += cy->c[c].end_s - cy->c[c].start_s;
                peak += cy->c[c].peak;
                m++;
            }
        }
        f0_hz[k] = m ? (double)m / len : NAN;
        env_m[k] = m ? peak / (double)m : NAN;
    }
    return GLS_OK;
}

double gls_invert_analyzer_window_s(const gls_invert_analyzer *a)
{
    return gls_signal_get_options(a->ws).window_s;
}
