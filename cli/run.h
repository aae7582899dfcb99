/* glissando run: the batch (cmd_run.c), its summary table and index page
 * (run_summary.c), and its parts on a cluster: shards, their records and
 * the merge (run_shard.c). */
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
    char *stamp;   /* owned: what its folder must be finished for
                      (pipeline_stamp), or NULL: any status will do */
    unsigned long shard; /* its shard (1..N) in a sharded batch, else 0 */
} run_item;

/* invert's side choices and "both" (cmd_report.c). */
extern const char *const cli_run_sides[];

/* Writes out/summary.csv and out/index.html from the items' folders,
 * each file only when its content changed (a batch with nothing to do
 * changes no file). A folder counts as finished when its status.txt is
 * there (and, where the item has a stamp, begins with it); the row of an
 * item without one says so. Returns a CLI exit code (an error line on
 * failure). The same for a batch run at once and for one merged from its
 * shards. */
int run_summary_write(const char *out, const run_item *items, size_t n);

/* Returns 1 if the item's folder under out is finished (see
 * run_summary_write), else 0. */
int run_item_finished(const char *out, const run_item *it);

/* ---- Shards: a batch in N disjoint parts, merged afterwards ---- */

/* A part of a batch: the i-th of n (1 <= i <= n); n == 0: all of it. */
typedef struct {
    unsigned long i, n;
} run_shard;

/* The most shards a batch is cut into. */
#define RUN_SHARDS_MAX 100000UL

/* Parses "I/N" (the option's text) into *sh. Returns 0, or -1 after one
 * error line. */
int run_shard_parse(const char *text, run_shard *sh);

/* Inside a Slurm array task (SLURM_ARRAY_TASK_ID set): the shard from
 * SLURM_ARRAY_TASK_ID, _MIN and _MAX (or _COUNT), said in one note on
 * stderr. Returns 1 with *sh set, 0 outside an array task, -1 after one
 * error line (an array that is not a range without gaps). */
int run_shard_from_slurm(run_shard *sh);

/* The shard (1..n) of the recording input: the shard of highest
 * rendezvous weight for the recording's name (its file name; an image
 * sequence's pattern with its folder's), so that a recording falls in
 * the same shard whatever the order of listing and whatever else the
 * batch holds. */
unsigned long run_shard_of(const char *input, unsigned long n);

/* Returns 1 if name (an entry of a batch's folder) is a shard record's,
 * "shard-I-of-N.txt". */
int run_shard_record_name(const char *name);

/* Writes out/shard-I-of-N.txt, the record of shard sh: every item of the
 * batch (its shard, kind, name, input and stamp) and the log lines of
 * the record written before (kept) followed by log (may be NULL).
 * Returns a CLI exit code (an error line on failure). */
int run_shard_record_write(const char *out, const run_shard *sh,
                           const run_item *items, size_t n, const char *log);

/* Reads the batch from the shard records of out into *items (n of them,
 * each with its stamp from its own shard's record where there is one;
 * free with run_items_free), their shard count into *nshards, and their
 * log lines, in shard order, into *log (malloc'ed). Returns 0, 1 when
 * out holds no record, or -1 after one error line (records of different
 * shard counts or batches, an unreadable record). */
int run_shard_records_read(const char *out, run_item **items, size_t *n,
                           unsigned long *nshards, char **log);

/* Frees n items and their array. */
void run_items_free(run_item *items, size_t n);

#endif
