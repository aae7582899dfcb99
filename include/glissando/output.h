/* glissando — output files written whole or not at all: a temporary file
 * beside the destination, renamed over it only when everything is
 * written, so a failed run never leaves half a file behind. */
#ifndef GLISSANDO_OUTPUT_H
#define GLISSANDO_OUTPUT_H

#include <stdio.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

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

/* Returns non-zero if paths a and b name the same existing file (an
 * output about to overwrite an input, say). */
int gls_output_same_file(const char *a, const char *b);

#ifdef __cplusplus
}
#endif

#endif
