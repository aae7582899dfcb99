/* glissando — the stages of one recording as library calls, above the
 * figures: what the program's subcommands and the Python package share,
 * so that a stage's judgement of its results is written once.
 *
 * The warnings a stage finds go into a caller's gls_warning_list
 * (glissando/warning.h); the library prints none of them. */
#ifndef GLISSANDO_PIPELINE_H
#define GLISSANDO_PIPELINE_H

#include "glissando/invert.h"
#include "glissando/status.h"
#include "glissando/traj.h"
#include "glissando/warning.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Appends to l what an inversion's result says of itself, in this order:
 * the fit's verdict where it did not converge (gls_invert_verdict_text;
 * more_passes the caller's way to ask for more passes, NULL for none),
 * the length rule's warning, a note of what absolute Ps rests on (its
 * scale and range, the calibration's leverage, the mass rule where Q
 * changes; none for a stated scale), and the result's own note. where
 * names the recording in the messages (the input as given); method may be
 * NULL (the default method). traj is the recording inverted (its
 * mm_per_px metadata). Returns GLS_OK, GLS_EINVAL for a NULL argument, or
 * GLS_ENOMEM (l holds what was appended before). */
gls_status gls_pipeline_invert_warnings(const gls_invert_result *res,
                                        const gls_traj *traj, const char *where,
                                        const char *method,
                                        const char *more_passes,
                                        gls_warning_list *l);

#ifdef __cplusplus
}
#endif

#endif
