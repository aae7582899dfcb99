/* glissando — glottal contours segmented from high-speed video, and the
 * trajectories they give.
 *
 * A contour file (the GIE_segdata text format) holds, after '#' comment
 * lines, two lines per video frame: the left and then the right glottal
 * contour, each GLS_CONTOUR_ROWS integers, one per image row: the column
 * (x, px) of that fold's edge on that row, 0 where the glottis is not open
 * on the row. The glottal length runs along the rows; the edges move along
 * x.
 *
 * Trajectories as the seed paper defines them: the distance of each fold's
 * edge from the glottal midline, averaged over the medial third of the
 * glottal length. gls_contours_geometry estimates the midline and the
 * glottal length from the whole clip; gls_contours_to_traj measures. */
#ifndef GLISSANDO_CONTOURS_H
#define GLISSANDO_CONTOURS_H

#include <stddef.h>

#include "glissando/status.h"
#include "glissando/traj.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Image rows per contour line (frames were resized to 256 x 256). */
#define GLS_CONTOUR_ROWS 256
/* Largest edge column accepted (px): far beyond any frame width, so only
 * garbage is refused. */
#define GLS_CONTOUR_MAX_PX 65535

/* A clip's contours, as in the file. */
typedef struct {
    size_t frames;      /* video frames (pairs of contour lines) */
    size_t rows;        /* GLS_CONTOUR_ROWS */
    int *x_px;          /* frames x 2 x rows: x_px[(f * 2 + line) * rows + r]
                           is the edge column on row r of frame f in the
                           file's first (line 0) or second (line 1) contour
                           line; 0: not open */
    char comment[256];  /* first comment line without '#', truncated */
} gls_contours;

/* Reads the contour file at path into *out. Returns GLS_OK; GLS_EIO if it
 * cannot be read; GLS_EFORMAT if a line does not hold exactly
 * GLS_CONTOUR_ROWS whole numbers in 0..GLS_CONTOUR_MAX_PX, if the number
 * of contour lines is odd, or if the file is binary; GLS_ENODATA if fewer
 * than 2 frames. diag (may be NULL) names the file and line. Free *out
 * with gls_contours_free. */
gls_status gls_contours_read(const char *path, gls_contours **out,
                             gls_diag *diag);

/* Frees c; NULL is allowed. */
void gls_contours_free(gls_contours *c);

/* The glottis in a clip, estimated over all its frames. */
typedef struct {
    /* Midline x = a + b row (px): per row, the mean over the frames open on
     * that row of the centre (left + right) / 2, then a straight line fitted
     * across rows by Huber-weighted least squares (weights: open frames per
     * row), so that a tilted glottis is followed and stray rows do not pull
     * the line. */
    double midline_a_px;
    double midline_b;          /* px of x per row */
    double cos_tilt;           /* cos(atan(b)): horizontal offsets times
                                  this are distances perpendicular to the
                                  midline */
    /* Glottal length: first..last row open in at least 5 % of the most
     * often open row's frames (so single-frame specks do not count). */
    size_t first_row, last_row;
    /* The medial third of that length, where the trajectories are taken. */
    size_t medial_first_row, medial_last_row;
    /* Side check: fraction of open cells (row, frame) where the file's
     * first contour line lies at smaller x than the midline. */
    double first_line_left_fraction;
    int swapped;               /* 1 if the first line is mostly at larger x:
                                  left and right are then exchanged so that
                                  left_mm is always the image's left fold */
    size_t open_cells;         /* (row, frame) pairs with the glottis open */
} gls_contour_geometry;

/* Estimates the glottis geometry of c into *g. Returns GLS_OK, or
 * GLS_ENODATA (diag set) if the glottis never opens in the clip. */
gls_status gls_contours_geometry(const gls_contours *c,
                                 gls_contour_geometry *g, gls_diag *diag);

/* Turns c into a trajectory at fps_hz (frame rate, > 0) with pixels of
 * mm_per_px (> 0) mm: per frame, each edge's distance from the midline
 * (perpendicular to it, clamped at 0 if an edge crosses it), averaged over
 * the rows of the medial third, where rows with the glottis closed count
 * as 0. left_mm is the fold at the image's smaller x (the file's first line
 * unless g->swapped); whether that is the patient's left depends on the
 * endoscope's view and is not known from the file. Metadata: mm_per_px,
 * frames, midline_a_px, midline_b_px_per_row, midline_tilt_deg,
 * glottis_rows, medial_rows, left_side. Also fills *g if g is not NULL.
 * Returns GLS_OK, GLS_EINVAL (bad fps_hz or mm_per_px), GLS_ENODATA or
 * GLS_ENOMEM with diag set. Free *out with gls_traj_free. */
gls_status gls_contours_to_traj(const gls_contours *c, double fps_hz,
                                double mm_per_px, gls_traj **out,
                                gls_contour_geometry *g, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
