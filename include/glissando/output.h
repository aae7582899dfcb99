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

/* A batch of outputs written together, all or none (a command's run):
 * the outputs opened in it (gls_output_open_in) are only closed by
 * gls_output_commit, and gls_output_batch_end renames them all or removes
 * them all. The caller owns it; one thread at a time. */
typedef struct gls_output_batch gls_output_batch;

/* An output file written to a temporary name beside its destination and
 * renamed over it on gls_output_commit, or when its batch ends. */
typedef struct {
    FILE *fp;                /* write here */
    char *path;              /* destination */
    char *tmp_path;          /* temporary file */
    gls_output_batch *batch; /* the batch it belongs to; NULL: none */
} gls_output;

/* Returns a new, empty batch, or NULL when out of memory. Outputs join it
 * through gls_output_open_in (and the library's writers that take a
 * batch), folders through gls_output_folder_made. Pair with
 * gls_output_batch_end. */
gls_output_batch *gls_output_batch_new(void);

/* Ends b and frees it. commit non-zero: renames the temporaries of b's
 * committed outputs over their destinations in the order committed
 * (GLS_EIO with diag naming the file if one fails; the rest are then
 * removed, and the folders as for commit 0) and forgets b's folders.
 * commit 0: removes the temporaries, and the folders recorded for b
 * (gls_output_folder_made) where they are still empty, the latest made
 * first. A signal waits until all are renamed or removed. NULL b: nothing
 * to do, GLS_OK. Returns GLS_OK or GLS_EIO. */
gls_status gls_output_batch_end(gls_output_batch *b, int commit,
                                gls_diag *diag);

/* Opens a temporary file for destination path (path.tmp-XXXXXX beside it,
 * or .gls-tmp-XXXXXX in its folder where path's name is too long for
 * that), mode 0666 less the umask, as an output of batch b (NULL: of
 * none, renamed by gls_output_commit itself). Returns GLS_OK or GLS_EIO
 * (diag says why; also when path exists and is not a regular file: a
 * FIFO, device or folder is never replaced). Pair with gls_output_commit
 * or gls_output_abort. */
gls_status gls_output_open_in(gls_output *o, gls_output_batch *b,
                              const char *path, gls_diag *diag);

/* gls_output_open_in with no batch: the output is renamed into place by
 * its own gls_output_commit. */
gls_status gls_output_open(gls_output *o, const char *path, gls_diag *diag);

/* Flushes and closes the temporary file and renames it to its
 * destination; for an output of a batch, hands the complete temporary to
 * the batch instead, which renames it when it ends. Returns GLS_OK or
 * GLS_EIO (the temporary file is then removed). */
gls_status gls_output_commit(gls_output *o, gls_diag *diag);

/* Closes and removes the temporary file; safe after a failed open. */
void gls_output_abort(gls_output *o);

/* The cleanup on a signal. The one process-wide state of the library: a
 * SIGINT or SIGTERM handler has no other way to reach what is to be
 * removed, so the temporaries (and the temporary folders, and the folders
 * made for a batch) are registered in the process while they exist, and
 * gls_output_remove_temporaries removes what is registered. */

/* Removes every temporary file of an output not yet renamed into place
 * (those of a batch not yet ended too), every registered temporary
 * folder with its files, and the folders made for a batch not yet ended
 * where they are empty. Async-signal-safe (unlink(2), and for folders
 * open, getdents64, unlinkat, rmdir): for a SIGINT or SIGTERM handler, so
 * that an interrupted run leaves no temporary behind while the older
 * outputs stay intact. */
void gls_output_remove_temporaries(void);

/* Records that folder dir was made for the outputs of batch b (a figure
 * folder, say; the name is copied): where it is still empty,
 * gls_output_batch_end(b, 0) and gls_output_remove_temporaries remove it
 * (the latest made first, so a folder inside another goes first), and
 * gls_output_batch_end(b, 1) forgets it. A failed or interrupted run
 * leaves no empty folder behind. NULL b, or out of memory: nothing is
 * recorded (the folder stays whatever happens). */
void gls_output_folder_made(gls_output_batch *b, const char *dir);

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
