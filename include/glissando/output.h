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

/* Opens a temporary file for destination path (path.tmp-XXXXXX beside it,
 * or .gls-tmp-XXXXXX in its folder where path's name is too long for
 * that), mode 0666 less the umask. Returns GLS_OK or GLS_EIO (diag says
 * why; also when path exists and is not a regular file: a FIFO, device or
 * folder is never replaced). Pair with gls_output_commit or gls_output_abort. */
gls_status gls_output_open(gls_output *o, const char *path, gls_diag *diag);

/* Flushes, closes and renames the temporary file to its destination
 * (under gls_output_hold: closes it, and gls_output_release renames it).
 * Returns GLS_OK or GLS_EIO (the temporary file is then removed). */
gls_status gls_output_commit(gls_output *o, gls_diag *diag);

/* Closes and removes the temporary file; safe after a failed open. */
void gls_output_abort(gls_output *o);

/* Holds the renames of every output committed from now on (a run whose
 * outputs are all written or none): gls_output_commit then only closes the
 * complete temporary file, and gls_output_release renames them all
 * (commit non-zero) or removes them all (commit 0). Process-wide, for a
 * program's run; not for use from several threads. */
void gls_output_hold(void);

/* Ends gls_output_hold: renames the held temporaries over their
 * destinations in the order committed (commit non-zero; GLS_EIO with diag
 * naming the file if one fails, the rest then removed) or removes them
 * (commit 0), and removes the empty folders of gls_output_folder_made on
 * failure. Returns GLS_OK or GLS_EIO. */
gls_status gls_output_release(int commit, gls_diag *diag);

/* Removes every temporary file of an output not yet committed or
 * released, and every registered temporary folder with its files.
 * Async-signal-safe (unlink(2), and for folders open, getdents64,
 * unlinkat, rmdir): for a SIGINT or SIGTERM
 * handler, so that an interrupted run leaves no temporary behind while the
 * older outputs stay intact. */
void gls_output_remove_temporaries(void);

/* Records that folder dir was made for this run's outputs (a figure
 * folder, a batch's per-recording folder; the name is copied): where it
 * is still empty, gls_output_release(0) and gls_output_remove_temporaries
 * remove it (the latest made first, so a folder inside another goes
 * first), and gls_output_release(1) forgets it. A failed or interrupted
 * run leaves no empty folder behind. */
void gls_output_folder_made(const char *dir);

/* Writers with temporaries of their own (video encoding) make them here,
 * so that gls_output_remove_temporaries removes them too. The temporary
 * is created (mkstemp(3) on tmpl, "...XXXXXX") and registered with SIGINT
 * and SIGTERM blocked, so that a signal cannot fall between the two; the
 * file descriptor is returned (-1 and errno on failure, nothing made).
 * tmpl must stay valid until gls_output_temporary_remove(tmpl), which
 * forgets it (after it was renamed), or gls_output_temporary_drop(tmpl),
 * which removes the file first and then forgets it. */
int gls_output_temporary_make(char *tmpl);

/* Writes into buf (cap bytes) the template of a temporary for path:
 * path.tmp-PID-XXXXXX beside it, or .gls-tmp-PID-XXXXXX in its folder
 * where that name would be too long, PID the process's id. Returns 0, or
 * -1 if cap is too small (path's length + 48 always suffices). Before a
 * temporary is made from such a template, gls_output_temporary_make and
 * gls_output_temporary_dir_make remove the temporaries that processes no
 * longer running (killed by SIGKILL, which no handler sees) left in the
 * same folder, so that a killed run's leftovers last until the next
 * write there. */
int gls_output_temporary_name(char *buf, size_t cap, const char *path);
void gls_output_temporary_remove(const char *tmp_path);
void gls_output_temporary_drop(const char *tmp_path);

/* The same for a temporary folder (an image sequence written before its
 * frames are moved into place; mkdtemp(3) on tmpl, NULL on failure):
 * gls_output_remove_temporaries removes the files in it (and the folders
 * in it with their files) and then the folder. tmpl must stay valid until gls_output_temporary_dir_remove. */
char *gls_output_temporary_dir_make(char *tmpl);
void gls_output_temporary_dir_remove(const char *dir_path);

/* Returns non-zero if paths a and b name the same existing file (an
 * output about to overwrite an input, say). */
int gls_output_same_file(const char *a, const char *b);

#ifdef __cplusplus
}
#endif

#endif
