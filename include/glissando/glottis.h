/* glissando — the glottis in a high-speed video: segmentation, midline,
 * medial-third edge distances, glottal area (seed §2.2).
 *
 * Plan once, measure every frame, finish once (as FFTW plans):
 *
 *   gls_glottis_locate   clip-wide: finds the glottis as what it is, the
 *                        dark, elongated, connected gap between brighter
 *                        folds whose size changes over the clip (not the
 *                        brightest motion: highlights flicker, shadows
 *                        stay), lays out one sampling profile per pixel of
 *                        length across it, and learns from sample frames
 *                        the gap's and the folds' brightness;
 *   gls_glottis_measure  per frame, allocation-free: segments the gap by
 *                        region growing from its darkest seeds through
 *                        pixels darker than the level half-way from the
 *                        gap to the folds (relative to the local tissue
 *                        brightness of that frame), with sub-pixel
 *                        boundaries where the profile crosses that level;
 *   gls_glottis_finish   clip-wide: the midline (principal axis of all
 *                        frames' masks, following slow drift), the glottal
 *                        ends (the masks' measured extent) and the medial
 *                        third, and from them the left and right edge
 *                        distances, partial areas and glottal area of
 *                        every frame, with quality figures.
 *
 * gls_glottis_extract does all three. Sides: "right" is the fold on the +n
 * side of the midline, n = (cos a, sin a) for the axis u = (sin a, -cos a)
 * at angle a from the image vertical (clockwise): for a near-vertical
 * glottis, right is the image's right. Which is the patient's right
 * depends on the endoscope; callers may swap. Distances are in pixels. */
#ifndef GLISSANDO_GLOTTIS_H
#define GLISSANDO_GLOTTIS_H

#include <stddef.h>
#include <stdint.h>

#include "glissando/status.h"
#include "glissando/video.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int have_roi;             /* non-zero: search only inside the ROI */
    size_t roi_x, roi_y, roi_w, roi_h; /* region of interest (px) */
    size_t locate_frames;     /* frames sampled to find the glottis and
                                 learn its brightness (default 64) */
    double edge_level;        /* where the edge lies between the gap's
                                 brightness (its 10th percentile, 0) and
                                 the folds' (a ring 4-8 px outside, 1):
                                 0.47, about the half level of a blurred
                                 step, the level at which seeded growth
                                 matched the BAGLS U-Net masks of BAGLS
                                 clip 0 (IoU 0.94) */
    size_t drift_window;      /* half-width (frames) of the local fit that
                                 follows the glottis through camera drift,
                                 across and along its axis; 0, or a clip
                                 shorter than 4 windows: one fixed midline
                                 (default 64) */
    int have_midline;         /* non-zero: the midline is given, through
                                 (midline_x[0], midline_y[0]) and
                                 (midline_x[1], midline_y[1]) (px), fixed
                                 over the clip, instead of being fitted */
    double midline_x[2], midline_y[2];
} gls_glottis_options;

/* Returns the defaults documented above (no ROI). */
gls_glottis_options gls_glottis_default_options(void);

typedef struct gls_glottis gls_glottis;

/* Returns GLS_OK if options o (NULL: defaults) suit frames of width x
 * height px (the ROI fits them, the midline's points are 4 px apart, the
 * edge level in range), else GLS_ERANGE with diag saying which: what
 * gls_glottis_locate checks of its options, for a caller that knows the
 * frame size before decoding a whole clip. */
gls_status gls_glottis_options_check(const gls_glottis_options *o,
                                     size_t width, size_t height,
                                     gls_diag *diag);

/* Locates the glottis in clip c (read-only; it must stay alive until
 * gls_glottis_finish) and plans the measurement, in *out. Returns GLS_OK;
 * GLS_ERANGE for a bad ROI or options; GLS_ENODATA if the clip has fewer
 * than 2 frames or holds no dark, elongated gap whose size changes (diag
 * says why, in one sentence); GLS_ENOMEM. Free with gls_glottis_free. */
gls_status gls_glottis_locate(const gls_clip *c, const gls_glottis_options *o,
                              gls_glottis **out, gls_diag *diag);

/* Frees g; NULL is allowed. */
void gls_glottis_free(gls_glottis *g);

/* Measures frame k (of the clip given to gls_glottis_locate; frames in
 * increasing order). Never allocates. */
void gls_glottis_measure(gls_glottis *g, size_t k);

/* Where the glottis is and what was found, once finished. Coordinates in
 * pixels of the frame (centres at integers, x right, y down). */
typedef struct {
    double angle_deg;         /* midline angle from the vertical (clockwise) */
    double ux, uy, nx, ny;    /* axis (pointing up) and normal unit vectors */
    double end_a_x, end_a_y;  /* glottal end at the axis's negative side
                                 (lower in the image), mean over the clip */
    double end_b_x, end_b_y;  /* the other end */
    double length_px;         /* glottal length between the ends */
    double medial_a_px, medial_b_px; /* the medial third, as distances from
                                 end a along the axis */
    double gap_ratio;         /* gap brightness / fold brightness */
    double contrast;          /* 1 - gap_ratio: the gap's contrast to the
                                 folds beside it (quality; poor below 0.3) */
    double drift_px;          /* largest midline shift across the glottis
                                 over the clip (camera drift, px) */
    double drift_along_px;    /* largest shift along the glottis (px);
                                 drift is followed only in clips longer
                                 than 4 drift windows */
    size_t open_frames;       /* frames with an open medial glottis */
    size_t segmented_frames;  /* frames in which a gap was segmented */
    double midline_stability_deg; /* angle between the midlines of the
                                 clip's first and second half (quality) */
    double midline_stability_px;  /* their distance at the medial centre */
    size_t profiles;          /* sampling profiles along the glottis */
    double profile_half_px;   /* their half-length (px) */
    int bright_gap;           /* non-zero: the gap is bright on a dark
                                 ground (a segmentation mask), found by
                                 inverting the frames */
    double roi_x, roi_y, roi_w, roi_h; /* the region searched */
} gls_glottis_geometry;

/* Per-frame results, owned by g. */
typedef struct {
    size_t n;                 /* frames */
    const double *left_px;    /* medial-third distance of the left (-n)
                                 fold's edge from the midline (px, >= 0) */
    const double *right_px;   /* same for the right (+n) fold */
    const double *area_px2;   /* glottal area: the mask's area (px^2) */
    const double *area_left_px2;  /* the part of it on the -n side of the
                                 midline (the left GAW) */
    const double *area_right_px2; /* on the +n side */
    const double *length_px;  /* the mask's extent along the midline (px;
                                 0 when closed) */
    const double *offset_px;  /* midline shift along n at the glottis
                                 centre (camera drift; px) */
} gls_glottis_series;

/* Finishes the clip-wide steps after every frame was measured. Returns
 * GLS_OK; GLS_ENODATA if no frame shows an open glottis (diag says so);
 * GLS_ERANGE if a given midline runs across the glottis; GLS_EINVAL if
 * frames were not all measured. */
gls_status gls_glottis_finish(gls_glottis *g, gls_diag *diag);

/* Returns the geometry (valid after gls_glottis_finish). */
const gls_glottis_geometry *gls_glottis_get_geometry(const gls_glottis *g);

/* Returns the per-frame series (valid after gls_glottis_finish). */
gls_glottis_series gls_glottis_get_series(const gls_glottis *g);

/* Writes the detected edges of frame k for overlays: for each profile
 * along the glottis (at most max points), the image coordinates of the
 * left edge (xy_left[2 i], xy_left[2 i + 1]) and the right edge, and a
 * flag medial[i] set for the medial third (may be NULL). Rows where the
 * glottis is closed give both edges on the midline. Returns the count. */
size_t gls_glottis_edges(const gls_glottis *g, size_t k, double *xy_left,
                         double *xy_right, int *medial, size_t max);

/* Returns the midline of frame k (after drift) as two image points, at the
 * glottal ends: (x[0], y[0]) end a, (x[1], y[1]) end b. */
void gls_glottis_midline(const gls_glottis *g, size_t k, double x[2],
                         double y[2]);

/* Writes the segmentation of frame k as a w x h image (the clip's frame
 * size) into out: 255 where the glottis is, 0 elsewhere. Each profile's
 * mask spans from its leftmost to its rightmost gap boundary. */
void gls_glottis_mask(const gls_glottis *g, size_t k, uint8_t *out);

/* Fills the digital kymogram: for every frame k, len luma samples (len
 * from gls_glottis_kymogram_len) along the line through the centre of the
 * medial third, perpendicular to the mean midline, from the left (-n) to
 * the right (+n) end, into out[k * len + j]. */
size_t gls_glottis_kymogram_len(const gls_glottis *g);
void gls_glottis_kymogram(const gls_glottis *g, uint8_t *out);

/* Locate, measure every frame, finish. On success *out holds the finished
 * measurement; free it with gls_glottis_free. */
gls_status gls_glottis_extract(const gls_clip *c,
                               const gls_glottis_options *o,
                               gls_glottis **out, gls_diag *diag);

/* ---- segmentations made elsewhere -------------------------------------
 * Per-frame glottis masks (a network's, OpenHSV's mask video, BAGLS's
 * N_seg.png, glissando's own --mask) measured by the same clip-wide steps
 * as gls_glottis_finish: the midline, the ends, the medial third, the
 * edges and areas. */

/* What gls_glottis_from_masks found in the masks. */
typedef struct {
    unsigned threshold;       /* a pixel at or above this is glottis: half
                                 the masks' brightest value, plus one */
    size_t mask_width, mask_height; /* the masks' own frame size (px) */
    double scale;             /* video px per mask px (1: the same size) */
    size_t empty_frames;      /* frames with no glottis pixel (closed) */
    size_t multi_blob_frames; /* frames with several disconnected blobs:
                                 the largest elongated one is the glottis,
                                 with those whose centres lie along its
                                 axis (the clip's: a glottis closed in its
                                 middle), the others are left out */
    size_t dropped_frames;    /* frames with blobs left out */
    size_t dropped_px;        /* the pixels of the blobs left out */
    size_t grey_px;           /* pixels between 1/16 and 15/16 of the
                                 brightest (a lossy video's ringing) */
    int subpixel_rows;        /* non-zero: glissando's own masks, measured
                                 from the sub-pixel rows they carry (their
                                 texts), which draw exactly their pixels */
} gls_glottis_masks_info;

/* Returns an info with every count 0 and scale 1. */
gls_glottis_masks_info gls_glottis_masks_info_empty(void);

/* The key under which glissando's own masks carry their sub-pixel rows
 * (a PNG tEXt chunk per frame; gls_video_write_options.frame_text). */
#define GLS_GLOTTIS_MASK_TEXT_KEY "glissando-rows"

/* Returns the bytes (with the final NUL) that gls_glottis_mask_text
 * needs for a finished measurement g. */
size_t gls_glottis_mask_text_len(const gls_glottis *g);

/* Writes into buf (cap bytes, at least gls_glottis_mask_text_len) the
 * text that goes with frame k's mask (gls_glottis_mask): the sub-pixel
 * rows of its segmentation, which the pixels of a mask have lost, so
 * that gls_glottis_from_masks measures glissando's own masks exactly as
 * the segmentation that drew them. Returns its length, 0 if cap is too
 * small or k out of range. */
size_t gls_glottis_mask_text(const gls_glottis *g, size_t k, char *buf,
                             size_t cap);

/* Measures the glottis from masks (frame k of masks is the glottis of
 * frame k: 0 outside it, non-zero on it; a lossy video's values are cut
 * at half the brightest) into a finished measurement in *out, as
 * gls_glottis_extract does from a video; free it with gls_glottis_free.
 * video (NULL: none) gives the frame size, which the masks must have or
 * be a scaling of (distances are then in the video's pixels), and its
 * frames for gls_glottis_kymogram; it must have masks->n frames and stay
 * alive as long as *out. texts (NULL: none) holds each mask's text under
 * GLS_GLOTTIS_MASK_TEXT_KEY (NULL where it has none): if every frame has
 * glissando's, of consecutive frames, and they draw exactly the masks'
 * pixels (masks the video's size), the rows are taken from them (see
 * gls_glottis_mask_text); else from the pixels. Options o (NULL: defaults) as for
 * gls_glottis_extract; the ROI and edge level do not apply. info (NULL
 * allowed) says what was found. Returns GLS_OK; GLS_ENODATA if there are
 * fewer than 2 frames or the masks are empty in every frame; GLS_EFORMAT
 * if they are not binary (more grey pixels than bright ones: a video, not
 * masks); GLS_ERANGE if their size or frame count does not match the
 * video's, or for bad options; GLS_ENOMEM. diag says which, in one
 * sentence (also GLS_EFORMAT for masks white in most pixels: inverted).
 * The geometry's gap_ratio and contrast are NAN (the masks have
 * no brightness). */
gls_status gls_glottis_from_masks(const gls_clip *masks, const gls_clip *video,
                                  const char *const *texts,
                                  const gls_glottis_options *o,
                                  gls_glottis_masks_info *info,
                                  gls_glottis **out, gls_diag *diag);

/* How two finished measurements of the same clip agree. */
typedef struct {
    size_t frames;            /* frames compared */
    double area_r;            /* correlation of the glottal areas */
    double left_median_px;    /* median |difference| of the left edges */
    double right_median_px;   /* of the right edges */
    double angle_deg;         /* between the midlines */
    double centre_px;         /* the second's medial centre from the
                                 first's midline between its ends */
    double own_length_px;     /* the first's glottal length */
} gls_glottis_agreement;

/* Compares measurement ext (n frames) with own over own's frames offset
 * to offset + n - 1, into *out. Returns GLS_OK; GLS_EINVAL if those
 * frames are not all own's or ext has fewer than 2; GLS_ENOMEM. */
gls_status gls_glottis_compare(const gls_glottis *own, const gls_glottis *ext,
                               size_t offset, gls_glottis_agreement *out);

#ifdef __cplusplus
}
#endif

#endif
