/* What an inversion's result says of itself, as warnings (see
 * glissando/pipeline.h). */
#include "glissando/pipeline.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "glissando/invert_traj.h"

/* What absolute Ps rests on: the scale, the rule where Q changes, how far
 * the calibration moves it. A calibration that is not measured, and a
 * scale that is only a prior, are said as warnings' milder kin (notes):
 * the relative pressure ps_rel holds regardless. */
static gls_status note_ps_scale(const char *where, const gls_traj *traj,
                                const gls_invert_result *res, gls_warning_list *l)
{
    if (res->ps_scale_source == GLS_PS_SCALE_STATED)
        return GLS_OK; /* a simulation of this model: nothing rests on a guess */
    /* One line: the scale, its range, the first clause of what it rests
     * on, the calibration's leverage, and the rule where Q changes. */
    const char *sc = gls_ps_scale_name(res->ps_scale_source);
    size_t clause = strcspn(res->ps_scale_text, ":;(");
    while (clause > 0 && res->ps_scale_text[clause - 1] == ' ')
        clause--;
    char cal[200] = "; ";
    gls_invert_calibration_words(res, gls_traj_meta(traj, "mm_per_px"), cal + 2,
                                 sizeof cal - 2);
    if (!cal[2])
        cal[0] = '\0';
    double qlo = INFINITY, qhi = -INFINITY;
    for (size_t k = 0; k < res->nframes; k++)
        if (isfinite(res->ps_pa[k]) && res->q[k] > 0.0) {
            qlo = fmin(qlo, res->q[k]);
            qhi = fmax(qhi, res->q[k]);
        }
    char rule[120] = "";
    if (qhi > 1.1 * qlo)
        snprintf(rule, sizeof rule, "; its trend over Q %.2f-%.2f rests on the %s mass rule",
                 qlo, qhi, gls_mass_rule_name(res->mass_rule));
    return gls_warning_list_add(l, GLS_WARNING_PS_SCALE, NAN, NAN, where,
                                sc ? sc : "prior",
                                res->ps_scale_lo / res->ps_scale_factor,
                                res->ps_scale_hi / res->ps_scale_factor, (int)clause,
                                res->ps_scale_text, cal, rule);
}

gls_status gls_pipeline_invert_warnings(const gls_invert_result *res,
                                        const gls_traj *traj, const char *where,
                                        const char *method,
                                        const char *more_passes,
                                        gls_warning_list *l)
{
    if (!res || !traj || !where || !l)
        return GLS_EINVAL;
    char text[3000];
    gls_invert_verdict_text(res, where, method, more_passes, text, sizeof text);
    gls_status st = GLS_OK;
    if (text[0])
        st = gls_warning_list_add(l, GLS_WARNING_FIT_VERDICT, NAN, NAN, text);
    if (st == GLS_OK && res->length_warning[0])
        st = gls_warning_list_add(l, GLS_WARNING_LENGTH, NAN, NAN, where,
                                  res->length_warning);
    if (st == GLS_OK)
        st = note_ps_scale(where, traj, res, l);
    if (st == GLS_OK && res->note[0])
        st = gls_warning_list_add(l, GLS_WARNING_INVERT_NOTE, NAN, NAN, res->note);
    return st;
}
