/* glissando — warnings and notes as data.
 *
 * What a stage finds doubtful about a recording (a warning: the output is
 * written, the user decides) or worth saying about what the numbers rest
 * on (a note) is one entry of one table: a code, a severity and a
 * message format. A stage collects them in a gls_warning_list; whoever
 * shows them (the program's stderr, a summary's "warnings" array, a
 * report's page, a batch's index) reads the list, so that a warning added
 * to the table shows everywhere without more code.
 *
 * A message says what is wrong with the data; where the program has a
 * hint that names one of its options, the format leaves a %s for it. */
#ifndef GLISSANDO_WARNING_H
#define GLISSANDO_WARNING_H

#include <stdarg.h>
#include <stddef.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    GLS_WARNING_SEVERITY_WARNING = 0, /* doubtful: check before trusting */
    GLS_WARNING_SEVERITY_NOTE = 1     /* what a number rests on */
} gls_warning_severity;

/* The table: X(code, severity, name, format). name is the code as it
 * appears in files (lower case, '_'); format is printf's, its arguments
 * those that gls_warning_list_add takes after the time span. One list
 * builds the enum and the table behind gls_warning_name and friends. */
#define GLS_WARNING_TABLE(X)                                                   \
    X(GLS_WARNING_LOW_CONTRAST, WARNING, "low_contrast",                       \
      "the glottis is only %.0f %% darker than the folds; check %s")           \
    X(GLS_WARNING_FEW_SEGMENTED, WARNING, "few_frames_segmented",              \
      "a gap was segmented in only %zu of %zu frames")                         \
    X(GLS_WARNING_MIDLINE_UNSTABLE, WARNING, "midline_unstable",               \
      "the midlines of the clip's two halves differ by %.1f deg and %.1f px; " \
      "%s")                                                                    \
    X(GLS_WARNING_MASKS_UNCHECKED, WARNING, "masks_unchecked",                 \
      "%s: glissando's own segmentation of the video found no glottis (%s), "  \
      "so the masks' position is not checked against it")                     \
    X(GLS_WARNING_CONTAINER_FPS_SLOW, WARNING, "container_fps_slow",           \
      "%s: the container states %g fps, too slow for high-speed video of the " \
      "vocal folds (1000 fps or more; cameras often store a nominal rate): "   \
      "the times assume it; %s")                                               \
    X(GLS_WARNING_MASK_BLOBS, WARNING, "mask_blobs",                           \
      "%s: %zu of %zu masks hold several disconnected blobs; the largest "     \
      "elongated one was taken as the glottis, with the blobs along its "      \
      "axis, and %zu px of others left out")                                   \
    X(GLS_WARNING_FPS_ASSUMED, NOTE, "fps_assumed",                            \
      "%s not given; assumed %g Hz from the file name (GIE_segdata "           \
      "convention)")                                                           \
    X(GLS_WARNING_CALIBRATION_ASSUMED, NOTE, "calibration_assumed",            \
      "%s not given; assumed %g mm per pixel "                                 \
      "(mm_per_px_source=assumed_default): the distances, and Ps inverted "    \
      "from them, scale with it")                                              \
    X(GLS_WARNING_TRAJECTORY_OWN, NOTE, "trajectory_own_metadata",             \
      "%s is a trajectory: its frame rate, calibration, sides and "            \
      "segmentation are its own (fps, mm_per_px, swap and masks left out)")    \
    X(GLS_WARNING_SIDES_ONE_SIDED, WARNING, "sides_differ_one_side",           \
      "%s: the right side %s the left by %.0f degrees; the symmetric "         \
      "one-sided fit (%s) misses each side's Q and Ps; %s")                    \
    X(GLS_WARNING_SIDES_METHOD, WARNING, "sides_differ_method",                \
      "%s: the right side %s the left by %.0f degrees; the %s method fits "    \
      "one side (%s) with the symmetric model, which misses each side's Q "    \
      "and Ps; %s")                                                            \
    X(GLS_WARNING_LENGTH, WARNING, "length",                                   \
      "%s: %s")                                                                \
    X(GLS_WARNING_FIT_VERDICT, WARNING, "fit_verdict",                         \
      "%s")                                                                    \
    X(GLS_WARNING_PS_SCALE, NOTE, "ps_scale",                                  \
      "%s: absolute Ps on the %s scale (x%.2g-%.2g, 95 %%), from %.*s%s%s; "   \
      "ps_rel (Ps over its mean) needs no scale (summary: "                    \
      "ps_scale_rests_on, mass_rule_is)")                                      \
    X(GLS_WARNING_INVERT_NOTE, NOTE, "invert_note",                            \
      "%s")                                                                    \
    X(GLS_WARNING_JITTER, NOTE, "jitter",                                      \
      "%s: %s")                                                                \
    X(GLS_WARNING_SHARD, NOTE, "shard",                                        \
      "run: shard %lu/%lu from the Slurm array task "                          \
      "(SLURM_ARRAY_TASK_ID=%s of %lu-%lu)")                                   \
    X(GLS_WARNING_TEST, WARNING, "test",                                       \
      "%s: a test build's own warning over %.3g-%.3g s")

typedef enum {
#define GLS_WARNING_ENUM(code, severity, name, format) code,
    GLS_WARNING_TABLE(GLS_WARNING_ENUM)
#undef GLS_WARNING_ENUM
    GLS_WARNING_COUNT
} gls_warning_code;

/* One warning as collected. message is the list's (valid until the list
 * is freed or truncated below it); t0_s and t1_s the span of the
 * recording it concerns in s, NaN for the whole recording. */
typedef struct {
    gls_warning_code code;
    gls_warning_severity severity;
    const char *message;
    double t0_s, t1_s;
} gls_warning;

/* Returns code's name as files spell it ("low_contrast"), or NULL for a
 * code outside the table. Static. */
const char *gls_warning_name(gls_warning_code code);

/* Returns code's message format (printf's), or NULL outside the table.
 * Static. */
const char *gls_warning_format(gls_warning_code code);

/* Returns code's severity (a warning for a code outside the table). */
gls_warning_severity gls_warning_severity_of(gls_warning_code code);

/* Returns "warning" or "note" (static). */
const char *gls_warning_severity_name(gls_warning_severity severity);

/* An ordered list of warnings; opaque. */
typedef struct gls_warning_list gls_warning_list;

/* Returns an empty list (free with gls_warning_list_free), or NULL when
 * out of memory. */
gls_warning_list *gls_warning_list_alloc(void);

/* Frees l and its messages; NULL is allowed. */
void gls_warning_list_free(gls_warning_list *l);

/* Appends code with its message formatted from the table's format and
 * the arguments after t1_s (the span in s; NaN for none). Returns GLS_OK,
 * GLS_EINVAL for a NULL list or a code outside the table, or GLS_ENOMEM
 * (the list as it was). */
gls_status gls_warning_list_add(gls_warning_list *l, gls_warning_code code,
                                double t0_s, double t1_s, ...);

/* gls_warning_list_add with the arguments as a va_list. */
gls_status gls_warning_list_vadd(gls_warning_list *l, gls_warning_code code,
                                 double t0_s, double t1_s, va_list ap);

/* Appends code with message as it stands (a copy; a warning from another
 * list, its file names said otherwise). Returns as gls_warning_list_add. */
gls_status gls_warning_list_add_message(gls_warning_list *l,
                                        gls_warning_code code, double t0_s,
                                        double t1_s, const char *message);

/* Returns the number of warnings in l (0 for NULL). */
size_t gls_warning_list_count(const gls_warning_list *l);

/* Returns the i-th warning of l (in the order added), or NULL when i is
 * out of range. Valid until l is freed or truncated below i. */
const gls_warning *gls_warning_list_get(const gls_warning_list *l, size_t i);

/* Drops the warnings of l from the n-th on (n >= count: none). */
void gls_warning_list_truncate(gls_warning_list *l, size_t n);

/* Writes l's warnings as "warning: MESSAGE" (or "note: ...") into buf
 * (cap bytes, cut there), sep between them; l may be NULL (""). Returns
 * buf. */
char *gls_warning_list_text(const gls_warning_list *l, const char *sep, char *buf,
                            size_t cap);

/* Returns l's warnings from the from-th on as a JSON array of objects
 * {"code", "severity", "message", "t0_s", "t1_s"} (the times null for
 * the whole recording): what summaries carry as "warnings". The text is
 * the caller's: free it with gls_warning_json_free. NULL when out of
 * memory. (The files' layer, src/io, writes it.) */
char *gls_warning_list_json(const gls_warning_list *l, size_t from);

/* Frees text from gls_warning_list_json; NULL is allowed. */
void gls_warning_json_free(char *text);

#ifdef __cplusplus
}
#endif

#endif
