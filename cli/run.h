/* glissando run: the batch (cmd_run.c) and its summary table and index
 * page (run_summary.c). */
#ifndef GLISSANDO_RUN_H
#define GLISSANDO_RUN_H

#include <stddef.h>

#include "pipeline.h"

/* One recording of a batch. */
typedef struct {
    pipeline_input in;
    char *input;   /* owned copy of in.input */
    char *side;    /* owned copy of in.side, or NULL */
    char *masks;   /* owned copy of in.masks, or NULL */
    char *name;    /* the folder's name under --out */
} run_item;

/* invert's side choices and "both" (cmd_report.c). */
extern const char *const cli_run_sides[];

/* Writes out/summary.csv and out/index.html from the items' folders,
 * each file only when its content changed (a batch with nothing to do
 * changes no file). Returns a CLI exit code (an error line on failure). */
int run_summary_write(const char *out, const run_item *items, size_t n);

#endif
