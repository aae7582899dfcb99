/* Trajectory CSV files: reading with every check of SPEC §4, and writing
 * whole or not at all (see glissando/traj.h). */
#include "glissando/traj.h"

#include "common/grow.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/output.h"
#include "glissando/table.h"

/* Columns of a trajectory file, and their place in gls_table. */
enum { COL_TIME = 0, COL_LEFT = 1, COL_RIGHT = 2, COL_LENGTH = 3, NCOLS = 4 };
static const gls_column_id col_ids[NCOLS] = {
    GLS_COLUMN_TIME_S, GLS_COLUMN_LEFT_MM, GLS_COLUMN_RIGHT_MM,
    GLS_COLUMN_GLOTTAL_LENGTH_MM};

static const char *col_name(size_t c)
{
    return gls_column_name(col_ids[c]);
}

/* The reader's column names, in the order of COL_*. */
static void col_names(const char *names[NCOLS])
{
    for (size_t c = 0; c < NCOLS; c++)
        names[c] = col_name(c);
}

gls_status gls_traj_alloc(gls_traj **out, size_t n, double fs_hz,
                          int has_left, int has_right)
{
    *out = NULL;
    if (n == 0 || !(fs_hz > 0.0) || !isfinite(fs_hz) ||
        (!has_left && !has_right))
        return GLS_EINVAL;
    const size_t arrays = 1u + (has_left ? 1u : 0u) + (has_right ? 1u : 0u);
    if (n > SIZE_MAX / sizeof(double) / arrays)
        return GLS_ENOMEM;
    gls_traj *t = calloc(1, sizeof *t);
    /* One block holds t_s and the sides, so t_s is what gets freed. */
    double *block = calloc(n * arrays, sizeof *block);
    if (!t || !block) {
        free(t);
        free(block);
        return GLS_ENOMEM;
    }
    t->n = n;
    t->fs_hz = fs_hz;
    t->t_s = block;
    double *next = block + n;
    if (has_left) {
        t->side_m[0] = next;
        next += n;
    }
    if (has_right)
        t->side_m[1] = next;
    for (size_t k = 0; k < n; k++)
        t->t_s[k] = (double)k / fs_hz;
    *out = t;
    return GLS_OK;
}

void gls_traj_free(gls_traj *t)
{
    if (!t)
        return;
    for (size_t i = 0; i < t->nmeta; i++) {
        free(t->meta_key[i]);
        free(t->meta_value[i]);
    }
    free(t->meta_key);
    free(t->meta_value);
    free(t->t_s);
    free(t->length_m);
    free(t);
}

const char *gls_traj_meta(const gls_traj *t, const char *key)
{
    for (size_t i = t->nmeta; i-- > 0;)
        if (strcmp(t->meta_key[i], key) == 0)
            return t->meta_value[i];
    return NULL;
}

static int has_line_break(const char *s)
{
    return strchr(s, '\n') != NULL || strchr(s, '\r') != NULL;
}

/* A key the reader would read back as the same key. */
static int valid_key(const char *k)
{
    if (!k[0])
        return 0;
    for (const char *c = k; *c; c++)
        if (*c == ' ' || *c == '\t' || *c == '=' || *c == '\n' || *c == '\r')
            return 0;
    return 1;
}


gls_status gls_traj_meta_set(gls_traj *t, const char *key, const char *value)
{
    if (!t || !key || !value || !valid_key(key) || has_line_break(value))
        return GLS_EINVAL;
    char *v = strdup(value);
    if (!v)
        return GLS_ENOMEM;
    for (size_t i = t->nmeta; i-- > 0;) {
        if (strcmp(t->meta_key[i], key) == 0) {
            free(t->meta_value[i]);
            t->meta_value[i] = v;
            return GLS_OK;
        }
    }
    char *k = strdup(key);
    const size_t need = t->nmeta + 1;
    char **nk = k ? gls_grow(t->meta_key, &t->meta_cap[0], need, sizeof *nk)
                  : NULL;
    if (nk)
        t->meta_key = nk;
    char **nv = nk ? gls_grow(t->meta_value, &t->meta_cap[1], need,
                              sizeof *nv)
                   : NULL;
    if (nv)
        t->meta_value = nv;
    if (!nv) {
        free(k);
        free(v);
        return GLS_ENOMEM;
    }
    t->meta_key[t->nmeta] = k;
    t->meta_value[t->nmeta] = v;
    t->nmeta++;
    return GLS_OK;
}

const char *gls_traj_meta_text(const char *s, char *buf, size_t cap)
{
    size_t n = 0;
    for (; s && *s && n + 3 < cap; s++) {
        const char c = *s;
        if (c == '\n' || c == '\r' || c == '\\') {
            buf[n++] = '\\';
            buf[n++] = c == '\n' ? 'n' : c == '\r' ? 'r' : '\\';
        } else {
            buf[n++] = c;
        }
    }
    if (cap)
        buf[n < cap ? n : cap - 1] = '\0';
    return buf;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The typical step of the n strictly increasing times t[0], t[stride],
 * ...: the median step, so that one gap is reported where it is rather
 * than shifting a mean that makes innocent steps look wrong. work holds
 * n - 1 doubles. */
static double median_step(const double *t, size_t stride, size_t n,
                          double *work)
{
    for (size_t i = 1; i < n; i++)
        work[i - 1] = t[i * stride] - t[(i - 1) * stride];
    qsort(work, n - 1, sizeof *work, cmp_double);
    const size_t m = n - 1;
    return m % 2 ? work[m / 2] : 0.5 * (work[m / 2 - 1] + work[m / 2]);
}

/* Returns the first i in 1..n-1 whose step t[i] - t[i-1] differs from
 * median by more than GLS_TRAJ_JITTER_TOL of it, or 0 if none does. */
static size_t nonuniform_step(const double *t, size_t stride, size_t n,
                              double median)
{
    for (size_t i = 1; i < n; i++) {
        const double h = t[i * stride] - t[(i - 1) * stride];
        if (!(fabs(h - median) <= GLS_TRAJ_JITTER_TOL * median))
            return i;
    }
    return 0;
}

/* Checks and converts table tb (read from name) into a trajectory. */
static gls_status from_table(const gls_table *tb, const char *name,
                             gls_traj **out, gls_diag *diag)
{
    const size_t n = tb->rows;
    const double *d = tb->data;
    const int has[2] = {tb->present[COL_LEFT], tb->present[COL_RIGHT]};
    const char *units = gls_table_meta(tb, "units");
    if (!has[0] && !has[1] && units && strcmp(units, "px") == 0) {
        /* What extract writes without a calibration. */
        gls_diag_at(diag, name, tb->header_line, 0, NULL);
        gls_diag_set(diag, "the distances are in pixels (units=px: left_px, "
                     "right_px), and the model needs mm: run extract again "
                     "with --mm-per-px X, the mm per pixel of the video (from "
                     "a ruler, grid or laser projection in view)");
        return GLS_EFORMAT;
    }
    if (!has[0] && !has[1]) {
        gls_diag_at(diag, name, tb->header_line, 0, NULL);
        gls_diag_set(diag, "no column named left_mm or right_mm in the header "
                     "(at least one side's distance is needed)");
        return GLS_EFORMAT;
    }
    if (n < 2) {
        gls_diag_at(diag, name, tb->line[0], 0, NULL);
        gls_diag_set(diag, "only one sample; a trajectory needs at least 2");
        return GLS_ENODATA;
    }
    /* Distances, and time strictly increasing, row by row so that the
     * first bad line is the one reported. */
    for (size_t i = 0; i < n; i++) {
        for (int s = 0; s < 2; s++) {
            const size_t c = (size_t)(COL_LEFT + s);
            if (has[s] && d[i * NCOLS + c] < 0.0) {
                gls_diag_at(diag, name, tb->line[i], tb->column[c], col_name(c));
                gls_diag_set(diag, "negative distance %g mm (distances from "
                             "the midline are >= 0)", d[i * NCOLS + c]);
                return GLS_ERANGE;
            }
        }
        if (i > 0 && !(d[i * NCOLS] > d[(i - 1) * NCOLS])) {
            gls_diag_at(diag, name, tb->line[i], tb->column[COL_TIME], col_name(COL_TIME));
            gls_diag_set(diag, "time %.10g s does not increase (previous row, "
                         "line %zu: %.10g s); time_s must be strictly "
                         "increasing", d[i * NCOLS], tb->line[i - 1],
                         d[(i - 1) * NCOLS]);
            return GLS_EFORMAT;
        }
    }
    /* Uniform sampling: every step against the median step. */
    double *steps = malloc((n - 1) * sizeof *steps);
    if (!steps) {
        gls_diag_at(diag, name, 0, 0, NULL);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    const double med = median_step(d, NCOLS, n, steps);
    free(steps);
    {
        const size_t i = nonuniform_step(d, NCOLS, n, med);
        if (i > 0) {
            const double h = d[i * NCOLS] - d[(i - 1) * NCOLS];
            gls_diag_at(diag, name, tb->line[i], tb->column[COL_TIME], col_name(COL_TIME));
            gls_diag_set(diag, "time step %.6g s (from line %zu) differs from "
                         "the typical step %.6g s by %.3g%%, more than %g%%: "
                         "samples must be uniform in time (no gaps or dropped "
                         "frames)", h, tb->line[i - 1], med,
                         100.0 * fabs(h - med) / med,
                         100.0 * GLS_TRAJ_JITTER_TOL);
            return GLS_EFORMAT;
        }
    }
    const double span = d[(n - 1) * NCOLS] - d[0];
    double fs_hz = (double)(n - 1) / span;
    if (!isfinite(fs_hz) || !(fs_hz > 0.0)) {
        gls_diag_at(diag, name, tb->line[n - 1], tb->column[COL_TIME], col_name(COL_TIME));
        gls_diag_set(diag, "time span %g s gives no usable sampling rate",
                     span);
        return GLS_ERANGE;
    }
    /* The file's own rate, if it states one, is exact where the printed
     * times are rounded; it must agree with them. */
    for (size_t m = tb->nmeta; m-- > 0;) {
        if (strcmp(tb->meta_key[m], "fs_hz") != 0)
            continue;
        const char *v = tb->meta_value[m];
        char *end = NULL;
        const double fs_meta = strtod(v, &end);
        if (end == v || *end != '\0' || !isfinite(fs_meta) ||
            !(fs_meta > 0.0)) {
            gls_diag_at(diag, name, tb->meta_line[m], 0, NULL);
            gls_diag_set(diag, "metadata fs_hz=%s is not a positive number "
                         "(Hz)", v);
            return GLS_EFORMAT;
        }
        if (fabs(fs_meta - fs_hz) > GLS_TRAJ_JITTER_TOL * fs_meta) {
            gls_diag_at(diag, name, tb->meta_line[m], 0, NULL);
            gls_diag_set(diag, "metadata fs_hz=%s disagrees with the time "
                         "column's %.6g Hz (by %.3g%%, more than %g%%): fix "
                         "one or the other", v, fs_hz,
                         100.0 * fabs(fs_meta - fs_hz) / fs_meta,
                         100.0 * GLS_TRAJ_JITTER_TOL);
            return GLS_EFORMAT;
        }
        fs_hz = fs_meta;
        break;
    }

    gls_traj *t = NULL;
    gls_status st = gls_traj_alloc(&t, n, fs_hz, has[0], has[1]);
    if (st != GLS_OK) {
        gls_diag_at(diag, name, 0, 0, NULL);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    if (tb->present[COL_LENGTH]) {
        /* The vibrating length, where the file has it (extract writes the
         * gap's extent along the midline; nan where none was measured). */
        t->length_m = malloc(n * sizeof *t->length_m);
        if (!t->length_m) {
            gls_traj_free(t);
            gls_diag_at(diag, name, 0, 0, NULL);
            gls_diag_set(diag, "out of memory");
            return GLS_ENOMEM;
        }
    }
    for (size_t i = 0; i < n; i++) {
        t->t_s[i] = d[i * NCOLS + COL_TIME];
        for (int s = 0; s < 2; s++)
            if (has[s])
                t->side_m[s][i] = d[i * NCOLS + (size_t)(COL_LEFT + s)] * 1e-3;
        if (t->length_m) {
            const double L = d[i * NCOLS + COL_LENGTH];
            t->length_m[i] = isfinite(L) && L > 0.0 ? L * 1e-3 : NAN;
        }
    }
    /* Metadata verbatim and in file order (repeats kept, as read). */
    if (tb->nmeta) {
        t->meta_key = calloc(tb->nmeta, sizeof *t->meta_key);
        t->meta_value = calloc(tb->nmeta, sizeof *t->meta_value);
        if (!t->meta_key || !t->meta_value)
            st = GLS_ENOMEM;
        else
            t->meta_cap[0] = t->meta_cap[1] = tb->nmeta;
        for (size_t m = 0; m < tb->nmeta && st == GLS_OK; m++) {
            t->meta_key[m] = strdup(tb->meta_key[m]);
            t->meta_value[m] = strdup(tb->meta_value[m]);
            t->nmeta = m + 1;
            if (!t->meta_key[m] || !t->meta_value[m])
                st = GLS_ENOMEM;
        }
        if (st != GLS_OK) {
            gls_traj_free(t);
            gls_diag_at(diag, name, 0, 0, NULL);
            gls_diag_set(diag, "out of memory");
            return st;
        }
    }
    *out = t;
    return GLS_OK;
}

gls_status gls_traj_read_fp(FILE *fp, const char *name, gls_traj **out,
                            gls_diag *diag)
{
    static const int required[NCOLS] = {1, 0, 0, GLS_COL_OPTIONAL_NAN};
    *out = NULL;
    gls_table *tb = NULL;
    const char *names[NCOLS];
    col_names(names);
    gls_status st =
        gls_table_read_fp_known(fp, name, names, required, NCOLS,
                                gls_traj_known_columns, &tb, diag);
    if (st != GLS_OK)
        return st;
    st = from_table(tb, name, out, diag);
    gls_table_free(tb);
    return st;
}

gls_status gls_traj_read(const char *path, gls_traj **out, gls_diag *diag)
{
    static const int required[NCOLS] = {1, 0, 0, GLS_COL_OPTIONAL_NAN};
    *out = NULL;
    gls_table *tb = NULL;
    const char *names[NCOLS];
    col_names(names);
    gls_status st =
        gls_table_read_known(path, names, required, NCOLS, gls_traj_known_columns,
                             &tb, diag);
    if (st != GLS_OK)
        return st;
    st = from_table(tb, path, out, diag);
    gls_table_free(tb);
    return st;
}

/* If line is '<key>=<value>' metadata as the reader sees it (key trimmed,
 * without blanks), copies the key (truncated to cap) and returns a pointer
 * to the value; else returns NULL. */
static const char *meta_of(const char *line, char *key, size_t cap)
{
    const char *eq = strchr(line, '=');
    if (!eq)
        return NULL;
    const char *kb = line, *ke = eq;
    while (kb < ke && (*kb == ' ' || *kb == '\t'))
        kb++;
    while (ke > kb && (ke[-1] == ' ' || ke[-1] == '\t'))
        ke--;
    if (kb == ke)
        return NULL;
    for (const char *c = kb; c < ke; c++)
        if (*c == ' ' || *c == '\t')
            return NULL;
    const size_t n = (size_t)(ke - kb) < cap - 1 ? (size_t)(ke - kb) : cap - 1;
    memcpy(key, kb, n);
    key[n] = '\0';
    return eq + 1;
}

/* Returns non-zero if fmt is one printf conversion of a double (flags,
 * width, precision, then one of f F e E g G a A), with any literal text
 * around it: anything else would be undefined behaviour in fprintf. */
static int valid_double_format(const char *fmt)
{
    int conversions = 0;
    for (const char *c = fmt; *c; c++) {
        if (*c != '%')
            continue;
        if (c[1] == '%') {
            c++;
            continue;
        }
        c++;
        while (*c && strchr("-+ #0", *c))
            c++;
        while (*c >= '0' && *c <= '9')
            c++;
        if (*c == '.') {
            c++;
            while (*c >= '0' && *c <= '9')
                c++;
        }
        if (!*c || !strchr("fFeEgGaA", *c))
            return 0;
        conversions++;
    }
    return conversions == 1 && !strpbrk(fmt, ",\n\r");
}

/* Returns 1 if the n times p (as the reader will see them) pass the
 * reader's checks: strictly increasing, uniform, and a rate within
 * tolerance of fs (the fs_hz the file states). work: n - 1 doubles. */
static int times_readable(const double *p, size_t n, double fs, double *work)
{
    for (size_t k = 1; k < n; k++)
        if (!(p[k] > p[k - 1]))
            return 0;
    const double med = median_step(p, 1, n, work);
    if (nonuniform_step(p, 1, n, med) != 0)
        return 0;
    const double fs_time = (double)(n - 1) / (p[n - 1] - p[0]);
    return isfinite(fs_time) && fs_time > 0.0 &&
           fabs(fs - fs_time) <= GLS_TRAJ_JITTER_TOL * fs;
}

/* Chooses how to print t's times so that the file reads back: the fewest
 * decimals from 9 (1 ns, a fixed layout) to 17 for which the printed and
 * re-read times still pass the reader's checks, or 0 for "%.17g", which
 * reproduces every double exactly. Returns GLS_OK, GLS_EINVAL if the times
 * themselves fail those checks (given the rate fs the file states), or
 * GLS_ENOMEM. */
static gls_status choose_time_format(const gls_traj *t, double fs,
                                     int *decimals)
{
    const size_t n = t->n;
    double *p = malloc(2 * n * sizeof *p);
    if (!p)
        return GLS_ENOMEM;
    double *work = p + n;
    if (!times_readable(t->t_s, n, fs, work)) {
        free(p);
        return GLS_EINVAL;
    }
    *decimals = 0;
    /* Digits a fixed format needs for the step alone (10^-d at most 5e-4
     * of a step); fewer can never pass, so start there. */
    int d = 9;
    const double step_s = 1.0 / fs;
    while (d < 17 && pow(10.0, -d) > 0.5 * GLS_TRAJ_JITTER_TOL * step_s)
        d++;
    for (; d <= 17; d++) {
        char text[400];
        for (size_t k = 0; k < n; k++) {
            snprintf(text, sizeof text, "%.*f", d, t->t_s[k]);
            p[k] = strtod(text, NULL);
        }
        if (times_readable(p, n, fs, work)) {
            *decimals = d;
            break;
        }
    }
    free(p);
    return GLS_OK;
}

gls_status gls_traj_check(const gls_traj *t, gls_diag *diag)
{
    if (!t) {
        gls_diag_set(diag, "no trajectory");
        return GLS_EINVAL;
    }
    if (t->n < 2) {
        gls_diag_set(diag, "%zu sample%s; a trajectory needs at least 2",
                     t->n, t->n == 1 ? "" : "s");
        return GLS_ENODATA;
    }
    if (!(t->fs_hz > 0.0) || !isfinite(t->fs_hz)) {
        gls_diag_set(diag, "sampling rate %g Hz: it must be finite and > 0",
                     t->fs_hz);
        return GLS_ERANGE;
    }
    if (!t->side_m[0] && !t->side_m[1]) {
        gls_diag_set(diag, "neither a left nor a right side (at least one "
                     "side's distance is needed)");
        return GLS_EINVAL;
    }
    for (size_t k = 0; k < t->n; k++) {
        for (int s = 0; s < 2; s++) {
            const double *x = t->side_m[s];
            if (x && (!isfinite(x[k]) || x[k] < 0.0)) {
                gls_diag_at(diag, NULL, k + 1, 0, col_name((size_t)(COL_LEFT + s)));
                gls_diag_set(diag, "%s distance %g mm at sample %zu: distances "
                             "from the midline are finite and >= 0",
                             s ? "right" : "left", x[k] * 1e3, k + 1);
                return GLS_ERANGE;
            }
        }
        if (t->t_s && (!isfinite(t->t_s[k]) ||
                       (k > 0 && !(t->t_s[k] > t->t_s[k - 1])))) {
            gls_diag_at(diag, NULL, k + 1, 0, col_name(COL_TIME));
            gls_diag_set(diag, "time %g s at sample %zu: time_s must be finite "
                         "and strictly increasing", t->t_s[k], k + 1);
            return GLS_EFORMAT;
        }
    }
    return GLS_OK;
}

/* Non-zero if t's metadata or one of the n comment lines says units=px:
 * a trajectory in pixels (extract without a calibration), whose sides
 * are extra columns (left_px, right_px). */
static int says_pixels(const gls_traj *t, const char *const *lines, size_t n)
{
    const char *u = gls_traj_meta(t, "units");
    if (u && strcmp(u, "px") == 0)
        return 1;
    for (size_t i = 0; i < n; i++) {
        char key[64];
        const char *v = lines[i] ? meta_of(lines[i], key, sizeof key) : NULL;
        if (v && strcmp(key, "units") == 0 && strcmp(v, "px") == 0)
            return 1;
    }
    return 0;
}

static gls_status bad_arg(gls_diag *diag, const char *path, const char *what)
{
    gls_diag_at(diag, path, 0, 0, NULL);
    gls_diag_set(diag, "cannot write trajectory: %s", what);
    return GLS_EINVAL;
}

gls_status gls_traj_write_columns(const char *path, const gls_traj *t,
                                  const char *const *comment_lines,
                                  size_t ncomment,
                                  const gls_traj_column *extra, size_t nextra,
                                  gls_output_batch *batch,
                                  gls_diag *diag)
{
    if (!t || t->n < 2)
        return bad_arg(diag, path, "fewer than 2 samples");
    if (!(t->fs_hz > 0.0) || !isfinite(t->fs_hz))
        return bad_arg(diag, path, "fs_hz must be finite and > 0");
    if (!t->side_m[0] && !t->side_m[1] &&
        !says_pixels(t, comment_lines, ncomment))
        return bad_arg(diag, path, "neither a left nor a right side");
    for (size_t k = 0; k < t->n; k++) {
        if (!isfinite(t->t_s[k]) || (k > 0 && !(t->t_s[k] > t->t_s[k - 1])))
            return bad_arg(diag, path, "time not finite and strictly "
                                       "increasing");
        for (int s = 0; s < 2; s++)
            if (t->side_m[s] && (!isfinite(t->side_m[s][k] * 1e3) ||
                                 t->side_m[s][k] < 0.0))
                return bad_arg(diag, path, "a distance is negative or not "
                                           "finite");
    }
    for (size_t j = 0; j < nextra; j++) {
        const char *nm = extra[j].name;
        if (!nm || !nm[0] || strpbrk(nm, ",\"\n\r") || nm[0] == '#' ||
            !extra[j].values)
            return bad_arg(diag, path, "an extra column has no usable name "
                                       "or no values");
        if (extra[j].format && !valid_double_format(extra[j].format))
            return bad_arg(diag, path, "an extra column's format is not one "
                                       "printf conversion of a double");
        for (size_t c = 0; c < COL_LENGTH; c++)
            if (strcmp(nm, col_name(c)) == 0)
                return bad_arg(diag, path, "an extra column repeats time_s, "
                                           "left_mm or right_mm");
        for (size_t i = 0; i < j; i++)
            if (strcmp(nm, extra[i].name) == 0)
                return bad_arg(diag, path, "two extra columns share a name");
        for (size_t k = 0; k < t->n; k++)
            if (!isfinite(extra[j].values[k]))
                return bad_arg(diag, path, "an extra column holds a "
                                           "non-finite value");
    }
    int have_fs_line = 0;
    double fs_written = t->fs_hz;
    for (size_t i = 0; i < ncomment; i++) {
        if (!comment_lines[i] || has_line_break(comment_lines[i]))
            return bad_arg(diag, path, "a comment line holds a line break");
        char key[64];
        const char *v = meta_of(comment_lines[i], key, sizeof key);
        if (v && strcmp(key, "fs_hz") == 0) {
            char *end = NULL;
            const double fs = strtod(v, &end);
            while (end && (*end == ' ' || *end == '\t'))
                end++;
            if (end == v || *end != '\0' ||
                !(fabs(fs - t->fs_hz) <= 1e-9 * t->fs_hz))
                return bad_arg(diag, path, "a comment's fs_hz disagrees with "
                                           "the trajectory's rate");
            have_fs_line = 1;
            fs_written = fs;
        }
    }
    for (size_t i = 0; i < t->nmeta; i++)
        if (!valid_key(t->meta_key[i]) || has_line_break(t->meta_value[i]))
            return bad_arg(diag, path, "a metadata key or value cannot be "
                                       "written as '# key=value'");

    if (!have_fs_line) {
        char text[64];
        snprintf(text, sizeof text, "%.10g", t->fs_hz);
        fs_written = strtod(text, NULL);
    }
    int decimals = 0;
    const gls_status vt = choose_time_format(t, fs_written, &decimals);
    if (vt == GLS_ENOMEM) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory");
        return vt;
    }
    if (vt != GLS_OK)
        return bad_arg(diag, path, "time steps not uniform, or fs_hz "
                                   "disagreeing with them (the file could "
                                   "not be read back)");

    gls_output o;
    gls_status st = gls_output_open_in(&o, batch, path, diag);
    if (st != GLS_OK)
        return st;
    FILE *fp = o.fp;
    if (!have_fs_line)
        fprintf(fp, "# fs_hz=%.10g\n", t->fs_hz);
    for (size_t i = 0; i < t->nmeta; i++)
        if (strcmp(t->meta_key[i], "fs_hz") != 0)
            fprintf(fp, "# %s=%s\n", t->meta_key[i], t->meta_value[i]);
    for (size_t i = 0; i < ncomment; i++)
        fprintf(fp, "# %s\n", comment_lines[i]);
    fputs(col_name(COL_TIME), fp);
    for (int s = 0; s < 2; s++)
        if (t->side_m[s])
            fprintf(fp, ",%s", col_name((size_t)(COL_LEFT + s)));
    for (size_t j = 0; j < nextra; j++)
        fprintf(fp, ",%s", extra[j].name);
    fputc('\n', fp);
    for (size_t k = 0; k < t->n && !ferror(fp); k++) {
        if (decimals > 0)
            fprintf(fp, "%.*f", decimals, t->t_s[k]);
        else
            fprintf(fp, "%.17g", t->t_s[k]);
        for (int s = 0; s < 2; s++)
            if (t->side_m[s])
                /* + 0.0 turns -0 into 0, so no "-0.000000" appears. */
                fprintf(fp, ",%.6f", t->side_m[s][k] * 1e3 + 0.0);
        for (size_t j = 0; j < nextra; j++) {
            fputc(',', fp);
            fprintf(fp, extra[j].format ? extra[j].format : "%.9g",
                    extra[j].values[k]);
        }
        fputc('\n', fp);
    }
    return gls_output_commit(&o, diag);
}

gls_status gls_traj_write(const char *path, const gls_traj *t,
                          const char *const *comment_lines, size_t ncomment,
                          gls_output_batch *batch,
                          gls_diag *diag)
{
    return gls_traj_write_columns(path, t, comment_lines, ncomment, NULL, 0,
                                  batch, diag);
}
