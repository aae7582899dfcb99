/* glissando render: a trajectory in, a synthetic high-speed video out (the
 * test bench of 'extract'). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands.h"
#include "glissando/io.h"
#include "glissando/traj.h"
#include "glissando/synthvideo.h"
#include "glissando/video.h"

static const char render_usage[] =
    "usage: glissando render TRAJ.csv -o VIDEO [options]\n";

static const char render_description[] =
    "Renders a synthetic high-speed video of two bright vocal folds around a\n"
    "dark glottis whose left and right edges follow the trajectory's\n"
    "left_mm and right_mm (the medial-third distances from the midline),\n"
    "with a lens-shaped opening along the glottis. 'extract' should give\n"
    "the trajectory back. The container follows VIDEO's extension (.mkv,\n"
    ".avi, .mp4; 'f_%04d.png' for PNG frames); Matroska and AVI cannot\n"
    "state rates above 1000 fps, so give extract --fps (or use .mp4).\n"
    "A VIDEO ending in .txt is the segmented contours that video would give\n"
    "instead (the GIE_segdata format, 256 rows, for 'import-contours').\n";

static int parse_size(const char *text, unsigned long *w, unsigned long *h)
{
    char *end = NULL;
    *w = strtoul(text, &end, 10);
    if (end == text || (*end != 'x' && *end != 'X'))
        return 1;
    const char *p = end + 1;
    *h = strtoul(p, &end, 10);
    return end == p || *end != '\0' || *w < 32 || *h < 32 || *w > 4096 ||
           *h > 4096;
}

/* The trajectory's left and right edges in pixels (one block of 2 n, the
 * right side from n; a missing side copies the other), its sample count
 * and rate. NULL after an error line. */
static double *read_edges_px(const char *input, double mm_per_px, size_t *n_out,
                             double *fps_out)
{
    /* The trajectory reader of invert and analyze, with their checks (time
     * strictly increasing and uniform, distances finite and >= 0): a file
     * they refuse is not rendered either. */
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_traj *t = NULL;
    const gls_status st = gls_traj_read(input, &t, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return NULL;
    }
    const size_t n = t->n;
    double *left_px = malloc(2 * n * sizeof *left_px);
    if (!left_px) {
        cli_error("render: out of memory");
        gls_traj_free(t);
        return NULL;
    }
    double *right_px = left_px + n;
    const double *l = t->side_m[0] ? t->side_m[0] : t->side_m[1];
    const double *r = t->side_m[1] ? t->side_m[1] : l;
    for (size_t k = 0; k < n; k++) {
        left_px[k] = l[k] * 1e3 / mm_per_px;
        right_px[k] = r[k] * 1e3 / mm_per_px;
    }
    *n_out = n;
    *fps_out = t->fs_hz;
    gls_traj_free(t);
    return left_px;
}

/* The codec a container takes when --codec is not given: PNG for image
 * sequences, lossless H.264 for MP4 and MOV (which refuse FFV1), FFV1
 * for the rest (Matroska, AVI). */
static const char *default_codec(const char *output)
{
    const char *dot = strrchr(output, '.');
    const char *slash = strrchr(output, '/');
    if (strchr(output, '%') || (dot && strcasecmp(dot, ".png") == 0))
        return "png";
    if (dot && (!slash || dot > slash) &&
        (strcasecmp(dot, ".mp4") == 0 || strcasecmp(dot, ".mov") == 0 ||
         strcasecmp(dot, ".m4v") == 0))
        return "x264-lossless";
    return "ffv1";
}

/* The codec named name (from the library's table) and its quality in
 * *wo; non-zero after a message. */
static int parse_codec(const char *name, unsigned long quality,
                       gls_video_write_options *wo)
{
    if (gls_vcodec_parse(name, &wo->codec) != GLS_OK) {
        char list[256] = "";
        size_t used = 0;
        for (size_t i = 0; i < gls_vcodec_type_count() && used < sizeof list;
             i++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                     i ? ", " : "",
                                     gls_vcodec_type_at(i)->name);
        cli_error("--codec '%s': use one of %s", name, list);
        return 1;
    }
    const gls_vcodec_type *t = wo->codec;
    if (t->quality_option && quality > 0 &&
        (quality < (unsigned long)t->quality_min ||
         quality > (unsigned long)t->quality_max)) {
        cli_error("--quality %lu: %s takes %d to %d", quality, t->name,
                  t->quality_min, t->quality_max);
        return 1;
    }
    wo->quality = t->quality_option ? (int)quality : 0;
    return 0;
}

/* Non-zero if output names a contour file (.txt): render then writes the
 * segmented contours the video would give, in the GIE_segdata format. */
static int contour_output(const char *output)
{
    const char *dot = strrchr(output, '.');
    const char *slash = strrchr(output, '/');
    return dot && (!slash || dot > slash) && strcasecmp(dot, ".txt") == 0;
}

/* Writes the trajectory's glottis as segmented contours (GIE_segdata, as
 * import-contours reads): per frame a left and a right line of one edge
 * column per image row, the edges at the lens profile's opening across
 * the axis (o's geometry, without blur or noise: the exact segmentation),
 * 0 where the glottis is closed on the row. */
static int write_contours(const char *output, const char *input,
                          const gls_synth_options *o, const double *left_px,
                          const double *right_px, size_t n, double fps,
                          double mm_per_px, gls_output_batch *batch)
{
    gls_output out;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (gls_output_open_in(&out, batch, output, &diag) != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, NULL);
        return CLI_DATA;
    }
    const double t = o->tilt_deg * 3.14159265358979323846 / 180.0;
    const double ux = sin(t), uy = -cos(t), nx = cos(t);
    fprintf(out.fp, "# There are two lines of numbers for each image: they "
            "contain the left and right contour of the glottis, "
            "respectively.\n# Written by glissando render from %s: %.10g "
            "fps, %.6g mm per pixel.\n", input, fps, mm_per_px);
    for (size_t k = 0; k < n; k++) {
        for (int side = 0; side < 2; side++) {
            for (size_t r = 0; r < o->height; r++) {
                /* Where row r meets the axis, and the position along it. */
                const double dy = (double)r - o->centre_y_px;
                const double s_px = fabs(uy) > 1e-9 ? dy / uy : 0.0;
                const double xc = o->centre_x_px + s_px * ux;
                const double p = gls_synth_profile(o, s_px);
                const double wl = left_px[k] * p, wr = right_px[k] * p;
                long x = 0;
                if (wl + wr >= 0.5 && p > 0.0) {
                    const double e = side ? xc + wr / fabs(nx) : xc - wl / fabs(nx);
                    x = lround(fmax(1.0, fmin((double)o->width - 1.0, e)));
                }
                fprintf(out.fp, r ? " %ld" : "%ld", x);
            }
            fputc('\n', out.fp);
        }
    }
    if (gls_output_commit(&out, &diag) != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, NULL);
        return CLI_DATA;
    }
    printf("render: %zu frames of contours, %zu rows, at %.10g fps -> %s "
           "(import-contours reads them; give it --fps %.10g and "
           "--mm-per-px %.6g)\n", n, o->height, fps, output, fps, mm_per_px);
    return CLI_OK;
}

/* Non-zero if the folder that path's file goes into exists. */
static int folder_exists(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return 1;
    char dir[4096];
    snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    struct stat sb;
    return slash == path || (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode));
}

/* Progress on a terminal: drawing the frames is the first half of the
 * work, encoding them the second (they take about as long). */
static void on_draw_progress(void *user, double f)
{
    (void)user;
    cli_progress("render", 0.5 * f);
}

static void on_encode_progress(void *user, double f)
{
    (void)user;
    cli_progress("render", 0.5 + 0.5 * f);
}

int cmd_render(int argc, char **argv, gls_output_batch *batch)
{
    const char *input = NULL, *output = NULL, *codec_name = NULL;
    double mm_per_px = 0.04;
    unsigned long w = 256, h = 256, seed = 1, quality = 0;
    gls_synth_options synth = gls_synth_default_options();
    const char *size_text = NULL;
    double drift[2] = {0.0, 0.0};
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &output, "F", "video to write"),
         .alias = "-o"},
        {CLI_OPTION("--mm-per-px", CLI_OPT_DOUBLE, &mm_per_px, "X",
         "scale (default 0.04: 0.72 mm is 18 px)")},
        {CLI_OPTION("--size", CLI_OPT_STRING, &size_text, "WxH",
         "frame size (default 256x256)")},
        {CLI_OPTION("--length", CLI_OPT_DOUBLE, &synth.length_px, "PX",
         "glottal length (default 160)")},
        {CLI_OPTION("--tilt", CLI_OPT_DOUBLE, &synth.tilt_deg, "DEG",
         "glottal axis from the vertical, clockwise (default 0)")},
        {CLI_OPTION("--lens", CLI_OPT_DOUBLE, &synth.lens_kappa, "K",
         "lens profile exponent along the glottis (default 1)")},
        {CLI_OPTION("--blur", CLI_OPT_DOUBLE, &synth.blur_px, "PX",
         "Gaussian blur standard deviation (default 1)")},
        {CLI_OPTION("--noise", CLI_OPT_DOUBLE, &synth.noise, "SD",
         "sensor noise, grey levels (default 0)")},
        {CLI_OPTION("--flicker", CLI_OPT_DOUBLE, &synth.flicker, "F",
         "relative brightness flicker (default 0)")},
        {CLI_OPTION("--vignette", CLI_OPT_DOUBLE, &synth.vignette, "V",
         "relative darkening at the corners (default 0)")},
        {CLI_OPTION("--drift", CLI_OPT_DOUBLES, drift, "DX,DY",
         "camera drift over the clip, px (default 0,0)"), .count = 2,
         .what = "in pixels"},
        {CLI_OPTION("--codec", CLI_OPT_STRING, &codec_name, "C",
         "ffv1, png, x264-lossless (lossless), x264, mpeg4 (lossy) (default: "
         "what the container takes: png for image sequences, x264-lossless "
         "for .mp4 and .mov, else ffv1)")},
        {CLI_OPTION("--quality", CLI_OPT_ULONG, &quality, "Q",
         "x264 crf (default 23) or mpeg4 qscale (default 4)")},
        {CLI_OPTION("--seed", CLI_OPT_ULONG, &seed, "N", "noise seed (default 1)")},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"render", render_usage, render_description,
                                   options, NULL, 1, "TRAJ.csv"};
    const int parsed = cli_parse(&spec, argc, argv, &input, NULL);
    if (parsed != CLI_CONTINUE)
        return parsed;
    if (!(mm_per_px > 0.0)) {
        cli_error("--mm-per-px %g must be > 0", mm_per_px);
        return CLI_USAGE;
    }
    if (size_text && parse_size(size_text, &w, &h)) {
        cli_error("--size needs WxH between 32 and 4096, got '%s'", size_text);
        return CLI_USAGE;
    }
    if (!input || !output) {
        cli_error("render: give TRAJ.csv and -o VIDEO");
        return CLI_USAGE;
    }
    gls_video_write_options write_options = gls_video_write_default_options();
    if (!codec_name)
        codec_name = default_codec(output);
    if (contour_output(output) && h != 256) {
        cli_error("--size %s: a contour file has 256 rows (the GIE_segdata "
                  "format); leave out --size or give Wx256", size_text);
        return CLI_USAGE;
    }
    if (parse_codec(codec_name, quality, &write_options))
        return CLI_USAGE;
    synth.width = (size_t)w;
    synth.height = (size_t)h;
    synth.centre_x_px = 0.5 * (double)(w - 1);
    synth.centre_y_px = 0.5 * (double)(h - 1);
    synth.drift_x_px = drift[0];
    synth.drift_y_px = drift[1];
    synth.seed = seed;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (gls_synth_options_check(&synth, &diag) != GLS_OK) {
        cli_diag_error(GLS_ERANGE, &diag, "render");
        return CLI_USAGE;
    }
    const cli_path paths[] = {CLI_IN("TRAJ.csv", input),
                              CLI_OUT("-o", output)};
    if (cli_check_paths("render", paths, 2) != CLI_CONTINUE)
        return CLI_USAGE;
    if (!folder_exists(output)) {
        /* Found now, not after the frames are drawn (a minute for a long
         * clip); a file-system fault, as every unwritable output. */
        cli_error("%s: cannot create output: its folder does not exist",
                  output);
        return CLI_DATA;
    }

    size_t n = 0;
    double fps = 0.0;
    double *left_px = read_edges_px(input, mm_per_px, &n, &fps);
    if (!left_px)
        return CLI_DATA;
    double *right_px = left_px + n;
    if (contour_output(output)) {
        const int rc = write_contours(output, input, &synth, left_px, right_px,
                                      n, fps, mm_per_px, batch);
        free(left_px);
        return rc;
    }
    gls_clip *c = NULL;
    synth.progress = on_draw_progress;
    gls_status st = gls_synth_render(&synth, left_px, right_px, n, &c, &diag);
    free(left_px);
    if (st != GLS_OK) {
        cli_progress_done();
        /* The options were checked above: what is left is the data's. */
        snprintf(diag.file, sizeof diag.file, "%s", input);
        cli_diag_error(st, &diag, "render");
        return CLI_DATA;
    }
    write_options.fps = fps;
    write_options.progress = on_encode_progress;
    double stored = 0.0;
    st = gls_video_write(output, c, &write_options, &stored, &diag);
    cli_progress_done();
    gls_clip_free(c);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    printf("render: %zu frames %lux%lu at %.10g fps -> %s (%s); the container "
           "states %.6g fps%s\n", n, w, h, fps, output, codec_name, stored,
           fabs(stored - fps) > 1e-6 * fps ? ": give extract --fps" : "");
    return CLI_OK;
}
