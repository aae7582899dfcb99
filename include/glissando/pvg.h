/* glissando — the phonovibrogram (PVG; Lohscheller et al. 2007, 2008):
 * each fold's edge distance from the glottal midline, at every position
 * along the glottis, over time, as one image: the left fold in the upper
 * half, the right fold mirrored below, so that a symmetric vibration
 * gives an image symmetric about its centre line.
 *
 * A gls_pvg holds the distances; the extraction fills it frame by frame
 * (or a caller from any per-frame segmentation). Layout of the image
 * (gls_pvg_raster, gls_pvg_draw_png): x is time (one column a frame); in
 * the upper half, row 0 is the left fold's position 0 (anterior end)
 * and the row just above the centre line its last position (posterior
 * end); the lower half mirrors the right fold: its posterior end just
 * below the centre line, its anterior end in the bottom row. Colour: the
 * distance over vmax through a black-red-yellow-white ramp (black:
 * closed, at the midline). */
#ifndef GLISSANDO_PVG_H
#define GLISSANDO_PVG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "glissando/glottis.h"
#include "glissando/output.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    size_t frames;     /* time samples */
    size_t positions;  /* positions along the glottis, anterior (0) to
                          posterior (positions - 1), equally spaced */
    double fs_hz;      /* frame rate */
    double *left;      /* frames x positions, row-major: the left fold's
                          edge distance from the midline (>= 0; unit of
                          the caller: px or mm); NaN where not measured */
    double *right;     /* the same for the right fold */
} gls_pvg;

/* Allocates a PVG of frames x positions (both > 0), every distance NaN,
 * in *out. Returns GLS_OK, GLS_EINVAL (a zero size, fs_hz <= 0, NULL
 * out), GLS_ERANGE (too large), GLS_ENOMEM. Free with gls_pvg_free. */
gls_status gls_pvg_alloc(gls_pvg **out, size_t frames, size_t positions,
                         double fs_hz);

/* Frees p; NULL is allowed. */
void gls_pvg_free(gls_pvg *p);

/* Builds the PVG of a finished glottis measurement g (gls_glottis_finish
 * done) in *out: one position per sampling profile, in the order
 * gls_glottis_edges gives them (position 0 at the midline's end a, which
 * extraction does not label anterior or posterior), each edge point's
 * perpendicular distance from the frame's midline (gls_glottis_midline)
 * times unit_per_px (1 for px, the calibration for mm); frames at
 * fs_hz. Returns GLS_OK, GLS_EINVAL, GLS_ENODATA (no profiles), GLS_ENOMEM.
 * Free with gls_pvg_free. */
gls_status gls_pvg_from_glottis(const gls_glottis *g, double fs_hz,
                                double unit_per_px, gls_pvg **out,
                                gls_diag *diag);

/* Returns the largest finite distance of p (either fold), 0 if none. */
double gls_pvg_max(const gls_pvg *p);

/* Writes p as a CSV matrix to fp: metadata (frames, positions, fs_hz,
 * unit, the position convention), then one row a frame:
 * time_s,left_0,...,left_(P-1),right_0,...,right_(P-1), 'nan' where not
 * measured. unit names the distances ("px", "mm"). Returns GLS_OK,
 * GLS_EINVAL for NULL arguments, GLS_EIO on a write error. */
gls_status gls_pvg_write_csv(const gls_pvg *p, const char *unit, FILE *fp);

/* Renders p into rgb (3 bytes a pixel, row-major, width p->frames,
 * height 2 p->positions), as described above, with distances scaled by
 * vmax (> 0; gls_pvg_max(p) for the full range); NaN is drawn grey.
 * Returns GLS_OK or GLS_EINVAL. */
gls_status gls_pvg_raster(const gls_pvg *p, double vmax, uint8_t *rgb);

/* Writes the colour of u (clamped to [0, 1]) on the black-red-yellow-
 * white ramp to rgb[0..2]. */
void gls_pvg_color(double u, uint8_t rgb[3]);

/* Draws p as a PNG at path: the raster stretched to at least 800 x 400
 * pixels, a time axis (s), the fold labels and a colour bar in unit.
 * Returns GLS_OK; GLS_EIO with diag on a write error; GLS_EUNSUPPORTED
 * without cairo; GLS_ENOMEM. The file joins batch (glissando/output.h:
 * renamed into place when the batch ends; NULL: at once). */
gls_status gls_pvg_draw_png(const gls_pvg *p, double vmax, const char *unit,
                            const char *path, gls_output_batch *batch,
                            gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
