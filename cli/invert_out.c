/* Outputs of an inversion (see invert_out.h). */
#include "invert_out.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "glissando/io.h"
#include "glissando/model.h"
#include "glissando/params.h"
#include "glissando/plot.h"
#include "glissando/schedule.h"
#include "glissando/simulate.h"
#include "glissando/wav.h"

const char *const invert_carried_keys[] = {"mm_per_px", "mm_per_px_source",
                                           "fps_source", "left_side", NULL};
enum { NCARRIED = 4 };

const char *invert_carried(const invert_outputs *o, const char *key)
{
    const char *v = o->recording ? gls_traj_meta(o->recording, key) : NULL;
    return v ? v : "unknown (not stated in the recording)";
}

/* The recording's assumptions as '# key=value' lines. */
static void write_carried(FILE *fp, const invert_outputs *o)
{
    for (size_t i = 0; invert_carried_keys[i]; i++)
        fprintf(fp, "# %s=%s\n", invert_carried_keys[i],
                invert_carried(o, invert_carried_keys[i]));
}

static void write_fit(FILE *fp, const invert_outputs *o,
                      const gls_invert_result *r)
{
    char source[4200];
    fprintf(fp, "# glissando invert: fitted model trajectory beside the "
                "recording (%s, %s side%s)\n# fs_hz=%.10g\n# correlation=%.6f\n"
            "# side=%s\n",
            cli_meta_text(o->source, source, sizeof source), o->side,
            r->two_sided ? "s" : "", r->fs_hz, r->correlation, o->side);
    write_carried(fp, o);
    if (r->two_sided) {
        fprintf(fp, "# correlation_left=%.6f\n# correlation_right=%.6f\n"
                    "time_s,exp_left_mm,model_left_mm,exp_right_mm,model_right_mm\n",
                r->correlation_left, r->correlation_right);
        for (size_t k = 0; k < r->n; k++)
            fprintf(fp, "%.9f,%.6f,%.6f,%.6f,%.6f\n", (double)k / r->fs_hz,
                    r->exp_m[k] * 1e3, r->fit_m[k] * 1e3, r->exp_right_m[k] * 1e3,
                    r->fit_right_m[k] * 1e3);
        return;
    }
    fprintf(fp, "time_s,exp_mm,model_mm\n");
    for (size_t k = 0; k < r->n; k++)
        fprintf(fp, "%.9f,%.6f,%.6f\n", (double)k / r->fs_hz, r->exp_m[k] * 1e3,
                r->fit_m[k] * 1e3);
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
    }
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
}

cJSON *invert_summary_json(const invert_outputs *o, const gls_invert_result *r,
                           const invert_extra *extra)
{
    cJSON *j = cJSON_CreateObject();
    if (!j)
        return NULL;
    size_t flagged = 0;
    for (size_t k = 0; k < r->nframes; k++)
        flagged += r->flags[k] != 0;
    cJSON_AddStringToObject(j, "method", o->method);
    cJSON_AddBoolToObject(j, "converged", r->converged);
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
    cJSON_AddNumberToObject(j, "elapsed_s", r->elapsed_s);
    cJSON_AddNumberToObject(j, "samples", (double)r->n);
    cJSON_AddNumberToObject(j, "fs_hz", r->fs_hz);
    cJSON_AddNumberToObject(j, "frames", (double)r->nframes);
    cJSON_AddNumberToObject(j, "frames_flagged", (double)flagged);
    cJSON_AddNumberToObject(j, "steps_per_sample", r->steps_per_sample);
    cJSON_AddStringToObject(j, "side", o->side);
    if (o->source)
        cJSON_AddStringToObject(j, "source", o->source);
    cJSON_AddStringToObject(j, "note", r->note);
    cJSON *rec = cJSON_AddObjectToObject(j, "recording");
    for (size_t i = 0; rec && invert_carried_keys[i]; i++)
        cJSON_AddStringToObject(rec, invert_carried_keys[i],
                                invert_carried(o, invert_carried_keys[i]));
    if (extra)
        for (size_t i = 0; i < extra->n; i++)
            cJSON_AddNumberToObject(j, extra->keys[i], extra->values[i]);
    return j;
}

int invert_write_outputs(const invert_outputs *o, const gls_invert_result *r,
                         const invert_extra *extra)
{
    gls_output outs[3];
    const char *paths[3] = {o->params, o->fit, o->summary};
    int opened[3] = {0, 0, 0};
    gls_diag diag;
    gls_diag_clear(&diag);
    int rc = CLI_OK;
    for (int i = 0; i < 3 && rc == CLI_OK; i++) {
        if (!paths[i])
            continue;
        if (gls_output_open(&outs[i], paths[i], &diag) != GLS_OK) {
            cli_diag_error(GLS_EIO, &diag, NULL);
            rc = CLI_DATA;
            break;
        }
        opened[i] = 1;
    }
    if (rc == CLI_OK && opened[0]) {
        char source[4200];
        const char *values[NCARRIED];
        for (size_t i = 0; i < NCARRIED; i++)
            values[i] = invert_carried(o, invert_carried_keys[i]);
        const gls_params_info info = {
            cli_meta_text(o->source, source, sizeof source), o->side,
            o->method, NCARRIED, invert_carried_keys, values};
        if (gls_params_write(outs[0].fp, r, &info) != GLS_OK) {
            cli_error("invert: cannot write %s", o->params);
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK && opened[1])
        write_fit(outs[1].fp, o, r);
    if (rc == CLI_OK && opened[2]) {
        cJSON *j = invert_summary_json(o, r, extra);
        char *text = j ? cJSON_Print(j) : NULL;
        if (!text) {
            cli_error("invert: out of memory for the summary");
            rc = CLI_DATA;
        } else {
            fprintf(outs[2].fp, "%s\n", text);
        }
        free(text);
        cJSON_Delete(j);
    }
    for (int i = 0; i < 3; i++) {
        if (!opened[i])
            continue;
        if (rc == CLI_OK) {
            if (gls_output_commit(&outs[i], &diag) != GLS_OK) {
                cli_diag_error(GLS_EIO, &diag, NULL);
                rc = CLI_DATA;
            }
        } else {
            gls_output_abort(&outs[i]);
        }
    }
    return rc;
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
    snprintf(buf, cap, "%s", v);
    for (char *c = buf; *c; c++)
        if (*c == '_')
            *c = ' ';
}

/* The caption of every figure: what the numbers rest on. ASCII without
 * parentheses, so that it reads the same in the PDF's metadata. */
static void figure_caption(const invert_outputs *o, const gls_invert_result *r,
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
    snprintf(buf, cap, "Recording: %s; %.6g fps [%s]; %s; fitted: %s side%s",
             mm_text, r->fs_hz, fps_src, left, o->side, both ? "s" : "");
}

/* The figures of an inversion (seed Figs. 4-6) into dir. */
static int write_figures(const invert_outputs *o, const gls_invert_result *r)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    double *t = malloc(r->n * sizeof *t);
    if (!t) {
        cli_error("invert: out of memory for the figures");
        return CLI_DATA;
    }
    for (size_t k = 0; k < r->n; k++)
        t[k] = (double)k / r->fs_hz;
    const unsigned formats = GLS_PLOT_PNG | GLS_PLOT_SVG | GLS_PLOT_PDF;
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
    pd.caption = caption;
    double *q_right = NULL;
    if (r->two_sided && (q_right = malloc(r->nframes * sizeof *q_right)) != NULL) {
        for (size_t k = 0; k < r->nframes; k++)
            q_right[k] = r->q[k] * r->q_asym[k];
        pd.q_right = q_right;
    }
    pd.rest_opening_m2 = r->rest_opening_m2;
    pd.rest_known = isfinite(r->rest_opening_m2);
    pd.rest_fitted = r->rest_fitted;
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
    gls_figure *f = NULL;
    gls_status st = gls_plot_trajectories(&td, &f, &diag);
    if (st == GLS_OK)
        st = gls_figure_caption(f, caption);
    if (st == GLS_OK)
        st = gls_figure_save(f, o->plot_dir, formats, &diag);
    gls_figure_free(f);
    f = NULL;
    if (st == GLS_OK)
        st = gls_plot_save_params(&pd, o->plot_dir, formats, &diag);
    if (st == GLS_OK)
        st = gls_plot_fit(&fd, &f, &diag);
    if (st == GLS_OK)
        st = gls_figure_caption(f, caption);
    if (st == GLS_OK)
        st = gls_figure_save(f, o->plot_dir, formats, &diag);
    gls_figure_free(f);
    free(t);
    free(q_right);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--plot");
        return CLI_DATA;
    }
    return CLI_OK;
}

/* The fitted model's voice: the knot schedule re-simulated at 44.1 kHz. */
static int write_voice(const invert_outputs *o, const gls_invert_result *r)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    double *buf = malloc(3 * r->nframes * sizeof *buf);
    if (!buf) {
        cli_error("invert: out of memory for --wav");
        return CLI_DATA;
    }
    double *t = buf, *q = buf + r->nframes, *ps = buf + 2 * r->nframes;
    size_t m = 0;
    for (size_t k = 0; k < r->nframes; k++) {
        if (isfinite(r->q[k]) && isfinite(r->ps_pa[k])) {
            t[m] = r->t_s[k];
            q[m] = r->q[k];
            ps[m] = r->ps_pa[k];
            m++;
        }
    }
    gls_schedule *s = NULL;
    gls_status st = gls_schedule_alloc_knots(&s, m, t, q, ps, NULL, &diag);
    if (st == GLS_OK) {
        const gls_model_params p = gls_model_params_standard();
        gls_simulate_options so = gls_simulate_default_options();
        so.duration_s = (double)r->n / r->fs_hz;
        so.warmup_s = 0.1;
        st = gls_wav_simulate_voice(o->wav, &p, s, &so, &diag);
    }
    gls_schedule_free(s);
    free(buf);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--wav");
        return CLI_DATA;
    }
    return CLI_OK;
}

int invert_write_extras(const invert_outputs *o, const gls_invert_result *r)
{
    int rc = CLI_OK;
    if (o->plot_dir)
        rc = write_figures(o, r);
    if (rc == CLI_OK && o->wav)
        rc = write_voice(o, r);
    return rc;
}

int invert_check_extras(const invert_outputs *o)
{
    if (!o->plot_dir)
        return CLI_OK;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (!gls_plot_available()) {
        cli_error("--plot: figures need cairo, and this glissando was built "
                  "without it: install libcairo2-dev (bash "
                  "scripts/install-deps.sh) and rebuild");
        return CLI_USAGE;
    }
    const gls_status st = gls_plot_prepare_dir(o->plot_dir, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--plot");
        return CLI_DATA;
    }
    return CLI_OK;
}

int invert_parse_method(const char *name, const gls_invert_method_type **m)
{
    if (gls_invert_method_parse(name, m) == GLS_OK)
        return CLI_OK;
    char names[256] = "";
    const gls_invert_method_type *t;
    for (size_t i = 0; (t = gls_invert_method_at(i)) != NULL; i++) {
        const size_t len = strlen(names);
        snprintf(names + len, sizeof names - len, "%s%s",
                 i == 0 ? "" : gls_invert_method_at(i + 1) ? ", " : " or ",
                 gls_invert_method_name(t));
    }
    cli_error("--method '%s': use %s", name, names);
    return CLI_USAGE;
}
