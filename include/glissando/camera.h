/* glissando — the camera model: what a high-speed camera does to an edge
 * trajectory (sensor noise, pixel quantisation, clipping at the midline).
 * The verification (SPEC §3) applies it to simulated trajectories so that
 * the inversion sees what it would see in a recording. */
#ifndef GLISSANDO_CAMERA_H
#define GLISSANDO_CAMERA_H

#include <stddef.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Makes a trajectory (m, n samples) look like a camera's: adds Gaussian
 * noise of standard deviation noise_m, rounds to multiples of quant_m
 * (pixel size; 0 disables), and clips at zero. Deterministic for a seed.
 * Returns GLS_OK, GLS_ERANGE for negative or non-finite noise or quant,
 * or GLS_ENOMEM. */
gls_status gls_camera_apply(double *x_m, size_t n, double noise_m,
                            double quant_m, unsigned long seed);

#ifdef __cplusplus
}
#endif

#endif
