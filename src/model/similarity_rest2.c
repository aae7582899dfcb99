/* The similarity law's 2D table over (u1, u2) = (a01, a02) / p: a
 * piecewise bicubic Hermite surface over the grid's cells whose four
 * corners are all tabulated (see glissando/similarity.h). Each node's
 * slopes are its own (Steffen's limited slope along each axis, from the
 * tabulated neighbours; the cross slope as the difference of the
 * neighbours' u1 slopes along u2), so neighbouring cells agree on their
 * common edge: the surface is continuous, with continuous slopes. */
#include <math.h>

#include "glissando/similarity.h"
#include "model/similarity_impl.h"

/* One column of the table: values v[i1 * n2 + i2] over axes x (n1) and y
 * (n2). */
typedef struct {
    const double *v, *x, *y;
    size_t n1, n2;
} column;

static double at(const column *c, size_t i, size_t j)
{
    return c->v[i * c->n2 + j];
}

/* Steffen's slope at a node from the secants to its neighbours (sl over
 * hl on the left, sr over hr on the right; NaN if that neighbour is not
 * tabulated): limited so that the cubic does not overshoot; one-sided at
 * the region's edge; 0 for an isolated node. */
static double steffen_slope(double sl, double hl, double sr, double hr)
{
    if (isnan(sl) && isnan(sr))
        return 0.0;
    if (isnan(sl))
        return sr;
    if (isnan(sr))
        return sl;
    const double p = (sl * hr + sr * hl) / (hl + hr);
    const double m = fmin(fmin(fabs(sl), fabs(sr)), 0.5 * fabs(p));
    return ((sl > 0.0) - (sl < 0.0) + (sr > 0.0) - (sr < 0.0)) * m;
}

/* d/du1 at node (i, j) (NaN if the node is not tabulated). */
static double slope1(const column *c, size_t i, size_t j)
{
    const double f = at(c, i, j);
    if (isnan(f))
        return NAN;
    const double hl = i > 0 ? c->x[i] - c->x[i - 1] : 1.0;
    const double hr = i + 1 < c->n1 ? c->x[i + 1] - c->x[i] : 1.0;
    const double sl = i > 0 ? (f - at(c, i - 1, j)) / hl : NAN;
    const double sr = i + 1 < c->n1 ? (at(c, i + 1, j) - f) / hr : NAN;
    return steffen_slope(sl, hl, sr, hr);
}

/* d/du2 at node (i, j). */
static double slope2(const column *c, size_t i, size_t j)
{
    const double f = at(c, i, j);
    if (isnan(f))
        return NAN;
    const double hl = j > 0 ? c->y[j] - c->y[j - 1] : 1.0;
    const double hr = j + 1 < c->n2 ? c->y[j + 1] - c->y[j] : 1.0;
    const double sl = j > 0 ? (f - at(c, i, j - 1)) / hl : NAN;
    const double sr = j + 1 < c->n2 ? (at(c, i, j + 1) - f) / hr : NAN;
    return steffen_slope(sl, hl, sr, hr);
}

/* d2/du1du2 at node (i, j): the difference of the u1 slopes of its
 * tabulated neighbours along u2 (central, else one-sided, else 0). */
static double slope12(const column *c, size_t i, size_t j)
{
    const double d0 = slope1(c, i, j);
    const double dl = j > 0 ? slope1(c, i, j - 1) : NAN;
    const double dr = j + 1 < c->n2 ? slope1(c, i, j + 1) : NAN;
    if (!isnan(dl) && !isnan(dr))
        return (dr - dl) / (c->y[j + 1] - c->y[j - 1]);
    if (!isnan(dr))
        return (dr - d0) / (c->y[j + 1] - c->y[j]);
    if (!isnan(dl))
        return (d0 - dl) / (c->y[j] - c->y[j - 1]);
    return 0.0;
}

/* The cubic Hermite basis at s in [0, 1]: b[0], b[1] weigh the values at
 * 0 and 1, b[2], b[3] the slopes (times the interval); db their
 * derivatives in s. */
static void hermite(double s, double b[4], double db[4])
{
    const double s2 = s * s, s3 = s2 * s;
    b[0] = 2.0 * s3 - 3.0 * s2 + 1.0;
    b[1] = -2.0 * s3 + 3.0 * s2;
    b[2] = s3 - 2.0 * s2 + s;
    b[3] = s3 - s2;
    db[0] = 6.0 * s2 - 6.0 * s;
    db[1] = -6.0 * s2 + 6.0 * s;
    db[2] = 3.0 * s2 - 4.0 * s + 1.0;
    db[3] = 3.0 * s2 - 2.0 * s;
}

/* The cell of x in axis a (n points): i with a[i] <= x <= a[i + 1], or -1
 * outside the axis. */
static long cell_of(const double *a, size_t n, double x)
{
    if (!(x >= a[0] && x <= a[n - 1]))
        return -1;
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (a[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return (long)lo;
}

/* A cell's corner data: value, slopes along u1 and u2 (per unit of u)
 * and the cross slope, [a][b] for node (i + a, j + b). */
typedef struct {
    double f[2][2], fx[2][2], fy[2][2], fxy[2][2];
} corners;

/* The corners of cell (i, j) of column c. A missing corner m (NaN; at
 * most one, off the cell's diagonal, see gls__similarity_rest2_eval_grad)
 * is extended from the other three: its value on their plane, its slope
 * along each axis that of its neighbour along that axis in the cell, no
 * cross slope. The half of the cell used never has m on its grid edges,
 * so the extension only shapes its inside. */
static void corners_of(const column *c, size_t i, size_t j, corners *k)
{
    int ma = -1, mb = -1;
    for (size_t a = 0; a < 2; a++) {
        for (size_t b = 0; b < 2; b++) {
            k->f[a][b] = at(c, i + a, j + b);
            if (isnan(k->f[a][b])) {
                ma = (int)a;
                mb = (int)b;
                continue;
            }
            k->fx[a][b] = slope1(c, i + a, j + b);
            k->fy[a][b] = slope2(c, i + a, j + b);
            k->fxy[a][b] = slope12(c, i + a, j + b);
        }
    }
    if (ma < 0)
        return;
    const int oa = 1 - ma, ob = 1 - mb; /* the other index on each axis */
    k->f[ma][mb] = k->f[ma][ob] + k->f[oa][mb] - k->f[oa][ob];
    k->fx[ma][mb] = k->fx[oa][mb];
    k->fy[ma][mb] = k->fy[ma][ob];
    k->fxy[ma][mb] = 0.0;
}

/* The surface over a cell with corners k at (s, t) in it (hx, hy its
 * size): the value in *v, its gradient in g[0], g[1] (per unit of u1,
 * u2). */
static void cell_eval(const corners *k, double s, double t, double hx, double hy,
                      double *v, double g[2])
{
    double bs[4], dbs[4], bt[4], dbt[4];
    hermite(s, bs, dbs);
    hermite(t, bt, dbt);
    *v = g[0] = g[1] = 0.0;
    for (size_t a = 0; a < 2; a++) {
        for (size_t b = 0; b < 2; b++) {
            const double f = k->f[a][b], fx = k->fx[a][b] * hx, fy = k->fy[a][b] * hy,
                         fxy = k->fxy[a][b] * hx * hy;
            *v += f * bs[a] * bt[b] + fx * bs[2 + a] * bt[b] + fy * bs[a] * bt[2 + b] +
                  fxy * bs[2 + a] * bt[2 + b];
            g[0] += (f * dbs[a] * bt[b] + fx * dbs[2 + a] * bt[b] + fy * dbs[a] * bt[2 + b] +
                     fxy * dbs[2 + a] * bt[2 + b]) / hx;
            g[1] += (f * bs[a] * dbt[b] + fx * bs[2 + a] * dbt[b] + fy * bs[a] * dbt[2 + b] +
                     fxy * bs[2 + a] * dbt[2 + b]) / hy;
        }
    }
}

/* Whether node (i, j) is tabulated (every column). */
static int node_ok(const gls_similarity_rest2_table *t, size_t i, size_t j)
{
    const size_t c = i * t->n2 + j;
    return !isnan(t->f0_hz[c]) && !isnan(t->peak_m_per_pa[c]) &&
           !isnan(t->min_m_per_pa[c]) && !isnan(t->open_quotient[c]);
}

/* Whether (s, r) in cell (i, j) is in the self-sustained region: all four
 * corners tabulated, or the corner off the cell's diagonal that is not
 * (the only one) on the far side of the diagonal from the point. */
static int cell_covers(const gls_similarity_rest2_table *t, size_t i, size_t j,
                       double s, double r)
{
    const int up_left = node_ok(t, i, j + 1), down_right = node_ok(t, i + 1, j);
    if (!node_ok(t, i, j) || !node_ok(t, i + 1, j + 1))
        return 0;
    if (up_left && down_right)
        return 1;
    if (!up_left && down_right)
        return r <= s; /* the half below the diagonal */
    if (up_left && !down_right)
        return r >= s;
    return 0;
}

gls_status gls__similarity_rest2_eval_grad(const gls_similarity_rest2_table *t,
                                           double u1, double u2,
                                           gls_similarity_point *out,
                                           double dpeak[2])
{
    const double *x = t->u1_m2_per_pa, *y = t->u2_m2_per_pa;
    const long i0 = cell_of(x, t->n1, u1), j0 = cell_of(y, t->n2, u2);
    if (i0 < 0 || j0 < 0)
        return GLS_ERANGE;
    /* On a grid line the point is on the edge of the cell below too; the
     * surface is the same from either, so either that covers it will do. */
    const long i1 = i0 > 0 && u1 == x[i0] ? i0 - 1 : i0;
    const long j1 = j0 > 0 && u2 == y[j0] ? j0 - 1 : j0;
    size_t ci = 0, cj = 0;
    double s = 0.0, r = 0.0;
    int found = 0;
    for (long i = i0; i >= i1 && !found; i--) {
        for (long j = j0; j >= j1 && !found; j--) {
            ci = (size_t)i;
            cj = (size_t)j;
            s = (u1 - x[ci]) / (x[ci + 1] - x[ci]);
            r = (u2 - y[cj]) / (y[cj + 1] - y[cj]);
            found = cell_covers(t, ci, cj, s, r);
        }
    }
    if (!found)
        return GLS_ERANGE;
    const double hx = x[ci + 1] - x[ci], hy = y[cj + 1] - y[cj];
    const double *cols[4] = {t->f0_hz, t->peak_m_per_pa, t->min_m_per_pa,
                             t->open_quotient};
    double v[4], g[4][2];
    for (int k = 0; k < 4; k++) {
        const column c = {cols[k], x, y, t->n1, t->n2};
        corners cr;
        corners_of(&c, ci, cj, &cr);
        cell_eval(&cr, s, r, hx, hy, &v[k], g[k]);
    }
    /* Distances are not negative and the open quotient is a fraction (the
     * surface may pass them a little between nodes). */
    out->f0_hz = v[0];
    out->peak_m = fmax(v[1], 0.0);
    out->min_m = fmax(v[2], 0.0);
    out->open_quotient = fmin(fmax(v[3], 0.0), 1.0);
    if (dpeak) {
        dpeak[0] = g[1][0];
        dpeak[1] = g[1][1];
    }
    return GLS_OK;
}

gls_status gls_similarity_rest2_eval(const gls_similarity_rest2_table *t,
                                     double u1, double u2,
                                     gls_similarity_point *out)
{
    return gls__similarity_rest2_eval_grad(t, u1, u2, out, NULL);
}
