/* glissando — vocal-fold edge trajectories (SPEC §4).
 *
 * A trajectory is the distance of the left and/or right fold edge from the
 * glottal midline (m inside the library; mm in files), sampled uniformly
 * at fs_hz. */
#ifndef GLISSANDO_TRAJ_H
#define GLISSANDO_TRAJ_H

#include <stddef.h>
#include <stdio.h>

#include "glissando/output.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    size_t n;           /* samples */
    double fs_hz;       /* sampling rate (from time_s, or fs_hz metadata) */
    double *t_s;        /* n times (s) */
    double *side_m[2];  /* n distances (m) per side (GLS_SIDE_LEFT/RIGHT);
                           NULL where the file has no such column */
    size_t nmeta;       /* '# key=value' metadata, in file order */
    char **meta_key;
    char **meta_value;
    size_t meta_cap[2]; /* room in meta_key, meta_value: the library's
                           bookkeeping (0 is always safe) */
    double *length_m;   /* n vibrating lengths (m; the file's
                           glottal_length_mm, NaN where not measured), or
                           NULL: the file has none (malloc'd, owned by t) */
} gls_traj;

/* Largest relative deviation of any time step from the mean step that a
 * trajectory file may have (SPEC §4). */
#define GLS_TRAJ_JITTER_TOL 1e-3

/* Allocates a trajectory of n samples at fs_hz (> 0, finite) in *out, with
 * t_s[k] = k / fs_hz and zeroed distances for the sides asked for
 * (has_left, has_right: non-zero to allocate; at least one). No metadata.
 * Returns GLS_OK, GLS_EINVAL (bad n, fs_hz or no side) or GLS_ENOMEM.
 * Free with gls_traj_free. */
gls_status gls_traj_alloc(gls_traj **out, size_t n, double fs_hz,
                          int has_left, int has_right);

/* Frees t and everything it owns; NULL is allowed. */
void gls_traj_free(gls_traj *t);

/* Returns the value of metadata key (the last one if repeated), or NULL if
 * absent; owned by t, valid until t changes or is freed. */
const char *gls_traj_meta(const gls_traj *t, const char *key);

/* Sets metadata key to value in t (copies both), replacing an existing
 * key in place or appending. Keys are non-empty and hold no blanks, '='
 * or line breaks; values hold no line breaks (what the reader reads back
 * as the same pair). Returns GLS_OK,
 * GLS_EINVAL or GLS_ENOMEM (t unchanged). */
gls_status gls_traj_meta_set(gls_traj *t, const char *key, const char *value);

/* Copies s into buf (cap bytes, truncated, NUL-terminated) as a metadata
 * value can hold it: a line break as \n or \r, a backslash as \\, so
 * that a file name with a line break cannot end the '# key=value' line.
 * Returns buf. */
const char *gls_traj_meta_text(const char *s, char *buf, size_t cap);

/* Checks a trajectory made in memory as gls_traj_read checks a file's: at
 * least 2 samples, fs_hz finite and > 0, at least one side, every
 * distance finite and >= 0, times (if t_s is not NULL) finite and strictly
 * increasing. Returns GLS_OK, or GLS_EINVAL, GLS_ENODATA, GLS_ERANGE or
 * GLS_EFORMAT with the first bad sample's 1-based index in diag->line and
 * the column's name. */
gls_status gls_traj_check(const gls_traj *t, gls_diag *diag);

/* The recording's metadata keys that every output of an inversion repeats
 * (NULL-terminated): mm_per_px, mm_per_px_source, fps_source, left_side,
 * segmentation (extract's: glissando, or external:PATH for masks made
 * elsewhere). */
extern const char *const gls_traj_carried_keys[];

/* The columns glissando writes in trajectory files (simulate, extract,
 * import-contours, invert's fit), NULL-terminated: a reader's known list
 * for gls_table_read_known, so that only a column near one of its names
 * and none of these is taken for a misspelling. */
extern const char *const gls_traj_known_columns[];

/* Returns t's value of key, or what t says without it: mm_per_px "none
 * (the file's distances are in mm)", fps_source "stated in the file
 * (fs_hz)" or "the file's time_s column"; otherwise (and where t is NULL)
 * "unknown (not stated in the recording)". What the outputs of an
 * inversion say of the recording's calibration, frame rate and side
 * convention. */
const char *gls_traj_carried(const gls_traj *t, const char *key);

/* Reads the trajectory CSV at path (SPEC §4) into *out: columns time_s
 * (required) and left_mm and/or right_mm (at least one) found by name in
 * any order, other columns ignored, '# key=value' metadata kept in file
 * order. Distances are converted to m. A header cell that misspells one
 * of those names and is none of gls_traj_known_columns is an error
 * (gls_table_read_known). Checks: every cell of those columns
 * a finite number, distances >= 0, at least 2 samples, time strictly
 * increasing and uniform (every step within GLS_TRAJ_JITTER_TOL of the mean
 * step). fs_hz is (n - 1) / (t[n-1] - t[0]); if the file has '# fs_hz=',
 * it must agree within GLS_TRAJ_JITTER_TOL and is then used as the exact
 * rate. Returns GLS_OK; GLS_EIO (cannot read), GLS_EFORMAT, GLS_ERANGE or
 * GLS_ENODATA with file, line, column and a message in diag (may be NULL);
 * GLS_ENOMEM. *out is NULL on failure. Free with gls_traj_free. */
gls_status gls_traj_read(const char *path, gls_traj **out, gls_diag *diag);

/* As gls_traj_read from the open stream fp (read to its end, not closed);
 * name is what diag reports as the file. */
gls_status gls_traj_read_fp(FILE *fp, const char *name, gls_traj **out,
                            gls_diag *diag);

/* An extra column for gls_traj_write_columns: n values in the file's unit,
 * printed with format (a printf conversion for one double, e.g. "%.6f";
 * NULL: "%.9g"). */
typedef struct {
    const char *name;
    const double *values;
    const char *format;
} gls_traj_column;

/* Writes t to path as a trajectory CSV, atomically (temporary file renamed
 * over path only when complete; nothing is left on failure). Layout:
 * '# fs_hz=' (unless a comment line is itself fs_hz=..., which must then
 * agree with t->fs_hz), t's metadata except fs_hz as '# key=value', then
 * each of the ncomment comment_lines as '# line' (they may themselves be
 * key=value metadata), the header time_s[,left_mm][,right_mm][,extra...],
 * and one row per sample: time in s with at least 9 decimals (more if the
 * step needs them to stay uniform to 5e-4 of a step), distances in mm with
 * 6 decimals (1 nm), then the extra columns. A trajectory in pixels
 * (metadata or a comment line units=px: extract's without a calibration)
 * may have no side: its sides are then extra columns (left_px,
 * right_px), which the reader refuses with a hint. Returns GLS_OK,
 * GLS_EINVAL (no side, non-finite values, a line break in a comment or
 * metadata, an extra name clashing with time_s, left_mm, right_mm or
 * another extra column) or GLS_EIO with diag set. The file joins batch
 * (glissando/output.h: renamed into place when the batch ends; NULL:
 * at once). */
gls_status gls_traj_write_columns(const char *path, const gls_traj *t,
                                  const char *const *comment_lines,
                                  size_t ncomment,
                                  const gls_traj_column *extra, size_t nextra,
                                  gls_output_batch *batch,
                                  gls_diag *diag);

/* gls_traj_write_columns without extra columns. */
gls_status gls_traj_write(const char *path, const gls_traj *t,
                          const char *const *comment_lines, size_t ncomment,
                          gls_output_batch *batch, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
