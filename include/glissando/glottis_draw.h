/* glissando — pictures of an extraction for checking by eye: the digital
 * kymogram along the medial line and overlays of the detected edges on
 * frames, as PNG drawn with cairo.
 *
 * Built without cairo (GLS_HAVE_CAIRO undefined) both functions return
 * GLS_EUNSUPPORTED. Outputs are written whole or not at all. */
#ifndef GLISSANDO_GLOTTIS_DRAW_H
#define GLISSANDO_GLOTTIS_DRAW_H

#include <stddef.h>

#include "glissando/glottis.h"
#include "glissando/output.h"
#include "glissando/status.h"
#include "glissando/video.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Returns 1 if this build can draw (it has cairo), else 0. */
int gls_glottis_draw_available(void);

/* What the kymogram's axes say. */
typedef struct {
    double fps;       /* frame rate (Hz): the time axis in ms; 0: frames */
    double mm_per_px; /* calibration: the scale bar in mm; 0: in pixels */
} gls_glottis_draw_options;

/* Returns the defaults: fps 0 and mm_per_px 0 (frames and pixels). */
gls_glottis_draw_options gls_glottis_draw_default_options(void);

/* Writes the digital kymogram of the finished extraction g of clip c to
 * path (PNG): time runs to the right, one column per frame (every m-th
 * frame for clips longer than 2000, so that the picture is at most 2000
 * columns wide, and the time axis says so), the line across the glottis at the
 * centre of the medial third runs down from the left (-n) fold to the
 * right (+n) one, magnified to at least 300 px across (and short clips
 * to at least 600 px of time); the detected medial-third left and
 * right edges are drawn over it in red and green, the midline in yellow.
 * Below it a time axis: ticks every 1, 2 or 5 x 10^k ms (frames without
 * o->fps), 4 to 10 of them, labelled; right of it a scale bar: the
 * longest of 1, 2 or 5 x 10^k mm (px without o->mm_per_px) that is at
 * most a third of the line across, labelled; under the axis a legend of
 * the three lines. Around the picture the
 * background is (250, 250, 245), never a grey. o may be NULL (defaults).
 * Returns GLS_OK, GLS_EINVAL (g not finished, or of another clip; a rate
 * or scale below 0), GLS_EUNSUPPORTED (no cairo), GLS_EIO or
 * GLS_ENOMEM. The PNG joins batch (glissando/output.h: renamed into
 * place when the batch ends; NULL: at once). */
gls_status gls_glottis_draw_kymogram(const char *path, const gls_glottis *g,
                                     const gls_clip *c,
                                     const gls_glottis_draw_options *o,
                                     gls_output_batch *batch, gls_diag *diag);

/* Writes frame k of clip c to path (PNG) with the extraction g drawn over
 * it: the ROI (blue), the midline of that frame between the glottal ends
 * (yellow), the medial third's limits (cyan), and the detected left (red)
 * and right (green) edge on every profile, bold in the medial third.
 * The picture shows a box around the glottis (its ends, the profiles'
 * reach and 16 px), magnified by an integer factor (up to 8) to about
 * 640 px. Returns as
 * gls_glottis_draw_kymogram. */
gls_status gls_glottis_draw_overlay(const char *path, const gls_glottis *g,
                                    const gls_clip *c, size_t k,
                                    gls_output_batch *batch, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
