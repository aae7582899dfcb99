/* The similarity law's tables: measuring steady states, and interpolating
 * F(p), H(p) and H^-1 (see glissando/similarity.h). */
#include "glissando/similarity.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>

#include "glissando/rk4.h"
#include "glissando/schedule.h"

/* One window of a steady-state measurement. */
typedef struct {
    double first, last; /* first and last upward crossing times (s) */
    int crossings;
    double max_x1, min_x1; /* interpolated extremes of x1 (m) */
    unsigned long open_steps;  /* steps with xi above the open level ... */
    unsigned long open_at_last; /* ... counted up to the last crossing */
} window_stats;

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
    /* Windows of 20 cycles of the standard model's ~130 Hz. */
    const unsigned long steps_per_window = (unsigned long)(0.15 / h_s);
    const unsigned long max_windows = (unsigned long)(max_s / 0.15) + 1;
    double level = 0.0;
    /* Open: xi above GLS_SIMILARITY_OQ_LEVEL of the last window's peak (in
     * steady state, the peak); xi > open_x1 means x1 above this. */
    double open_x1 = INFINITY;
    const double rest_xi = 0.5 * p->a01_m2 / p->l_m;
    window_stats prev = {0, 0, 0, 0, 0, 0, 0}, cur;
    double f_prev = 0.0;
    st = GLS_ENOCONV;
    for (unsigned long w = 0; w < max_windows; w++) {
        cur.first = cur.last = -1.0;
        cur.crossings = 0;
        cur.open_steps = cur.open_at_last = 0;
        cur.max_x1 = -INFINITY;
        cur.min_x1 = INFINITY;
        const double *yy = gls_rk4_state(r);
        double x_m2 = yy[0], x_m1 = yy[0];
        gls_status rc = GLS_OK;
        for (unsigned long k = 0; k < steps_per_window && rc == GLS_OK; k++) {
            rc = gls_rk4_advance(r, 1);
            const double x = gls_rk4_state(r)[0];
            const double t = gls_rk4_time(r);
            if (k >= 2) {
                const double curv = 2.0 * x_m1 - x_m2 - x;
                if (x_m1 >= x_m2 && x_m1 > x && curv > 0.0) {
                    const double d = x - x_m2;
                    cur.max_x1 = fmax(cur.max_x1, x_m1 + d * d / (8.0 * curv));
                }
                if (x_m1 <= x_m2 && x_m1 < x && curv < 0.0) {
                    const double d = x - x_m2;
                    cur.min_x1 = fmin(cur.min_x1, x_m1 + d * d / (8.0 * curv));
                }
            }
            if (cur.first >= 0.0 && x > open_x1)
                cur.open_steps++;
            if (w > 0 && x_m1 < level && x >= level) {
                const double tc = t - h_s + h_s * (level - x_m1) / (x - x_m1);
                if (cur.first < 0.0)
                    cur.first = tc;
                cur.last = tc;
                cur.crossings++;
                cur.open_at_last = cur.open_steps;
            }
            x_m2 = x_m1;
            x_m1 = x;
        }
        if (rc != GLS_OK) {
            st = rc;
            break;
        }
        const double swing = cur.max_x1 - cur.min_x1;
        if (!(swing > 1e-9) || (w > 2 && cur.crossings < 2)) {
            if (w > 6) {
                st = GLS_ENODATA; /* decayed to rest: below threshold */
                break;
            }
            level = 0.5 * (cur.max_x1 + cur.min_x1);
            continue;
        }
        level = 0.5 * (cur.max_x1 + cur.min_x1);
        const double f = cur.crossings >= 2
                             ? (cur.crossings - 1) / (cur.last - cur.first)
                             : 0.0;
        if (w > 2 && prev.crossings >= 2 && cur.crossings >= 2 &&
            fabs(cur.max_x1 - prev.max_x1) < 1e-5 * fabs(prev.max_x1 + 0.5 * p->a01_m2 / p->l_m) &&
            fabs(f - f_prev) < 1e-5 * f) {
            out->f0_hz = f;
            out->peak_m = gls_model_edge_m(p, cur.max_x1);
            out->min_m = gls_model_edge_m(p, cur.min_x1);
            out->open_quotient =
                fmin(1.0, (double)cur.open_at_last * h_s / (cur.last - cur.first));
            st = GLS_OK;
            break;
        }
        open_x1 = GLS_SIMILARITY_OQ_LEVEL * gls_model_edge_m(p, cur.max_x1) - rest_xi;
        prev = cur;
        f_prev = f;
    }
    const double *yf = gls_rk4_state(r);
    for (int i = 0; i < GLS_STATE_DIM; i++)
        y[i] = yf[i];
    gls_rk4_free(r);
    gls_schedule_free(s);
    return st;
}

struct gls_similarity {
    const gls_similarity_table *t;
    gsl_interp *f_of_p;  /* F(p) */
    gsl_interp *h_of_p;  /* H(p) */
    gsl_interp *p_of_h;  /* H^-1 */
    /* Over the rest table instead (t NULL): interpolators of u, and the
     * rest opening and pressure reach it is evaluated at. */
    const gls_similarity_rest_table *rt;
    gsl_interp *rf, *rk, *rmin, *roq;
    double a0_m2, p_lo_pa, p_hi_pa;
    /* With a pressure table too (t), at its own rest opening pt_a0_m2 F, H
     * and H^-1 come from it (numbers as without the rest table); rest
     * says which applies now. */
    double pt_a0_m2;
    int rest;
};

/* The rest table's pressure reach (Pa): the pressure table's top, and at
 * the bottom the phonation threshold for a0 (u within the table), at
 * least REST_P_FLOOR_PA (a closed rest, a0 = 0, has no threshold). */
#define REST_P_HI_PA (60.0 * GLS_PA_PER_CMH2O)
#define REST_P_FLOOR_PA (0.5 * GLS_PA_PER_CMH2O)

gls_status gls_similarity_alloc(gls_similarity **out,
                                const gls_similarity_table *t)
{
    *out = NULL;
    if (t->n < 3)
        return GLS_EINVAL;
    for (size_t i = 1; i < t->n; i++)
        if (!(t->p_pa[i] > t->p_pa[i - 1]) || !(t->peak_m[i] > t->peak_m[i - 1]))
            return GLS_EINVAL;
    gls_similarity *s = calloc(1, sizeof *s);
    if (!s)
        return GLS_ENOMEM;
    s->t = t;
    s->f_of_p = gsl_interp_alloc(gsl_interp_steffen, t->n);
    s->h_of_p = gsl_interp_alloc(gsl_interp_steffen, t->n);
    s->p_of_h = gsl_interp_alloc(gsl_interp_steffen, t->n);
    if (!s->f_of_p || !s->h_of_p || !s->p_of_h ||
        gsl_interp_init(s->f_of_p, t->p_pa, t->f0_hz, t->n) != GSL_SUCCESS ||
        gsl_interp_init(s->h_of_p, t->p_pa, t->peak_m, t->n) != GSL_SUCCESS ||
        gsl_interp_init(s->p_of_h, t->peak_m, t->p_pa, t->n) != GSL_SUCCESS) {
        gls_similarity_free(s);
        return GLS_ENOMEM;
    }
    *out = s;
    return GLS_OK;
}

gls_status gls_similarity_alloc_rest(gls_similarity **out,
                                     const gls_similarity_rest_table *t,
                                     const gls_similarity_table *pt,
                                     double pt_a0_m2, double a0_m2)
{
    *out = NULL;
    if (t->n < 3)
        return GLS_EINVAL;
    for (size_t i = 1; i < t->n; i++)
        if (!(t->u_m2_per_pa[i] > t->u_m2_per_pa[i - 1]))
            return GLS_EINVAL;
    if (!(t->u_m2_per_pa[0] < 0.0 && t->u_m2_per_pa[t->n - 1] > 0.0))
        return GLS_EINVAL;
    gls_similarity *s = calloc(1, sizeof *s);
    if (!s)
        return GLS_ENOMEM;
    s->rt = t;
    const double *u = t->u_m2_per_pa;
    gsl_interp **ip[4] = {&s->rf, &s->rk, &s->rmin, &s->roq};
    const double *ys[4] = {t->f0_hz, t->peak_m_per_pa, t->min_m_per_pa,
                           t->open_quotient};
    for (int i = 0; i < 4; i++) {
        *ip[i] = gsl_interp_alloc(gsl_interp_steffen, t->n);
        if (!*ip[i] || gsl_interp_init(*ip[i], u, ys[i], t->n) != GSL_SUCCESS) {
            gls_similarity_free(s);
            return GLS_ENOMEM;
        }
    }
    if (pt) {
        gls_similarity *ps = NULL;
        const gls_status st = gls_similarity_alloc(&ps, pt);
        if (st != GLS_OK) {
            gls_similarity_free(s);
            return st;
        }
        s->t = pt;
        s->f_of_p = ps->f_of_p;
        s->h_of_p = ps->h_of_p;
        s->p_of_h = ps->p_of_h;
        free(ps);
        s->pt_a0_m2 = pt_a0_m2;
    }
    gls_similarity_set_rest(s, a0_m2);
    *out = s;
    return GLS_OK;
}

void gls_similarity_set_rest(gls_similarity *s, double a0_m2)
{
    if (!s->rt)
        return;
    const gls_similarity_rest_table *t = s->rt;
    const double u_lo = t->u_m2_per_pa[0], u_hi = t->u_m2_per_pa[t->n - 1];
    /* Reachable: u = a0 / p within [u_lo, u_hi], so p >= a0 / u_hi (open)
     * or a0 / u_lo (pressed); a hair inside, so the clamp stays in. */
    const double lo = a0_m2 > 0.0 ? a0_m2 / u_hi : a0_m2 / u_lo;
    s->a0_m2 = a0_m2;
    s->rest = !(s->t && a0_m2 == s->pt_a0_m2);
    s->p_lo_pa = fmin(fmax(lo * (1.0 + 1e-9), REST_P_FLOOR_PA), 0.5 * REST_P_HI_PA);
    s->p_hi_pa = REST_P_HI_PA;
}

double gls_similarity_rest_m2(const gls_similarity *s)
{
    return s->rt ? s->a0_m2 : NAN;
}

void gls_similarity_rest_reach(const gls_similarity *s, double p_pa,
                               double *a0_lo_m2, double *a0_hi_m2)
{
    if (!s->rt) {
        *a0_lo_m2 = *a0_hi_m2 = NAN;
        return;
    }
    *a0_lo_m2 = s->rt->u_m2_per_pa[0] * p_pa;
    *a0_hi_m2 = s->rt->u_m2_per_pa[s->rt->n - 1] * p_pa;
}

void gls_similarity_free(gls_similarity *s)
{
    if (!s)
        return;
    gsl_interp_free(s->f_of_p);
    gsl_interp_free(s->h_of_p);
    gsl_interp_free(s->p_of_h);
    gsl_interp_free(s->rf);
    gsl_interp_free(s->rk);
    gsl_interp_free(s->rmin);
    gsl_interp_free(s->roq);
    free(s);
}

double gls_similarity_p_min_pa(const gls_similarity *s)
{
    return s->rest ? s->p_lo_pa : s->t->p_pa[0];
}

double gls_similarity_p_max_pa(const gls_similarity *s)
{
    return s->rest ? s->p_hi_pa : s->t->p_pa[s->t->n - 1];
}

static double clamp_p(const gls_similarity *s, double p_pa)
{
    return fmin(fmax(p_pa, gls_similarity_p_min_pa(s)), gls_similarity_p_max_pa(s));
}

/* The rest table at u (clamped to its range): column y of interpolator ip. */
static double rest_eval(const gls_similarity *s, const gsl_interp *ip,
                        const double *y, double u)
{
    const gls_similarity_rest_table *t = s->rt;
    u = fmin(fmax(u, t->u_m2_per_pa[0]), t->u_m2_per_pa[t->n - 1]);
    return gsl_interp_eval(ip, t->u_m2_per_pa, y, u, NULL);
}

double gls_similarity_f0_hz(const gls_similarity *s, double p_pa)
{
    if (s->rest) {
        const double p = clamp_p(s, p_pa);
        return rest_eval(s, s->rf, s->rt->f0_hz, s->a0_m2 / p);
    }
    return gsl_interp_eval(s->f_of_p, s->t->p_pa, s->t->f0_hz, clamp_p(s, p_pa),
                           NULL);
}

double gls_similarity_peak_m(const gls_similarity *s, double p_pa)
{
    if (s->rest) {
        const double p = clamp_p(s, p_pa);
        return p * rest_eval(s, s->rk, s->rt->peak_m_per_pa, s->a0_m2 / p);
    }
    return gsl_interp_eval(s->h_of_p, s->t->p_pa, s->t->peak_m,
                           clamp_p(s, p_pa), NULL);
}

double gls_similarity_min_m(const gls_similarity *s, double p_pa)
{
    if (!s->rt)
        return NAN;
    const double p = clamp_p(s, p_pa);
    return p * rest_eval(s, s->rmin, s->rt->min_m_per_pa, s->a0_m2 / p);
}

double gls_similarity_open_quotient(const gls_similarity *s, double p_pa)
{
    if (!s->rt)
        return NAN;
    const double p = clamp_p(s, p_pa);
    return rest_eval(s, s->roq, s->rt->open_quotient, s->a0_m2 / p);
}

double gls_similarity_dlnh_dlnp(const gls_similarity *s, double p_pa)
{
    const double p = clamp_p(s, p_pa);
    if (s->rest) {
        /* H = p K(u), u = a0 / p: d ln H / d ln p = 1 - u K'(u) / K(u). */
        const gls_similarity_rest_table *t = s->rt;
        const double u = fmin(fmax(s->a0_m2 / p, t->u_m2_per_pa[0]),
                              t->u_m2_per_pa[t->n - 1]);
        const double k = gsl_interp_eval(s->rk, t->u_m2_per_pa, t->peak_m_per_pa, u, NULL);
        const double dk = gsl_interp_eval_deriv(s->rk, t->u_m2_per_pa,
                                                t->peak_m_per_pa, u, NULL);
        return 1.0 - u * dk / k;
    }
    const double h = gsl_interp_eval(s->h_of_p, s->t->p_pa, s->t->peak_m, p, NULL);
    const double dh = gsl_interp_eval_deriv(s->h_of_p, s->t->p_pa, s->t->peak_m,
                                            p, NULL);
    return dh * p / h;
}

/* H^-1 over the rest table: bisection on ln p (H increases with p at a
 * fixed rest opening). */
static gls_status rest_pressure_for_peak(const gls_similarity *s, double peak_m,
                                         double *p_pa)
{
    double lo = log(s->p_lo_pa), hi = log(s->p_hi_pa);
    if (!(peak_m >= gls_similarity_peak_m(s, s->p_lo_pa))) {
        *p_pa = s->p_lo_pa;
        return GLS_ERANGE;
    }
    if (!(peak_m <= gls_similarity_peak_m(s, s->p_hi_pa))) {
        *p_pa = s->p_hi_pa;
        return GLS_ERANGE;
    }
    for (int i = 0; i < 48 && hi - lo > 1e-10; i++) {
        const double mid = 0.5 * (lo + hi);
        if (gls_similarity_peak_m(s, exp(mid)) < peak_m)
            lo = mid;
        else
            hi = mid;
    }
    *p_pa = exp(0.5 * (lo + hi));
    return GLS_OK;
}

gls_status gls_similarity_pressure_for_peak(const gls_similarity *s,
                                            double peak_m, double *p_pa)
{
    if (s->rest)
        return rest_pressure_for_peak(s, peak_m, p_pa);
    const gls_similarity_table *t = s->t;
    if (!(peak_m >= t->peak_m[0])) {
        *p_pa = t->p_pa[0];
        return GLS_ERANGE;
    }
    if (!(peak_m <= t->peak_m[t->n - 1])) {
        *p_pa = t->p_pa[t->n - 1];
        return GLS_ERANGE;
    }
    *p_pa = gsl_interp_eval(s->p_of_h, t->peak_m, t->p_pa, peak_m, NULL);
    return GLS_OK;
}

gls_status gls_similarity_invert(const gls_similarity *s, double f0_hz,
                                 double peak_m, double *q, double *ps_pa)
{
    double p = 0.0;
    const gls_status st = gls_similarity_pressure_for_peak(s, peak_m, &p);
    *q = f0_hz / gls_similarity_f0_hz(s, p);
    *ps_pa = *q * p;
    return st;
}
