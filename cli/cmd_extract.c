/* glissando extract: a high-speed video in, vocal-fold edge trajectories
 * out (seed §2.2). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands.h"
#include "glissando/glottis.h"
#include "glissando/glottis_draw.h"
#include "glissando/io.h"
#include "glissando/invert.h"
#include "glissando/pvg.h"
#include "glissando/video.h"

typedef struct {
    const char *video, *output, *kymogram, *overlay, *mask, *pvg, *pvg_plot;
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
    "usage: glissando extract VIDEO -o TRAJ.csv [options]\n";

static const char extract_description[] =
    "Finds the glottis (the dark gap between the brighter vocal folds) in\n"
    "every frame of a high-speed video, its midline (the principal axis of\n"
    "the gap over the clip), and writes the distance of the left and right fold's\n"
    "edge from the midline, averaged over the medial third of the glottal\n"
    "length, with the glottal area, as a trajectory CSV for 'invert'.\n"
    "VIDEO is any file FFmpeg reads (AVI, MP4, MKV, ...) or an image\n"
    "sequence given by a pattern: 'frames/f_%04d.png' or 'frames/*.tif'.\n";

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
    if (!a->video) {
        cli_error("extract: no VIDEO given; 'glissando help extract' shows "
                  "the usage");
        return CLI_USAGE;
    }
    if (!a->output) {
        cli_error("extract: no output file; give -o TRAJ.csv");
        return CLI_USAGE;
    }
    return CLI_CONTINUE;
}

static gls_status write_csv(const extract_args *a, const gls_clip *c, double fps,
                            const char *fps_source, const gls_glottis *g,
                            gls_diag *diag)
{
    const gls_glottis_series s = gls_glottis_get_series(g);
    const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
    gls_output o;
    gls_status st = gls_output_open(&o, a->output, diag);
    if (st != GLS_OK)
        return st;
    FILE *fp = o.fp;
    const int mm = a->have_mm;
    const double f = mm ? a->mm_per_px : 1.0;
    const char *u = mm ? "mm" : "px";
    fprintf(fp, "# glissando extract: vocal-fold edges from a high-speed "
                "video: distance of each fold's edge from the glottal "
                "midline, mean over the medial third (seed 2.2)\n");
    char source[4200];
    fprintf(fp, "# source=%s\n# video_format=%s\n# video_codec=%s\n"
                "# video_colour=%d\n# frames=%zu\n# frame_width_px=%zu\n"
                "# frame_height_px=%zu\n",
            cli_meta_text(a->video, source, sizeof source), c->format, c->codec, c->colour, c->n, c->width,
            c->height);
    fprintf(fp, "# fs_hz=%.10g\n# fps_source=%s\n# fps_container=%.10g\n", fps,
            fps_source, c->fps_container);
    fprintf(fp, "# units=%s\n", u);
    if (mm) {
        const int src = GLS_CALIBRATION_ASSUMED + a->calibration;
        const double sd = isfinite(a->mm_rel_sd) ? a->mm_rel_sd
                                                 : gls_calibration_default_rel_sd(src);
        fprintf(fp, "# mm_per_px=%.10g\n# mm_per_px_source=%s\n# mm_per_px_rel_sd=%.4g\n",
                a->mm_per_px, gls_calibration_name(src), sd);
    } else {
        fprintf(fp, "# mm_per_px=none (distances in pixels: give "
                    "--mm-per-px for mm)\n# mm_per_px_source=none\n");
    }
    fprintf(fp, "# left_side=%s\n",
            a->swap ? "image_right_larger_x (--swap-sides)" : "image_left_smaller_x");
    fprintf(fp, "# sides=%s; whether that is the patient's left depends on "
                "the endoscope's view\n",
            a->swap ? "left_* is the fold on the image's right (--swap-sides)"
                    : "left_* is the fold on the image's left");
    fprintf(fp, "# midline_angle_deg=%.4f\n# midline_source=%s\n",
            geo->angle_deg, a->have_midline ? "--midline" : "fitted");
    fprintf(fp, "# midline_end_a_x_px=%.3f\n# midline_end_a_y_px=%.3f\n"
                "# midline_end_b_x_px=%.3f\n# midline_end_b_y_px=%.3f\n",
            geo->end_a_x, geo->end_a_y, geo->end_b_x, geo->end_b_y);
    fprintf(fp, "# glottal_length_px=%.3f\n# medial_third_px=%.3f:%.3f\n",
            geo->length_px, geo->medial_a_px, geo->medial_b_px);
    fprintf(fp, "# midline_drift_along_px=%.3f\n", geo->drift_along_px);
    fprintf(fp, "# gap_to_tissue_brightness=%.4f\n# midline_drift_px=%.3f\n"
                "# open_frames=%zu\n# roi_px=%g,%g,%g,%g\n",
            geo->gap_ratio, geo->drift_px, geo->open_frames, geo->roi_x,
            geo->roi_y, geo->roi_w, geo->roi_h);
    fprintf(fp, "# drift_window_frames=%lu\n", a->drift_window);
    fprintf(fp, "# quality_contrast=%.4f\n# quality_segmented_fraction=%.4f\n"
                "# quality_midline_stability_deg=%.3f\n"
                "# quality_midline_stability_px=%.3f\n",
            geo->contrast, (double)geo->segmented_frames / (double)c->n,
            geo->midline_stability_deg, geo->midline_stability_px);
    fprintf(fp, "# columns: left/right edge distance from the midline, mean "
                "over the medial third; glottal_area = the segmented gap's "
                "area, left/right_area = its parts either side of the "
                "midline; glottal_length = the gap's extent along the "
                "midline; midline_offset = the midline's shift across the "
                "glottis (camera drift)\n");
    fprintf(fp, "time_s,left_%s,right_%s,glottal_area_%s2,left_area_%s2,"
                "right_area_%s2,glottal_length_%s,midline_offset_%s\n",
            u, u, u, u, u, u, u);
    const double *L = a->swap ? s.right_px : s.left_px;
    const double *R = a->swap ? s.left_px : s.right_px;
    const double *AL = a->swap ? s.area_right_px2 : s.area_left_px2;
    const double *AR = a->swap ? s.area_left_px2 : s.area_right_px2;
    for (size_t k = 0; k < s.n; k++)
        fprintf(fp, "%.9f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                (double)k / fps, L[k] * f, R[k] * f, s.area_px2[k] * f * f,
                AL[k] * f * f, AR[k] * f * f, s.length_px[k] * f,
                s.offset_px[k] * f);
    return gls_output_commit(&o, diag);
}

/* The segmentation of every frame, white on black, written losslessly
 * (FFV1 for video containers, PNG frames for a .png pattern). */
static int write_mask(const extract_args *a, const gls_clip *c, double fps,
                      const gls_glottis *g)
{
    gls_clip *m = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st = gls_clip_alloc(&m, c->width, c->height, c->n);
    if (st != GLS_OK) {
        cli_error("%s: cannot hold the masks (%s)", a->mask, gls_strerror(st));
        return CLI_DATA;
    }
    for (size_t k = 0; k < c->n; k++)
        gls_glottis_mask(g, k, gls_clip_frame(m, k));
    st = gls_video_write_mask(a->mask, m, fps, NULL, &diag);
    gls_clip_free(m);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--mask");
        return CLI_DATA;
    }
    return CLI_OK;
}

/* The phonovibrogram of the segmentation: its matrix (--pvg) and image
 * (--pvg-plot), in mm with a calibration, else in px. */
static int write_pvg(const extract_args *a, double fps, const gls_glottis *g)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pvg *p = NULL;
    const char *unit = a->have_mm ? "mm" : "px";
    gls_status st = gls_pvg_from_glottis(g, fps, a->have_mm ? a->mm_per_px : 1.0,
                                         &p, &diag);
    if (st == GLS_OK && a->swap) { /* the sides as the CSV names them */
        double *t = p->left;
        p->left = p->right;
        p->right = t;
    }
    if (st == GLS_OK && a->pvg) {
        gls_output o;
        st = gls_output_open(&o, a->pvg, &diag);
        if (st == GLS_OK) {
            char source[4200];
            fprintf(o.fp, "# glissando extract: phonovibrogram of %s\n"
                    "# position 0 is the midline's end a (midline_end_a_* of "
                    "the trajectory CSV): extraction does not tell the "
                    "anterior end from the posterior one\n",
                    cli_meta_text(a->video, source, sizeof source));
            st = gls_pvg_write_csv(p, unit, o.fp);
            if (st == GLS_OK)
                st = gls_output_commit(&o, &diag);
            else
                gls_output_abort(&o);
        }
    }
    if (st == GLS_OK && a->pvg_plot) {
        const double vmax = gls_pvg_max(p);
        st = gls_pvg_draw_png(p, vmax > 0.0 ? vmax : 1.0, unit, a->pvg_plot,
                              &diag);
    }
    gls_pvg_free(p);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "phonovibrogram");
        return CLI_DATA;
    }
    return CLI_OK;
}

/* One warning line per poor quality figure (the output is still written:
 * the user decides). */
static void warn_quality(const gls_glottis_geometry *geo, size_t n)
{
    if (geo->contrast < 0.3)
        fprintf(stderr, "glissando: warning: the glottis is only %.0f %% "
                "darker than the folds; check the overlays (--overlay)\n",
                100.0 * geo->contrast);
    if ((double)geo->segmented_frames < 0.2 * (double)n)
        fprintf(stderr, "glissando: warning: a gap was segmented in only "
                "%zu of %zu frames\n", geo->segmented_frames, n);
    if (geo->midline_stability_deg > 3.0 || geo->midline_stability_px > 2.0)
        fprintf(stderr, "glissando: warning: the midlines of the clip's two "
                "halves differ by %.1f deg and %.1f px; consider --midline\n",
                geo->midline_stability_deg, geo->midline_stability_px);
}

int cmd_extract(int argc, char **argv)
{
    extract_args a;
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != CLI_CONTINUE)
        return parsed;
    const cli_path paths[] = {
        CLI_IN("VIDEO", a.video),
        CLI_OUT("-o", a.output),
        CLI_OUT("--kymogram", a.kymogram),
        CLI_OUT("--mask", a.mask),
        CLI_OUT("--pvg", a.pvg),
        CLI_OUT("--pvg-plot", a.pvg_plot),
        CLI_FILES("--overlay", a.overlay, "overlay_*.png")};
    if (cli_check_paths("extract", paths, sizeof paths / sizeof paths[0]) !=
        CLI_CONTINUE)
        return CLI_USAGE;
    if ((a.kymogram || a.overlay || a.pvg_plot) &&
        !gls_glottis_draw_available()) {
        cli_error("extract: this build has no cairo, so --kymogram, "
                  "--overlay and --pvg-plot cannot draw; install "
                  "libcairo2-dev and rebuild");
        return CLI_USAGE;
    }
    gls_glottis_options go = gls_glottis_default_options();
    go.drift_window = a.drift_window;
    if (a.have_midline) {
        go.have_midline = 1;
        go.midline_x[0] = a.midline[0];
        go.midline_y[0] = a.midline[1];
        go.midline_x[1] = a.midline[2];
        go.midline_y[1] = a.midline[3];
    }
    if (a.have_roi) {
        go.have_roi = 1;
        go.roi_x = a.roi[0];
        go.roi_y = a.roi[1];
        go.roi_w = a.roi[2];
        go.roi_h = a.roi[3];
    }
    gls_diag diag;
    gls_diag_clear(&diag);
    /* The options against the frame size, from the first frame, before
     * the whole clip is decoded. */
    gls_video_read_options first = gls_video_read_default_options();
    first.max_frames = 1;
    gls_clip *c = NULL;
    gls_status st = gls_video_read(a.video, &first, &c, &diag);
    if (st == GLS_OK) {
        const gls_status ost =
            gls_glottis_options_check(&go, c->width, c->height, &diag);
        gls_clip_free(c);
        c = NULL;
        if (ost != GLS_OK) {
            cli_diag_error(ost, &diag, a.video);
            return CLI_USAGE;
        }
        st = gls_video_read(a.video, NULL, &c, &diag);
    }
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    double fps = a.fps;
    const char *fps_source = "given";
    if (!a.have_fps) {
        fps = c->fps_container;
        fps_source = "container";
        if (!(fps > 0.0)) {
            cli_error("%s: the container states no frame rate; give --fps HZ",
                      a.video);
            gls_clip_free(c);
            return CLI_DATA;
        }
    }
    /* Said once the clip is extracted: a run that fails prints its one
     * error line alone. */
    const int slow_container = !a.have_fps && fps < 1000.0;
    gls_glottis *g = NULL;
    st = gls_glottis_extract(c, &go, &g, &diag);
    if (st != GLS_OK) {
        char ctx[600];
        snprintf(ctx, sizeof ctx, "%s", a.video);
        if (st == GLS_ENODATA && !a.have_roi && diag.message[0]) {
            /* The library says why; the program says what to try. */
            const size_t len = strlen(diag.message);
            snprintf(diag.message + len, sizeof diag.message - len,
                     "; check the clip or give --roi x,y,w,h");
        }
        cli_diag_error(st, &diag, ctx);
        gls_clip_free(c);
        /* The options were checked against the frames above: what is
         * left is the clip's. */
        return CLI_DATA;
    }
    int rc = CLI_OK;
    st = write_csv(&a, c, fps, fps_source, g, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        rc = CLI_DATA;
    }
    if (rc == CLI_OK && a.kymogram) {
        gls_glottis_draw_options dro = gls_glottis_draw_default_options();
        dro.fps = fps;
        dro.mm_per_px = a.have_mm ? a.mm_per_px : 0.0;
        st = gls_glottis_draw_kymogram(a.kymogram, g, c, &dro, &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, "kymogram");
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK && a.overlay) {
        if (mkdir(a.overlay, 0755) != 0 && errno != EEXIST) {
            cli_error("%s: cannot make the overlay folder: %s", a.overlay,
                      strerror(errno));
            rc = CLI_DATA;
        }
        const size_t want =
            a.overlay_frames == 0 || a.overlay_frames > c->n ? c->n
                                                             : a.overlay_frames;
        for (size_t j = 0; j < want && rc == CLI_OK; j++) {
            const size_t k = want > 1 ? j * (c->n - 1) / (want - 1) : 0;
            char path[4200];
            snprintf(path, sizeof path, "%s/overlay_%06zu.png", a.overlay, k);
            st = gls_glottis_draw_overlay(path, g, c, k, &diag);
            if (st != GLS_OK) {
                cli_diag_error(st, &diag, "overlay");
                rc = CLI_DATA;
            }
        }
    }
    if (rc == CLI_OK && a.mask)
        rc = write_mask(&a, c, fps, g);
    if (rc == CLI_OK && (a.pvg || a.pvg_plot))
        rc = write_pvg(&a, fps, g);
    if (rc == CLI_OK) {
        if (slow_container)
            fprintf(stderr, "glissando: warning: %s: the container states %g "
                    "fps, too slow for high-speed video of the vocal folds "
                    "(1000 fps or more; cameras often store a nominal rate): "
                    "the times assume it; give --fps HZ, the camera's "
                    "recording rate\n", a.video, fps);
        const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
        warn_quality(geo, c->n);
        printf("extract: %s: %zu frames %zux%zu (%s, %s), %.10g fps (%s)",
               a.video, c->n, c->width, c->height, c->codec,
               c->colour ? "colour" : "grey", fps, fps_source);
        if (a.have_fps && c->fps_container > 0.0)
            printf(" (the container states %.6g)", c->fps_container);
        printf("\nextract: midline %.2f deg, glottal length %.1f px, "
               "open in %zu frames, drift %.2f px; distances in %s -> %s\n",
               geo->angle_deg, geo->length_px, geo->open_frames, geo->drift_px,
               a.have_mm ? "mm" : "PIXELS (no --mm-per-px)", a.output);
    }
    gls_glottis_free(g);
    gls_clip_free(c);
    return rc;
}
