/* The glottis segmentation of one frame (see glottis_private.h): region
 * growing from the darkest seeds through pixels darker than the level
 * half-way from the gap to the folds, on the profiles across the glottis,
 * with sub-pixel boundaries where the profile crosses that level. Both
 * levels are fractions of the frame's tissue level (tissue_reference). */
#include "glottis_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Quantile of the samples on the glottis's profiles taken as the
 * frame's tissue level: the profiles reach far enough past the widest gap
 * that most of their samples are tissue. */
#define REF_QUANTILE 0.7
/* How far (px) past the corridor (the found glottis's footprint, 3 px
 * wide each side) the samples of the tissue level reach. */
#define REF_MARGIN_PX 9
/* A segmented component needs this many cells and seeds (one dark
 * pixel is noise). */
#define MIN_CELLS 3
#define MIN_SEEDS 2
/* How far (px, across) the gap may reach beyond its dark core. */
#define CORE_REACH_PX 4.0
/* A gap this wide (px) or narrower may never reach the dark core level:
 * the blur (about 0.8 px) lifts its darkest sample, so such a run (a
 * tapering tip) may reach twice as far along the glottis beyond the
 * core's ends; a wider run that stays above it is a shadow, not the
 * gap. */
#define SLIT_PX 3.0

/* Samples every profile of frame f into g->tmp, then smooths with the
 * 3 x 3 binomial (about the reference's 0.8 px Gaussian) into g->img;
 * once measuring (g->narrow), only the spans that measuring reads. */
static void sample_frame(gls_glottis *g, const uint8_t *f)
{
    glottis_sample(g, f, g->tmp);
    if (g->narrow)
        glottis_smooth3_spans(g->tmp, g->img, g->plen, g->rows, g->span_lo,
                              g->span_hi);
    else
        glottis_smooth3(g->tmp, g->img, g->plen, g->rows);
}

/* The samples around profile i the tissue level reads (see
 * tissue_reference): REF_MARGIN_PX past the corridor, within the
 * profile. */
static int ref_lo(const gls_glottis *g, size_t i)
{
    return g->corridor_lo[i] > REF_MARGIN_PX ? g->corridor_lo[i] - REF_MARGIN_PX
                                             : 0;
}

static int ref_hi(const gls_glottis *g, size_t i)
{
    return g->corridor_hi[i] + REF_MARGIN_PX < (int)g->plen
               ? g->corridor_hi[i] + REF_MARGIN_PX : (int)g->plen - 1;
}

/* What measuring reads of the smoothed samples: on every profile its
 * tissue level's span, which holds the corridor and a sample either side
 * (the boundaries' crossings; the corridor starts at sample 1), and is
 * wider than what the seeds, the growth and the core read. */
void glottis_plan_narrow(gls_glottis *g)
{
    for (size_t i = 0; i < g->rows; i++) {
        g->span_lo[i] = (int16_t)ref_lo(g, i);
        g->span_hi[i] = (int16_t)ref_hi(g, i);
    }
    g->narrow = 1;
}

/* The frame's tissue level g->typ: the 70th percentile of the samples
 * around the glottis, on the profiles it was found on (g->typ_first..
 * typ_last), within REF_MARGIN_PX of its corridor (so about 12 px past
 * the gap's widest extent on either side): one level for the whole
 * frame, as the BAGLS-style references (../shared/data/real/video-ref)
 * take theirs over a rectangle drawn around the glottis (whose margins
 * there are 8-16 px). It follows the lighting's flicker from frame to
 * frame (the folds brighten as they close); the thresholds are fractions
 * of it. A level per profile (each profile's own percentile, smoothed
 * along the glottis) was used before: it set the edges of a slit between
 * unevenly lit folds where the reference does not (bagls5) and narrowed
 * a wide glottis's grey floor (bagls390); over the whole width of the
 * profiles (14 px past the footprint's farthest sample) the level rose
 * with the share of tissue and widened the gap of a narrow glottis
 * (bagls266: +23 % area). Uses g->tmp as scratch. */
static void tissue_reference(gls_glottis *g)
{
    const size_t plen = g->plen;
    size_t m = 0;
    for (size_t i = g->typ_first; i <= g->typ_last; i++) {
        const int lo = ref_lo(g, i), hi = ref_hi(g, i);
        memcpy(g->tmp + m, g->img + i * plen + lo,
               (size_t)(hi - lo + 1) * sizeof *g->tmp);
        m += (size_t)(hi - lo + 1);
    }
    g->typ = glottis_quantile(g->tmp, m, REF_QUANTILE);
}

/* Root of run r's component (halving the path on the way). */
static uint32_t run_root(glottis_run *run, uint32_t r)
{
    while (run[r].parent != r) {
        run[r].parent = run[run[r].parent].parent;
        r = run[r].parent;
    }
    return r;
}

/* Joins the components of runs a and b under the lower root. */
static void run_join(glottis_run *run, uint32_t a, uint32_t b)
{
    a = run_root(run, a);
    b = run_root(run, b);
    if (a < b)
        run[b].parent = a;
    else if (b < a)
        run[a].parent = b;
}

/* The gap's components: the dark cells (8-neighbours) connected to a
 * seed (a dark cell in the seed zone below the seed level), kept
 * (CELL_GAP) if a component is large enough and holds enough seeds,
 * else CELL_REJECTED; dark cells connected to no seed stay CELL_DARK.
 * The same cells as growing a region from each seed in turn: which cells
 * join a component, how many and how many seeds do not depend on the
 * order they are visited in. Dark cells lie in the corridor only; they
 * are taken as runs along each profile, and the runs of neighbouring
 * profiles that touch (across, or diagonally at their ends) are joined
 * (union-find), so that a cell is looked at twice, not nine times. */
static void grow_components(gls_glottis *g, float ts)
{
    const size_t plen = g->plen, rows = g->rows;
    glottis_run *run = g->run;
    uint32_t nr = 0;
    for (size_t i = 0; i < rows; i++) {
        g->run_first[i] = nr;
        const uint8_t *c = g->cell + i * plen;
        const float *p = g->img + i * plen;
        const float tsi = fminf(ts, g->thr[i]);
        const int slo = g->seed_lo[i], shi = g->seed_hi[i];
        const uint32_t above = i > 0 ? g->run_first[i - 1] : 0;
        uint32_t k = above; /* the first run above that may touch */
        int j = g->corridor_lo[i];
        const int end = g->corridor_hi[i];
        while (j <= end) {
            if (c[j] != CELL_DARK) {
                j++;
                continue;
            }
            const int lo = j;
            while (j + 1 <= end && c[j + 1] == CELL_DARK)
                j++;
            const int hi = j++;
            uint32_t seeds = 0;
            for (int t = lo > slo ? lo : slo; t <= (hi < shi ? hi : shi); t++)
                seeds += p[t] < tsi;
            run[nr] = (glottis_run){nr, (uint32_t)(hi - lo + 1), seeds,
                                    (int16_t)lo, (int16_t)hi};
            /* The runs above, in order along the profile: those ending
             * before lo - 1 touch neither this run nor a later one. */
            if (i > 0) {
                while (k < g->run_first[i] && run[k].hi < lo - 1)
                    k++;
                for (uint32_t q = k; q < g->run_first[i] && run[q].lo <= hi + 1;
                     q++)
                    run_join(run, q, nr);
            }
            nr++;
        }
    }
    g->run_first[rows] = nr;
    for (uint32_t r = 0; r < nr; r++) {
        const uint32_t root = run_root(run, r);
        run[r].parent = root;
        if (root != r) {
            run[root].cells += run[r].cells;
            run[root].seeds += run[r].seeds;
        }
    }
    for (size_t i = 0; i < rows; i++) {
        int16_t glo = 0, ghi = -1;
        for (uint32_t r = g->run_first[i]; r < g->run_first[i + 1]; r++) {
            const glottis_run *t = &run[run[r].parent];
            if (t->seeds == 0)
                continue;
            const int gap = t->cells >= MIN_CELLS && t->seeds >= MIN_SEEDS;
            memset(g->cell + i * plen + run[r].lo,
                   gap ? CELL_GAP : CELL_REJECTED,
                   (size_t)(run[r].hi - run[r].lo + 1));
            if (gap) {
                glo = ghi < 0 ? run[r].lo : glo;
                ghi = run[r].hi;
            }
        }
        g->gap_lo[i] = glo;
        g->gap_hi[i] = ghi;
    }
}

/* The across distance (samples) from samples [from, to) of a profile to
 * its nearest core sample (core[j] != 0) into d, where it is at most
 * CORE_REACH samples, else CORE_FAR (both sides alike): all trim_to_core
 * needs, for it only asks whether a distance, or its hypotenuse with a
 * distance along the glottis, is within CORE_REACH_PX. Reads core from
 * from - CORE_REACH to to + CORE_REACH. */
#define CORE_REACH ((int)CORE_REACH_PX)
#define CORE_FAR ((uint8_t)(CORE_REACH + 1))
static void core_distance(const uint8_t *restrict core, size_t from,
                          size_t to, uint8_t *restrict d)
{
    for (size_t j = from; j < to; j++)
        d[j] = core[j] ? 0 : CORE_FAR;
    /* d never exceeds CORE_FAR, so the minimum with it leaves d alone
     * where no core sample lies t away (a form the compiler vectorises) */
    for (int t = 1; t <= CORE_REACH; t++) {
        const uint8_t *lo = core - t, *hi = core + t;
        for (size_t j = from; j < to; j++) {
            const uint8_t near = (lo[j] | hi[j]) ? (uint8_t)t : CORE_FAR;
            d[j] = d[j] < near ? d[j] : near;
        }
    }
}

/* Keeps only the gap cells within CORE_REACH_PX of the gap's dark core
 * (cells below the level a third of the way from the gap to the folds):
 * the half level of a blurred edge lies close to the dark interior,
 * while a shadow joined to the gap (between the folds and the ventricular
 * tissue, or running on past the glottal ends) stays a little brighter
 * than the gap over a long way. On a profile with a core the reach is
 * measured across it; on a profile without one (an end of the gap, or a
 * shadow band beyond it) beyond the frame's outermost cored profiles,
 * in both directions from the core of the nearest profiles: within
 * CORE_REACH_PX along the glottis, or twice that for a run no wider
 * than SLIT_PX. Coreless profiles between cored ones and a frame with
 * no core at all are kept whole. The distances are exact up to the
 * reach only (core_distance); they and a profile's core samples (zero
 * but while the profile is at hand, CORE_REACH zeros either side) are
 * kept in g->work, the distances CORE_FAR between frames (only the
 * rows written are set back). Gap cells, and so the core, lie in each
 * profile's hull of them (g->gap_lo..gap_hi), within the corridor. */
static void trim_to_core(gls_glottis *g, const glottis_levels *lev)
{
    const size_t plen = g->plen, rows = g->rows;
    const double reach = CORE_REACH_PX;
    uint8_t *core = (uint8_t *)(void *)g->work + CORE_REACH;
    uint8_t *dist = core + plen + CORE_REACH; /* across, to the core */
    const size_t R = (size_t)CORE_REACH;
    ptrdiff_t first_core = -1, last_core = -1;
    const float deep0 = glottis_level(lev->gap + (lev->fold - lev->gap) / 3.0,
                                      g->typ);
    memset(core - CORE_REACH, 0, plen + 2 * R);
    if (!g->dist_far) {
        memset(dist, CORE_FAR, rows * plen);
        g->dist_far = 1;
    }
    for (size_t i = 0; i < rows; i++) {
        /* Gap cells lie in the profile's hull of them only: the loops go
         * no further, and the distances more than CORE_REACH from the
         * core (which lies in the hull) are CORE_FAR. */
        const size_t lo = (size_t)g->gap_lo[i];
        const size_t hi = (size_t)(g->gap_hi[i] + 1);
        const float *p = g->img + i * plen;
        const uint8_t *c = g->cell + i * plen;
        /* On a profile with a core the core reaches up to half-way from
         * its darkest gap cell to the threshold: the floor of a wide gap
         * may be grey and grainy (bagls390), just above the frame's core
         * level over most of its width, and a blurred edge still lies
         * within the reach of that. */
        float mn = INFINITY;
        for (size_t j = lo; j < hi; j++)
            mn = c[j] == CELL_GAP && p[j] < mn ? p[j] : mn;
        if (!(mn < deep0))
            continue;
        const float half_way = 0.5f * (mn + g->thr[i]);
        const float deep = half_way > deep0 ? half_way : deep0;
        for (size_t j = lo; j < hi; j++)
            core[j] = (uint8_t)((c[j] == CELL_GAP) & (p[j] < deep));
        core_distance(core, lo > R ? lo - R : 0, hi + R < plen ? hi + R : plen,
                      dist + i * plen);
        memset(core + lo, 0, hi - lo);
        if (first_core < 0)
            first_core = (ptrdiff_t)i;
        last_core = (ptrdiff_t)i;
    }
    if (first_core < 0)
        return;
    const ptrdiff_t ra = (ptrdiff_t)(2.0 * reach);
    for (size_t i = 0; i < rows; i++) {
        /* Between cored profiles a coreless one is a narrow part of the
         * gap (as in an opening phase) and stays whole. The reach along
         * is scaled so that one disc test covers both reaches. */
        const size_t lo = (size_t)g->gap_lo[i];
        const size_t hi = (size_t)(g->gap_hi[i] + 1);
        uint8_t *c = g->cell + i * plen;
        const uint8_t *d = dist + i * plen;
        const int beyond = (ptrdiff_t)i < first_core || (ptrdiff_t)i > last_core;
        if (!beyond) {
            int cored = 0;
            for (size_t j = lo; j < hi; j++)
                cored |= d[j] == 0;
            if (!cored)
                continue;
            for (size_t j = lo; j < hi; j++)
                c[j] = ((c[j] == CELL_GAP) & (d[j] > CORE_REACH))
                           ? (uint8_t)CELL_REJECTED : c[j];
            continue;
        }
        size_t count = 0;
        for (size_t j = lo; j < hi; j++)
            count += c[j] == CELL_GAP;
        if (count == 0)
            continue;
        const double r_along = (double)count > SLIT_PX ? reach : 2.0 * reach;
        for (size_t j = lo; j < hi; j++) {
            if (c[j] != CELL_GAP)
                continue;
            double best = d[j];
            for (ptrdiff_t di = -ra; di <= ra; di++) {
                const ptrdiff_t k = (ptrdiff_t)i + di;
                if (k < 0 || k >= (ptrdiff_t)rows || di == 0)
                    continue;
                const double a = dist[(size_t)k * plen + j];
                best = fmin(best, hypot((double)di * reach / r_along, a));
            }
            if (best > reach)
                c[j] = CELL_REJECTED;
        }
    }
    /* The distances written back to CORE_FAR, for the next frame. */
    for (size_t i = (size_t)first_core; i <= (size_t)last_core; i++) {
        const size_t lo = (size_t)g->gap_lo[i];
        const size_t hi = (size_t)(g->gap_hi[i] + 1);
        if (lo < hi) {
            const size_t from = lo > R ? lo - R : 0;
            memset(dist + i * plen + from, CORE_FAR,
                   (hi + R < plen ? hi + R : plen) - from);
        }
    }
}

/* Where the profile crosses level t between samples a (dark side) and b
 * (its neighbour, at a + step): the boundary, in samples. */
static double crossing(const float *p, size_t a, int step, size_t plen,
                       float t, int open_side)
{
    const double half_px = 0.5 * (double)step;
    if (!open_side)
        return (double)a + half_px;
    const ptrdiff_t bi = (ptrdiff_t)a + step;
    if (bi < 0 || (size_t)bi >= plen)
        return (double)a + half_px;
    const float va = p[a], vb = p[bi];
    if (!(vb >= t) || !(vb > va))
        return (double)a + half_px;
    return (double)a + (double)step * (double)((t - va) / (vb - va));
}

/* The runs of gap cells on each profile: width, first moment and the
 * outermost boundaries, in px across (r). Returns the number of gap
 * cells. */
static size_t measure_runs(const gls_glottis *g, const glottis_rows *out)
{
    const size_t plen = g->plen;
    const double half = (double)g->half;
    size_t cells = 0;
    for (size_t i = 0; i < g->rows; i++) {
        const float *p = g->img + i * plen;
        const uint8_t *c = g->cell + i * plen;
        const float t = g->thr[i];
        double wsum = 0.0, m1 = 0.0, lo = INFINITY, hi = -INFINITY;
        /* Gap cells lie in the profile's hull of them only. */
        size_t j = (size_t)g->gap_lo[i];
        const size_t end = (size_t)(g->gap_hi[i] + 1);
        while (j < end) {
            if (c[j] != CELL_GAP) {
                j++;
                continue;
            }
            size_t b = j;
            while (b + 1 < plen && c[b + 1] == CELL_GAP)
                b++;
            cells += b + 1 - j;
            /* A boundary is interpolated only against a brighter sample
             * outside the gap (not against another dark cell). */
            const int open_l = j > 0 && c[j - 1] != CELL_GAP;
            const int open_r = b + 1 < plen && c[b + 1] != CELL_GAP;
            const double xl = crossing(p, j, -1, plen, t, open_l) - half;
            const double xr = crossing(p, b, +1, plen, t, open_r) - half;
            if (xr > xl) {
                wsum += xr - xl;
                m1 += 0.5 * (xr * xr - xl * xl);
                lo = fmin(lo, xl);
                hi = fmax(hi, xr);
            }
            j = b + 1;
        }
        out->width[i] = (float)wsum;
        out->moment1[i] = (float)m1;
        out->edge_lo[i] = wsum > 0.0 ? (float)lo : 0.0f;
        out->edge_hi[i] = wsum > 0.0 ? (float)hi : 0.0f;
    }
    return cells;
}

/* The dark cells of one profile: samples lo..hi of p below t where the
 * gap may go (a), into c, whose cells are all CELL_NONE (so the
 * compiler vectorises the loop). */
_Static_assert(CELL_NONE == 0 && CELL_DARK == 1, "dark_cells writes 0 or 1");
static void dark_cells(const float *restrict p, const uint8_t *restrict a,
                       float t, int lo, int hi, uint8_t *restrict c)
{
    for (ptrdiff_t j = lo; j <= hi; j++)
        c[j] = (uint8_t)((p[j] < t) & (a[j] != 0)); /* CELL_DARK or NONE */
}

size_t glottis_segment(gls_glottis *g, const uint8_t *f,
                       const glottis_levels *lev, const glottis_rows *out)
{
    const size_t rows = g->rows, plen = g->plen;
    sample_frame(g, f);
    tissue_reference(g);
    const float tg = glottis_level(lev->grow, g->typ);
    const float ts = glottis_level(lev->seed, g->typ);
    for (size_t i = 0; i < rows; i++)
        g->thr[i] = fminf(tg, glottis_level(g->cap[i], g->typ));
    for (size_t i = 0; i < rows; i++)
        dark_cells(g->img + i * plen, g->allow + i * plen, g->thr[i],
                   g->corridor_lo[i], g->corridor_hi[i], g->cell + i * plen);
    grow_components(g, ts);
    trim_to_core(g, lev);
    return measure_runs(g, out);
}

/* Asks the cache for the pixels the profiles read in frame f (a hint:
 * frames are measured one after the other): into the outer cache while
 * the frame before is segmented, from memory, then (near) into the
 * innermost once it is done, from there: the samples' gathers wait on
 * every line they miss, and this frame's own scratch would have evicted
 * lines fetched that close before. */
static void prefetch_frame(const gls_glottis *g, const uint8_t *f, int near)
{
#if defined(__GNUC__)
    for (size_t y = g->fp_y0; y < g->fp_y1; y++) {
        const uint8_t *row = f + y * g->w;
        if (near) {
            for (size_t x = g->fp_x0; x < g->fp_x1; x += 64)
                __builtin_prefetch(row + x, 0, 3);
            __builtin_prefetch(row + g->fp_x1 - 1, 0, 3);
        } else {
            for (size_t x = g->fp_x0; x < g->fp_x1; x += 64)
                __builtin_prefetch(row + x, 0, 2);
            __builtin_prefetch(row + g->fp_x1 - 1, 0, 2);
        }
    }
#else
    (void)g;
    (void)f;
    (void)near;
#endif
}

void gls_glottis_measure(gls_glottis *g, size_t k)
{
    if (k >= g->n)
        return;
    if (k + 1 < g->n)
        prefetch_frame(g, gls_clip_frame(g->clip, k + 1), 0);
    const size_t off = k * g->rows;
    const glottis_rows out = {g->width + off, g->moment1 + off,
                              g->edge_lo + off, g->edge_hi + off};
    (void)glottis_segment(g, gls_clip_frame(g->clip, k), &g->lev, &out);
    if (k + 1 < g->n)
        prefetch_frame(g, gls_clip_frame(g->clip, k + 1), 1);
    if (k == g->measured)
        g->measured++;
}
