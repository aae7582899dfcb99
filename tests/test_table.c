/* Files (io): CSV tables with named columns (table.h), outputs written
 * whole or not at all (output.h) and schedule files (schedule_csv.h).
 * Each check against what SPEC §4 and the headers promise; the bad-input
 * corpus of trajectories is test_traj.c's. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "glissando/model.h"
#include "glissando/output.h"
#include "glissando/schedule.h"
#include "glissando/schedule_csv.h"
#include "glissando/table.h"
#include "testutil.h"

static char tmpdir[256];

/* Writes text to tmpdir/name; returns the path (static buffer). */
static const char *put_file(const char *name, const char *text)
{
    static char path[400];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fputs(text, fp) < 0 || fclose(fp) != 0) {
        perror(path);
        exit(1);
    }
    return path;
}

static double cell(const gls_table *t, size_t row, size_t col)
{
    return t->data[row * t->cols + col];
}

static void test_columns(void)
{
    /* Columns found by name in any order, one absent, others counted;
     * metadata kept, prose with '=' not taken for a pair. */
    const char *path = put_file("cols.csv",
        "# title: x = y is prose\n# fs_hz=100\n#  side = right \n"
        "b,extra,a\n1.5,zzz,2\n\n3e-3,, -4 \n");
    static const char *const names[] = {"a", "b", "c"};
    static const int req[] = {GLS_COL_REQUIRED, GLS_COL_REQUIRED,
                              GLS_COL_OPTIONAL};
    gls_table *t = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st = gls_table_read(path, names, req, 3, &t, &diag);
    CHECK(st == GLS_OK, "a table with reordered and extra columns (%s)",
          diag.message);
    if (st != GLS_OK)
        return;
    CHECK(t->rows == 2 && t->cols == 3 && t->file_columns == 3,
          "2 rows of 3 asked-for columns from a 3-column header");
    CHECK(t->present[0] && t->present[1] && !t->present[2] &&
              t->column[0] == 3 && t->column[1] == 1 && t->column[2] == 0,
          "columns found where the header has them");
    CHECK(cell(t, 0, 0) == 2.0 && cell(t, 0, 1) == 1.5 &&
              cell(t, 1, 0) == -4.0 && cell(t, 1, 1) == 3e-3 &&
              isnan(cell(t, 0, 2)),
          "cells parsed (blanks trimmed); an absent column reads NaN");
    CHECK(t->header_line == 4 && t->line[0] == 5 && t->line[1] == 7,
          "line numbers count comments and blank lines");
    CHECK(t->nmeta == 2 && strcmp(gls_table_meta(t, "fs_hz"), "100") == 0 &&
              strcmp(gls_table_meta(t, "side"), "right") == 0 &&
              gls_table_meta(t, "title: x") == NULL,
          "metadata: %zu pairs, trimmed; prose with '=' is no pair",
          t->nmeta);
    gls_table_free(t);
}

static void test_nan_cells(void)
{
    const char *path = put_file("nan.csv", "t,v\n0,NaN\n1, nan \n2,3\n");
    static const char *const names[] = {"t", "v"};
    int req[] = {GLS_COL_REQUIRED, GLS_COL_OPTIONAL_NAN};
    gls_table *t = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    CHECK(gls_table_read(path, names, req, 2, &t, &diag) == GLS_OK &&
              isnan(cell(t, 0, 1)) && isnan(cell(t, 1, 1)) &&
              cell(t, 2, 1) == 3.0,
          "GLS_COL_OPTIONAL_NAN reads 'nan' in any case as no value");
    gls_table_free(t);
    t = NULL;
    req[1] = GLS_COL_REQUIRED;
    gls_diag_clear(&diag);
    CHECK(gls_table_read(path, names, req, 2, &t, &diag) == GLS_EFORMAT &&
              diag.line == 2 && diag.column == 2 && t == NULL,
          "elsewhere 'nan' is refused at line 2, column 2: %s",
          diag.message);
}

/* Line endings: LF, CRLF, lone CR, and a byte-order mark, all alike. */
static void test_line_ends(void)
{
    static const char *const texts[] = {
        "t,v\n0,1\n1,2\n", "t,v\r\n0,1\r\n1,2\r\n", "t,v\r0,1\r1,2\r",
        "\xEF\xBB\xBFt,v\n0,1\n1,2"};
    static const char *const names[] = {"t", "v"};
    for (int k = 0; k < 4; k++) {
        const char *path = put_file("ends.csv", texts[k]);
        gls_table *t = NULL;
        gls_diag diag;
        gls_diag_clear(&diag);
        const gls_status st = gls_table_read(path, names, NULL, 2, &t, &diag);
        CHECK(st == GLS_OK && t->rows == 2 && cell(t, 1, 1) == 2.0,
              "line ends, case %d: 2 rows (%s)", k, diag.message);
        gls_table_free(t);
    }
}

/* From a stream, with the name the caller gives; and errors naming
 * line and column. */
static void test_stream_and_errors(void)
{
    static const char *const names[] = {"t", "v"};
    static const struct {
        const char *text;
        gls_status st;
        size_t line, col;
        const char *words;
    } cases[] = {
        {"", GLS_ENODATA, 0, 0, "empty file"},
        {"# only\n", GLS_ENODATA, 1, 0, "no header row"},
        {"t,v\n", GLS_ENODATA, 1, 0, "no data rows"},
        {"t,v,t\n0,1,2\n", GLS_EFORMAT, 1, 3, "appears twice"},
        {"t;v\n0;1\n", GLS_EFORMAT, 1, 0, "semicolons"},
        {"0,1\n1,2\n", GLS_EFORMAT, 1, 0, "numbers where the header"},
        {"t,v\n0,1\n1\n", GLS_EFORMAT, 3, 2, "short or truncated"},
        {"t,v\n0,1,2\n", GLS_EFORMAT, 2, 3, "more cells"},
        {"t,v\n0,1e999\n", GLS_EFORMAT, 2, 2, "overflows"},
        {"t,v\n0,abc\n", GLS_EFORMAT, 2, 2, "not a number"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const size_t len = strlen(cases[k].text);
        FILE *fp = len ? fmemopen((void *)(uintptr_t)cases[k].text, len, "r")
                       : fopen("/dev/null", "r");
        gls_table *t = NULL;
        gls_diag diag;
        gls_diag_clear(&diag);
        const gls_status st =
            gls_table_read_fp(fp, "<mem>", names, NULL, 2, &t, &diag);
        fclose(fp);
        CHECK(st == cases[k].st && t == NULL && diag.line == cases[k].line &&
                  diag.column == cases[k].col &&
                  strcmp(diag.file, "<mem>") == 0 &&
                  strstr(diag.message, cases[k].words) != NULL,
              "case %zu: %s at %s:%zu:%zu: %s", k, gls_strerror(st),
              diag.file, diag.line, diag.column, diag.message);
    }
    /* A NUL byte: binary, not text. */
    static const char nul[] = "t,v\n0,\0\n";
    FILE *fp = fmemopen((void *)(uintptr_t)nul, sizeof nul - 1, "r");
    gls_table *t = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    CHECK(gls_table_read_fp(fp, "<mem>", names, NULL, 2, &t, &diag) ==
                  GLS_EFORMAT && diag.line == 2 &&
              strstr(diag.message, "binary") != NULL,
          "a NUL byte is binary data at line 2: %s", diag.message);
    fclose(fp);
    gls_diag_clear(&diag);
    CHECK(gls_table_read("/nonexistent/x.csv", names, NULL, 2, &t, &diag) ==
              GLS_EIO && strcmp(diag.file, "/nonexistent/x.csv") == 0,
          "a missing file: GLS_EIO naming it");
}

/* Many rows: the growing arrays keep every row in order. */
static void test_many_rows(void)
{
    enum { N = 5000 };
    char path[400];
    snprintf(path, sizeof path, "%s/many.csv", tmpdir);
    FILE *fp = fopen(path, "w");
    fprintf(fp, "i,sq\n");
    for (int i = 0; i < N; i++)
        fprintf(fp, "%d,%d\n", i, i * i);
    fclose(fp);
    static const char *const names[] = {"sq", "i"};
    gls_table *t = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    int ok = gls_table_read(path, names, NULL, 2, &t, &diag) == GLS_OK &&
             t->rows == N;
    for (size_t r = 0; ok && r < N; r++)
        ok = cell(t, r, 1) == (double)r && cell(t, r, 0) == (double)(r * r) &&
             t->line[r] == r + 2;
    CHECK(ok, "%d rows read back in order, with their line numbers", N);
    gls_table_free(t);
}

static void test_output(void)
{
    char path[400], other[400];
    snprintf(path, sizeof path, "%s/out.txt", tmpdir);
    snprintf(other, sizeof other, "%s/./out.txt", tmpdir);
    gls_output o;
    gls_diag diag;
    gls_diag_clear(&diag);
    CHECK(gls_output_open(&o, path, &diag) == GLS_OK, "output opened");
    fputs("hello\n", o.fp);
    CHECK(tu_file_size(path) < 0, "nothing at the destination before commit");
    CHECK(gls_output_commit(&o, &diag) == GLS_OK && tu_file_size(path) == 6,
          "commit renames the whole file into place");
    CHECK(gls_output_same_file(path, other) && !gls_output_same_file(path, tmpdir)
              && !gls_output_same_file(path, "/nonexistent"),
          "gls_output_same_file: same file by another name, not a folder or "
          "a missing file");
    CHECK(gls_output_open(&o, path, &diag) == GLS_OK, "reopened");
    fputs("a longer text that must not arrive\n", o.fp);
    gls_output_abort(&o);
    CHECK(tu_file_size(path) == 6 && tu_no_tmp_files(tmpdir),
          "abort leaves the old file and no temporary file");
    snprintf(path, sizeof path, "%s/no/such/dir/x", tmpdir);
    gls_diag_clear(&diag);
    CHECK(gls_output_open(&o, path, &diag) == GLS_EIO &&
              strcmp(diag.file, path) == 0,
          "an output in a missing folder: GLS_EIO (%s)", diag.message);
}

/* Batches (gls_output_batch): the caller's, several at once, each all or
 * nothing, its folders gone again where it fails. */
static void test_output_batch(void)
{
    char a1[400], a2[400], dir[400], b1[400], c1[400];
    snprintf(a1, sizeof a1, "%s/batch_a1.txt", tmpdir);
    snprintf(a2, sizeof a2, "%s/batch_a2.txt", tmpdir);
    snprintf(dir, sizeof dir, "%s/batch_dir", tmpdir);
    snprintf(b1, sizeof b1, "%s/batch_dir/b1.txt", tmpdir);
    snprintf(c1, sizeof c1, "%s/batch_c1.txt", tmpdir);
    gls_diag diag;
    gls_diag_clear(&diag);
    CHECK(gls_output_batch_end(NULL, 1, &diag) == GLS_OK &&
              gls_output_batch_end(NULL, 0, &diag) == GLS_OK,
          "ending no batch: GLS_OK");
    gls_output_folder_made(NULL, tmpdir); /* nothing recorded */
    gls_output_batch *a = gls_output_batch_new(), *b = gls_output_batch_new();
    CHECK(a && b, "two batches at once");
    if (!a || !b) {
        gls_output_batch_end(a, 0, NULL);
        gls_output_batch_end(b, 0, NULL);
        return;
    }
    gls_output o;
    CHECK(gls_output_open_in(&o, a, a1, &diag) == GLS_OK && o.batch == a,
          "an output opened in a");
    fputs("one\n", o.fp);
    CHECK(gls_output_commit(&o, &diag) == GLS_OK && tu_file_size(a1) < 0,
          "its commit leaves nothing at the destination yet");
    CHECK(mkdir(dir, 0777) == 0, "a folder made for b");
    gls_output_folder_made(b, dir);
    CHECK(gls_output_open_in(&o, b, b1, &diag) == GLS_OK, "an output of b in it");
    fputs("b\n", o.fp);
    CHECK(gls_output_commit(&o, &diag) == GLS_OK, "b's output committed");
    CHECK(gls_output_open_in(&o, a, a2, &diag) == GLS_OK, "a second output of a");
    fputs("two\n", o.fp);
    CHECK(gls_output_commit(&o, &diag) == GLS_OK, "committed");
    CHECK(gls_output_open(&o, c1, &diag) == GLS_OK && !o.batch, "an output of none");
    fputs("c\n", o.fp);
    CHECK(gls_output_commit(&o, &diag) == GLS_OK && tu_file_size(c1) == 2,
          "... renamed by its commit, whatever batches are open");
    CHECK(gls_output_batch_end(b, 0, &diag) == GLS_OK && tu_file_size(b1) < 0 &&
              tu_file_size(dir) < 0,
          "b failed: its output removed, its folder too");
    CHECK(tu_file_size(a1) < 0 && tu_file_size(a2) < 0, "a's outputs still wait");
    CHECK(gls_output_batch_end(a, 1, &diag) == GLS_OK && tu_file_size(a1) == 4 &&
              tu_file_size(a2) == 4 && tu_no_tmp_files(tmpdir),
          "a succeeded: both in place, no temporary left");
    /* A rename that fails: the batch says which file, the rest go. */
    a = gls_output_batch_new();
    char gone[500] = "";
    CHECK(a && gls_output_open_in(&o, a, a1, &diag) == GLS_OK, "a new batch");
    if (!a)
        return;
    snprintf(gone, sizeof gone, "%s", o.tmp_path);
    fputs("replaced\n", o.fp);
    CHECK(gls_output_commit(&o, &diag) == GLS_OK, "committed");
    CHECK(gls_output_open_in(&o, a, a2, &diag) == GLS_OK, "another");
    fputs("replaced\n", o.fp);
    CHECK(gls_output_commit(&o, &diag) == GLS_OK, "committed");
    remove(gone);
    gls_diag_clear(&diag);
    CHECK(gls_output_batch_end(a, 1, &diag) == GLS_EIO && strcmp(diag.file, a1) == 0 &&
              tu_file_size(a1) == 4 && tu_file_size(a2) == 4 && tu_no_tmp_files(tmpdir),
          "a rename failed: GLS_EIO naming it, the older files kept (%s)",
          diag.message);
}

static void test_schedule_csv(void)
{
    const char *path = put_file("sched.csv",
        "# a schedule\ntime_s,Q,ps_cmH2O\n0,1,8\n0.5,2,16\n");
    gls_schedule *s = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    CHECK(gls_schedule_csv_read(path, &s, &diag) == GLS_OK,
          "schedule read (%s)", diag.message);
    if (s) {
        size_t cursor = 0;
        gls_schedule_value v;
        gls_schedule_eval(s, 0.5, &cursor, &v);
        CHECK_REL(v.ps_pa, 16.0 * GLS_PA_PER_CMH2O, 1e-12,
                  "Ps at the last knot, cm H2O to Pa");
        CHECK_REL(v.q, 2.0, 1e-12, "Q at the last knot");
        CHECK(fabs(gls_schedule_end_s(s) - 0.5) < 1e-12, "schedule ends at 0.5 s");
    }
    gls_schedule_free(s);
    path = put_file("sched_bad.csv", "time_s,Q,ps_cmH2O\n0,1,8\n0.5,1,-2\n");
    s = NULL;
    gls_diag_clear(&diag);
    CHECK(gls_schedule_csv_read(path, &s, &diag) == GLS_ERANGE && !s &&
              diag.line == 3 && strstr(diag.message, "ps_cmH2O = -2"),
          "a negative Ps is named at its line in the file's unit: %s",
          diag.message);
}

int main(void)
{
    tu_tmpdir_make(tmpdir, sizeof tmpdir, "test_table");
    test_columns();
    test_nan_cells();
    test_line_ends();
    test_stream_and_errors();
    test_many_rows();
    test_output();
    test_output_batch();
    test_schedule_csv();
    tu_tmpdir_remove(tmpdir);
    return tu_finish();
}
