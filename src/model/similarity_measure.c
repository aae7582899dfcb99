/* The similarity law's measurements: one steady state of the model at
 * Q = 1 and a constant pressure, by integrating until the cycle settles
 * (see glissando/similarity.h). */
#include "glissando/similarity.h"

#include <math.h>

#include "glissando/rk4.h"
#include "glissando/schedule.h"

/* An observable's signal s, with xi = max(0, a01/(2l) + s) =
 * gls_model_edge_m(p, s): s = x1 for the lower edge, and s = min(x1,
 * x2 + (a02 - a01) / (2l)) for the gap. */
typedef struct {
    int gap;
    double x2_shift_m; /* (a02 - a01) / (2l) */
} obs_signal;

static double obs_value(const obs_signal *o, const double *y)
{
    return o->gap ? fmin(y[GLS_STATE_X1], y[GLS_STATE_X2] + o->x2_shift_m)
                  : y[GLS_STATE_X1];
}

/* What a window measures of one observable. */
typedef struct {
    double max_s, min_s;        /* interpolated extremes of s (m) */
    unsigned long open_steps;   /* steps with xi above the open level ... */
    unsigned long open_at_last; /* ... counted up to the last crossing */
    double s_m2, s_m1;          /* the last two samples of s */
} channel_stats;

/* One window of a steady-state measurement: the frequency comes from the
 * crossings of x1 (smooth, one upward crossing of its mid level a cycle),
 * the rest from each observable measured (channel 0: the one whose peak
 * decides when the state is steady). */
#define MAX_CHANNELS 2
typedef struct {
    double first, last; /* first and last upward crossing times (s) */
    int crossings;
    double max_x1, min_x1; /* interpolated extremes of x1 (m) */
    channel_stats ch[MAX_CHANNELS];
} window_stats;

/* A measurement: the observables (channel 0 first) and their open levels
 * (s above open_s[c] is open). */
typedef struct {
    int n;
    obs_signal sig[MAX_CHANNELS];
    double open_s[MAX_CHANNELS];
} channels;

/* The extremum of the parabola through three samples (m2, m1, x) that
 * bracket one, into *mx (a maximum) or *mn (a minimum). */
static void extreme_update(double m2, double m1, double x, double *mx, double *mn)
{
    const double curv = 2.0 * m1 - m2 - x;
    if (m1 >= m2 && m1 > x && curv > 0.0) {
        const double d = x - m2;
        *mx = fmax(*mx, m1 + d * d / (8.0 * curv));
    }
    if (m1 <= m2 && m1 < x && curv < 0.0) {
        const double d = x - m2;
        *mn = fmin(*mn, m1 + d * d / (8.0 * curv));
    }
}

static void window_start(const channels *c, const double *y, window_stats *cur)
{
    cur->first = cur->last = -1.0;
    cur->crossings = 0;
    cur->max_x1 = -INFINITY;
    cur->min_x1 = INFINITY;
    for (int i = 0; i < c->n; i++) {
        channel_stats *h = &cur->ch[i];
        h->max_s = -INFINITY;
        h->min_s = INFINITY;
        h->open_steps = h->open_at_last = 0;
        h->s_m2 = h->s_m1 = obs_value(&c->sig[i], y);
    }
}

/* One step's sample y (k-th of the window) into every channel. */
static void channels_sample(const channels *c, const double *y, unsigned long k,
                            window_stats *cur)
{
    for (int i = 0; i < c->n; i++) {
        channel_stats *h = &cur->ch[i];
        const double s = obs_value(&c->sig[i], y);
        if (k >= 2)
            extreme_update(h->s_m2, h->s_m1, s, &h->max_s, &h->min_s);
        if (cur->first >= 0.0 && s > c->open_s[i])
            h->open_steps++;
        h->s_m2 = h->s_m1;
        h->s_m1 = s;
    }
}

/* Integrates one window of n steps of h_s into cur: x1's upward crossings
 * of level (counted from window w > 0 on), the extremes, and each
 * channel's open steps after the first crossing. Returns the integrator's
 * status. */
static gls_status window_scan(gls_rk4 *r, const channels *c, unsigned long n,
                              double h_s, unsigned long w, double level,
                              window_stats *cur)
{
    window_start(c, gls_rk4_state(r), cur);
    double x_m2 = gls_rk4_state(r)[0], x_m1 = x_m2;
    for (unsigned long k = 0; k < n; k++) {
        const gls_status rc = gls_rk4_advance(r, 1);
        if (rc != GLS_OK)
            return rc;
        const double *y = gls_rk4_state(r);
        const double x = y[0];
        const double t = gls_rk4_time(r);
        if (k >= 2)
            extreme_update(x_m2, x_m1, x, &cur->max_x1, &cur->min_x1);
        channels_sample(c, y, k, cur);
        if (w > 0 && x_m1 < level && x >= level) {
            const double tc = t - h_s + h_s * (level - x_m1) / (x - x_m1);
            if (cur->first < 0.0)
                cur->first = tc;
            cur->last = tc;
            cur->crossings++;
            for (int i = 0; i < c->n; i++)
                cur->ch[i].open_at_last = cur->ch[i].open_steps;
        }
        x_m2 = x_m1;
        x_m1 = x;
    }
    return GLS_OK;
}

/* The steady state of every channel from the window cur at frequency f. */
static void channels_out(const gls_model_params *p, const channels *c,
                         const window_stats *cur, double f, double h_s,
                         gls_similarity_point *out)
{
    for (int i = 0; i < c->n; i++) {
        const channel_stats *h = &cur->ch[i];
        out[i].f0_hz = f;
        out[i].peak_m = gls_model_edge_m(p, h->max_s);
        out[i].min_m = gls_model_edge_m(p, h->min_s);
        out[i].open_quotient =
            fmin(1.0, (double)h->open_at_last * h_s / (cur->last - cur->first));
    }
}

/* Windows of 20 cycles of the standard model's ~130 Hz, until channel 0's
 * peak of xi and f0 settle (rel_tol relative between windows) or max_s
 * pass. Writes out[c] for every channel c. */
static gls_status settle(gls_rk4 *r, const gls_model_params *p, channels *c,
                         double h_s, double max_s, double rel_tol,
                         gls_similarity_point *out)
{
    const unsigned long steps_per_window = (unsigned long)(0.15 / h_s);
    const unsigned long max_windows = (unsigned long)(max_s / 0.15) + 1;
    double level = 0.0;
    /* Open: xi above GLS_SIMILARITY_OQ_LEVEL of the last window's peak (in
     * steady state, the peak). */
    for (int i = 0; i < c->n; i++)
        c->open_s[i] = INFINITY;
    const double rest_xi = 0.5 * p->a01_m2 / p->l_m;
    window_stats prev = {0}, cur;
    double f_prev = 0.0;
    for (unsigned long w = 0; w < max_windows; w++) {
        const gls_status rc = window_scan(r, c, steps_per_window, h_s, w, level, &cur);
        if (rc != GLS_OK)
            return rc;
        const double swing = cur.max_x1 - cur.min_x1;
        if (!(swing > 1e-9) || (w > 2 && cur.crossings < 2)) {
            if (w > 6)
                return GLS_ENODATA; /* decayed to rest: below threshold */
            level = 0.5 * (cur.max_x1 + cur.min_x1);
            continue;
        }
        level = 0.5 * (cur.max_x1 + cur.min_x1);
        const double f = cur.crossings >= 2
                             ? (cur.crossings - 1) / (cur.last - cur.first)
                             : 0.0;
        const double pk = cur.ch[0].max_s, pk_prev = prev.ch[0].max_s;
        if (w > 2 && prev.crossings >= 2 && cur.crossings >= 2 &&
            fabs(pk - pk_prev) < rel_tol * fabs(pk_prev + rest_xi) &&
            fabs(f - f_prev) < rel_tol * f) {
            channels_out(p, c, &cur, f, h_s, out);
            return GLS_OK;
        }
        for (int i = 0; i < c->n; i++)
            c->open_s[i] = GLS_SIMILARITY_OQ_LEVEL * gls_model_edge_m(p, cur.ch[i].max_s) -
                           rest_xi;
        prev = cur;
        f_prev = f;
    }
    return GLS_ENOCONV;
}

/* Measures channels c from state y (updated to the final state). */
static gls_status measure(const gls_model_params *p, channels *c, double p_pa,
                          double h_s, double max_s, double rel_tol, double *y,
                          gls_similarity_point *out)
{
    if (!(rel_tol > 0.0))
        return GLS_ERANGE;
    gls_schedule *s = NULL;
    gls_rk4 *r = NULL;
    gls_status st = gls_schedule_alloc_ramp(&s, 1.0, 1.0, 1.0, p_pa, p_pa, 1.0,
                                            GLS_RAMP_LINEAR, NULL);
    if (st == GLS_OK)
        st = gls_rk4_alloc(&r, p, s, GLS_THETA_HARD, 1, h_s, NULL);
    if (st != GLS_OK) {
        gls_schedule_free(s);
        return st;
    }
    gls_rk4_reset(r, 0.0, y);
    st = settle(r, p, c, h_s, max_s, rel_tol, out);
    const double *yf = gls_rk4_state(r);
    for (int i = 0; i < GLS_STATE_DIM; i++)
        y[i] = yf[i];
    gls_rk4_free(r);
    gls_schedule_free(s);
    return st;
}

/* The signal of observable for model p. */
static obs_signal signal_of(const gls_model_params *p, int observable)
{
    const obs_signal o = {observable == GLS_OBSERVABLE_GAP,
                          0.5 * (p->a02_m2 - p->a01_m2) / p->l_m};
    return o;
}

gls_status gls_similarity_measure(const gls_model_params *p, double p_pa,
                                  double h_s, double max_s, double *y,
                                  double *f0_hz, double *peak_m,
                                  double *min_m)
{
    gls_similarity_point pt;
    const gls_status st = gls_similarity_measure_point(p, p_pa, h_s, max_s, y, &pt);
    if (st == GLS_OK) {
        *f0_hz = pt.f0_hz;
        *peak_m = pt.peak_m;
        *min_m = pt.min_m;
    }
    return st;
}

gls_status gls_similarity_measure_point(const gls_model_params *p, double p_pa,
                                        double h_s, double max_s, double *y,
                                        gls_similarity_point *out)
{
    return gls_similarity_measure_point_obs(p, GLS_OBSERVABLE_LOWER, p_pa, h_s,
                                            max_s, y, out);
}

gls_status gls_similarity_measure_point_obs(const gls_model_params *p,
                                            int observable, double p_pa,
                                            double h_s, double max_s, double *y,
                                            gls_similarity_point *out)
{
    return gls_similarity_measure_point_tol(p, observable, p_pa, h_s, max_s, 1e-5,
                                            y, out);
}

gls_status gls_similarity_measure_point_tol(const gls_model_params *p,
                                            int observable, double p_pa,
                                            double h_s, double max_s,
                                            double rel_tol, double *y,
                                            gls_similarity_point *out)
{
    if (observable != GLS_OBSERVABLE_LOWER && observable != GLS_OBSERVABLE_GAP)
        return GLS_EINVAL;
    channels c = {1, {signal_of(p, observable)}, {0.0}};
    return measure(p, &c, p_pa, h_s, max_s, rel_tol, y, out);
}

gls_status gls_similarity_measure_point_all(const gls_model_params *p, double p_pa,
                                            double h_s, double max_s, double *y,
                                            gls_similarity_point out[2])
{
    /* The lower edge decides when the state is steady (channel 0). */
    channels c = {2, {signal_of(p, GLS_OBSERVABLE_LOWER),
                      signal_of(p, GLS_OBSERVABLE_GAP)}, {0.0}};
    gls_similarity_point pt[2];
    const gls_status st = measure(p, &c, p_pa, h_s, max_s, 1e-5, y, pt);
    if (st == GLS_OK) {
        out[GLS_OBSERVABLE_LOWER] = pt[0];
        out[GLS_OBSERVABLE_GAP] = pt[1];
    }
    return st;
}
