/* Trajectory files (SPEC §4): every file of the bad-input corpus fails with
 * the status, line and column tests/data/bad_expect.txt states; good files
 * (BOM, CRLF, lone CR, one side, any column order, extra columns, metadata, small
 * jitter) read with exact values; writing and reading back is lossless;
 * every error path of the writer leaves no file. */
#include <dirent.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "glissando/traj.h"
#include "testutil.h"

#define SRC GLS_SOURCE_DIR "/tests/data"

static gls_status status_of(const char *name)
{
#define GLS_STATUS_NAME(sym, value, text)                                    \
    if (strcmp(name, &(#sym)[4]) == 0) /* past "GLS_" */                 \
        return sym;
    GLS_STATUS_LIST(GLS_STATUS_NAME)
#undef GLS_STATUS_NAME
    return GLS_OK;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* The corpus files too large to commit; the same recipes as in
 * tests/test_cli_bad_input.sh. */
static int generate(const char *dir, const char *name, char *path, size_t cap)
{
    snprintf(path, cap, "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    if (!fp)
        return -1;
    if (strcmp(name, "long_line.csv") == 0) {
        /* A 3 MB cell where a number should be. */
        fputs("time_s,left_mm,right_mm\n0.0000000,0.1,0.2\n0.0002500,1", fp);
        for (int i = 0; i < 3000000; i++)
            fputc('0', fp);
        fputs(",0.2\n", fp);
    } else if (strcmp(name, "many_columns.csv") == 0) {
        fputs("time_s,left_mm,right_mm", fp);
        for (int c = 4; c <= 100000; c++)
            fprintf(fp, ",c%d", c);
        fputs("\n0,0.1,0.2\n", fp);
    } else if (strcmp(name, "wide_row.csv") == 0) {
        fputs("time_s,left_mm,right_mm\n0.0000000,0.1,0.2\n0.0002500", fp);
        for (int c = 2; c <= 100000; c++)
            fputs(",0.1", fp);
        fputc('\n', fp);
    } else {
        fclose(fp);
        return -1;
    }
    return fclose(fp) == 0 ? 0 : -1;
}

static int listed(char names[][64], size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(names[i], name) == 0)
            return 1;
    return 0;
}

static void bad_corpus(const char *tmp)
{
    FILE *m = fopen(SRC "/bad_expect.txt", "r");
    CHECK(m != NULL, "manifest bad_expect.txt opens");
    if (!m)
        return;
    char line[512];
    static char names[128][64];
    size_t count = 0;
    while (fgets(line, sizeof line, m)) {
        char name[64], status[32], gen[8];
        size_t want_line, want_col;
        int used = 0;
        if (line[0] == '#' ||
            sscanf(line, "%63s %31s %zu %zu %7s %n", name, status, &want_line,
                   &want_col, gen, &used) != 5)
            continue;
        char *words = line + used;
        words[strcspn(words, "\n")] = '\0';
        if (count < 128)
            snprintf(names[count++], sizeof names[0], "%s", name);
        char path[1024];
        if (strcmp(gen, "gen") == 0) {
            if (generate(tmp, name, path, sizeof path) != 0) {
                CHECK(0, "%s: generated", name);
                continue;
            }
        } else {
            snprintf(path, sizeof path, "%s/bad/%s", SRC, name);
        }
        const gls_status want = status_of(status);
        gls_traj *t = (gls_traj *)1;
        gls_diag d;
        gls_diag_clear(&d);
        const gls_status st = gls_traj_read(path, &t, &d);
        CHECK(st == want && t == NULL && want != GLS_OK,
              "%s: %s (want %s), %s:%zu:%zu %s: %s", name, gls_strerror(st),
              status, d.file, d.line, d.column, d.column_name, d.message);
        CHECK(d.line == want_line && d.column == want_col &&
                  strcmp(d.file, path) == 0,
              "%s: diag names line %zu column %zu (want %zu, %zu) of the file",
              name, d.line, d.column, want_line, want_col);
        CHECK(strstr(d.message, words) != NULL, "%s: message says '%s'", name,
              words);
        gls_traj_free(t == (gls_traj *)1 ? NULL : t);
        if (strcmp(gen, "gen") == 0)
            unlink(path);
    }
    fclose(m);
    CHECK(count >= 28, "manifest lists %zu corpus files", count);
    /* Every stored corpus file is in the manifest, so none goes unchecked. */
    DIR *dir = opendir(SRC "/bad");
    CHECK(dir != NULL, "corpus folder opens");
    if (!dir)
        return;
    struct dirent *e;
    while ((e = readdir(dir)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        CHECK(listed(names, count, e->d_name), "corpus file %s is in the "
              "manifest", e->d_name);
    }
    closedir(dir);
}

/* The three-sample recording all good files hold: 4 kHz, left 0.1, 0.125,
 * 0.15 mm and right 0.2, 0.25, 0.3 mm. */
static void check_good(const char *name, int has_left, int has_right,
                       int exact_fs)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/good/%s", SRC, name);
    gls_traj *t = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_traj_read(path, &t, &d);
    CHECK(st == GLS_OK, "%s reads: %s %s:%zu:%zu %s", name, gls_strerror(st),
          d.file, d.line, d.column, d.message);
    if (st != GLS_OK)
        return;
    static const double left[] = {0.1e-3, 0.125e-3, 0.15e-3};
    static const double right[] = {0.2e-3, 0.25e-3, 0.3e-3};
    static const double times[] = {0.0, 0.00025, 0.0005};
    int ok = t->n == 3 && (t->side_m[0] != NULL) == has_left &&
             (t->side_m[1] != NULL) == has_right;
    for (size_t k = 0; ok && k < 3; k++) {
        /* Times are the file's numbers; distances are mm x 1e-3, equal to
         * the m literal within rounding (1e-15 relative: nothing). */
        ok &= t->t_s[k] == times[k];
        if (has_left)
            ok &= fabs(t->side_m[0][k] - left[k]) <= 1e-15 * left[k];
        if (has_right)
            ok &= fabs(t->side_m[1][k] - right[k]) <= 1e-15 * right[k];
    }
    CHECK(ok, "%s: 3 samples, sides %d/%d, exact times and distances", name,
          has_left, has_right);
    if (exact_fs)
        CHECK(t->fs_hz == 4000.0, "%s: fs_hz = 4000 exactly (metadata): %.17g",
              name, t->fs_hz);
    else
        CHECK_REL(t->fs_hz, 4000.0, 1e-12, "fs_hz from the time column");
    gls_traj_free(t);
}

static int read_ok(const char *path, gls_traj **t)
{
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_traj_read(path, t, &d);
    if (st != GLS_OK)
        printf("  read %s: %s: %s:%zu:%zu %s\n", path, gls_strerror(st),
               d.file, d.line, d.column, d.message);
    return st == GLS_OK;
}

static void good_files(void)
{
    check_good("bom.csv", 1, 1, 0);
    check_good("crlf.csv", 1, 1, 1);
    check_good("cr_only.csv", 1, 1, 1);
    check_good("left_only.csv", 1, 0, 0);
    check_good("right_only.csv", 0, 1, 0);
    check_good("reordered.csv", 1, 1, 0);
    check_good("extra_columns.csv", 1, 1, 0);
    check_good("metadata.csv", 1, 1, 1);

    gls_traj *t = NULL;
    if (read_ok(SRC "/good/metadata.csv", &t)) {
        const char *subject = gls_traj_meta(t, "subject");
        const char *late = gls_traj_meta(t, "late");
        CHECK(t->nmeta == 4 && strcmp(t->meta_key[0], "fs_hz") == 0 &&
                  strcmp(t->meta_key[2], "mm_per_px") == 0,
              "metadata kept in file order: %zu pairs", t->nmeta);
        CHECK(subject && strcmp(subject, "FN003") == 0 && late &&
                  strcmp(late, "yes") == 0 && !gls_traj_meta(t, "a free"),
              "'# key = value' trimmed, prose with '=' is not metadata, "
              "comments among the rows count");
        gls_traj_free(t);
    }
    t = NULL;
    if (read_ok(SRC "/good/jitter.csv", &t)) {
        CHECK(t->n == 5, "steps within 8e-4 of the typical step are uniform");
        gls_traj_free(t);
    }
}

/* Write then read: the same samples and metadata. */
static void round_trip(const char *tmp)
{
    char out[1024];
    snprintf(out, sizeof out, "%s/rt.csv", tmp);
    gls_traj *a = NULL, *b = NULL;
    if (!read_ok(SRC "/good/metadata.csv", &a))
        return;
    const char *comments[] = {"written by test_traj", "note=round trip"};
    gls_diag d;
    gls_diag_clear(&d);
    gls_status st = gls_traj_write(out, a, comments, 2, NULL, &d);
    CHECK(st == GLS_OK, "write: %s %s", gls_strerror(st), d.message);
    if (st == GLS_OK && read_ok(out, &b)) {
        int same = b->n == a->n && b->fs_hz == a->fs_hz;
        for (size_t k = 0; same && k < a->n; k++)
            for (int s = 0; s < 2; s++)
                same &= a->t_s[k] == b->t_s[k] &&
                        a->side_m[s][k] == b->side_m[s][k];
        CHECK(same, "write then read gives the same samples bit for bit");
        const char *note = gls_traj_meta(b, "note");
        const char *subject = gls_traj_meta(b, "subject");
        CHECK(strcmp(b->meta_key[0], "fs_hz") == 0 && subject &&
                  strcmp(subject, "FN003") == 0 && note &&
                  strcmp(note, "round trip") == 0,
              "metadata survive, fs_hz first, comments may carry metadata");
        size_t fs_lines = 0;
        for (size_t i = 0; i < b->nmeta; i++)
            fs_lines += strcmp(b->meta_key[i], "fs_hz") == 0;
        CHECK(fs_lines == 1, "one fs_hz line, not the read one repeated");
    }
    gls_traj_free(b);
    gls_traj_free(a);
}

/* Refusals of the writer, on c (1000 samples at 30 kHz, right side):
 * nothing is written, not even a temporary file. extra1, extra2: 1000
 * values each. */
static void writer_refusals(const char *tmp, gls_traj *c, const double *extra1,
                            const double *extra2)
{
    char out[1024];
    snprintf(out, sizeof out, "%s/rt.csv", tmp);
    gls_diag d;
    gls_status st;
    char bad_out[1024];
    snprintf(bad_out, sizeof bad_out, "%s/refused.csv", tmp);
    const gls_traj_column clash[] = {{"right_mm", extra1, NULL}};
    const gls_traj_column twice[] = {{"x", extra1, NULL}, {"x", extra2, NULL}};
    const gls_traj_column fmt_int[] = {{"x", extra1, "%d"}};
    const gls_traj_column fmt_two[] = {{"x", extra1, "%f %f"}};
    const gls_traj_column comma[] = {{"a,b", extra1, NULL}};
    const char *nl[] = {"two\nlines"};
    const char *fs_wrong[] = {"fs_hz=44100"};
    struct {
        const char *what;
        const gls_traj_column *cols;
        size_t ncols;
        const char *const *comments;
        size_t ncomments;
    } cases[] = {
        {"extra column named like a side", clash, 1, NULL, 0},
        {"two extra columns with one name", twice, 2, NULL, 0},
        {"format for an int", fmt_int, 1, NULL, 0},
        {"format with two conversions", fmt_two, 1, NULL, 0},
        {"comma in a column name", comma, 1, NULL, 0},
        {"line break in a comment", NULL, 0, nl, 1},
        {"comment fs_hz disagreeing", NULL, 0, fs_wrong, 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gls_diag_clear(&d);
        st = gls_traj_write_columns(bad_out, c, cases[i].comments,
                                    cases[i].ncomments, cases[i].cols,
                                    cases[i].ncols, NULL, &d);
        CHECK(st == GLS_EINVAL && !exists(bad_out) && d.message[0],
              "refused: %s (%s)", cases[i].what, d.message);
    }
    c->side_m[1][500] = -1e-6;
    st = gls_traj_write(bad_out, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out), "refused: negative distance");
    c->side_m[1][500] = NAN;
    st = gls_traj_write(bad_out, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out), "refused: NaN distance");
    c->side_m[1][500] = 0.0;
    c->t_s[10] = c->t_s[9];
    st = gls_traj_write(bad_out, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out), "refused: time not increasing");
    c->t_s[10] = 10.0 / 30000.0;
    c->n = 1;
    st = gls_traj_write(bad_out, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out), "refused: a single sample");
    c->n = 1000;
    char nodir[1024];
    snprintf(nodir, sizeof nodir, "%s/no/such/dir/x.csv", tmp);
    st = gls_traj_write(nodir, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EIO && strstr(d.message, "cannot create"),
          "unwritable destination: %s", d.message);

    /* The writer never writes what the reader refuses. */
    c->t_s[10] += 0.5 / 30000.0;
    st = gls_traj_write(bad_out, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out), "refused: a 50 %% gap in time");
    c->t_s[10] = 10.0 / 30000.0;
    c->fs_hz = 29000.0;
    st = gls_traj_write(bad_out, c, NULL, 0, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out),
          "refused: fs_hz 3 %% off the time column");
    c->fs_hz = 30000.0;
    const char *fs_unit[] = {"fs_hz=30000 Hz"};
    st = gls_traj_write(bad_out, c, fs_unit, 1, NULL, &d);
    CHECK(st == GLS_EINVAL && !exists(bad_out),
          "refused: a comment 'fs_hz=30000 Hz' the reader would not parse");
}

/* What the writer writes at the edges of the format reads back. */
static void writer_edges(const char *tmp)
{
    char out[1024];
    snprintf(out, sizeof out, "%s/rt.csv", tmp);
    gls_diag d;
    gls_status st;
    /* Times at the edge of the tolerance (steps alternately 0.9e-3 long and
     * short, around 1 us, from t = 1000 s: 9 decimals would round them
     * off) and distances of 1e300 mm (a 308-digit cell): still read back. */
    gls_traj *e = NULL;
    if (gls_traj_alloc(&e, 64, 1e6, 1, 0) == GLS_OK) {
        for (size_t k = 0; k < 64; k++) {
            e->t_s[k] = 1000.0 + (double)k * 1e-6 +
                        (k % 2 ? 0.45e-3 * 1e-6 : 0.0);
            e->side_m[0][k] = k == 7 ? 1e297 : 1e-4;
        }
        gls_diag_clear(&d);
        st = gls_traj_write(out, e, NULL, 0, NULL, &d);
        gls_traj *f = NULL;
        CHECK(st == GLS_OK && read_ok(out, &f) && f->n == 64 &&
                  f->side_m[0][7] == 1e297,
              "edge-of-tolerance times at t = 1000 s and 1e300 mm read back "
              "(%s)", d.message);
        gls_traj_free(f);
        gls_traj_free(e);
    }

}

/* Extra columns, and a rate whose step (33.3 us) is no round decimal
 * (at 7 decimals rounding would jitter it by 0.3 %, beyond the reader's
 * 0.1 %); then the writer's refusals and the metadata setters on the
 * same trajectory. */
static void extra_columns(const char *tmp)
{
    char out[1024];
    snprintf(out, sizeof out, "%s/rt.csv", tmp);
    gls_traj *b = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_traj *c = NULL;
    gls_status st = gls_traj_alloc(&c, 1000, 30000.0, 0, 1);
    CHECK(st == GLS_OK && c->side_m[0] == NULL && c->t_s[999] == 999.0 / 30000,
          "alloc: right side only, t = k / fs");
    double extra1[1000], extra2[1000];
    for (size_t k = 0; k < 1000; k++) {
        c->side_m[1][k] = 1e-4 * (1.0 + sin(0.01 * (double)k));
        extra1[k] = (double)k;
        extra2[k] = -0.5 * (double)k;
    }
    const gls_traj_column cols[] = {{"frame", extra1, "%.0f"},
                                    {"area_mm2", extra2, NULL}};
    st = gls_traj_write_columns(out, c, NULL, 0, cols, 2, NULL, &d);
    CHECK(st == GLS_OK, "write_columns: %s %s", gls_strerror(st), d.message);
    if (st == GLS_OK && read_ok(out, &b)) {
        double worst = 0.0;
        for (size_t k = 0; k < 1000; k++)
            worst = fmax(worst, fabs(b->side_m[1][k] - c->side_m[1][k]));
        CHECK(b->n == 1000 && b->side_m[0] == NULL && b->fs_hz == 30000.0 &&
                  worst <= 0.5e-9,
              "30 kHz with extra columns reads back, distances within 0.5 nm "
              "(%.3g m)", worst);
    }
    FILE *fp = fopen(out, "r");
    char header[256] = "";
    while (fp && fgets(header, sizeof header, fp) && header[0] == '#')
        ;
    if (fp)
        fclose(fp);
    CHECK(strcmp(header, "time_s,right_mm,frame,area_mm2\n") == 0,
          "header lists the extra columns after the sides");
    gls_traj_free(b);
    b = NULL;

    writer_refusals(tmp, c, extra1, extra2);
    writer_edges(tmp);
    /* Metadata setters. */
    CHECK(gls_traj_meta_set(c, "k", "1") == GLS_OK &&
              gls_traj_meta_set(c, "k", "2") == GLS_OK && c->nmeta == 1 &&
              strcmp(gls_traj_meta(c, "k"), "2") == 0,
          "meta_set replaces in place");
    CHECK(gls_traj_meta_set(c, "a b", "1") == GLS_EINVAL &&
              gls_traj_meta_set(c, "", "1") == GLS_EINVAL &&
              gls_traj_meta_set(c, "k=", "1") == GLS_EINVAL &&
              gls_traj_meta_set(c, "k", "x\ny") == GLS_EINVAL &&
              c->nmeta == 1,
          "meta_set refuses keys the reader would not read back");
    /* Many keys: the metadata arrays grow and keep every pair. */
    int all = 1;
    for (int k = 0; k < 40; k++) {
        char key[16], value[16];
        snprintf(key, sizeof key, "key%d", k);
        snprintf(value, sizeof value, "%d", k * k);
        all &= gls_traj_meta_set(c, key, value) == GLS_OK;
    }
    for (int k = 0; k < 40 && all; k++) {
        char key[16], value[16];
        snprintf(key, sizeof key, "key%d", k);
        snprintf(value, sizeof value, "%d", k * k);
        all &= gls_traj_meta(c, key) && strcmp(gls_traj_meta(c, key), value) == 0;
    }
    CHECK(all && c->nmeta == 41, "40 keys set one by one, all kept (%zu pairs)",
          c->nmeta);
    gls_traj_free(c);

    gls_traj *z = (gls_traj *)1;
    CHECK(gls_traj_alloc(&z, 0, 1000.0, 1, 1) == GLS_EINVAL && z == NULL &&
              gls_traj_alloc(&z, 10, 0.0, 1, 1) == GLS_EINVAL &&
              gls_traj_alloc(&z, 10, NAN, 1, 1) == GLS_EINVAL &&
              gls_traj_alloc(&z, 10, 1000.0, 0, 0) == GLS_EINVAL,
          "alloc refuses n = 0, bad rates and no side");
    gls_traj_free(NULL);
}

static void streams(void)
{
    static const char text[] =
        "# fs_hz=2000\ntime_s,left_mm\n0,1\n0.0005,2\n0.001,3\n";
    FILE *fp = fmemopen((void *)text, sizeof text - 1, "r");
    gls_traj *t = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_traj_read_fp(fp, "<memory>", &t, &d);
    CHECK(st == GLS_OK && t->n == 3 && t->fs_hz == 2000.0 &&
              t->side_m[0][2] == 3e-3,
          "read from a stream: %s", d.message);
    gls_traj_free(t);
    fclose(fp);
    static const char bad[] = "time_s,left_mm\n0,1\n0.0005,x\n";
    fp = fmemopen((void *)bad, sizeof bad - 1, "r");
    gls_diag_clear(&d);
    CHECK(gls_traj_read_fp(fp, "<memory>", &t, &d) == GLS_EFORMAT &&
              strcmp(d.file, "<memory>") == 0 && d.line == 3 && d.column == 2,
          "stream errors name the stream: %s:%zu:%zu", d.file, d.line,
          d.column);
    fclose(fp);
    gls_diag_clear(&d);
    CHECK(gls_traj_read("/nonexistent/traj.csv", &t, &d) == GLS_EIO &&
              strstr(d.message, "cannot open"),
          "missing file: %s", d.message);
}

int main(void)
{
    char tmp[] = "/tmp/test_traj_XXXXXX";
    if (!mkdtemp(tmp)) {
        perror("mkdtemp");
        return 1;
    }
    bad_corpus(tmp);
    good_files();
    round_trip(tmp);
    extra_columns(tmp);
    streams();
    char p[1024];
    snprintf(p, sizeof p, "%s/rt.csv", tmp);
    unlink(p);
    rmdir(tmp);
    return tu_finish();
}
