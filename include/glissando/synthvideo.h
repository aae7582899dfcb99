/* glissando — synthetic high-speed videos of vocal folds with known edges.
 *
 * A test bench for the extraction (glissando/glottis.h): two bright folds
 * around a dark glottal gap whose left and right edges follow given
 * trajectories, with a lens-shaped opening along the glottis, at a chosen
 * tilt, seen through a Gaussian blur, with sensor noise, brightness
 * flicker, endoscope vignetting and slow camera drift.
 *
 * Geometry (pixel centres at integer coordinates, x right, y down): the
 * glottal axis u = (sin tilt, -cos tilt) points "up" for tilt = 0 and the
 * normal n = (cos tilt, sin tilt) to the image's right. At position s along
 * the axis (|s| <= L/2) the right fold's edge lies at r = +a_R(t) p(s) and
 * the left fold's at r = -a_L(t) p(s) across it, with the lens profile
 * p(s) = (1 - (2 s / L)^2)^kappa scaled so that its mean over the medial
 * third (|s| <= L/6) is exactly 1: the given trajectories are then the
 * medial-third averages that the seed paper's trajectories are. */
#ifndef GLISSANDO_SYNTHVIDEO_H
#define GLISSANDO_SYNTHVIDEO_H

#include <stddef.h>

#include "glissando/status.h"
#include "glissando/video.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    size_t width, height;  /* frame size (px) */
    double centre_x_px, centre_y_px; /* glottis centre at frame 0 */
    double length_px;      /* glottal length L (px) */
    double tilt_deg;       /* axis angle from the image vertical, clockwise */
    double lens_kappa;     /* exponent of the lens profile (> 0; 1: parabola) */
    double blur_px;        /* standard deviation of the Gaussian blur (px) */
    double tissue;         /* fold brightness (grey levels, 0-255) */
    double gap;            /* glottal gap brightness (grey levels) */
    double texture;        /* relative amplitude of the tissue texture */
    double noise;          /* sensor noise standard deviation (grey levels) */
    double flicker;        /* relative brightness flicker amplitude */
    double vignette;       /* relative darkening at the frame corners */
    double drift_x_px, drift_y_px; /* camera drift over the clip (px) */
    double shadow;         /* relative darkening of a band of tissue beside
                              the folds (ventricular shadow; 0 none) */
    double shadow_px;      /* its distance from the glottal axis (px) */
    size_t highlights;     /* specular highlights on the folds: small
                              saturating spots that flicker on and off */
    double chink_px;       /* width of a posterior gap that never closes:
                              the edges stay apart by up to this much over
                              the posterior third (0 none) */
    double end_shadow;     /* relative darkening of a static patch of tissue
                              beside the posterior end (a shadow in a fold
                              of tissue that touches the glottis, 22 px
                              along from 8 px inside the end, 10 px across;
                              0 none) */
    double end_shadow_px;  /* its centre's distance across the axis (px;
                              positive: to the +n side) */
    double fold_ramp;      /* the folds' brightness along the glottis:
                              tissue x (1 + fold_ramp s / (L / 2)), brighter
                              towards the posterior end (+s) for a
                              positive value, the gap's unchanged (one end
                              lit more than the other; in (-1, 1), 0 none) */
    double fold_rise;      /* the tissue brighter away from the axis
                              towards the glottal ends: tissue x (1 +
                              fold_rise min(|r| / 30 px, 1) (s / (L/2))^2),
                              so that beside the ends the folds' edges are
                              dimmer than the lit tissue further out (in
                              [0, 4], 0 none) */
    unsigned long seed;    /* noise and flicker seed */
    /* Optional progress report, fraction of the frames rendered in [0, 1],
     * called about every 1 % of them; may be NULL. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
} gls_synth_options;

/* Returns the defaults: 256 x 256, centre (128, 128), L = 160 px, tilt 0,
 * kappa 1, blur 1 px, tissue 170, gap 25, texture 0.05, and no noise,
 * flicker, vignetting, drift, shadow (at 40 px), highlights, chink or
 * end shadow (at 8 px), fold ramp or rise;
 * seed 1. The posterior end is at +s (up for tilt 0); the chink leaves the
 * medial third as given; no progress report. */
gls_synth_options gls_synth_default_options(void);

/* Returns the lens profile p(s) of o at s_px along the axis (0 outside). */
double gls_synth_profile(const gls_synth_options *o, double s_px);

/* Returns the drift offset (px) of frame k of n: the scene moves by
 * (dx, dy) = drift * (1 - cos(pi k / (n - 1))) / 2. */
void gls_synth_drift(const gls_synth_options *o, size_t k, size_t n,
                     double *dx_px, double *dy_px);

/* Largest lens profile exponent gls_synth_render takes. */
#define GLS_SYNTH_MAX_LENS 50.0

/* Returns GLS_OK if o's options can be rendered, else GLS_ERANGE with
 * diag saying which ranges hold (tilt within +-90 deg, lens exponent in
 * (0, GLS_SYNTH_MAX_LENS], ...). gls_synth_render checks the same. */
gls_status gls_synth_options_check(const gls_synth_options *o, gls_diag *diag);

/* Renders n frames whose left and right edges are left_px[k], right_px[k]
 * (medial-third distances from the midline, px, >= 0) into a new clip in
 * *out. Returns GLS_OK, GLS_ERANGE with diag for bad options or
 * distances, or GLS_ENOMEM. Free with gls_clip_free. */
gls_status gls_synth_render(const gls_synth_options *o, const double *left_px,
                            const double *right_px, size_t n, gls_clip **out,
                            gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
