/* glissando — a finished glottis measurement as a trajectory: what
 * `glissando extract` writes and the Python package's extract() returns.
 *
 * The file (SPEC §4, docs/io.md): a title line, the recording's metadata
 * (source, video format and size, the segmentation, fs_hz with its
 * source, units, the calibration with its source and relative sd, the
 * side convention, the midline, the glottal length, drift and quality
 * figures), a line on the columns, then time_s, left_mm, right_mm,
 * glottal_area_mm2, left_area_mm2, right_area_mm2, glottal_length_mm,
 * midline_offset_mm; without a calibration the same in pixels (left_px,
 * glottal_area_px2, ...; units=px), which the trajectory reader refuses
 * with a hint. */
#ifndef GLISSANDO_GLOTTIS_TRAJ_H
#define GLISSANDO_GLOTTIS_TRAJ_H

#include <stddef.h>

#include "glissando/glottis.h"
#include "glissando/output.h"
#include "glissando/status.h"
#include "glissando/traj.h"
#include "glissando/video.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the measurement alone does not say: the frame rate, the
 * calibration, the side convention, where the frames and the
 * segmentation came from. */
typedef struct {
    double fs_hz;                 /* the frame rate (Hz, finite, > 0) */
    const char *fps_source;       /* where it came from ("given",
                                     "container"; required) */
    double mm_per_px;             /* the calibration (mm per px, > 0);
                                     0: distances in pixels */
    const char *mm_per_px_source; /* with a calibration: where it came
                                     from ("assumed", "estimated",
                                     "measured"; required then) */
    double mm_per_px_rel_sd;      /* with a calibration: its relative
                                     standard deviation (>= 0) */
    int swap_sides;               /* non-zero: left_* is the fold on the
                                     image's right (larger x) */
    size_t frame_offset;          /* the video frame of the first measured
                                     one: sample k is at (k + offset) /
                                     fs_hz */
    const char *source;           /* the recording's path (the video's, or
                                     the masks' without a video; required) */
    const char *masks;            /* NULL: glissando's own segmentation;
                                     else the path of the masks it was
                                     read from */
    const gls_glottis_masks_info *masks_info; /* with masks: what was
                                     found in them (required then) */
    const gls_glottis_agreement *agreement; /* with masks and a video: how
                                     they agree with glissando's own
                                     segmentation of it; NULL: not
                                     compared */
} gls_glottis_traj_options;

/* Returns the defaults: fs_hz 0 (to be given), fps_source "given", no
 * calibration (pixels), no swap, offset 0, glissando's own segmentation,
 * every pointer but fps_source NULL. */
gls_glottis_traj_options gls_glottis_traj_default_options(void);

/* The most extra columns a gls_glottis_traj has. */
#define GLS_GLOTTIS_TRAJ_MAX_COLUMNS 7

/* A measurement as a trajectory. traj holds the times (s), the sides (m)
 * with a calibration (both NULL in pixels) and the metadata in file
 * order; columns every column after time_s, the sides first (names from
 * glissando/columns.h, values in the file's unit, mm or px, and their
 * printf format). Everything is owned by the struct: free it with
 * gls_glottis_traj_free. */
typedef struct {
    gls_traj *traj;
    size_t ncolumns;
    gls_traj_column columns[GLS_GLOTTIS_TRAJ_MAX_COLUMNS];
    double *values;               /* the columns' storage (the library's) */
} gls_glottis_traj;

/* Converts the finished measurement g of the frames c (what was measured:
 * the clip, or the video's frames the masks cover; its format, codec,
 * colour and size go to the metadata) with options o into *out.
 * Distances are the series of g (gls_glottis_get_series) times
 * mm_per_px (mm; areas times its square) or as they are (px), the sides
 * exchanged if o->swap_sides. Returns GLS_OK; GLS_EINVAL for NULL
 * arguments, a bad fs_hz, mm_per_px or relative sd, a missing source,
 * fps_source, mm_per_px_source or masks_info, or c's frame count not g's
 * (diag says which); GLS_ENOMEM. *out is NULL on failure. */
gls_status gls_glottis_to_traj(const gls_glottis *g, const gls_clip *c,
                               const gls_glottis_traj_options *o,
                               gls_glottis_traj **out, gls_diag *diag);

/* Frees x and everything it owns; NULL is allowed. */
void gls_glottis_traj_free(gls_glottis_traj *x);

/* Writes x to path, atomically, through gls_traj_write_columns: the
 * title, x->traj's metadata in its order (fs_hz among it), the line on
 * the columns, the header and the rows (time with 9 decimals, distances
 * and areas with 6), as an output of batch (NULL: none). Returns as
 * gls_traj_write_columns. */
gls_status gls_glottis_traj_write(const char *path, const gls_glottis_traj *x,
                                  gls_output_batch *batch, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
