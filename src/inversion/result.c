/* The inversion's result (glissando/invert.h): one block, its arrays
 * laid out after the structure, freed with one call; and the layout
 * fence of the options and the result (their struct_size). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "inversion/invert_impl.h"

void gls_invert_result_free(gls_invert_result *r) { free(r); }

/* ps_rel, its interval, ps_model_pa, ps_scale and length_m. */
#define SCALE_ARRAYS 6

gls_invert_result *gls__invert_result_alloc(size_t nframes, size_t n, int two_sided)
{
    /* Per frame: 9 columns, then the verdict's phase errors and the four
     * interval bounds (eight on two sides). */
    const size_t nd = 9 * nframes + (two_sided ? 4 : 2) * n + (two_sided ? 9 : 5) * nframes +
                      SCALE_ARRAYS * nframes;
    if (nframes > SIZE_MAX / 16 || n > SIZE_MAX / 16)
        return NULL;
    gls_invert_result *r = calloc(1, sizeof *r + nd * sizeof(double) +
                                          nframes * sizeof(unsigned));
    if (!r)
        return NULL;
    double *d = (double *)(r + 1);
    r->struct_size = sizeof *r;
    r->nframes = nframes;
    r->t_s = d;
    r->f0_exp_hz = d + nframes;
    r->f0_model_hz = d + 2 * nframes;
    r->env_exp_m = d + 3 * nframes;
    r->env_model_m = d + 4 * nframes;
    r->q = d + 5 * nframes;
    r->ps_pa = d + 6 * nframes;
    r->ps_mean_pa = d + 7 * nframes;
    r->q_asym = d + 8 * nframes;
    r->exp_m = d + 9 * nframes;
    r->fit_m = d + 9 * nframes + n;
    if (two_sided) {
        r->exp_right_m = d + 9 * nframes + 2 * n;
        r->fit_right_m = d + 9 * nframes + 3 * n;
    }
    r->two_sided = two_sided;
    double *iv = d + 9 * nframes + (two_sided ? 4 : 2) * n;
    r->phase_err_cycles = iv;
    r->q_lo = iv + nframes;
    r->q_hi = iv + 2 * nframes;
    r->ps_lo_pa = iv + 3 * nframes;
    r->ps_hi_pa = iv + 4 * nframes;
    if (two_sided) {
        r->q_asym_lo = iv + 5 * nframes;
        r->q_asym_hi = iv + 6 * nframes;
        r->q_right_lo = iv + 7 * nframes;
        r->q_right_hi = iv + 8 * nframes;
    }
    double *sc = iv + (two_sided ? 9 : 5) * nframes;
    r->ps_rel = sc;
    r->ps_rel_lo = sc + nframes;
    r->ps_rel_hi = sc + 2 * nframes;
    r->ps_model_pa = sc + 3 * nframes;
    r->ps_scale = sc + 4 * nframes;
    r->length_m = sc + 5 * nframes;
    for (size_t k = 0; k < SCALE_ARRAYS * nframes; k++)
        sc[k] = NAN;
    r->ps_scale_source = GLS_PS_SCALE_PRIOR;
    r->mass_rule = GLS_MASS_RULE_SEED;
    r->calibration = GLS_CALIBRATION_UNKNOWN;
    r->calibration_rel_sd = r->ps_scale_factor = r->ps_scale_lo = r->ps_scale_hi = NAN;
    r->length_median_m = r->ps_rest_rel_sd = r->ps_noise_rel_sd = NAN;
    r->flags = (unsigned *)(d + nd);
    r->n = n;
    return r;
}

gls_status gls__invert_options_own(const gls_invert_options *o, gls_diag *diag)
{
    if (o && o->struct_size != sizeof *o) {
        gls_diag_set(diag, "inversion options of %zu bytes, this library's have %zu: "
                     "make them with gls_invert_default_options (a program built "
                     "against another version of glissando?)",
                     o->struct_size, sizeof *o);
        return GLS_EINVAL;
    }
    return GLS_OK;
}
