/* glissando — CSV tables with named columns.
 *
 * CSV as in SPEC §4: lines starting with '#' are comments, and
 * '# key=value' comments are metadata; the first other line is the header;
 * cells are separated by commas; lines end in LF, CRLF or a lone CR, and
 * a UTF-8 byte-order mark is accepted; blank lines are skipped. Every
 * error names the file, the line and (where there is one) the column in
 * the caller's gls_diag. */
#ifndef GLISSANDO_TABLE_H
#define GLISSANDO_TABLE_H

#include <stddef.h>
#include <stdio.h>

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

/* As gls_table_read and gls_table_read_fp, and a header cell that is
 * neither one of names nor one of known (a NULL-terminated list of the
 * further columns the file may hold; NULL: none) but misspells one of
 * names (another case, one letter changed, dropped, added or two
 * swapped; two such slips in names of six letters or more) is an error
 * naming the column and the name meant ("unknown column 'lfet_mm' (did
 * you mean left_mm?)"): a misspelt column is never silently ignored.
 * Other columns are counted, as gls_table_read does. */
gls_status gls_table_read_known(const char *path, const char *const *names,
                                const int *required, size_t ncols,
                                const char *const *known, gls_table **out,
                                gls_diag *diag);
gls_status gls_table_read_fp_known(FILE *fp, const char *name,
                                   const char *const *names,
                                   const int *required, size_t ncols,
                                   const char *const *known, gls_table **out,
                                   gls_diag *diag);

/* Frees t; NULL is allowed. */
void gls_table_free(gls_table *t);

/* Returns the value of metadata key, or NULL if absent; owned by t. */
const char *gls_table_meta(const gls_table *t, const char *key);

#ifdef __cplusplus
}
#endif

#endif
