/* The similarity law's tables read: F(p), H(p) and H^-1 interpolated (see
 * glissando/similarity.h). The objects themselves are similarity_alloc.c;
 * along a ray of two rest openings similarity_ray.c evaluates; the
 * measurement is similarity_measure.c. */
#include "glissando/similarity.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>

#include "model/similarity_impl.h"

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
