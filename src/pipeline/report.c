/* The report of one recording: a multi-page A4 PDF from the files of its
 * folder, with two figures of its own drawn first (see
 * glissando/pipeline.h). */
#define _POSIX_C_SOURCE 200809L
#include "glissando/pipeline.h"

#include "pipeline/pipeline_impl.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "common/read_text.h"
#include "glissando/columns.h"
#include "glissando/doc.h"
#include "glissando/measures.h"
#include "glissando/params.h"
#include "glissando/plot_record.h"
#include "glissando/table.h"
#include "pipeline/ps_words.h"

/* The column names of ids (GLS_COLUMN_*). */
static void column_names(const int *ids, size_t n, const char **names)
{
    for (size_t i = 0; i < n; i++)
        names[i] = gls_column_name((gls_column_id)ids[i]);
}

static cJSON *read_json(const char *path)
{
    char *text = gls__read_text(path);
    if (!text)
        return NULL;
    cJSON *j = cJSON_Parse(text);
    free(text);
    return j;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* The trajectory's columns the report draws. */
enum { T_TIME, T_AREA_MM, T_AREA_PX, T_LA_MM, T_RA_MM, T_LA_PX, T_RA_PX,
       T_L_MM, T_R_MM, T_COLS };
static const int traj_ids[T_COLS] = {
    GLS_COLUMN_TIME_S, GLS_COLUMN_GLOTTAL_AREA_MM2, GLS_COLUMN_GLOTTAL_AREA_PX2,
    GLS_COLUMN_LEFT_AREA_MM2, GLS_COLUMN_RIGHT_AREA_MM2, GLS_COLUMN_LEFT_AREA_PX2,
    GLS_COLUMN_RIGHT_AREA_PX2, GLS_COLUMN_LEFT_MM, GLS_COLUMN_RIGHT_MM};

static double *column_of(const gls_table *t, size_t c)
{
    if (!t->present[c])
        return NULL;
    double *v = malloc(t->rows * sizeof *v);
    if (v)
        for (size_t k = 0; k < t->rows; k++)
            v[k] = t->data[k * t->cols + c];
    return v;
}

/* figures/area.*: the area, or the glottal width where there is none. */
static gls_status area_figure(const char *dir, const gls_table *t, gls_figure **keep,
                              gls_diag *diag)
{
    const int mm = t->present[T_AREA_MM] || !t->present[T_AREA_PX];
    double *time = column_of(t, T_TIME);
    double *area = column_of(t, mm ? T_AREA_MM : T_AREA_PX);
    double *left = column_of(t, mm ? T_LA_MM : T_LA_PX);
    double *right = column_of(t, mm ? T_RA_MM : T_RA_PX);
    const char *unit = mm ? "mm\xC2\xB2" : "px\xC2\xB2";
    const char *caption = NULL;
    if (!area && t->present[T_L_MM] && t->present[T_R_MM]) {
        area = column_of(t, T_L_MM);
        double *r = column_of(t, T_R_MM);
        if (area && r)
            for (size_t k = 0; k < t->rows; k++)
                area[k] += r[k];
        free(r);
        unit = "mm";
        caption = "No area in the recording: the glottal width at the medial "
                  "third (left + right edge distance) stands for it";
    }
    gls_status st = GLS_ENODATA;
    if (time && area) {
        const gls_plot_area_data d = {t->rows, time, area, left, right, unit,
                                      0.0, caption ? "Glottal width" : NULL,
                                      caption};
        gls_figure *f = NULL;
        st = gls_plot_area(&d, &f, diag);
        char figs[4200];
        if (st == GLS_OK)
            st = gls_figure_save(f, gls__pipeline_in_dir(dir, "figures", figs, sizeof figs),
                                 GLS_PLOT_ALL_FORMATS, NULL, diag);
        if (st == GLS_OK)
            *keep = f; /* drawn again into the PDF */
        else
            gls_figure_free(f);
    }
    free(time);
    free(area);
    free(left);
    free(right);
    return st;
}

static double json_number(const cJSON *j, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Whether v (n) holds a finite value. */
static int any_finite(const double *v, size_t n)
{
    for (size_t k = 0; v && k < n; k++)
        if (isfinite(v[k]))
            return 1;
    return 0;
}

/* Why the frames of params.csv (t) do not resolve a change, into why
 * (cap); 0 when they do. A stationary fit has constant parameters; a
 * time-dependent fit whose analysis frames each hold as many whole cycles
 * as the recording (invert.json: whole_cycles, cycles_per_frame) has
 * frames that all see the same cycles. */
static int constant_fit(const char *dir, const gls_table *t, char *why, size_t cap)
{
    const char *kind = gls_table_meta(t, "fit_kind");
    if (t->rows == 1 || (kind && strcmp(kind, "stationary") == 0)) {
        snprintf(why, cap, "a stationary fit");
        return 1;
    }
    char path[4200];
    cJSON *inv = read_json(gls__pipeline_in_dir(dir, "invert.json", path, sizeof path));
    const double whole = json_number(inv, "whole_cycles"),
                 per_frame = json_number(inv, "cycles_per_frame");
    cJSON_Delete(inv);
    if (!(whole > 0.0 && per_frame >= whole))
        return 0;
    snprintf(why, cap, "each analysis frame holds all %.0f whole cycles of the recording",
             whole);
    return 1;
}

/* figures/tension.*: Q(t) of params.csv, with bands where the inversion
 * gives them (Q_lo/Q_hi, Q_right_lo/Q_right_hi, q_asym_lo/q_asym_hi), one
 * value across the recording's span (t0_s, t1_s) where the frames do not
 * resolve a change; *banded 1 where Q has an interval, *constant 1 where
 * drawn as one value. */
static gls_status tension_figure(const char *dir, double t0_s, double t1_s, int *banded,
                                 int *constant, gls_figure **keep, gls_diag *diag)
{
    enum { NCOL = 10 };
    static const int ids[NCOL] = {
        GLS_COLUMN_TIME_S, GLS_COLUMN_Q, GLS_COLUMN_Q_RIGHT, GLS_COLUMN_Q_LO,
        GLS_COLUMN_Q_HI, GLS_COLUMN_Q_RIGHT_LO, GLS_COLUMN_Q_RIGHT_HI,
        GLS_COLUMN_Q_ASYM, GLS_COLUMN_Q_ASYM_LO, GLS_COLUMN_Q_ASYM_HI};
    const char *names[NCOL];
    column_names(ids, NCOL, names);
    int req[NCOL];
    for (size_t i = 0; i < NCOL; i++)
        req[i] = i == 0 ? GLS_COL_REQUIRED : GLS_COL_OPTIONAL_NAN;
    gls_table *t = NULL;
    char path[4200];
    gls_status st = gls_table_read(gls__pipeline_in_dir(dir, "params.csv", path, sizeof path),
                                   names, req, NCOL, &t, diag);
    if (st != GLS_OK)
        return st;
    double *v[NCOL];
    for (size_t i = 0; i < NCOL; i++)
        v[i] = column_of(t, i);
    /* A band is drawn, and said to be, only where it has a finite end. */
    *banded = any_finite(v[3], t->rows) && any_finite(v[4], t->rows);
    char why[120];
    *constant = constant_fit(dir, t, why, sizeof why);
    gls_status out = GLS_ENODATA;
    if (v[0] && v[1]) {
        gls_plot_tension_data d = {
            t->rows, v[0], v[1], v[3], v[4], v[2], v[5], v[6], NULL, NULL,
            v[2] ? v[7] : NULL, v[8], v[9], *constant, t0_s, t1_s, why};
        gls_figure *f = NULL;
        out = gls_plot_tension(&d, &f, diag);
        if (out == GLS_OK)
            out = gls_figure_save(f, gls__pipeline_in_dir(dir, "figures", path, sizeof path),
                                  GLS_PLOT_ALL_FORMATS, NULL, diag);
        if (out == GLS_OK)
            *keep = f; /* drawn again into the PDF */
        else
            gls_figure_free(f);
    }
    for (size_t i = 0; i < NCOL; i++)
        free(v[i]);
    gls_table_free(t);
    return out;
}

/* A growing list of table cells (strings owned by the list). */
typedef struct {
    char *cell[256];
    size_t n;
} cells;

static void cell_add(cells *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void cell_add(cells *c, const char *fmt, ...)
{
    if (c->n >= sizeof c->cell / sizeof c->cell[0])
        return;
    char buf[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->cell[c->n] = malloc(strlen(buf) + 1);
    if (c->cell[c->n])
        strcpy(c->cell[c->n++], buf);
}

static void cells_free(cells *c)
{
    for (size_t i = 0; i < c->n; i++)
        free(c->cell[i]);
    c->n = 0;
}

static const char *meta_or(const gls_table *t, const char *key,
                           const char *fallback)
{
    const char *v = gls_table_meta(t, key);
    return v ? v : fallback;
}

static const char *json_string(const cJSON *j, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, key);
    return cJSON_IsString(v) ? v->valuestring : "?";
}

/* Ps on the scale it is on (ps_words.h), from params.csv, in one row:
 * in cm H2O with its interval where the absolute is known, else said not
 * to be, with Ps over its mean first; and what the scale rests on, its
 * first clause (the notes of the run give the rest where the scale is
 * only a prior). */
static void pressure_facts(const char *dir, cells *c)
{
    char path[4200];
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_params *p = NULL;
    if (gls_params_read(gls__pipeline_in_dir(dir, "params.csv", path, sizeof path), &p,
                        &diag) != GLS_OK)
        return;
    gls__ps_words w;
    gls__ps_words_of(p, &w);
    gls_params_free(p);
    char value[128], scale[600], on[sizeof w.rests_on + 32] = "";
    gls__ps_words_value(&w, value, sizeof value);
    gls__ps_words_scale(&w, scale, sizeof scale);
    if (!value[0])
        return;
    w.rests_on[strcspn(w.rests_on, ":")] = '\0';
    if (w.rests_on[0])
        snprintf(on, sizeof on, "; it rests on %s", w.rests_on);
    cell_add(c, "subglottal pressure Ps");
    char refits[96] = "";
    if (w.noise_refits > 0)
        snprintf(refits, sizeof refits, ", the noise's with the method's own error from %d "
                 "refits", w.noise_refits);
    if (gls__ps_words_known(&w))
        cell_add(c, "%s cm H\xE2\x82\x82O: the median over the frames (95 %% "
                 "interval%s); %s%s", value, refits, scale, on);
    else
        cell_add(c, "%s; on that scale only: %s cm H\xE2\x82\x82O%s", scale, value, on);
}

/* The facts of the recording, as key/value rows. */
static void recording_facts(const char *dir, cells *c, const gls_pipeline_input *in,
                            const char *date, const gls_table *t,
                            const cJSON *inv, const cJSON *meas)
{
    const double t0 = t->data[0], t1 = t->data[(t->rows - 1) * t->cols];
    cell_add(c, "item");
    cell_add(c, "value");
    cell_add(c, "file");
    cell_add(c, "%s (%s)", in->input, gls_pipeline_kind_name(in->kind));
    cell_add(c, "file changed");
    cell_add(c, "%s (the PDF's date)", *date ? date : "unknown");
    if (gls_table_meta(t, "video_codec")) {
        cell_add(c, "video");
        cell_add(c, "%s, %s, %s x %s px, %s frames", meta_or(t, "video_format", "?"),
                 meta_or(t, "video_codec", "?"), meta_or(t, "frame_width_px", "?"),
                 meta_or(t, "frame_height_px", "?"), meta_or(t, "frames", "?"));
    }
    cell_add(c, "duration");
    cell_add(c, "%.4f s, %zu samples", t1 - t0 + (t->rows > 1 ? (t1 - t0) / (double)(t->rows - 1) : 0.0),
             t->rows);
    cell_add(c, "frame rate");
    cell_add(c, "%s Hz (source: %s%s%s)", meta_or(t, "fs_hz", "?"),
             meta_or(t, "fps_source", gls_table_meta(t, "fs_hz") ? "stated in the file as fs_hz"
                                                                  : "the file's time_s column"),
             gls_table_meta(t, "fps_container") ? "; the container states " : "",
             meta_or(t, "fps_container", ""));
    cell_add(c, "calibration");
    cell_add(c, "%s mm per pixel (source: %s)", meta_or(t, "mm_per_px", "?"),
             meta_or(t, "mm_per_px_source", "not stated"));
    if (gls_table_meta(t, "segmentation")) {
        cell_add(c, "segmentation");
        cell_add(c, "%s", meta_or(t, "segmentation", "?"));
    }
    cell_add(c, "side convention");
    cell_add(c, "%s; fitted: %s", meta_or(t, "left_side", "not stated"),
             json_string(inv, "side"));
    if (gls_table_meta(t, "quality_contrast")) {
        cell_add(c, "extraction quality");
        cell_add(c, "contrast %s (gap %s of the folds' brightness), gap segmented "
                 "in a fraction %s of the frames, midline stability %s deg / "
                 "%s px, glottal length %s px, midline %s deg",
                 meta_or(t, "quality_contrast", "?"),
                 meta_or(t, "gap_to_tissue_brightness", "?"),
                 meta_or(t, "quality_segmented_fraction", "?"),
                 meta_or(t, "quality_midline_stability_deg", "?"),
                 meta_or(t, "quality_midline_stability_px", "?"),
                 meta_or(t, gls_column_name(GLS_COLUMN_GLOTTAL_LENGTH_PX), "?"),
                 meta_or(t, "midline_angle_deg", "?"));
    }
    cell_add(c, "model fit");
    const cJSON *conv = cJSON_GetObjectItemCaseSensitive(inv, "converged");
    const cJSON *verdict = cJSON_GetObjectItemCaseSensitive(inv, "fit_verdict");
    /* What not converged means: the passes did not settle, or the model
     * cannot reach the recording (the warnings below say how). */
    const char *fit = cJSON_IsTrue(conv) ? "converged"
                      : cJSON_IsString(verdict) && strcmp(verdict->valuestring, "beyond reach") == 0
                          ? "settled beyond the model's reach"
                          : "NOT converged (the passes still moved the parameters)";
    cell_add(c, "method %s, %s, correlation %.3f (left %.3f, right %.3f), "
             "%g of %g frames flagged", json_string(inv, "method"), fit,
             json_number(inv, "correlation"), json_number(inv, "correlation_left"),
             json_number(inv, "correlation_right"), json_number(inv, "frames_flagged"),
             json_number(inv, "frames"));
    if (isfinite(json_number(inv, "rest_opening_mm2"))) {
        const cJSON *fitted = cJSON_GetObjectItemCaseSensitive(inv, "rest_opening_fitted");
        const char *src = json_string(inv, "rest_opening_source");
        cell_add(c, "rest opening");
        cell_add(c, "%.4g mm\xC2\xB2 (rest half-width %.4g mm; %s)",
                 json_number(inv, "rest_opening_mm2"),
                 json_number(inv, "rest_half_width_mm"),
                 cJSON_IsTrue(fitted) || strcmp(src, "fitted") == 0 ? "fitted to the closed phase"
                 : strcmp(src, "standard") == 0 ? "the model's standard: the recording's closed "
                                                  "phase matches it, so it is not fitted"
                                                : "given, not fitted");
    }
    pressure_facts(dir, c);
    const cJSON *reach = cJSON_GetObjectItemCaseSensitive(inv, "model_reach_warning");
    if (cJSON_IsString(reach)) {
        cell_add(c, "model's reach");
        cell_add(c, "%s", reach->valuestring);
    }
    cell_add(c, "GAW measures");
    cell_add(c, "%g cycles of %s (level %g)", json_number(meas, "cycles"),
             json_string(meas, "area_column"), json_number(meas, "level"));
}

static void put_number(cells *c, double v)
{
    if (isfinite(v))
        cell_add(c, "%.4g", v);
    else
        cell_add(c, "-");
}

/* The GAW measures: median, minimum and maximum over the cycles. */
static gls_status measures_table(const char *dir, cells *c, const cJSON *meas,
                                 gls_diag *diag)
{
    char path[4200];
    const char *names[GLS_MEASURE_COUNT + 1];
    int req[GLS_MEASURE_COUNT + 1];
    names[0] = gls_column_name(GLS_COLUMN_CYCLE);
    req[0] = GLS_COL_REQUIRED;
    for (size_t m = 0; m < GLS_MEASURE_COUNT; m++) {
        names[m + 1] = gls_measures_name((gls_measure)m);
        req[m + 1] = GLS_COL_OPTIONAL_NAN;
    }
    gls_table *t = NULL;
    gls_status st = gls_table_read(gls__pipeline_in_dir(dir, "measures.csv", path, sizeof path),
                                   names, req, GLS_MEASURE_COUNT + 1, &t, diag);
    if (st != GLS_OK)
        return st;
    cell_add(c, "measure");
    cell_add(c, "median");
    cell_add(c, "min");
    cell_add(c, "max");
    for (size_t m = 0; m < GLS_MEASURE_COUNT; m++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t k = 0; k < t->rows; k++) {
            const double v = t->data[k * t->cols + m + 1];
            if (isfinite(v)) {
                lo = fmin(lo, v);
                hi = fmax(hi, v);
            }
        }
        cell_add(c, "%s", names[m + 1]);
        put_number(c, json_number(meas, names[m + 1]));
        put_number(c, lo);
        put_number(c, hi);
    }
    gls_table_free(t);
    return GLS_OK;
}

/* The measures of the whole recording, one sentence (not table rows:
 * page 1 holds the facts, the notes and the measures), and where the
 * per-cycle ones are. */
static void whole_measures(const cJSON *meas, char *buf, size_t cap)
{
    const cJSON *rec = cJSON_GetObjectItemCaseSensitive(meas, "recording");
    const char *const whole[] = {gls_measures_name(GLS_MEASURE_JITTER_PERCENT),
                                 gls_measures_name(GLS_MEASURE_SHIMMER_PERCENT),
                                 "f0_mean_hz", "f0_sd_hz", "f0_min_hz",
                                 "f0_max_hz"};
    size_t len = (size_t)snprintf(buf, cap, "The whole recording:");
    for (size_t i = 0; i < sizeof whole / sizeof whole[0] && len < cap; i++) {
        const double v = json_number(rec, whole[i]);
        len += (size_t)snprintf(buf + len, cap - len, isfinite(v) ? "%s %s %.4g" : "%s %s -",
                                i ? "," : "", whole[i], v);
    }
    if (len < cap)
        snprintf(buf + len, cap - len, ". Per cycle in measures.csv; definitions "
                 "and sources in docs/measures.md.");
}

/* The figures the report draws as vectors, by the name of their PNG in
 * the folder ("figures/fit.png"): those it was given, and its own. */
typedef struct {
    gls_figure *const *given;
    size_t ngiven;
    const gls_figure *own[2]; /* area, tension */
} vector_figures;

/* The figure of v whose PNG is name, or NULL. */
static const gls_figure *vector_of(const vector_figures *v, const char *name)
{
    char want[300];
    for (size_t i = 0; i < v->ngiven + 2; i++) {
        const gls_figure *f = i < v->ngiven ? v->given[i] : v->own[i - v->ngiven];
        if (!f)
            continue;
        snprintf(want, sizeof want, "figures/%s.png", gls_figure_name(f));
        if (strcmp(want, name) == 0)
            return f;
    }
    return NULL;
}

/* A figure with its caption: drawn as vectors where v has it, else the
 * image at name if its PNG is there (the kymogram, the phonovibrogram). */
static gls_status figure(const char *dir, gls_doc *d, const vector_figures *v,
                         const char *heading, const char *name, const char *caption,
                         gls_diag *diag)
{
    char buf[4200];
    const gls_figure *f = vector_of(v, name);
    const char *png = gls__pipeline_in_dir(dir, name, buf, sizeof buf);
    if (!f && !exists(png))
        return GLS_OK;
    gls_status st = heading ? gls_doc_heading(d, heading) : GLS_OK;
    if (st == GLS_OK)
        st = f ? gls_doc_figure(d, f, caption, diag) : gls_doc_image(d, png, caption, diag);
    return st;
}

static gls_status pages(const char *dir, gls_doc *d, const vector_figures *v,
                        const gls_pipeline_input *in,
                        const char *date, const gls_table *t,
                        const cJSON *inv, const cJSON *meas,
                        const char *warnings, int banded, int constant, gls_diag *diag)
{
    cells c = {{NULL}, 0};
    recording_facts(dir, &c, in, date, t, inv, meas);
    gls_status st = gls_doc_heading(d, "Recording");
    if (st == GLS_OK)
        st = gls_doc_table(d, c.n / 2, 2, (const char *const *)c.cell, 1);
    cells_free(&c);
    if (st == GLS_OK)
        st = gls_doc_heading(d, "Warnings and notes of the run");
    if (st == GLS_OK)
        st = gls_doc_paragraph(d, warnings && *warnings ? warnings : "none");
    if (st == GLS_OK)
        st = gls_doc_heading(d, "Glottal-area-waveform measures");
    if (st == GLS_OK)
        st = measures_table(dir, &c, meas, diag);
    if (st == GLS_OK)
        st = gls_doc_table(d, c.n / 4, 4, (const char *const *)c.cell, 1);
    cells_free(&c);
    char whole[512];
    whole_measures(meas, whole, sizeof whole);
    if (st == GLS_OK)
        st = gls_doc_paragraph(d, whole);
    if (st == GLS_OK)
        st = gls_doc_page_break(d);
    const char *q_caption =
        constant ? (banded ? "The frames do not resolve a change: Q drawn as one value "
                             "across the recording, dotted its 95 % interval."
                           : "The frames do not resolve a change: Q drawn as one value "
                             "across the recording; this fit gives no interval for Q.")
                 : (banded ? "Dotted: the inversion's 95 % interval."
                           : "This fit gives no interval for Q.");
    struct {
        const char *heading, *png, *caption;
    } const figs[] = {
        {"Kymogram", "kymogram.png", "Digital kymogram along the medial line, "
         "time to the right, the detected edges drawn."},
        {"Glottal area waveform", "figures/area.png", NULL},
        {"Phonovibrogram", "pvg.png", "Each fold's edge distance from the "
         "midline along the glottis over time: left fold above, right fold "
         "mirrored below (grey: not measured)."},
        {"Model fit", "figures/fit.png", NULL},
        {NULL, "figures/trajectories.png", NULL},
        {"Q(t)", "figures/tension.png", q_caption},
        {"f0", "figures/f0.png", NULL},
        {"m(t) and k(t)", "figures/mass_tension.png", NULL},
        {"Ps(t)", "figures/pressure.png", NULL},
    };
    for (size_t i = 0; st == GLS_OK && i < sizeof figs / sizeof figs[0]; i++)
        st = figure(dir, d, v, figs[i].heading, figs[i].png, figs[i].caption, diag);
    return st;
}

gls_status gls_pipeline_report_write(const char *dir, const gls_pipeline_input *in,
                                     const char *abs, const char *traj,
                                     const gls_warning_list *warnings,
                                     gls_figure *const *figures, size_t nfigures,
                                     const char *pdf, gls_diag *diag_out)
{
    if (!in || !in->input || !abs || !traj || !pdf)
        return GLS_EINVAL;
    /* One a line, as stderr said them. */
    char said[8192 + 1024];
    size_t len = 0;
    said[0] = '\0';
    for (size_t i = 0; i < gls_warning_list_count(warnings) && len < sizeof said; i++) {
        const gls_warning *w = gls_warning_list_get(warnings, i);
        const int k = snprintf(said + len, sizeof said - len, "%s: %s\n",
                               gls_warning_severity_name(w->severity), w->message);
        len += k > 0 ? (size_t)k : 0;
    }
    char date[32] = "";
    struct stat sb;
    if (stat(abs, &sb) == 0) {
        struct tm tm;
        gmtime_r(&sb.st_mtime, &tm);
        strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    }
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_figure *own[2] = {NULL, NULL}; /* the report's area and tension figures */
    int req[T_COLS];
    for (size_t i = 0; i < T_COLS; i++)
        req[i] = i == T_TIME ? GLS_COL_REQUIRED : GLS_COL_OPTIONAL_NAN;
    gls_table *t = NULL;
    const char *traj_names[T_COLS];
    column_names(traj_ids, T_COLS, traj_names);
    char path[4200];
    gls_status st = gls_table_read(traj, traj_names, req, T_COLS, &t, &diag);
    if (st == GLS_OK && t->rows < 2) {
        gls_diag_set(&diag, "%s: fewer than two samples", traj);
        st = GLS_ENODATA;
    }
    if (st == GLS_OK)
        st = area_figure(dir, t, &own[0], &diag);
    int banded = 0, constant = 0;
    if (st == GLS_OK) {
        /* The recording's span: a constant Q is drawn across it. */
        const double t0 = t->data[0], t1 = t->data[(t->rows - 1) * t->cols];
        st = tension_figure(dir, t0, t1 + (t1 - t0) / (double)(t->rows - 1), &banded,
                            &constant, &own[1], &diag);
    }
    cJSON *inv = st == GLS_OK
                     ? read_json(gls__pipeline_in_dir(dir, "invert.json", path, sizeof path))
                     : NULL;
    cJSON *meas = st == GLS_OK
                      ? read_json(gls__pipeline_in_dir(dir, "measures.json", path, sizeof path))
                      : NULL;
    if (st == GLS_OK && (!inv || !meas)) {
        gls_diag_set(&diag, "cannot read %s", inv ? "measures.json" : "invert.json");
        st = GLS_EIO;
    }
    gls_doc *d = NULL;
    char title[1200];
    const char *base = strrchr(in->input, '/');
    snprintf(title, sizeof title, "glissando report: %s", base ? base + 1 : in->input);
    if (st == GLS_OK) {
        gls_doc_options o = gls_doc_default_options();
        o.title = title;
        o.date = date[0] ? date : NULL;
        o.subject = "High-speed video of the vocal folds: extraction, glottal-"
                    "area-waveform measures, two-mass model inversion";
        st = gls_doc_open(&d, pdf, &o, &diag);
    }
    if (st == GLS_OK) {
        const vector_figures v = {figures, figures ? nfigures : 0, {own[0], own[1]}};
        st = pages(dir, d, &v, in, date, t, inv, meas, said, banded, constant, &diag);
    }
    if (st == GLS_OK) {
        st = gls_doc_close(d, &diag);
    } else {
        gls_doc_abort(d);
    }
    cJSON_Delete(inv);
    cJSON_Delete(meas);
    gls_table_free(t);
    gls_figure_free(own[0]);
    gls_figure_free(own[1]);
    if (st != GLS_OK && diag_out)
        *diag_out = diag;
    return st;
}
