/* The camera model (see glissando/camera.h). */
#include "glissando/camera.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>

gls_status gls_camera_apply(double *x_m, size_t n, double noise_m,
                            double quant_m, unsigned long seed)
{
    if (!(noise_m >= 0.0) || !(quant_m >= 0.0) || !isfinite(noise_m) ||
        !isfinite(quant_m))
        return GLS_ERANGE;
    gsl_rng *rng = NULL;
    if (noise_m > 0.0) {
        rng = gsl_rng_alloc(gsl_rng_mt19937);
        if (!rng)
            return GLS_ENOMEM;
        gsl_rng_set(rng, seed);
    }
    for (size_t i = 0; i < n; i++) {
        double x = x_m[i];
        if (rng)
            x += gsl_ran_gaussian(rng, noise_m);
        if (quant_m > 0.0)
            x = quant_m * nearbyint(x / quant_m);
        x_m[i] = x > 0.0 ? x : 0.0;
    }
    gsl_rng_free(rng);
    return GLS_OK;
}
