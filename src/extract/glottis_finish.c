/* The clip-wide steps after segmentation (see glottis_private.h,
 * docs/extract.md): drift, the midline (principal axis of all frames'
 * masks), the glottal ends (the masks' measured extent), the medial
 * third, and every frame's edge distances, partial areas and length. */
#include "glottis_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A frame is open in the medial third above this mean width (px). */
#define OPEN_W_PX 0.5

/* Overlap of the 1-px slice about s with [a, b]. */
static double overlap(double s, double a, double b)
{
    const double lo = fmax(s - 0.5, a), hi = fmin(s + 0.5, b);
    return hi > lo ? hi - lo : 0.0;
}

/* Weighted local straight-line fit in time of y over +-K frames, its
 * value at every frame into out (K = 0: the weighted mean everywhere). */
static void smooth_time(const double *y, const double *w, size_t n, size_t K,
                        double *out)
{
    double sw = 0.0, swy = 0.0;
    for (size_t k = 0; k < n; k++) {
        sw += w[k];
        swy += w[k] * y[k];
    }
    const double mean = sw > 0.0 ? swy / sw : 0.0;
    for (size_t k = 0; k < n; k++) {
        if (K == 0) {
            out[k] = mean;
            continue;
        }
        const size_t a = k > K ? k - K : 0, b = k + K < n ? k + K : n - 1;
        double s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
        for (size_t t = a; t <= b; t++) {
            const double x = (double)t - (double)k;
            s0 += w[t];
            s1 += w[t] * x;
            s2 += w[t] * x * x;
            t0 += w[t] * y[t];
            t1 += w[t] * x * y[t];
        }
        const double det = s0 * s2 - s1 * s1;
        if (s0 > 0.0 && det > 1e-9 * s0 * s2)
            out[k] = (t0 * s2 - t1 * s1) / det;
        else
            out[k] = s0 > 0.0 ? t0 / s0 : mean;
    }
}

/* Drift across and along the axis: every frame's mask centroid followed
 * in time over +-K frames (K = 0: none). scratch holds 4 n. */
static void follow_drift(gls_glottis *g, size_t K, double *scratch)
{
    const size_t n = g->n, rows = g->rows;
    double *A = scratch, *ms = A + n, *mr = ms + n, *fit = mr + n;
    double sA = 0.0, sS = 0.0, sR = 0.0;
    for (size_t k = 0; k < n; k++) {
        double a = 0.0, as = 0.0, ar = 0.0;
        for (size_t i = 0; i < rows; i++) {
            const double W = g->width[k * rows + i];
            a += W;
            as += W * (g->s_first + (double)i);
            ar += g->moment1[k * rows + i];
        }
        A[k] = a;
        ms[k] = a > 0.0 ? as / a : 0.0;
        mr[k] = a > 0.0 ? ar / a : 0.0;
        sA += a;
        sS += as;
        sR += ar;
    }
    const double s_mean = sA > 0.0 ? sS / sA : 0.0;
    const double r_mean = sA > 0.0 ? sR / sA : 0.0;
    smooth_time(ms, A, n, K, fit);
    for (size_t k = 0; k < n; k++)
        g->drift_s[k] = K ? fit[k] - s_mean : 0.0;
    smooth_time(mr, A, n, K, fit);
    for (size_t k = 0; k < n; k++)
        g->drift_r[k] = K ? fit[k] - r_mean : 0.0;
}

/* The principal axis of the masks of frames [k0, k1) in the drift-free
 * frame, as r = *r0 + *slope * s: the width-weighted straight line
 * through the gap's centres (for an elongated gap the principal axis).
 * Returns the total area, 0 if nothing is open. */
static double fit_midline(const gls_glottis *g, size_t k0, size_t k1,
                          double *r0, double *slope)
{
    const size_t rows = g->rows;
    double s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
    for (size_t k = k0; k < k1; k++)
        for (size_t i = 0; i < rows; i++) {
            const double W = g->width[k * rows + i];
            if (!(W > 0.0))
                continue;
            const double s = g->s_first + (double)i - g->drift_s[k];
            const double M = g->moment1[k * rows + i] - W * g->drift_r[k];
            s0 += W;
            s1 += W * s;
            s2 += W * s * s;
            t0 += M;
            t1 += M * s;
        }
    const double det = s0 * s2 - s1 * s1;
    if (!(s0 > 0.0) || !(det > 1e-9 * s0 * s2)) {
        *r0 = s0 > 0.0 ? t0 / s0 : 0.0;
        *slope = 0.0;
        return s0;
    }
    *slope = (t1 * s0 - t0 * s1) / det;
    *r0 = (t0 - *slope * s1) / s0;
    return s0;
}

/* The glottal ends: the first and last profile (drift-free) open in at
 * least 1 % of the frames (and in 1), as slice edges. hist holds rows. */
static int glottal_ends(gls_glottis *g, double *hist)
{
    const size_t n = g->n, rows = g->rows;
    memset(hist, 0, rows * sizeof *hist);
    for (size_t k = 0; k < n; k++)
        for (size_t i = 0; i < rows; i++) {
            if (!(g->width[k * rows + i] > 0.0f))
                continue;
            const double fi = floor((double)i - g->drift_s[k] + 0.5);
            if (fi >= 0.0 && fi < (double)rows)
                hist[(size_t)fi] += 1.0;
        }
    const double need = fmax(1.0, ceil(0.01 * (double)n));
    ptrdiff_t first = -1, last = -1;
    for (size_t i = 0; i < rows; i++)
        if (hist[i] >= need) {
            if (first < 0)
                first = (ptrdiff_t)i;
            last = (ptrdiff_t)i;
        }
    if (first < 0)
        return 0;
    g->end_a_s = g->s_first + (double)first - 0.5;
    g->end_b_s = g->s_first + (double)last + 0.5;
    const double len = g->end_b_s - g->end_a_s;
    g->medial_a_s = g->end_a_s + len / 3.0;
    g->medial_b_s = g->end_a_s + 2.0 * len / 3.0;
    return 1;
}

/* Frame k's medial-third edge distances, partial areas and length. */
static void frame_edges(gls_glottis *g, size_t k)
{
    const size_t rows = g->rows;
    const float *W = g->width + k * rows, *M = g->moment1 + k * rows;
    const float *lo = g->edge_lo + k * rows, *hi = g->edge_hi + k * rows;
    const double dk = g->drift_s[k];
    double sw = 0.0, sl = 0.0, sr = 0.0, area = 0.0, al = 0.0;
    ptrdiff_t first = -1, last = -1;
    for (size_t i = 0; i < rows; i++) {
        const double s = g->s_first + (double)i;
        const double m = g->mid_r0 + g->mid_slope * (s - dk) + g->drift_r[k];
        const double om = overlap(s - dk, g->medial_a_s, g->medial_b_s);
        sw += om;
        if (!(W[i] > 0.0f))
            continue;
        if (first < 0)
            first = (ptrdiff_t)i;
        last = (ptrdiff_t)i;
        const double w = W[i], d = M[i] / w - m;
        sl += om * fmax(0.0, 0.5 * w - d);
        sr += om * fmax(0.0, 0.5 * w + d);
        area += w;
        /* The part left of the midline, exact for one run per profile. */
        const double span = (double)hi[i] - (double)lo[i];
        const double f = span > 0.0 ? fmin(fmax((m - lo[i]) / span, 0.0), 1.0)
                                    : (m > lo[i] ? 1.0 : 0.0);
        al += w * f;
    }
    g->left[k] = sw > 0.0 ? sl / sw : 0.0;
    g->right[k] = sw > 0.0 ? sr / sw : 0.0;
    g->area[k] = area;
    g->area_left[k] = al;
    g->area_right[k] = area - al;
    g->length[k] = first < 0 ? 0.0 : (double)(last - first + 1);
    g->offset[k] = g->drift_r[k];
}

/* A given midline, in the profiles' frame; GLS_ERANGE if it runs across
 * the glottis. */
static gls_status given_midline(gls_glottis *g, gls_diag *diag)
{
    double ss[2], rr[2];
    for (int e = 0; e < 2; e++) {
        const double dx = g->o.midline_x[e] - g->cx;
        const double dy = g->o.midline_y[e] - g->cy;
        ss[e] = dx * g->ux + dy * g->uy;
        rr[e] = dx * g->nx + dy * g->ny;
    }
    if (fabs(ss[1] - ss[0]) < 0.5 * hypot(ss[1] - ss[0], rr[1] - rr[0])) {
        gls_diag_set(diag, "the given midline runs more than 60 degrees off "
                     "the glottis found (%.1f deg from the vertical); give "
                     "two points along the glottis",
                     atan2(g->ux, -g->uy) * 180.0 / M_PI);
        return GLS_ERANGE;
    }
    g->mid_slope = (rr[1] - rr[0]) / (ss[1] - ss[0]);
    g->mid_r0 = rr[0] - g->mid_slope * ss[0];
    return GLS_OK;
}

/* How far the midlines of the clip's two halves differ (quality). */
static void midline_stability(gls_glottis *g)
{
    const size_t h = g->n / 2;
    double a0, a1, b0, b1;
    const double wa = fit_midline(g, 0, h, &a0, &a1);
    const double wb = fit_midline(g, h, g->n, &b0, &b1);
    if (!(wa > 0.0) || !(wb > 0.0) || g->o.have_midline) {
        g->geo.midline_stability_deg = g->o.have_midline ? 0.0 : NAN;
        g->geo.midline_stability_px = g->o.have_midline ? 0.0 : NAN;
        return;
    }
    g->geo.midline_stability_deg = fabs(atan(a1) - atan(b1)) * 180.0 / M_PI;
    const double sc = 0.5 * (g->medial_a_s + g->medial_b_s);
    g->geo.midline_stability_px = fabs((a0 + a1 * sc) - (b0 + b1 * sc));
}

static void set_geometry(gls_glottis *g)
{
    gls_glottis_geometry *geo = &g->geo;
    const size_t n = g->n;
    const double nrm = sqrt(1.0 + g->mid_slope * g->mid_slope);
    const double dx = (g->ux + g->mid_slope * g->nx) / nrm;
    const double dy = (g->uy + g->mid_slope * g->ny) / nrm;
    geo->ux = dx;
    geo->uy = dy;
    geo->nx = -dy;
    geo->ny = dx;
    geo->angle_deg = atan2(dx, -dy) * 180.0 / M_PI;
    const double ra = g->mid_r0 + g->mid_slope * g->end_a_s;
    const double rb = g->mid_r0 + g->mid_slope * g->end_b_s;
    geo->end_a_x = g->cx + g->end_a_s * g->ux + ra * g->nx;
    geo->end_a_y = g->cy + g->end_a_s * g->uy + ra * g->ny;
    geo->end_b_x = g->cx + g->end_b_s * g->ux + rb * g->nx;
    geo->end_b_y = g->cy + g->end_b_s * g->uy + rb * g->ny;
    geo->length_px = (g->end_b_s - g->end_a_s) * nrm;
    geo->medial_a_px = (g->medial_a_s - g->end_a_s) * nrm;
    geo->medial_b_px = (g->medial_b_s - g->end_a_s) * nrm;
    geo->gap_ratio = g->lev.fold > 0.0 ? g->lev.gap / g->lev.fold : 0.0;
    geo->contrast = 1.0 - geo->gap_ratio;
    double omin = INFINITY, omax = -INFINITY, amin = INFINITY, amax = -INFINITY;
    size_t open = 0, seg = 0;
    for (size_t k = 0; k < n; k++) {
        omin = fmin(omin, g->drift_r[k]);
        omax = fmax(omax, g->drift_r[k]);
        amin = fmin(amin, g->drift_s[k]);
        amax = fmax(amax, g->drift_s[k]);
        open += g->left[k] + g->right[k] > OPEN_W_PX;
        seg += g->area[k] > 0.0;
    }
    geo->drift_px = omax - omin;
    geo->drift_along_px = amax - amin;
    geo->open_frames = open;
    geo->segmented_frames = seg;
    geo->profiles = g->rows;
    geo->profile_half_px = (double)g->half;
    geo->bright_gap = g->invert;
}

/* Whether the dark region found behaves as a glottis does over the
 * clip: its area opens and closes (changes by more than 2 % of its
 * largest from one frame to the next in at least a fifth of the frames:
 * a scrolling pattern or a counter's digits do not), and it does so
 * smoothly (the area's frame-to-frame correlation is at least 0.2: even
 * the shortest real clips, 30 frames of a few cycles, give 0.4 or more,
 * while sensor noise or a noise clip gives about 0). Says why not in
 * diag. Clips under 8 frames are not judged. */
static gls_status vibrates(const gls_glottis *g, gls_diag *diag)
{
    const size_t n = g->n;
    if (n < 8)
        return GLS_OK;
    double amax = 0.0, mean = 0.0;
    for (size_t k = 0; k < n; k++) {
        amax = fmax(amax, g->area[k]);
        mean += g->area[k];
    }
    mean /= (double)n;
    size_t moved = 0;
    double c0 = 0.0, c1 = 0.0;
    for (size_t k = 0; k < n; k++) {
        const double d = g->area[k] - mean;
        c0 += d * d;
        if (k > 0) {
            c1 += d * (g->area[k - 1] - mean);
            moved += fabs(g->area[k] - g->area[k - 1]) > 0.02 * amax;
        }
    }
    if (!(amax > 0.0) || (double)moved < 0.2 * (double)(n - 1)) {
        gls_diag_set(diag, "no glottis found: the dark region found does not "
                     "open and close (its area changes in %zu of %zu frames)",
                     moved, n - 1);
        return GLS_ENODATA;
    }
    const double r1 = c1 / c0;
    if (!(r1 >= 0.2)) {
        gls_diag_set(diag, "no glottis found: the dark region found changes "
                     "from frame to frame as noise does, not as vibrating "
                     "folds (frame-to-frame correlation of its area %.2f)", r1);
        return GLS_ENODATA;
    }
    return GLS_OK;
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
    g->res = calloc(9 * n + 4 * n + rows, sizeof *g->res);
    if (!g->res) {
        gls_diag_set(diag, "out of memory finishing the extraction");
        return GLS_ENOMEM;
    }
    g->left = g->res;
    g->right = g->left + n;
    g->area = g->right + n;
    g->area_left = g->area + n;
    g->area_right = g->area_left + n;
    g->length = g->area_right + n;
    g->offset = g->length + n;
    g->drift_r = g->offset + n;
    g->drift_s = g->drift_r + n;
    double *scratch = g->drift_s + n; /* 4 n + rows */
    /* Drift is followed only over clips longer than four windows: in a
     * shorter one a window holds so few cycles that the fit would follow
     * the opening pattern itself. */
    const size_t K = n >= 4 * g->o.drift_window + 1 ? g->o.drift_window : 0;
    follow_drift(g, g->o.have_midline ? 0 : K, scratch);
    if (!(fit_midline(g, 0, n, &g->mid_r0, &g->mid_slope) > 0.0) ||
        !glottal_ends(g, scratch)) {
        gls_diag_set(diag, "no glottis found: no frame shows an open gap");
        return GLS_ENODATA;
    }
    if (g->o.have_midline) {
        const gls_status st = given_midline(g, diag);
        if (st != GLS_OK)
            return st;
    }
    for (size_t k = 0; k < n; k++)
        frame_edges(g, k);
    const gls_status vst = vibrates(g, diag);
    if (vst != GLS_OK)
        return vst;
    set_geometry(g);
    midline_stability(g);
    g->finished = 1;
    return GLS_OK;
}
