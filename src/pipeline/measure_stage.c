/* The measure stage: a trajectory file's glottal area waveform, cycle by
 * cycle, to the cycles CSV and the medians' JSON (see
 * glissando/pipeline.h). What `glissando measure` and the report's
 * pipeline run. */
#include "glissando/pipeline.h"

#include "pipeline/pipeline_impl.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/measures.h"
#include "glissando/output.h"
#include "glissando/table.h"

gls_pipeline_measure_options gls_pipeline_measure_default_options(void)
{
    const gls_measures_options d = gls_measures_default_options();
    gls_pipeline_measure_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.column = NULL;
    o.level = d.level;
    o.fmin_hz = d.signal.fmin_hz;
    o.fmax_hz = d.signal.fmax_hz;
    return o;
}

/* The signals taken from the table. */
typedef struct {
    size_t n;
    double fs_hz, t0_s;
    double *area, *left, *right; /* left/right NULL if absent */
    const char *area_name, *left_name, *right_name;
    char width_name[64];     /* "left_mm+right_mm" (the glottal width) */
    char column[256];        /* the options' column, kept */
} measure_input;

/* The area columns and side pairs looked for, in order, unless the
 * options name one: the library's (gls_measures_area_column,
 * gls_measures_side_column). */
enum { MAX_COLS = 64 };

static void column(const gls_table *t, size_t c, double *out)
{
    for (size_t k = 0; k < t->rows; k++)
        out[k] = t->data[k * t->cols + c];
}

static void input_free(measure_input *in)
{
    free(in->area);
    free(in->left);
    free(in->right);
}

static gls_status read_input(const char *input, const gls_pipeline_measure_options *o,
                             measure_input *in, gls_diag *diag)
{
    size_t narea = 0, nside = 0;
    while (gls_measures_area_column(narea))
        narea++;
    while (gls_measures_side_column(nside, 0))
        nside++;
    /* time_s, the areas, the sides, the options' column. */
    const size_t ncols = 1 + narea + 2 * nside + 1;
    const char *names[MAX_COLS];
    int req[MAX_COLS];
    if (ncols > MAX_COLS) {
        gls_diag_set(diag, "%zu columns to look for, more than %d", ncols, (int)MAX_COLS);
        return GLS_ERANGE;
    }
    if (o->column)
        snprintf(in->column, sizeof in->column, "%s", o->column);
    size_t c = 0;
    names[c++] = gls_column_name(GLS_COLUMN_TIME_S);
    for (size_t i = 0; i < narea; i++)
        names[c++] = gls_measures_area_column(i);
    for (size_t i = 0; i < nside; i++) {
        names[c++] = gls_measures_side_column(i, 0);
        names[c++] = gls_measures_side_column(i, 1);
    }
    if (o->column)
        names[c++] = in->column;
    for (size_t i = 0; i < ncols; i++)
        req[i] = GLS_COL_OPTIONAL_NAN;
    req[0] = GLS_COL_REQUIRED;
    if (o->column)
        req[ncols - 1] = GLS_COL_REQUIRED;
    gls_table *t = NULL;
    gls_status st = gls_table_read_known(input, names, req, c, gls_traj_known_columns,
                                         &t, diag);
    if (st != GLS_OK)
        return st;
    size_t ca = o->column ? ncols - 1 : 0;
    for (size_t i = 0; !ca && i < narea; i++)
        if (t->present[1 + i])
            ca = 1 + i;
    const double *time = t->data;
    const size_t n = t->rows;
    size_t cs = 0;
    for (size_t i = 0; !cs && i < nside; i++)
        if (t->present[1 + narea + 2 * i] && t->present[2 + narea + 2 * i])
            cs = 1 + narea + 2 * i;
    /* Without an area (import-contours' trajectories), the glottal width
     * at the medial third, left + right edge distance, is the waveform:
     * every quotient is a ratio of times (docs/measures.md). */
    const int width = !ca && cs && gls_measures_side_pair_is_edges((cs - 1 - narea) / 2);
    if (!ca && !width) {
        gls_diag_set(diag, "no area column (glottal_area_mm2, glottal_area_px2, "
                     "model_mm) nor edges (left_mm, right_mm)");
        gls_table_free(t);
        return GLS_EFORMAT;
    }
    if (n < 3 || !(time[(n - 1) * t->cols] > time[0])) {
        gls_diag_set(diag, "fewer than 3 rows or time_s not increasing");
        gls_table_free(t);
        return GLS_ENODATA;
    }
    in->n = n;
    in->t0_s = time[0];
    in->fs_hz = (double)(n - 1) / (time[(n - 1) * t->cols] - time[0]);
    if (width) /* the glottal width: left + right */
        snprintf(in->width_name, sizeof in->width_name, "%s+%s", names[cs],
                 names[cs + 1]);
    in->area_name = o->column ? in->column : width ? in->width_name : names[ca];
    in->area = malloc(n * sizeof(double));
    if (cs) {
        in->left = malloc(n * sizeof(double));
        in->right = malloc(n * sizeof(double));
    }
    if (!in->area || (cs && (!in->left || !in->right))) {
        gls_diag_set(diag, "out of memory for %zu samples", n);
        gls_table_free(t);
        return GLS_ENOMEM;
    }
    if (width)
        for (size_t k = 0; k < n; k++)
            in->area[k] = t->data[k * t->cols + cs] + t->data[k * t->cols + cs + 1];
    else
        column(t, ca, in->area);
    if (cs) {
        column(t, cs, in->left);
        column(t, cs + 1, in->right);
        in->left_name = names[cs];
        in->right_name = names[cs + 1];
    }
    gls_table_free(t);
    return GLS_OK;
}

static void add_number(cJSON *j, const char *key, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(j, key, v);
    else
        cJSON_AddNullToObject(j, key);
}

/* Jitter's clinical norms (about 1 %) are for sustained vowels whose
 * periods span many samples: a trend's share above this (percent), or
 * fewer samples per period than this, is said. */
#define JITTER_TREND_NOTE 0.3
#define JITTER_SAMPLES_NOTE 20.0

/* What inflates r's jitter into note (empty where nothing does). */
static void jitter_note(const gls_measures_result *r, char *note, size_t cap)
{
    note[0] = '\0';
    const int trend = r->jitter_trend_percent >= JITTER_TREND_NOTE;
    const int coarse = r->samples_per_cycle < JITTER_SAMPLES_NOTE;
    if (!(r->jitter_percent > 0.0) || (!trend && !coarse))
        return;
    size_t n = (size_t)snprintf(note, cap, "jitter %.2f %% is not the voice's alone:",
                                r->jitter_percent);
    if (trend && n < cap)
        n += (size_t)snprintf(note + n, cap - n, " the f0 trend (a glide) alone gives %.2f %%, "
                              "and about the trend it is %.2f %%;", r->jitter_trend_percent,
                              r->jitter_detrended_percent);
    if (coarse && n < cap)
        n += (size_t)snprintf(note + n, cap - n, " at %.0f samples per period one sample "
                              "is %.0f %% of it;", r->samples_per_cycle,
                              100.0 / r->samples_per_cycle);
    if (n < cap)
        snprintf(note + n, cap - n, " clinical norms (about 1 %%) are for sustained "
                 "vowels at %.0f or more samples per period", JITTER_SAMPLES_NOTE);
}

static char *summary_text(const char *input, double level, const measure_input *in,
                          const gls_measures_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON *rec = cJSON_CreateObject();
    if (!j || !rec) {
        cJSON_Delete(j);
        cJSON_Delete(rec);
        return NULL;
    }
    cJSON_AddStringToObject(j, "source", input);
    cJSON_AddStringToObject(j, "area_column", in->area_name);
    cJSON_AddNumberToObject(j, "fs_hz", in->fs_hz);
    cJSON_AddNumberToObject(j, "level", level);
    cJSON_AddNumberToObject(j, "cycles", (double)r->n);
    for (size_t m = 0; m < GLS_MEASURE_COUNT; m++)
        add_number(j, gls_measures_name((gls_measure)m), r->median[m]);
    add_number(rec, gls_measures_name(GLS_MEASURE_JITTER_PERCENT), r->jitter_percent);
    add_number(rec, "jitter_trend_percent", r->jitter_trend_percent);
    add_number(rec, "jitter_detrended_percent", r->jitter_detrended_percent);
    add_number(rec, "samples_per_cycle", r->samples_per_cycle);
    char note[400];
    jitter_note(r, note, sizeof note);
    if (note[0])
        cJSON_AddStringToObject(rec, "jitter_note", note);
    add_number(rec, gls_measures_name(GLS_MEASURE_SHIMMER_PERCENT), r->shimmer_percent);
    add_number(rec, "f0_mean_hz", r->f0_mean_hz);
    add_number(rec, "f0_sd_hz", r->f0_sd_hz);
    add_number(rec, "f0_min_hz", r->f0_min_hz);
    add_number(rec, "f0_max_hz", r->f0_max_hz);
    cJSON_AddItemToObject(j, "recording", rec);
    char *text = cJSON_Print(j);
    cJSON_Delete(j);
    return text;
}

/* Writes text (or the CSV when text is NULL) to path atomically, as an
 * output of batch (NULL: none). */
static gls_status write_file(const char *path, const char *text, const char *input,
                             double level, const measure_input *in,
                             const gls_measures_result *r, gls_output_batch *batch,
                             gls_diag *diag)
{
    gls_output out;
    gls_status st = gls_output_open_in(&out, batch, path, diag);
    if (st != GLS_OK)
        return st;
    if (text) {
        fprintf(out.fp, "%s\n", text);
    } else {
        const gls_measures_csv_info info = {input, in->area_name, in->left_name,
                                            in->right_name, in->fs_hz, level, in->t0_s};
        if (gls_measures_write(out.fp, r, &info) != GLS_OK) {
            gls_output_abort(&out);
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "cannot write the cycles");
            return GLS_EIO;
        }
    }
    return gls_output_commit(&out, diag);
}

gls_status gls_pipeline_measure(const char *input, const gls_pipeline_measure_options *o,
                                const char *csv, const char *summary,
                                gls_warning_list *warnings, gls_diag *diag)
{
    if (!input || !o || !csv)
        return GLS_EINVAL;
    const gls_status own = gls__pipeline_options_own(o->struct_size, sizeof *o, "measure options",
                                                     "gls_pipeline_measure_default_options", diag);
    if (own != GLS_OK)
        return own;
    if (!(o->level >= 0.0 && o->level < 0.5)) {
        gls_diag_set(diag, "the open/closed level %g is outside [0, 0.5)", o->level);
        return GLS_ERANGE;
    }
    const char *source = o->source ? o->source : input;
    measure_input in;
    memset(&in, 0, sizeof in);
    gls_status st = read_input(input, o, &in, diag);
    gls_measures_result *r = NULL;
    if (st == GLS_OK) {
        gls_measures_options mo = gls_measures_default_options();
        mo.level = o->level;
        mo.signal.fmin_hz = o->fmin_hz;
        mo.signal.fmax_hz = o->fmax_hz;
        st = gls_measures_compute(in.area, in.left, in.right, in.n, in.fs_hz, &mo, &r,
                                  diag);
        if (st != GLS_OK && diag && !diag->message[0])
            gls_diag_set(diag, "%s", gls_strerror(st));
        if (st == GLS_OK && r->n == 0) {
            gls_diag_set(diag, "no glottal cycle found in %s (f0 %g to %g Hz)",
                         in.area_name, o->fmin_hz, o->fmax_hz);
            st = GLS_ENODATA;
        }
    }
    if (st == GLS_OK) {
        char note[400];
        jitter_note(r, note, sizeof note);
        if (note[0] && warnings)
            st = gls_warning_list_add(warnings, GLS_WARNING_JITTER, NAN, NAN, source, note);
        if (st == GLS_OK)
            st = write_file(csv, NULL, source, o->level, &in, r, o->batch, diag);
    }
    if (st == GLS_OK && summary) {
        char *text = summary_text(source, o->level, &in, r);
        if (!text) {
            gls_diag_set(diag, "out of memory for the summary");
            st = GLS_ENOMEM;
        } else {
            st = write_file(summary, text, source, o->level, &in, r, o->batch, diag);
        }
        free(text);
    }
    gls_measures_free(r);
    input_free(&in);
    return st;
}
