/* CSV tables with named columns (see glissando/table.h). */
#include "glissando/table.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/grow.h"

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

/* The state of one gls_table_read_fp: the table being filled, what was
 * asked for, and the line buffer. */
typedef struct {
    gls_table *t;
    const char *path;
    const char *const *names;
    const int *required;
    size_t ncols, nalloc;  /* columns asked for; nalloc = max(ncols, 1) */
    long *map;             /* file column -> asked-for column, or -1 */
    double *row;           /* nalloc: the data row being parsed */
    char *buf;             /* the current line */
    size_t cap;            /* of buf */
    size_t lineno;
    size_t rows_cap, line_cap, meta_cap[3];
    int have_header;
    int check_near;            /* flag misspelt columns (gls_table_read_known) */
    const char *const *known;  /* NULL-terminated further names, or NULL */
    gls_diag *diag;
} table_reader;

/* Records '# key=value' (text, len bytes after the '#') as metadata;
 * other comments are ignored. */
static gls_status add_meta(table_reader *r, const char *text, size_t len)
{
    gls_table *t = r->t;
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
    const size_t need = t->nmeta + 1;
    char **nk = gls_grow(t->meta_key, &r->meta_cap[0], need, sizeof *nk);
    if (!nk)
        return GLS_ENOMEM;
    t->meta_key = nk;
    char **nv = gls_grow(t->meta_value, &r->meta_cap[1], need, sizeof *nv);
    if (!nv)
        return GLS_ENOMEM;
    t->meta_value = nv;
    size_t *nl = gls_grow(t->meta_line, &r->meta_cap[2], need, sizeof *nl);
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
    t->meta_line[t->nmeta] = r->lineno;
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
            char *nb = gls_grow(*buf, cap, n + 2, 1);
            if (!nb)
                return -2;
            *buf = nb;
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

static gls_status read_fp(FILE *fp, const char *path, const char *const *names,
                          const int *required, size_t ncols, int check_unknown,
                          const char *const *known, gls_table **out, gls_diag *diag);

/* The file at path through read_fp (check_unknown, known as there). */
static gls_status read_path(const char *path, const char *const *names, const int *required,
                            size_t ncols, int check_unknown, const char *const *known,
                            gls_table **out, gls_diag *diag)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot open: %s", strerror(errno));
        return GLS_EIO;
    }
    const gls_status st = read_fp(fp, path, names, required, ncols, check_unknown, known, out,
                                  diag);
    fclose(fp);
    return st;
}

gls_status gls_table_read(const char *path, const char *const *names,
                          const int *required, size_t ncols, gls_table **out,
                          gls_diag *diag)
{
    return read_path(path, names, required, ncols, 0, NULL, out, diag);
}

gls_status gls_table_read_known(const char *path, const char *const *names,
                                const int *required, size_t ncols,
                                const char *const *known, gls_table **out,
                                gls_diag *diag)
{
    return read_path(path, names, required, ncols, 1, known, out, diag);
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

/* What binary file the s (len bytes) begins like, or NULL where it is
 * text (no control bytes but tabs). */
static const char *binary_kind(const char *s, size_t len)
{
    static const struct {
        const char *magic;
        size_t off, n;
        const char *kind;
    } known[] = {{"\x89PNG", 0, 4, "a PNG image"},    {"\xff\xd8\xff", 0, 3, "a JPEG image"},
                 {"\x1a\x45\xdf\xa3", 0, 4, "a Matroska or WebM video"},
                 {"RIFF", 0, 4, "a RIFF file (AVI video or WAV audio)"},
                 {"ftyp", 4, 4, "an MP4 or QuickTime video"}, {"%PDF", 0, 4, "a PDF"},
                 {"II*", 0, 3, "a TIFF image"},     {"MM\0*", 0, 4, "a TIFF image"}};
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
        if (len >= known[i].off + known[i].n &&
            memcmp(s + known[i].off, known[i].magic, known[i].n) == 0)
            return known[i].kind;
    for (size_t i = 0; i < len; i++) {
        const unsigned char c = (unsigned char)s[i];
        if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f)
            return "binary data";
    }
    return NULL;
}

/* Says in diag why the header at line lineno lacks column name, with a
 * hint at the likely mistake. */
static void missing_column(gls_diag *diag, const char *path, size_t lineno,
                           const char *name, const char *s, size_t len,
                           size_t nf, const char *const *names, size_t ncols)
{
    const char *binary = binary_kind(s, len);
    gls_diag_at(diag, path, lineno, 0, binary ? NULL : name);
    char want[256] = "";
    size_t w = 0;
    for (size_t c = 0; c < ncols && w < sizeof want; c++)
        w += (size_t)snprintf(want + w, sizeof want - w, "%s%s", c ? "," : "",
                              names[c]);
    if (binary) {
        gls_diag_set(diag, "not a CSV table: the file begins like %s", binary);
    } else if (looks_numeric(s, len)) {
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

/* The optimal-string-alignment distance between a and b (one letter
 * changed, dropped, added or two neighbours swapped each count 1),
 * ignoring case; stops counting beyond 3. */
static size_t near_distance(const char *a, size_t na, const char *b,
                            size_t nb)
{
    enum { CAP = 64 };
    if (na >= CAP || nb >= CAP)
        return 3;
    size_t d[CAP + 1][CAP + 1];
    for (size_t i = 0; i <= na; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= na; i++) {
        for (size_t j = 1; j <= nb; j++) {
            const int ca = tolower((unsigned char)a[i - 1]);
            const int cb = tolower((unsigned char)b[j - 1]);
            size_t v = d[i - 1][j - 1] + (ca != cb);
            if (d[i - 1][j] + 1 < v)
                v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v)
                v = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && ca == tolower((unsigned char)b[j - 2]) &&
                tolower((unsigned char)a[i - 2]) == cb &&
                d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    }
    return d[na][nb] > 3 ? 3 : d[na][nb];
}

/* Returns the asked-for name that the header cell [nb, ne) misspells
 * (another case, or one letter off, two in names of six or more), or
 * NULL when the cell is an asked-for or known name or near none. */
static const char *misspelt(const table_reader *r, const char *nb,
                            const char *ne)
{
    const size_t n = (size_t)(ne - nb);
    if (r->known)
        for (const char *const *k = r->known; *k; k++)
            if (strlen(*k) == n && memcmp(*k, nb, n) == 0)
                return NULL;
    const char *best = NULL;
    size_t best_d = 3;
    for (size_t c = 0; c < r->ncols; c++) {
        const size_t len = strlen(r->names[c]);
        if (len == n && memcmp(r->names[c], nb, n) == 0)
            return NULL;
        const size_t d = near_distance(r->names[c], len, nb, n);
        const size_t bar = len >= 6 ? 2 : 1;
        if (d <= bar && (d < best_d || !best)) {
            best = r->names[c];
            best_d = d;
        }
    }
    return best;
}

/* The header row s (len bytes; [b, e) trimmed): maps the file's columns
 * to the names asked for, and checks that the required ones are there. */
static gls_status read_header(table_reader *r, const char *s, size_t len,
                              const char *b, const char *e)
{
    gls_table *t = r->t;
    size_t nf = 1;
    for (const char *c = s; c < s + len; c++)
        nf += *c == ',';
    if (nf > GLS_MAX_COLUMNS) {
        gls_diag_at(r->diag, r->path, r->lineno, 0, NULL);
        gls_diag_set(r->diag, "header has %zu columns, more than %d", nf,
                     GLS_MAX_COLUMNS);
        return GLS_EFORMAT;
    }
    r->map = malloc(nf * sizeof *r->map);
    if (!r->map)
        return GLS_ENOMEM;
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
        r->map[f] = -1;
        const char *near = r->check_near ? misspelt(r, nb, ne) : NULL;
        if (near) {
            gls_diag_at(r->diag, r->path, r->lineno, f + 1, NULL);
            gls_diag_set(r->diag, "unknown column '%.*s' (did you mean %s?)",
                         (int)(ne - nb), nb, near);
            return GLS_EFORMAT;
        }
        for (size_t c = 0; c < r->ncols; c++) {
            const char *name = r->names[c];
            if (strlen(name) != (size_t)(ne - nb) ||
                memcmp(name, nb, (size_t)(ne - nb)) != 0)
                continue;
            if (t->present[c]) {
                gls_diag_at(r->diag, r->path, r->lineno, f + 1, name);
                gls_diag_set(r->diag, "column %s appears twice (first as "
                             "column %zu)", name, t->column[c]);
                return GLS_EFORMAT;
            }
            t->present[c] = 1;
            t->column[c] = f + 1;
            r->map[f] = (long)c;
        }
        cb = ce + 1;
    }
    t->file_columns = nf;
    t->header_line = r->lineno;
    for (size_t c = 0; c < r->ncols; c++) {
        if (!t->present[c] &&
            (!r->required || r->required[c] == GLS_COL_REQUIRED)) {
            missing_column(r->diag, r->path, r->lineno, r->names[c], b,
                           (size_t)(e - b), nf, r->names, r->ncols);
            return GLS_EFORMAT;
        }
    }
    r->have_header = 1;
    return GLS_OK;
}

/* A data row s (len bytes): parses the asked-for cells and appends the
 * row to the table. */
static gls_status read_row(table_reader *r, const char *s, size_t len)
{
    gls_table *t = r->t;
    double *row = r->row;
    for (size_t c = 0; c < r->ncols; c++)
        row[c] = NAN;
    const char *cb = s;
    size_t f = 0;
    for (;;) {
        const char *ce = memchr(cb, ',', (size_t)(s + len - cb));
        const int last = ce == NULL;
        if (!ce)
            ce = s + len;
        if (f >= t->file_columns) {
            gls_diag_at(r->diag, r->path, r->lineno, f + 1, NULL);
            gls_diag_set(r->diag, "row has more cells than the header's %zu",
                         t->file_columns);
            return GLS_EFORMAT;
        }
        const long c = r->map[f];
        if (c >= 0) {
            const char *why = NULL;
            if (r->required && r->required[c] == GLS_COL_OPTIONAL_NAN &&
                is_nan_cell(cb, ce)) {
                row[c] = NAN;
            } else if (parse_number(cb, ce, &row[c], &why) != 0) {
                gls_diag_at(r->diag, r->path, r->lineno, f + 1, r->names[c]);
                gls_diag_set(r->diag, "%s", why);
                return GLS_EFORMAT;
            }
        }
        f++;
        if (last)
            break;
        cb = ce + 1;
    }
    if (f < t->file_columns) {
        gls_diag_at(r->diag, r->path, r->lineno, f + 1, NULL);
        gls_diag_set(r->diag, "row has %zu cells, the header %zu (short or "
                     "truncated row)", f, t->file_columns);
        return GLS_EFORMAT;
    }
    double *nd = gls_grow(t->data, &r->rows_cap, t->rows + 1,
                          r->nalloc * sizeof *nd);
    if (!nd)
        return GLS_ENOMEM;
    t->data = nd;
    size_t *nl = gls_grow(t->line, &r->line_cap, t->rows + 1, sizeof *nl);
    if (!nl)
        return GLS_ENOMEM;
    t->line = nl;
    if (r->ncols)
        memcpy(&t->data[t->rows * r->ncols], row, r->ncols * sizeof *row);
    t->line[t->rows] = r->lineno;
    t->rows++;
    return GLS_OK;
}

/* One line of the file (len bytes at s): binary check, byte-order mark,
 * blank, comment or metadata, header, or data. */
static gls_status read_one_line(table_reader *r, const char *s, size_t len)
{
    if (memchr(s, '\0', len)) {
        gls_diag_at(r->diag, r->path, r->lineno, 0, NULL);
        gls_diag_set(r->diag, "binary data (NUL byte): not a CSV text file");
        return GLS_EFORMAT;
    }
    if (r->lineno == 1 && len >= 3 && (unsigned char)s[0] == 0xEF &&
        (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) {
        s += 3;
        len -= 3;
    }
    const char *b = s, *e = s + len;
    trim(&b, &e);
    if (b == e)
        return GLS_OK;
    if (*b == '#')
        return add_meta(r, b + 1, (size_t)(e - b - 1));
    if (!r->have_header)
        return read_header(r, s, len, b, e);
    return read_row(r, s, len);
}

/* Allocates the table and copies the names asked for. */
static gls_status reader_start(table_reader *r)
{
    gls_table *t = r->t = calloc(1, sizeof *t);
    if (!t || !(t->names = calloc(r->nalloc, sizeof *t->names)) ||
        !(t->present = calloc(r->nalloc, sizeof *t->present)) ||
        !(t->column = calloc(r->nalloc, sizeof *t->column)) ||
        !(r->row = malloc(r->nalloc * sizeof *r->row)))
        return GLS_ENOMEM;
    t->cols = r->ncols;
    for (size_t c = 0; c < r->ncols; c++)
        if (!(t->names[c] = dup_range(r->names[c], strlen(r->names[c]))))
            return GLS_ENOMEM;
    return GLS_OK;
}

/* Reads fp line by line to its end. */
static gls_status reader_run(table_reader *r, FILE *fp)
{
    for (;;) {
        size_t len = 0;
        const int got = read_line(fp, &r->buf, &r->cap, &len);
        if (got < 0) {
            gls_diag_at(r->diag, r->path, r->lineno + 1, 0, NULL);
            if (got == -2)
                return GLS_ENOMEM;
            gls_diag_set(r->diag, "read error: %s",
                         errno ? strerror(errno) : "unknown");
            return GLS_EIO;
        }
        if (got == 0)
            break;
        r->lineno++;
        const gls_status st = read_one_line(r, r->buf, len);
        if (st != GLS_OK)
            return st;
    }
    if (!r->have_header) {
        gls_diag_at(r->diag, r->path, r->lineno, 0, NULL);
        gls_diag_set(r->diag, r->lineno == 0 ? "empty file"
                                             : "no header row (only comments "
                                               "or blank lines)");
        return GLS_ENODATA;
    }
    if (r->t->rows == 0) {
        gls_diag_at(r->diag, r->path, r->lineno, 0, NULL);
        gls_diag_set(r->diag, "header but no data rows");
        return GLS_ENODATA;
    }
    return GLS_OK;
}

static gls_status read_fp(FILE *fp, const char *path,
                          const char *const *names, const int *required,
                          size_t ncols, int check_near,
                          const char *const *known, gls_table **out,
                          gls_diag *diag)
{
    *out = NULL;
    table_reader r;
    memset(&r, 0, sizeof r);
    r.path = path;
    r.names = names;
    r.required = required;
    r.ncols = ncols;
    r.nalloc = ncols ? ncols : 1;
    r.diag = diag;
    r.check_near = check_near;
    r.known = known;
    gls_status st = reader_start(&r);
    if (st == GLS_OK)
        st = reader_run(&r, fp);
    if (st == GLS_ENOMEM) {
        gls_diag_at(diag, path, r.lineno, 0, NULL);
        gls_diag_set(diag, "out of memory");
    }
    free(r.buf);
    free(r.map);
    free(r.row);
    if (st != GLS_OK) {
        gls_table_free(r.t);
        return st;
    }
    *out = r.t;
    return GLS_OK;
}

gls_status gls_table_read_fp(FILE *fp, const char *path,
                             const char *const *names, const int *required,
                             size_t ncols, gls_table **out, gls_diag *diag)
{
    return read_fp(fp, path, names, required, ncols, 0, NULL, out, diag);
}

gls_status gls_table_read_fp_known(FILE *fp, const char *path,
                                   const char *const *names,
                                   const int *required, size_t ncols,
                                   const char *const *known, gls_table **out,
                                   gls_diag *diag)
{
    return read_fp(fp, path, names, required, ncols, 1, known, out, diag);
}
