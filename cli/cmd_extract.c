/* glissando extract: a high-speed video in, vocal-fold edge trajectories
 * out (seed §2.2). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/glottis.h"
#include "glissando/glottis_draw.h"
#include "glissando/invert.h"
#include "glissando/pipeline.h"

typedef struct {
    const char *video, *output, *kymogram, *overlay, *mask, *pvg, *pvg_plot;
    const char *masks;       /* --masks: a segmentation made elsewhere */
    unsigned long mask_offset; /* the video frame of the first mask */
    int have_offset;
    double mm_per_px, fps;
    const char *mm_text;     /* --mm-per-px X or X+-dX (dX in mm or %) */
    double mm_rel_sd;        /* its relative uncertainty; NaN: the source's */
    int calibration;         /* --calibration: index into calibration_names */
    int have_mm, have_fps, swap;
    unsigned long overlay_frames, drift_window;
    int have_roi;
    unsigned long roi[4];
    int have_midline;
    double midline[4];
} extract_args;

static const char extract_usage[] =
    "usage: glissando extract VIDEO -o TRAJ.csv [options]\n"
    "       glissando extract [VIDEO] --masks MASKS -o TRAJ.csv [options]\n";

static const char extract_description[] =
    "Finds the glottis (the dark gap between the brighter vocal folds) in\n"
    "every frame of a high-speed video, its midline (the principal axis of\n"
    "the gap over the clip), and writes the distance of the left and right fold's\n"
    "edge from the midline, averaged over the medial third of the glottal\n"
    "length, with the glottal area, as a trajectory CSV for 'invert'.\n"
    "VIDEO is any file FFmpeg reads (AVI, MP4, MKV, ...) or an image\n"
    "sequence given by a pattern: 'frames/f_%04d.png' or 'frames/*.tif'.\n"
    "With --masks the glottis is not segmented but read from masks made\n"
    "elsewhere (a network's, OpenHSV's mask video, BAGLS's N_seg.png files,\n"
    "glissando's own --mask), one per frame, black with the glottis white\n"
    "(any non-zero value), and measured as glissando's own segmentation is;\n"
    "VIDEO is then optional (give --fps without it).\n";

/* --calibration's choices: where the mm per px came from (the order of
 * GLS_CALIBRATION_*, without auto and exact). */
static const char *const calibration_names[] = {"assumed", "estimated", "measured", NULL};

/* --mm-per-px X or X+-dX (dX in mm per px, or in percent with %) into a.
 * Returns 0, or -1 with the error printed. */
static int parse_mm(extract_args *a)
{
    char *end = NULL;
    const char *t = a->mm_text;
    a->mm_per_px = strtod(t, &end);
    a->mm_rel_sd = NAN;
    if (end == t || !(a->mm_per_px > 0.0 && a->mm_per_px < 100.0))
        goto bad;
    if (strncmp(end, "+-", 2) == 0) {
        const char *b = end + 2;
        const double d = strtod(b, &end);
        if (end == b || !(d >= 0.0))
            goto bad;
        a->mm_rel_sd = *end == '%' ? d / 100.0 : d / a->mm_per_px;
        if (*end == '%')
            end++;
        if (!(a->mm_rel_sd < 1.0))
            goto bad;
    }
    if (*end != '\0')
        goto bad;
    return 0;
bad:
    cli_error("--mm-per-px '%s': give the mm per pixel, > 0 and below 100, "
              "optionally with its uncertainty (0.05, 0.05+-0.005, 0.05+-10%%)", t);
    return -1;
}

/* Parses and checks the command line: CLI_CONTINUE or the exit code. */
static int parse_args(int argc, char **argv, extract_args *a)
{
    memset(a, 0, sizeof *a);
    a->overlay_frames = 12;
    a->drift_window = 64;
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &a->output, "F", "trajectory CSV to write"),
         .alias = "-o"},
        {CLI_OPTION("--mm-per-px", CLI_OPT_STRING, &a->mm_text, "X",
         "calibration (mm per pixel, e.g. from a laser projection), optionally "
         "with its uncertainty: X+-dX (mm per px) or X+-P%: distances in mm "
         "(left_mm, right_mm, glottal_area_mm2); without it they are in pixels "
         "(left_px, right_px, glottal_area_px2), which 'invert' does not take"),
         .seen = &a->have_mm},
        {CLI_OPTION("--calibration", CLI_OPT_CHOICE, &a->calibration, "SRC",
         "where --mm-per-px came from: assumed (default: a typical value, "
         "+-35 %), estimated (from anatomy or the endoscope, +-15 %) or "
         "measured (a grid or laser in view, +-3 %), unless X+-dX says; "
         "Ps's interval carries it"), .choices = calibration_names},
        {CLI_OPTION("--fps", CLI_OPT_DOUBLE, &a->fps, "HZ",
         "the recording's frame rate; high-speed clips often state a wrong "
         "one (30 fps for 4000); default: the container's"),
         .seen = &a->have_fps},
        {CLI_OPTION("--roi", CLI_OPT_ULONGS, a->roi, "x,y,w,h",
         "search for the glottis only in this rectangle (px)"),
         .seen = &a->have_roi, .count = 4, .what = "in whole pixels"},
        {CLI_OPTION("--midline", CLI_OPT_DOUBLES, a->midline, "x1,y1,x2,y2",
         "the glottal midline through these two points (px), fixed over the "
         "clip, instead of the fitted principal axis of the glottis"),
         .seen = &a->have_midline, .count = 4, .what = "in pixels"},
        {CLI_OPTION("--kymogram", CLI_OPT_STRING, &a->kymogram, "K.png",
         "digital kymogram along the medial line, edges drawn")},
        {CLI_OPTION("--pvg", CLI_OPT_STRING, &a->pvg, "P.csv",
         "the phonovibrogram as a matrix CSV: one row a frame, time_s, "
         "left_0..left_(P-1), right_0..right_(P-1), each fold's edge "
         "distance from the midline along the glottis (docs/measures.md)")},
        {CLI_OPTION("--pvg-plot", CLI_OPT_STRING, &a->pvg_plot, "P.png",
         "the phonovibrogram as an image (left fold above, right fold "
         "mirrored below), with a time axis and a colour bar")},
        {CLI_OPTION("--overlay", CLI_OPT_STRING, &a->overlay, "DIR",
         "PNG frames with the detected edges, for checking")},
        {CLI_OPTION("--overlay-frames", CLI_OPT_ULONG, &a->overlay_frames, "N",
         "how many frames to overlay, spread over the clip (default 12; 0: "
         "every frame)")},
        {CLI_OPTION("--swap-sides", CLI_OPT_FLAG, &a->swap, NULL,
         "exchange left and right (by default left is the fold on the "
         "image's left of a near-vertical glottis)")},
        {CLI_OPTION("--drift-window", CLI_OPT_ULONG, &a->drift_window, "N",
         "frames either side over which the midline follows camera drift "
         "(default 64; 0: one fixed midline)")},
        {CLI_OPTION("--mask", CLI_OPT_STRING, &a->mask, "OUT",
         "the segmentation of every frame (white = glottis): a lossless "
         "video (.mkv, .avi) or PNG frames ('masks/m_%04d.png')")},
        {CLI_OPTION("--masks", CLI_OPT_STRING, &a->masks, "MASKS",
         "read the glottis from masks instead of segmenting VIDEO: a mask "
         "video, PNG frames ('masks/%04d.png') or a folder of BAGLS-style "
         "N_seg.png files; non-zero = glottis; the video's size or scaled "
         "to it, one mask per video frame")},
        {CLI_OPTION("--mask-offset", CLI_OPT_ULONG, &a->mask_offset, "N",
         "with --masks: the masks start at video frame N (0-based), so "
         "that there may be fewer masks than frames"),
         .seen = &a->have_offset},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"extract", extract_usage,
                                   extract_description, options, NULL, 1,
                                   "VIDEO"};
    const int rc = cli_parse(&spec, argc, argv, &a->video, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    if (a->have_mm && parse_mm(a) != 0)
        return CLI_USAGE;
    if (a->have_fps && !(a->fps > 0.0 && a->fps <= 1e7)) {
        cli_error("--fps %g must be > 0 and at most 1e7 Hz", a->fps);
        return CLI_USAGE;
    }
    if (!a->video && !a->masks) {
        cli_error("extract: no VIDEO given; 'glissando help extract' shows "
                  "the usage");
        return CLI_USAGE;
    }
    if (!a->masks && a->have_offset) {
        cli_error("extract: --mask-offset places masks: give --masks MASKS");
        return CLI_USAGE;
    }
    if (a->masks && !a->video && !a->have_fps) {
        cli_error("extract: --masks without a video: give the recording's "
                  "frame rate with --fps HZ");
        return CLI_USAGE;
    }
    if (a->masks && !a->video && (a->kymogram || a->overlay)) {
        cli_error("extract: --kymogram and --overlay draw on the video: give "
                  "VIDEO with --masks");
        return CLI_USAGE;
    }
    if (a->masks && a->have_roi) {
        cli_error("extract: --roi says where to segment; with --masks the "
                  "masks say where the glottis is: leave it out");
        return CLI_USAGE;
    }
    if (!a->output) {
        cli_error("extract: no output file; give -o TRAJ.csv");
        return CLI_USAGE;
    }
    return CLI_CONTINUE;
}

/* The glottis options from the command line. */
static gls_glottis_options glottis_options(const extract_args *a)
{
    gls_glottis_options go = gls_glottis_default_options();
    go.drift_window = a->drift_window;
    if (a->have_midline) {
        go.have_midline = 1;
        go.midline_x[0] = a->midline[0];
        go.midline_y[0] = a->midline[1];
        go.midline_x[1] = a->midline[2];
        go.midline_y[1] = a->midline[3];
    }
    if (a->have_roi) {
        go.have_roi = 1;
        go.roi_x = a->roi[0];
        go.roi_y = a->roi[1];
        go.roi_w = a->roi[2];
        go.roi_h = a->roi[3];
    }
    return go;
}

static int extract_stage(const gls_pipeline_extract_options *o)
{
    const cli_path paths[] = {
        CLI_IN("VIDEO", o->video),
        CLI_IN("--masks", o->masks),
        CLI_OUT("-o", o->trajectory),
        CLI_OUT("--kymogram", o->kymogram),
        CLI_OUT("--mask", o->mask),
        CLI_OUT("--pvg", o->pvg),
        CLI_OUT("--pvg-plot", o->pvg_plot),
        CLI_FILES("--overlay", o->overlay, "overlay_*.png")};
    if (cli_check_paths("extract", paths, sizeof paths / sizeof paths[0]) !=
        CLI_CONTINUE)
        return CLI_USAGE;
    if ((o->kymogram || o->overlay || o->pvg_plot) &&
        !gls_glottis_draw_available()) {
        cli_error("extract: this build has no cairo, so --kymogram, "
                  "--overlay and --pvg-plot cannot draw; install "
                  "libcairo2-dev and rebuild");
        return CLI_USAGE;
    }
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_extract_result r;
    const size_t said = gls_warning_list_count(cli_warnings());
    const gls_status st = gls_pipeline_extract(o, &r, cli_warnings(), &diag);
    cli_warnings_print(said);
    extract_print(o, &r, st, &diag);
    return st == GLS_OK ? CLI_OK
           : r.failed == GLS_PIPELINE_EXTRACT_OPTIONS ? CLI_USAGE : CLI_DATA;
}

void extract_print(const gls_pipeline_extract_options *o,
                   const gls_pipeline_extract_result *r, gls_status st,
                   const gls_diag *diag)
{
    if (st != GLS_OK) {
        cli_diag_error(st, diag, NULL);
        return;
    }
    const gls_glottis_geometry *geo = &r->geometry;
    printf("extract: %s: %zu frames %zux%zu (%s, %s), %.10g fps (%s)",
           o->video ? o->video : o->masks, r->frames, r->width, r->height, r->codec,
           r->colour ? "colour" : "grey", r->fps_hz, r->fps_source);
    if (o->fps_hz > 0.0 && r->fps_container > 0.0)
        printf(" (the container states %.6g)", r->fps_container);
    if (o->masks)
        printf("\nextract: segmentation from the masks %s%s", o->masks,
               r->have_agreement ? "" : " (not compared with the video's)");
    if (r->have_agreement)
        printf(" (against glissando's own: area r %.3f, edges %.2f/%.2f "
               "px median, midline %.2f deg)", r->agreement.area_r,
               r->agreement.left_median_px, r->agreement.right_median_px,
               r->agreement.angle_deg);
    printf("\nextract: midline %.2f deg, glottal length %.1f px, "
           "open in %zu frames, drift %.2f px; distances in %s -> %s\n",
           geo->angle_deg, geo->length_px, geo->open_frames, geo->drift_px,
           o->mm_per_px > 0.0 ? "mm" : "PIXELS (no --mm-per-px)", o->trajectory);
}

int cmd_extract(int argc, char **argv, gls_output_batch *batch)
{
    extract_args a;
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != CLI_CONTINUE)
        return parsed;
    gls_pipeline_extract_options o = gls_pipeline_extract_default_options();
    o.video = a.video;
    o.masks = a.masks;
    o.mask_offset = a.mask_offset;
    o.have_mask_offset = a.have_offset;
    o.fps_hz = a.have_fps ? a.fps : 0.0;
    if (a.have_mm) {
        o.mm_per_px = a.mm_per_px;
        o.mm_per_px_rel_sd = a.mm_rel_sd;
        o.calibration = GLS_CALIBRATION_ASSUMED + a.calibration;
    }
    o.swap_sides = a.swap;
    o.glottis = glottis_options(&a);
    o.trajectory = a.output;
    o.kymogram = a.kymogram;
    o.pvg = a.pvg;
    o.pvg_plot = a.pvg_plot;
    o.overlay = a.overlay;
    o.overlay_frames = a.overlay_frames;
    o.mask = a.mask;
    o.fps_option = "--fps HZ";
    o.roi_option = "--roi x,y,w,h";
    o.mask_offset_option = "--mask-offset";
    o.mask_option = "--mask";
    o.midline_option = "--midline"; /* not the pipeline's advice */
    o.overlay_option = "--overlay";
    o.batch = batch;
    return extract_stage(&o);
}
