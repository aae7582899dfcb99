/* glissando render: a trajectory in, a synthetic high-speed video out (the
 * test bench of 'extract'). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/io.h"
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
    "state rates above 1000 fps, so give extract --fps (or use .mp4).\n";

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
static double *read_edges_px(const char *input, double mmpx, size_t *n_out,
                             double *fps_out)
{
    static const char *const names[] = {"time_s", "left_mm", "right_mm"};
    static const int required[] = {1, 0, 0};
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_table *t = NULL;
    gls_status st = gls_table_read(input, names, required, 3, &t, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return NULL;
    }
    if (!t->present[1] && !t->present[2]) {
        cli_error("%s: no left_mm or right_mm column", input);
        gls_table_free(t);
        return NULL;
    }
    const size_t n = t->rows;
    if (n < 2) {
        cli_error("%s: %zu sample; a video needs at least 2", input, n);
        gls_table_free(t);
        return NULL;
    }
    const double fps = (double)(n - 1) / (t->data[(n - 1) * 3] - t->data[0]);
    if (!(fps > 0.0) || !isfinite(fps)) {
        cli_error("%s: time_s must increase", input);
        gls_table_free(t);
        return NULL;
    }
    double *lp = malloc(2 * n * sizeof *lp);
    if (!lp) {
        cli_error("render: out of memory");
        gls_table_free(t);
        return NULL;
    }
    double *rp = lp + n;
    for (size_t k = 0; k < n; k++) {
        const double l = t->present[1] ? t->data[k * 3 + 1] : t->data[k * 3 + 2];
        const double r = t->present[2] ? t->data[k * 3 + 2] : l;
        if (!(l >= 0.0) || !(r >= 0.0)) {
            cli_error("%s:%zu: distances must be >= 0 mm", input, t->line[k]);
            free(lp);
            gls_table_free(t);
            return NULL;
        }
        lp[k] = l / mmpx;
        rp[k] = r / mmpx;
    }
    gls_table_free(t);
    *n_out = n;
    *fps_out = fps;
    return lp;
}

int cmd_render(int argc, char **argv)
{
    const char *input = NULL, *output = NULL, *codec_name = "ffv1";
    double mmpx = 0.04;
    unsigned long w = 256, h = 256, seed = 1, quality = 0;
    gls_synth_options so = gls_synth_default_options();
    const char *size_text = NULL;
    double drift[2] = {0.0, 0.0};
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &output, "F", "video to write"),
         .alias = "-o"},
        {CLI_OPTION("--mm-per-px", CLI_OPT_DOUBLE, &mmpx, "X",
         "scale (default 0.04: 0.72 mm is 18 px)")},
        {CLI_OPTION("--size", CLI_OPT_STRING, &size_text, "WxH",
         "frame size (default 256x256)")},
        {CLI_OPTION("--length", CLI_OPT_DOUBLE, &so.length_px, "PX",
         "glottal length (default 160)")},
        {CLI_OPTION("--tilt", CLI_OPT_DOUBLE, &so.tilt_deg, "DEG",
         "glottal axis from the vertical, clockwise (default 0)")},
        {CLI_OPTION("--lens", CLI_OPT_DOUBLE, &so.lens_kappa, "K",
         "lens profile exponent along the glottis (default 1)")},
        {CLI_OPTION("--blur", CLI_OPT_DOUBLE, &so.blur_px, "PX",
         "Gaussian blur standard deviation (default 1)")},
        {CLI_OPTION("--noise", CLI_OPT_DOUBLE, &so.noise, "SD",
         "sensor noise, grey levels (default 0)")},
        {CLI_OPTION("--flicker", CLI_OPT_DOUBLE, &so.flicker, "F",
         "relative brightness flicker (default 0)")},
        {CLI_OPTION("--vignette", CLI_OPT_DOUBLE, &so.vignette, "V",
         "relative darkening at the corners (default 0)")},
        {CLI_OPTION("--drift", CLI_OPT_DOUBLES, drift, "DX,DY",
         "camera drift over the clip, px (default 0,0)"), .count = 2,
         .what = "in pixels"},
        {CLI_OPTION("--codec", CLI_OPT_STRING, &codec_name, "C",
         "ffv1, png, x264-lossless (lossless), x264, mpeg4 (lossy) (default "
         "ffv1)")},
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
    if (!(mmpx > 0.0)) {
        cli_error("--mm-per-px %g must be > 0", mmpx);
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
    gls_video_write_options wo = gls_video_write_default_options();
    if (gls_vcodec_parse(codec_name, &wo.codec) != GLS_OK) {
        cli_error("--codec '%s': use ffv1, png, x264-lossless, x264 or mpeg4",
                  codec_name);
        return CLI_USAGE;
    }
    wo.quality = (int)(quality > 63 ? 63 : quality);
    so.width = (size_t)w;
    so.height = (size_t)h;
    so.centre_x_px = 0.5 * (double)(w - 1);
    so.centre_y_px = 0.5 * (double)(h - 1);
    so.drift_x_px = drift[0];
    so.drift_y_px = drift[1];
    so.seed = seed;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (gls_synth_options_check(&so, &diag) != GLS_OK) {
        cli_diag_error(GLS_ERANGE, &diag, "render");
        return CLI_USAGE;
    }
    const cli_path paths[] = {CLI_IN("TRAJ.csv", input),
                              CLI_OUT("-o", output)};
    if (cli_check_paths("render", paths, 2) != CLI_CONTINUE)
        return CLI_USAGE;

    size_t n = 0;
    double fps = 0.0;
    double *lp = read_edges_px(input, mmpx, &n, &fps);
    if (!lp)
        return CLI_DATA;
    double *rp = lp + n;
    gls_clip *c = NULL;
    gls_status st = gls_synth_render(&so, lp, rp, n, &c, &diag);
    free(lp);
    if (st != GLS_OK) {
        /* The options were checked above: what is left is the data's. */
        snprintf(diag.file, sizeof diag.file, "%s", input);
        cli_diag_error(st, &diag, "render");
        return CLI_DATA;
    }
    wo.fps = fps;
    double stored = 0.0;
    st = gls_video_write(output, c, &wo, &stored, &diag);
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
