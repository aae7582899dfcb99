/* One recording to a folder of outputs: extract (a video) or
 * import-contours (segmented contours), invert, measure, the figures and
 * the report, as 'glissando report' and 'glissando run' do it. Each
 * recording is worked on in a child process of its own (fork), inside its
 * folder, with its messages in the folder's log.txt: the stages are the
 * library's gls_pipeline_run there, its stages' messages printed as the
 * subcommands print them, and everything they write names files relative
 * to the folder, so that two runs into different folders write the same
 * bytes.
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
#ifndef GLISSANDO_CLI_PIPELINE_H
#define GLISSANDO_CLI_PIPELINE_H

#include <stddef.h>
#include <sys/types.h>

#include "glissando/pipeline.h"
#include "glissando/warning.h"

/* The library's kinds and recordings (glissando/pipeline.h). */
typedef gls_pipeline_kind pipeline_kind;
#define PIPELINE_VIDEO GLS_PIPELINE_VIDEO
#define PIPELINE_TRAJECTORY GLS_PIPELINE_TRAJECTORY
#define PIPELINE_CONTOURS GLS_PIPELINE_CONTOURS
typedef gls_pipeline_input pipeline_input;

/* File names inside a recording's folder. */
#define PIPELINE_STATUS "status.txt"
#define PIPELINE_LOG "log.txt"
#define PIPELINE_REPORT "report.pdf"

/* Returns the kind of path by its extension: .csv a trajectory, .txt
 * contours, anything else a video. */
pipeline_kind pipeline_classify(const char *path);

/* Returns the name of kind k ("video", "trajectory", "contours"). */
const char *pipeline_kind_name(pipeline_kind k);

/* Returns 1 if in cannot be inverted for want of a calibration: a video
 * without mm_per_px (extract then gives distances in pixels, and the
 * model needs mm). Contours have their default, a trajectory its own. */
int pipeline_needs_calibration(const pipeline_input *in);

/* A container rate (fps) under which no f0 of the folds can be tracked
 * (0.45 x the rate below invert's fmin of 80 Hz): a nominal rate that
 * the camera's stores, not the recording's. */
#define PIPELINE_FPS_MIN 180.0

/* The frame rate that in's video states in its container, where in is a
 * video without a given rate (fps) and the container states one below
 * PIPELINE_FPS_MIN; 0 otherwise (also where the file cannot be read: its
 * row says why). Reads the header and one frame. */
double pipeline_nominal_fps(const pipeline_input *in);

/* The advice of pipeline_nominal_fps, for "give OPTION HZ". */
#define PIPELINE_FPS_HINT                                                          "the camera's recording rate (high-speed cameras often store a nominal "     "rate in the file)"

/* The advice of pipeline_needs_calibration, for "give OPTION X" (no
 * leading or trailing punctuation): what X is and where it comes from. */
#define PIPELINE_CALIBRATION_HINT                                             \
    "the mm per pixel of the video (from a ruler, grid or laser projection " \
    "in view): the model needs the folds' distances in mm"

/* Writes into buf (cap bytes) the stamp of in: the key=value lines that
 * say what was asked (the input's absolute path, size and modification
 * time, its kind, the options, glissando's version). A folder whose
 * status.txt begins with the same stamp is complete. Returns 0, or -1
 * when the input cannot be found (buf then says so in one line). */
int pipeline_stamp(const pipeline_input *in, char *buf, size_t cap);

/* line (a message of the stages' log) into out (cap bytes) with each file
 * the stages write in their folder (traj.csv, params.csv, ...) named where
 * the user finds it: in dir where the folder is kept (--dir), else as
 * input's ("clip.mp4's trajectory"). */
void pipeline_name_files(char *out, size_t cap, const char *line, const char *dir,
                         const char *input);

/* Returns 1 if dir/status.txt begins with stamp, else 0. */
int pipeline_complete(const char *dir, const char *stamp);

/* Empties dir of an earlier run's files (its regular files and those of
 * its figures/ folder; nothing else is touched) and makes it if missing.
 * Returns 0 or -1 with errno. */
int pipeline_clean(const char *dir);

/* A recording's folder is made whole or not at all: its worker writes
 * into a part, a hidden folder beside it (".NAME.part-PID.HOST-XXXXXX",
 * never a recording's folder nor an input), which takes the folder's
 * place once its status is written. Two runs never work on the same
 * recording at once (a batch's shards are disjoint).
 *
 * Makes the part for the folder dir into buf (cap bytes, at least
 * strlen(dir) + 360; buf must stay valid until pipeline_part_commit or
 * pipeline_part_drop), registered so that a SIGINT or SIGTERM of the
 * program removes it, after removing the parts that earlier runs left
 * for dir (killed: a process of this host that no longer runs, or
 * another host's). Returns 0, or -1 with errno. */
int pipeline_part_make(const char *dir, char *buf, size_t cap);

/* Puts the finished part in the place of the folder dir (replacing an
 * earlier one; signals held while the two renames happen). Returns 0, or
 * -1 with errno (the part then removed). */
int pipeline_part_commit(char *part, const char *dir);

/* Removes the part (an interrupted worker's): the folder dir stays as it
 * was. */
void pipeline_part_drop(char *part);

/* Starts the work on in, into the existing folder dir, in a child process
 * and returns its pid (-1 if fork failed). stamp from pipeline_stamp. */
pid_t pipeline_start(const pipeline_input *in, const char *dir,
                     const char *stamp);

/* After waitpid gave wstatus for the child of dir: if the child did not
 * end normally (killed, crashed), writes its status.txt itself saying so
 * (an output of batch; NULL: at once). Returns 0 when dir's status says
 * ok, 1 when it failed. */
int pipeline_finish(const char *dir, const char *stamp, int wstatus,
                    gls_output_batch *batch);

/* A recording's status.txt as read back. */
typedef gls_pipeline_status pipeline_status; /* the library's */

/* Reads dir/status.txt into *s. Returns 0, or -1 if there is none. */
int pipeline_status_read(const char *dir, pipeline_status *s);

#endif
