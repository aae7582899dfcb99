/* One recording through every stage as one call (see glissando/pipeline.h):
 * extract or import, invert, measure, the report. The stages are the
 * library's own (gls_pipeline_extract, _import_contours, _invert_run,
 * _measure, _report_write); what each finds goes into one warning list,
 * and the caller hears of each stage as it ends (on_stage), so that a
 * program can log the run as its subcommands would have. */
#define _POSIX_C_SOURCE 200809L
#include "glissando/pipeline.h"

#include "pipeline/pipeline_impl.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "glissando/plot.h"

const char *const gls_pipeline_files[] = {
    "traj.csv", "params.csv", "fit.csv", "invert.json", "measures.csv",
    "measures.json", "kymogram.png", "pvg.csv", "pvg.png", "figures", NULL};

const char *gls_pipeline_stage_name(gls_pipeline_stage stage)
{
    static const char *const names[] = {"", "input", "import-contours", "extract",
                                        "invert", "measure", "report"};
    return (size_t)stage < sizeof names / sizeof names[0] ? names[stage] : "";
}

gls_pipeline_options gls_pipeline_default_options(void)
{
    gls_pipeline_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.invert = gls_pipeline_invert_default_options();
    o.invert.side_option = "--side"; /* report's and run's options */
    o.invert.method_option = "--method";
    return o;
}

void gls_pipeline_clear(gls_pipeline_result *r)
{
    if (!r)
        return;
    gls_warning_list_free(r->all);
    gls_warning_list_free(r->warnings);
    memset(r, 0, sizeof *r);
}

int gls_pipeline_resolve_input(const char *path, char *abs, size_t cap)
{
    char real[PATH_MAX];
    if (realpath(path, real)) {
        if (strlen(real) >= cap) {
            errno = ENAMETOOLONG;
            return -1;
        }
        memcpy(abs, real, strlen(real) + 1);
        return 0;
    }
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (!strpbrk(base, "%*?"))
        return -1;
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%.*s", base == path ? 1 : (int)(base - path),
             base == path ? "." : path);
    if (!realpath(dir, real))
        return -1;
    const size_t n = strlen(real);
    if (n + 1 + strlen(base) >= cap) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(abs, real, n);
    abs[n] = '/';
    memcpy(abs + n + 1, base, strlen(base) + 1);
    return 0;
}

void gls_pipeline_folder_name(const char *input, const char *const *taken, size_t ntaken,
                              char *buf, size_t cap)
{
    if (!buf || cap == 0)
        return;
    const char *base = input ? strrchr(input, '/') : NULL;
    base = base ? base + 1 : input ? input : "";
    char name[256];
    snprintf(name, sizeof name, "%s", *base ? base : "input");
    char *dot = strrchr(name, '.');
    if (dot && dot != name)
        *dot = '\0';
    for (char *p = name; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
              (*p >= '0' && *p <= '9') || *p == '.' || *p == '-' || *p == '_'))
            *p = '_';
    if (name[0] == '.')
        name[0] = '_';
    snprintf(buf, cap, "%s", name);
    for (unsigned k = 2;; k++) {
        size_t j = 0;
        while (j < ntaken && !(taken[j] && strcmp(taken[j], buf) == 0))
            j++;
        if (j == ntaken)
            return;
        snprintf(buf, cap, "%s-%u", name, k);
    }
}

/* ---- The folder's files named where the user finds them ---- */

/* The length of the folder file's name at p, which stands as a word of
 * its own (at the start of line or after a blank, before an end, a blank
 * or one of ":,;"); 0 for none. */
static size_t file_at(const char *p)
{
    for (size_t i = 0; gls_pipeline_files[i]; i++) {
        const size_t n = strlen(gls_pipeline_files[i]);
        if (strncmp(p, gls_pipeline_files[i], n) == 0 && strchr(" :,;\n", p[n]))
            return n;
    }
    return 0;
}

void gls_pipeline_name_files(char *out, size_t cap, const char *line, const char *work,
                             const char *keep, const char *input)
{
    if (!out || cap == 0)
        return;
    const size_t nw = work && *work ? strlen(work) : 0;
    size_t o = 0;
    for (const char *p = line ? line : ""; *p && o + 1 < cap;) {
        const int word = p == line || p[-1] == ' ';
        size_t skip = 0, n = word ? file_at(p) : 0;
        if (word && !n && nw && strncmp(p, work, nw) == 0 && p[nw] == '/' &&
            (n = file_at(p + nw + 1)) != 0)
            skip = nw + 1;
        if (!n) {
            out[o++] = *p++;
            continue;
        }
        const char *name = p + skip;
        int k;
        if (keep)
            k = snprintf(out + o, cap - o, "%s/%.*s", keep, (int)n, name);
        else if (strncmp(name, "traj.csv", n) == 0)
            k = snprintf(out + o, cap - o, "%s's trajectory", input);
        else
            k = snprintf(out + o, cap - o, "%s's %.*s", input, (int)n, name);
        o += k > 0 ? ((size_t)k < cap - o ? (size_t)k : cap - o - 1) : 0;
        p = name + n;
    }
    out[o < cap ? o : cap - 1] = '\0';
}


/* The run's warnings of all: each message with the folder's files named
 * as input's, each once, as many as GLS_PIPELINE_WARNINGS_TEXT holds. NULL when
 * out of memory. */
static gls_warning_list *run_warnings(const gls_warning_list *all, const char *work,
                                      const char *input)
{
    gls_warning_list *run = gls_warning_list_alloc();
    char text[GLS_PIPELINE_WARNINGS_TEXT] = "", msg[4096], line[4200];
    size_t len = 0;
    for (size_t i = 0; run && i < gls_warning_list_count(all); i++) {
        const gls_warning *w = gls_warning_list_get(all, i);
        gls_pipeline_name_files(msg, sizeof msg, w->message, work, NULL, input);
        snprintf(line, sizeof line, "%s: %s", gls_warning_severity_name(w->severity), msg);
        if (strstr(text, line)) /* the same message from two stages */
            continue;
        const int k = snprintf(text + len, sizeof text - len, "%s\n", line);
        if (k > 0 && (size_t)k < sizeof text - len &&
            gls_warning_list_add_message(run, w->code, w->t0_s, w->t1_s, msg) == GLS_OK)
            len += (size_t)k;
        else
            text[len] = '\0';
    }
    return run;
}

/* ---- The stages ---- */

/* A run in progress: its options, the folder's file names, the result. */
typedef struct {
    const gls_pipeline_options *o;
    gls_pipeline_result *r;
    char abs[PATH_MAX];  /* the input's absolute path */
    char traj[PATH_MAX + 16], params[PATH_MAX + 16], fit[PATH_MAX + 16];
    char summary[PATH_MAX + 16], figures_dir[PATH_MAX + 16], measures[PATH_MAX + 16];
    char measures_json[PATH_MAX + 16], kymogram[PATH_MAX + 16], pvg[PATH_MAX + 16];
    char pvg_plot[PATH_MAX + 16], report[PATH_MAX + 16];
    gls_figure *figures[GLS_PIPELINE_INVERT_FIGURES]; /* the fit's, for the report */
} run_state;

/* dir/name into buf (name alone for the current folder). */
static void in_folder(char *buf, size_t cap, const char *dir, const char *name)
{
    const char *path = gls__pipeline_in_dir(dir, name, buf, cap);
    if (path != buf)
        snprintf(buf, cap, "%s", path);
}

/* Ends the run at stage with st and diag. */
static void fail(run_state *s, gls_pipeline_stage stage, gls_status st,
                 const gls_diag *diag)
{
    s->r->failed = stage;
    s->r->status = st;
    if (diag)
        s->r->diag = *diag;
}

/* Tells the caller that stage ended with st, its warnings from..now, and
 * ends the run there if st is a failure. Returns st. */
static gls_status told(run_state *s, gls_pipeline_event *e, gls_pipeline_stage stage,
                       gls_status st, const gls_diag *diag, const char *input, size_t from)
{
    e->stage = stage;
    e->status = st;
    e->diag = diag;
    e->input = input;
    e->warnings = s->r->all;
    e->from = from;
    e->to = gls_warning_list_count(s->r->all);
    if (s->o->on_stage)
        s->o->on_stage(s->o->ctx, e);
    if (st != GLS_OK)
        fail(s, stage, st, diag);
    return st;
}

static gls_status import_stage(run_state *s)
{
    const gls_pipeline_input *in = &s->o->input;
    gls_pipeline_contours_options co = gls_pipeline_contours_default_options();
    co.fps_hz = in->fps > 0.0 ? in->fps : 0.0;
    co.mm_per_px = in->mm_per_px > 0.0 ? in->mm_per_px : 0.0;
    co.fps_name = "--fps"; /* report's and run's options, as the note says */
    co.mm_per_px_name = "--mm-per-px";
    gls_diag diag;
    gls_diag_clear(&diag);
    const size_t from = gls_warning_list_count(s->r->all);
    const gls_status st = gls_pipeline_import_contours(s->abs, &co, s->traj, s->r->all, &diag);
    gls_pipeline_event e = {0};
    return told(s, &e, GLS_PIPELINE_STAGE_IMPORT, st, &diag, s->abs, from);
}

static gls_status extract_stage(run_state *s)
{
    const gls_pipeline_input *in = &s->o->input;
    gls_pipeline_extract_options eo = gls_pipeline_extract_default_options();
    eo.video = s->abs;
    eo.masks = in->masks && *in->masks ? in->masks : NULL;
    eo.fps_hz = in->fps > 0.0 ? in->fps : 0.0;
    eo.mm_per_px = in->mm_per_px > 0.0 ? in->mm_per_px : 0.0;
    eo.swap_sides = in->swap;
    eo.trajectory = s->traj;
    eo.kymogram = s->kymogram;
    eo.pvg = s->pvg;
    eo.pvg_plot = s->pvg_plot;
    /* The advice in report's and run's options. */
    eo.fps_option = "--fps HZ";
    eo.roi_option = "--roi x,y,w,h";
    eo.mask_offset_option = "--mask-offset";
    eo.mask_option = "--mask";
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_extract_result er;
    const size_t from = gls_warning_list_count(s->r->all);
    const gls_status st = gls_pipeline_extract(&eo, &er, s->r->all, &diag);
    gls_pipeline_event e = {0};
    e.extract_options = &eo;
    e.extract = &er;
    return told(s, &e, GLS_PIPELINE_STAGE_EXTRACT, st, &diag, s->abs, from);
}

/* The name the folder's trajectory goes by in the fit's outputs (its
 * "source"): traj.csv, wherever the folder is, or a trajectory input's
 * path. */
static const char *traj_source(const run_state *s)
{
    return s->o->input.kind == GLS_PIPELINE_TRAJECTORY ? s->traj : "traj.csv";
}

/* Writes the fit's outputs: the tables (with the warnings from mark on)
 * and the figures. */
static gls_status invert_write(run_state *s, const gls_pipeline_invert_run_result *ir,
                               size_t mark, gls_output_batch *batch, gls_diag *diag)
{
    const gls_pipeline_invert_options *io = &s->o->invert;
    gls_pipeline_invert_outputs out = {s->params, s->fit, s->summary, s->figures_dir, NULL,
                                       traj_source(s), gls_invert_side_name(ir->fitted),
                                       io->method ? io->method : "fast", ir->recording,
                                       s->r->all, mark, batch, 1 /* timeless */};
    gls_status st = gls_pipeline_invert_write_tables(ir->result, &out, NULL, diag);
    /* The figures, kept for the report to draw again as vectors. */
    if (st == GLS_OK)
        st = gls_pipeline_invert_figures(ir->result, &out, s->figures, diag);
    if (st == GLS_OK)
        st = gls_pipeline_invert_save_figures(s->figures, &out, diag);
    return st;
}

static gls_status invert_stage(run_state *s)
{
    const gls_pipeline_input *in = &s->o->input;
    gls_pipeline_invert_options io = s->o->invert;
    io.source = traj_source(s);
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_invert_run_result ir;
    memset(&ir, 0, sizeof ir);
    gls_pipeline_event e = {0};
    e.invert = &ir;
    const size_t from = gls_warning_list_count(s->r->all);
    gls_status st = GLS_OK;
    if (in->side && *in->side && strcmp(in->side, "both") != 0 &&
        gls_invert_side_parse(in->side, &io.side) != GLS_OK) {
        gls_diag_set(&diag, "side '%s': give left, right, mean or both", in->side);
        st = GLS_EINVAL;
    }
    if (st == GLS_OK && !gls_plot_available()) {
        gls_diag_set(&diag, "figures need cairo, and this glissando was built without it");
        st = GLS_EUNSUPPORTED;
    }
    /* The stage's own batch, ended (its files renamed) before the next
     * stage reads them: its figures' folder goes again, where empty, if
     * the process is interrupted meanwhile. */
    gls_output_batch *batch = st == GLS_OK ? gls_output_batch_new() : NULL;
    if (st == GLS_OK && !batch) {
        gls_diag_set(&diag, "out of memory");
        st = GLS_ENOMEM;
    }
    if (st == GLS_OK)
        st = gls_plot_prepare_dir(s->figures_dir, batch, &diag);
    if (st == GLS_OK)
        st = gls_pipeline_invert_run(s->traj, &io, &ir, s->r->all, &diag);
    if (st == GLS_OK && s->o->on_fit)
        s->o->on_fit(s->o->ctx, ir.result, s->r->all);
    if (st == GLS_OK && (st = invert_write(s, &ir, from, batch, &diag)) != GLS_OK)
        /* said only of outputs written */
        gls_warning_list_truncate(s->r->all, ir.post_fit);
    gls_diag end;
    gls_diag_clear(&end);
    if (gls_output_batch_end(batch, 1, &end) != GLS_OK && st == GLS_OK) {
        diag = end;
        st = GLS_EIO;
    }
    st = told(s, &e, GLS_PIPELINE_STAGE_INVERT, st, &diag, s->traj, from);
    gls_pipeline_invert_clear(&ir);
    return st;
}

static gls_status measure_stage(run_state *s)
{
    gls_pipeline_measure_options mo = gls_pipeline_measure_default_options();
    mo.source = traj_source(s);
    gls_diag diag;
    gls_diag_clear(&diag);
    const size_t from = gls_warning_list_count(s->r->all);
    const gls_status st =
        gls_pipeline_measure(s->traj, &mo, s->measures, s->measures_json, s->r->all, &diag);
    gls_pipeline_event e = {0};
    return told(s, &e, GLS_PIPELINE_STAGE_MEASURE, st, &diag, s->traj, from);
}

static gls_status report_stage(run_state *s)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    const size_t from = gls_warning_list_count(s->r->all);
    const gls_status st = gls_pipeline_report_write(s->o->dir, &s->o->input, s->abs,
                                                    s->traj, s->r->warnings, s->figures,
                                                    GLS_PIPELINE_INVERT_FIGURES, s->report,
                                                    &diag);
    gls_pipeline_event e = {0};
    return told(s, &e, GLS_PIPELINE_STAGE_REPORT, st, &diag, s->traj, from);
}

/* The input's own stage: found, and what it carries of its own. */
static gls_status input_stage(run_state *s)
{
    const gls_pipeline_input *in = &s->o->input;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st = GLS_OK;
    if (s->o->input_path) {
        snprintf(s->abs, sizeof s->abs, "%s", s->o->input_path);
    } else if (gls_pipeline_resolve_input(in->input, s->abs, sizeof s->abs) != 0) {
        gls_diag_set(&diag, "%s: %s", in->input, strerror(errno));
        st = GLS_EIO;
    }
    if (st == GLS_OK && in->kind == GLS_PIPELINE_TRAJECTORY &&
        (in->fps > 0.0 || in->mm_per_px > 0.0 || in->swap || (in->masks && *in->masks)))
        st = gls_warning_list_add(s->r->all, GLS_WARNING_TRAJECTORY_OWN, NAN, NAN, in->input);
    gls_pipeline_event e = {0};
    return told(s, &e, GLS_PIPELINE_STAGE_INPUT, st, &diag, in->input, 0);
}

/* The folder's file names. */
static void name_folder(run_state *s)
{
    const char *dir = s->o->dir;
    if (s->o->input.kind == GLS_PIPELINE_TRAJECTORY)
        snprintf(s->traj, sizeof s->traj, "%s", s->abs);
    else
        in_folder(s->traj, sizeof s->traj, dir, "traj.csv");
    in_folder(s->params, sizeof s->params, dir, "params.csv");
    in_folder(s->fit, sizeof s->fit, dir, "fit.csv");
    in_folder(s->summary, sizeof s->summary, dir, "invert.json");
    in_folder(s->figures_dir, sizeof s->figures_dir, dir, "figures");
    in_folder(s->measures, sizeof s->measures, dir, "measures.csv");
    in_folder(s->measures_json, sizeof s->measures_json, dir, "measures.json");
    in_folder(s->kymogram, sizeof s->kymogram, dir, "kymogram.png");
    in_folder(s->pvg, sizeof s->pvg, dir, "pvg.csv");
    in_folder(s->pvg_plot, sizeof s->pvg_plot, dir, "pvg.png");
    in_folder(s->report, sizeof s->report, dir,
              s->o->report && *s->o->report ? s->o->report : "report.pdf");
}

gls_status gls_pipeline_run(const gls_pipeline_options *o, gls_pipeline_result *r)
{
    if (!r)
        return GLS_EINVAL;
    memset(r, 0, sizeof *r);
    if (!o || !o->input.input)
        return GLS_EINVAL;
    if (gls__pipeline_options_own(o->struct_size, sizeof *o, "pipeline options",
                                  "gls_pipeline_default_options", &r->diag) != GLS_OK)
        return r->status = GLS_EINVAL;
    run_state *s = calloc(1, sizeof *s); /* its names are large */
    r->all = gls_warning_list_alloc();
    if (!s || !r->all) {
        free(s);
        gls_diag_set(&r->diag, "out of memory");
        return r->status = GLS_ENOMEM;
    }
    s->o = o;
    s->r = r;
    gls_status st = input_stage(s);
    if (st == GLS_OK) {
        name_folder(s);
        snprintf(r->trajectory, sizeof r->trajectory, "%s", s->traj);
        if (o->input.kind == GLS_PIPELINE_CONTOURS)
            st = import_stage(s);
        else if (o->input.kind == GLS_PIPELINE_VIDEO)
            st = extract_stage(s);
    }
    if (st == GLS_OK)
        st = invert_stage(s);
    if (st == GLS_OK)
        st = measure_stage(s);
    /* Every stage's warnings and notes, as the report and the status
     * carry them (also of a failed run). */
    r->warnings = run_warnings(r->all, o->dir, o->input.input);
    if (!r->warnings && st == GLS_OK) {
        gls_diag_set(&r->diag, "out of memory");
        st = GLS_ENOMEM;
        fail(s, GLS_PIPELINE_STAGE_REPORT, st, NULL);
    }
    if (st == GLS_OK)
        st = report_stage(s);
    if (st != GLS_OK && s->figures_dir[0])
        (void)rmdir(s->figures_dir); /* a failed recording's, where left empty */
    for (size_t i = 0; i < GLS_PIPELINE_INVERT_FIGURES; i++)
        gls_figure_free(s->figures[i]);
    free(s);
    return st;
}
