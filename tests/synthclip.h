/* A small synthetic clip shared by the video and glottis tests. */
#ifndef GLS_TEST_SYNTHCLIP_H
#define GLS_TEST_SYNTHCLIP_H

#include <math.h>

#include "glissando/synthvideo.h"

/* A small oscillating clip: 64 frames of 96 x 128, a 12-frame cycle. */
static inline gls_clip *small_clip(void)
{
    gls_synth_options o = gls_synth_default_options();
    o.width = 96;
    o.height = 128;
    o.centre_x_px = 47.5;
    o.centre_y_px = 63.5;
    o.length_px = 80.0;
    o.tilt_deg = 12.0;
    double l[64], r[64];
    for (int k = 0; k < 64; k++) {
        const double ph = sin(2.0 * M_PI * k / 12.0);
        l[k] = ph > 0 ? 7.0 * ph : 0.0;
        r[k] = ph > 0 ? 6.0 * ph : 0.0;
    }
    gls_clip *c = NULL;
    gls_diag d;
    gls_synth_render(&o, l, r, 64, &c, &d);
    return c;
}

#endif
