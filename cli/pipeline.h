/* One recording to a folder of outputs: extract (a video) or
 * import-contours (segmented contours), invert, measure, the figures and
 * the report, as 'glissando report' and 'glissando run' do it. Each
 * recording is worked on in a child process of its own (fork), inside its
 * folder, with its messages in the folder's log.txt: the stages are the
 * subcommands themselves, called in-process there, and everything they
 * write names files relative to the folder, so that two runs into
 * different folders write the same bytes.
 *
 * The folder (all names relative to it; figures/ as invert --plot makes
 * them):
 *   traj.csv       the trajectory (extract's or import-contours'; absent
 *                  for a trajectory input, which is read where it is)
 *   kymogram.png, pvg.csv, pvg.png     from a video only
 *   params.csv, fit.csv, invert.json, figures/    invert's
 *   measures.csv, measures.json                   measure's
 *   figures/area.png, figures/tension.png         the report's own figures
 *   report.pdf     the report
 *   log.txt        every line the stages printed
 *   status.txt     written last: what was asked (the stamp) and how it
 *                  went (status, stage, reason), as key=value lines */
#ifndef GLISSANDO_PIPELINE_H
#define GLISSANDO_PIPELINE_H

#include <stddef.h>
#include <sys/types.h>

typedef enum {
    PIPELINE_VIDEO = 0,
    PIPELINE_TRAJECTORY, /* a .csv: extract's, simulate's, import-contours' */
    PIPELINE_CONTOURS    /* a .txt of segmented contours (GIE_segdata) */
} pipeline_kind;

/* One recording and how to read it. */
typedef struct {
    const char *input;     /* the file, as given (shown in the report) */
    pipeline_kind kind;
    double fps;            /* > 0: the frame rate (extract/import --fps) */
    double mm_per_px;      /* > 0: the calibration (--mm-per-px) */
    const char *side;      /* invert --side (left, right, mean), NULL or
                              "" or "both": both sides */
    int swap;              /* extract --swap-sides */
    const char *masks;     /* a video's glottis masks made elsewhere
                              (extract --masks), NULL or "": none */
} pipeline_input;

/* File names inside a recording's folder. */
#define PIPELINE_STATUS "status.txt"
#define PIPELINE_LOG "log.txt"
#define PIPELINE_REPORT "report.pdf"

/* Returns the kind of path by its extension: .csv a trajectory, .txt
 * contours, anything else a video. */
pipeline_kind pipeline_classify(const char *path);

/* Returns the name of kind k ("video", "trajectory", "contours"). */
const char *pipeline_kind_name(pipeline_kind k);

/* Writes into buf (cap bytes) the stamp of in: the key=value lines that
 * say what was asked (the input's absolute path, size and modification
 * time, its kind, the options, glissando's version). A folder whose
 * status.txt begins with the same stamp is complete. Returns 0, or -1
 * when the input cannot be found (buf then says so in one line). */
int pipeline_stamp(const pipeline_input *in, char *buf, size_t cap);

/* Returns 1 if dir/status.txt begins with stamp, else 0. */
int pipeline_complete(const char *dir, const char *stamp);

/* Empties dir of an earlier run's files (its regular files and those of
 * its figures/ folder; nothing else is touched) and makes it if missing.
 * Returns 0 or -1 with errno. */
int pipeline_clean(const char *dir);

/* Starts the work on in, into the existing folder dir, in a child process
 * and returns its pid (-1 if fork failed). stamp from pipeline_stamp. */
pid_t pipeline_start(const pipeline_input *in, const char *dir,
                     const char *stamp);

/* After waitpid gave wstatus for the child of dir: if the child did not
 * end normally (killed, crashed), writes its status.txt itself saying so.
 * Returns 0 when dir's status says ok, 1 when it failed. */
int pipeline_finish(const char *dir, const char *stamp, int wstatus);

/* A recording's status.txt as read back. */
typedef struct {
    char status[16];     /* "ok" or "failed" */
    char stage[32];      /* the stage that failed, or "" */
    char reason[1024];   /* why, or "" */
    char warnings[4096]; /* every warning and note, joined by " | " */
} pipeline_status;

/* Reads dir/status.txt into *s. Returns 0, or -1 if there is none. */
int pipeline_status_read(const char *dir, pipeline_status *s);

#endif
