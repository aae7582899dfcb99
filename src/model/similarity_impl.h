/* Private: what the similarity law's files share beyond
 * glissando/similarity.h. similarity.c (in the core library, which the
 * table generator links) takes its tables as arguments; the built-in
 * tables and what refers to them (similarity_builtin.c) are compiled into
 * the full library with the generated table. */
#ifndef GLISSANDO_SIMILARITY_IMPL_H
#define GLISSANDO_SIMILARITY_IMPL_H

#include <gsl/gsl_interp.h>

#include "glissando/similarity.h"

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
    /* Along a ray of rest openings a01, a02 (both a0 over the rest table):
     * the 2D table (NULL: none), and while a01 != a02 (ray) the largest
     * 1 / p (1/Pa) at which the ray (a01, a02) / p is still in its
     * self-sustained region. */
    const gls_similarity_rest2_table *r2;
    double a01_m2, a02_m2, t_in_per_pa;
    int ray;
};

/* The rest table's pressure reach (Pa): the pressure table's top, and at
 * the bottom the phonation threshold for a0 (u within the table), at
 * least REST_P_FLOOR_PA (a closed rest, a0 = 0, has no threshold). */
#define GLS__REST_P_HI_PA (60.0 * GLS_PA_PER_CMH2O)
#define GLS__REST_P_FLOOR_PA (0.5 * GLS_PA_PER_CMH2O)

/* Clamps p_pa to s's pressure reach. */
double gls__similarity_clamp_p(const gls_similarity *s, double p_pa);

/* As gls_similarity_rest2_eval, with the gradient of peak_m (m/Pa per
 * m^2/Pa: d K / d u1, d K / d u2) in dpeak (may be NULL). */
gls_status gls__similarity_rest2_eval_grad(const gls_similarity_rest2_table *t,
                                           double u1, double u2,
                                           gls_similarity_point *out,
                                           double dpeak[2]);

/* gls_similarity_alloc_rest2 over given tables: rt and pt (at rest opening
 * pt_a0_m2) as in gls_similarity_alloc_rest, r2 the 2D table (NULL: only
 * a01 == a02 is allowed). All borrowed. */
gls_status gls__similarity_alloc_ray(gls_similarity **out,
                                     const gls_similarity_rest_table *rt,
                                     const gls_similarity_table *pt,
                                     double pt_a0_m2,
                                     const gls_similarity_rest2_table *r2,
                                     double a01_m2, double a02_m2);

/* Along the ray (s->ray): s's steady state at p_pa (clamped to the
 * reach) into *out, and d ln H / d ln p there into *dlnh (may be NULL).
 * NaN if the table misses it. */
void gls__similarity_ray_eval(const gls_similarity *s, double p_pa,
                              gls_similarity_point *out, double *dlnh);

/* Along the ray: gls_similarity_rest_reach's range of the mean opening. */
void gls__similarity_ray_rest_reach(const gls_similarity *s, double p_pa,
                                    double *a0_lo_m2, double *a0_hi_m2);

#endif
