/* glissando — files: CSV tables with named columns, schedules, and
 * outputs written whole or not at all.
 *
 * CSV as in SPEC §4: lines starting with '#' are comments, and
 * '# key=value' comments are metadata; the first other line is the header;
 * cells are separated by commas; lines end in LF, CRLF or a lone CR, and
 * a UTF-8 byte-order mark is accepted; blank lines are skipped. Every error names the file, the
 * line and (where there is one) the column in the caller's gls_diag. */
#ifndef GLISSANDO_IO_H
#define GLISSANDO_IO_H

#include <stddef.h>
#include <stdio.h>

#include "glissando/schedule.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A numeric table: the columns asked for, as doubles. */
typedef struct {
    size_t rows;          /* data rows */
    size_t cols;          /* columns asked for (see gls_table_read) */
    char **names;         /* cols column names */
    int *present;         /* cols flags: non-zero if the file has it */
    double *data;         /* rows x cols, row-major; NaN where absent */
    size_t *line;         /* rows source line numbers (1-based) */
    size_t nmeta;         /* metadata pairs from '# key=value' lines */
    char **meta_key;
    char **meta_value;
    size_t file_columns;  /* columns in the file's header */
    size_t header_line;   /* 1-based line number of the header row */
    size_t *column;       /* cols: 1-based column of each asked-for name in
                             the file, 0 where absent */
    size_t *meta_line;    /* nmeta: line number of each metadata pair */
} gls_table;

/* Flags for gls_table_read's required array. */
enum {
    GLS_COL_OPTIONAL = 0,     /* may be absent */
    GLS_COL_REQUIRED = 1,     /* must be present */
    GLS_COL_OPTIONAL_NAN = 2  /* may be absent, and a cell may read "nan"
                                 for "no value" (as glissando writes where
                                 a frame has none, e.g. f0 when unvoiced) */
};

/* Reads the CSV file path into *out, parsing the ncols columns named in
 * names as finite numbers (columns in any order; other columns are only
 * counted). Columns flagged GLS_COL_REQUIRED in required (NULL: all
 * required) must exist; GLS_COL_OPTIONAL_NAN columns accept "nan".
 * Returns GLS_OK; GLS_EIO if the file cannot be read; GLS_EFORMAT or
 * GLS_ENODATA with file, line, column and message in diag for malformed
 * content; GLS_ENOMEM. Free *out with gls_table_free. */
gls_status gls_table_read(const char *path, const char *const *names,
                          const int *required, size_t ncols, gls_table **out,
                          gls_diag *diag);

/* As gls_table_read, from the open stream fp (read to its end, not
 * closed); name is what diag reports as the file (e.g. "<stdin>"). */
gls_status gls_table_read_fp(FILE *fp, const char *name,
                             const char *const *names, const int *required,
                             size_t ncols, gls_table **out, gls_diag *diag);

/* Frees t; NULL is allowed. */
void gls_table_free(gls_table *t);

/* Returns the value of metadata key, or NULL if absent; owned by t. */
const char *gls_table_meta(const gls_table *t, const char *key);

/* Reads a schedule CSV (SPEC §4: time_s,Q,ps_cmH2O[,q_asym]) into *out.
 * Returns as gls_table_read, or GLS_ERANGE for bad values (diag names the
 * line and column). Free with gls_schedule_free. */
gls_status gls_schedule_read_csv(const char *path, gls_schedule **out,
                                 gls_diag *diag);

/* An output file written to a temporary name beside its destination and
 * renamed over it only on gls_output_commit. */
typedef struct {
    FILE *fp;             /* write here */
    char *path;           /* destination */
    char *tmp_path;       /* temporary file */
} gls_output;

/* Opens a temporary file for destination path. Returns GLS_OK or GLS_EIO
 * (diag says why). Pair with gls_output_commit or gls_output_abort. */
gls_status gls_output_open(gls_output *o, const char *path, gls_diag *diag);

/* Flushes, closes and renames the temporary file to its destination.
 * Returns GLS_OK or GLS_EIO (the temporary file is then removed). */
gls_status gls_output_commit(gls_output *o, gls_diag *diag);

/* Closes and removes the temporary file; safe after a failed open. */
void gls_output_abort(gls_output *o);

/* Returns non-zero if paths a and b name the same existing file. */
int gls_same_file(const char *a, const char *b);

#ifdef __cplusplus
}
#endif

#endif
