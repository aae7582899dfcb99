/* Finding the glottis in a clip (see glottis_private.h, docs/extract.md):
 * the dark, elongated, connected gap between brighter folds whose size
 * changes over the clip; and learning its brightness and the folds'. */
#include "glottis_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef GLS_GLOTTIS_DEBUG
#include <stdio.h>
#endif

#include "common/block.h"

/* A pixel is dark when it is this much darker than the tissue around it
 * (1 - I / tissue): the gap reaches 0.6-0.85 in real clips, shading on
 * the folds 0.1-0.25. The regions are looked for at several such levels
 * (a component tree, as MSER): at a low one the glottis may merge with a
 * dark surround, at a high one its faint parts drop out. */
static const double DARK_LEVELS[] = {0.35, 0.45, 0.55, 0.65, 0.75};
#define N_DARK_LEVELS (sizeof DARK_LEVELS / sizeof DARK_LEVELS[0])
/* Side of the blocks whose 70th percentile gives the tissue level. */
#define BLOCK_PX 16
/* Components smaller than this (px) are not candidates. */
#define MIN_AREA_PX 12
/* The sampled frames, smoothed, are kept for the search's passes over
 * them while they take at most this many bytes (else smoothed again at
 * each pass: the same numbers). */
#define CACHE_BYTES ((size_t)64 << 20)
/* At most this many candidate components are followed over the frames. */
#define MAX_CANDIDATES 512
/* A glottis changes its dark area over the clip at least this much
 * ((90th - 10th percentile) / 90th percentile of the area over frames):
 * static shadows and the field's edge stay near 0, noise near 0.1. */
#define MIN_AREA_CHANGE 0.25
/* and is at least this elongated (square root of the ratio of its
 * principal moments). */
#define MIN_ELONGATION 1.8
/* A parent in the component tree continues the glottis if its axis is
 * within this angle (degrees) of the chosen component's. */
#define PARENT_DEG 10.0

typedef struct {
    size_t area, border, label;
    double sdark;             /* sum of the deepest darkness */
    double m[6];              /* weighted moments: w, wx, wy, wxx, wxy, wyy */
    double u[5];              /* unweighted: x, y, xx, xy, yy */
    double change, elong, score;
} candidate;

/* Scratch of the search, over the region searched (rw x rh = np px). */
typedef struct {
    size_t rw, rh, np, K;
    size_t *frames;           /* K sampled frame indices */
    float *gain;              /* K: frame brightness */
    float *a, *t1, *t2;       /* np: scratch */
    uint16_t *sm;             /* K * np (or np without a cache): the
                                 smoothed frames, 16 times their value */
    uint16_t *col;            /* rw: a row of column sums */
    uint8_t *cached;          /* K: frame j is in sm (this pass) */
    int cache;                /* sm holds all K frames */
    uint32_t *member;         /* np: the candidates' pixels */
    float *tissue;            /* np: tissue level */
    float *dmax;              /* np: deepest darkness over the frames */
    uint16_t *ndark;          /* np: frames in which the pixel is dark */
    int32_t *label;           /* np: component (-1 none) */
    uint32_t *queue;          /* np */
    candidate *cand;          /* MAX_CANDIDATES */
    size_t ncand;
    uint32_t *counts;         /* MAX_CANDIDATES * K dark areas */
    uint8_t *best;            /* np: the best candidate's pixels */
    candidate best_cand;
} search;

static void search_free(search *s)
{
    free(s->frames);
    free(s->gain);
    free(s->a);
    free(s->sm);
    free(s->col);
    free(s->cached);
    free(s->member);
    free(s->t1);
    free(s->t2);
    free(s->tissue);
    free(s->dmax);
    free(s->ndark);
    free(s->label);
    free(s->queue);
    free(s->cand);
    free(s->counts);
    free(s->best);
}

static gls_status search_alloc(search *s, const gls_glottis *g)
{
    memset(s, 0, sizeof *s);
    s->rw = g->rx1 - g->rx0;
    s->rh = g->ry1 - g->ry0;
    s->np = s->rw * s->rh;
    const size_t want = g->o.locate_frames ? g->o.locate_frames : 64;
    s->K = g->n < want ? g->n : want;
    s->frames = malloc(s->K * sizeof *s->frames);
    s->gain = malloc(s->K * sizeof *s->gain);
    s->a = malloc(s->np * sizeof *s->a);
    s->t1 = malloc(s->np * sizeof *s->t1);
    s->t2 = malloc(s->np * sizeof *s->t2);
    s->tissue = malloc(s->np * sizeof *s->tissue);
    s->dmax = malloc(s->np * sizeof *s->dmax);
    s->ndark = malloc(s->np * sizeof *s->ndark);
    s->label = malloc(s->np * sizeof *s->label);
    s->queue = malloc(s->np * sizeof *s->queue);
    s->cand = malloc(MAX_CANDIDATES * sizeof *s->cand);
    s->counts = malloc(MAX_CANDIDATES * s->K * sizeof *s->counts);
    s->best = calloc(s->np, 1);
    s->cache = s->K <= CACHE_BYTES / sizeof *s->sm / s->np;
    s->sm = gls_block_alloc((s->cache ? s->K : 1) * s->np * sizeof *s->sm);
    s->col = malloc(s->rw * sizeof *s->col);
    s->cached = calloc(s->K, 1);
    s->member = malloc(s->np * sizeof *s->member);
    if (!s->best || !s->frames || !s->gain || !s->a || !s->t1 || !s->t2 || !s->tissue ||
        !s->dmax || !s->ndark || !s->label || !s->queue || !s->cand ||
        !s->counts || !s->sm || !s->col || !s->cached || !s->member)
        return GLS_ENOMEM;
    for (size_t j = 0; j < s->K; j++)
        s->frames[j] = glottis_sample_frame(g, j, s->K);
    return GLS_OK;
}

/* Frame f over the region, inverted if asked, smoothed by the 3 x 3
 * binomial of glottis_smooth3 (edges clamped), into out as 16 times its
 * value: the weights are integers over 16, so the sums are exact
 * integers, and (float)out / 16 is what glottis_smooth3 gives on the
 * frame as floats, bit for bit. */
static void smooth_frame(const gls_glottis *g, search *s, const uint8_t *f,
                         uint16_t *out)
{
    const size_t rw = s->rw, rh = s->rh;
    uint16_t *col = s->col;
    for (size_t y = 0; y < rh; y++) {
        const uint8_t *b = f + (y + g->ry0) * g->w + g->rx0;
        const uint8_t *a = y > 0 ? b - g->w : b;
        const uint8_t *c = y + 1 < rh ? b + g->w : b;
        for (size_t x = 0; x < rw; x++) {
            /* inverted: (255 - a) + 2 (255 - b) + (255 - c) */
            const int v = a[x] + 2 * b[x] + c[x];
            col[x] = (uint16_t)(g->invert ? 1020 - v : v);
        }
        uint16_t *o = out + y * rw;
        o[0] = (uint16_t)(3 * col[0] + col[1]);
        for (size_t x = 1; x + 1 < rw; x++)
            o[x] = (uint16_t)(col[x - 1] + 2 * col[x] + col[x + 1]);
        o[rw - 1] = (uint16_t)(col[rw - 2] + 3 * col[rw - 1]);
    }
}

/* Sampled frame j, smoothed (see smooth_frame): from the cache once it
 * holds it for this pass. */
static const uint16_t *smoothed(const gls_glottis *g, search *s, size_t j)
{
    uint16_t *out = s->cache ? s->sm + j * s->np : s->sm;
    if (!s->cache || !s->cached[j]) {
        smooth_frame(g, s, gls_clip_frame(g->clip, s->frames[j]), out);
        s->cached[j] = (uint8_t)s->cache;
    }
    return out;
}

/* The mean of a smoothed frame (at least 1). */
static double frame_mean(const search *s, const uint16_t *a)
{
    uint64_t sum = 0;
    for (size_t i = 0; i < s->np; i++)
        sum += a[i];
    /* Exact: what the sum of the float values gives. */
    const double m = (double)sum / 16.0 / (double)s->np;
    return m > 1.0 ? m : 1.0;
}

/* The tissue level of every pixel from the clip's mean image (in s->t2):
 * the 70th percentile of each block, raised to the brightest of its 3 x 3
 * neighbouring blocks (so that a gap wider than a block still sees the
 * folds beside it; a block's 70th percentile ignores small highlights),
 * interpolated bilinearly between block centres. */
static void tissue_level(search *s)
{
    const size_t rw = s->rw, rh = s->rh;
    const size_t bw = (rw + BLOCK_PX - 1) / BLOCK_PX;
    const size_t bh = (rh + BLOCK_PX - 1) / BLOCK_PX;
    float *blk = s->t1, *blk2 = s->t1 + bw * bh;
    float *buf = s->a; /* scratch for one block */
    for (size_t by = 0; by < bh; by++)
        for (size_t bx = 0; bx < bw; bx++) {
            size_t c = 0;
            for (size_t y = by * BLOCK_PX; y < (by + 1) * BLOCK_PX && y < rh; y++)
                for (size_t x = bx * BLOCK_PX; x < (bx + 1) * BLOCK_PX && x < rw; x++)
                    buf[c++] = s->t2[y * rw + x];
            blk[by * bw + bx] = glottis_quantile(buf, c, 0.7);
        }
    for (size_t by = 0; by < bh; by++)
        for (size_t bx = 0; bx < bw; bx++) {
            float m = 0.0f;
            for (size_t yy = by > 0 ? by - 1 : 0; yy <= by + 1 && yy < bh; yy++)
                for (size_t xx = bx > 0 ? bx - 1 : 0; xx <= bx + 1 && xx < bw; xx++)
                    m = fmaxf(m, blk[yy * bw + xx]);
            blk2[by * bw + bx] = m;
        }
    for (size_t y = 0; y < rh; y++) {
        double fy = ((double)y + 0.5) / BLOCK_PX - 0.5;
        fy = fmin(fmax(fy, 0.0), (double)(bh - 1));
        const size_t y0 = (size_t)fy, y1 = y0 + 1 < bh ? y0 + 1 : y0;
        const double wy = fy - (double)y0;
        for (size_t x = 0; x < rw; x++) {
            double fx = ((double)x + 0.5) / BLOCK_PX - 0.5;
            fx = fmin(fmax(fx, 0.0), (double)(bw - 1));
            const size_t x0 = (size_t)fx, x1 = x0 + 1 < bw ? x0 + 1 : x0;
            const double wx = fx - (double)x0;
            const double v =
                (1 - wy) * ((1 - wx) * blk2[y0 * bw + x0] + wx * blk2[y0 * bw + x1]) +
                wy * ((1 - wx) * blk2[y1 * bw + x0] + wx * blk2[y1 * bw + x1]);
            s->tissue[y * rw + x] = (float)v;
        }
    }
}

/* Darkness 1 - I / tissue of pixel i of the smoothed frame a, with
 * the frame's brightness normalised to the clip's (flicker). */
static float darkness(const search *s, const uint16_t *a, size_t i, float norm)
{
    const float t = s->tissue[i];
    if (!(t >= 4.0f))
        return 0.0f;
    const float d = 1.0f - (float)a[i] * (1.0f / 16.0f) * norm / t;
    return d > 0.0f ? d : 0.0f;
}

/* The deepest darkness of every pixel and how often it is dark. */
static void darkness_maps(const gls_glottis *g, search *s)
{
    const size_t np = s->np;
    memset(s->t2, 0, np * sizeof *s->t2);
    memset(s->cached, 0, s->K); /* a new pass (g->invert) */
    double gsum = 0.0;
    for (size_t j = 0; j < s->K; j++) {
        const uint16_t *a = smoothed(g, s, j);
        s->gain[j] = (float)frame_mean(s, a);
        gsum += s->gain[j];
        const float inv = (float)(1.0 / (double)s->gain[j]);
        for (size_t i = 0; i < np; i++)
            s->t2[i] += (float)a[i] * (1.0f / 16.0f) * inv;
    }
    const float scale = (float)(gsum / (double)s->K / (double)s->K);
    for (size_t i = 0; i < np; i++)
        s->t2[i] *= scale;
    tissue_level(s);
    memset(s->dmax, 0, np * sizeof *s->dmax);
    const double gmean = gsum / (double)s->K;
    for (size_t j = 0; j < s->K; j++) {
        const uint16_t *a = smoothed(g, s, j);
        const float norm = (float)(gmean / (double)s->gain[j]);
        /* d is never NaN nor -0: the comparison is fmaxf, and it
         * vectorises. */
        for (size_t i = 0; i < np; i++) {
            const float d = darkness(s, a, i, norm);
            s->dmax[i] = d > s->dmax[i] ? d : s->dmax[i];
        }
    }
}

/* Labels the 8-connected components of pixels that are darker than tau
 * in some frame, and keeps the largest MAX_CANDIDATES of at least
 * MIN_AREA_PX. */
static void label_components(search *s, float tau)
{
    const size_t rw = s->rw, rh = s->rh, np = s->np;
    for (size_t i = 0; i < np; i++)
        s->label[i] = -1;
    s->ncand = 0;
    int32_t next = 0;
    for (size_t i0 = 0; i0 < np; i0++) {
        if (s->label[i0] != -1 || s->dmax[i0] < tau)
            continue;
        size_t head = 0, tail = 0;
        s->queue[tail++] = (uint32_t)i0;
        s->label[i0] = next;
        while (head < tail) {
            const size_t i = s->queue[head++], x = i % rw, y = i / rw;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    if ((x == 0 && dx < 0) || (y == 0 && dy < 0) ||
                        (x + 1 == rw && dx > 0) || (y + 1 == rh && dy > 0))
                        continue;
                    const size_t q = (size_t)((ptrdiff_t)i + dy * (ptrdiff_t)rw + dx);
                    if (s->label[q] == -1 && s->dmax[q] >= tau) {
                        s->label[q] = next;
                        s->queue[tail++] = (uint32_t)q;
                    }
                }
        }
        if (tail >= MIN_AREA_PX) {
            size_t slot = s->ncand;
            if (slot == MAX_CANDIDATES) { /* replace the smallest */
                slot = 0;
                for (size_t c = 1; c < s->ncand; c++)
                    if (s->cand[c].area < s->cand[slot].area)
                        slot = c;
                if (s->cand[slot].area >= tail)
                    slot = MAX_CANDIDATES;
            } else {
                s->ncand++;
            }
            if (slot < MAX_CANDIDATES) {
                memset(&s->cand[slot], 0, sizeof s->cand[slot]);
                s->cand[slot].area = tail;
                s->cand[slot].label = (size_t)next;
            }
        }
        next++;
    }
}

/* Shape, depth and change over the frames of every candidate at level
 * tau; the best one's index, or -1 if none is a glottis. */
static ptrdiff_t score_candidates(const gls_glottis *g, search *s, float tau)
{
    const size_t rw = s->rw, rh = s->rh, np = s->np, K = s->K;
    int32_t *slot_of = (int32_t *)s->queue; /* label -> candidate slot */
    int32_t maxlabel = 0;
    for (size_t i = 0; i < np; i++)
        maxlabel = s->label[i] > maxlabel ? s->label[i] : maxlabel;
    for (int32_t l = 0; l <= maxlabel && (size_t)l < np; l++)
        slot_of[l] = -1;
    for (size_t c = 0; c < s->ncand; c++)
        slot_of[s->cand[c].label] = (int32_t)c;
    memset(s->counts, 0, s->ncand * K * sizeof *s->counts);
    memset(s->ndark, 0, np * sizeof *s->ndark);
    double gsum = 0.0;
    for (size_t j = 0; j < K; j++)
        gsum += s->gain[j];
    /* The candidates' pixels, listed once for the K frames. */
    size_t nm = 0;
    for (size_t i = 0; i < np; i++)
        if (s->label[i] >= 0 && slot_of[s->label[i]] >= 0)
            s->member[nm++] = (uint32_t)i;
    for (size_t j = 0; j < K; j++) {
        const uint16_t *a = smoothed(g, s, j);
        const float norm = (float)(gsum / (double)K / (double)s->gain[j]);
        for (size_t m = 0; m < nm; m++) {
            const size_t i = s->member[m];
            if (darkness(s, a, i, norm) >= tau) {
                s->counts[(size_t)slot_of[s->label[i]] * K + j]++;
                s->ndark[i]++;
            }
        }
    }
    for (size_t i = 0; i < np; i++) {
        if (s->label[i] < 0 || slot_of[s->label[i]] < 0)
            continue;
        candidate *c = &s->cand[slot_of[s->label[i]]];
        const double x = (double)(i % rw), y = (double)(i / rw);
        /* Pixels dark in some frames and not in others weigh most: the
         * moving edges, not a static shadow joined to them. */
        const double nd = (double)s->ndark[i];
        const double wgt = fmin(nd, (double)K - nd) + 0.25;
        c->m[0] += wgt;
        c->m[1] += wgt * x;
        c->m[2] += wgt * y;
        c->m[3] += wgt * x * x;
        c->m[4] += wgt * x * y;
        c->m[5] += wgt * y * y;
        c->u[0] += x;
        c->u[1] += y;
        c->u[2] += x * x;
        c->u[3] += x * y;
        c->u[4] += y * y;
        c->sdark += s->dmax[i];
        if (x < 2 || y < 2 || x + 3 > (double)rw || y + 3 > (double)rh)
            c->border++;
    }
    ptrdiff_t best = -1;
    float *buf = s->t1;
    for (size_t ci = 0; ci < s->ncand; ci++) {
        candidate *c = &s->cand[ci];
        const double A = (double)c->area;
        const double mx = c->u[0] / A, my = c->u[1] / A;
        const double sxx = c->u[2] / A - mx * mx, sxy = c->u[3] / A - mx * my;
        const double syy = c->u[4] / A - my * my;
        const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
        const double disc = sqrt(fmax(0.0, 0.25 * tr * tr - det));
        const double l1 = 0.5 * tr + disc, l2 = fmax(0.5 * tr - disc, 1e-3);
        c->elong = sqrt(l1 / l2);
        for (size_t j = 0; j < K; j++)
            buf[j] = (float)s->counts[ci * K + j];
        const double q90 = glottis_quantile(buf, K, 0.9);
        const double q10 = glottis_quantile(buf, K, 0.1);
        c->change = q90 > 0.0 ? (q90 - q10) / q90 : 0.0;
        const double depth = c->sdark / A;
        const double edge = 1.0 - fmin(1.0, 4.0 * (double)c->border / sqrt(A));
        c->score = c->change * depth * sqrt(A) * fmin(c->elong, 6.0) * edge;
#ifdef GLS_GLOTTIS_DEBUG
        if (getenv("GLS_DEBUG"))
            fprintf(stderr, "tau %.2f cand %zu: area %zu at %.0f,%.0f change %.2f depth %.2f elong %.1f edge %.2f score %.1f\n",
                    tau, ci, c->area, mx + (double)g->rx0, my + (double)g->ry0, c->change, depth, c->elong, edge, c->score);
#endif
        if (c->change < MIN_AREA_CHANGE || c->elong < MIN_ELONGATION ||
            !(edge > 0.0))
            continue;
        if (best < 0 || c->score > s->cand[best].score)
            best = (ptrdiff_t)ci;
    }
    return best;
}

/* The profiles' frame, rows and corridor from the chosen component. */
static gls_status plan_profiles(gls_glottis *g, search *s, const candidate *c)
{
    const size_t rw = s->rw, np = s->np;
    const double mx = c->m[1] / c->m[0], my = c->m[2] / c->m[0];
    const double sxx = c->m[3] / c->m[0] - mx * mx;
    const double sxy = c->m[4] / c->m[0] - mx * my;
    const double syy = c->m[5] / c->m[0] - my * my;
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
    double smin = INFINITY, smax = -INFINITY;
    for (size_t i = 0; i < np; i++) {
        if (!s->best[i])
            continue;
        const double dx = (double)(i % rw) - mx, dy = (double)(i / rw) - my;
        const double sv = dx * ux + dy * uy;
        smin = fmin(smin, sv);
        smax = fmax(smax, sv);
    }
    const double pad = 8.0 + 0.1 * (smax - smin);
    g->s_first = floor(smin - pad);
    g->rows = (size_t)(ceil(smax + pad) - g->s_first) + 1;
    /* Footprint of the component on every profile (r, px): lo, hi of
     * every marked pixel (the corridor's), slo, shi of the chosen ones
     * (the seeds'). */
    float *lo = s->t1, *hi = s->t2, *slo = s->t1 + g->rows, *shi = s->t2 + g->rows;
    for (size_t i = 0; i < g->rows; i++) {
        lo[i] = slo[i] = INFINITY;
        hi[i] = shi[i] = -INFINITY;
    }
    double rmax = 0.0;
    for (size_t i = 0; i < np; i++) {
        if (!s->best[i])
            continue;
        const double dx = (double)(i % rw) - mx, dy = (double)(i / rw) - my;
        const double sv = dx * ux + dy * uy, rv = dx * g->nx + dy * g->ny;
        const size_t row = (size_t)floor(sv - g->s_first + 0.5);
        if (row >= g->rows)
            continue;
        lo[row] = fminf(lo[row], (float)rv);
        hi[row] = fmaxf(hi[row], (float)rv);
        if (s->best[i] == 1) {
            slo[row] = fminf(slo[row], (float)rv);
            shi[row] = fmaxf(shi[row], (float)rv);
        }
        rmax = fmax(rmax, fabs(rv));
    }
    g->half = (size_t)ceil(rmax) + 14;
    const size_t maxhalf = (rw > s->rh ? rw : s->rh) / 2 + 14;
    if (g->half > maxhalf)
        g->half = maxhalf;
    if (g->half > 4000)
        return GLS_ENOMEM;
    g->plen = 2 * g->half + 1;
    gls_status st = glottis_layout(g);
    if (st != GLS_OK)
        return st;
    /* Seeds on the footprint; growth within 3 px of it, over 3 profiles
     * either side, and in the padding past the ends as at the last
     * profile of the footprint. */
    const int half = (int)g->half, top = (int)g->plen - 1;
    ptrdiff_t first = -1, last = -1;
    for (size_t i = 0; i < g->rows; i++)
        if (lo[i] <= hi[i]) {
            if (first < 0)
                first = (ptrdiff_t)i;
            last = (ptrdiff_t)i;
        }
    g->typ_first = g->rows;
    g->typ_last = 0;
    for (size_t i = 0; i < g->rows; i++) {
        if (slo[i] <= shi[i]) {
            g->seed_lo[i] = (int16_t)(int)fmax(0.0, floor(slo[i]) + half);
            g->seed_hi[i] = (int16_t)(int)fmin((double)top, ceil(shi[i]) + half);
            if (g->typ_first == g->rows)
                g->typ_first = i;
            g->typ_last = i;
        } else {
            g->seed_lo[i] = 1;
            g->seed_hi[i] = 0;
        }
    }
    if (g->typ_first == g->rows) {
        g->typ_first = 0;
        g->typ_last = g->rows - 1;
    }
    for (size_t i = 0; i < g->rows; i++) {
        const ptrdiff_t ii = (ptrdiff_t)i < first ? first
                             : (ptrdiff_t)i > last ? last : (ptrdiff_t)i;
        float l = INFINITY, h = -INFINITY;
        for (ptrdiff_t d = -3; d <= 3; d++) {
            const ptrdiff_t q = ii + d;
            if (q < 0 || q >= (ptrdiff_t)g->rows || !(lo[q] <= hi[q]))
                continue;
            l = fminf(l, lo[q]);
            h = fmaxf(h, hi[q]);
        }
        if (!(l <= h)) {
            l = 0.0f;
            h = 0.0f;
        }
        g->corridor_lo[i] = (int16_t)(int)fmax(1.0, floor(l) - 3.0 + half);
        g->corridor_hi[i] = (int16_t)(int)fmin((double)(top - 1), ceil(h) + 3.0 + half);
    }
    return GLS_OK;
}

/* Principal axis (unit vector) and its across spread (px, RMS) of the
 * unweighted moments u of a component of area A; var (may be NULL)
 * receives the variances along and across it. */
static void axis_of(const double *u, double A, double *ux, double *uy,
                    double *spread, double var[2])
{
    const double mx = u[0] / A, my = u[1] / A;
    const double sxx = u[2] / A - mx * mx, sxy = u[3] / A - mx * my;
    const double syy = u[4] / A - my * my;
    const double phi = 0.5 * atan2(2.0 * sxy, sxx - syy);
    *ux = cos(phi);
    *uy = sin(phi);
    const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
    const double disc = sqrt(fmax(0.0, 0.25 * tr * tr - det));
    *spread = sqrt(fmax(0.0, 0.5 * tr - disc));
    if (var) {
        var[0] = 0.5 * tr + disc;
        var[1] = 0.5 * tr - disc;
    }
}

/* How closely a separate opening must follow the glottis (merge_collinear). */
#define MERGE_MIN_CORR 0.5

/* The correlation over the sample frames of the dark-pixel counts of
 * candidates a and b at the current level (0 if either never changes). */
static double count_corr(const search *s, size_t a, size_t b)
{
    const size_t K = s->K;
    double sa = 0.0, sb = 0.0;
    for (size_t j = 0; j < K; j++) {
        sa += (double)s->counts[a * K + j];
        sb += (double)s->counts[b * K + j];
    }
    const double ma = sa / (double)K, mb = sb / (double)K;
    double saa = 0.0, sbb = 0.0, sab = 0.0;
    for (size_t j = 0; j < K; j++) {
        const double x = (double)s->counts[a * K + j] - ma;
        const double y = (double)s->counts[b * K + j] - mb;
        saa += x * x;
        sbb += y * y;
        sab += x * y;
    }
    return saa > 0.0 && sbb > 0.0 ? sab / sqrt(saa * sbb) : 0.0;
}

/* The best candidate b and the other changing candidates that lie on
 * its axis (their centre within a third of its half-width of it, or 3 px;
 * within its length past either end), are at least a tenth its size and
 * about as narrow (across spread at most twice b's, plus 1 px, as
 * extend_by_parents asks of a parent): the separate openings of an
 * hourglass glottis, or an anterior slit apart from a posterior chink,
 * and not a wide shadow whose centre happens to lie on the axis; and
 * that open and close with it: their dark area over the sample frames
 * correlates with b's by MERGE_MIN_CORR at least (the openings of
 * bagls557 by 0.89-0.95; the tissue past bagls522's posterior end, dark
 * while the folds close, by -0.8, and merged under noise of 5 grey
 * levels when nothing asked for it). Into s->best and s->best_cand, whose score
 * stays b's own: the levels are compared by their best component alone,
 * so that neither a level that breaks the glottis into pieces nor a dark
 * region lying on its axis beyond an end (a shadow past the posterior
 * commissure, its area stirred by noise) makes a level win. */
static void merge_collinear(search *s, size_t b)
{
    const candidate *c = &s->cand[b];
    const double A = (double)c->area;
    const double mx = c->u[0] / A, my = c->u[1] / A;
    double ux, uy, bspread, var[2];
    axis_of(c->u, A, &ux, &uy, &bspread, var);
    const double half_len = sqrt(3.0 * var[0]);
    const double half_wid = fmax(4.0, sqrt(3.0 * fmax(0.0, var[1])));
    uint8_t *take = (uint8_t *)s->t1; /* per candidate */
    for (size_t k = 0; k < s->ncand; k++) {
        const candidate *o = &s->cand[k];
        const double oa = (double)o->area;
        const double dx = o->u[0] / oa - mx, dy = o->u[1] / oa - my;
        const double along = dx * ux + dy * uy, across = -dx * uy + dy * ux;
        double oux, ouy, ospread;
        axis_of(o->u, oa, &oux, &ouy, &ospread, NULL);
        take[k] = k == b ||
                  (o->change >= MIN_AREA_CHANGE && o->score > 0.0 &&
                   fabs(along) <= 2.0 * half_len &&
                   fabs(across) <= fmax(3.0, 0.35 * half_wid) &&
                   oa >= 0.1 * A && ospread <= 2.0 * bspread + 1.0 &&
                   count_corr(s, b, k) >= MERGE_MIN_CORR);
#ifdef GLS_GLOTTIS_DEBUG
        if (take[k] && k != b && getenv("GLS_DEBUG"))
            fprintf(stderr, "merge cand %zu (area %zu change %.2f elong %.1f) along %.1f across %.1f (half len %.1f wid %.1f)\n", k, o->area, o->change, o->elong, along, across, half_len, half_wid);
#endif
        if (take[k] && k != b)
            for (int q = 0; q < 6; q++)
                s->best_cand.m[q] += o->m[q];
    }
    const int32_t *slot_of = (const int32_t *)s->queue; /* from scoring */
    for (size_t i = 0; i < s->np; i++) {
        const int32_t l = s->label[i];
        s->best[i] = l >= 0 && slot_of[l] >= 0 && take[slot_of[l]];
    }
}


/* The glottis's measured extent, not the chosen level's: a level deep
 * enough to separate the gap from its surround also cuts off its faint
 * parts (a slit narrower than the blur, a part in dimmer light), so the
 * chosen component's parents at the shallower levels (the component tree)
 * are followed while they stay a glottis (changing, elongated, not at the
 * field's edge), along the same axis (within PARENT_DEG) and about as
 * narrow (across spread at most twice, plus 1 px). Their pixels past the
 * chosen pixels' ends, within their band across the axis (plus 3 px), are
 * marked 2 in s->best: the profiles and the corridor reach them, the
 * seeds stay on the chosen pixels. */
static void extend_by_parents(const gls_glottis *g, search *s, size_t lv_best)
{
    const size_t rw = s->rw, np = s->np;
    double u[5] = {0, 0, 0, 0, 0};
    size_t nb = 0;
    for (size_t i = 0; i < np; i++)
        if (s->best[i]) {
            const double x = (double)(i % rw), y = (double)(i / rw);
            u[0] += x;
            u[1] += y;
            u[2] += x * x;
            u[3] += x * y;
            u[4] += y * y;
            nb++;
        }
    if (nb < MIN_AREA_PX)
        return;
    double bux, buy, bspread;
    axis_of(u, (double)nb, &bux, &buy, &bspread, NULL);
    const double mx = u[0] / (double)nb, my = u[1] / (double)nb;
    double band = 0.0, smin = INFINITY, smax = -INFINITY;
    for (size_t i = 0; i < np; i++)
        if (s->best[i]) {
            const double dx = (double)(i % rw) - mx, dy = (double)(i / rw) - my;
            band = fmax(band, fabs(-dx * buy + dy * bux));
            smin = fmin(smin, dx * bux + dy * buy);
            smax = fmax(smax, dx * bux + dy * buy);
        }
    band += 3.0;
    uint32_t *hits = (uint32_t *)s->counts; /* per candidate slot */
    for (size_t lv = lv_best; lv-- > 0;) {
        const float tau = (float)DARK_LEVELS[lv];
        label_components(s, tau);
        (void)score_candidates(g, s, tau);
        const int32_t *slot_of = (const int32_t *)s->queue;
        memset(hits, 0, s->ncand * sizeof *hits);
        for (size_t i = 0; i < np; i++)
            if (s->best[i] == 1 && s->label[i] >= 0 && slot_of[s->label[i]] >= 0)
                hits[slot_of[s->label[i]]]++;
        size_t top = 0;
        for (size_t c = 1; c < s->ncand; c++)
            top = hits[c] > hits[top] ? c : top;
        if (s->ncand == 0 || 2 * (size_t)hits[top] < nb)
            break;
        const candidate *c = &s->cand[top];
        double ux, uy, spread;
        axis_of(c->u, (double)c->area, &ux, &uy, &spread, NULL);
        if (c->change < MIN_AREA_CHANGE || c->elong < MIN_ELONGATION ||
            !(c->score > 0.0) || fabs(ux * buy - uy * bux) > sin(PARENT_DEG * M_PI / 180.0) ||
            spread > 2.0 * bspread + 1.0)
            break;
#ifdef GLS_GLOTTIS_DEBUG
        if (getenv("GLS_DEBUG"))
            fprintf(stderr, "extend by tau %.2f cand %zu (area %zu, spread %.1f vs %.1f)\n",
                    tau, top, c->area, spread, bspread);
#endif
        const int32_t lab = (int32_t)c->label;
        for (size_t i = 0; i < np; i++) {
            if (s->label[i] != lab || s->best[i])
                continue;
            const double dx = (double)(i % rw) - mx, dy = (double)(i / rw) - my;
            const double along = dx * bux + dy * buy;
            if (fabs(-dx * buy + dy * bux) <= band && (along < smin || along > smax))
                s->best[i] = 2;
        }
    }
}

gls_status glottis_find(gls_glottis *g, gls_diag *diag)
{
    search s;
    gls_status st = search_alloc(&s, g);
    int found = 0;
    size_t best_lv = 0;
    for (int pass = 0; pass < 2 && st == GLS_OK && !found; pass++) {
        /* A bright gap on a dark ground (a segmentation mask) is found in
         * the inverted frames. */
        g->invert = pass;
        darkness_maps(g, &s);
        for (size_t lv = 0; lv < N_DARK_LEVELS; lv++) {
            const float tau = (float)DARK_LEVELS[lv];
            label_components(&s, tau);
            const ptrdiff_t b = score_candidates(g, &s, tau);
            if (b < 0 || (found && !(s.cand[b].score > s.best_cand.score)))
                continue;
            found = 1;
            best_lv = lv;
            s.best_cand = s.cand[b];
            merge_collinear(&s, (size_t)b);
        }
    }
    if (st == GLS_OK && found)
        extend_by_parents(g, &s, best_lv);
    if (st == GLS_OK && !found) {
        g->invert = 0;
        gls_diag_set(diag, "no glottis found: nothing in the %s is a dark, "
                     "elongated region whose size changes over the clip",
                     g->o.have_roi ? "region searched" : "frames");
        st = GLS_ENODATA;
    }
    if (st == GLS_OK)
        st = plan_profiles(g, &s, &s.best_cand);
    search_free(&s);
    return st;
}

/* The folds' ring on profile i of a segmented frame: the samples 4-8 px
 * outside the gap's outermost boundaries, across, as fractions of the
 * frame's tissue level, into v (10 at most); returns how many. */
static size_t ring_samples(const gls_glottis *g, const glottis_rows *r,
                           size_t i, float *v)
{
    const size_t plen = g->plen;
    const double half = (double)g->half;
    const double ends[2] = {r->edge_lo[i] + half, r->edge_hi[i] + half};
    size_t nv = 0;
    for (int e = 0; e < 2; e++)
        for (int d = 4; d <= 8; d++) {
            const ptrdiff_t j = (ptrdiff_t)floor(ends[e] + (e ? d : -d) + 0.5);
            if (j >= 0 && j < (ptrdiff_t)plen)
                v[nv++] = g->img[i * plen + (size_t)j] / g->typ;
        }
    return nv;
}

/* The gap's level (10th percentile inside the mask) and the folds' (the
 * median of a ring 4-8 px outside it, across), as fractions of the
 * frame's tissue level, in one segmented frame; returns 0 if nothing
 * segmented. */
static int frame_levels(const gls_glottis *g, const glottis_rows *r,
                        float *buf, double *gap, double *fold)
{
    const size_t plen = g->plen;
    size_t ng = 0;
    for (size_t i = 0; i < g->rows; i++)
        for (size_t j = 0; j < plen; j++)
            if (g->cell[i * plen + j] == CELL_GAP)
                buf[ng++] = g->img[i * plen + j] / g->typ;
    if (ng < 3)
        return 0;
    *gap = glottis_quantile(buf, ng, 0.1);
    size_t nf = 0;
    for (size_t i = 0; i < g->rows; i++)
        if (r->width[i] > 0.0f)
            nf += ring_samples(g, r, i, buf + ng + nf);
    if (nf < 3)
        return 0;
    *fold = glottis_quantile(buf + ng, nf, 0.5);
    return 1;
}

/* The folds beside the gap per profile, as the cap on its growth level:
 * each profile's ring (4-8 px outside the gap, across) as a fraction of
 * the frame's tissue level, its median over the m sample frames in which
 * the profile is open (at least CAP_MIN_FRAC of them, and 3), averaged
 * over +-CAP_SMOOTH_ROWS profiles; the cap lies at the edge level k
 * between the gap's level and that ring, as the growth level lies k
 * between the gap's level and the clip's median ring. So a profile's
 * threshold is gap + k (min(its ring, the median ring) - gap): from its
 * own folds where they are lit less than the rest (a vignetted end,
 * folds lit unevenly along the glottis), from the clip's where they are
 * brighter (saturated or specular folds; and the BAGLS-style references
 * take one level per frame). One tissue level per frame alone puts the
 * threshold near or above dim folds. The gap's level stays the clip's:
 * on a slit as narrow as the blur a profile's own darkest cells are
 * greyer than the gap is. docs/extract.md, items 9 and 11.
 * prow: (K + 1) * rows + K floats of scratch. */
#define CAP_MIN_FRAC 0.25
#define CAP_SMOOTH_ROWS 8
static void learn_cap(gls_glottis *g, size_t K, const glottis_rows *r,
                      double k, float *prow)
{
    const size_t rows = g->rows;
    double capk = k;
#ifdef GLS_GLOTTIS_DEBUG
    if (getenv("CAPK"))
        capk = atof(getenv("CAPK"));
    if (capk <= 0.0)
        return;
#endif
    size_t m = 0;
    for (size_t f = 0; f < K; f++) {
        if (glottis_segment(g, gls_clip_frame(g->clip, glottis_sample_frame(g, f, K)),
                            &g->lev, r) == 0)
            continue;
        float *row = prow + m * rows;
        for (size_t i = 0; i < rows; i++) {
            row[i] = NAN;
            if (!(r->width[i] > 0.0f))
                continue;
            float v[10];
            const size_t nv = ring_samples(g, r, i, v);
            if (nv >= 3)
                row[i] = glottis_quantile(v, nv, 0.5);
        }
        m++;
    }
    float *ring = prow + m * rows, *col = prow + (K + 1) * rows;
    size_t need = (size_t)(CAP_MIN_FRAC * (double)m);
    if (need < 3)
        need = 3;
    for (size_t i = 0; i < rows; i++) {
        size_t c = 0;
        for (size_t f = 0; f < m; f++)
            if (isfinite(prow[f * rows + i]))
                col[c++] = prow[f * rows + i];
        ring[i] = c >= need ? glottis_quantile(col, c, 0.5) : NAN;
    }
    const double gap = g->lev.gap;
    for (size_t i = 0; i < rows; i++) {
        const size_t lo = i > CAP_SMOOTH_ROWS ? i - CAP_SMOOTH_ROWS : 0;
        const size_t hi = i + CAP_SMOOTH_ROWS < rows ? i + CAP_SMOOTH_ROWS : rows - 1;
        double s = 0.0;
        size_t c = 0;
        for (size_t j = lo; j <= hi; j++)
            if (isfinite(ring[j])) {
                s += ring[j];
                c++;
            }
        g->cap[i] = c > 0 ? (float)(gap + capk * (s / (double)c - gap)) : INFINITY;
    }
}

gls_status glottis_learn_levels(gls_glottis *g, gls_diag *diag)
{
    const size_t want = g->o.locate_frames ? g->o.locate_frames : 64;
    size_t K = g->n < want ? g->n : want;
    const size_t rows = g->rows;
    float *rowbuf = malloc(4 * rows * sizeof *rowbuf);
    float *buf = malloc(2 * rows * g->plen * sizeof *buf);
    float *gaps = malloc(2 * K * sizeof *gaps);
    float *prow = malloc(((K + 1) * rows + K) * sizeof *prow);
    if (!rowbuf || !buf || !gaps || !prow) {
        free(rowbuf);
        free(buf);
        free(gaps);
        free(prow);
        return GLS_ENOMEM;
    }
    const glottis_rows r = {rowbuf, rowbuf + rows, rowbuf + 2 * rows,
                            rowbuf + 3 * rows};
    double k = g->o.edge_level;
#ifdef GLS_GLOTTIS_DEBUG
    if (getenv("EDGEK"))
        k = atof(getenv("EDGEK"));
#endif
    /* Start half-way between a black gap and the frame's tissue level; then
     * the thresholds from the levels found, until they settle. */
    glottis_levels lev = {0.0, 1.0, 0.55, 0.45};
    gls_status st = GLS_OK;
    for (int it = 0; it < 4; it++) {
        size_t m = 0;
        for (size_t j = 0; j < K; j++) {
            (void)glottis_segment(g, gls_clip_frame(g->clip, glottis_sample_frame(g, j, K)),
                                  &lev, &r);
            double gp, fl;
            if (frame_levels(g, &r, buf, &gp, &fl)) {
                gaps[m] = (float)gp;
                gaps[K + m] = (float)fl;
                m++;
            }
        }
#ifdef GLS_GLOTTIS_DEBUG
        if (getenv("GLS_DEBUG"))
            fprintf(stderr, "it %d: %zu frames segmented; rows %zu plen %zu centre %.1f,%.1f u %.2f,%.2f\n", it, m, g->rows, g->plen, g->cx, g->cy, g->ux, g->uy);
#endif
        if (m == 0 && it == 0 && lev.grow < 0.8) {
            /* A low-contrast gap: start nearer the tissue. */
            lev.grow += 0.1;
            lev.seed = lev.grow;
            it--;
            continue;
        }
        if (m == 0) {
            gls_diag_set(diag, "no glottis found: the dark region found is "
                         "never darker than %.0f %% of the tissue beside it",
                         100.0 * lev.grow);
            st = GLS_ENODATA;
            break;
        }
        const double gap = glottis_quantile(gaps, m, 0.5);
        const double fold = glottis_quantile(gaps + K, m, 0.5);
        if (!(fold - gap > 0.08)) {
            gls_diag_set(diag, "no glottis found: the dark region is hardly "
                         "darker than the folds (%.0f %% against %.0f %%)",
                         100.0 * gap, 100.0 * fold);
            st = GLS_ENODATA;
            break;
        }
#ifdef GLS_GLOTTIS_DEBUG
        if (getenv("GLS_DEBUG"))
            fprintf(stderr, "levels it %d: gap %.3f fold %.3f (m %zu)\n", it, gap, fold, m);
#endif
        lev.gap = gap;
        lev.fold = fold;
        lev.grow = gap + k * (fold - gap);
        /* Seeds need no deeper darkness than growth: a slit about as
         * narrow as the blur never gets much darker than the half level
         * (the seed zone, where the glottis was found, keeps shadows
         * out). */
        lev.seed = lev.grow;
    }
    g->lev = lev;
    if (st == GLS_OK)
        learn_cap(g, K, &r, k, prow);
#ifdef GLS_GLOTTIS_DEBUG
    if (getenv("NOSTATIC"))
        K = 0;
#endif
    /* With the levels known, the static dark cells that are not the
     * glottis are taken out of every frame's segmentation. */
    if (st == GLS_OK && K > 0)
        st = glottis_exclude_static(g, K);
    free(rowbuf);
    free(buf);
    free(gaps);
    free(prow);
    return st;
}
