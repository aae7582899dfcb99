/* The phonovibrogram of a finished glottis measurement
 * (gls_pvg_from_glottis, include/glissando/pvg.h): each profile's edge
 * points at their perpendicular distance from the frame's midline. */
#include <math.h>
#include <stdlib.h>

#include "glissando/glottis.h"
#include "glissando/pvg.h"

/* Distance of (qx, qy) from the line through a and b. */
static double line_distance(const double x[2], const double y[2], double qx,
                            double qy)
{
    const double dx = x[1] - x[0], dy = y[1] - y[0];
    const double len = hypot(dx, dy);
    return len > 0.0 ? fabs(dx * (qy - y[0]) - dy * (qx - x[0])) / len : NAN;
}

gls_status gls_pvg_from_glottis(const gls_glottis *g, double fs_hz,
                                double unit_per_px, gls_pvg **out,
                                gls_diag *diag)
{
    if (!g || !out || !(unit_per_px > 0.0))
        return GLS_EINVAL;
    *out = NULL;
    const size_t P = gls_glottis_get_geometry(g)->profiles;
    const gls_glottis_series s = gls_glottis_get_series(g);
    if (!P || !s.n) {
        gls_diag_set(diag, "the glottis measurement has no profiles or "
                           "frames for a phonovibrogram");
        return GLS_ENODATA;
    }
    gls_pvg *p = NULL;
    gls_status st = gls_pvg_alloc(&p, s.n, P, fs_hz);
    double *xy = st == GLS_OK ? malloc(4 * P * sizeof *xy) : NULL;
    if (st == GLS_OK && !xy)
        st = GLS_ENOMEM;
    if (st != GLS_OK) {
        gls_pvg_free(p);
        return st;
    }
    for (size_t k = 0; k < s.n; k++) {
        double mx[2], my[2];
        const size_t cnt = gls_glottis_edges(g, k, xy, xy + 2 * P, NULL, P);
        gls_glottis_midline(g, k, mx, my);
        for (size_t i = 0; i < cnt; i++) {
            p->left[k * P + i] =
                unit_per_px * line_distance(mx, my, xy[2 * i], xy[2 * i + 1]);
            p->right[k * P + i] =
                unit_per_px * line_distance(mx, my, xy[2 * P + 2 * i],
                                            xy[2 * P + 2 * i + 1]);
        }
    }
    free(xy);
    *out = p;
    return GLS_OK;
}
