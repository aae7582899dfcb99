/* What an inversion writes: the parameter table, the fit, the summary
 * JSON with the warnings, the figures and the fitted model's voice (see
 * glissando/pipeline.h). Shared by invert, verify and the report's
 * pipeline. */
#include "glissando/pipeline.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/io.h"
#include "glissando/model.h"
#include "glissando/params.h"
#include "glissando/plot.h"
#include "glissando/schedule.h"
#include "glissando/simulate.h"
#include "glissando/wav.h"

enum { NCARRIED = 5 };

/* The value of carried key in o's recording, or "unknown" with why. */
static const char *invert_carried(const gls_pipeline_invert_outputs *o, const char *key)
{
    return gls_traj_carried(o->recording, key);
}

/* The fit CSV (the library's gls_params_fit_write) of r. */
static gls_status write_fit(FILE *fp, const gls_pipeline_invert_outputs *o,
                            const gls_invert_result *r, gls_diag *diag)
{
    const char *values[NCARRIED];
    for (size_t i = 0; i < NCARRIED; i++)
        values[i] = invert_carried(o, gls_traj_carried_keys[i]);
    const gls_params_info info = {o->source, o->side, o->method, NCARRIED,
                                  gls_traj_carried_keys, values};
    if (gls_params_fit_write(fp, r, &info) != GLS_OK) {
        gls_diag_set(diag, "cannot write %s", o->fit);
        return GLS_EIO;
    }
    return GLS_OK;
}

/* The summary JSON (the library's gls_params_summary_json) of r, with
 * o's warnings last. Returns the text (free with gls_params_summary_free:
 * malloc's, as cJSON's), or NULL when out of memory. */
static char *summary_text(const gls_pipeline_invert_outputs *o, const gls_invert_result *r,
                          const gls_params_extra *extra)
{
    const char *values[NCARRIED];
    for (size_t i = 0; i < NCARRIED; i++)
        values[i] = invert_carried(o, gls_traj_carried_keys[i]);
    const gls_params_info info = {o->source, o->side, o->method, NCARRIED,
                                  gls_traj_carried_keys, values};
    char *text = gls_params_summary_json(r, &info, extra);
    if (!text || (!o->warnings && !o->timeless))
        return text;
    cJSON *j = cJSON_Parse(text);
    gls_params_summary_free(text);
    if (j && o->timeless)
        cJSON_DeleteItemFromObject(j, "elapsed_s");
    int added = j != NULL;
    if (j && o->warnings) {
        /* The warnings after the library's fields, as one array. */
        char *array = gls_warning_list_json(o->warnings, o->warnings_from);
        cJSON *all = array ? cJSON_Parse(array) : NULL;
        gls_warning_json_free(array);
        added = all && cJSON_AddItemToObject(j, "warnings", all);
        if (!added)
            cJSON_Delete(all);
    }
    text = added ? cJSON_Print(j) : NULL;
    cJSON_Delete(j);
    return text;
}

gls_status gls_pipeline_invert_write_tables(const gls_invert_result *r,
                                            const gls_pipeline_invert_outputs *o,
                                            const gls_params_extra *extra,
                                            gls_diag *diag)
{
    if (!r || !o || !o->side || !o->method)
        return GLS_EINVAL;
    gls_output outs[3];
    const char *paths[3] = {o->params, o->fit, o->summary};
    int opened[3] = {0, 0, 0};
    gls_status st = GLS_OK;
    for (int i = 0; i < 3 && st == GLS_OK; i++) {
        if (!paths[i])
            continue;
        if ((st = gls_output_open_in(&outs[i], o->batch, paths[i], diag)) != GLS_OK)
            break;
        opened[i] = 1;
    }
    if (st == GLS_OK && opened[0]) {
        char source[4200];
        const char *values[NCARRIED];
        for (size_t i = 0; i < NCARRIED; i++)
            values[i] = invert_carried(o, gls_traj_carried_keys[i]);
        const gls_params_info info = {
            o->source ? gls_traj_meta_text(o->source, source, sizeof source) : NULL,
            o->side, o->method, NCARRIED, gls_traj_carried_keys, values};
        if (gls_params_write(outs[0].fp, r, &info) != GLS_OK) {
            gls_diag_set(diag, "cannot write %s", o->params);
            st = GLS_EIO;
        }
    }
    if (st == GLS_OK && opened[1])
        st = write_fit(outs[1].fp, o, r, diag);
    if (st == GLS_OK && opened[2]) {
        char *text = summary_text(o, r, extra);
        if (!text) {
            gls_diag_set(diag, "out of memory for the summary");
            st = GLS_ENOMEM;
        } else {
            fprintf(outs[2].fp, "%s\n", text);
        }
        gls_params_summary_free(text);
    }
    for (int i = 0; i < 3; i++) {
        if (!opened[i])
            continue;
        if (st == GLS_OK)
            st = gls_output_commit(&outs[i], diag);
        else
            gls_output_abort(&outs[i]);
    }
    return st;
}

/* A source's words for a caption: "assumed_default" -> "assumed default",
 * "assumed_from_file_name_GIE_segdata_convention" -> "assumed from the file
 * name", "simulation (...)" -> "simulated". */
static void source_words(const char *v, char *buf, size_t cap)
{
    if (strncmp(v, "assumed_from_file_name", 22) == 0)
        v = "assumed from the file name";
    else if (strncmp(v, "simulation", 10) == 0)
        v = "simulated";
    else if (strncmp(v, "unknown", 7) == 0)
        v = "not stated";
    else if (strcmp(v, "container") == 0)
        v = "from the container";
    else if (strncmp(v, "stated in the file", 18) == 0)
        v = "stated in the file";
    else if (strncmp(v, "none (", 6) == 0)
        v = "none";
    snprintf(buf, cap, "%s", v);
    for (char *c = buf; *c; c++)
        if (*c == '_')
            *c = ' ';
}

/* The caption of every figure: what the numbers rest on. ASCII without
 * parentheses, so that it reads the same in the PDF's metadata. */
static void figure_caption(const gls_pipeline_invert_outputs *o, const gls_invert_result *r,
                           char *buf, size_t cap)
{
    char mm_src[128], fps_src[128], left[160];
    source_words(invert_carried(o, "mm_per_px_source"), mm_src, sizeof mm_src);
    source_words(invert_carried(o, "fps_source"), fps_src, sizeof fps_src);
    const char *mm = invert_carried(o, "mm_per_px");
    const char *ls = invert_carried(o, "left_side");
    if (strncmp(ls, "image_left", 10) == 0)
        snprintf(left, sizeof left, "left = image left, smaller x");
    else if (strncmp(ls, "image_right", 11) == 0)
        snprintf(left, sizeof left, "left = image right, --swap-sides");
    else
        source_words(ls, left, sizeof left);
    char mm_text[320];
    if (strtod(mm, NULL) > 0.0)
        snprintf(mm_text, sizeof mm_text, "%s mm/px [%s]", mm, mm_src);
    else
        snprintf(mm_text, sizeof mm_text, "distances in mm [%s]", mm_src);
    const int both = strcmp(o->side, "both") == 0;
    const int n = snprintf(buf, cap, "Recording: %s; %.6g fps [%s]; %s; fitted: %s side%s",
                           mm_text, r->fs_hz, fps_src, left, o->side, both ? "s" : "");
    /* The model's reach (its text has no parentheses). */
    if (r->reach && n > 0 && (size_t)n < cap)
        snprintf(buf + n, cap - (size_t)n, "; %s", r->reach_text);
}

gls_status gls_pipeline_invert_figures(const gls_invert_result *r,
                                       const gls_pipeline_invert_outputs *o,
                                       gls_figure *figs[GLS_PIPELINE_INVERT_FIGURES],
                                       gls_diag *diag)
{
    if (!figs)
        return GLS_EINVAL;
    for (size_t i = 0; i < GLS_PIPELINE_INVERT_FIGURES; i++)
        figs[i] = NULL;
    if (!r || !o || !o->side)
        return GLS_EINVAL;
    double *t = malloc(r->n * sizeof *t);
    if (!t) {
        gls_diag_set(diag, "out of memory for the figures");
        return GLS_ENOMEM;
    }
    for (size_t k = 0; k < r->n; k++)
        t[k] = (double)k / r->fs_hz;
    const int side = strcmp(o->side, "right") == 0 ? GLS_SIDE_RIGHT : GLS_SIDE_LEFT;
    char caption[1024];
    figure_caption(o, r, caption, sizeof caption);
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    /* Both sides of the recording (the figure is "each side"), the
     * envelope and f0 on the side fitted. */
    td.edge[side] = (gls_plot_curve){r->n, t, r->exp_m};
    for (int s = 0; s < 2 && o->recording; s++)
        if (o->recording->side_m[s] && o->recording->n == r->n &&
            (s != side || strcmp(o->side, "mean") == 0))
            td.edge[s] = (gls_plot_curve){r->n, t, o->recording->side_m[s]};
    td.env[side] = (gls_plot_curve){r->nframes, r->t_s, r->env_exp_m};
    td.f0[side] = (gls_plot_curve){r->nframes, r->t_s, r->f0_exp_hz};
    if (r->two_sided) /* the frames' envelope and f0 are the left side's */
        td.edge[GLS_SIDE_RIGHT] = (gls_plot_curve){r->n, t, r->exp_right_m};
    gls_plot_params_data pd;
    memset(&pd, 0, sizeof pd);
    pd.n = r->nframes;
    pd.t_s = r->t_s;
    pd.f0_exp_hz = r->f0_exp_hz;
    pd.f0_model_hz = r->f0_model_hz;
    pd.q = r->q;
    pd.ps_pa = r->ps_pa;
    pd.ps_mean_pa = r->ps_mean_pa;
    pd.ps_lo_pa = r->ps_lo_pa;
    pd.ps_hi_pa = r->ps_hi_pa;
    pd.ps_rel = r->ps_rel;
    pd.ps_rel_lo = r->ps_rel_lo;
    pd.ps_rel_hi = r->ps_rel_hi;
    pd.ps_scale_source = r->ps_scale_source;
    /* The scale's 95 % range as factors on the Ps given (as the note of
     * cmd_invert says it). */
    pd.ps_scale_range[0] = r->ps_scale_lo / r->ps_scale_factor;
    pd.ps_scale_range[1] = r->ps_scale_hi / r->ps_scale_factor;
    pd.caption = caption;
    double *q_right = NULL;
    if (r->two_sided && (q_right = malloc(r->nframes * sizeof *q_right)) != NULL) {
        for (size_t k = 0; k < r->nframes; k++)
            q_right[k] = r->q[k] * r->q_asym[k];
        pd.q_right = q_right;
    }
    pd.rest_opening_m2 = r->rest_opening_m2;
    pd.rest_known = isfinite(r->rest_opening_m2);
    pd.rest_opening_a02_m2 = r->rest_opening_a02_m2;
    pd.rest_fitted = r->rest_source == GLS_REST_SOURCE_STANDARD ? 2
                     : r->rest_source == GLS_REST_SOURCE_FITTED ? 1 : 0;
    gls_plot_fit_data fd;
    memset(&fd, 0, sizeof fd);
    fd.n = r->n;
    fd.t_s = t;
    fd.exp_m = r->exp_m;
    fd.model_m = r->fit_m;
    fd.correlation = r->correlation;
    fd.zoom_start_s = NAN;
    fd.side = o->side;
    if (r->two_sided) {
        fd.exp_right_m = r->exp_right_m;
        fd.model_right_m = r->fit_right_m;
    }
    /* In the order they are written: trajectories, f0, mass_tension,
     * pressure, fit. */
    gls_status st = gls_plot_trajectories(&td, &figs[0], diag);
    if (st == GLS_OK)
        st = gls_figure_caption(figs[0], caption);
    if (st == GLS_OK)
        st = gls_plot_params_figures(&pd, figs + 1, diag);
    if (st == GLS_OK)
        st = gls_plot_fit(&fd, &figs[4], diag);
    if (st == GLS_OK)
        st = gls_figure_caption(figs[4], caption);
    free(t);
    free(q_right);
    if (st != GLS_OK)
        for (size_t i = 0; i < GLS_PIPELINE_INVERT_FIGURES; i++) {
            gls_figure_free(figs[i]);
            figs[i] = NULL;
        }
    return st;
}

gls_status gls_pipeline_invert_save_figures(gls_figure *const figs[GLS_PIPELINE_INVERT_FIGURES],
                                            const gls_pipeline_invert_outputs *o,
                                            gls_diag *diag)
{
    if (!figs || !o || !o->plot_dir)
        return GLS_EINVAL;
    const unsigned formats = GLS_PLOT_PNG | GLS_PLOT_SVG | GLS_PLOT_PDF;
    gls_status st = GLS_OK;
    for (size_t i = 0; st == GLS_OK && i < GLS_PIPELINE_INVERT_FIGURES; i++)
        if (figs[i])
            st = gls_figure_save(figs[i], o->plot_dir, formats, o->batch, diag);
    return st;
}

gls_status gls_pipeline_invert_write_figures(const gls_invert_result *r,
                                             const gls_pipeline_invert_outputs *o,
                                             gls_diag *diag)
{
    if (!r || !o || !o->plot_dir || !o->side)
        return GLS_EINVAL;
    gls_figure *figs[GLS_PIPELINE_INVERT_FIGURES];
    gls_status st = gls_pipeline_invert_figures(r, o, figs, diag);
    if (st == GLS_OK)
        st = gls_pipeline_invert_save_figures(figs, o, diag);
    for (size_t i = 0; i < GLS_PIPELINE_INVERT_FIGURES; i++)
        gls_figure_free(figs[i]);
    return st;
}

gls_status gls_pipeline_invert_write_voice(const gls_invert_result *r,
                                           const gls_pipeline_invert_outputs *o,
                                           gls_diag *diag)
{
    if (!r || !o || !o->wav)
        return GLS_EINVAL;
    double *buf = malloc(3 * r->nframes * sizeof *buf);
    if (!buf) {
        gls_diag_set(diag, "out of memory for the voice");
        return GLS_ENOMEM;
    }
    double *t = buf, *q = buf + r->nframes, *ps = buf + 2 * r->nframes;
    size_t m = 0;
    for (size_t k = 0; k < r->nframes; k++) {
        if (isfinite(r->q[k]) && isfinite(r->ps_model_pa[k])) {
            t[m] = r->t_s[k];
            q[m] = r->q[k];
            ps[m] = r->ps_model_pa[k]; /* the model's own: it is simulated */
            m++;
        }
    }
    gls_schedule *s = NULL;
    gls_status st = gls_schedule_alloc_knots(&s, m, t, q, ps, NULL, diag);
    if (st == GLS_OK) {
        const gls_model_params p = gls_model_params_standard();
        gls_simulate_options so = gls_simulate_default_options();
        so.duration_s = (double)r->n / r->fs_hz;
        so.warmup_s = 0.1;
        st = gls_wav_simulate_voice(o->wav, &p, s, &so, o->batch, diag);
    }
    gls_schedule_free(s);
    free(buf);
    return st;
}

