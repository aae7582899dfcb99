/* The similarity law's table objects (see glissando/similarity.h): their
 * allocation over the generated tables, the rest opening they are read
 * at, the pressure range and freeing. The evaluation is similarity.c
 * (similarity_ray.c along a ray of two rest openings); the measurement is
 * similarity_measure.c. */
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

