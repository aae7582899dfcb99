/* The similarity law's tables: interpolating F(p), H(p) and H^-1 (see
 * glissando/similarity.h; the measurement is in similarity_measure.c). */
#include "glissando/similarity.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>

#include "model/similarity_impl.h"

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
    s->a0_m2 = s->a01_m2 = s->a02_m2 = a0_m2;
    s->ray = 0;
    s->rest = !(s->t && a0_m2 == s->pt_a0_m2);
    s->p_lo_pa = fmin(fmax(lo * (1.0 + 1e-9), GLS__REST_P_FLOOR_PA), 0.5 * GLS__REST_P_HI_PA);
    s->p_hi_pa = GLS__REST_P_HI_PA;
}

double gls_similarity_rest_m2(const gls_similarity *s)
{
    if (s->ray)
        return 0.5 * (s->a01_m2 + s->a02_m2);
    return s->rt ? s->a0_m2 : NAN;
}

void gls_similarity_rest_reach(const gls_similarity *s, double p_pa,
                               double *a0_lo_m2, double *a0_hi_m2)
{
    if (!s->rt) {
        *a0_lo_m2 = *a0_hi_m2 = NAN;
        return;
    }
    if (s->ray) {
        gls__similarity_ray_rest_reach(s, p_pa, a0_lo_m2, a0_hi_m2);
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

double gls__similarity_clamp_p(const gls_similarity *s, double p_pa)
{
    return fmin(fmax(p_pa, gls_similarity_p_min_pa(s)), gls_similarity_p_max_pa(s));
}

static double clamp_p(const gls_similarity *s, double p_pa)
{
    return gls__similarity_clamp_p(s, p_pa);
}

/* Along the ray: the steady state at p_pa. */
static gls_similarity_point ray_point(const gls_similarity *s, double p_pa)
{
    gls_similarity_point pt;
    gls__similarity_ray_eval(s, p_pa, &pt, NULL);
    return pt;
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
    if (s->ray)
        return ray_point(s, p_pa).f0_hz;
    if (s->rest) {
        const double p = clamp_p(s, p_pa);
        return rest_eval(s, s->rf, s->rt->f0_hz, s->a0_m2 / p);
    }
    return gsl_interp_eval(s->f_of_p, s->t->p_pa, s->t->f0_hz, clamp_p(s, p_pa),
                           NULL);
}

double gls_similarity_peak_m(const gls_similarity *s, double p_pa)
{
    if (s->ray)
        return ray_point(s, p_pa).peak_m;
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
    if (s->ray)
        return ray_point(s, p_pa).min_m;
    const double p = clamp_p(s, p_pa);
    return p * rest_eval(s, s->rmin, s->rt->min_m_per_pa, s->a0_m2 / p);
}

double gls_similarity_open_quotient(const gls_similarity *s, double p_pa)
{
    if (!s->rt)
        return NAN;
    if (s->ray)
        return ray_point(s, p_pa).open_quotient;
    const double p = clamp_p(s, p_pa);
    return rest_eval(s, s->roq, s->rt->open_quotient, s->a0_m2 / p);
}

double gls_similarity_dlnh_dlnp(const gls_similarity *s, double p_pa)
{
    if (s->ray) {
        gls_similarity_point pt;
        double d;
        gls__similarity_ray_eval(s, p_pa, &pt, &d);
        return d;
    }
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

/* H^-1 over the rest table or along a ray: bisection on ln p (H increases
 * with p at fixed rest openings). */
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
