/* The invert stage: a trajectory file read and inverted, with what the
 * result says of itself as warnings (see glissando/pipeline.h). What
 * `glissando invert` and the report's pipeline run before writing
 * (gls_pipeline_invert_write_*). */
#include "glissando/pipeline.h"

#include "pipeline/pipeline_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "glissando/invert_traj.h"

/* A recording whose sides differ by more than this phase (degrees) is
 * fitted wrongly by a symmetric one-sided model (docs/inversion.md). */
#define ASYM_WARN_DEG 5.0

gls_pipeline_invert_options gls_pipeline_invert_default_options(void)
{
    gls_pipeline_invert_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.invert = gls_invert_default_options();
    o.analysis = gls_signal_default_options();
    o.analysis.hop_s = 0.0; /* the method's frames */
    o.side = GLS_INVERT_SIDE_AUTO;
    o.method = "fast";
    return o;
}

void gls_pipeline_invert_clear(gls_pipeline_invert_run_result *r)
{
    if (!r)
        return;
    gls_invert_result_free(r->result);
    gls_traj_free(r->recording);
    memset(r, 0, sizeof *r);
}

/* A one-sided fit of a recording whose sides differ: the warning, in the
 * caller's words for its options. */
static gls_status side_warnings(const char *input, const gls_pipeline_invert_options *o,
                                const gls_pipeline_invert_run_result *r,
                                gls_warning_list *w)
{
    const gls_traj *t = r->recording;
    const gls_invert_result *res = r->result;
    if (res->two_sided || !t->side_m[GLS_SIDE_LEFT] || !t->side_m[GLS_SIDE_RIGHT])
        return GLS_OK;
    const double dphi = gls_invert_lr_phase_deg(res, t->side_m[GLS_SIDE_LEFT],
                                                t->side_m[GLS_SIDE_RIGHT]);
    if (!(isfinite(dphi) && fabs(dphi) > ASYM_WARN_DEG))
        return GLS_OK;
    const char *side = gls_invert_side_name(r->fitted);
    char fit[96], hint[160];
    if (o->side != GLS_INVERT_SIDE_AUTO) {
        if (o->side_option) {
            snprintf(fit, sizeof fit, "%s %s", o->side_option, side);
            snprintf(hint, sizeof hint, "leave out %s to fit both sides jointly",
                     o->side_option);
        } else {
            snprintf(fit, sizeof fit, "the %s side", side);
            snprintf(hint, sizeof hint, "fit both sides jointly");
        }
        return gls_warning_list_add(w, GLS_WARNING_SIDES_ONE_SIDED, NAN, NAN, input,
                                    dphi > 0 ? "leads" : "lags", fabs(dphi), fit, hint);
    }
    if (o->method_option)
        snprintf(hint, sizeof hint, "%s fast (the default) fits both sides jointly",
                 o->method_option);
    else
        snprintf(hint, sizeof hint, "the fast method (the default) fits both sides "
                 "jointly");
    return gls_warning_list_add(w, GLS_WARNING_SIDES_METHOD, NAN, NAN, input,
                                dphi > 0 ? "leads" : "lags", fabs(dphi),
                                o->method ? o->method : "chosen", side, hint);
}

gls_status gls_pipeline_invert_run(const char *input, const gls_pipeline_invert_options *o,
                                   gls_pipeline_invert_run_result *r,
                                   gls_warning_list *warnings, gls_diag *diag)
{
    if (!r)
        return GLS_EINVAL;
    memset(r, 0, sizeof *r);
    r->failed = GLS_PIPELINE_INVERT_READ;
    if (!input || !o || !warnings)
        return GLS_EINVAL;
    const gls_status own = gls__pipeline_options_own(o->struct_size, sizeof *o, "invert options",
                                                     "gls_pipeline_invert_default_options", diag);
    if (own != GLS_OK)
        return own;
    gls_status st = gls_traj_read(input, &r->recording, diag);
    if (st != GLS_OK)
        return st;
    gls_invert_options io = o->invert;
    const char *stated = gls_traj_meta(r->recording, "observable");
    if (!o->observable_given && stated &&
        gls_observable_parse(stated, &io.observable) != GLS_OK) {
        r->failed = GLS_PIPELINE_INVERT_OBSERVABLE;
        gls_diag_set(diag, "observable=%s: the recording states an observable glissando "
                     "does not know (gap, lower)", stated);
        return GLS_EFORMAT;
    }
    r->failed = GLS_PIPELINE_INVERT_FIT;
    st = gls_invert_traj(r->recording, o->side, &io, &o->analysis, &r->result, &r->fitted,
                         &r->stage, diag);
    if (st != GLS_OK)
        return st;
    /* Said before anything is written, then what the outputs say of the
     * fit (from post_fit on). */
    r->failed = GLS_PIPELINE_INVERT_NONE;
    const char *where = o->source ? o->source : input;
    st = side_warnings(where, o, r, warnings);
    r->post_fit = gls_warning_list_count(warnings);
    if (st == GLS_OK)
        st = gls_pipeline_invert_warnings(r->result, r->recording, where, o->method,
                                          o->more_passes_option, warnings);
    if (st != GLS_OK)
        gls_diag_set(diag, "out of memory for the warnings");
    return st;
}
