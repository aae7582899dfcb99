/* Glottal-area-waveform measures (include/glissando/measures.h); the
 * definitions and their sources: docs/measures.md. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/measures.h"

/* The measures' names are their columns' (glissando/columns.h), matched
 * by the list's identifiers. */
static const gls_column_id measure_columns[GLS_MEASURE_COUNT] = {
#define GLS_MEASURE_COLUMN_(e, name) [GLS_MEASURE_##e] = GLS_COLUMN_##e,
    GLS_MEASURES_LIST(GLS_MEASURE_COLUMN_)
#undef GLS_MEASURE_COLUMN_
};

const char *gls_measures_name(gls_measure m)
{
    return (unsigned)m < GLS_MEASURE_COUNT ? gls_column_name(measure_columns[m])
                                           : NULL;
}

gls_measures_options gls_measures_default_options(void)
{
    gls_measures_options o;
    o.level = 0.05;
    o.signal = gls_signal_default_options();
    o.signal.closed_level = NAN;
    return o;
}

void gls_measures_free(gls_measures_result *r)
{
    free(r);
}

/* The largest sample of x in [i0, i1] (clamped to n) and its time and
 * value refined by the parabola through it and its neighbours (exact for
 * a parabolic top; within a fraction of a sample otherwise). */
static void refined_max(const double *x, size_t n, double fs_hz, long i0,
                        long i1, double *t_s, double *v)
{
    if (i0 < 0)
        i0 = 0;
    if (i1 > (long)n - 1)
        i1 = (long)n - 1;
    long im = i0;
    for (long i = i0 + 1; i <= i1; i++)
        if (x[i] > x[im])
            im = i;
    double d = 0.0, top = x[im];
    if (im > 0 && im < (long)n - 1) {
        const double a = x[im - 1], b = x[im], c = x[im + 1];
        const double den = a - 2.0 * b + c;
        if (den < 0.0) {
            d = 0.5 * (a - c) / den;
            top = b - 0.25 * (a - c) * d;
        }
    }
    *t_s = ((double)im + d) / fs_hz;
    *v = top;
}

/* Time (s) of the last crossing of level before sample ip going back at
 * most `span` samples, interpolated; NaN if the signal stays above. */
static double crossing_before(const double *a, long ip, long span,
                              double level, double fs_hz)
{
    for (long k = ip - 1; k >= 0 && k >= ip - span; k--)
        if (a[k] <= level) {
            const double f = (level - a[k]) / (a[k + 1] - a[k]);
            return ((double)k + f) / fs_hz;
        }
    return NAN;
}

/* Time (s) of the first crossing of level after sample ip. */
static double crossing_after(const double *a, size_t n, long ip, long span,
                             double level, double fs_hz)
{
    for (long k = ip + 1; k < (long)n && k <= ip + span; k++)
        if (a[k] <= level) {
            const double f = (a[k - 1] - level) / (a[k - 1] - a[k]);
            return ((double)(k - 1) + f) / fs_hz;
        }
    return NAN;
}

typedef struct {
    const double *area, *left, *right;
    size_t n;
    double fs_hz, level;
} gaw;

/* The instants of one detected cycle: opening, peak and closing (s; NaN
 * where the area does not cross the level within a period) and the
 * peak and trough values. */
typedef struct {
    double to, tp, tc, peak, trough;
} instants;

static instants cycle_instants(const gaw *g, const gls_signal_cycle *c)
{
    const double fs = g->fs_hz, T = c->end_s - c->start_s;
    const long span = (long)ceil(T * fs);
    instants s;
    refined_max(g->area, g->n, fs, (long)floor(c->start_s * fs),
                (long)ceil(c->end_s * fs), &s.tp, &s.peak);
    s.trough = c->trough;
    const double lev = s.trough + g->level * (s.peak - s.trough);
    const long ip = (long)floor(s.tp * fs + 0.5);
    s.to = crossing_before(g->area, ip, span, lev, fs);
    s.tc = crossing_after(g->area, g->n, ip, span, lev, fs);
    return s;
}

/* The per-cycle measures of a cycle with instants s and period T (s). */
static void cycle_measures(const gaw *g, const instants *s, double T,
                           double t_fallback_s, gls_measures_cycle *out)
{
    double *v = out->value;
    for (size_t m = 0; m < GLS_MEASURE_COUNT; m++)
        v[m] = NAN;
    const double fs = g->fs_hz, to = s->to, tc = s->tc, tp = s->tp;
    out->t_start_s = isfinite(to) ? to : t_fallback_s;
    out->t_end_s = out->t_start_s + T;
    v[GLS_MEASURE_F0_HZ] = 1.0 / T;
    v[GLS_MEASURE_GLOTTAL_GAP_INDEX] =
        s->peak > 0.0 ? s->trough / s->peak : NAN;
    if (isfinite(to) && isfinite(tc) && tc - to <= T) {
        const double top = tp - to, tcl = tc - tp, topen = tc - to;
        v[GLS_MEASURE_OPEN_QUOTIENT] = topen / T;
        v[GLS_MEASURE_CLOSING_QUOTIENT] = tcl / T;
        v[GLS_MEASURE_SPEED_QUOTIENT] = top / tcl;
        v[GLS_MEASURE_SPEED_INDEX] = (top - tcl) / topen;
        v[GLS_MEASURE_RATE_QUOTIENT] = (T - tcl) / tcl;
        v[GLS_MEASURE_ASYMMETRY_QUOTIENT] = top / topen;
    } else if (!isfinite(tc) && !isfinite(to)) {
        v[GLS_MEASURE_OPEN_QUOTIENT] = 1.0; /* never closes */
    }
    if (g->left && g->right) {
        /* Each side's maximum within one period from the opening. */
        const long s0 = (long)floor(out->t_start_s * fs);
        const long span = (long)ceil(T * fs);
        double tl, al, tr, ar;
        refined_max(g->left, g->n, fs, s0, s0 + span, &tl, &al);
        refined_max(g->right, g->n, fs, s0, s0 + span, &tr, &ar);
        const double hi = fmax(al, ar), lo = fmin(al, ar);
        if (hi > 0.0)
            v[GLS_MEASURE_AMPLITUDE_SYMMETRY_INDEX] = lo / hi;
        v[GLS_MEASURE_PHASE_ASYMMETRY_INDEX] = fabs(tl - tr) / T;
    }
}

/* Instants and measures of every detected cycle into r; A[i] is cycle
 * i's amplitude (peak - trough). The period is from this opening instant
 * to the next cycle's (as OpenHSV: both at the same fraction of their
 * own cycle's range, so an amplitude alternation moves neither); where
 * the next cycle is not adjacent or an opening is not found, the
 * detector's period (rising crossings at 25 %) stands in. */
static void all_cycles(const gaw *g, const gls_signal_cycles *cy,
                       gls_measures_result *r, double *A)
{
    instants next = {NAN, NAN, NAN, NAN, NAN};
    if (cy->n)
        next = cycle_instants(g, &cy->c[0]);
    for (size_t i = 0; i < cy->n; i++) {
        const gls_signal_cycle *c = &cy->c[i];
        const instants s = next;
        double T = c->end_s - c->start_s;
        if (i + 1 < cy->n) {
            next = cycle_instants(g, &cy->c[i + 1]);
            const int adjacent =
                fabs(cy->c[i + 1].start_s - c->end_s) < 0.5 / g->fs_hz;
            if (adjacent && isfinite(s.to) && isfinite(next.to) &&
                next.to > s.to)
                T = next.to - s.to;
        }
        A[i] = s.peak - s.trough;
        cycle_measures(g, &s, T, c->start_s, &r->cycle[i]);
    }
}

/* The pairs on either side of a pair over which a glide's steady change of
 * the period is averaged (jitter_trend_percent). */
#define JITTER_TREND_HALF 4

/* The trend's share of jitter and the jitter about it (see
 * gls_measures_result) from the period differences d (np of them, of
 * consecutive pairs), mean period meanT. */
static void jitter_trend(gls_measures_result *r, const double *d, size_t np, double meanT)
{
    r->jitter_trend_percent = r->jitter_detrended_percent = NAN;
    if (np < 2 * JITTER_TREND_HALF + 1)
        return;
    double st = 0.0, sd = 0.0;
    for (size_t i = 0; i < np; i++) {
        const size_t a = i > JITTER_TREND_HALF ? i - JITTER_TREND_HALF : 0;
        const size_t b = i + JITTER_TREND_HALF < np ? i + JITTER_TREND_HALF : np - 1;
        double m = 0.0;
        for (size_t j = a; j <= b; j++)
            m += d[j];
        m /= (double)(b - a + 1);
        st += fabs(m);
        sd += fabs(d[i] - m);
    }
    r->jitter_trend_percent = 100.0 * st / (double)np / meanT;
    r->jitter_detrended_percent = 100.0 * sd / (double)np / meanT;
}

/* Fills the jitter, shimmer and f0 statistics of r from the periods T and
 * amplitudes A of its cycles (work: room for r->n doubles). */
static void perturbation(gls_measures_result *r, const double *A,
                         double fs_hz, double *work)
{
    double sumT = 0.0, sumA = 0.0, sf = 0.0, sf2 = 0.0;
    double dT = 0.0, dA = 0.0;
    size_t pairs = 0;
    r->f0_min_hz = INFINITY;
    r->f0_max_hz = -INFINITY;
    for (size_t i = 0; i < r->n; i++) {
        const gls_measures_cycle *c = &r->cycle[i];
        const double T = c->t_end_s - c->t_start_s;
        const double f = c->value[GLS_MEASURE_F0_HZ];
        sumT += T;
        sumA += A[i];
        sf += f;
        sf2 += f * f;
        r->f0_min_hz = fmin(r->f0_min_hz, f);
        r->f0_max_hz = fmax(r->f0_max_hz, f);
    }
    const double n = (double)r->n;
    const double meanT = sumT / n, meanA = sumA / n;
    r->f0_mean_hz = sf / n;
    r->f0_sd_hz = r->n > 1 ? sqrt(fmax(0.0, (sf2 - sf * sf / n) / (n - 1.0)))
                           : NAN;
    for (size_t i = 1; i < r->n; i++) {
        gls_measures_cycle *c = &r->cycle[i];
        const gls_measures_cycle *p = &r->cycle[i - 1];
        /* Consecutive only: a cycle left out by the detector, or a
         * stand-in period, breaks the run (the cycles do not abut). */
        const double T = c->t_end_s - c->t_start_s;
        const double Tp = p->t_end_s - p->t_start_s;
        if (fabs(c->t_start_s - p->t_end_s) > 0.5 / fs_hz)
            continue;
        c->value[GLS_MEASURE_JITTER_PERCENT] = 100.0 * fabs(T - Tp) / meanT;
        c->value[GLS_MEASURE_SHIMMER_PERCENT] =
            meanA > 0.0 ? 100.0 * fabs(A[i] - A[i - 1]) / meanA : NAN;
        dT += fabs(T - Tp);
        dA += fabs(A[i] - A[i - 1]);
        work[pairs++] = T - Tp;
    }
    /* A run broken by a left-out cycle counts as one: the trend spans it. */
    jitter_trend(r, work, pairs, meanT);
    r->jitter_percent = pairs ? 100.0 * dT / (double)pairs / meanT : NAN;
    r->shimmer_percent =
        pairs && meanA > 0.0 ? 100.0 * dA / (double)pairs / meanA : NAN;
    for (size_t i = 0; i < r->n; i++)
        work[i] = r->cycle[i].t_end_s - r->cycle[i].t_start_s;
    double medT;
    r->samples_per_cycle = gls_signal_median(work, r->n, work + r->n, &medT) == GLS_OK
                               ? fs_hz * medT : NAN;
    for (size_t m = 0; m < GLS_MEASURE_COUNT; m++) {
        for (size_t i = 0; i < r->n; i++)
            work[i] = r->cycle[i].value[m];
        if (gls_signal_median(work, r->n, work + r->n, &r->median[m]) !=
            GLS_OK)
            r->median[m] = NAN;
    }
}

static gls_status check_inputs(const double *area, const double *left,
                               const double *right, size_t n, double fs_hz,
                               const gls_measures_options *o, gls_diag *diag)
{
    if (!(o->level >= 0.0 && o->level < 0.5)) {
        gls_diag_set(diag, "level %g must be in [0, 0.5)", o->level);
        return GLS_ERANGE;
    }
    const double *sig[3] = {area, left, right};
    static const char *const what[3] = {"area", "left", "right"};
    for (int s = 0; s < 3; s++)
        for (size_t k = 0; sig[s] && k < n; k++)
            if (!isfinite(sig[s][k])) {
                if (diag)
                    diag->line = k + 1;
                gls_diag_set(diag, "%s sample %zu (%.3g s) is not finite",
                             what[s], k + 1, (double)k / fs_hz);
                return GLS_ERANGE;
            }
    return GLS_OK;
}

gls_status gls_measures_compute(const double *area, const double *left,
                                const double *right, size_t n, double fs_hz,
                                const gls_measures_options *o,
                                gls_measures_result **out, gls_diag *diag)
{
    if (!area || !out || !(fs_hz > 0.0))
        return GLS_EINVAL;
    *out = NULL;
    const gls_measures_options d = gls_measures_default_options();
    if (!o)
        o = &d;
    gls_status st = check_inputs(area, left, right, n, fs_hz, o, diag);
    if (st != GLS_OK)
        return st;
    gls_signal_workspace *w = NULL;
    gls_signal_cycles *cy = NULL;
    st = gls_signal_alloc(&w, fs_hz, n, &o->signal, diag);
    if (st == GLS_OK)
        st = gls_signal_cycles_alloc(&cy, gls_signal_max_cycles(w, n));
    if (st == GLS_OK)
        st = gls_signal_cycles_find(w, area, n, cy, diag);
    gls_measures_result *r = NULL;
    double *work = NULL;
    if (st == GLS_OK) {
        const size_t k = cy->n;
        r = malloc(sizeof *r + (k ? k : 1) * sizeof(gls_measures_cycle));
        work = malloc((3 * k + 1) * sizeof(double));
        if (!r || !work)
            st = GLS_ENOMEM;
    }
    if (st == GLS_OK) {
        memset(r, 0, sizeof *r);
        r->cycle = (gls_measures_cycle *)(r + 1);
        r->n = cy->n;
        const gaw g = {area, left, right, n, fs_hz, o->level};
        double *A = work + 2 * r->n;
        all_cycles(&g, cy, r, A);
        for (size_t m = 0; m < GLS_MEASURE_COUNT; m++)
            r->median[m] = NAN;
        r->jitter_percent = r->shimmer_percent = NAN;
        r->f0_mean_hz = r->f0_sd_hz = r->f0_min_hz = r->f0_max_hz = NAN;
        r->jitter_trend_percent = r->jitter_detrended_percent = r->samples_per_cycle = NAN;
        if (r->n)
            perturbation(r, A, fs_hz, work);
        *out = r;
        r = NULL;
    }
    free(work);
    free(r);
    gls_signal_cycles_free(cy);
    gls_signal_free(w);
    return st;
}
