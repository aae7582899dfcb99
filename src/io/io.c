/* CSV tables, schedules and atomic outputs (see glissando/io.h). */
#include "glissando/io.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "glissando/model.h"

/* Largest number of header columns accepted; beyond it the file is surely
 * not a trajectory. */
#define GLS_MAX_COLUMNS 4096

static char *dup_range(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

/* Trims ASCII blanks at both ends of [*b, *e). */
static void trim(const char **b, const char **e)
{
    while (*b < *e && (**b == ' ' || **b == '\t'))
        (*b)++;
    while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '\t'))
        (*e)--;
}

void gls_table_free(gls_table *t)
{
    if (!t)
        return;
    if (t->names)
        for (size_t c = 0; c < t->cols; c++)
            free(t->names[c]);
    for (size_t i = 0; i < t->nmeta; i++) {
        free(t->meta_key[i]);
        free(t->meta_value[i]);
    }
    free(t->names);
    free(t->present);
    free(t->data);
    free(t->line);
    free(t->meta_key);
    free(t->meta_value);
    free(t->meta_line);
    free(t->column);
    free(t);
}

const char *gls_table_meta(const gls_table *t, const char *key)
{
    for (size_t i = t->nmeta; i-- > 0;)
        if (strcmp(t->meta_key[i], key) == 0)
            return t->meta_value[i];
    return NULL;
}

static gls_status add_meta(gls_table *t, const char *text, size_t len,
                           size_t lineno)
{
    const char *eq = memchr(text, '=', len);
    if (!eq)
        return GLS_OK;
    const char *kb = text, *ke = eq, *vb = eq + 1, *ve = text + len;
    trim(&kb, &ke);
    trim(&vb, &ve);
    if (kb == ke)
        return GLS_OK;
    for (const char *c = kb; c < ke; c++)
        if (*c == ' ' || *c == '\t')
            return GLS_OK; /* prose containing '=', not a key=value pair */
    char **nk = realloc(t->meta_key, (t->nmeta + 1) * sizeof *nk);
    if (!nk)
        return GLS_ENOMEM;
    t->meta_key = nk;
    char **nv = realloc(t->meta_value, (t->nmeta + 1) * sizeof *nv);
    if (!nv)
        return GLS_ENOMEM;
    t->meta_value = nv;
    size_t *nl = realloc(t->meta_line, (t->nmeta + 1) * sizeof *nl);
    if (!nl)
        return GLS_ENOMEM;
    t->meta_line = nl;
    char *k = dup_range(kb, (size_t)(ke - kb));
    char *v = dup_range(vb, (size_t)(ve - vb));
    if (!k || !v) {
        free(k);
        free(v);
        return GLS_ENOMEM;
    }
    t->meta_key[t->nmeta] = k;
    t->meta_value[t->nmeta] = v;
    t->meta_line[t->nmeta] = lineno;
    t->nmeta++;
    return GLS_OK;
}

/* Parses [b, e) as a finite number; returns 0 on success. */
/* Returns non-zero if [b, e) is "nan" (any case, blanks around). */
static int is_nan_cell(const char *b, const char *e)
{
    trim(&b, &e);
    return e - b == 3 && (b[0] | 0x20) == 'n' && (b[1] | 0x20) == 'a' &&
           (b[2] | 0x20) == 'n';
}

static int parse_number(const char *b, const char *e, double *v,
                        const char **why)
{
    trim(&b, &e);
    if (b == e) {
        *why = "empty cell";
        return -1;
    }
    /* Room for any finite double printed with %.17f (at most 328 chars). */
    char buf[512];
    const size_t n = (size_t)(e - b);
    if (n >= sizeof buf) {
        *why = "cell too long to be a number";
        return -1;
    }
    memcpy(buf, b, n);
    buf[n] = '\0';
    char *end = NULL;
    errno = 0;
    const double x = strtod(buf, &end);
    if (end == buf || *end != '\0') {
        *why = "not a number";
        return -1;
    }
    /* Overflow first: strtod turns 1e999 into HUGE_VAL, which is not a
     * NaN/inf the file wrote but a number too large for a double.
     * Underflow (1e-999) becomes 0 or a subnormal and is accepted. */
    if (errno == ERANGE && fabs(x) > 1.0) {
        *why = "number overflows (beyond the range of a double)";
        return -1;
    }
    if (!isfinite(x)) {
        *why = "not a finite number";
        return -1;
    }
    *v = x;
    return 0;
}

/* Reads one line of fp into *buf (grown as needed; *cap its size) without
 * its end, which is "\n", "\r\n" or a lone "\r" (old Mac files): a CR
 * never stays inside a line, so no cell or metadata value holds one.
 * *len is the length (the line may hold NUL bytes; *buf is terminated).
 * Returns 1 for a line, 0 at the end of the file with nothing read, -1 on a
 * read error (errno set), -2 out of memory. */
static int read_line(FILE *fp, char **buf, size_t *cap, size_t *len)
{
    size_t n = 0;
    int c = EOF, any = 0;
    errno = 0;
    for (;;) {
        /* Unlocked: the stream is ours alone while the table is read, and
         * the locking getc is half the cost of reading a large file. */
        c = getc_unlocked(fp);
        if (c == EOF || c == '\n')
            break;
        any = 1;
        if (c == '\r') {
            const int next = getc_unlocked(fp);
            if (next != '\n' && next != EOF)
                ungetc(next, fp);
            break;
        }
        if (n + 2 > *cap) {
            const size_t nc = *cap ? 2 * *cap : 256;
            if (nc < *cap)
                return -2;
            char *nb = realloc(*buf, nc);
            if (!nb)
                return -2;
            *buf = nb;
            *cap = nc;
        }
        (*buf)[n++] = (char)c;
    }
    if (c == EOF && ferror(fp))
        return -1;
    if (c == EOF && !any)
        return 0;
    if (!*buf) {
        /* An empty line before anything was stored. */
        *buf = malloc(1);
        if (!*buf)
            return -2;
        *cap = 1;
    }
    (*buf)[n] = '\0';
    *len = n;
    return 1;
}

gls_status gls_table_read(const char *path, const char *const *names,
                          const int *required, size_t ncols, gls_table **out,
                          gls_diag *diag)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot open: %s", strerror(errno));
        return GLS_EIO;
    }
    const gls_status st =
        gls_table_read_fp(fp, path, names, required, ncols, out, diag);
    fclose(fp);
    return st;
}

/* Returns non-zero if every comma-separated cell of [s, s + len) reads as
 * a number: a first row of data where the header should be. */
static int looks_numeric(const char *s, size_t len)
{
    const char *cb = s;
    for (;;) {
        const char *ce = memchr(cb, ',', (size_t)(s + len - cb));
        const char *e = ce ? ce : s + len;
        double v;
        const char *why = NULL;
        if (parse_number(cb, e, &v, &why) != 0)
            return 0;
        if (!ce)
            return 1;
        cb = ce + 1;
    }
}

/* Says in diag why the header at line lineno lacks column name, with a
 * hint at the likely mistake. */
static void missing_column(gls_diag *diag, const char *path, size_t lineno,
                           const char *name, const char *s, size_t len,
                           size_t nf, const char *const *names, size_t ncols)
{
    gls_diag_at(diag, path, lineno, 0, name);
    char want[256] = "";
    size_t w = 0;
    for (size_t c = 0; c < ncols && w < sizeof want; c++)
        w += (size_t)snprintf(want + w, sizeof want - w, "%s%s", c ? "," : "",
                              names[c]);
    if (looks_numeric(s, len)) {
        gls_diag_set(diag, "this line holds numbers where the header row "
                     "should be; a header naming the columns (%s) is required",
                     want);
    } else if (nf == 1 && (memchr(s, ';', len) || memchr(s, '\t', len))) {
        gls_diag_set(diag, "no column named %s: cells must be separated by "
                     "commas, and this header seems to use %s", name,
                     memchr(s, ';', len) ? "semicolons" : "tabs");
    } else {
        const int shown = len > 120 ? 120 : (int)len;
        gls_diag_set(diag, "no column named %s in the header '%.*s%s' "
                     "(columns are found by name: %s)", name, shown, s,
                     len > 120 ? "..." : "", want);
    }
}

gls_status gls_table_read_fp(FILE *fp, const char *path,
                             const char *const *names, const int *required,
                             size_t ncols, gls_table **out, gls_diag *diag)
{
    *out = NULL;
    gls_table *t = calloc(1, sizeof *t);
    long *map = NULL; /* file column -> wanted column, or -1 */
    double *row = NULL;
    char *buf = NULL;
    size_t cap = 0, rows_cap = 0, lineno = 0;
    gls_status st = GLS_OK;
    int have_header = 0;
    const size_t nalloc = ncols ? ncols : 1;
    if (!t || !(t->names = calloc(nalloc, sizeof *t->names)) ||
        !(t->present = calloc(nalloc, sizeof *t->present)) ||
        !(t->column = calloc(nalloc, sizeof *t->column)) ||
        !(row = malloc(nalloc * sizeof *row))) {
        st = GLS_ENOMEM;
        goto fail;
    }
    t->cols = ncols;
    for (size_t c = 0; c < ncols; c++) {
        if (!(t->names[c] = dup_range(names[c], strlen(names[c])))) {
            st = GLS_ENOMEM;
            goto fail;
        }
    }

    for (;;) {
        size_t len = 0;
        const int got = read_line(fp, &buf, &cap, &len);
        if (got < 0) {
            gls_diag_at(diag, path, lineno + 1, 0, NULL);
            if (got == -2) {
                st = GLS_ENOMEM;
                goto fail;
            }
            gls_diag_set(diag, "read error: %s",
                         errno ? strerror(errno) : "unknown");
            st = GLS_EIO;
            goto fail;
        }
        if (got == 0)
            break;
        lineno++;
        const char *s = buf;
        if (memchr(s, '\0', len)) {
            gls_diag_at(diag, path, lineno, 0, NULL);
            gls_diag_set(diag, "binary data (NUL byte): not a CSV text file");
            st = GLS_EFORMAT;
            goto fail;
        }
        if (lineno == 1 && len >= 3 && (unsigned char)s[0] == 0xEF &&
            (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) {
            s += 3;
            len -= 3;
        }
        const char *b = s, *e = s + len;
        trim(&b, &e);
        if (b == e)
            continue;
        if (*b == '#') {
            st = add_meta(t, b + 1, (size_t)(e - b - 1), lineno);
            if (st != GLS_OK)
                goto fail;
            continue;
        }
        if (!have_header) {
            size_t nf = 1;
            for (const char *c = s; c < s + len; c++)
                nf += *c == ',';
            if (nf > GLS_MAX_COLUMNS) {
                gls_diag_at(diag, path, lineno, 0, NULL);
                gls_diag_set(diag, "header has %zu columns, more than %d", nf,
                             GLS_MAX_COLUMNS);
                st = GLS_EFORMAT;
                goto fail;
            }
            map = malloc(nf * sizeof *map);
            if (!map) {
                st = GLS_ENOMEM;
                goto fail;
            }
            const char *cb = s;
            for (size_t f = 0; f < nf; f++) {
                const char *ce = memchr(cb, ',', (size_t)(s + len - cb));
                if (!ce)
                    ce = s + len;
                const char *nb = cb, *ne = ce;
                trim(&nb, &ne);
                if (ne > nb + 1 && *nb == '"' && ne[-1] == '"') {
                    nb++;
                    ne--;
                }
                map[f] = -1;
                for (size_t c = 0; c < ncols; c++) {
                    if (strlen(names[c]) == (size_t)(ne - nb) &&
                        memcmp(names[c], nb, (size_t)(ne - nb)) == 0) {
                        if (t->present[c]) {
                            gls_diag_at(diag, path, lineno, f + 1, names[c]);
                            gls_diag_set(diag, "column %s appears twice "
                                         "(first as column %zu)", names[c],
                                         t->column[c]);
                            st = GLS_EFORMAT;
                            goto fail;
                        }
                        t->present[c] = 1;
                        t->column[c] = f + 1;
                        map[f] = (long)c;
                    }
                }
                cb = ce + 1;
            }
            t->file_columns = nf;
            t->header_line = lineno;
            for (size_t c = 0; c < ncols; c++) {
                if (!t->present[c] && (!required || required[c] == GLS_COL_REQUIRED)) {
                    missing_column(diag, path, lineno, names[c], b,
                                   (size_t)(e - b), nf, names, ncols);
                    st = GLS_EFORMAT;
                    goto fail;
                }
            }
            have_header = 1;
            continue;
        }

        /* A data row. */
        for (size_t c = 0; c < ncols; c++)
            row[c] = NAN;
        const char *cb = s;
        size_t f = 0;
        for (;;) {
            const char *ce = memchr(cb, ',', (size_t)(s + len - cb));
            const int last = ce == NULL;
            if (!ce)
                ce = s + len;
            if (f >= t->file_columns) {
                gls_diag_at(diag, path, lineno, f + 1, NULL);
                gls_diag_set(diag, "row has more cells than the header's %zu",
                             t->file_columns);
                st = GLS_EFORMAT;
                goto fail;
            }
            if (map[f] >= 0) {
                const char *why = NULL;
                if (required && required[map[f]] == GLS_COL_OPTIONAL_NAN &&
                    is_nan_cell(cb, ce)) {
                    row[map[f]] = NAN;
                } else if (parse_number(cb, ce, &row[map[f]], &why) != 0) {
                    gls_diag_at(diag, path, lineno, f + 1, names[map[f]]);
                    gls_diag_set(diag, "%s", why);
                    st = GLS_EFORMAT;
                    goto fail;
                }
            }
            f++;
            if (last)
                break;
            cb = ce + 1;
        }
        if (f < t->file_columns) {
            gls_diag_at(diag, path, lineno, f + 1, NULL);
            gls_diag_set(diag, "row has %zu cells, the header %zu (short or "
                         "truncated row)", f, t->file_columns);
            st = GLS_EFORMAT;
            goto fail;
        }
        if (t->rows == rows_cap) {
            const size_t nc = rows_cap ? 2 * rows_cap : 1024;
            if (nc > SIZE_MAX / sizeof(double) / nalloc) {
                st = GLS_ENOMEM;
                goto fail;
            }
            double *nd = realloc(t->data, nc * nalloc * sizeof *nd);
            if (!nd) {
                st = GLS_ENOMEM;
                goto fail;
            }
            t->data = nd;
            size_t *nl = realloc(t->line, nc * sizeof *nl);
            if (!nl) {
                st = GLS_ENOMEM;
                goto fail;
            }
            t->line = nl;
            rows_cap = nc;
        }
        if (ncols)
            memcpy(&t->data[t->rows * ncols], row, ncols * sizeof *row);
        t->line[t->rows] = lineno;
        t->rows++;
    }
    if (!have_header) {
        gls_diag_at(diag, path, lineno, 0, NULL);
        gls_diag_set(diag, lineno == 0 ? "empty file"
                                       : "no header row (only comments or "
                                         "blank lines)");
        st = GLS_ENODATA;
        goto fail;
    }
    if (t->rows == 0) {
        gls_diag_at(diag, path, lineno, 0, NULL);
        gls_diag_set(diag, "header but no data rows");
        st = GLS_ENODATA;
        goto fail;
    }
    free(buf);
    free(map);
    free(row);
    *out = t;
    return GLS_OK;
fail:
    if (st == GLS_ENOMEM) {
        gls_diag_at(diag, path, lineno, 0, NULL);
        gls_diag_set(diag, "out of memory");
    }
    free(buf);
    free(map);
    free(row);
    gls_table_free(t);
    return st;
}

gls_status gls_schedule_read_csv(const char *path, gls_schedule **out,
                                 gls_diag *diag)
{
    static const char *const names[] = {"time_s", "Q", "ps_cmH2O", "q_asym"};
    static const int required[] = {1, 1, 1, 0};
    gls_table *t = NULL;
    *out = NULL;
    gls_status st = gls_table_read(path, names, required, 4, &t, diag);
    if (st != GLS_OK)
        return st;
    const size_t n = t->rows;
    double *cols = malloc(4 * n * sizeof *cols);
    if (!cols) {
        gls_table_free(t);
        return GLS_ENOMEM;
    }
    double *ts = cols, *q = cols + n, *ps = cols + 2 * n, *qa = cols + 3 * n;
    for (size_t i = 0; i < n; i++) {
        ts[i] = t->data[i * 4 + 0];
        q[i] = t->data[i * 4 + 1];
        ps[i] = t->data[i * 4 + 2] * GLS_PA_PER_CMH2O;
        qa[i] = t->present[3] ? t->data[i * 4 + 3] : 1.0;
    }
    gls_diag local;
    gls_diag_clear(&local);
    st = gls_schedule_alloc_knots(out, n, ts, q, ps, qa, &local);
    if (st != GLS_OK && diag) {
        const size_t knot = local.line;
        const size_t line = knot >= 1 && knot <= n ? t->line[knot - 1] : 0;
        gls_diag_at(diag, path, line, 0, NULL);
        /* Ps was converted to Pa for the check; say it in the file's unit. */
        if (strncmp(local.message, "Ps = ", 5) == 0)
            gls_diag_set(diag, "ps_cmH2O = %g must be finite and >= 0",
                         ps[knot - 1] / GLS_PA_PER_CMH2O);
        else
            gls_diag_set(diag, "%s", local.message);
    }
    free(cols);
    gls_table_free(t);
    return st;
}

gls_status gls_output_open(gls_output *o, const char *path, gls_diag *diag)
{
    memset(o, 0, sizeof *o);
    const size_t n = strlen(path);
    o->path = dup_range(path, n);
    o->tmp_path = malloc(n + 16);
    if (!o->path || !o->tmp_path) {
        free(o->path);
        free(o->tmp_path);
        memset(o, 0, sizeof *o);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    snprintf(o->tmp_path, n + 16, "%s.tmp-XXXXXX", path);
    const int fd = mkstemp(o->tmp_path);
    if (fd < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot create output: %s", strerror(errno));
        free(o->tmp_path);
        o->tmp_path = NULL;
        gls_output_abort(o);
        return GLS_EIO;
    }
    (void)fchmod(fd, 0644);
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        close(fd);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write output: %s", strerror(errno));
        gls_output_abort(o);
        return GLS_EIO;
    }
    return GLS_OK;
}

gls_status gls_output_commit(gls_output *o, gls_diag *diag)
{
    int bad = ferror(o->fp);
    bad |= fflush(o->fp) != 0;
    bad |= fsync(fileno(o->fp)) != 0 && errno != EINVAL;
    bad |= fclose(o->fp) != 0;
    o->fp = NULL;
    if (!bad && rename(o->tmp_path, o->path) == 0) {
        free(o->tmp_path);
        free(o->path);
        memset(o, 0, sizeof *o);
        return GLS_OK;
    }
    gls_diag_at(diag, o->path, 0, 0, NULL);
    gls_diag_set(diag, "cannot write output: %s", strerror(errno));
    gls_output_abort(o);
    return GLS_EIO;
}

void gls_output_abort(gls_output *o)
{
    if (o->fp)
        fclose(o->fp);
    if (o->tmp_path)
        unlink(o->tmp_path);
    free(o->tmp_path);
    free(o->path);
    memset(o, 0, sizeof *o);
}

int gls_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}
