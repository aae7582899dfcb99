/* Private to the glottis extraction (src/extract/glottis*.c): the plan
 * and results of one extraction, and the helpers its stages share.
 *
 * Coordinates of the plan: the profiles run across a first axis found by
 * gls_glottis_locate, through (cx, cy) with unit vector u along the
 * glottis and n across it (n to the image's right of u pointing up).
 * Position s along u and r across it, in px from (cx, cy); profile i sits
 * at s = s_first + i, its sample j at r = j - half. */
#ifndef GLS_EXTRACT_GLOTTIS_PRIVATE_H
#define GLS_EXTRACT_GLOTTIS_PRIVATE_H

#include "glissando/glottis.h"

#include <stddef.h>
#include <stdint.h>

/* Cells of the segmentation grid (profile x sample). */
enum { CELL_NONE = 0, CELL_DARK = 1, CELL_GAP = 2, CELL_REJECTED = 3 };

/* Brightness levels of the gap and of the folds beside it, and the
 * thresholds, as fractions of the frame's tissue level (gls_glottis.typ:
 * one level per frame, which follows the lighting's flicker;
 * glottis_level gives a threshold in grey levels). */
typedef struct {
    double gap;               /* 10th percentile inside the masks */
    double fold;              /* median in a ring 4-8 px outside them */
    double grow;              /* growth threshold (fraction) */
    double seed;              /* seed threshold (fraction) */
} glottis_levels;

/* A run of dark cells on one profile (glottis_segment's components):
 * samples lo..hi, the union-find parent (a lower run index, or itself),
 * and, on a component's root, the component's cells and seeds. */
typedef struct {
    uint32_t parent, cells, seeds;
    int16_t lo, hi;
} glottis_run;

/* One frame's segmentation, per profile. */
typedef struct {
    float *width;             /* gap width (px) */
    float *moment1;           /* integral of r over the gap (px^2) */
    float *edge_lo, *edge_hi; /* leftmost and rightmost boundary (r, px) */
} glottis_rows;

struct gls_glottis {
    const gls_clip *clip;
    gls_glottis_options o;
    size_t w, h, n;
    size_t rx0, ry0, rx1, ry1;   /* region searched, half-open */
    int invert;                  /* bright gap on dark (a mask): 255 - v */
    double cx, cy, ux, uy, nx, ny; /* the profiles' frame */
    size_t rows;                 /* profiles, one per px along the axis */
    double s_first;              /* s of profile 0 */
    size_t half, plen;           /* profile half-length and length */
    int32_t *off;                /* rows * plen top-left pixel offsets */
    size_t fp_x0, fp_x1, fp_y0, fp_y1; /* the pixels the profiles read,
                                    half-open (for prefetching) */
    float *wt;                   /* bilinear weights, 4 per cell, in
                                    blocks of 8 cells (GLOTTIS_WT) */
    int gather_ok;               /* the offsets allow 32-bit gathers */
    int gather_shift;            /* read each gather at offset + this */
    int sample_vector;           /* glottis_sample uses AVX2 */
    int16_t *corridor_lo, *corridor_hi; /* rows: where growth may go */
    int16_t *seed_lo, *seed_hi;  /* rows: where seeds may lie */
    int16_t *gap_lo, *gap_hi;    /* rows: this frame's gap cells lie in
                                    gap_lo..gap_hi (0, -1: none) */
    int narrow;                  /* measuring: only the spans are
                                    smoothed (glottis_plan_narrow) */
    int16_t *span_lo, *span_hi;  /* rows: the smoothed samples measuring
                                    reads (the corridor +- REF_MARGIN) */
    uint8_t *allow;              /* rows * plen: 1 where the gap may go
                                    (all, until glottis_exclude_static) */
    glottis_levels lev;
    /* per-frame scratch (allocation-free measuring) */
    float *img;                  /* rows * plen straightened frame */
    float *tmp;                  /* rows * plen */
    float typ;                   /* the frame's tissue level: the 70th
                                    percentile of the samples of profiles
                                    typ_first..typ_last */
    size_t typ_first, typ_last;  /* the profiles the glottis was found
                                    on (those with seeds) */
    float *cap;                  /* rows: the highest growth level on
                                    each profile (fraction of typ), below
                                    the folds beside the gap there
                                    (glottis_learn_levels; +inf until) */
    float *thr;                  /* rows: this frame's growth threshold
                                    (grey levels) on each profile */
    uint8_t *cell;               /* rows * plen cell states (CELL_NONE
                                    outside the corridor, always) */
    int dist_far;                /* the distances' part of g->work is
                                    all CORE_FAR (glottis_segment.c) */
    uint32_t *work;              /* rows * plen of scratch */
    glottis_run *run;            /* rows * plen / 2 + rows dark runs */
    uint32_t *run_first;         /* rows + 1: profile i's runs are
                                    run_first[i]..run_first[i + 1] - 1 */
    /* per-frame results, n * rows each */
    float *width, *moment1, *edge_lo, *edge_hi;
    size_t measured;
    int finished;
    /* finished results */
    double *res;                 /* one block for the arrays below */
    double *left, *right, *area, *area_left, *area_right, *length;
    double *offset;              /* n: midline shift across (px) */
    double *drift_r, *drift_s;   /* n: drift across / along the axis (px) */
    double mid_r0, mid_slope;    /* the mean midline: r = mid_r0 +
                                    mid_slope * s */
    double end_a_s, end_b_s;     /* glottal ends along s (mean frame) */
    double medial_a_s, medial_b_s; /* the medial third */
    gls_glottis_geometry geo;
};

/* Index in g->wt of weight c (0..3: upper left, upper right, lower
 * left, lower right) of cell i: the weights lie in blocks of eight cells,
 * each block its eight upper-left weights, then the upper-right ones, ...
 * (so that eight cells' weights load as four vectors). */
#define GLOTTIS_WT(i, c) (((i) & ~(size_t)7) * 4 + (size_t)(c) * 8 + ((i) & 7))

/* The bilinear samples of every cell of frame f (rows * plen) into out,
 * 255 - v if g->invert (see glottis_sample.c). Never allocates. */
void glottis_sample(const gls_glottis *g, const uint8_t *f, float *out);

/* The same, cells [from, to), one at a time: the reference the vector
 * loop must match bit for bit. */
void glottis_sample_scalar(const gls_glottis *g, const uint8_t *f, float *out,
                           size_t from, size_t to);

/* Non-zero if glottis_sample may use its vector loop on g's layout and
 * this processor. */
int glottis_sample_vector_ok(const gls_glottis *g);

/* The threshold (grey levels) at level x (a fraction of the tissue
 * level, as glottis_levels.grow) in a frame whose tissue level is typ. */
static inline float glottis_level(double x, float typ)
{
    return (float)(x * (double)typ);
}

/* k-th smallest of a[0..n) (reorders a). */
float glottis_select(float *a, size_t n, size_t k);

/* The q-quantile (0..1) of a[0..n) (reorders a). */
float glottis_quantile(float *a, size_t n, double q);

/* Frame j of the K frames sampled evenly over the clip (first to last),
 * which locating, the levels and the static cells look at. */
size_t glottis_sample_frame(const gls_glottis *g, size_t j, size_t K);

/* The 3 x 3 binomial smoothing (about a 0.7 px Gaussian) of the w x h
 * image in into out (edges clamped; in != out). */
void glottis_smooth3(const float *in, float *out, size_t w, size_t h);

/* glottis_smooth3 on columns lo[i]..hi[i] of each row i only (the same
 * values there; the other columns of out untouched). */
void glottis_smooth3_spans(const float *in, float *out, size_t w, size_t h,
                           const int16_t *lo, const int16_t *hi);

/* Bilinear sample of frame f (w x h) at (x, y), clamped to the frame. The
 * one place where the extraction interpolates the image. */
double glottis_bilinear(const uint8_t *f, size_t w, size_t h, double x,
                        double y);

/* Lays out the profiles of g for its frame, rows, s_first and half, with
 * their bilinear weights, and the per-frame scratch. Returns GLS_OK or
 * GLS_ENOMEM. */
gls_status glottis_layout(gls_glottis *g);

/* Segments frame f into the per-profile rows out (each rows long) with
 * the levels lev; returns the number of gap cells. Fills g->img, g->typ
 * and g->cell. Never allocates. */
size_t glottis_segment(gls_glottis *g, const uint8_t *f,
                       const glottis_levels *lev, const glottis_rows *out);

/* Once the levels are learnt (the corridor fixed): sets g->span_lo,
 * span_hi, the samples glottis_segment then smooths, and g->narrow. */
void glottis_plan_narrow(gls_glottis *g);

/* Finds the glottis in the clip (steps of gls_glottis_locate): sets the
 * profiles' frame, rows, corridor and seeds. Returns GLS_OK, GLS_ENODATA
 * with diag, or GLS_ENOMEM. */
gls_status glottis_find(gls_glottis *g, gls_diag *diag);

/* Learns the gap and fold levels from sample frames. Returns GLS_OK,
 * GLS_ENODATA with diag, or GLS_ENOMEM. */
gls_status glottis_learn_levels(gls_glottis *g, gls_diag *diag);

/* Marks the static dark cells that are not the glottis (see
 * glottis_static.c) in g->allow, from K sample frames segmented with
 * g->lev. Returns GLS_OK or GLS_ENOMEM. */
gls_status glottis_exclude_static(gls_glottis *g, size_t K);

#endif
