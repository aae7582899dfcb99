/* The summary of an inversion as JSON (see glissando/params.h), and the
 * recording's metadata every output of an inversion repeats (traj.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/signal.h"
#include "glissando/model.h"
#include "glissando/params.h"
#include "glissando/traj.h"

const char *const gls_traj_carried_keys[] = {"mm_per_px", "mm_per_px_source",
                                             "fps_source", "left_side",
                                             "segmentation", NULL};

const char *gls_traj_carried(const gls_traj *t, const char *key)
{
    const char *v = t && key ? gls_traj_meta(t, key) : NULL;
    if (v)
        return v;
    /* What the file says without the key: its distances are in mm (a
     * file in pixels carries its calibration), its rate is its own. */
    if (t && strcmp(key, "mm_per_px") == 0)
        return "none (the file's distances are in mm)";
    if (t && strcmp(key, "fps_source") == 0)
        return gls_traj_meta(t, "fs_hz") ? "stated in the file (fs_hz)"
                                         : "the file's time_s column";
    return "unknown (not stated in the recording)";
}

/* The rest opening (mm^2 and as a rest half-width, the edge's distance
 * from the midline at rest, a0 / (2 l), in mm) and the open quotients. */
static void add_rest_fields(cJSON *j, const gls_invert_result *r)
{
    const double l_m = gls_model_params_standard().l_m;
    if (isfinite(r->rest_opening_m2)) {
        cJSON_AddNumberToObject(j, "rest_opening_mm2", r->rest_opening_m2 * 1e6);
        cJSON_AddNumberToObject(j, "rest_half_width_mm", 0.5 * r->rest_opening_m2 / l_m * 1e3);
        cJSON_AddBoolToObject(j, "rest_opening_fitted", r->rest_fitted);
        static const char *const source[] = {"given", "fitted", "standard"};
        const int rs = r->rest_source;
        cJSON_AddStringToObject(j, "rest_opening_source",
                                rs >= 0 && rs <= GLS_REST_SOURCE_STANDARD ? source[rs] : "given");
    }
    if (isfinite(r->rest_opening_a02_m2)) {
        cJSON_AddNumberToObject(j, "rest_opening_a02_mm2", r->rest_opening_a02_m2 * 1e6);
        cJSON_AddNumberToObject(j, "rest_half_width_a02_mm",
                                0.5 * r->rest_opening_a02_m2 / l_m * 1e3);
    }
    const double iv[2][2] = {{r->rest_a01_lo_m2, r->rest_a01_hi_m2},
                             {r->rest_a02_lo_m2, r->rest_a02_hi_m2}};
    static const char *const iv_keys[2] = {"rest_opening_a01_interval_mm2",
                                           "rest_opening_a02_interval_mm2"};
    for (int i = 0; i < 2; i++) {
        if (!isfinite(iv[i][0]) || !isfinite(iv[i][1]))
            continue;
        cJSON *a = cJSON_AddArrayToObject(j, iv_keys[i]);
        cJSON_AddItemToArray(a, cJSON_CreateNumber(iv[i][0] * 1e6));
        cJSON_AddItemToArray(a, cJSON_CreateNumber(iv[i][1] * 1e6));
    }
    if (isfinite(r->rest_a01_a02_corr))
        cJSON_AddNumberToObject(j, "rest_openings_estimate_correlation", r->rest_a01_a02_corr);
    static const char *const keys[2][2] = {
        {"open_quotient_exp_left", "open_quotient_model_left"},
        {"open_quotient_exp_right", "open_quotient_model_right"}};
    static const char *const one[2] = {"open_quotient_exp", "open_quotient_model"};
    for (int a = 0; a < (r->two_sided ? 2 : 1); a++) {
        const double v[2] = {r->open_quotient_exp[a], r->open_quotient_model[a]};
        for (int i = 0; i < 2; i++)
            if (isfinite(v[i]))
                cJSON_AddNumberToObject(j, r->two_sided ? keys[a][i] : one[i], v[i]);
    }
    /* The model's reach (docs/inversion.md): always the verdict and the
     * floor; the warning and what tripped it when beyond. */
    const char *obs = gls_observable_name(r->observable);
    cJSON_AddStringToObject(j, "observable", obs ? obs : "lower");
    const char *kind = gls_invert_fit_kind_name(r->fit_kind);
    if (kind && r->fit_kind != GLS_FIT_KIND_AUTO) {
        cJSON_AddStringToObject(j, "fit_kind", kind);
        cJSON_AddStringToObject(j, "fit_kind_reason", r->fit_kind_text);
    }
    cJSON_AddNumberToObject(j, "whole_cycles", (double)r->whole_cycles);
    if (isfinite(r->cycles_per_frame))
        cJSON_AddNumberToObject(j, "cycles_per_frame", r->cycles_per_frame);
    cJSON_AddBoolToObject(j, "limit_cycle", r->limit_cycle == 1);
    if (r->limit_cycle != 1)
        cJSON_AddStringToObject(j, "limit_cycle_warning", r->limit_text);
    /* How finely Ps(t) was resolved, and what the window assumed. */
    if (r->ps_resolution == GLS_PS_RESOLUTION_WINDOW ||
        r->ps_resolution == GLS_PS_RESOLUTION_CYCLES) {
        cJSON_AddStringToObject(j, "ps_resolution",
                                gls_invert_ps_resolution_name(r->ps_resolution));
        if (r->ps_resolution == GLS_PS_RESOLUTION_WINDOW)
            cJSON_AddStringToObject(j, "ps_resolution_assumes",
                                    "Ps/Q changes no faster than the window envelope "
                                    "(three analysis windows, 150 ms at fmin 80 Hz) "
                                    "shows; the cycles showed nothing faster");
    }
    cJSON_AddBoolToObject(j, "within_model_reach", r->reach == 0);
    if (isfinite(r->open_quotient_floor))
        cJSON_AddNumberToObject(j, "open_quotient_model_floor", r->open_quotient_floor);
    if (isfinite(r->rest_pressed_limit_m2))
        cJSON_AddNumberToObject(j, "rest_pressed_limit_mm2", r->rest_pressed_limit_m2 * 1e6);
    if (isfinite(r->ps_median_pa))
        cJSON_AddNumberToObject(j, "ps_median_cmH2O", r->ps_median_pa / GLS_PA_PER_CMH2O);
    if (r->reach) {
        cJSON_AddStringToObject(j, "model_reach_warning", r->reach_text);
        cJSON_AddBoolToObject(j, "rest_at_pressed_limit", (r->reach & GLS_REACH_REST_PRESSED) != 0);
        cJSON_AddBoolToObject(j, "open_quotient_below_model", (r->reach & GLS_REACH_OQ_BELOW) != 0);
        cJSON_AddBoolToObject(j, "ps_beyond_physiological", (r->reach & GLS_REACH_PS_HIGH) != 0);
    }
}

/* Ps in two parts: which scale, on what it rests, the rule, the
 * calibration, and the relative pressure's range. */
static void add_scale_fields(cJSON *j, const gls_invert_result *r)
{
    const char *sc = gls_ps_scale_name(r->ps_scale_source);
    cJSON_AddStringToObject(j, "ps_scale", sc ? sc : "prior");
    cJSON_AddStringToObject(j, "ps_scale_rests_on", r->ps_scale_text);
    cJSON_AddBoolToObject(j, "ps_absolute_known",
                          r->ps_scale_source == GLS_PS_SCALE_REFERENCE ||
                              r->ps_scale_source == GLS_PS_SCALE_STATED);
    if (isfinite(r->ps_scale_factor)) {
        cJSON_AddNumberToObject(j, "ps_scale_factor", r->ps_scale_factor);
        cJSON *iv = cJSON_AddArrayToObject(j, "ps_scale_interval");
        if (iv) {
            cJSON_AddItemToArray(iv, cJSON_CreateNumber(r->ps_scale_lo));
            cJSON_AddItemToArray(iv, cJSON_CreateNumber(r->ps_scale_hi));
        }
    }
    const char *rule = gls_mass_rule_name(r->mass_rule);
    cJSON_AddStringToObject(j, "mass_rule", rule ? rule : "seed");
    cJSON_AddStringToObject(j, "mass_rule_is", r->mass_rule_text);
    cJSON_AddStringToObject(j, "calibration", gls_calibration_name(r->calibration));
    if (isfinite(r->calibration_rel_sd))
        cJSON_AddNumberToObject(j, "calibration_rel_sd", r->calibration_rel_sd);
    if (isfinite(r->length_median_m))
        cJSON_AddNumberToObject(j, "glottal_length_median_mm", 1e3 * r->length_median_m);
    if (r->length_warning[0])
        cJSON_AddStringToObject(j, "glottal_length_warning", r->length_warning);
    if (isfinite(r->ps_rest_rel_sd))
        cJSON_AddNumberToObject(j, "ps_rest_shape_rel_sd", r->ps_rest_rel_sd);
    cJSON_AddNumberToObject(j, "ps_noise_refits", r->noise_refits);
    if (isfinite(r->ps_noise_rel_sd))
        cJSON_AddNumberToObject(j, "ps_noise_refits_rel_sd", r->ps_noise_rel_sd);
    /* The median interval widths (hi / lo) of Ps and ps_rel (NaN where a
     * frame has none: the median skips it). */
    const size_t n = r->nframes;
    double *w = malloc(3 * (n + 1) * sizeof *w);
    if (!w)
        return;
    for (size_t k = 0; k < n; k++) {
        w[k] = r->ps_lo_pa ? r->ps_hi_pa[k] / r->ps_lo_pa[k] : NAN;
        w[n + 1 + k] = r->ps_rel_lo ? r->ps_rel_hi[k] / r->ps_rel_lo[k] : NAN;
    }
    double m;
    if (gls_signal_median(w, n, w + 2 * (n + 1), &m) == GLS_OK)
        cJSON_AddNumberToObject(j, "ps_interval_width_median", m);
    if (gls_signal_median(w + n + 1, n, w + 2 * (n + 1), &m) == GLS_OK)
        cJSON_AddNumberToObject(j, "ps_rel_interval_width_median", m);
    free(w);
}

static cJSON *summary(const gls_invert_result *r, const gls_params_info *info,
                      const gls_params_extra *extra)
{
    cJSON *j = cJSON_CreateObject();
    if (!j)
        return NULL;
    size_t flagged = 0;
    for (size_t k = 0; k < r->nframes; k++)
        flagged += r->flags[k] != 0;
    cJSON_AddStringToObject(j, "method", info->method);
    cJSON_AddBoolToObject(j, "converged", r->converged);
    /* What converged = false means: the passes did not settle, or they
     * did and the model cannot reach the recording. */
    cJSON_AddStringToObject(j, "fit_verdict",
                            gls_invert_verdict_name(gls_invert_result_verdict(r)));
    if (!r->converged)
        cJSON_AddStringToObject(j, "status", r->status);
    cJSON_AddNumberToObject(j, "iterations", r->iterations);
    cJSON_AddNumberToObject(j, "simulations", (double)r->simulations);
    cJSON_AddNumberToObject(j, "rk4_steps", (double)r->rk4_steps);
    cJSON_AddNumberToObject(j, "correlation", isfinite(r->correlation) ? r->correlation : -2);
    cJSON_AddNumberToObject(j, "f0_rel_rms", isfinite(r->f0_rel_rms) ? r->f0_rel_rms : -1);
    cJSON_AddNumberToObject(j, "env_rel_rms", isfinite(r->env_rel_rms) ? r->env_rel_rms : -1);
    if (isfinite(r->phase_rms_cycles))
        cJSON_AddNumberToObject(j, "phase_rms_cycles", r->phase_rms_cycles);
    if (r->two_sided) {
        const double v[4] = {r->correlation_left, r->correlation_right,
                             r->phase_lr_exp_deg, r->phase_lr_model_deg};
        static const char *const keys[4] = {"correlation_left", "correlation_right",
                                            "phase_lr_exp_deg", "phase_lr_model_deg"};
        for (size_t i = 0; i < 4; i++)
            if (isfinite(v[i]))
                cJSON_AddNumberToObject(j, keys[i], v[i]);
    }
    add_rest_fields(j, r);
    /* How Ps answers the calibration (the recording object says
     * which calibration and where it came from). */
    if (isfinite(r->d_ln_ps_d_ln_mm_per_px))
        cJSON_AddNumberToObject(j, "d_ln_ps_d_ln_mm_per_px", r->d_ln_ps_d_ln_mm_per_px);
    add_scale_fields(j, r);
    for (size_t i = 0; i < info->nmeta; i++)
        if (info->meta_keys[i] && strcmp(info->meta_keys[i], "mm_per_px") == 0) {
            char words[200];
            gls_invert_calibration_words(r, info->meta_values[i], words, sizeof words);
            if (words[0])
                cJSON_AddStringToObject(j, "calibration_sensitivity", words);
        }
    cJSON_AddNumberToObject(j, "elapsed_s", r->elapsed_s);
    cJSON_AddNumberToObject(j, "samples", (double)r->n);
    cJSON_AddNumberToObject(j, "fs_hz", r->fs_hz);
    cJSON_AddNumberToObject(j, "frames", (double)r->nframes);
    cJSON_AddNumberToObject(j, "frames_flagged", (double)flagged);
    cJSON_AddNumberToObject(j, "steps_per_sample", r->steps_per_sample);
    cJSON_AddStringToObject(j, "side", info->side);
    if (info->source)
        cJSON_AddStringToObject(j, "source", info->source);
    cJSON_AddStringToObject(j, "note", r->note);
    cJSON *rec = cJSON_AddObjectToObject(j, "recording");
    for (size_t i = 0; rec && i < info->nmeta; i++)
        cJSON_AddStringToObject(rec, info->meta_keys[i], info->meta_values[i]);
    if (extra)
        for (size_t i = 0; i < extra->n; i++)
            cJSON_AddNumberToObject(j, extra->keys[i], extra->values[i]);
    return j;
}

char *gls_params_summary_json(const gls_invert_result *r,
                              const gls_params_info *info,
                              const gls_params_extra *extra)
{
    if (!r || !info || !info->side || !info->method)
        return NULL;
    cJSON *j = summary(r, info, extra);
    char *text = j ? cJSON_Print(j) : NULL;
    cJSON_Delete(j);
    return text;
}

void gls_params_summary_free(char *text)
{
    /* cJSON_Print allocates with cJSON's allocator: the default, malloc. */
    free(text);
}
