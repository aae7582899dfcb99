/* glissando — the figures of a recording's report besides the seed's
 * (glissando/plot.h): the glottal area waveform and the tension factor
 * Q(t), built on the same figure engine, so they are written as PNG, SVG
 * and PDF like every figure. */
#ifndef GLISSANDO_PLOT_RECORD_H
#define GLISSANDO_PLOT_RECORD_H

#include <stddef.h>

#include "glissando/plot.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GLS_PLOT_NAME_AREA "area"
#define GLS_PLOT_NAME_TENSION "tension"

/* The glottal area waveform: n samples at t_s (s) of the area and,
 * optionally, its parts left and right of the midline, in unit (the
 * file's, e.g. "mm\xC2\xB2"). */
typedef struct {
    size_t n;
    const double *t_s;
    const double *area;
    const double *left;   /* NULL: absent (left and right: both or neither) */
    const double *right;
    const char *unit;     /* the y label's unit; NULL: none */
    double zoom_len_s;    /* panel b)'s length from the start; 0: 25 ms */
    const char *title;    /* NULL: a default */
    const char *caption;  /* NULL: none */
} gls_plot_area_data;

/* area: a) the whole waveform, b) its first zoom_len_s. Returns as the
 * builders of plot.h. */
gls_status gls_plot_area(const gls_plot_area_data *d, gls_figure **out,
                         gls_diag *diag);

/* Q(t) per analysis frame, the right side's and q_asym after a two-sided
 * fit, and where the inversion gives them, the lower and upper ends of
 * an uncertainty band (all NULL-able but t_s and q). */
typedef struct {
    size_t n;
    const double *t_s;
    const double *q;
    const double *q_lo, *q_hi;
    const double *q_right;
    const double *q_right_lo, *q_right_hi;
    const char *title;
    const char *caption;
    const double *q_asym;
    const double *q_asym_lo, *q_asym_hi;
    /* Non-zero: the frames do not resolve a change (a stationary fit, or
     * frames that all see the same cycles), so each parameter is drawn as
     * one value, the median over the frames, across the recording's span
     * [t0_s, t1_s], with the widest of its frames' intervals, and the
     * panel's title gives both in numbers. constant_why (NULL: "a
     * stationary fit") says why, in the panel's title. */
    int constant;
    double t0_s, t1_s;
    const char *constant_why;
} gls_plot_tension_data;

/* tension: one panel per quantity, each on its own y axis: a) Q(t) (and
 * Q_right(t)), b) q_asym(t) after a two-sided fit; their bands dotted
 * (a band without a finite end is neither drawn nor listed).
 * Returns as the builders of plot.h. */
gls_status gls_plot_tension(const gls_plot_tension_data *d, gls_figure **out,
                            gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
