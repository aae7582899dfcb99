/* Segmentations made elsewhere (see glissando/glottis.h, docs/extract.md):
 * per-frame glottis masks (a network's, a hand-corrected one, glissando's
 * own --mask) turned into the per-profile rows that gls_glottis_measure
 * writes, so that the clip-wide steps of glottis_finish.c (drift, the
 * midline, the ends, the medial third, the edges and areas) run on them
 * unchanged.
 *
 * The masks are first made binary (at half their brightest value: a
 * lossy mask video's ringing and a 0/1 label image both pass), each
 * frame's disconnected blobs reduced to the largest elongated one, and
 * the profiles laid across the principal axis of all frames' masks, one
 * per pixel of the video along it. Each profile samples the binary mask
 * bilinearly (in the mask's pixels, scaled to the video's) and its
 * boundaries are where that crosses one half: for a mask drawn on the
 * pixel grid the width is its pixel count, as the mask's area is. */
#include "glottis_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/block.h"

/* A blob is elongated when its principal axes' lengths differ by at
 * least this factor (variances by its square): the glottis is a slit. */
#define BLOB_ELONGATION 2.0

/* Pixels of margin around the masks' union in the profiles' frame. */
#define MASK_MARGIN_PX 3

gls_glottis_masks_info gls_glottis_masks_info_empty(void)
{
    gls_glottis_masks_info i;
    memset(&i, 0, sizeof i);
    i.scale = 1.0;
    return i;
}

/* The masks' brightest value, and how many pixels are grey (neither
 * within 1/16 of it of black nor of it) and bright (within 1/16 of it):
 * a lossy mask video's ringing is a few grey pixels at the edges, a
 * video's tissue is grey nearly everywhere. */
static unsigned masks_levels(const gls_clip *m, size_t *grey, size_t *on,
                             size_t *black)
{
    const size_t total = m->n * m->width * m->height;
    size_t hist[256] = {0};
    for (size_t i = 0; i < total; i++)
        hist[m->data[i]]++;
    unsigned top = 0;
    for (unsigned v = 0; v < 256; v++)
        if (hist[v])
            top = v;
    *grey = *on = 0;
    *black = 0;
    for (unsigned v = 0; v <= top; v++) {
        if (16 * v <= top) {
            *black += hist[v];
            continue;
        }
        if (16 * v < 15 * top)
            *grey += hist[v];
        else
            *on += hist[v];
    }
    return top;
}

/* One blob's pixel count and second moments. */
typedef struct {
    size_t n;
    double sx, sy, sxx, sxy, syy;
} blob_stats;

/* The ratio of a blob's principal variances (major over minor; large
 * for a slit, 1 for a disc). */
static double blob_elongation(const blob_stats *b)
{
    if (b->n < 3)
        return 1.0;
    const double n = (double)b->n, mx = b->sx / n, my = b->sy / n;
    const double a = b->sxx / n - mx * mx + 1.0 / 12.0;
    const double c = b->syy / n - my * my + 1.0 / 12.0;
    const double d = b->sxy / n - mx * my;
    const double t = 0.5 * (a + c), q = sqrt(0.25 * (a - c) * (a - c) + d * d);
    return (t + q) / fmax(t - q, 1e-9);
}

/* Labels the blobs (8-connected) of binary frame f (w x h, non-zero on)
 * into label (1, 2, ...; 0 off) with their stats; stack holds w h.
 * Returns the number of blobs. */
static uint32_t label_blobs(const uint8_t *f, size_t w, size_t h,
                            uint32_t *label, uint32_t *stack,
                            blob_stats *stats)
{
    const size_t npx = w * h;
    memset(label, 0, npx * sizeof *label);
    uint32_t blobs = 0;
    for (size_t p0 = 0; p0 < npx; p0++) {
        if (!f[p0] || label[p0])
            continue;
        blob_stats *b = &stats[blobs++];
        memset(b, 0, sizeof *b);
        size_t top = 0;
        stack[top++] = (uint32_t)p0;
        label[p0] = blobs;
        while (top) {
            const size_t p = stack[--top], x = p % w, y = p / w;
            b->n++;
            b->sx += (double)x;
            b->sy += (double)y;
            b->sxx += (double)x * (double)x;
            b->sxy += (double)x * (double)y;
            b->syy += (double)y * (double)y;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    if ((dx < 0 && x == 0) || (dx > 0 && x + 1 == w) ||
                        (dy < 0 && y == 0) || (dy > 0 && y + 1 == h))
                        continue;
                    const size_t q = (size_t)((ptrdiff_t)p + dy * (ptrdiff_t)w + dx);
                    if (f[q] && !label[q]) {
                        label[q] = blobs;
                        stack[top++] = (uint32_t)q;
                    }
                }
        }
    }
    return blobs;
}

/* What mark_main_blob makes of a frame's pixels. */
enum { BLOB_MAIN = 1, BLOB_OTHER = 2, BLOB_MAIN_ROUND = 3 };

/* Marks the largest elongated blob of binary frame f (0 or 1) BLOB_MAIN
 * and the others BLOB_OTHER (the largest blob BLOB_MAIN_ROUND, if none is
 * elongated, a single blob so if it is not); label, stack and stats as
 * label_blobs. Returns the number of blobs. */
static size_t mark_main_blob(uint8_t *f, size_t w, size_t h, uint32_t *label,
                             uint32_t *stack, blob_stats *stats)
{
    const size_t npx = w * h;
    const uint32_t blobs = label_blobs(f, w, h, label, stack, stats);
    if (blobs == 1 && blob_elongation(&stats[0]) <
                          BLOB_ELONGATION * BLOB_ELONGATION)
        for (size_t p = 0; p < npx; p++)
            f[p] = f[p] ? BLOB_MAIN_ROUND : 0;
    if (blobs < 2)
        return blobs;
    uint32_t best = 0, best_any = 0;
    for (uint32_t b = 0; b < blobs; b++) {
        if (stats[b].n > stats[best_any].n)
            best_any = b;
        const int el = blob_elongation(&stats[b]) >=
                       BLOB_ELONGATION * BLOB_ELONGATION;
        if (el && (best == 0 || stats[b].n > stats[best - 1].n))
            best = b + 1;
    }
    const uint32_t keep = best ? best : best_any + 1;
    for (size_t p = 0; p < npx; p++)
        if (f[p])
            f[p] = label[p] != keep ? BLOB_OTHER : best ? BLOB_MAIN
                                                        : BLOB_MAIN_ROUND;
    return blobs;
}

/* The band along the main blobs' principal axis (all frames'): a blob
 * whose centre lies in it is part of the glottis (an anterior and a
 * posterior opening, a chink), one outside it is not (join_in_band). */
typedef struct {
    double cx, cy, ux, uy;    /* centre and axis (mask px) */
    double s_lo, s_hi;        /* along: the main blobs' extent */
    double r_max;             /* across: their half-width, plus 2 px */
} blob_band;

static int band_of(const uint8_t *bin, size_t n, size_t w, size_t h,
                   uint8_t main, blob_band *b)
{
    const size_t npx = w * h;
    double s0 = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (size_t k = 0; k < n; k++)
        for (size_t p = 0; p < npx; p++)
            if (bin[k * npx + p] == main) {
                const double x = (double)(p % w), y = (double)(p / w);
                s0 += 1.0;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
                syy += y * y;
            }
    if (!(s0 > 0.0))
        return 0;
    b->cx = sx / s0;
    b->cy = sy / s0;
    const double th = 0.5 * atan2(2.0 * (sxy / s0 - b->cx * b->cy),
                                  sxx / s0 - b->cx * b->cx -
                                      (syy / s0 - b->cy * b->cy));
    b->ux = cos(th);
    b->uy = sin(th);
    double lo = INFINITY, hi = -INFINITY, rm = 0.0;
    for (size_t k = 0; k < n; k++)
        for (size_t p = 0; p < npx; p++)
            if (bin[k * npx + p] == main) {
                const double x = (double)(p % w) - b->cx;
                const double y = (double)(p / w) - b->cy;
                const double s = x * b->ux + y * b->uy;
                lo = fmin(lo, s);
                hi = fmax(hi, s);
                rm = fmax(rm, fabs(-x * b->uy + y * b->ux));
            }
    b->s_lo = lo;
    b->s_hi = hi;
    b->r_max = rm + 2.0;
    return 1;
}

/* Frame f's blobs kept (1) where their centre lies in band b, else
 * cleared; returns the pixels cleared. */
static size_t join_in_band(uint8_t *f, size_t w, size_t h, const blob_band *b,
                           uint32_t *label, uint32_t *stack, blob_stats *stats)
{
    const size_t npx = w * h;
    const uint32_t blobs = label_blobs(f, w, h, label, stack, stats);
    uint8_t keep[256];
    size_t dropped = 0;
    for (uint32_t i = 0; i < blobs && i < 256; i++) {
        const double n = (double)stats[i].n;
        const double x = stats[i].sx / n - b->cx, y = stats[i].sy / n - b->cy;
        const double s = x * b->ux + y * b->uy, r = -x * b->uy + y * b->ux;
        /* Past the main blobs' ends by up to their length (the other
         * opening of a glottis closed in its middle), the band widening
         * by 0.15 px a px (the axis's uncertainty that far out). */
        const double len = b->s_hi - b->s_lo;
        const double past = fmax(0.0, fmax(s - b->s_hi, b->s_lo - s));
        keep[i] = past <= len && fabs(r) <= b->r_max + 0.15 * past;
    }
    for (size_t p = 0; p < npx; p++) {
        if (!f[p])
            continue;
        const uint32_t l = label[p] - 1;
        /* beyond 256 blobs (noise, not a mask) only the main one stays */
        const int in = l < 256 ? keep[l] : f[p] != BLOB_OTHER;
        dropped += !in;
        f[p] = in ? 1 : 0;
    }
    return dropped;
}

/* The masks of m made binary (1 at or above thr) into bin, with each
 * frame's blobs reduced to the largest elongated one and those in the
 * band along the clip's axis that those make (an opening in two parts
 * stays whole; a speck or a second structure beside it goes); counts
 * into info. Returns GLS_OK or GLS_ENOMEM. */
static gls_status binarize(const gls_clip *m, unsigned thr, uint8_t *bin,
                           gls_glottis_masks_info *info)
{
    const size_t w = m->width, h = m->height, npx = w * h;
    uint32_t *label = malloc(2 * npx * sizeof *label);
    blob_stats *stats = malloc((npx / 2 + 1) * sizeof *stats);
    if (!label || !stats) {
        free(label);
        free(stats);
        return GLS_ENOMEM;
    }
    for (size_t k = 0; k < m->n; k++) {
        const uint8_t *src = gls_clip_frame(m, k);
        uint8_t *f = bin + k * npx;
        for (size_t p = 0; p < npx; p++)
            f[p] = src[p] >= thr;
        const size_t blobs = mark_main_blob(f, w, h, label, label + npx, stats);
        info->empty_frames += blobs == 0;
        info->multi_blob_frames += blobs > 1;
    }
    /* The band from the elongated main blobs, or if there are none (a
     * glottis that is round in every frame) from the main ones. */
    blob_band band;
    const int have_band = band_of(bin, m->n, w, h, BLOB_MAIN, &band) ||
                          band_of(bin, m->n, w, h, BLOB_MAIN_ROUND, &band);
    for (size_t k = 0; k < m->n && have_band; k++) {
        const size_t d = join_in_band(bin + k * npx, w, h, &band, label,
                                      label + npx, stats);
        info->dropped_px += d;
        info->dropped_frames += d > 0;
    }
    free(label);
    free(stats);
    return GLS_OK;
}

/* Video pixel (x, y) of mask pixel (xm, ym): centres scaled. */
static double to_video(double v, double scale)
{
    return (v + 0.5) * scale - 0.5;
}

/* The profiles' frame from the union of the binary masks: the centroid
 * and the principal axis of all frames' masks (each pixel weighted by
 * the frames it is on), u pointing up, and the extent along and across.
 * Returns 0 if no frame has a pixel on. */
static int union_frame(gls_glottis *g, const uint8_t *bin, size_t mw,
                       size_t mh, double scale)
{
    const size_t npx = mw * mh;
    uint32_t *cnt = calloc(npx, sizeof *cnt);
    if (!cnt)
        return -1;
    for (size_t k = 0; k < g->n; k++)
        for (size_t p = 0; p < npx; p++)
            cnt[p] += bin[k * npx + p];
    double s0 = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (size_t p = 0; p < npx; p++) {
        if (!cnt[p])
            continue;
        const double c = cnt[p], x = to_video((double)(p % mw), scale);
        const double y = to_video((double)(p / mw), scale);
        s0 += c;
        sx += c * x;
        sy += c * y;
        sxx += c * x * x;
        sxy += c * x * y;
        syy += c * y * y;
    }
    if (!(s0 > 0.0)) {
        free(cnt);
        return 0;
    }
    g->cx = sx / s0;
    g->cy = sy / s0;
    const double a = sxx / s0 - g->cx * g->cx, c = syy / s0 - g->cy * g->cy;
    const double d = sxy / s0 - g->cx * g->cy;
    /* The major axis's angle from x; u is it pointing up (y < 0). */
    const double th = 0.5 * atan2(2.0 * d, a - c);
    g->ux = cos(th);
    g->uy = sin(th);
    if (g->uy > 0.0 || (g->uy == 0.0 && g->ux < 0.0)) {
        g->ux = -g->ux;
        g->uy = -g->uy;
    }
    g->nx = -g->uy;
    g->ny = g->ux;
    double smin = INFINITY, smax = -INFINITY, rmax = 0.0;
    for (size_t p = 0; p < npx; p++) {
        if (!cnt[p])
            continue;
        const double x = to_video((double)(p % mw), scale) - g->cx;
        const double y = to_video((double)(p / mw), scale) - g->cy;
        const double s = x * g->ux + y * g->uy, r = x * g->nx + y * g->ny;
        smin = fmin(smin, s);
        smax = fmax(smax, s);
        rmax = fmax(rmax, fabs(r));
    }
    free(cnt);
    /* Half a mask pixel, scaled, past the outermost centres either way. */
    const double pad = 0.5 * scale * M_SQRT2 + MASK_MARGIN_PX;
    g->s_first = floor(smin - pad);
    g->rows = (size_t)(ceil(smax + pad) - g->s_first) + 1;
    g->half = (size_t)ceil(rmax + pad);
    g->plen = 2 * g->half + 1;
    return 1;
}

/* The binary mask f (mw x mh, 0 or 1) at video point (x, y), bilinear in
 * the mask's pixels; 0 outside it. */
static double mask_at(const uint8_t *f, size_t mw, size_t mh, double scale,
                      double x, double y)
{
    const double xm = (x + 0.5) / scale - 0.5, ym = (y + 0.5) / scale - 0.5;
    const double x0 = floor(xm), y0 = floor(ym), fx = xm - x0, fy = ym - y0;
    double v = 0.0;
    for (int dy = 0; dy <= 1; dy++)
        for (int dx = 0; dx <= 1; dx++) {
            const double px = x0 + dx, py = y0 + dy;
            if (px < 0.0 || py < 0.0 || px >= (double)mw || py >= (double)mh)
                continue;
            const double q = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
            v += q * f[(size_t)py * mw + (size_t)px];
        }
    return v;
}

/* Frame k's rows from its binary mask f: on each profile the runs where
 * the sampled mask is at least one half, with their boundaries where it
 * crosses one half (linear between samples), as measure_runs keeps them
 * (glottis_segment.c). prof holds plen values. */
static void mask_rows(gls_glottis *g, size_t k, const uint8_t *f, size_t mw,
                      size_t mh, double scale, double *prof)
{
    const size_t plen = g->plen, off = k * g->rows;
    const double half = (double)g->half;
    for (size_t i = 0; i < g->rows; i++) {
        const double s = g->s_first + (double)i;
        const double bx = g->cx + s * g->ux, by = g->cy + s * g->uy;
        for (size_t j = 0; j < plen; j++) {
            const double r = (double)j - half;
            prof[j] = mask_at(f, mw, mh, scale, bx + r * g->nx, by + r * g->ny);
        }
        double wsum = 0.0, m1 = 0.0, lo = INFINITY, hi = -INFINITY;
        for (size_t j = 0; j < plen; j++) {
            if (prof[j] < 0.5)
                continue;
            size_t b = j;
            while (b + 1 < plen && prof[b + 1] >= 0.5)
                b++;
            /* the layout's margin keeps j > 0 and b + 1 < plen */
            const double xl = j > 0 ? (double)j - (prof[j] - 0.5) /
                                      (prof[j] - prof[j - 1]) : 0.0;
            const double xr = b + 1 < plen ? (double)b + (prof[b] - 0.5) /
                                             (prof[b] - prof[b + 1])
                                           : (double)b;
            const double l = xl - half, rr = xr - half;
            if (rr > l) {
                wsum += rr - l;
                m1 += 0.5 * (rr * rr - l * l);
                lo = fmin(lo, l);
                hi = fmax(hi, rr);
            }
            j = b;
        }
        g->width[off + i] = (float)wsum;
        g->moment1[off + i] = (float)m1;
        g->edge_lo[off + i] = wsum > 0.0 ? (float)lo : 0.0f;
        g->edge_hi[off + i] = wsum > 0.0 ? (float)hi : 0.0f;
    }
}

/* The masks' size against the video's: the same, or the same shape
 * scaled (one factor for both sides, within half a pixel). Sets
 * info->scale; GLS_ERANGE with diag otherwise. */
static gls_status check_size(const gls_clip *m, const gls_clip *v,
                             gls_glottis_masks_info *info, gls_diag *diag)
{
    info->mask_width = m->width;
    info->mask_height = m->height;
    info->scale = 1.0;
    if (!v)
        return GLS_OK;
    if (v->n != m->n) {
        gls_diag_set(diag, "the masks have %zu frames, the video %zu: every "
                     "frame needs its mask", m->n, v->n);
        return GLS_ERANGE;
    }
    const double sx = (double)v->width / (double)m->width;
    const double sy = (double)v->height / (double)m->height;
    if (fabs(sx * (double)m->height - (double)v->height) > 0.5 ||
        fabs(sy * (double)m->width - (double)v->width) > 0.5) {
        gls_diag_set(diag, "the masks are %zux%zu, the video %zux%zu: "
                     "neither the same size nor the same shape scaled",
                     m->width, m->height, v->width, v->height);
        return GLS_ERANGE;
    }
    info->scale = sx;
    return GLS_OK;
}

/* Lays g out for the binary masks and fills its rows; the measurement is
 * then as if every frame had been measured. */
static gls_status plan_from_masks(gls_glottis *g, const uint8_t *bin,
                                  size_t mw, size_t mh, double scale,
                                  gls_diag *diag)
{
    const int got = union_frame(g, bin, mw, mh, scale);
    if (got < 0)
        return GLS_ENOMEM;
    if (got == 0) {
        gls_diag_set(diag, "the masks are empty in every frame: no pixel "
                     "marks a glottis");
        return GLS_ENODATA;
    }
    if (g->rows > 65535 || g->n > SIZE_MAX / g->rows / 16)
        return GLS_ENOMEM;
    g->width = gls_block_alloc(4 * g->n * g->rows * sizeof *g->width);
    double *prof = malloc(g->plen * sizeof *prof);
    if (!g->width || !prof) {
        free(prof);
        return GLS_ENOMEM;
    }
    g->moment1 = g->width + g->n * g->rows;
    g->edge_lo = g->moment1 + g->n * g->rows;
    g->edge_hi = g->edge_lo + g->n * g->rows;
    for (size_t k = 0; k < g->n; k++)
        mask_rows(g, k, bin + k * mw * mh, mw, mh, scale, prof);
    free(prof);
    g->measured = g->n;
    return GLS_OK;
}

/* ---- glissando's own masks: their sub-pixel rows ---------------------- *
 * A mask drawn on the pixel grid has lost where on a pixel its edge lay;
 * glissando's own masks (gls_glottis_mask) carry it beside the pixels,
 * one text a frame: the profiles' frame (as C99 hexadecimal floats, so
 * read back bit for bit) and every profile's width, first moment and
 * outermost boundaries (the bits of the floats glottis_finish.c reads,
 * 8 hex digits each). Read back, the text is used only if the masks'
 * pixels are exactly those it draws: an edited mask is read from its
 * pixels. */

#define MASK_TEXT_HEAD 400

size_t gls_glottis_mask_text_len(const gls_glottis *g)
{
    return MASK_TEXT_HEAD + 4 * 8 * g->rows + 1;
}

/* The text's head: its version, the frame size and the profiles' frame,
 * then the frame number. */
static int text_head(const gls_glottis *g, char *buf, size_t cap)
{
    return snprintf(buf, cap, "glissando-rows-1 %zu %zu %a %a %a %a %a %a %a "
                    "%zu %zu ", g->w, g->h, g->cx, g->cy, g->ux, g->uy, g->nx,
                    g->ny, g->s_first, g->rows, g->half);
}

static uint32_t float_bits(float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

size_t gls_glottis_mask_text(const gls_glottis *g, size_t k, char *buf,
                             size_t cap)
{
    if (!g->width || k >= g->n || cap < gls_glottis_mask_text_len(g))
        return 0;
    int at = text_head(g, buf, cap);
    if (at < 0 || (size_t)at + 32 >= MASK_TEXT_HEAD)
        return 0;
    at += snprintf(buf + at, cap - (size_t)at, "%zu:", k);
    const size_t off = k * g->rows;
    const float *col[4] = {g->width + off, g->moment1 + off, g->edge_lo + off,
                           g->edge_hi + off};
    static const char hex[] = "0123456789abcdef";
    char *p = buf + at;
    for (size_t i = 0; i < g->rows; i++)
        for (int c = 0; c < 4; c++) {
            const uint32_t u = float_bits(col[c][i]);
            for (int d = 7; d >= 0; d--)
                *p++ = hex[(u >> (4 * d)) & 15];
        }
    *p = '\0';
    return (size_t)(p - buf);
}

/* The value of hex digit c, or -1. */
static int hex_digit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

/* Frame k's rows from text t (written by gls_glottis_mask_text for this
 * head and frame k0 + k). Returns 0 if it is not that. */
static int text_rows(gls_glottis *g, size_t k, const char *t, const char *head,
                     size_t head_len, size_t k0)
{
    if (strncmp(t, head, head_len) != 0)
        return 0;
    char *end = NULL;
    const unsigned long long kk = strtoull(t + head_len, &end, 10);
    if (end == t + head_len || *end != ':' || kk != k0 + k)
        return 0;
    const char *p = end + 1;
    if (strlen(p) != 32 * g->rows)
        return 0;
    const size_t off = k * g->rows;
    float *col[4] = {g->width + off, g->moment1 + off, g->edge_lo + off,
                     g->edge_hi + off};
    for (size_t i = 0; i < g->rows; i++)
        for (int c = 0; c < 4; c++) {
            uint32_t u = 0;
            for (int d = 0; d < 8; d++) {
                const int v = hex_digit(*p++);
                if (v < 0)
                    return 0;
                u = u << 4 | (uint32_t)v;
            }
            memcpy(&col[c][i], &u, sizeof u);
        }
    return 1;
}

/* The profiles' frame from the head of text t into g; its length into
 * *len. Returns 0 if t is not such a text for w x h frames. */
static int text_frame(gls_glottis *g, const char *t, size_t *len)
{
    size_t w = 0, h = 0, rows = 0, half = 0;
    int used = 0;
    if (sscanf(t, "glissando-rows-1 %zu %zu %la %la %la %la %la %la %la %zu "
               "%zu %n", &w, &h, &g->cx, &g->cy, &g->ux, &g->uy, &g->nx,
               &g->ny, &g->s_first, &rows, &half, &used) != 11 || used <= 0)
        return 0;
    if (w != g->w || h != g->h || rows == 0 || rows > 65535 || half == 0 ||
        half > 65535 || !isfinite(g->cx) || !isfinite(g->cy) ||
        !isfinite(g->s_first) || fabs(hypot(g->ux, g->uy) - 1.0) > 1e-6)
        return 0;
    g->rows = rows;
    g->half = half;
    g->plen = 2 * half + 1;
    *len = (size_t)used;
    /* the head as gls_glottis_mask_text writes it, or not ours */
    char again[MASK_TEXT_HEAD];
    const int n = text_head(g, again, sizeof again);
    return n > 0 && (size_t)n == *len && strncmp(again, t, *len) == 0;
}

/* The rows of every frame from glissando's texts (texts[k] for frame k),
 * if every frame has one and the binary masks bin (0 or 1, w x h) are
 * exactly what they draw. Returns 1 (g planned and measured), 0 (not
 * usable: g untouched but for its frame) or -1 (out of memory). */
static int plan_from_texts(gls_glottis *g, const char *const *texts,
                           const uint8_t *bin)
{
    size_t head_len = 0;
    if (!texts || !texts[0] || !text_frame(g, texts[0], &head_len))
        return 0;
    char *end = NULL;
    const unsigned long long k0 = strtoull(texts[0] + head_len, &end, 10);
    if (g->n > SIZE_MAX / g->rows / 16)
        return 0;
    g->width = gls_block_alloc(4 * g->n * g->rows * sizeof *g->width);
    uint8_t *drawn = malloc(g->w * g->h);
    if (!g->width || !drawn) {
        free(drawn);
        return -1;
    }
    g->moment1 = g->width + g->n * g->rows;
    g->edge_lo = g->moment1 + g->n * g->rows;
    g->edge_hi = g->edge_lo + g->n * g->rows;
    int ok = 1;
    const size_t npx = g->w * g->h;
    for (size_t k = 0; k < g->n && ok; k++) {
        ok = texts[k] && text_rows(g, k, texts[k], texts[0], head_len,
                                   (size_t)k0);
        if (!ok)
            break;
        gls_glottis_mask(g, k, drawn);
        for (size_t p = 0; p < npx && ok; p++)
            ok = (drawn[p] != 0) == (bin[k * npx + p] != 0);
    }
    free(drawn);
    if (!ok) {
        free(g->width);
        g->width = g->moment1 = g->edge_lo = g->edge_hi = NULL;
        return 0;
    }
    g->measured = g->n;
    return 1;
}

/* Checks the masks' values: some glottis, two levels. Sets the threshold
 * and grey count of info. */
static gls_status check_values(const gls_clip *m, gls_glottis_masks_info *info,
                               gls_diag *diag)
{
    size_t grey = 0, on = 0, black = 0;
    const unsigned top = masks_levels(m, &grey, &on, &black);
    info->grey_px = grey;
    if (top == 0) {
        gls_diag_set(diag, "the masks are empty in every frame (all %zu "
                     "frames black): no pixel marks a glottis", m->n);
        return GLS_ENODATA;
    }
    /* Two levels, black and the brightest, with fewer grey pixels than
     * either (a glottis is a small part of the frame). */
    if (grey > on || grey > black) {
        gls_diag_set(diag, "the masks are not binary: %zu of their pixels "
                     "are grey (between 1/16 and 15/16 of the brightest, %u) "
                     "against %zu bright and %zu black; a mask is black with "
                     "the glottis white (or any non-zero value): is this the "
                     "video?", grey, top, on, black);
        return GLS_EFORMAT;
    }
    const size_t total = m->n * m->width * m->height;
    if (on > total / 2) {
        gls_diag_set(diag, "the masks are white in %.0f %% of their pixels: "
                     "a mask is black with the glottis white; are they "
                     "inverted?", 100.0 * (double)on / (double)total);
        return GLS_EFORMAT;
    }
    info->threshold = top / 2 + 1;
    return GLS_OK;
}

/* The masks made binary, as they are, into bin (for the texts' check). */
static void binary_as_is(const gls_clip *m, unsigned thr, uint8_t *bin)
{
    const size_t total = m->n * m->width * m->height;
    for (size_t i = 0; i < total; i++)
        bin[i] = m->data[i] >= thr;
}

gls_status gls_glottis_from_masks(const gls_clip *masks, const gls_clip *video,
                                  const char *const *texts,
                                  const gls_glottis_options *o,
                                  gls_glottis_masks_info *info,
                                  gls_glottis **out, gls_diag *diag)
{
    *out = NULL;
    gls_glottis_masks_info local = gls_glottis_masks_info_empty();
    if (!info)
        info = &local;
    *info = gls_glottis_masks_info_empty();
    if (!masks || masks->n < 2) {
        gls_diag_set(diag, "the masks have %zu frame%s; at least 2 are "
                     "needed (better: several glottal cycles)",
                     masks ? masks->n : 0, masks && masks->n == 1 ? "" : "s");
        return GLS_ENODATA;
    }
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    const size_t w = video ? video->width : masks->width;
    const size_t h = video ? video->height : masks->height;
    gls_status st = check_size(masks, video, info, diag);
    if (st == GLS_OK)
        st = gls_glottis_options_check(&opt, w, h, diag);
    if (st == GLS_OK)
        st = check_values(masks, info, diag);
    if (st != GLS_OK)
        return st;
    const size_t mw = masks->width, mh = masks->height;
    uint8_t *bin = gls_block_alloc(masks->n * mw * mh);
    gls_glottis *g = calloc(1, sizeof *g);
    if (!bin || !g) {
        free(bin);
        free(g);
        gls_diag_set(diag, "out of memory reading the masks");
        return GLS_ENOMEM;
    }
    g->clip = video;
    g->o = opt;
    g->w = w;
    g->h = h;
    g->n = masks->n;
    g->rx1 = w;
    g->ry1 = h;
    g->geo.roi_w = (double)w;
    g->geo.roi_h = (double)h;
    g->lev.gap = 0.0; /* the contrast is the video's, not the masks' */
    g->lev.fold = 0.0;
    int from_text = 0;
    if (texts && info->scale == 1.0) {
        binary_as_is(masks, info->threshold, bin);
        from_text = plan_from_texts(g, texts, bin);
        st = from_text < 0 ? GLS_ENOMEM : GLS_OK;
        info->subpixel_rows = from_text > 0;
    }
    if (st == GLS_OK && !from_text)
        st = binarize(masks, info->threshold, bin, info);
    if (st == GLS_OK && !from_text)
        st = plan_from_masks(g, bin, mw, mh, info->scale, diag);
    free(bin);
    if (st == GLS_OK)
        st = gls_glottis_finish(g, diag);
    if (st != GLS_OK) {
        if (st == GLS_ENOMEM)
            gls_diag_set(diag, "out of memory reading the masks");
        gls_glottis_free(g);
        return st;
    }
    g->geo.gap_ratio = NAN;
    g->geo.contrast = NAN;
    *out = g;
    return GLS_OK;
}

/* Pearson's r of a and b (n values); NAN if either is constant. */
static double correlation(const double *a, const double *b, size_t n)
{
    double ma = 0.0, mb = 0.0;
    for (size_t k = 0; k < n; k++) {
        ma += a[k];
        mb += b[k];
    }
    ma /= (double)n;
    mb /= (double)n;
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (size_t k = 0; k < n; k++) {
        sab += (a[k] - ma) * (b[k] - mb);
        saa += (a[k] - ma) * (a[k] - ma);
        sbb += (b[k] - mb) * (b[k] - mb);
    }
    return saa > 0.0 && sbb > 0.0 ? sab / sqrt(saa * sbb) : NAN;
}

static int cmp_double(const void *pa, const void *pb)
{
    const double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* The median of |a[k + off] - b[k]| over n frames; scratch holds n. */
static double median_abs_diff(const double *a, const double *b, size_t n,
                              double *scratch)
{
    for (size_t k = 0; k < n; k++)
        scratch[k] = fabs(a[k] - b[k]);
    qsort(scratch, n, sizeof *scratch, cmp_double);
    return n % 2 ? scratch[n / 2] : 0.5 * (scratch[n / 2 - 1] + scratch[n / 2]);
}

/* The distance of point (x, y) from the segment a-b. */
static double segment_distance(double x, double y, double ax, double ay,
                               double bx, double by)
{
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    double t = l2 > 0.0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0.0;
    t = fmin(fmax(t, 0.0), 1.0);
    return hypot(x - ax - t * dx, y - ay - t * dy);
}

gls_status gls_glottis_compare(const gls_glottis *own, const gls_glottis *ext,
                               size_t offset, gls_glottis_agreement *out)
{
    memset(out, 0, sizeof *out);
    const gls_glottis_series a = gls_glottis_get_series(own);
    const gls_glottis_series b = gls_glottis_get_series(ext);
    if (b.n < 2 || offset > a.n || b.n > a.n - offset)
        return GLS_EINVAL;
    const size_t n = b.n;
    double *scratch = malloc(n * sizeof *scratch);
    if (!scratch)
        return GLS_ENOMEM;
    out->frames = n;
    out->area_r = correlation(a.area_px2 + offset, b.area_px2, n);
    out->left_median_px = median_abs_diff(a.left_px + offset, b.left_px, n,
                                          scratch);
    out->right_median_px = median_abs_diff(a.right_px + offset, b.right_px, n,
                                           scratch);
    free(scratch);
    const gls_glottis_geometry *ga = gls_glottis_get_geometry(own);
    const gls_glottis_geometry *gb = gls_glottis_get_geometry(ext);
    double d = fabs(ga->angle_deg - gb->angle_deg);
    d = fmod(d, 180.0);
    out->angle_deg = fmin(d, 180.0 - d);
    /* The external glottis's medial centre against the video's glottis
     * (its midline between the ends). */
    const double t = 0.5 * (gb->medial_a_px + gb->medial_b_px);
    const double cx = gb->end_a_x + t * gb->ux, cy = gb->end_a_y + t * gb->uy;
    out->centre_px = segment_distance(cx, cy, ga->end_a_x, ga->end_a_y,
                                      ga->end_b_x, ga->end_b_y);
    out->own_length_px = ga->length_px;
    return GLS_OK;
}
