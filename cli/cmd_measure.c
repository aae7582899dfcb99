/* glissando measure: glottal-area-waveform measures per cycle (CSV) and
 * their medians (JSON) of an extract, simulate or invert --fit output. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/columns.h"
#include "glissando/measures.h"
#include "glissando/output.h"
#include "glissando/table.h"
#include "glissando/traj.h"

typedef struct {
    const char *input, *output, *summary, *column;
    double level, fmin_hz, fmax_hz;
} measure_args;

static const char measure_usage[] =
    "usage: glissando measure TRAJ -o MEASURES.csv [--summary M.json] "
    "[options]\n";

static const char measure_description[] =
    "Measures the glottal area waveform cycle by cycle: f0, open, closing,\n"
    "speed, rate and asymmetry quotients, speed index, amplitude symmetry and\n"
    "phase asymmetry of the left and right folds, glottal gap index, jitter\n"
    "and shimmer. TRAJ is an extract output (glottal_area_mm2 or _px2; the\n"
    "sides as partial areas left_area_*/right_area_* or glottal_area_left_*/\n"
    "glottal_area_right_*, else as edges left_mm/right_mm or left_px/\n"
    "right_px), a simulate output (the same names) or an invert --fit output\n"
    "(model_mm; no sides). Without an area column (import-contours' output)\n"
    "the waveform is the glottal width, left_mm + right_mm.\n";

/* The area columns and side pairs looked for, in order, unless --column
 * names one: the library's (gls_measures_area_column,
 * gls_measures_side_column). */
enum { MAX_COLS = 64 };

static int parse_args(int argc, char **argv, measure_args *a)
{
    const gls_measures_options d = gls_measures_default_options();
    memset(a, 0, sizeof *a);
    a->level = d.level;
    a->fmin_hz = d.signal.fmin_hz;
    a->fmax_hz = d.signal.fmax_hz;
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &a->output, "F",
         "cycles CSV: cycle,t_start_s,t_end_s,f0_hz,open_quotient,... "
         "('nan' where a measure is not defined)"), .alias = "-o"},
        {CLI_OPTION("--summary", CLI_OPT_STRING, &a->summary, "F",
         "JSON: the median of each measure under its name, and the "
         "recording's jitter, shimmer and f0 statistics under 'recording'")},
        {CLI_OPTION("--column", CLI_OPT_STRING, &a->column, "NAME",
         "the area waveform's column (default: the first of "
         "glottal_area_mm2, glottal_area_px2, model_mm)")},
        {CLI_OPTION("--level", CLI_OPT_DOUBLE, &a->level, "F",
         "open/closed threshold, fraction of each cycle's range above its "
         "trough, in [0, 0.5) (default 0.05)")},
        {CLI_OPTION("--fmin", CLI_OPT_DOUBLE, &a->fmin_hz, "HZ",
         "lowest f0 looked for (default 80)")},
        {CLI_OPTION("--fmax", CLI_OPT_DOUBLE, &a->fmax_hz, "HZ",
         "highest f0 (default 1000)")},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {
        "measure", measure_usage, measure_description, options,
        "Definitions and their sources: docs/measures.md.\n", 1, "input"};
    const int rc = cli_parse(&spec, argc, argv, &a->input, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    if (!a->input) {
        cli_error("measure: no input; give a trajectory CSV");
        return CLI_USAGE;
    }
    if (!a->output) {
        cli_error("measure: no output file; give -o MEASURES.csv");
        return CLI_USAGE;
    }
    if (!(a->level >= 0.0 && a->level < 0.5)) {
        cli_error("--level %g must be in [0, 0.5)", a->level);
        return CLI_USAGE;
    }
    if (gls_output_same_file(a->input, a->output) ||
        (a->summary && gls_output_same_file(a->input, a->summary))) {
        cli_error("measure: an output is the input %s; choose another name",
                  a->input);
        return CLI_USAGE;
    }
    if (a->summary && (strcmp(a->summary, a->output) == 0 ||
                       gls_output_same_file(a->summary, a->output))) {
        cli_error("measure: --summary and -o name the same file %s",
                  a->output);
        return CLI_USAGE;
    }
    return CLI_CONTINUE;
}

/* The signals taken from the table. */
typedef struct {
    size_t n;
    double fs_hz, t0_s;
    double *area, *left, *right; /* left/right NULL if absent */
    const char *area_name, *left_name, *right_name;
    char width_name[64];     /* "left_mm+right_mm" (the glottal width) */
} measure_input;

static void column(const gls_table *t, size_t c, double *out)
{
    for (size_t k = 0; k < t->rows; k++)
        out[k] = t->data[k * t->cols + c];
}

static int read_input(const measure_args *a, measure_input *in)
{
    size_t narea = 0, nside = 0;
    while (gls_measures_area_column(narea))
        narea++;
    while (gls_measures_side_column(nside, 0))
        nside++;
    /* time_s, the areas, the sides, --column. */
    const size_t ncols = 1 + narea + 2 * nside + 1;
    const char *names[MAX_COLS];
    int req[MAX_COLS];
    if (ncols > MAX_COLS) {
        cli_error("measure: %zu columns to look for, more than %d", ncols,
                  (int)MAX_COLS);
        return CLI_DATA;
    }
    size_t c = 0;
    names[c++] = gls_column_name(GLS_COLUMN_TIME_S);
    for (size_t i = 0; i < narea; i++)
        names[c++] = gls_measures_area_column(i);
    for (size_t i = 0; i < nside; i++) {
        names[c++] = gls_measures_side_column(i, 0);
        names[c++] = gls_measures_side_column(i, 1);
    }
    if (a->column)
        names[c++] = a->column;
    for (size_t i = 0; i < ncols; i++)
        req[i] = GLS_COL_OPTIONAL_NAN;
    req[0] = GLS_COL_REQUIRED;
    if (a->column)
        req[ncols - 1] = GLS_COL_REQUIRED;
    gls_table *t = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st = gls_table_read_known(a->input, names, req, c,
                                         gls_traj_known_columns, &t, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return cli_exit_for(st);
    }
    memset(in, 0, sizeof *in);
    size_t ca = a->column ? ncols - 1 : 0;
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
    if ((!ca && !width) || n < 3 || !(time[(n - 1) * t->cols] > time[0])) {
        cli_error("measure: %s: %s", a->input,
                  !ca && !width ? "no area column (glottal_area_mm2, "
                        "glottal_area_px2, model_mm) nor edges (left_mm, "
                        "right_mm); give --column"
                      : "fewer than 3 rows or time_s not increasing");
        gls_table_free(t);
        return CLI_DATA;
    }
    in->n = n;
    in->t0_s = time[0];
    in->fs_hz = (double)(n - 1) / (time[(n - 1) * t->cols] - time[0]);
    if (width) /* the glottal width: left + right */
        snprintf(in->width_name, sizeof in->width_name, "%s+%s", names[cs],
                 names[cs + 1]);
    in->area_name = a->column ? a->column : width ? in->width_name : names[ca];
    in->area = malloc(n * sizeof(double));
    if (cs) {
        in->left = malloc(n * sizeof(double));
        in->right = malloc(n * sizeof(double));
    }
    if (!in->area || (cs && (!in->left || !in->right))) {
        cli_error("measure: out of memory for %zu samples", n);
        gls_table_free(t);
        return CLI_DATA;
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
    return CLI_OK;
}

static gls_status write_csv(FILE *fp, const measure_args *a,
                            const measure_input *in,
                            const gls_measures_result *r)
{
    const gls_measures_csv_info info = {a->input, in->area_name, in->left_name,
                                        in->right_name, in->fs_hz, a->level,
                                        in->t0_s};
    return gls_measures_write(fp, r, &info);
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

static char *summary_text(const measure_args *a, const measure_input *in,
                          const gls_measures_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON *rec = cJSON_CreateObject();
    if (!j || !rec) {
        cJSON_Delete(j);
        cJSON_Delete(rec);
        return NULL;
    }
    cJSON_AddStringToObject(j, "source", a->input);
    cJSON_AddStringToObject(j, "area_column", in->area_name);
    cJSON_AddNumberToObject(j, "fs_hz", in->fs_hz);
    cJSON_AddNumberToObject(j, "level", a->level);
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

/* Writes text (or the CSV when text is NULL) to path atomically. */
static int write_file(const char *path, const char *text,
                      const measure_args *a, const measure_input *in,
                      const gls_measures_result *r)
{
    gls_output o;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (gls_output_open(&o, path, &diag) != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, NULL);
        return CLI_DATA;
    }
    if (text)
        fprintf(o.fp, "%s\n", text);
    else if (write_csv(o.fp, a, in, r) != GLS_OK) {
        gls_output_abort(&o);
        cli_error("measure: cannot write %s", path);
        return CLI_DATA;
    }
    if (gls_output_commit(&o, &diag) != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, NULL);
        return CLI_DATA;
    }
    return CLI_OK;
}

int cmd_measure(int argc, char **argv)
{
    measure_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc != CLI_CONTINUE)
        return rc;
    measure_input in;
    memset(&in, 0, sizeof in);
    rc = read_input(&a, &in);
    gls_measures_result *r = NULL;
    if (rc == CLI_OK) {
        gls_measures_options o = gls_measures_default_options();
        o.level = a.level;
        o.signal.fmin_hz = a.fmin_hz;
        o.signal.fmax_hz = a.fmax_hz;
        gls_diag diag;
        gls_diag_clear(&diag);
        const gls_status st = gls_measures_compute(
            in.area, in.left, in.right, in.n, in.fs_hz, &o, &r, &diag);
        if (st != GLS_OK) {
            cli_error("measure: %s: %s", a.input,
                      diag.message[0] ? diag.message : gls_strerror(st));
            rc = cli_exit_for(st);
        } else if (r->n == 0) {
            cli_error("measure: %s: no glottal cycle found in %s (f0 %g to "
                      "%g Hz)", a.input, in.area_name, a.fmin_hz, a.fmax_hz);
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK) {
        char note[400];
        jitter_note(r, note, sizeof note);
        if (note[0])
            cli_warn(GLS_WARNING_JITTER, a.input, note);
        rc = write_file(a.output, NULL, &a, &in, r);
    }
    if (rc == CLI_OK && a.summary) {
        char *text = summary_text(&a, &in, r);
        if (!text) {
            cli_error("measure: out of memory for the summary");
            rc = CLI_DATA;
        } else {
            rc = write_file(a.summary, text, &a, &in, r);
        }
        free(text);
    }
    gls_measures_free(r);
    free(in.area);
    free(in.left);
    free(in.right);
    return rc;
}
