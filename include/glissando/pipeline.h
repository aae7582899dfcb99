/* glissando — the stages of one recording as library calls, above the
 * figures: what the program's subcommands and the Python package share,
 * so that a stage's judgement of its results is written once.
 *
 * The warnings a stage finds go into a caller's gls_warning_list
 * (glissando/warning.h); the library prints none of them. */
#ifndef GLISSANDO_PIPELINE_H
#define GLISSANDO_PIPELINE_H

#include "glissando/glottis.h"
#include "glissando/invert.h"
#include "glissando/invert_traj.h"
#include "glissando/output.h"
#include "glissando/params.h"
#include "glissando/plot.h"
#include "glissando/status.h"
#include "glissando/signal.h"
#include "glissando/traj.h"
#include "glissando/warning.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Appends to l what an inversion's result says of itself, in this order:
 * the fit's verdict where it did not converge (gls_invert_verdict_text;
 * more_passes the caller's way to ask for more passes, NULL for none),
 * the length rule's warning, a note of what absolute Ps rests on (its
 * scale and range, the calibration's leverage, the mass rule where Q
 * changes; none for a stated scale), and the result's own note. where
 * names the recording in the messages (the input as given); method may be
 * NULL (the default method). traj is the recording inverted (its
 * mm_per_px metadata). Returns GLS_OK, GLS_EINVAL for a NULL argument, or
 * GLS_ENOMEM (l holds what was appended before). */
gls_status gls_pipeline_invert_warnings(const gls_invert_result *res,
                                        const gls_traj *traj, const char *where,
                                        const char *method,
                                        const char *more_passes,
                                        gls_warning_list *l);

/* What a recording is, by its file's name (a .csv a trajectory, a .txt
 * contours, anything else a video). */
typedef enum {
    GLS_PIPELINE_VIDEO = 0,
    GLS_PIPELINE_TRAJECTORY, /* a .csv: extract's, simulate's, import-contours' */
    GLS_PIPELINE_CONTOURS    /* a .txt of segmented contours (GIE_segdata) */
} gls_pipeline_kind;

/* Returns the kind of path by its extension: .csv a trajectory, .txt
 * contours, anything else (no extension too) a video. */
gls_pipeline_kind gls_pipeline_kind_of(const char *path);

/* Returns kind's name: "video", "trajectory" or "contours" (static). */
const char *gls_pipeline_kind_name(gls_pipeline_kind kind);

/* One recording and how to read it. */
typedef struct {
    const char *input;     /* the file, as given (shown in the report) */
    gls_pipeline_kind kind;
    double fps;            /* > 0: the frame rate given */
    double mm_per_px;      /* > 0: the calibration given */
    const char *side;      /* the side to fit (left, right, mean); NULL,
                              "" or "both": both sides */
    int swap;              /* the video's sides swapped */
    const char *masks;     /* a video's glottis masks made elsewhere; NULL
                              or "": none */
} gls_pipeline_input;

/* Writes the report of one recording to pdf: a multi-page A4 PDF from the
 * stages' files in the folder dir (NULL or ".": the current folder): the
 * trajectory at traj (a path as given, not in dir), params.csv, fit.csv,
 * invert.json, measures.csv, measures.json, figures/, and for a video
 * kymogram.png and pvg.png; it draws figures/area.* and figures/tension.*
 * first. abs is the input's absolute path: its time of change is the
 * PDF's date (the report carries no time of its own, so that it depends
 * on the recording only; SOURCE_DATE_EPOCH, where set, dates the PDF as
 * for every PDF of the library). warnings (NULL: none) are the run's, one
 * a line on the first page. The figures are drawn into the PDF as vectors
 * where it has them: its own two, and figures (nfigures of them, NULL
 * slots skipped; NULL: none), the folder's figures as the invert stage
 * built them (gls_pipeline_invert_figures), each standing for the PNG of
 * its name in figures/; the others are the folder's PNGs (the kymogram,
 * the phonovibrogram, a figure not given). Returns GLS_OK, GLS_EINVAL for
 * NULL arguments, or the first failing reader's or writer's status with
 * diag (nothing is left at pdf on failure). */
gls_status gls_pipeline_report_write(const char *dir, const gls_pipeline_input *in,
                                     const char *abs, const char *traj,
                                     const gls_warning_list *warnings,
                                     gls_figure *const *figures, size_t nfigures,
                                     const char *pdf, gls_diag *diag);

/* The invert stage's options. Make them with
 * gls_pipeline_invert_default_options (struct_size set). */
typedef struct {
    size_t struct_size;
    gls_invert_options invert;   /* the method, its limits, the Ps scale */
    gls_signal_options analysis; /* the analysis; hop_s 0: the method's
                                    frames (the default) */
    gls_invert_side side;        /* GLS_INVERT_SIDE_AUTO (the default):
                                    both sides when the recording has
                                    both, else the one it has */
    int observable_given;        /* invert.observable as set; 0 (the
                                    default): the recording's stated
                                    observable= where it states one */
    const char *method;          /* the method's name as the outputs say
                                    it ("fast", the default) */
    /* How the caller names its options in the warnings' advice ("--side",
     * "--method", "--max-passes"); NULL: advice without them (the
     * verdict asks for no more passes). */
    const char *side_option, *method_option, *more_passes_option;
    const char *source; /* how the warnings name the recording; NULL: the
                           input as given */
} gls_pipeline_invert_options;

/* Returns the defaults: gls_invert_default_options, the analysis's
 * defaults at the method's frames, both sides, the fast method. */
gls_pipeline_invert_options gls_pipeline_invert_default_options(void);

/* Where gls_pipeline_invert_run stopped. */
typedef enum {
    GLS_PIPELINE_INVERT_NONE = 0,   /* no failure */
    GLS_PIPELINE_INVERT_READ,       /* the trajectory file (diag's file) */
    GLS_PIPELINE_INVERT_OBSERVABLE, /* its stated observable is unknown */
    GLS_PIPELINE_INVERT_FIT         /* gls_invert_traj (stage says where) */
} gls_pipeline_invert_failure;

/* What gls_pipeline_invert_run leaves: the caller's until
 * gls_pipeline_invert_clear. */
typedef struct {
    gls_traj *recording;         /* the trajectory as read */
    gls_invert_result *result;   /* the inversion */
    gls_invert_side fitted;      /* the side fitted */
    gls_invert_stage stage;      /* gls_invert_traj's, where it failed */
    gls_pipeline_invert_failure failed;
    size_t post_fit;             /* the warnings from here on say what the
                                    outputs say of the fit (its verdict,
                                    what Ps rests on, the result's note);
                                    those before it, of the sides */
} gls_pipeline_invert_run_result;

/* Reads the trajectory file input, inverts it (gls_invert_traj with o's
 * side, options and analysis, the recording's stated observable unless
 * o gives one) into *r, and appends to warnings what the fit says: a
 * one-sided fit of sides whose phase differs by more than 5 degrees,
 * then gls_pipeline_invert_warnings (from r->post_fit on). Nothing is
 * written: gls_pipeline_invert_write_* do. Returns GLS_OK; GLS_EINVAL
 * for NULL arguments or options of another size; the reader's status
 * (r->failed READ, diag's file); GLS_EFORMAT for a stated observable
 * glissando does not know (OBSERVABLE); gls_invert_traj's status (FIT,
 * r->stage where); GLS_ENOMEM. Clear *r with gls_pipeline_invert_clear
 * whatever it returns. */
gls_status gls_pipeline_invert_run(const char *input,
                                   const gls_pipeline_invert_options *o,
                                   gls_pipeline_invert_run_result *r,
                                   gls_warning_list *warnings, gls_diag *diag);

/* Frees what r holds and zeroes it; NULL is allowed. */
void gls_pipeline_invert_clear(gls_pipeline_invert_run_result *r);

/* What an inversion's outputs are and what they say of the recording:
 * the files to write (NULL: not written), the input as given (its
 * "source"), the fitted side's name (left, right, mean or both) and the
 * method's, the recording read (its carried metadata, glissando/traj.h;
 * NULL: none), and the warnings the summary carries as its "warnings"
 * array: warnings' from warnings_from on (warnings NULL: no such array);
 * and the batch the files join (NULL: each renamed into place as soon as
 * it is written). Set the fields by name: those not named are 0. */
typedef struct {
    const char *params;   /* the parameter table (gls_params_write) */
    const char *fit;      /* the fit CSV (gls_params_fit_write) */
    const char *summary;  /* the summary JSON (gls_params_summary_json) */
    const char *plot_dir; /* the figures (seed Figs. 4-6), PNG, SVG, PDF */
    const char *wav;      /* the fitted model's voice */
    const char *source;
    const char *side;
    const char *method;
    const gls_traj *recording;
    const gls_warning_list *warnings;
    size_t warnings_from;
    gls_output_batch *batch;
    int timeless; /* non-zero: the summary leaves out the time the fit
                     took (elapsed_s), so that it depends on the
                     recording only */
} gls_pipeline_invert_outputs;

/* Writes o's parameter table, fit and summary of r (those named), atomically
 * as one: each to a temporary first, all renamed only when all are written
 * (none is left on failure; in o->batch, when it ends); extra's numbers go
 * into the summary (NULL: none). Returns GLS_OK; GLS_EINVAL for NULL
 * arguments or a missing side or method; GLS_EIO or the output's status with
 * diag (its file the output's, except for a stream error, whose message names
 * it); GLS_ENOMEM. */
gls_status gls_pipeline_invert_write_tables(const gls_invert_result *r,
                                            const gls_pipeline_invert_outputs *o,
                                            const gls_params_extra *extra,
                                            gls_diag *diag);

/* Writes the figures of r into o->plot_dir (made beforehand, e.g. with
 * gls_plot_prepare_dir): the trajectories of each side, the parameters
 * and the fit, captioned with what the numbers rest on. Returns GLS_OK,
 * GLS_EINVAL, GLS_ENOMEM or the plotting's status with diag. */
gls_status gls_pipeline_invert_write_figures(const gls_invert_result *r,
                                             const gls_pipeline_invert_outputs *o,
                                             gls_diag *diag);

/* The figures gls_pipeline_invert_write_figures writes, how many and in
 * which order: trajectories, f0, mass_tension, pressure, fit (a slot NULL
 * where the fit has nothing to draw). */
#define GLS_PIPELINE_INVERT_FIGURES 5

/* Builds the figures of r into figs without writing them (o's side,
 * recording and captions as gls_pipeline_invert_write_figures draws
 * them; o->plot_dir may be NULL). Free each with gls_figure_free.
 * Returns GLS_OK, GLS_EINVAL, GLS_ENOMEM or the plotting's status with
 * diag (figs then all NULL). */
gls_status gls_pipeline_invert_figures(const gls_invert_result *r,
                                       const gls_pipeline_invert_outputs *o,
                                       gls_figure *figs[GLS_PIPELINE_INVERT_FIGURES],
                                       gls_diag *diag);

/* Writes figs (those not NULL) into o->plot_dir as PNG, SVG and PDF, as
 * outputs of o->batch. Returns GLS_OK, GLS_EINVAL or the first write's
 * status with diag. */
gls_status gls_pipeline_invert_save_figures(gls_figure *const figs[GLS_PIPELINE_INVERT_FIGURES],
                                            const gls_pipeline_invert_outputs *o,
                                            gls_diag *diag);

/* Writes the fitted model's voice to o->wav: the knot schedule of r
 * simulated again at 44.1 kHz (gls_wav_simulate_voice). Returns GLS_OK,
 * GLS_EINVAL, GLS_ENOMEM or the simulation's or writer's status with
 * diag. */
gls_status gls_pipeline_invert_write_voice(const gls_invert_result *r,
                                           const gls_pipeline_invert_outputs *o,
                                           gls_diag *diag);

/* The measure stage's options (what `glissando measure` takes). Make
 * them with gls_pipeline_measure_default_options, which sets struct_size
 * (a struct of another size, from a program built against another
 * version, is refused). */
typedef struct {
    size_t struct_size;
    const char *column; /* the area waveform's column; NULL: the first of
                           gls_measures_area_column's, else the glottal
                           width from the edges (left_mm + right_mm) */
    double level;       /* open/closed threshold, a fraction of each
                           cycle's range above its trough, in [0, 0.5) */
    double fmin_hz, fmax_hz; /* the f0 range looked for */
    const char *source; /* how the outputs and the note name the input
                           (their "source"); NULL: the input as given */
    gls_output_batch *batch; /* the batch the outputs join
                                (glissando/output.h); NULL (the default):
                                each renamed into place when written */
} gls_pipeline_measure_options;

/* Returns the defaults: the library's measures options (level 0.05, f0
 * 80-1000 Hz), the first area column found. */
gls_pipeline_measure_options gls_pipeline_measure_default_options(void);

/* Measures the glottal area waveform of the trajectory CSV input cycle by
 * cycle (gls_measures_compute) and writes the cycles to csv
 * (gls_measures_write) and, when summary is not NULL, the medians and
 * the recording's jitter, shimmer and f0 statistics as JSON to summary,
 * each atomically (the cycles first). A note of what inflates jitter (a
 * glide's trend, few samples per period) is appended to warnings (NULL:
 * not said) before anything is written. Returns GLS_OK; GLS_EINVAL for
 * NULL arguments or options of another size; GLS_ERANGE for a level
 * outside [0, 0.5); the reader's status with diag's file and line for a
 * table it cannot read; GLS_EFORMAT for a table with neither an area
 * column nor edges; GLS_ENODATA for fewer than 3 rows or no cycle found;
 * gls_measures_compute's status; GLS_EIO (diag names the file) when an
 * output cannot be written; GLS_ENOMEM. diag's message says what is
 * wrong; where it names no file the data are input's. */
gls_status gls_pipeline_measure(const char *input,
                                const gls_pipeline_measure_options *o,
                                const char *csv, const char *summary,
                                gls_warning_list *warnings, gls_diag *diag);

/* The extract stage's options: what to read, what the recording is, what
 * to write. Make them with gls_pipeline_extract_default_options
 * (struct_size set; a struct of another size is refused). */
typedef struct {
    size_t struct_size;
    const char *video;       /* any file FFmpeg reads, or an image
                                sequence's pattern; NULL: masks only */
    const char *masks;       /* glottis masks made elsewhere (a mask video,
                                PNG frames, a folder of BAGLS N_seg.png);
                                NULL: glissando segments the video */
    size_t mask_offset;      /* the video frame of the first mask */
    int have_mask_offset;    /* 0: every video frame needs its mask */
    double fps_hz;           /* > 0: the frame rate given; 0: the
                                container's */
    double mm_per_px;        /* > 0: the calibration; 0: distances in px */
    double mm_per_px_rel_sd; /* its relative uncertainty; NaN (the
                                default): the calibration source's */
    int calibration;         /* where mm_per_px came from, a
                                GLS_CALIBRATION_* (default assumed) */
    int swap_sides;          /* exchange left and right */
    gls_glottis_options glottis; /* the segmentation (ROI, midline, drift) */
    /* The outputs (NULL: not written): the trajectory CSV (required),
     * the kymogram PNG, the phonovibrogram's matrix CSV and image, a
     * folder of overlay PNGs (overlay_frames of them spread over the
     * clip, 0: every frame; default 12) and the masks (a lossless video
     * or a PNG pattern). */
    const char *trajectory, *kymogram, *pvg, *pvg_plot, *overlay, *mask;
    size_t overlay_frames;
    /* How the caller names its options in the messages' advice ("--fps
     * HZ", "--roi x,y,w,h", "--mask-offset", "--midline", "--overlay",
     * "--mask"); NULL: advice without them (and the quality warnings
     * point at the kymogram). */
    const char *fps_option, *roi_option, *mask_offset_option;
    const char *midline_option, *overlay_option, *mask_option;
    /* The batch the trajectory, kymogram, overlays and phonovibrogram
     * join (glissando/output.h); NULL (the default): each renamed into
     * place when written. The masks' video is written on its own. */
    gls_output_batch *batch;
} gls_pipeline_extract_options;

/* Returns the defaults: no input, no outputs, the container's frame
 * rate, no calibration, gls_glottis_default_options, 12 overlays. */
gls_pipeline_extract_options gls_pipeline_extract_default_options(void);

/* Where gls_pipeline_extract stopped. */
typedef enum {
    GLS_PIPELINE_EXTRACT_NONE = 0, /* no failure */
    GLS_PIPELINE_EXTRACT_OPTIONS,  /* the segmentation's options do not fit
                                      the frames (the caller's mistake) */
    GLS_PIPELINE_EXTRACT_INPUT,    /* the video or the masks */
    GLS_PIPELINE_EXTRACT_SEGMENT,  /* no glottis found */
    GLS_PIPELINE_EXTRACT_FPS,      /* no frame rate */
    GLS_PIPELINE_EXTRACT_OUTPUT    /* an output could not be written */
} gls_pipeline_extract_failure;

/* What gls_pipeline_extract found: plain values, nothing to free. */
typedef struct {
    gls_pipeline_extract_failure failed;
    size_t frames, width, height; /* the frames measured */
    char codec[32];               /* the decoder's name */
    int colour;                   /* the source frames had colour */
    double fps_hz;                /* the frame rate used */
    const char *fps_source;       /* "given" or "container" (static) */
    double fps_container;         /* what the container states; 0: none */
    int have_agreement;           /* masks compared with the video's own
                                     segmentation */
    gls_glottis_agreement agreement;
    gls_glottis_geometry geometry; /* the glottis over the clip */
} gls_pipeline_extract_result;

/* The extract stage (seed §2.2): reads o's video (checking the
 * segmentation's options against its first frame first) or masks, finds
 * the glottis in every frame (or reads it from the masks, checked
 * against the video's own segmentation where there is a video), and
 * writes the trajectory CSV (gls_glottis_to_traj with o's calibration,
 * sides and sources), then the kymogram, the overlays, the masks and the
 * phonovibrogram asked for. What is doubtful goes to warnings (NULL: not
 * said): masks of several blobs, masks not checked, a container's slow
 * frame rate, and after the outputs low contrast, few frames segmented,
 * an unstable midline. Fills *r (failed says where it stopped). Returns
 * GLS_OK; GLS_EINVAL for NULL arguments, options of another size or no
 * input or trajectory; otherwise the failing step's status, diag's
 * message saying what is wrong (its file, where set, the file concerned). */
gls_status gls_pipeline_extract(const gls_pipeline_extract_options *o,
                                gls_pipeline_extract_result *r,
                                gls_warning_list *warnings, gls_diag *diag);

/* The import-contours stage's options. Make them with
 * gls_pipeline_contours_default_options (struct_size set, everything
 * else 0). */
typedef struct {
    size_t struct_size;
    double fps_hz;    /* the video's frame rate; 0: the GIE_segdata file
                         name's (gls_pipeline_contours_fps_from_name) */
    double mm_per_px; /* the pixel size; 0: 0.1 mm assumed */
    /* How the caller names these two in the notes of what was assumed
     * ("--fps", "fps="); NULL: "the frame rate", "the pixel size". */
    const char *fps_name, *mm_per_px_name;
    gls_output_batch *batch; /* the batch the trajectory joins
                                (glissando/output.h); NULL (the default):
                                renamed into place when written */
} gls_pipeline_contours_options;

/* Returns the defaults: the rate from the file name, 0.1 mm assumed. */
gls_pipeline_contours_options gls_pipeline_contours_default_options(void);

/* Returns the frame rate the GIE_segdata naming implies for path (8000
 * for names with _pre, _lombard or _adapt before _segdata.txt, else
 * 10000), or 0 when path is not named that way. */
double gls_pipeline_contours_fps_from_name(const char *path);

/* Reads the contours file input (gls_contours_read), makes the
 * trajectory of the medial third (gls_contours_to_traj) with its sources
 * in the metadata (fps_source, mm_per_px_source, segmentation) and writes
 * it to output atomically; then appends to warnings (NULL: not said) a
 * note for the frame rate and one for the pixel size where o gives none.
 * Returns GLS_OK; GLS_EINVAL for NULL arguments or options of another
 * size; GLS_ERANGE (diag names input) for no frame rate or one out of
 * range; the reader's, the conversion's or the writer's status with diag
 * set (its file input or output); GLS_ENOMEM (after the trajectory is
 * written, when a note cannot be kept). */
gls_status gls_pipeline_import_contours(const char *input,
                                        const gls_pipeline_contours_options *o,
                                        const char *output,
                                        gls_warning_list *warnings, gls_diag *diag);

/* ---- One recording, every stage: gls_pipeline_run ---- */

/* The stages of one recording, in the order they run. */
typedef enum {
    GLS_PIPELINE_STAGE_NONE = 0, /* no stage (no failure) */
    GLS_PIPELINE_STAGE_INPUT,    /* the recording itself: found, its kind */
    GLS_PIPELINE_STAGE_IMPORT,   /* contours to a trajectory */
    GLS_PIPELINE_STAGE_EXTRACT,  /* a video to a trajectory */
    GLS_PIPELINE_STAGE_INVERT,   /* the fit, its tables and figures */
    GLS_PIPELINE_STAGE_MEASURE,  /* the glottal area waveform's measures */
    GLS_PIPELINE_STAGE_REPORT    /* the PDF */
} gls_pipeline_stage;

/* Returns the stage's name as the command line says it ("input",
 * "import-contours", "extract", "invert", "measure", "report"; "" for
 * NONE; static). */
const char *gls_pipeline_stage_name(gls_pipeline_stage stage);

/* The files gls_pipeline_run writes in its folder, by these names
 * (figures/ as gls_pipeline_invert_write_figures makes it; traj.csv
 * only for a video or contours; kymogram.png, pvg.csv and pvg.png only
 * for a video). NULL-terminated. */
extern const char *const gls_pipeline_files[];

/* What a stage did, told to the caller as it ends (for a log of the run:
 * the library prints nothing). */
typedef struct {
    gls_pipeline_stage stage;
    gls_status status;             /* GLS_OK, or the stage's failure */
    const gls_diag *diag;          /* what went wrong (status not GLS_OK) */
    const char *input;             /* the file the stage read */
    const gls_warning_list *warnings; /* the run's list */
    size_t from, to;               /* the stage's warnings in it */
    /* The stage's own result (NULL for the other stages): */
    const gls_pipeline_extract_options *extract_options; /* EXTRACT */
    const gls_pipeline_extract_result *extract;          /* EXTRACT */
    const gls_pipeline_invert_run_result *invert;        /* INVERT: also
        where the fit failed (invert->failed); on a failure to write its
        outputs invert->failed is NONE and status says it */
} gls_pipeline_event;

/* The options of gls_pipeline_run. Make them with
 * gls_pipeline_default_options (struct_size set; a struct of another
 * size is refused). */
typedef struct {
    size_t struct_size;
    gls_pipeline_input input;  /* the recording (input NULL: refused) */
    const char *input_path;    /* input.input's absolute path, where the
                                  caller resolved it before changing
                                  folder; NULL: resolved here
                                  (gls_pipeline_resolve_input) */
    const char *dir;           /* the folder written into (it exists);
                                  NULL: the current folder */
    const char *report;        /* the PDF's name in dir; NULL: report.pdf */
    gls_pipeline_invert_options invert; /* the fit (its side from
                                  input.side; its progress callback) */
    /* Called as each stage ends (NULL: not told). */
    void (*on_stage)(void *ctx, const gls_pipeline_event *e);
    /* Called after a successful fit, before its outputs are written: the
     * caller's own judgements of the fit go into w and then into the
     * summary, the report and the result (NULL: none). */
    void (*on_fit)(void *ctx, const gls_invert_result *r, gls_warning_list *w);
    void *ctx;
} gls_pipeline_options;

/* Returns the defaults: no input, the current folder, report.pdf,
 * gls_pipeline_invert_default_options with the options named as the
 * program's report and run name them (--side, --method). */
gls_pipeline_options gls_pipeline_default_options(void);

/* A run's warnings (gls_pipeline_result's) hold as many as this many
 * bytes of their lines ("warning: MESSAGE\n"), as the report's first page
 * and a batch's status line carry them. */
#define GLS_PIPELINE_WARNINGS_TEXT 8192

/* What gls_pipeline_run leaves: the caller's until gls_pipeline_clear. */
typedef struct {
    gls_pipeline_stage failed; /* NONE: every stage ran */
    gls_status status;         /* GLS_OK, or the failing stage's */
    gls_diag diag;             /* its diagnosis */
    gls_warning_list *all;     /* every stage's warnings and notes, in
                                  the order found, as the stages said them */
    gls_warning_list *warnings; /* the run's: each of all once, the
                                  folder's files named as the input's
                                  (gls_pipeline_name_files); what the
                                  report and the summary carry */
    char trajectory[4200];     /* the trajectory inverted: dir/traj.csv,
                                  or a trajectory input's absolute path */
} gls_pipeline_result;

/* One recording through every stage, into the folder o->dir: a video
 * extracted (trajectory, kymogram, phonovibrogram) or contours imported,
 * or a trajectory read where it is; then inverted (params.csv, fit.csv,
 * invert.json without the time it took, so that the folder depends on
 * the recording only; figures/), measured (measures.csv, measures.json)
 * and reported (o->report). Each stage's outputs are in place before the
 * next begins; a stage that fails ends the run (its earlier outputs
 * stay). The input is resolved to its absolute path (an image sequence's
 * pattern by its folder) and its time of change dates the report.
 * Fills *r. Returns GLS_OK; GLS_EINVAL for NULL arguments or options of
 * another size (r->failed NONE); otherwise the failing stage's status,
 * r->failed and r->diag saying which and why. Clear *r with
 * gls_pipeline_clear whatever it returns. */
gls_status gls_pipeline_run(const gls_pipeline_options *o, gls_pipeline_result *r);

/* Frees what r holds and zeroes it; NULL is allowed. */
void gls_pipeline_clear(gls_pipeline_result *r);

/* line (a message of the stages) into out (cap bytes), with each file
 * gls_pipeline_run writes in its folder (gls_pipeline_files) named where
 * the user finds it: as a word of its own, or after work and '/' (work
 * the folder the stages wrote into; NULL: names alone), it becomes
 * keep/NAME where keep is not NULL (the folder is kept), else input's
 * ("clip.mp4's trajectory", "clip.mp4's fit.csv"). */
void gls_pipeline_name_files(char *out, size_t cap, const char *line, const char *work,
                             const char *keep, const char *input);

/* The folder name of a batch's recording input into buf (cap bytes):
 * its file name without the extension, each character other than
 * letters, digits, '.', '-' and '_' as '_' (a leading '.' too), and
 * "-2", "-3", ... after it where one of the ntaken names taken already
 * has it ("input" for an empty name). */
void gls_pipeline_folder_name(const char *input, const char *const *taken, size_t ntaken,
                              char *buf, size_t cap);

/* ---- A recording's folder: its stamp and status.txt ---- */

/* Returns the library's version ("0.1.0"; static). */
const char *gls_version(void);

/* The time of change (seconds since the epoch) of what the absolute path
 * abs names: the file, or an image sequence's folder. Returns 0, or -1
 * with errno set. */
int gls_pipeline_input_time(const char *abs, long long *seconds);

/* Writes into buf (cap bytes) the stamp of in: the key=value lines that
 * say what was asked (the input's absolute path, size and time of change,
 * its kind, fps, mm_per_px, side, swap_sides, the library's version, and
 * masks where given). A folder whose status.txt begins with the same
 * stamp is complete (gls_pipeline_complete). Returns 0, or -1 when the
 * input cannot be found (buf then says so in one line). */
int gls_pipeline_stamp(const gls_pipeline_input *in, char *buf, size_t cap);

/* Returns 1 if the status file at path begins with stamp, else 0. */
int gls_pipeline_complete(const char *path, const char *stamp);

/* Writes a recording's status file at path (status.txt), atomically:
 * stamp, then "status=" status ("ok" or "failed"), "stage=" the stage
 * that failed (NULL: ""), "reason=" why (NULL: ""; a line break written
 * as \n) and "warnings=" every warning and note of warnings (NULL: none)
 * on one line, joined by " | "; in batch (NULL: renamed into place at
 * once). Returns GLS_OK, GLS_EINVAL or the output's status with diag. */
gls_status gls_pipeline_status_write(const char *path, const char *stamp,
                                     const char *status, const char *stage,
                                     const char *reason, const gls_warning_list *warnings,
                                     gls_output_batch *batch, gls_diag *diag);

/* A status file as read back. */
typedef struct {
    char status[16];     /* "ok" or "failed" */
    char stage[32];      /* the stage that failed, or "" */
    char reason[1024];   /* why, or "" */
    char warnings[4096]; /* every warning and note, joined by " | " */
} gls_pipeline_status;

/* Reads the status file at path into *s. Returns GLS_OK, GLS_EINVAL, GLS_EIO
 * (none there) or GLS_EFORMAT (no status line). */
gls_status gls_pipeline_status_read(const char *path, gls_pipeline_status *s);

/* The absolute form of path into abs (cap bytes): its realpath, or for
 * an image sequence (a pattern with '%', '*' or '?', which names no one
 * file) its folder's realpath and the pattern. Returns 0, or -1 with
 * errno set. */
int gls_pipeline_resolve_input(const char *path, char *abs, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
