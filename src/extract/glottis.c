/* Glottis segmentation, midline, medial-third edges and glottal area
 * (see glissando/glottis.h and docs/extract.md). */
#include "glissando/glottis.h"

#include "common/linsolve.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Pixels of glottal width below which a profile counts as closed when the
 * gap's centre is needed (the centroid of less is mostly noise). */
#define GAP_MIN_W_PX 0.5
/* Rows narrower than this take no part in the midline fit. */
#define FIT_MIN_W_PX 1.0
/* Frames sampled to learn the open gap's contrast. */
#define CALIB_FRAMES 64

struct gls_glottis {
    const gls_clip *clip;
    gls_glottis_options o;
    size_t w, h, n;
    size_t rx0, ry0, rx1, ry1;   /* ROI, half-open */
    double cx, cy, ux, uy, nx, ny; /* rough axis frame from the motion map */
    size_t rows;                 /* profiles, one per pixel along the axis */
    double s_first;              /* s of profile 0 (px from the centre) */
    size_t half, plen;           /* profile half-length and length (samples) */
    size_t margin, band;         /* integration margin and tissue band */
    int32_t *off;                /* rows * plen top-left pixel offsets */
    float *wt;                   /* rows * plen * 4 bilinear weights */
    double contrast_open;        /* 1 - gap/tissue of a wide-open gap */
    int invert;                  /* bright gap on dark (a mask): 255 - v */
    double rmax;                 /* reach of the moving region across */
    double blur;                 /* estimated edge blur (px) */
    float *wsum;                 /* n * rows: gap width (then px) */
    float *msum;                 /* n * rows: first moment (then px^2) */
    float *rho_mean;             /* n: plateau gap/tissue ratio, or -1 */
    float *last_centre;          /* rows: centre of the last open run */
    float *prof;                 /* plen scratch */
    size_t measured;
    int finished;
    /* results */
    double *res;                 /* one block for the arrays below */
    double *left, *right, *area, *offset, *d0s, *d1s;
    double *ds;                  /* n: drift along the axis (px) */
    double sa, sb, ma, mb, rho, d0m, d1m;
    gls_glottis_geometry geo;
};

gls_glottis_options gls_glottis_default_options(void)
{
    gls_glottis_options o;
    memset(&o, 0, sizeof o);
    o.locate_pairs = 256;
    o.edge_margin_px = 3.0;
    o.band_px = 3;
    o.drift_window = 64;
    o.end_fraction = 0.1;
    return o;
}

void gls_glottis_free(gls_glottis *g)
{
    if (!g)
        return;
    free(g->off);
    free(g->wt);
    free(g->wsum);
    free(g->msum);
    free(g->rho_mean);
    free(g->last_centre);
    free(g->prof);
    free(g->res);
    free(g);
}

/* ---- small numerical helpers ------------------------------------------ */

/* k-th smallest of a[0..n) (reorders a). */
static float select_k(float *a, size_t n, size_t k)
{
    ptrdiff_t lo = 0, hi = (ptrdiff_t)n - 1;
    const ptrdiff_t kk = (ptrdiff_t)k;
    while (lo < hi) {
        const float pivot = a[lo + (hi - lo) / 2];
        ptrdiff_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot)
                i++;
            while (a[j] > pivot)
                j--;
            if (i <= j) {
                const float t = a[i];
                a[i] = a[j];
                a[j] = t;
                i++;
                j--;
            }
        }
        if (kk <= j)
            hi = j;
        else if (kk >= i)
            lo = i;
        else
            return a[kk];
    }
    return a[kk];
}

static float quantile(float *a, size_t n, double q)
{
    size_t k = (size_t)(q * (double)(n - 1) + 0.5);
    if (k >= n)
        k = n - 1;
    return select_k(a, n, k);
}

/* Box blur of radius r in place (separable running sums), tmp of w*h. */
static void box_blur(float *a, size_t w, size_t h, size_t r, float *tmp)
{
    for (size_t y = 0; y < h; y++) {
        const float *src = a + y * w;
        float *dst = tmp + y * w;
        for (size_t x = 0; x < w; x++) {
            const size_t x0 = x >= r ? x - r : 0;
            const size_t x1 = x + r < w ? x + r : w - 1;
            double s = 0.0;
            for (size_t i = x0; i <= x1; i++)
                s += src[i];
            dst[x] = (float)(s / (double)(x1 - x0 + 1));
        }
    }
    for (size_t x = 0; x < w; x++) {
        for (size_t y = 0; y < h; y++) {
            const size_t y0 = y >= r ? y - r : 0;
            const size_t y1 = y + r < h ? y + r : h - 1;
            double s = 0.0;
            for (size_t i = y0; i <= y1; i++)
                s += tmp[i * w + x];
            a[y * w + x] = (float)(s / (double)(y1 - y0 + 1));
        }
    }
}

/* Mean luma of a frame inside the ROI (every second pixel): the frame's
 * illumination, for flicker normalisation. */
static double frame_gain(const gls_glottis *g, const uint8_t *f)
{
    uint64_t s = 0, c = 0;
    for (size_t y = g->ry0; y < g->ry1; y += 2)
        for (size_t x = g->rx0; x < g->rx1; x += 2) {
            s += f[y * g->w + x];
            c++;
        }
    const double m = c ? (double)s / (double)c : 0.0;
    return m > 1.0 ? m : 1.0;
}

/* Samples profile i of frame f into out (plen values). */
static void sample_profile(const gls_glottis *g, const uint8_t *f, size_t i,
                           float *out)
{
    const int32_t *off = g->off + i * g->plen;
    const float *wt = g->wt + i * g->plen * 4;
    const size_t w = g->w;
    for (size_t j = 0; j < g->plen; j++) {
        const uint8_t *p = f + off[j];
        const float *q = wt + 4 * j;
        out[j] = q[0] * (float)p[0] + q[1] * (float)p[1] + q[2] * (float)p[w] +
                 q[3] * (float)p[w + 1];
    }
    if (g->invert)
        for (size_t j = 0; j < g->plen; j++)
            out[j] = 255.0f - out[j];
}

/* The brightness of the folds beside the darkest sample jmin of a
 * profile: the brightest three-sample mean on each side (the profile
 * reaches just past the widest gap, so this is the fold next to it), and
 * the lower of the two sides. The gap is the dark run below the level
 * half-way from its minimum to this. */
static float fold_level(const float *prof, size_t plen, size_t jmin)
{
    float pl = prof[jmin], pr = prof[jmin];
    for (size_t q = 1; q + 1 < plen; q++) {
        const float v = (prof[q - 1] + prof[q] + prof[q + 1]) * (1.0f / 3.0f);
        if (q < jmin && v > pl)
            pl = v;
        else if (q > jmin && v > pr)
            pr = v;
    }
    return pl < pr ? pl : pr;
}

static void set_geometry_roi(gls_glottis *g)
{
    g->geo.roi_x = (double)g->rx0;
    g->geo.roi_y = (double)g->ry0;
    g->geo.roi_w = (double)(g->rx1 - g->rx0);
    g->geo.roi_h = (double)(g->ry1 - g->ry0);
}

/* ---- locate ----------------------------------------------------------- */

/* The motion map: mean absolute difference of flicker-normalised
 * consecutive frames, over up to o.locate_pairs pairs spread over the clip.
 * The folds' edges sweep the glottis every cycle, so it lights up there;
 * slow drift and static texture do not. */
static void motion_map(const gls_glottis *g, float *m)
{
    const size_t rw = g->rx1 - g->rx0, rh = g->ry1 - g->ry0;
    const size_t n = g->n;
    size_t pairs = g->o.locate_pairs ? g->o.locate_pairs : 256;
    if (pairs > n - 1)
        pairs = n - 1;
    memset(m, 0, rw * rh * sizeof *m);
    double gsum = 0.0;
    for (size_t j = 0; j < pairs; j++) {
        const size_t k = pairs > 1 ? (j * (n - 2) + (pairs - 1) / 2) / (pairs - 1) : 0;
        const uint8_t *a = gls_clip_frame(g->clip, k);
        const uint8_t *b = gls_clip_frame(g->clip, k + 1);
        const double ga = frame_gain(g, a), gb = frame_gain(g, b);
        gsum += ga;
        const float ia = (float)(1.0 / ga), ib = (float)(1.0 / gb);
        for (size_t y = 0; y < rh; y++) {
            const uint8_t *pa = a + (y + g->ry0) * g->w + g->rx0;
            const uint8_t *pb = b + (y + g->ry0) * g->w + g->rx0;
            float *pm = m + y * rw;
            for (size_t x = 0; x < rw; x++)
                pm[x] += fabsf((float)pa[x] * ia - (float)pb[x] * ib);
        }
    }
    const float scale = (float)(gsum / (double)pairs / (double)pairs);
    for (size_t i = 0; i < rw * rh; i++)
        m[i] *= scale;
}

/* The contrast of a wide-open gap: the 90th percentile, over some frames
 * and the central half of the profiles, of 1 - minimum / fold level.
 * calib holds CALIB_FRAMES * (rows / 2 + 1) values. */
static double calibrate(gls_glottis *g, float *calib)
{
    const size_t cf = g->n < CALIB_FRAMES ? g->n : CALIB_FRAMES;
    const size_t r0 = g->rows / 4, r1 = 3 * g->rows / 4;
    const size_t band = g->band;
    size_t nc = 0;
    for (size_t j = 0; j < cf; j++) {
        const size_t k = cf > 1 ? j * (g->n - 1) / (cf - 1) : 0;
        const uint8_t *f = gls_clip_frame(g->clip, k);
        for (size_t i = r0; i < r1; i++) {
            sample_profile(g, f, i, g->prof);
            size_t jm = band;
            for (size_t q = band; q < g->plen - band; q++)
                if (g->prof[q] < g->prof[jm])
                    jm = q;
            const float mn = g->prof[jm];
            const float lv = fold_level(g->prof, g->plen, jm);
            calib[nc++] = lv > 1.0f ? 1.0f - mn / lv : 0.0f;
        }
    }
    return nc ? (double)quantile(calib, nc, 0.9) : 0.0;
}

/* Lays out the profiles for the current margin and band: half-length,
 * bilinear offsets and weights, scratch. Returns GLS_OK or GLS_ENOMEM. */
static gls_status layout(gls_glottis *g)
{
    const size_t rw = g->rx1 - g->rx0, rh = g->ry1 - g->ry0;
    double half = ceil(g->rmax + (double)g->margin + (double)g->band + 4.0);
    half = fmin(half, 0.5 * (double)(rw > rh ? rw : rh));
    g->half = (size_t)half;
    g->plen = 2 * g->half + 1;
    free(g->off);
    free(g->wt);
    free(g->prof);
    free(g->last_centre);
    g->off = NULL;
    g->wt = NULL;
    g->prof = NULL;
    g->last_centre = NULL;
    if (g->rows > SIZE_MAX / g->plen / 4 / sizeof(float))
        return GLS_ENOMEM;
    g->off = malloc(g->rows * g->plen * sizeof *g->off);
    g->wt = malloc(g->rows * g->plen * 4 * sizeof *g->wt);
    g->last_centre = malloc(g->rows * sizeof *g->last_centre);
    g->prof = malloc(g->plen * sizeof *g->prof);
    if (!g->off || !g->wt || !g->last_centre || !g->prof)
        return GLS_ENOMEM;
    const double xlo = (double)g->rx0, xhi = (double)(g->rx1 - 1);
    const double ylo = (double)g->ry0, yhi = (double)(g->ry1 - 1);
    for (size_t i = 0; i < g->rows; i++) {
        const double s = g->s_first + (double)i;
        for (size_t j = 0; j < g->plen; j++) {
            const double r = (double)j - (double)g->half;
            double x = g->cx + s * g->ux + r * g->nx;
            double y = g->cy + s * g->uy + r * g->ny;
            x = fmin(fmax(x, xlo), xhi);
            y = fmin(fmax(y, ylo), yhi);
            double x0 = floor(x), y0 = floor(y);
            if (x0 > xhi - 1.0)
                x0 = xhi - 1.0;
            if (y0 > yhi - 1.0)
                y0 = yhi - 1.0;
            const double fx = x - x0, fy = y - y0;
            g->off[i * g->plen + j] = (int32_t)((size_t)y0 * g->w + (size_t)x0);
            float *q = g->wt + (i * g->plen + j) * 4;
            q[0] = (float)((1.0 - fx) * (1.0 - fy));
            q[1] = (float)(fx * (1.0 - fy));
            q[2] = (float)((1.0 - fx) * fy);
            q[3] = (float)(fx * fy);
        }
        g->last_centre[i] = (float)g->half;
    }
    return GLS_OK;
}

/* The blur of the gap's edges (px, a Gaussian's standard deviation): the
 * median over wide-open profiles of some frames of the distance between
 * the 20 % and 80 % levels of each edge, over 1.683. Returns 0 if no
 * profile is wide open. buf holds CALIB_FRAMES * (rows / 2 + 1) * 2. */
static double estimate_blur(gls_glottis *g, float *buf)
{
    const size_t cf = g->n < CALIB_FRAMES ? g->n : CALIB_FRAMES;
    const size_t r0 = g->rows / 4, r1 = 3 * g->rows / 4;
    const size_t band = g->band, plen = g->plen;
    size_t nb = 0;
    for (size_t j = 0; j < cf; j++) {
        const size_t k = cf > 1 ? j * (g->n - 1) / (cf - 1) : 0;
        const uint8_t *f = gls_clip_frame(g->clip, k);
        for (size_t i = r0; i < r1; i++) {
            float *p = g->prof;
            sample_profile(g, f, i, p);
            size_t jm = band;
            for (size_t q = band; q < plen - band; q++)
                if (p[q] < p[jm])
                    jm = q;
            const float mn = p[jm], lv = fold_level(p, plen, jm);
            if (!(lv > 1.0f) || 1.0f - mn / lv < 0.75f * (float)g->contrast_open)
                continue;
            const float lo = mn + 0.2f * (lv - mn), hi = mn + 0.8f * (lv - mn);
            for (int side = -1; side <= 1; side += 2) {
                double x20 = -1.0, x80 = -1.0;
                size_t q = jm, steps = 0;
                for (;;) {
                    if ((side < 0 && q == 0) || (side > 0 && q + 1 >= plen))
                        break;
                    const size_t qn = side < 0 ? q - 1 : q + 1;
                    const float a = p[q], b = p[qn];
                    if (x20 < 0.0 && a <= lo && b > lo)
                        x20 = (double)q + (double)side * (lo - a) / (b - a);
                    if (x20 >= 0.0 && a <= hi && b > hi) {
                        x80 = (double)q + (double)side * (hi - a) / (b - a);
                        break;
                    }
                    q = qn;
                    if (++steps > plen)
                        break;
                }
                /* Only edges with a dark plateau behind them. */
                if (x20 >= 0.0 && x80 >= 0.0 && fabs(x20 - (double)jm) >= 3.0)
                    buf[nb++] = (float)(fabs(x80 - x20) / 1.683);
            }
        }
    }
    return nb >= 8 ? (double)quantile(buf, nb, 0.5) : 0.0;
}

gls_status gls_glottis_options_check(const gls_glottis_options *o,
                                     size_t width, size_t height,
                                     gls_diag *diag)
{
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    const gls_clip frame = {.width = width, .height = height};
    const gls_clip *c = &frame;
    if (!(opt.edge_margin_px >= 0.0 && opt.edge_margin_px <= 20.0) ||
        opt.band_px < 1 || opt.band_px > 20 ||
        !(opt.end_fraction > 0.0 && opt.end_fraction < 0.3)) {
        gls_diag_set(diag, "glottis options out of range (margin 0-20 px, "
                     "band 1-20 px, end fraction 0-0.3)");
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
        (opt.roi_w < 16 || opt.roi_h < 16 || opt.roi_x >= c->width ||
         opt.roi_y >= c->height || opt.roi_w > c->width - opt.roi_x ||
         opt.roi_h > c->height - opt.roi_y)) {
        gls_diag_set(diag, "ROI %zu,%zu,%zu,%zu does not fit the %zux%zu "
                     "frames with at least 16x16 pixels", opt.roi_x,
                     opt.roi_y, opt.roi_w, opt.roi_h, c->width, c->height);
        return GLS_ERANGE;
    }
    return GLS_OK;
}

gls_status gls_glottis_locate(const gls_clip *c, const gls_glottis_options *o,
                              gls_glottis **out, gls_diag *diag)
{
    *out = NULL;
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    if (!c || c->n < 2) {
        gls_diag_set(diag, "the clip has %zu frame%s; extraction needs at "
                     "least 2 (better: several glottal cycles)",
                     c ? c->n : 0, c && c->n == 1 ? "" : "s");
        return GLS_ENODATA;
    }
    if (c->width < 16 || c->height < 16) {
        gls_diag_set(diag, "frames of %zux%zu are too small (at least 16x16)",
                     c->width, c->height);
        return GLS_ERANGE;
    }
    const gls_status ost = gls_glottis_options_check(&opt, c->width, c->height,
                                                     diag);
    if (ost != GLS_OK)
        return ost;
    gls_glottis *g = calloc(1, sizeof *g);
    if (!g)
        return GLS_ENOMEM;
    g->clip = c;
    g->o = opt;
    g->w = c->width;
    g->h = c->height;
    g->n = c->n;
    if (opt.have_roi) {
        g->rx0 = opt.roi_x;
        g->ry0 = opt.roi_y;
        g->rx1 = opt.roi_x + opt.roi_w;
        g->ry1 = opt.roi_y + opt.roi_h;
    } else {
        g->rx0 = g->ry0 = 0;
        g->rx1 = g->w;
        g->ry1 = g->h;
    }
    set_geometry_roi(g);
    const size_t rw = g->rx1 - g->rx0, rh = g->ry1 - g->ry0, np = rw * rh;
    gls_status st = GLS_OK;
    float *m = malloc(np * sizeof *m);
    float *tmp = malloc(np * sizeof *tmp);
    size_t *stack = malloc(np * sizeof *stack);
    unsigned char *mask = calloc(np, 1);
    float *calib = NULL;
    if (!m || !tmp || !stack || !mask) {
        st = GLS_ENOMEM;
        goto done;
    }
    motion_map(g, m);
    box_blur(m, rw, rh, 3, tmp);

    /* Background motion (noise) and the peak. */
    memcpy(tmp, m, np * sizeof *tmp);
    const float med = quantile(tmp, np, 0.5);
    for (size_t i = 0; i < np; i++)
        tmp[i] = fabsf(m[i] - med);
    const float mad = quantile(tmp, np, 0.5);
    size_t ipk = 0;
    for (size_t i = 1; i < np; i++)
        if (m[i] > m[ipk])
            ipk = i;
    const double peak = m[ipk];
    if (!(peak > med + fmax(12.0 * 1.4826 * mad, 1.0))) {
        gls_diag_set(diag, "no glottis found: nothing in the %s oscillates "
                     "(motion peak %.2g grey levels over a background of "
                     "%.2g); check the clip or give --roi x,y,w,h",
                     opt.have_roi ? "ROI" : "frames", peak - med, (double)med);
        st = GLS_ENODATA;
        goto done;
    }
    /* The connected region around the peak (8-neighbours). */
    const float tau = (float)(med + 0.2 * (peak - med));
    size_t sp = 0;
    stack[sp++] = ipk;
    mask[ipk] = 1;
    double sw = 0, sx = 0, sy = 0;
    while (sp > 0) {
        const size_t i = stack[--sp];
        const size_t x = i % rw, y = i / rw;
        const double wgt = m[i] - tau;
        sw += wgt;
        sx += wgt * (double)x;
        sy += wgt * (double)y;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                if ((dx == 0 && dy == 0) || (x == 0 && dx < 0) ||
                    (y == 0 && dy < 0) || (x + 1 == rw && dx > 0) ||
                    (y + 1 == rh && dy > 0))
                    continue;
                const size_t j = (size_t)((ptrdiff_t)i + dy * (ptrdiff_t)rw + dx);
                if (!mask[j] && m[j] >= tau) {
                    mask[j] = 1;
                    stack[sp++] = j;
                }
            }
    }
    const double mx = sx / sw, my = sy / sw;
    double sxx = 0, sxy = 0, syy = 0;
    for (size_t i = 0; i < np; i++) {
        if (!mask[i])
            continue;
        const double wgt = m[i] - tau;
        const double dx = (double)(i % rw) - mx, dy = (double)(i / rw) - my;
        sxx += wgt * dx * dx;
        sxy += wgt * dx * dy;
        syy += wgt * dy * dy;
    }
    const double phi = 0.5 * atan2(2.0 * sxy, sxx - syy);
    double ux = cos(phi), uy = sin(phi);
    if (uy > 0.0 || (uy == 0.0 && ux < 0.0)) {
        ux = -ux;
        uy = -uy;
    }
    g->cx = mx + (double)g->rx0;
    g->cy = my + (double)g->ry0;
    g->ux = ux;
    g->uy = uy;
    g->nx = -uy;
    g->ny = ux;
    double smin = INFINITY, smax = -INFINITY, rmax = 0.0;
    for (size_t i = 0; i < np; i++) {
        if (!mask[i])
            continue;
        const double dx = (double)(i % rw) - mx, dy = (double)(i / rw) - my;
        const double s = dx * ux + dy * uy, r = dx * g->nx + dy * g->ny;
        smin = fmin(smin, s);
        smax = fmax(smax, s);
        rmax = fmax(rmax, fabs(r));
    }
    if (smax - smin < 6.0) {
        gls_diag_set(diag, "no glottis found: the moving region is only "
                     "%.0f px long; check the clip or give --roi x,y,w,h",
                     smax - smin + 1.0);
        st = GLS_ENODATA;
        goto done;
    }
    /* Profiles: one per pixel along the axis, past both ends of the moving
     * region, long enough for the widest gap, the margins, the tissue bands
     * and some drift. */
    const double ms = 0.15 * (smax - smin) + 4.0;
    g->s_first = floor(smin - ms);
    g->rows = (size_t)(ceil(smax + ms) - g->s_first) + 1;
    g->margin = (size_t)ceil(opt.edge_margin_px);
    g->band = opt.band_px;
    g->rmax = rmax;
    if (g->rows > SIZE_MAX / g->n / sizeof(float)) {
        st = GLS_ENOMEM;
        goto done;
    }
    g->wsum = malloc(g->n * g->rows * sizeof *g->wsum);
    g->msum = malloc(g->n * g->rows * sizeof *g->msum);
    g->rho_mean = malloc(g->n * sizeof *g->rho_mean);
    if (!g->wsum || !g->msum || !g->rho_mean || layout(g) != GLS_OK) {
        st = GLS_ENOMEM;
        goto done;
    }

    /* The contrast of a wide-open gap; a bright gap on a dark ground (a
     * segmentation mask) is measured inverted. */
    const size_t ncal = 2 * (g->n < CALIB_FRAMES ? g->n : CALIB_FRAMES) *
                        (3 * g->rows / 4 - g->rows / 4);
    calib = malloc((ncal ? ncal : 1) * sizeof *calib);
    if (!calib) {
        st = GLS_ENOMEM;
        goto done;
    }
    g->contrast_open = calibrate(g, calib);
    if (!(g->contrast_open >= 0.08)) {
        g->invert = 1;
        g->contrast_open = calibrate(g, calib);
        if (!(g->contrast_open >= 0.3))
            g->invert = 0;
    }
    if (!(g->contrast_open >= 0.08)) {
        gls_diag_set(diag, "no glottis found: the moving region has no dark "
                     "gap (contrast %.2f); check the clip or give --roi "
                     "x,y,w,h", g->contrast_open);
        st = GLS_ENODATA;
        goto done;
    }
    if (g->contrast_open > 0.98)
        g->contrast_open = 0.98;
    /* The edges' apparent blur, reported so that a user can widen the
     * margin for blurred video (on real folds it mostly measures the
     * rounded fold edge, and widening the window there by default pulled
     * in shadows beside the folds). */
    g->blur = estimate_blur(g, calib);
done:
    free(m);
    free(tmp);
    free(stack);
    free(mask);
    free(calib);
    if (st != GLS_OK) {
        if (st == GLS_ENOMEM)
            gls_diag_set(diag, "out of memory locating the glottis");
        gls_glottis_free(g);
        return st;
    }
    *out = g;
    return GLS_OK;
}

/* ---- measure ---------------------------------------------------------- */

void gls_glottis_measure(gls_glottis *g, size_t k)
{
    if (k >= g->n)
        return;
    const uint8_t *f = gls_clip_frame(g->clip, k);
    const size_t plen = g->plen, band = g->band, mg = g->margin;
    const float copen = (float)g->contrast_open;
    const size_t pr0 = g->rows / 4, pr1 = 3 * g->rows / 4;
    float *prof = g->prof;
    double rho_s = 0.0;
    size_t rho_c = 0;
    for (size_t i = 0; i < g->rows; i++) {
        sample_profile(g, f, i, prof);
        float bo = 0.0f;
        for (size_t q = 0; q < band; q++)
            bo += prof[q] + prof[plen - 1 - q];
        bo /= (float)(2 * band);
        size_t jmin = band;
        for (size_t q = band + 1; q < plen - band; q++)
            if (prof[q] < prof[jmin])
                jmin = q;
        const float imin = prof[jmin];
        size_t a, b;
        size_t run = 0;
        const float lv = fold_level(prof, plen, jmin);
        if (lv > 1.0f && imin < lv * (1.0f - 0.25f * copen)) {
            /* Open: the dark run around the darkest sample, below the level
             * half-way between it and the folds beside it. */
            const float th = 0.5f * (lv + imin);
            a = jmin;
            while (a > 0 && prof[a - 1] < th)
                a--;
            b = jmin;
            while (b + 1 < plen && prof[b + 1] < th)
                b++;
            run = b - a + 1;
            g->last_centre[i] = 0.5f * (float)(a + b);
        } else {
            /* Closed: a window where the gap was last seen. */
            a = b = (size_t)(g->last_centre[i] + 0.5f);
        }
        const size_t rl = a, rr = b;
        a = a > mg ? a - mg : 0;
        b = b + mg < plen ? b + mg : plen - 1;
        /* Tissue brightness in bands on both sides of the window. */
        double bl = 0.0, br = 0.0;
        size_t nl = 0, nr = 0;
        for (size_t q = a; q > 0 && nl < band; q--, nl++)
            bl += prof[q - 1];
        for (size_t q = b + 1; q < plen && nr < band; q++, nr++)
            br += prof[q];
        bl = nl ? bl / (double)nl : 0.0;
        br = nr ? br / (double)nr : 0.0;
        if (!nl)
            bl = nr ? br : bo;
        if (!nr)
            br = bl;
        const double pl = (double)a - 0.5 * (double)(nl + 1);
        const double pr = (double)b + 0.5 * (double)(nr + 1);
        const double slope = (br - bl) / (pr - pl);
        double s0 = 0.0, s1 = 0.0;
        for (size_t q = a; q <= b; q++) {
            const double bq = bl + slope * ((double)q - pl);
            const double d = bq - (double)prof[q];
            s0 += d;
            s1 += d * ((double)q - (double)g->half);
        }
        const double bm = 0.5 * (bl + br);
        const double inv = bm > 1.0 ? 1.0 / bm : 0.0;
        g->wsum[k * g->rows + i] = (float)(s0 * inv);
        g->msum[k * g->rows + i] = (float)(s1 * inv);
        /* A plateau inside a wide run gives the gap's own brightness. */
        if (i >= pr0 && i < pr1 && run >= 2 * mg + 3 && bm > 1.0) {
            double sum = 0.0;
            for (size_t q = rl + mg; q <= rr - mg; q++)
                sum += prof[q];
            rho_s += sum / (double)(rr - rl + 1 - 2 * mg) / bm;
            rho_c++;
        }
    }
    g->rho_mean[k] = rho_c ? (float)(rho_s / (double)rho_c) : -1.0f;
    if (k + 1 > g->measured)
        g->measured = k + 1;
}

/* ---- finish ----------------------------------------------------------- */

/* Overlap of profile i's pixel [s - 1/2, s + 1/2] with [lo, hi]. */
static double overlap(double s, double lo, double hi)
{
    const double a = fmax(s - 0.5, lo), b = fmin(s + 0.5, hi);
    return b > a ? b - a : 0.0;
}

/* Where the width profile wp (rows values) falls from its peak to zero on
 * one side (dir -1 or +1), by the crossings of 0.3 and f of the peak,
 * extrapolated linearly to zero; in fractional profile index. */
static double find_end(const double *wp, size_t rows, size_t ipk, int dir,
                       double f)
{
    const double peak = wp[ipk];
    double c30 = NAN, cf = NAN;
    size_t i = ipk;
    for (;;) {
        const size_t j = dir < 0 ? i - 1 : i + 1;
        if ((dir < 0 && i == 0) || (dir > 0 && i + 1 >= rows))
            break;
        const double a = wp[i], b = wp[j];
        const double lv[2] = {0.3 * peak, f * peak};
        for (int q = 0; q < 2; q++) {
            double *cross = q == 0 ? &c30 : &cf;
            if (isnan(*cross) && a >= lv[q] && b < lv[q])
                *cross = (double)i + (double)dir * (a - lv[q]) / (a - b);
        }
        if (!isnan(cf))
            break;
        i = j;
    }
    if (isnan(cf))
        return dir < 0 ? 0.0 : (double)(rows - 1);
    if (isnan(c30))
        return cf;
    const double e = cf + (cf - c30) * f / (0.3 - f);
    return dir < 0 ? fmax(e, 0.0) : fmin(e, (double)(rows - 1));
}

/* Smooths x (n frames, weights w, total weight wsum) in time by a weighted
 * local quadratic fit over +-K frames into out (a straight line would bend
 * a curved drift path by about x'' K^2 / 6); windows with too little
 * weight take their weighted mean, empty ones the fallback. */
static void smooth_time(const double *x, const double *w, size_t n, size_t K,
                        double wsum, double fallback, double *out)
{
    for (size_t k = 0; k < n; k++) {
        if (K == 0) {
            out[k] = fallback;
            continue;
        }
        const size_t lo = k > K ? k - K : 0, hi = k + K < n ? k + K : n - 1;
        double A[3][3] = {{0}}, b[3] = {0}, c[3] = {0, 0, 0};
        for (size_t j = lo; j <= hi; j++) {
            const double t = ((double)j - (double)k) / (double)K, wq = w[j];
            const double ph[3] = {1.0, t, t * t};
            for (int r = 0; r < 3; r++) {
                for (int cc = 0; cc < 3; cc++)
                    A[r][cc] += wq * ph[r] * ph[cc];
                b[r] += wq * x[j] * ph[r];
            }
        }
        const double S = A[0][0], Sx = b[0];
        if (S > 0.05 * wsum * (double)(hi - lo + 1) / (double)n &&
            gls_linsolve_small(&A[0][0], memcpy(c, b, sizeof c), 3, 1e-9) == 0)
            out[k] = c[0];
        else if (S > 0.0)
            out[k] = Sx / S;
        else
            out[k] = fallback;
    }
}

/* The glottal ends from the 95th percentile over frames of the width on
 * each profile, frame k's profiles shifted by -shift[k] (drift along the
 * axis; NULL: none). Returns the peak width; sets *sa, *sb. */
static double glottal_ends(gls_glottis *g, const double *shift, float *col,
                           double *wp, double *sa, double *sb)
{
    const size_t n = g->n, rows = g->rows;
    for (size_t i = 0; i < rows; i++) {
        for (size_t k = 0; k < n; k++) {
            long src = (long)i + (shift ? lrint(shift[k]) : 0);
            src = src < 0 ? 0 : src >= (long)rows ? (long)rows - 1 : src;
            col[k] = g->wsum[k * rows + (size_t)src];
        }
        wp[i] = quantile(col, n, 0.95);
    }
    double prev = wp[0];
    for (size_t i = 0; i < rows; i++) {
        const double next = i + 1 < rows ? wp[i + 1] : wp[i];
        const double cur = wp[i];
        wp[i] = 0.25 * prev + 0.5 * cur + 0.25 * next;
        prev = cur;
    }
    size_t ipk = 0;
    for (size_t i = 1; i < rows; i++)
        if (wp[i] > wp[ipk])
            ipk = i;
    *sa = g->s_first + find_end(wp, rows, ipk, -1, g->o.end_fraction);
    *sb = g->s_first + find_end(wp, rows, ipk, +1, g->o.end_fraction);
    return wp[ipk];
}

gls_status gls_glottis_finish(gls_glottis *g, gls_diag *diag)
{
    if (g->measured < g->n) {
        gls_diag_set(diag, "only %zu of %zu frames were measured", g->measured,
                     g->n);
        return GLS_EINVAL;
    }
    if (g->finished)
        return GLS_OK;
    const size_t n = g->n, rows = g->rows;
    free(g->res);
    g->res = calloc(9 * n + rows, sizeof *g->res);
    float *col = malloc((n > rows ? n : rows) * sizeof *col);
    if (!g->res || !col) {
        free(col);
        gls_diag_set(diag, "out of memory finishing the extraction");
        return GLS_ENOMEM;
    }
    g->left = g->res;
    g->right = g->left + n;
    g->area = g->right + n;
    g->offset = g->area + n;
    g->d0s = g->offset + n;
    g->d1s = g->d0s + n;
    double *wp = g->d1s + n;       /* rows: 95th percentile width */
    double *q = wp + rows;         /* n: frame weights of the midline fit */
    g->ds = q + n;                 /* n: drift along the axis (px) */
    double *scratch = g->ds + n;   /* n */

    /* The gap's brightness relative to the tissue: from plateaus of wide
     * gaps, else from the calibration contrast. */
    size_t nr = 0;
    for (size_t k = 0; k < n; k++)
        if (g->rho_mean[k] >= 0.0f)
            col[nr++] = g->rho_mean[k];
    double rho = nr >= 3 ? (double)quantile(col, nr, 0.5)
                         : 1.0 - g->contrast_open;
    rho = fmin(fmax(rho, 0.0), 0.9);
    g->rho = rho;
    const float scale = (float)(1.0 / (1.0 - rho));
    for (size_t i = 0; i < n * rows; i++) {
        g->wsum[i] *= scale;
        g->msum[i] *= scale;
    }

    /* Glottal ends: where the 95th percentile of the width along the
     * glottis falls to zero; then again with each frame's profiles shifted
     * by the drift along the axis (the width-weighted centre of the gap
     * along the glottis, followed in time as the midline is). */
    const double peak = glottal_ends(g, NULL, col, wp, &g->sa, &g->sb);
    /* Drift is followed only over clips longer than two windows: in a
     * shorter one a window holds so few cycles that the fit would follow
     * the opening pattern itself. */
    const size_t K =
        n >= 4 * g->o.drift_window + 1 ? g->o.drift_window : 0;
    if (!(peak >= 1.0)) {
        free(col);
        gls_diag_set(diag, "no glottis found: the gap never opens by more "
                     "than %.2f px; check the clip or give --roi x,y,w,h",
                     peak);
        return GLS_ENODATA;
    }
    {
        double wsum = 0.0, csum = 0.0;
        const double lo = g->sa - 10.0, hi = g->sb + 10.0;
        for (size_t k = 0; k < n; k++) {
            double sw = 0.0, sws = 0.0;
            for (size_t i = 0; i < rows; i++) {
                const double si = g->s_first + (double)i;
                const double wv = g->wsum[k * rows + i];
                if (si < lo || si > hi || wv <= FIT_MIN_W_PX)
                    continue;
                sw += wv;
                sws += wv * si;
            }
            q[k] = sw;
            scratch[k] = sw > 0.0 ? sws / sw : 0.0;
            wsum += sw;
            csum += sw * scratch[k];
        }
        const double cmean = wsum > 0.0 ? csum / wsum : 0.0;
        smooth_time(scratch, q, n, K, wsum, cmean, g->ds);
        for (size_t k = 0; k < n; k++)
            g->ds[k] -= cmean;
        if (K > 0)
            (void)glottal_ends(g, g->ds, col, wp, &g->sa, &g->sb);
    }
    const double len_s = g->sb - g->sa;
    g->ma = g->sa + len_s / 3.0;
    g->mb = g->sa + 2.0 * len_s / 3.0;

    /* Per-frame midline: the gap's centre c(s) on each profile is the
     * midline r = d0 + d1 s plus an asymmetry that scales with the local
     * width, gamma W(s) (both folds share the lens profile); so a weighted
     * fit of c = d0 + d1 s + gamma W extrapolates the centre to zero width,
     * which is where the folds meet at the glottal ends. */
    for (size_t k = 0; k < n; k++) {
        double A[3][3] = {{0}}, b[3] = {0}, x[3] = {0, 0, 0};
        double A2[2][2] = {{0}}, b2[2] = {0};
        size_t used = 0;
        for (size_t i = 0; i < rows; i++) {
            const double s = g->s_first + (double)i;
            if (s < g->sa + g->ds[k] || s > g->sb + g->ds[k])
                continue;
            const double W = g->wsum[k * rows + i];
            if (W < FIT_MIN_W_PX)
                continue;
            const double M = g->msum[k * rows + i];
            const double ph[3] = {1.0, s, W};
            for (int r = 0; r < 3; r++) {
                for (int cc = 0; cc < 3; cc++)
                    A[r][cc] += W * ph[r] * ph[cc];
                b[r] += M * ph[r];
            }
            for (int r = 0; r < 2; r++) {
                for (int cc = 0; cc < 2; cc++)
                    A2[r][cc] += W * ph[r] * ph[cc];
                b2[r] += M * ph[r];
            }
            used++;
        }
        q[k] = 0.0;
        g->d0s[k] = g->d1s[k] = 0.0;
        if (used < 6)
            continue;
        const double wsum_k = A[0][0];
        if (gls_linsolve_small(&A[0][0], memcpy(x, b, sizeof x), 3, 1e-9) == 0) {
            g->d0s[k] = x[0];
            g->d1s[k] = x[1];
            q[k] = wsum_k;
        } else {
            const double det = A2[0][0] * A2[1][1] - A2[0][1] * A2[1][0];
            if (fabs(det) > 1e-12 * A2[0][0] * A2[1][1]) {
                g->d0s[k] = (b2[0] * A2[1][1] - b2[1] * A2[0][1]) / det;
                g->d1s[k] = (A2[0][0] * b2[1] - A2[1][0] * b2[0]) / det;
                q[k] = wsum_k;
            }
        }
    }
    if (g->o.have_midline) {
        /* A given midline, in the profiles' frame: r = d0 + d1 s. */
        double ss[2], rr[2];
        for (int e = 0; e < 2; e++) {
            const double dx = g->o.midline_x[e] - g->cx;
            const double dy = g->o.midline_y[e] - g->cy;
            ss[e] = dx * g->ux + dy * g->uy;
            rr[e] = dx * g->nx + dy * g->ny;
        }
        if (fabs(ss[1] - ss[0]) <
            0.5 * hypot(ss[1] - ss[0], rr[1] - rr[0])) {
            free(col);
            gls_diag_set(diag, "the given midline runs more than 60 degrees "
                         "off the glottis found (%.1f deg from the vertical); "
                         "give two points along the glottis",
                         atan2(g->ux, -g->uy) * 180.0 / M_PI);
            return GLS_ERANGE;
        }
        const double d1 = (rr[1] - rr[0]) / (ss[1] - ss[0]);
        for (size_t k = 0; k < n; k++) {
            g->d0s[k] = rr[0] - d1 * ss[0];
            g->d1s[k] = d1;
            q[k] = q[k] > 0.0 ? q[k] : 1e-9;
        }
    }
    /* The clip's mean midline, and its path through drift: a weighted local
     * straight-line fit in time over +-drift_window frames. */
    double sq = 0.0, s0m = 0.0, s1m = 0.0;
    for (size_t k = 0; k < n; k++) {
        sq += q[k];
        s0m += q[k] * g->d0s[k];
        s1m += q[k] * g->d1s[k];
    }
    if (!(sq > 0.0)) {
        free(col);
        gls_diag_set(diag, "no glottis found: no frame shows an open glottis "
                     "along enough of its length to place the midline");
        return GLS_ENODATA;
    }
    g->d0m = s0m / sq;
    g->d1m = s1m / sq;
    smooth_time(g->d0s, q, n, K, sq, g->d0m, scratch);
    memcpy(g->d0s, scratch, n * sizeof *scratch);
    smooth_time(g->d1s, q, n, K, sq, g->d1m, scratch);
    memcpy(g->d1s, scratch, n * sizeof *scratch);

    /* Distances and area of every frame. */
    const double sc = 0.5 * (g->sa + g->sb);
    double omin = INFINITY, omax = -INFINITY;
    size_t open = 0;
    double wmax = 0.0;
    for (size_t k = 0; k < n; k++) {
        const float *W = g->wsum + k * rows, *M = g->msum + k * rows;
        double sw = 0.0, sW = 0.0, sd = 0.0, area = 0.0;
        for (size_t i = 0; i < rows; i++) {
            const double s = g->s_first + (double)i;
            const double dk = g->ds[k];
            area += overlap(s, g->sa + dk, g->sb + dk) * W[i];
            const double om = overlap(s, g->ma + dk, g->mb + dk);
            if (om <= 0.0)
                continue;
            const double delta = g->d0s[k] + g->d1s[k] * s;
            const double wi = W[i], wpos = wi > 0.0 ? wi : 0.0;
            const double c = wi > GAP_MIN_W_PX ? M[i] / wi : delta;
            const double d = fmin(fmax(c - delta, -0.5 * wpos), 0.5 * wpos);
            sw += om;
            sW += om * wi;
            sd += om * d;
        }
        const double wbar = sW / sw, dbar = sd / sw;
        g->right[k] = fmax(0.0, 0.5 * wbar + dbar);
        g->left[k] = fmax(0.0, 0.5 * wbar - dbar);
        g->area[k] = fmax(0.0, area);
        if (wbar > GAP_MIN_W_PX)
            open++;
        wmax = fmax(wmax, wbar);
        const double sk = sc + g->ds[k];
        const double off = g->d0s[k] + g->d1s[k] * sk - (g->d0m + g->d1m * sc);
        g->offset[k] = off;
        omin = fmin(omin, off);
        omax = fmax(omax, off);
    }
    free(col);
    if (wmax < 1.0) {
        gls_diag_set(diag, "no glottis found: the medial glottis never opens "
                     "by more than %.2f px; check the clip or give --roi",
                     wmax);
        return GLS_ENODATA;
    }

    /* Geometry of the mean midline. */
    gls_glottis_geometry *geo = &g->geo;
    const double nrm = sqrt(1.0 + g->d1m * g->d1m);
    const double dx = (g->ux + g->d1m * g->nx) / nrm;
    const double dy = (g->uy + g->d1m * g->ny) / nrm;
    geo->ux = dx;
    geo->uy = dy;
    geo->nx = -dy;
    geo->ny = dx;
    geo->angle_deg = atan2(dx, -dy) * 180.0 / M_PI;
    const double ra = g->d0m + g->d1m * g->sa, rb = g->d0m + g->d1m * g->sb;
    geo->end_a_x = g->cx + g->sa * g->ux + ra * g->nx;
    geo->end_a_y = g->cy + g->sa * g->uy + ra * g->ny;
    geo->end_b_x = g->cx + g->sb * g->ux + rb * g->nx;
    geo->end_b_y = g->cy + g->sb * g->uy + rb * g->ny;
    geo->length_px = len_s * nrm;
    geo->medial_a_px = (g->ma - g->sa) * nrm;
    geo->medial_b_px = (g->mb - g->sa) * nrm;
    geo->gap_ratio = rho;
    geo->drift_px = omax - omin;
    {
        double amin = INFINITY, amax = -INFINITY;
        for (size_t k = 0; k < n; k++) {
            amin = fmin(amin, g->ds[k]);
            amax = fmax(amax, g->ds[k]);
        }
        geo->drift_along_px = amax - amin;
    }
    geo->open_frames = open;
    geo->profiles = rows;
    geo->profile_half_px = (double)g->half;
    geo->bright_gap = g->invert;
    geo->blur_px = g->blur;
    geo->margin_px = (double)g->margin;
    g->finished = 1;
    return GLS_OK;
}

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
    s.offset_px = g->offset;
    return s;
}

size_t gls_glottis_edges(const gls_glottis *g, size_t k, double *xy_left,
                         double *xy_right, int *medial, size_t max)
{
    if (!g->finished || k >= g->n)
        return 0;
    size_t cnt = 0;
    const size_t rows = g->rows;
    for (size_t i = 0; i < rows && cnt < max; i++) {
        const double s = g->s_first + (double)i;
        const double dk = g->ds[k];
        if (s < g->sa + dk || s > g->sb + dk)
            continue;
        const double W = g->wsum[k * rows + i], M = g->msum[k * rows + i];
        const double delta = g->d0s[k] + g->d1s[k] * s;
        const double wpos = W > 0.0 ? W : 0.0;
        const double c = W > GAP_MIN_W_PX ? M / W : delta;
        const double d = fmin(fmax(c - delta, -0.5 * wpos), 0.5 * wpos);
        const double rl = delta + d - 0.5 * wpos, rr = delta + d + 0.5 * wpos;
        const double bx = g->cx + s * g->ux, by = g->cy + s * g->uy;
        xy_left[2 * cnt] = bx + rl * g->nx;
        xy_left[2 * cnt + 1] = by + rl * g->ny;
        xy_right[2 * cnt] = bx + rr * g->nx;
        xy_right[2 * cnt + 1] = by + rr * g->ny;
        if (medial)
            medial[cnt] = s >= g->ma + dk && s <= g->mb + dk;
        cnt++;
    }
    return cnt;
}

void gls_glottis_midline(const gls_glottis *g, size_t k, double x[2],
                         double y[2])
{
    const double dk = k < g->n && g->finished ? g->ds[k] : 0.0;
    const double sv[2] = {g->sa + dk, g->sb + dk};
    for (int e = 0; e < 2; e++) {
        const double s = sv[e];
        const double r = k < g->n && g->finished
                             ? g->d0s[k] + g->d1s[k] * s
                             : g->d0m + g->d1m * s;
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
    const double s = 0.5 * (g->ma + g->mb);
    const double r0 = g->d0m + g->d1m * s;
    const double px = g->cx + s * g->ux + r0 * g->nx;
    const double py = g->cy + s * g->uy + r0 * g->ny;
    const double xhi = (double)(g->w - 1), yhi = (double)(g->h - 1);
    for (size_t k = 0; k < g->n; k++) {
        const uint8_t *f = gls_clip_frame(g->clip, k);
        for (size_t j = 0; j < g->plen; j++) {
            const double r = (double)j - (double)g->half;
            const double x = fmin(fmax(px + r * geo->nx, 0.0), xhi);
            const double y = fmin(fmax(py + r * geo->ny, 0.0), yhi);
            double x0 = floor(x), y0 = floor(y);
            if (x0 > xhi - 1.0)
                x0 = xhi - 1.0;
            if (y0 > yhi - 1.0)
                y0 = yhi - 1.0;
            const double fx = x - x0, fy = y - y0;
            const uint8_t *p = f + (size_t)y0 * g->w + (size_t)x0;
            const double v = (1 - fx) * (1 - fy) * p[0] + fx * (1 - fy) * p[1] +
                             (1 - fx) * fy * p[g->w] + fx * fy * p[g->w + 1];
            out[k * g->plen + j] = (uint8_t)(v + 0.5);
        }
    }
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
