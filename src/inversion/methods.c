/* The table of inversion methods (see glissando/invert.h). Adding a
 * method: its own file (as fast.c) exporting a gls_invert_method_type,
 * a declaration in glissando/invert.h (and its options sub-struct, if it
 * has tunables), one line here, one line in CMakeLists.txt. */
#include <math.h>
#include <string.h>

#include "inversion/invert_impl.h"

/* The first is the default. */
static const gls_invert_method_type *const *const methods[] = {
    &gls_invert_method_fast,
    &gls_invert_method_paper,
};
#define N_METHODS (sizeof methods / sizeof methods[0])

size_t gls_invert_method_count(void) { return N_METHODS; }

const gls_invert_method_type *gls_invert_method_at(size_t i)
{
    return i < N_METHODS ? *methods[i] : NULL;
}

gls_status gls_invert_method_parse(const char *name,
                                   const gls_invert_method_type **out)
{
    for (size_t i = 0; i < N_METHODS; i++) {
        if (strcmp((*methods[i])->name, name) == 0) {
            *out = *methods[i];
            return GLS_OK;
        }
    }
    *out = NULL;
    return GLS_EINVAL;
}

const char *gls_invert_method_name(const gls_invert_method_type *m)
{
    return m->name;
}

const char *gls_invert_method_description(const gls_invert_method_type *m)
{
    return m->description;
}

const char *gls_invert_method_iterations_name(const gls_invert_method_type *m)
{
    return m->iterations_name;
}

double gls_invert_method_hop_s(const gls_invert_method_type *m,
                               const gls_signal_options *sp)
{
    return m->frame_hop_s ? m->frame_hop_s(sp) : sp->hop_s;
}

gls_invert_options gls_invert_default_options(void)
{
    gls_invert_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.method = *methods[0];
    o.q_min = 0.3;
    o.q_max = 8.0;
    o.steps_per_sample = 0;
    o.ps_mean_window_s = GLS_PS_MEAN_WINDOW_S;
    o.f0_bar = 0.05;
    o.env_bar = 0.05;
    o.phase_bar_cycles = 0.15;
    o.rest_opening_m2 = NAN; /* fitted */
    o.observable = GLS_OBSERVABLE_GAP; /* SPEC §1: what a camera sees */
    o.ps_resolution = GLS_PS_RESOLUTION_AUTO;
    o.rest_opening_a02_m2 = NAN; /* fitted beside a01 (gap) or = a01 */
    o.fit_kind = GLS_FIT_KIND_AUTO;
    o.rest_a02_tied = 0;
    o.ps_scale.scale = GLS_PS_SCALE_AUTO;
    o.ps_scale.reference_pa = NAN;
    o.ps_scale.reference_rel_sd = 0.05;
    o.ps_scale.reference_t0_s = o.ps_scale.reference_t1_s = NAN;
    o.ps_scale.tissue_scale = NAN;
    o.ps_scale.mass_rule = GLS_MASS_RULE_AUTO;
    o.ps_scale.calibration = GLS_CALIBRATION_AUTO;
    o.ps_scale.calibration_rel_sd = NAN;
    o.ps_scale.rest_ensemble = 1;
    o.ps_scale.noise_refits = 4;
    for (size_t i = 0; i < N_METHODS; i++)
        (*methods[i])->default_options(&o);
    return o;
}

const char *gls_invert_ps_resolution_name(int resolution)
{
    static const char *const names[] = {"auto", "window", "cycles"};
    return resolution >= 0 && resolution <= GLS_PS_RESOLUTION_CYCLES ? names[resolution] : NULL;
}

const char *gls_invert_fit_kind_name(int kind)
{
    static const char *const names[] = {"auto", "stationary", "time_dependent"};
    return kind >= 0 && kind <= GLS_FIT_KIND_TIME_DEPENDENT ? names[kind] : NULL;
}
