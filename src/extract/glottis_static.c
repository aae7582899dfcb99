/* Static dark regions beside the glottis (see glottis_private.h,
 * docs/extract.md): the glottis is the dark gap whose size changes with
 * the cycle. A shadow band beside the folds, or in the fold of tissue
 * past a glottal end, is dark too and may touch the gap, but it does not
 * change over the clip. Such cells are taken out of the segmentation once
 * per clip, before the frames are measured, so the per-frame work only
 * tests one byte per cell. */
#include "glottis_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A cell moves with the cycle when its brightness (relative to the tissue
 * reference) swings over the clip by at least this fraction of the swing
 * of the clip's gap edges (the 90th percentile over the cells ever
 * segmented): an edge goes from tissue to gap and back, while noise and
 * flicker move a static cell by a few grey levels. Relative to the edges'
 * own swing so that a slit narrower than the blur, whose edges never
 * reach the gap's full darkness, still moves. */
#define MOVING_SWING 0.5
#define SWING_QUANTILE 0.9
/* Nothing moves (a still clip): the edges swing less than this fraction
 * of the gap-to-fold contrast, and nothing is taken out. */
#define STILL_SWING 0.2
/* A static cell joins the static glottis only when it is about as dark as
 * the open gap between the moving edges: within this fraction of the way
 * from that level to the folds'. A gap that stays open is a hole into the
 * dark below the folds; a shadow on tissue keeps some of the light (the
 * ones met lie a quarter to a third of the way). */
#define HOLE_FRAC 0.2
/* The moving cells' band on a profile, and the static glottis, reach this
 * far (px) past their cells: the outermost edge position of a fold is
 * reached only at the widest opening and swings less than the cells
 * inside it; the blurred border of a gap that stays open flickers. */
#define REACH_PX 4

/* Per cell over the sample frames: the darkest and brightest brightness
 * relative to the frame's tissue level, and in how many frames it was gap. */
typedef struct {
    float *mn, *mx;
    uint16_t *cnt;
    uint8_t *mark;            /* 1 moving band, 2 static glottis,
                                 3 flickering end (mark_glottis) */
    uint32_t *queue;
} cell_stats;

static void accumulate(gls_glottis *g, size_t K, cell_stats *cs,
                       const glottis_rows *r)
{
    const size_t rows = g->rows, plen = g->plen, cells = rows * plen;
    /* Brighter than the folds is tissue: a highlight passing over a
     * cell does not make it move. */
    const float fold = (float)g->lev.fold;
    for (size_t q = 0; q < cells; q++) {
        cs->mn[q] = INFINITY;
        cs->mx[q] = -INFINITY;
    }
    for (size_t j = 0; j < K; j++) {
        (void)glottis_segment(g, gls_clip_frame(g->clip, glottis_sample_frame(g, j, K)),
                              &g->lev, r);
        const float inv = g->typ > 0.0f ? 1.0f / g->typ : 0.0f;
        for (size_t i = 0; i < rows; i++) {
            for (size_t c = 0; c < plen; c++) {
                const size_t q = i * plen + c;
                const float v = g->img[q] * inv;
                cs->mn[q] = fminf(cs->mn[q], v);
                cs->mx[q] = fmaxf(cs->mx[q], fminf(v, fold));
                cs->cnt[q] = (uint16_t)(cs->cnt[q] + (g->cell[q] == CELL_GAP));
            }
        }
    }
}

/* Marks the cells that are the glottis: (1) every profile's moving band,
 * REACH_PX past its outermost moving cells; (2) the static glottis: the
 * static cells strictly inside a band (the open middle of a gap that
 * never closes, between its moving edges), and grown from them and from
 * the bands through the cells segmented in every frame that do not move
 * and are as dark as that middle (HOLE_FRAC): a part of the glottis that
 * stays open (a posterior chink, a cartilaginous glottis) joins it, a
 * shadow beside it does not. Growth from the bands too: the open
 * posterior tip of a slit narrower than the blur (bagls5, 2-4 px) has no
 * static middle between moving edges to grow from, yet is as dark as the
 * gap in every frame (it was left out, 10 px of the glottal length); (3) the flickering ends: cells segmented in
 * some frames and not in others that swing at least half as much as a
 * moving cell, joined to (1) or (2) through such cells (the tip of a slit
 * narrower than the blur opens and closes but never gets as dark as the
 * gap); a shadow's rim, crossing the threshold with noise, swings less.
 * Returns the number of moving cells. */
static size_t mark_glottis(const gls_glottis *g, size_t K, cell_stats *cs,
                           float swing)
{
    const size_t rows = g->rows, plen = g->plen;
    const ptrdiff_t P = (ptrdiff_t)plen;
    const float *mn = cs->mn, *mx = cs->mx;
    const uint16_t *cnt = cs->cnt;
    uint8_t *mark = cs->mark;
    size_t nmov = 0, head = 0, tail = 0;
    for (size_t i = 0; i < rows; i++) {
        ptrdiff_t lo = -1, hi = -1;
        for (size_t c = 0; c < plen; c++) {
            const size_t q = i * plen + c;
            if (cnt[q] > 0 && mx[q] - mn[q] >= swing) {
                if (lo < 0)
                    lo = (ptrdiff_t)c;
                hi = (ptrdiff_t)c;
                nmov++;
            }
        }
        if (lo < 0)
            continue;
        for (ptrdiff_t c = lo - REACH_PX; c <= hi + REACH_PX; c++)
            if (c >= 0 && c < P)
                mark[i * plen + (size_t)c] = 1;
        for (ptrdiff_t c = lo + 1; c < hi; c++) {
            const size_t q = i * plen + (size_t)c;
            if (cnt[q] == K && mx[q] - mn[q] < swing)
                mark[q] = 2;
        }
    }
    /* The open gap's level: the median darkest brightness of the static
     * cells between moving edges (in the queue's second half). */
    float *lv = (float *)(cs->queue + rows * plen);
    size_t m = 0;
    for (size_t q = 0; q < rows * plen; q++)
        if (mark[q] == 2)
            lv[m++] = mn[q];
    const double open = m > 0 ? glottis_quantile(lv, m, 0.5) : g->lev.gap;
    const float hole = (float)(open + HOLE_FRAC * (g->lev.fold - open));
    /* Every marked cell ever segmented starts the growth (each cell
     * enters the queue at most twice: as a start, and when it joins the
     * static glottis). */
    for (size_t q = 0; q < rows * plen; q++)
        if (mark[q] && cnt[q] > 0)
            cs->queue[tail++] = (uint32_t)q;
    const float flicker = 0.5f * swing;
    while (head < tail) {
        const size_t q = cs->queue[head++];
        const ptrdiff_t i = (ptrdiff_t)(q / plen), c = (ptrdiff_t)(q % plen);
        for (ptrdiff_t di = -1; di <= 1; di++)
            for (ptrdiff_t dc = -1; dc <= 1; dc++) {
                const ptrdiff_t ii = i + di, cc = c + dc;
                if (ii < 0 || ii >= (ptrdiff_t)rows || cc < 0 || cc >= P)
                    continue;
                const size_t p = (size_t)(ii * P + cc);
                const float sw = mx[p] - mn[p];
                if ((mark[q] == 1 || mark[q] == 2) && mark[p] != 2 && cnt[p] == K &&
                    sw < swing && mn[p] <= hole) {
                    mark[p] = 2;
                    cs->queue[tail++] = (uint32_t)p;
                } else if (mark[p] == 0 && cnt[p] > 0 && cnt[p] < K &&
                           sw >= flicker) {
                    mark[p] = 3;
                    cs->queue[tail++] = (uint32_t)p;
                }
            }
    }
    return nmov;
}

gls_status glottis_exclude_static(gls_glottis *g, size_t K)
{
    const size_t rows = g->rows, plen = g->plen, cells = rows * plen;
    cell_stats cs;
    cs.mn = malloc(2 * cells * sizeof *cs.mn);
    cs.cnt = calloc(cells, sizeof *cs.cnt);
    cs.mark = calloc(cells, 1);
    cs.queue = malloc(2 * cells * sizeof *cs.queue);
    float *rowbuf = malloc(4 * rows * sizeof *rowbuf);
    uint8_t *allow = calloc(cells, 1);
    gls_status st = GLS_OK;
    /* The sample frames are segmented with every cell allowed. */
    memset(g->allow, 1, cells);
    if (!cs.mn || !cs.cnt || !cs.mark || !cs.queue || !rowbuf || !allow) {
        st = GLS_ENOMEM;
        goto done;
    }
    cs.mx = cs.mn + cells;
    const glottis_rows r = {rowbuf, rowbuf + rows, rowbuf + 2 * rows,
                            rowbuf + 3 * rows};
    accumulate(g, K, &cs, &r);
    /* The edges' swing: its SWING_QUANTILE over the cells ever segmented
     * (in the queue's room, as floats). */
    float *sw = (float *)cs.queue;
    size_t m = 0;
    for (size_t q = 0; q < cells; q++)
        if (cs.cnt[q] > 0)
            sw[m++] = cs.mx[q] - cs.mn[q];
    const double edge_swing = m > 0 ? glottis_quantile(sw, m, SWING_QUANTILE) : 0.0;
    if (!(edge_swing >= STILL_SWING * (g->lev.fold - g->lev.gap)) ||
        mark_glottis(g, K, &cs, (float)(MOVING_SWING * edge_swing)) == 0) {
        goto done; /* nothing moves: nothing to tell apart, all allowed */
    }
    /* Allowed: the moving bands, the static glottis and REACH_PX around
     * it (its blurred border), and every cell never segmented. */
    for (size_t i = 0; i < rows; i++)
        for (size_t c = 0; c < plen; c++) {
            const size_t q = i * plen + c;
            if (cs.mark[q] == 1 || cs.mark[q] == 3 || cs.cnt[q] == 0) {
                allow[q] = 1;
                continue;
            }
            if (cs.mark[q] != 2)
                continue;
            const size_t R = REACH_PX;
            const size_t i0 = i > R ? i - R : 0;
            const size_t c0 = c > R ? c - R : 0;
            for (size_t ii = i0; ii <= i + R && ii < rows; ii++)
                for (size_t cc = c0; cc <= c + R && cc < plen; cc++)
                    allow[ii * plen + cc] = 1;
        }
    memcpy(g->allow, allow, cells);
done:
    free(cs.mn);
    free(cs.cnt);
    free(cs.mark);
    free(cs.queue);
    free(rowbuf);
    free(allow);
    return st;
}
