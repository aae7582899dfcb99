/* The similarity law along a ray of rest openings (a01, a02): F(p) =
 * F2(a01 / p, a02 / p), H(p) = p K2(a01 / p, a02 / p) from the 2D table,
 * and the reaches of the table's self-sustained region along lines
 * through it (see glissando/similarity.h). With a01 == a02 everything is
 * the rest table's (similarity.c). */
#include <math.h>
#include <stdlib.h>

#include "glissando/similarity.h"
#include "model/similarity_impl.h"

/* Whether the 2D table is tabulated (all four corners of the cell) at
 * u0 + c d. */
static int inside(const gls_similarity_rest2_table *t, const double u0[2],
                  const double d[2], double c)
{
    gls_similarity_point pt;
    return gls_similarity_rest2_eval(t, u0[0] + c * d[0], u0[1] + c * d[1], &pt) ==
           GLS_OK;
}

/* The smallest spacing of axis a (n points). */
static double min_spacing(const double *a, size_t n)
{
    double h = INFINITY;
    for (size_t i = 1; i < n; i++)
        h = fmin(h, a[i] - a[i - 1]);
    return h;
}

/* The range of c over which u0 + c d stays within the grid's box (d != 0). */
static void box_range(const gls_similarity_rest2_table *t, const double u0[2],
                      const double d[2], double *c_min, double *c_max)
{
    const double lo[2] = {t->u1_m2_per_pa[0], t->u2_m2_per_pa[0]};
    const double hi[2] = {t->u1_m2_per_pa[t->n1 - 1], t->u2_m2_per_pa[t->n2 - 1]};
    *c_min = -INFINITY;
    *c_max = INFINITY;
    for (int k = 0; k < 2; k++) {
        if (d[k] == 0.0)
            continue;
        const double a = (lo[k] - u0[k]) / d[k], b = (hi[k] - u0[k]) / d[k];
        *c_min = fmax(*c_min, fmin(a, b));
        *c_max = fmin(*c_max, fmax(a, b));
    }
}

/* Between c_in (inside) and c_out (not), the boundary to a relative 1e-12
 * of the step: the last c known inside. */
static double bisect_edge(const gls_similarity_rest2_table *t, const double u0[2],
                          const double d[2], double c_in, double c_out)
{
    const double tol = 1e-12 * fabs(c_out - c_in);
    for (int i = 0; i < 60 && fabs(c_out - c_in) > tol; i++) {
        const double mid = 0.5 * (c_in + c_out);
        if (inside(t, u0, d, mid))
            c_in = mid;
        else
            c_out = mid;
    }
    return c_in;
}

/* From c (inside) in direction dir (+1, -1) with step dc to the region's
 * edge, or to the box's end c_end. */
static double march_edge(const gls_similarity_rest2_table *t, const double u0[2],
                         const double d[2], double c, double dir, double dc,
                         double c_end)
{
    for (;;) {
        const double next = c + dir * dc;
        if (dir * (next - c_end) >= 0.0)
            return inside(t, u0, d, c_end) ? c_end : bisect_edge(t, u0, d, c, c_end);
        if (!inside(t, u0, d, next))
            return bisect_edge(t, u0, d, c, next);
        c = next;
    }
}

/* From c = 0 (not inside) in direction dir the first c inside, within the
 * box; NaN if none. */
static double march_entry(const gls_similarity_rest2_table *t, const double u0[2],
                          const double d[2], double dir, double dc, double c_end)
{
    for (double c = dir * dc; dir * (c - c_end) <= 0.0; c += dir * dc)
        if (inside(t, u0, d, c))
            return c;
    return NAN;
}

/* The interval [c_lo, c_hi] of the line u0 + c d (d != 0) in the table's
 * self-sustained region that holds c = 0, or if that is outside the one
 * nearest to it (marched at a quarter of the smallest cell, so a region
 * narrower than that may be missed). Returns 0 if the line misses the
 * region. */
static int line_interval(const gls_similarity_rest2_table *t, const double u0[2],
                         const double d[2], double *c_lo, double *c_hi)
{
    double c_min, c_max;
    box_range(t, u0, d, &c_min, &c_max);
    if (!(c_min <= c_max))
        return 0;
    const double h = fmin(min_spacing(t->u1_m2_per_pa, t->n1),
                          min_spacing(t->u2_m2_per_pa, t->n2));
    const double dc = 0.25 * h / fmax(fabs(d[0]), fabs(d[1]));
    double c = 0.0;
    if (!(c >= c_min && c <= c_max && inside(t, u0, d, c))) {
        const double up = c_max > 0.0 ? march_entry(t, u0, d, 1.0, dc, c_max) : NAN;
        const double down = c_min < 0.0 ? march_entry(t, u0, d, -1.0, dc, c_min) : NAN;
        if (isnan(up) && isnan(down))
            return 0;
        c = isnan(down) || (!isnan(up) && up < -down) ? up : down;
    }
    *c_lo = march_edge(t, u0, d, c, -1.0, dc, c_min);
    *c_hi = march_edge(t, u0, d, c, 1.0, dc, c_max);
    return 1;
}

/* The ray's reach: from the origin (p -> infinity) outward to where
 * (a01, a02) / p leaves the region; the pressure reach from it as for the
 * rest table (above the floor, at most half the top). */
static void ray_reach(gls_similarity *s)
{
    const double u0[2] = {0.0, 0.0}, d[2] = {s->a01_m2, s->a02_m2};
    double c_lo = 0.0, c_hi = 0.0;
    if (!line_interval(s->r2, u0, d, &c_lo, &c_hi) || !(c_lo <= 0.0 && c_hi >= 0.0))
        c_hi = 0.0; /* the origin is not tabulated: nothing along the ray */
    s->t_in_per_pa = c_hi;
    const double lo = c_hi > 0.0 ? 1.0 / c_hi : GLS__REST_P_HI_PA;
    s->p_lo_pa = fmin(fmax(lo * (1.0 + 1e-9), GLS__REST_P_FLOOR_PA),
                      0.5 * GLS__REST_P_HI_PA);
    s->p_hi_pa = GLS__REST_P_HI_PA;
}

gls_status gls__similarity_alloc_ray(gls_similarity **out,
                                     const gls_similarity_rest_table *rt,
                                     const gls_similarity_table *pt,
                                     double pt_a0_m2,
                                     const gls_similarity_rest2_table *r2,
                                     double a01_m2, double a02_m2)
{
    *out = NULL;
    if (!r2 && a01_m2 != a02_m2)
        return GLS_EINVAL;
    if (r2 && (r2->n1 < 2 || r2->n2 < 2))
        return GLS_EINVAL;
    gls_similarity *s = NULL;
    const gls_status st = gls_similarity_alloc_rest(&s, rt, pt, pt_a0_m2, a01_m2);
    if (st != GLS_OK)
        return st;
    s->r2 = r2;
    gls_similarity_set_rest2(s, a01_m2, a02_m2);
    *out = s;
    return GLS_OK;
}

void gls_similarity_set_rest2(gls_similarity *s, double a01_m2, double a02_m2)
{
    if (!s->rt)
        return;
    if (a01_m2 == a02_m2) {
        gls_similarity_set_rest(s, a01_m2);
        return;
    }
    if (!s->r2)
        return;
    s->a0_m2 = NAN;
    s->a01_m2 = a01_m2;
    s->a02_m2 = a02_m2;
    s->ray = 1;
    s->rest = 1;
    ray_reach(s);
}

void gls_similarity_rest2_get(const gls_similarity *s, double *a01_m2,
                              double *a02_m2)
{
    *a01_m2 = s->rt ? s->a01_m2 : NAN;
    *a02_m2 = s->rt ? s->a02_m2 : NAN;
}

void gls__similarity_ray_eval(const gls_similarity *s, double p_pa,
                              gls_similarity_point *out, double *dlnh)
{
    /* 1 / p, at most the reach's end (which only binds when the reach
     * starts above the pressure range's cap). */
    const double t = fmin(1.0 / gls__similarity_clamp_p(s, p_pa), s->t_in_per_pa);
    const double u1 = s->a01_m2 * t, u2 = s->a02_m2 * t;
    gls_similarity_point k;
    double dk[2];
    if (!(t > 0.0) ||
        gls__similarity_rest2_eval_grad(s->r2, u1, u2, &k, dk) != GLS_OK) {
        out->f0_hz = out->peak_m = out->min_m = out->open_quotient = NAN;
        if (dlnh)
            *dlnh = NAN;
        return;
    }
    out->f0_hz = k.f0_hz;
    out->peak_m = k.peak_m / t;
    out->min_m = k.min_m / t;
    out->open_quotient = k.open_quotient;
    /* H = p K(a01 / p, a02 / p): d ln H / d ln p = 1 - (u1 K_1 + u2 K_2) / K. */
    if (dlnh)
        *dlnh = 1.0 - (u1 * dk[0] + u2 * dk[1]) / k.peak_m;
}

void gls__similarity_ray_rest_reach(const gls_similarity *s, double p_pa,
                                    double *a0_lo_m2, double *a0_hi_m2)
{
    /* Both openings shifted by c p: (a01, a02) / p + c (1, 1). */
    const double u0[2] = {s->a01_m2 / p_pa, s->a02_m2 / p_pa}, d[2] = {1.0, 1.0};
    double c_lo, c_hi;
    if (!(p_pa > 0.0) || !line_interval(s->r2, u0, d, &c_lo, &c_hi)) {
        *a0_lo_m2 = *a0_hi_m2 = NAN;
        return;
    }
    const double mean = 0.5 * (s->a01_m2 + s->a02_m2);
    *a0_lo_m2 = mean + c_lo * p_pa;
    *a0_hi_m2 = mean + c_hi * p_pa;
}

void gls_similarity_rest2_a01_reach(const gls_similarity *s, double p_pa,
                                    double a02_m2, double *a01_lo_m2,
                                    double *a01_hi_m2)
{
    *a01_lo_m2 = *a01_hi_m2 = NAN;
    if (!s->rt || !s->r2 || !(p_pa > 0.0))
        return;
    const double u0[2] = {s->a01_m2 / p_pa, a02_m2 / p_pa}, d[2] = {1.0, 0.0};
    double c_lo, c_hi;
    if (!line_interval(s->r2, u0, d, &c_lo, &c_hi))
        return;
    *a01_lo_m2 = (u0[0] + c_lo) * p_pa;
    *a01_hi_m2 = (u0[0] + c_hi) * p_pa;
}
