/* glissando plot: the figures again, from saved CSV files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "glissando/columns.h"
#include "commands.h"
#include "glissando/schedule_csv.h"
#include "glissando/table.h"
#include "glissando/model.h"
#include "glissando/params.h"
#include "glissando/plot.h"
#include "glissando/schedule.h"

typedef struct {
    const char *traj, *params, *fit, *truth, *out, *formats_text;
    unsigned formats;
    int have_zoom;
    double zoom_ms[2];
    gls_output_batch *batch; /* the command's outputs (main.c's) */
} plot_args;

static const char plot_usage[] =
    "usage: glissando plot [--traj T.csv] [--params P.csv] [--fit F.csv]\n"
    "                      [--truth S.csv] [--formats LIST] -o DIR\n";

static const char plot_description[] =
    "Redraws the figures of simulate, invert and verify from their CSV\n"
    "files into DIR (created if missing), as DIR/NAME.png, .svg and .pdf.\n"
    "Columns are found by name; docs/figures.md lists the figures.\n";

/* Parses and checks the command line: CLI_CONTINUE or the exit code. */
static int parse_args(int argc, char **argv, plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->formats = GLS_PLOT_ALL_FORMATS;
    const char *zoom_text = NULL;
    const cli_option options[] = {
        {CLI_OPTION("--traj", CLI_OPT_STRING, &a->traj, "T",
         "trajectory CSV: time_s, left_mm and/or right_mm -> trajectories "
         "(with envelope env_exp_mm and f0_exp_hz from --params, on the side "
         "named by its side= metadata line, else left); with flow_ml_per_s "
         "(and Q, ps_cmH2O) as simulate writes -> simulation too")},
        {CLI_OPTION("--params", CLI_OPT_STRING, &a->params, "P",
         "parameter CSV of invert: time_s and any of f0_exp_hz, f0_model_hz "
         "-> f0; Q or m1_g and k1_N_per_m -> mass_tension; ps_cmH2O "
         "[ps_mean_cmH2O, ps_lo/hi_cmH2O] -> pressure (ps_rel [ps_rel_lo/hi] "
         "where its ps_scale= line says the absolute scale is only a prior); "
         "or the frames CSV of analyze "
         "(f0_left_hz, f0_right_hz, env_left_mm, env_right_mm or env_*_fs) "
         "-> trajectories (envelopes, with --traj the trajectory too, and "
         "f0 of each side) and f0, as analyze --plot draws them")},
        {CLI_OPTION("--fit", CLI_OPT_STRING, &a->fit, "F",
         "fit CSV: time_s, exp_mm, model_mm -> fit (r from its "
         "correlation= metadata line, else computed; zoom from --zoom)")},
        {CLI_OPTION("--truth", CLI_OPT_STRING, &a->truth, "S",
         "the truth of a synthetic run, a schedule or simulate's CSV (time_s, "
         "Q, ps_cmH2O); with --params -> verify_truth_vs_estimate")},
        {CLI_OPTION("--zoom", CLI_OPT_RANGE, a->zoom_ms, "A:B",
         "the fit figure's zoom, ms, within the recording (default: 38 ms "
         "mid-record)"),
         .seen = &a->have_zoom, .text = &zoom_text},
        {CLI_OPTION("--formats", CLI_OPT_STRING, &a->formats_text, "L",
         "comma-separated png, svg, pdf or all (default all)")},
        {CLI_OPTION("--out", CLI_OPT_STRING, &a->out, "DIR", "folder for the figures"),
         .alias = "-o"},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"plot", plot_usage, plot_description,
                                   options, NULL, 0, NULL};
    const int rc = cli_parse(&spec, argc, argv, NULL, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    if (a->have_zoom && !(a->zoom_ms[1] > a->zoom_ms[0])) {
        cli_error("--zoom %s: give START:END in ms with END > START", zoom_text);
        return CLI_USAGE;
    }
    if (a->formats_text &&
        gls_plot_parse_formats(a->formats_text, &a->formats) != GLS_OK) {
        cli_error("--formats '%s': use a comma-separated list of png, "
                  "svg, pdf, or all", a->formats_text);
        return CLI_USAGE;
    }
    if (!a->out) {
        cli_error("plot: no output folder; give -o DIR");
        return CLI_USAGE;
    }
    if (!a->traj && !a->params && !a->fit) {
        cli_error("plot: nothing to draw; give --traj, --params and/or --fit");
        return CLI_USAGE;
    }
    if (a->truth && !a->params) {
        cli_error("plot: --truth needs --params (the estimate to compare)");
        return CLI_USAGE;
    }
    const cli_path paths[] = {
        CLI_IN("--traj", a->traj),
        CLI_IN("--params", a->params),
        CLI_IN("--fit", a->fit),
        CLI_IN("--truth", a->truth),
        CLI_FIGURES("-o", a->out, cli_figures_plot)};
    if (cli_check_paths("plot", paths, sizeof paths / sizeof paths[0]) !=
        CLI_CONTINUE)
        return CLI_USAGE;
    return CLI_CONTINUE;
}

/* Reads path asking for names (none required but the first); reports
 * and returns NULL on failure. */
static gls_table *read_table(const char *path, const char *const *names,
                             size_t n)
{
    int *req = calloc(n, sizeof *req);
    if (!req) {
        cli_error("plot: out of memory");
        return NULL;
    }
    /* Files glissando writes say "nan" where a frame has no value. */
    req[0] = GLS_COL_REQUIRED;
    for (size_t c = 1; c < n; c++)
        req[c] = GLS_COL_OPTIONAL_NAN;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_table *t = NULL;
    const gls_status st = gls_table_read(path, names, req, n, &t, &diag);
    free(req);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return NULL;
    }
    return t;
}

/* Column c of t times scale, freshly allocated; NULL if absent (or out of
 * memory, which sets *oom). */
static double *column(const gls_table *t, size_t c, double scale, int *oom)
{
    if (!t->present[c] || t->rows == 0)
        return NULL;
    double *x = malloc(t->rows * sizeof *x);
    if (!x) {
        *oom = 1;
        return NULL;
    }
    for (size_t r = 0; r < t->rows; r++)
        x[r] = t->data[r * t->cols + c] * scale;
    return x;
}

/* Saves fig (taking it) and reports. Returns 0 or 1 (error printed). */
static int save(gls_figure *fig, gls_status built, const plot_args *a,
                gls_diag *diag, int *count)
{
    gls_status st = built;
    if (st == GLS_OK)
        st = gls_figure_save(fig, a->out, a->formats, a->batch, diag);
    if (st == GLS_OK) {
        (*count)++;
        printf("wrote %s/%s (%s)\n", a->out, gls_figure_name(fig),
               a->formats_text ? a->formats_text : "png, svg, pdf");
    }
    gls_figure_free(fig);
    if (st != GLS_OK) {
        cli_diag_error(st, diag, "plot");
        return 1;
    }
    return 0;
}

/* The parameter table of --params and the side it is of, or analyze's
 * frames table (frames non-NULL, t NULL). */
typedef struct {
    gls_params *t;
    int side;         /* GLS_SIDE_* */
    gls_table *frames;
} params_file;

static void params_free(params_file *p)
{
    gls_params_free(p->t);
    gls_table_free(p->frames);
}

/* Columns of analyze's frames table. */
enum { A_T, A_F0L, A_F0R, A_ENVL, A_ENVR, A_ENVL_FS, A_ENVR_FS, A_N };
static const int frame_ids[A_N] = {
    GLS_COLUMN_TIME_S, GLS_COLUMN_F0_LEFT_HZ, GLS_COLUMN_F0_RIGHT_HZ,
    GLS_COLUMN_ENV_LEFT_MM, GLS_COLUMN_ENV_RIGHT_MM, GLS_COLUMN_ENV_LEFT_FS,
    GLS_COLUMN_ENV_RIGHT_FS};

static gls_table *read_table(const char *path, const char *const *names,
                             size_t n);

static int params_read(const char *path, params_file *p)
{
    memset(p, 0, sizeof *p);
    /* analyze's frames (f0 per side) or invert's parameters. */
    const char *frame_names[A_N];
    cli_column_names(frame_ids, A_N, frame_names);
    gls_table *t = read_table(path, frame_names, A_N);
    if (!t)
        return 1;
    if (t->present[A_F0L] || t->present[A_F0R]) {
        p->frames = t;
        return 0;
    }
    gls_table_free(t);
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st = gls_params_read(path, &p->t, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return 1;
    }
    const char *side = p->t->side;
    p->side = side && strcmp(side, "right") == 0 ? GLS_SIDE_RIGHT : GLS_SIDE_LEFT;
    return 0;
}

/* The trajectories figure (with_traj non-zero) and, for a simulation's
 * CSV, the simulation figure. */
static int plot_traj(const plot_args *a, const params_file *pf, int with_traj,
                     int *count)
{
    enum { T_T, T_L, T_R, T_FLOW, T_Q, T_PS, T_N };
    static const int ids[T_N] = {GLS_COLUMN_TIME_S, GLS_COLUMN_LEFT_MM,
                                 GLS_COLUMN_RIGHT_MM, GLS_COLUMN_FLOW_ML_PER_S,
                                 GLS_COLUMN_Q, GLS_COLUMN_PS_CMH2O};
    const char *names[T_N];
    cli_column_names(ids, T_N, names);
    gls_table *t = read_table(a->traj, names, T_N);
    if (!t)
        return 1;
    if (!t->present[T_L] && !t->present[T_R]) {
        cli_error("%s: no column left_mm or right_mm; a trajectory CSV needs "
                  "at least one", a->traj);
        gls_table_free(t);
        return 1;
    }
    static const double scale[T_N] = {1.0, 1e-3, 1e-3, 1e-6, 1.0,
                                      GLS_PA_PER_CMH2O};
    double *col[T_N];
    int oom = 0, rc = 0;
    for (int c = 0; c < T_N; c++)
        col[c] = column(t, (size_t)c, scale[c], &oom);
    gls_diag diag;
    gls_diag_clear(&diag);
    if (oom) {
        cli_error("plot: out of memory");
        rc = 1;
    }
    if (!rc && with_traj) {
        gls_plot_traj_data d;
        memset(&d, 0, sizeof d);
        for (int side = 0; side < 2; side++)
            d.edge[side] = (gls_plot_curve){t->rows, col[T_T], col[T_L + side]};
        if (pf && pf->t) {
            const size_t nf = pf->t->n;
            const double *ft = pf->t->col[GLS_PARAMS_TIME];
            d.env[pf->side] =
                (gls_plot_curve){nf, ft, pf->t->col[GLS_PARAMS_ENV_EXP]};
            d.f0[pf->side] =
                (gls_plot_curve){nf, ft, pf->t->col[GLS_PARAMS_F0_EXP]};
        }
        gls_figure *fig = NULL;
        const gls_status st = gls_plot_trajectories(&d, &fig, &diag);
        rc = save(fig, st, a, &diag, count);
    }
    if (!rc && col[T_FLOW]) {
        gls_plot_sim_data d;
        memset(&d, 0, sizeof d);
        d.n = t->rows;
        d.t_s = col[T_T];
        d.edge_m[0] = col[T_L];
        d.edge_m[1] = col[T_R];
        d.flow_m3_per_s = col[T_FLOW];
        if (col[T_Q] && col[T_PS]) {
            d.q = col[T_Q];
            d.ps_pa = col[T_PS];
        }
        gls_figure *fig = NULL;
        const gls_status st = gls_plot_simulation(&d, &fig, &diag);
        rc = save(fig, st, a, &diag, count);
    }
    for (int c = 0; c < T_N; c++)
        free(col[c]);
    gls_table_free(t);
    return rc;
}

/* The scale Ps is on, from the '# ps_scale=' line of a parameter table,
 * and its 95 % range from '# ps_scale_factor=' and '# ps_scale_interval='
 * into d; a file without them (an older glissando's) leaves d's scale
 * unsaid, and the pressure figure as it was. */
static void params_scale(const gls_params *p, gls_plot_params_data *d)
{
    const char *name = gls_table_meta(p->table, "ps_scale");
    for (int s = GLS_PS_SCALE_REFERENCE; name && s <= GLS_PS_SCALE_PRIOR; s++)
        if (strcmp(name, gls_ps_scale_name(s)) == 0)
            d->ps_scale_source = s;
    const char *f = gls_table_meta(p->table, "ps_scale_factor");
    const char *iv = gls_table_meta(p->table, "ps_scale_interval");
    double factor = NAN, lo = NAN, hi = NAN;
    if (f && iv && sscanf(f, "%lf", &factor) == 1 &&
        sscanf(iv, "%lf,%lf", &lo, &hi) == 2 && factor > 0.0) {
        d->ps_scale_range[0] = lo / factor;
        d->ps_scale_range[1] = hi / factor;
    }
}

static int plot_params(const plot_args *a, const params_file *pf, int *count)
{
    gls_plot_params_data d;
    memset(&d, 0, sizeof d);
    d.n = pf->t->n;
    d.t_s = pf->t->col[GLS_PARAMS_TIME];
    d.f0_exp_hz = pf->t->col[GLS_PARAMS_F0_EXP];
    d.f0_model_hz = pf->t->col[GLS_PARAMS_F0_MODEL];
    d.q = pf->t->col[GLS_PARAMS_Q];
    d.m1_kg = pf->t->col[GLS_PARAMS_M1];
    d.k1_n_per_m = pf->t->col[GLS_PARAMS_K1];
    d.ps_pa = pf->t->col[GLS_PARAMS_PS];
    d.ps_mean_pa = pf->t->col[GLS_PARAMS_PS_MEAN];
    d.ps_lo_pa = pf->t->col[GLS_PARAMS_PS_LO];
    d.ps_hi_pa = pf->t->col[GLS_PARAMS_PS_HI];
    d.ps_rel = pf->t->col[GLS_PARAMS_PS_REL];
    d.ps_rel_lo = pf->t->col[GLS_PARAMS_PS_REL_LO];
    d.ps_rel_hi = pf->t->col[GLS_PARAMS_PS_REL_HI];
    params_scale(pf->t, &d);
    gls_status (*const build[3])(const gls_plot_params_data *, gls_figure **,
                                 gls_diag *) = {gls_plot_f0,
                                                gls_plot_mass_tension,
                                                gls_plot_pressure};
    const int have[3] = {d.f0_exp_hz || d.f0_model_hz,
                         (d.m1_kg && d.k1_n_per_m) || d.q, d.ps_pa != NULL};
    int any = 0;
    for (int k = 0; k < 3; k++) {
        if (!have[k])
            continue;
        any = 1;
        gls_diag diag;
        gls_diag_clear(&diag);
        gls_figure *fig = NULL;
        const gls_status st = build[k](&d, &fig, &diag);
        if (save(fig, st, a, &diag, count))
            return 1;
    }
    if (!any) {
        cli_error("%s: no column to plot: expected f0_exp_hz, f0_model_hz, Q, "
                  "m1_g with k1_N_per_m, or ps_cmH2O", a->params);
        return 1;
    }
    return 0;
}

/* The analysis figures of analyze's frames table (gls_plot_save_analysis),
 * with the trajectory of --traj when given: what analyze --plot drew. */
static int plot_frames(const plot_args *a, const params_file *pf, int *count)
{
    const gls_table *ft = pf->frames;
    const int fs = !ft->present[A_ENVL] && !ft->present[A_ENVR];
    const double env_scale = fs ? 1.0 : 1e-3; /* mm -> m */
    double *col[A_N];
    int oom = 0, rc = 0;
    for (int c = 0; c < A_N; c++)
        col[c] = column(ft, (size_t)c, c >= A_ENVL ? env_scale : 1.0, &oom);
    enum { T_T, T_L, T_R, T_N };
    static const int tids[T_N] = {GLS_COLUMN_TIME_S, GLS_COLUMN_LEFT_MM,
                                  GLS_COLUMN_RIGHT_MM};
    const char *tnames[T_N];
    cli_column_names(tids, T_N, tnames);
    gls_table *tt = a->traj ? read_table(a->traj, tnames, T_N) : NULL;
    double *tc[T_N] = {NULL, NULL, NULL};
    for (int c = 0; tt && c < T_N; c++)
        tc[c] = column(tt, (size_t)c, c == T_T ? 1.0 : 1e-3, &oom);
    if (a->traj && !tt)
        rc = 1;
    else if (oom) {
        cli_error("plot: out of memory");
        rc = 1;
    }
    if (!rc) {
        gls_plot_analysis_data d;
        memset(&d, 0, sizeof d);
        d.n = ft->rows;
        d.t_s = col[A_T];
        d.full_scale = fs;
        for (int s = 0; s < 2; s++) {
            d.f0_hz[s] = col[A_F0L + s];
            d.env[s] = col[(fs ? A_ENVL_FS : A_ENVL) + s];
            if (tt)
                d.signal[s] = (gls_plot_curve){tt->rows, tc[T_T], tc[T_L + s]};
        }
        const char *source = gls_table_meta(ft, "source");
        const char *rate = gls_table_meta(ft, "fs_hz");
        char caption[4400];
        if (source && rate) {
            cli_analysis_caption(caption, sizeof caption, source,
                                 strtod(rate, NULL),
                                 gls_table_meta(ft, "frames_from") != NULL);
            d.caption = caption;
        }
        gls_diag diag;
        gls_diag_clear(&diag);
        const gls_status st =
            gls_plot_save_analysis(&d, a->out, a->formats, a->batch, &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, "plot");
            rc = 1;
        } else {
            const char *fmt = a->formats_text ? a->formats_text : "png, svg, pdf";
            printf("wrote %s/%s (%s)\n", a->out, GLS_PLOT_NAME_TRAJECTORIES, fmt);
            (*count)++;
            if (d.f0_hz[0] || d.f0_hz[1]) {
                printf("wrote %s/%s (%s)\n", a->out, GLS_PLOT_NAME_F0, fmt);
                (*count)++;
            }
        }
    }
    for (int c = 0; c < A_N; c++)
        free(col[c]);
    for (int c = 0; c < T_N; c++)
        free(tc[c]);
    gls_table_free(tt);
    return rc;
}

static int plot_verify(const plot_args *a, const params_file *pf, int *count)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_schedule *s = NULL;
    gls_status st = gls_schedule_csv_read(a->truth, &s, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return 1;
    }
    /* The truth on a fine grid over the estimate's span, through the
     * schedule's own interpolation (the Steffen spline of its knots). */
    enum { NT = 400 };
    double tt[NT], tq[NT], tps[NT];
    const double *ft = pf->t->col[GLS_PARAMS_TIME];
    const size_t nf = pf->t->n;
    const double t0 = fmin(0.0, ft[0]);
    const double t1 = fmax(gls_schedule_end_s(s), ft[nf - 1]);
    size_t cursor = 0;
    for (size_t i = 0; i < NT; i++) {
        tt[i] = t0 + (t1 - t0) * (double)i / (double)(NT - 1);
        gls_schedule_value v;
        gls_schedule_eval(s, tt[i], &cursor, &v);
        tq[i] = v.q;
        tps[i] = v.ps_pa;
    }
    gls_schedule_free(s);
    gls_plot_verify_data d;
    memset(&d, 0, sizeof d);
    /* f0: the synthetic recording's against the fitted model's. */
    d.truth_f0 = (gls_plot_curve){nf, ft, pf->t->col[GLS_PARAMS_F0_EXP]};
    d.est_f0 = (gls_plot_curve){nf, ft, pf->t->col[GLS_PARAMS_F0_MODEL]};
    d.truth_q = (gls_plot_curve){NT, tt, tq};
    d.est_q = (gls_plot_curve){nf, ft, pf->t->col[GLS_PARAMS_Q]};
    d.truth_ps = (gls_plot_curve){NT, tt, tps};
    d.est_ps = (gls_plot_curve){nf, ft, pf->t->col[GLS_PARAMS_PS]};
    gls_figure *fig = NULL;
    st = gls_plot_verify(&d, &fig, &diag);
    return save(fig, st, a, &diag, count);
}

static int plot_fit(const plot_args *a, int *count)
{
    /* One side (exp_mm, model_mm), or both (the left side is drawn). */
    enum { F_T, F_EXP, F_MODEL, F_EXP_L, F_MODEL_L, F_N };
    static const int ids[F_N] = {GLS_COLUMN_TIME_S, GLS_COLUMN_EXP_MM,
                                 GLS_COLUMN_MODEL_MM, GLS_COLUMN_EXP_LEFT_MM,
                                 GLS_COLUMN_MODEL_LEFT_MM};
    const char *names[F_N];
    cli_column_names(ids, F_N, names);
    gls_table *t = read_table(a->fit, names, F_N);
    if (!t)
        return 1;
    int rc = 0;
    const int left = !t->present[F_EXP] && t->present[F_EXP_L] && t->present[F_MODEL_L];
    if (!left && (!t->present[F_EXP] || !t->present[F_MODEL])) {
        cli_error("%s: a fit CSV needs columns exp_mm and model_mm (or "
                  "exp_left_mm and model_left_mm)", a->fit);
        rc = 1;
    }
    double *col[3] = {NULL, NULL, NULL};
    const size_t src[3] = {F_T, left ? F_EXP_L : F_EXP, left ? F_MODEL_L : F_MODEL};
    int oom = 0;
    for (int c = 0; c < 3 && !rc; c++)
        col[c] = column(t, src[c], c == F_T ? 1.0 : 1e-3, &oom);
    if (!rc && oom) {
        cli_error("plot: out of memory");
        rc = 1;
    }
    if (!rc && a->have_zoom && t->rows > 0) {
        /* The zoom must lie within the recording: drawing only the part
         * that does would show another span than the one asked for. */
        const double t0_ms = col[F_T][0] * 1e3;
        const double t1_ms = col[F_T][t->rows - 1] * 1e3;
        if (a->zoom_ms[0] < t0_ms - 1e-6 || a->zoom_ms[1] > t1_ms + 1e-6) {
            cli_error("--zoom %g:%g ms: %s spans %g to %g ms; give a zoom "
                      "inside it", a->zoom_ms[0], a->zoom_ms[1], a->fit, t0_ms,
                      t1_ms);
            rc = 2;
        }
    }
    if (!rc) {
        gls_plot_fit_data d;
        memset(&d, 0, sizeof d);
        d.n = t->rows;
        d.t_s = col[F_T];
        d.exp_m = col[F_EXP];
        d.model_m = col[F_MODEL];
        d.correlation = NAN;
        const char *r = gls_table_meta(t, "correlation");
        if (r) {
            char *end = NULL;
            const double v = strtod(r, &end);
            if (end != r && *end == '\0' && isfinite(v))
                d.correlation = v;
        }
        d.zoom_start_s = a->have_zoom ? a->zoom_ms[0] * 1e-3 : NAN;
        d.zoom_len_s = a->have_zoom ? (a->zoom_ms[1] - a->zoom_ms[0]) * 1e-3 : 0.0;
        d.side = gls_table_meta(t, "side");
        gls_diag diag;
        gls_diag_clear(&diag);
        gls_figure *fig = NULL;
        const gls_status st = gls_plot_fit(&d, &fig, &diag);
        rc = save(fig, st, a, &diag, count);
    }
    for (int c = 0; c < 3; c++)
        free(col[c]);
    gls_table_free(t);
    return rc;
}

int cmd_plot(int argc, char **argv, gls_output_batch *batch)
{
    plot_args a;
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != CLI_CONTINUE)
        return parsed;
    a.batch = batch;
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st = gls_plot_prepare_dir(a.out, batch, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "plot");
        return CLI_DATA;
    }
    int count = 0, rc = 0;
    params_file pf;
    memset(&pf, 0, sizeof pf);
    if (a.params)
        rc = params_read(a.params, &pf);
    if (!rc && pf.frames && a.truth) {
        cli_error("plot: --truth compares invert's estimate; %s is analyze's "
                  "frames table", a.params);
        rc = 2;
    }
    if (!rc && pf.frames) {
        /* The trajectory of --traj is drawn in the analysis figure; a
         * simulation's (with its flow) gets its own figure too. */
        rc = plot_frames(&a, &pf, &count);
        if (!rc && a.traj)
            rc = plot_traj(&a, NULL, 0, &count);
    } else {
        if (!rc && a.traj)
            rc = plot_traj(&a, a.params ? &pf : NULL, 1, &count);
        if (!rc && a.params)
            rc = plot_params(&a, &pf, &count);
        if (!rc && a.truth)
            rc = plot_verify(&a, &pf, &count);
    }
    if (!rc && a.fit)
        rc = plot_fit(&a, &count);
    params_free(&pf);
    return rc == 2 ? CLI_USAGE : rc ? CLI_DATA : CLI_OK;
}
