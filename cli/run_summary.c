/* The batch's summary.csv and index.html (see run.h). Everything here is
 * read from the recordings' folders, so the two files are the same
 * whatever order the recordings were worked on. */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "glissando/model.h"
#include "glissando/output.h"
#include "glissando/params.h"
#include "pipeline/ps_words.h"
#include "run.h"

/* The summary's columns. */
static const char *const columns[] = {
    "name", "input", "kind", "status", "stage", "reason", "f0_min_hz",
    "f0_max_hz", "q_min", "q_max", "ps_mean_cmH2O", "ps_min_cmH2O",
    "ps_max_cmH2O", "rest_opening_mm2", "open_quotient",
    "amplitude_symmetry_index", "phase_asymmetry_index", "correlation",
    "warnings", "report", "ps_median_cmH2O", "ps_lo_cmH2O", "ps_hi_cmH2O",
    "ps_scale", "ps_absolute_known", "ps_rel_min", "ps_rel_max",
    "ps_scale_rests_on"};
/* Cells of the Ps columns after "report", and two of the page's own:
 * Ps as the page shows it (ps_words_value) and its scale in words. */
enum { C_PS_MEDIAN = 20, C_PS_LO, C_PS_HI, C_PS_SCALE, C_PS_KNOWN, C_PS_REL_MIN,
       C_PS_REL_MAX, C_PS_RESTS_ON };
enum { NCOLUMNS = sizeof columns / sizeof columns[0] };

/* A row: every cell as text. */
typedef struct {
    char cell[NCOLUMNS][4200];
    char ps_value[128], ps_scale[512]; /* index.html's Ps (ps_words.h) */
    char ps_calibration[200];          /* its calibration's leverage ("") */
    int has_log, has_kymogram; /* a failed input's folder holds them */
} row;

/* Returns the JSON file at path parsed (free with cJSON_Delete), or
 * NULL if it cannot be read or parsed. */
static cJSON *read_json(const char *path)
{
    char *text = cli_read_text(path);
    if (!text)
        return NULL;
    cJSON *j = cJSON_Parse(text);
    free(text);
    return j;
}

static void number(char *cell, double v, const char *fmt)
{
    if (isfinite(v))
        snprintf(cell, 4200, fmt, v);
    else
        cell[0] = '\0';
}

static void range(const double *v, size_t n, double scale, double *lo,
                  double *hi, double *mean)
{
    double s = 0.0;
    size_t k = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; v && i < n; i++)
        if (isfinite(v[i])) {
            *lo = fmin(*lo, v[i] * scale);
            *hi = fmax(*hi, v[i] * scale);
            s += v[i] * scale;
            k++;
        }
    *mean = k ? s / (double)k : NAN;
    if (!k)
        *lo = *hi = NAN;
}

static double json_number(const cJSON *j, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Ps on its scale (ps_words.h): the CSV's columns and the page's text. */
static void ps_results(const gls_params *p, row *r)
{
    gls__ps_words w;
    gls__ps_words_of(p, &w);
    number(r->cell[C_PS_MEDIAN], w.median_cmh2o, "%.3f");
    number(r->cell[C_PS_LO], w.lo_cmh2o, "%.3f");
    number(r->cell[C_PS_HI], w.hi_cmh2o, "%.3f");
    snprintf(r->cell[C_PS_SCALE], 4200, "%s",
             w.source ? gls_ps_scale_name(w.source) : "");
    snprintf(r->cell[C_PS_KNOWN], 4200, "%s",
             !w.source ? "" : gls__ps_words_known(&w) ? "true" : "false");
    number(r->cell[C_PS_REL_MIN], w.rel_min, "%.4f");
    number(r->cell[C_PS_REL_MAX], w.rel_max, "%.4f");
    snprintf(r->cell[C_PS_RESTS_ON], 4200, "%s", w.rests_on);
    gls__ps_words_value(&w, r->ps_value, sizeof r->ps_value);
    gls__ps_words_scale(&w, r->ps_scale, sizeof r->ps_scale);
    snprintf(r->ps_calibration, sizeof r->ps_calibration, "%s", w.calibration);
}

/* A finished recording's status from its fit (invert.json): ok, or
 * "beyond reach" where the model cannot reach the recording, "flagged"
 * where frames miss the fit's bars, "not settled" where the passes still
 * moved the parameters; with the flagged frames' count. */
static void fit_status(const cJSON *inv, char *cell, size_t cap)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(inv, "fit_verdict");
    const char *verdict = cJSON_IsString(v) ? v->valuestring : "converged";
    const cJSON *reach = cJSON_GetObjectItemCaseSensitive(inv, "within_model_reach");
    const double flagged = json_number(inv, "frames_flagged"),
                 frames = json_number(inv, "frames");
    const char *what = strcmp(verdict, "beyond reach") == 0 || cJSON_IsFalse(reach)
                           ? "beyond reach"
                       : flagged > 0.0 ? "flagged"
                       : strcmp(verdict, "not settled") == 0 ? "not settled"
                                                             : NULL;
    if (!what)
        return;
    if (flagged > 0.0 && frames > 0.0)
        snprintf(cell, cap, "%s (%.0f of %.0f frames)", what, flagged, frames);
    else
        snprintf(cell, cap, "%s", what);
}

/* The results of a finished recording's folder into r. */
static void results(const char *dir, row *r)
{
    char path[PATH_MAX + 512];
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_params *p = NULL;
    snprintf(path, sizeof path, "%s/params.csv", dir);
    if (gls_params_read(path, &p, &diag) == GLS_OK) {
        double lo, hi, mean;
        range(p->col[GLS_PARAMS_F0_EXP], p->n, 1.0, &lo, &hi, &mean);
        number(r->cell[6], lo, "%.2f");
        number(r->cell[7], hi, "%.2f");
        range(p->col[GLS_PARAMS_Q], p->n, 1.0, &lo, &hi, &mean);
        number(r->cell[8], lo, "%.4f");
        number(r->cell[9], hi, "%.4f");
        range(p->col[GLS_PARAMS_PS], p->n, 1.0 / GLS_PA_PER_CMH2O, &lo, &hi,
              &mean);
        number(r->cell[10], mean, "%.3f");
        number(r->cell[11], lo, "%.3f");
        number(r->cell[12], hi, "%.3f");
        ps_results(p, r);
        gls_params_free(p);
    }
    snprintf(path, sizeof path, "%s/invert.json", dir);
    cJSON *inv = read_json(path);
    /* The rest opening, where the inversion estimates one. */
    number(r->cell[13], json_number(inv, "rest_opening_mm2"), "%.4f");
    number(r->cell[17], json_number(inv, "correlation"), "%.4f");
    fit_status(inv, r->cell[3], 4200);
    cJSON_Delete(inv);
    snprintf(path, sizeof path, "%s/measures.json", dir);
    cJSON *m = read_json(path);
    number(r->cell[14], json_number(m, gls_column_name(GLS_COLUMN_OPEN_QUOTIENT)), "%.4f");
    number(r->cell[15], json_number(m, gls_column_name(GLS_COLUMN_AMPLITUDE_SYMMETRY_INDEX)), "%.4f");
    number(r->cell[16], json_number(m, gls_column_name(GLS_COLUMN_PHASE_ASYMMETRY_INDEX)), "%.4f");
    cJSON_Delete(m);
}

int run_item_finished(const char *out, const run_item *it)
{
    char dir[PATH_MAX + 300];
    snprintf(dir, sizeof dir, "%s/%s", out, it->name);
    pipeline_status s;
    return pipeline_status_read(dir, &s) == 0 &&
           (!it->stamp || pipeline_complete(dir, it->stamp));
}

static void make_row(const char *out, const run_item *it, row *r)
{
    memset(r, 0, sizeof *r);
    char dir[PATH_MAX + 300];
    snprintf(dir, sizeof dir, "%s/%s", out, it->name);
    pipeline_status s;
    /* A folder another input or other options left is not this one's. */
    const int have = run_item_finished(out, it) && pipeline_status_read(dir, &s) == 0;
    snprintf(r->cell[0], 4200, "%s", it->name);
    snprintf(r->cell[1], 4200, "%s", it->input);
    snprintf(r->cell[2], 4200, "%s", pipeline_kind_name(it->in.kind));
    snprintf(r->cell[3], 4200, "%s", have ? s.status : "failed");
    snprintf(r->cell[4], 4200, "%s", have ? s.stage : "");
    snprintf(r->cell[5], 4200, "%s", have ? s.reason : "no status: not run");
    snprintf(r->cell[18], 4200, "%s", have ? s.warnings : "");
    if (have && strcmp(s.status, "ok") == 0) {
        results(dir, r);
        snprintf(r->cell[19], 4200, "%s/%s", it->name, PIPELINE_REPORT);
    } else {
        /* What a failed input left to look at (index.html links them). */
        char path[PATH_MAX + 320];
        snprintf(path, sizeof path, "%s/%s", dir, PIPELINE_LOG);
        r->has_log = access(path, R_OK) == 0;
        snprintf(path, sizeof path, "%s/kymogram.png", dir);
        r->has_kymogram = access(path, R_OK) == 0;
    }
}


/* A CSV cell, quoted when it holds a comma, quote or line break. */
static void csv_cell(FILE *fp, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

static void html_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

/* A link's target, percent-encoded where a file name needs it. */
static void html_href(FILE *fp, const char *s)
{
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
            (c >= '0' && c <= '9') || strchr("-._~/", c))
            fputc(c, fp);
        else
            fprintf(fp, "%%%02X", c);
    }
}

static void write_csv(FILE *fp, const row *rows, size_t n)
{
    fputs("# glissando run: one row per input (status ok; flagged, beyond "
          "reach or not settled: the fit's verdict, with its flagged frames; "
          "or failed, where stage and reason say where and why); ranges over the "
          "inversion's frames, GAW measures as medians over the cycles "
          "(docs/measures.md); warnings joined by ' | '; Ps also as the "
          "medians over the frames of ps, ps_lo and ps_hi, on the scale "
          "ps_scale names (ps_absolute_known false: only a prior, and "
          "ps_rel_min..max, Ps over its mean, is what the recording "
          "determines)\n", fp);
    for (size_t c = 0; c < NCOLUMNS; c++)
        fprintf(fp, "%s%s", c ? "," : "", columns[c]);
    fputc('\n', fp);
    for (size_t i = 0; i < n; i++) {
        for (size_t c = 0; c < NCOLUMNS; c++) {
            if (c)
                fputc(',', fp);
            csv_cell(fp, rows[i].cell[c]);
        }
        fputc('\n', fp);
    }
}

/* The Ps cells of r: the median with its 95 % interval where the
 * absolute is known, else first that it is not (its scale only a prior)
 * with Ps over its mean; then the scale and what it rests on. */
static void html_ps(FILE *fp, const row *r)
{
    const int known = strcmp(r->cell[C_PS_KNOWN], "false") != 0;
    fputs(known ? "</td><td class=\"num\">" : "</td><td class=\"note\">", fp);
    if (r->ps_value[0] && !known) {
        html_text(fp, r->ps_scale);
        fputs("<br>on that scale only: ", fp);
    }
    html_text(fp, r->ps_value);
    fputs("</td><td class=\"note\">", fp);
    if (r->cell[C_PS_SCALE][0]) {
        html_text(fp, r->cell[C_PS_SCALE]);
        fputs(": ", fp);
        html_text(fp, r->cell[C_PS_RESTS_ON]);
        if (known && r->ps_calibration[0]) {
            fputs("; ", fp);
            html_text(fp, r->ps_calibration);
        }
    }
}

/* A failed row's links to what its folder holds: " (log, kymogram)". */
static void html_failed_links(FILE *fp, const row *r)
{
    if (!r->has_log && !r->has_kymogram)
        return;
    fputs(" (", fp);
    if (r->has_log) {
        fputs("<a href=\"", fp);
        html_href(fp, r->cell[0]);
        fputs("/" PIPELINE_LOG "\">log</a>", fp);
    }
    if (r->has_kymogram) {
        fputs(r->has_log ? ", <a href=\"" : "<a href=\"", fp);
        html_href(fp, r->cell[0]);
        fputs("/kymogram.png\">kymogram</a>", fp);
    }
    fputs(")", fp);
}

static void write_html(FILE *fp, const row *rows, size_t n)
{
    size_t ok = 0;
    for (size_t i = 0; i < n; i++)
        ok += strcmp(rows[i].cell[3], "failed") != 0;
    fprintf(fp, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
                "charset=\"utf-8\">\n<title>glissando run: %zu recordings</title>\n"
                "<style>\nbody { font-family: 'DejaVu Sans', sans-serif; "
                "margin: 2em; }\ntable { border-collapse: collapse; font-size: "
                "90%%; }\nth, td { border: 1px solid #999; padding: 0.3em "
                "0.6em; text-align: left; vertical-align: top; }\nth { "
                "background: #dde6f0; }\ntr.failed td { background: #fbe3d6; }\n"
                "tr.flagged td { background: #fdf3d0; }\n"
                "td.num { text-align: right; white-space: nowrap; }\ntd.note { "
                "font-size: 85%%; max-width: 36em; overflow-wrap: anywhere; }\n"
                "td.path { font-size: 85%%; max-width: 14em; overflow-wrap: "
                "anywhere; }\ntd:first-child { max-width: 14em; overflow-wrap: "
                "anywhere; }\n</style>\n</head>\n<body>\n"
                "<h1>glissando run: %zu recordings</h1>\n<p>%zu ok, %zu failed. "
                "The table as CSV: <a href=\"summary.csv\">summary.csv</a>.</p>\n"
                "<table>\n<tr>", n, n, ok, n - ok);
    static const char *const heads[] = {
        "recording", "input", "status", "f0 (Hz)", "Q",
        "Ps (cm H\xE2\x82\x82O): median (95 % interval)", "Ps scale",
        "open quotient", "amplitude symmetry", "phase asymmetry",
        "correlation", "why it failed, warnings"};
    for (size_t k = 0; k < sizeof heads / sizeof heads[0]; k++)
        fprintf(fp, "<th>%s</th>", heads[k]);
    fputs("</tr>\n", fp);
    for (size_t i = 0; i < n; i++) {
        const row *r = &rows[i];
        const int good = strcmp(r->cell[3], "failed") != 0;
        fprintf(fp, "<tr class=\"%s\"><td>", !good ? "failed"
                    : strcmp(r->cell[3], "ok") == 0 ? "ok" : "flagged");
        /* The recording's name links to its report, or where it failed to
         * the run's log of it. */
        const int link = good || r->has_log;
        if (link) {
            fputs("<a href=\"", fp);
            if (good) {
                html_href(fp, r->cell[19]);
            } else {
                html_href(fp, r->cell[0]);
                fputs("/" PIPELINE_LOG, fp);
            }
            fputs("\">", fp);
        }
        html_text(fp, r->cell[0]);
        fputs(link ? "</a></td><td class=\"path\">" : "</td><td class=\"path\">", fp);
        html_text(fp, r->cell[1]);
        fputs("</td><td>", fp);
        html_text(fp, r->cell[3]);
        /* Ranges as lo-hi (Ps: html_ps). */
        static const size_t lo_hi[][2] = {{6, 7}, {8, 9}};
        for (size_t k = 0; k < 2; k++) {
            fputs("</td><td class=\"num\">", fp);
            if (r->cell[lo_hi[k][0]][0]) {
                html_text(fp, r->cell[lo_hi[k][0]]);
                fputs("&ndash;", fp);
                html_text(fp, r->cell[lo_hi[k][1]]);
            }
        }
        html_ps(fp, r);
        for (size_t c = 14; c <= 17; c++) {
            fputs("</td><td class=\"num\">", fp);
            html_text(fp, r->cell[c]);
        }
        fputs("</td><td class=\"note\">", fp);
        if (!good) {
            html_text(fp, r->cell[4]);
            fputs(": ", fp);
            html_text(fp, r->cell[5]);
            html_failed_links(fp, r);
        } else {
            html_text(fp, r->cell[18]);
        }
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n</body>\n</html>\n", fp);
}

/* Writes path through a temporary file unless it already holds exactly
 * what writer writes. */
static int write_if_changed(const char *path, const row *rows, size_t n,
                            void (*writer)(FILE *, const row *, size_t))
{
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    if (!mem) {
        cli_error("run: out of memory for %s", path);
        return CLI_DATA;
    }
    writer(mem, rows, n);
    fclose(mem);
    int same = 0;
    FILE *old = fopen(path, "rb");
    if (old) {
        char *buf = malloc(len + 1);
        same = buf && fread(buf, 1, len + 1, old) == len &&
               memcmp(buf, text, len) == 0;
        free(buf);
        fclose(old);
    }
    int rc = CLI_OK;
    if (!same) {
        gls_output o;
        gls_diag diag;
        gls_diag_clear(&diag);
        gls_status st = gls_output_open(&o, path, &diag);
        if (st == GLS_OK) {
            fwrite(text, 1, len, o.fp);
            st = gls_output_commit(&o, &diag);
        }
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, NULL);
            rc = CLI_DATA;
        }
    }
    free(text);
    return rc;
}

int run_summary_write(const char *out, const run_item *items, size_t n)
{
    row *rows = calloc(n ? n : 1, sizeof *rows);
    if (!rows) {
        cli_error("run: out of memory for the summary of %zu inputs", n);
        return CLI_DATA;
    }
    for (size_t i = 0; i < n; i++)
        make_row(out, &items[i], &rows[i]);
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/summary.csv", out);
    int rc = write_if_changed(path, rows, n, write_csv);
    snprintf(path, sizeof path, "%s/index.html", out);
    if (rc == CLI_OK)
        rc = write_if_changed(path, rows, n, write_html);
    free(rows);
    return rc;
}
