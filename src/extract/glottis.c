/* Glottis extraction: options, the driver, and what a finished
 * extraction gives (see glissando/glottis.h, docs/extract.md). What the
 * stages share, the plan's layout among it: glottis_common.c.
 * Finding the glottis: glottis_locate.c; one frame's segmentation:
 * glottis_segment.c; midline, ends, edges: glottis_finish.c. */
#include "glottis_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

gls_glottis_options gls_glottis_default_options(void)
{
    gls_glottis_options o;
    memset(&o, 0, sizeof o);
    o.locate_frames = 64;
    o.edge_level = 0.47;
    o.drift_window = 64;
    return o;
}

void gls_glottis_free(gls_glottis *g)
{
    if (!g)
        return;
    free(g->off);
    free(g->wt);
    free(g->corridor_lo);
    free(g->allow);
    free(g->img);
    free(g->cell);
    free(g->work);
    free(g->run);
    free(g->run_first);
    free(g->width);
    free(g->res);
    free(g);
}

/* ---- plan -------------------------------------------------------------- */

gls_status gls_glottis_options_check(const gls_glottis_options *o,
                                     size_t width, size_t height,
                                     gls_diag *diag)
{
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    if (!(opt.edge_level >= 0.2 && opt.edge_level <= 0.8) ||
        opt.locate_frames > 4096) {
        gls_diag_set(diag, "glottis options out of range (edge level "
                     "0.2-0.8, at most 4096 frames sampled)");
        return GLS_ERANGE;
    }
    if (opt.have_midline &&
        (!isfinite(opt.midline_x[0]) || !isfinite(opt.midline_y[0]) ||
         !isfinite(opt.midline_x[1]) || !isfinite(opt.midline_y[1]) ||
         hypot(opt.midline_x[1] - opt.midline_x[0],
               opt.midline_y[1] - opt.midline_y[0]) < 4.0)) {
        gls_diag_set(diag, "the midline needs two points at least 4 px apart");
        return GLS_ERANGE;
    }
    if (opt.have_roi &&
        (opt.roi_w < 16 || opt.roi_h < 16 || opt.roi_x >= width ||
         opt.roi_y >= height || opt.roi_w > width - opt.roi_x ||
         opt.roi_h > height - opt.roi_y)) {
        gls_diag_set(diag, "ROI %zu,%zu,%zu,%zu does not fit the %zux%zu "
                     "frames with at least 16x16 pixels", opt.roi_x,
                     opt.roi_y, opt.roi_w, opt.roi_h, width, height);
        return GLS_ERANGE;
    }
    return GLS_OK;
}

/* The clip's own checks, then the options' against its frame size. */
static gls_status check_options(const gls_clip *c,
                                const gls_glottis_options *o, gls_diag *diag)
{
    if (!c || c->n < 2) {
        gls_diag_set(diag, "the clip has %zu frame%s; extraction needs at "
                     "least 2 (better: several glottal cycles)",
                     c ? c->n : 0, c && c->n == 1 ? "" : "s");
        return GLS_ENODATA;
    }
    if (c->n > 65535 * 2) {
        gls_diag_set(diag, "the clip has %zu frames; at most %d are "
                     "extracted at once", c->n, 65535 * 2);
        return GLS_ERANGE;
    }
    if (c->width < 16 || c->height < 16) {
        gls_diag_set(diag, "frames of %zux%zu are too small (at least 16x16)",
                     c->width, c->height);
        return GLS_ERANGE;
    }
    return gls_glottis_options_check(o, c->width, c->height, diag);
}

gls_status gls_glottis_locate(const gls_clip *c, const gls_glottis_options *o,
                              gls_glottis **out, gls_diag *diag)
{
    *out = NULL;
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    gls_status st = check_options(c, &opt, diag);
    if (st != GLS_OK)
        return st;
    gls_glottis *g = calloc(1, sizeof *g);
    if (!g)
        return GLS_ENOMEM;
    g->clip = c;
    g->o = opt;
    g->w = c->width;
    g->h = c->height;
    g->n = c->n;
    g->rx0 = opt.have_roi ? opt.roi_x : 0;
    g->ry0 = opt.have_roi ? opt.roi_y : 0;
    g->rx1 = opt.have_roi ? opt.roi_x + opt.roi_w : g->w;
    g->ry1 = opt.have_roi ? opt.roi_y + opt.roi_h : g->h;
    g->geo.roi_x = (double)g->rx0;
    g->geo.roi_y = (double)g->ry0;
    g->geo.roi_w = (double)(g->rx1 - g->rx0);
    g->geo.roi_h = (double)(g->ry1 - g->ry0);
    st = glottis_find(g, diag);
    if (st == GLS_OK)
        st = glottis_learn_levels(g, diag);
    if (st == GLS_OK)
        glottis_plan_narrow(g);
    if (st != GLS_OK) {
        if (st == GLS_ENOMEM)
            gls_diag_set(diag, "out of memory locating the glottis");
        gls_glottis_free(g);
        return st;
    }
    *out = g;
    return GLS_OK;
}

gls_status gls_glottis_extract(const gls_clip *c, const gls_glottis_options *o,
                               gls_glottis **out, gls_diag *diag)
{
    gls_glottis *g = NULL;
    gls_status st = gls_glottis_locate(c, o, &g, diag);
    if (st != GLS_OK) {
        *out = NULL;
        return st;
    }
    for (size_t k = 0; k < c->n; k++)
        gls_glottis_measure(g, k);
    st = gls_glottis_finish(g, diag);
    if (st != GLS_OK) {
        gls_glottis_free(g);
        *out = NULL;
        return st;
    }
    *out = g;
    return GLS_OK;
}

/* ---- results ----------------------------------------------------------- */

const gls_glottis_geometry *gls_glottis_get_geometry(const gls_glottis *g)
{
    return &g->geo;
}

gls_glottis_series gls_glottis_get_series(const gls_glottis *g)
{
    gls_glottis_series s;
    s.n = g->finished ? g->n : 0;
    s.left_px = g->left;
    s.right_px = g->right;
    s.area_px2 = g->area;
    s.area_left_px2 = g->area_left;
    s.area_right_px2 = g->area_right;
    s.length_px = g->length;
    s.offset_px = g->offset;
    return s;
}

/* The midline of frame k across the profiles' frame at s (r, px). */
static double midline_r(const gls_glottis *g, size_t k, double s)
{
    return g->mid_r0 + g->mid_slope * (s - g->drift_s[k]) + g->drift_r[k];
}

size_t gls_glottis_edges(const gls_glottis *g, size_t k, double *xy_left,
                         double *xy_right, int *medial, size_t max)
{
    if (!g->finished || k >= g->n)
        return 0;
    size_t cnt = 0;
    const size_t rows = g->rows;
    const double dk = g->drift_s[k];
    for (size_t i = 0; i < rows && cnt < max; i++) {
        const double s = g->s_first + (double)i;
        if (s < g->end_a_s + dk || s > g->end_b_s + dk)
            continue;
        const double W = g->width[k * rows + i];
        const double m = midline_r(g, k, s);
        const double rl = W > 0.0 ? g->edge_lo[k * rows + i] : m;
        const double rr = W > 0.0 ? g->edge_hi[k * rows + i] : m;
        const double bx = g->cx + s * g->ux, by = g->cy + s * g->uy;
        xy_left[2 * cnt] = bx + rl * g->nx;
        xy_left[2 * cnt + 1] = by + rl * g->ny;
        xy_right[2 * cnt] = bx + rr * g->nx;
        xy_right[2 * cnt + 1] = by + rr * g->ny;
        if (medial)
            medial[cnt] = s >= g->medial_a_s + dk && s <= g->medial_b_s + dk;
        cnt++;
    }
    return cnt;
}

void gls_glottis_midline(const gls_glottis *g, size_t k, double x[2],
                         double y[2])
{
    const int have = k < g->n && g->finished;
    const double dk = have ? g->drift_s[k] : 0.0;
    const double sv[2] = {g->end_a_s + dk, g->end_b_s + dk};
    for (int e = 0; e < 2; e++) {
        const double s = sv[e];
        const double r = have ? midline_r(g, k, s) : g->mid_r0 + g->mid_slope * s;
        x[e] = g->cx + s * g->ux + r * g->nx;
        y[e] = g->cy + s * g->uy + r * g->ny;
    }
}

size_t gls_glottis_kymogram_len(const gls_glottis *g)
{
    return g->plen;
}

void gls_glottis_kymogram(const gls_glottis *g, uint8_t *out)
{
    const gls_glottis_geometry *geo = &g->geo;
    const double s = 0.5 * (g->medial_a_s + g->medial_b_s);
    const double r0 = g->mid_r0 + g->mid_slope * s;
    const double px = g->cx + s * g->ux + r0 * g->nx;
    const double py = g->cy + s * g->uy + r0 * g->ny;
    for (size_t k = 0; k < g->n; k++) {
        const uint8_t *f = gls_clip_frame(g->clip, k);
        for (size_t j = 0; j < g->plen; j++) {
            const double r = (double)j - (double)g->half;
            const double v = glottis_bilinear(f, g->w, g->h, px + r * geo->nx,
                                              py + r * geo->ny);
            out[k * g->plen + j] = (uint8_t)(v + 0.5);
        }
    }
}

void gls_glottis_mask(const gls_glottis *g, size_t k, uint8_t *out)
{
    memset(out, 0, g->w * g->h);
    if (k >= g->n || !g->width)
        return;
    const float *W = g->width + k * g->rows;
    const float *lo = g->edge_lo + k * g->rows, *hi = g->edge_hi + k * g->rows;
    for (size_t y = 0; y < g->h; y++)
        for (size_t x = 0; x < g->w; x++) {
            const double dx = (double)x - g->cx, dy = (double)y - g->cy;
            const double s = dx * g->ux + dy * g->uy;
            const double r = dx * g->nx + dy * g->ny;
            const double fi = floor(s - g->s_first + 0.5);
            if (fi < 0.0 || fi >= (double)g->rows)
                continue;
            const size_t i = (size_t)fi;
            if (W[i] > 0.0f && r >= lo[i] && r <= hi[i])
                out[y * g->w + x] = 255;
        }
}
