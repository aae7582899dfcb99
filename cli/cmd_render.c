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

const char cmd_render_usage[] =
    "usage: glissando render TRAJ.csv -o VIDEO [options]\n"
    "\n"
    "Renders a synthetic high-speed video of two bright vocal folds around a\n"
    "dark glottis whose left and right edges follow the trajectory's\n"
    "left_mm and right_mm (the medial-third distances from the midline),\n"
    "with a lens-shaped opening along the glottis. 'extract' should give\n"
    "the trajectory back. The container follows VIDEO's extension (.mkv,\n"
    ".avi, .mp4; 'f_%04d.png' for PNG frames); Matroska and AVI cannot\n"
    "state rates above 1000 fps, so give extract --fps (or use .mp4).\n"
    "\n"
    "  -o, --output F    video to write\n"
    "  --mm-per-px X     scale (default 0.04: 0.72 mm is 18 px)\n"
    "  --size WxH        frame size (default 256x256)\n"
    "  --length PX       glottal length (default 160)\n"
    "  --tilt DEG        glottal axis from the vertical, clockwise (default 0)\n"
    "  --lens K          lens profile exponent along the glottis (default 1)\n"
    "  --blur PX         Gaussian blur standard deviation (default 1)\n"
    "  --noise SD        sensor noise, grey levels (default 0)\n"
    "  --flicker F       relative brightness flicker (default 0)\n"
    "  --vignette V      relative darkening at the corners (default 0)\n"
    "  --drift DX,DY     camera drift over the clip, px (default 0,0)\n"
    "  --codec C         ffv1, png, x264-lossless (lossless), x264, mpeg4\n"
    "                    (lossy) (default ffv1)\n"
    "  --quality Q       x264 crf (default 23) or mpeg4 qscale (default 4)\n"
    "  --seed N          noise seed (default 1)\n";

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

/* "DX,DY" as two finite numbers. */
static int parse_xy(const char *text, double *x, double *y)
{
    char buf[128];
    const char *comma = strchr(text, ',');
    const size_t n = comma ? (size_t)(comma - text) : 0;
    if (!comma || n >= sizeof buf) {
        cli_error("--drift needs DX,DY in pixels, got '%s'", text);
        return 1;
    }
    memcpy(buf, text, n);
    buf[n] = '\0';
    return cli_parse_double("--drift", buf, x) ||
           cli_parse_double("--drift", comma + 1, y);
}

typedef struct {
    const char *input, *output, *codec_name;
    double mm_per_px, drift_x, drift_y;
    unsigned long width, height, seed, quality;
    gls_synth_options synth;
} render_args;

/* The command line into a; non-zero (after a message) on bad usage. */
static int parse_args(int argc, char **argv, render_args *a)
{
    a->input = a->output = NULL;
    a->codec_name = "ffv1";
    a->mm_per_px = 0.04;
    a->drift_x = a->drift_y = 0.0;
    a->width = a->height = 256;
    a->seed = 1;
    a->quality = 0;
    a->synth = gls_synth_default_options();
    gls_synth_options *so = &a->synth;
    for (int i = 1; i < argc; i++) {
        const char *v = NULL;
        int m, bad = 0;
#define OPT(name) ((m = cli_match(name, argc, argv, &i, &v)) != 0)
        if (argv[i][0] != '-') {
            if (a->input) {
                cli_error("render: one TRAJ.csv only");
                return 1;
            }
            a->input = argv[i];
            continue;
        }
        if (OPT("--output") || OPT("-o")) {
            bad = m < 0;
            a->output = v;
        } else if (OPT("--mm-per-px")) {
            bad = m < 0 || cli_parse_double("--mm-per-px", v, &a->mm_per_px);
            if (!bad && !(a->mm_per_px > 0.0)) {
                cli_error("--mm-per-px %g must be > 0", a->mm_per_px);
                bad = 1;
            }
        } else if (OPT("--size")) {
            bad = m < 0;
            if (!bad && parse_size(v, &a->width, &a->height)) {
                cli_error("--size needs WxH between 32 and 4096, got '%s'", v);
                bad = 1;
            }
        } else if (OPT("--length")) {
            bad = m < 0 || cli_parse_double("--length", v, &so->length_px);
        } else if (OPT("--tilt")) {
            bad = m < 0 || cli_parse_double("--tilt", v, &so->tilt_deg);
        } else if (OPT("--lens")) {
            bad = m < 0 || cli_parse_double("--lens", v, &so->lens_kappa);
        } else if (OPT("--blur")) {
            bad = m < 0 || cli_parse_double("--blur", v, &so->blur_px);
        } else if (OPT("--noise")) {
            bad = m < 0 || cli_parse_double("--noise", v, &so->noise);
        } else if (OPT("--flicker")) {
            bad = m < 0 || cli_parse_double("--flicker", v, &so->flicker);
        } else if (OPT("--vignette")) {
            bad = m < 0 || cli_parse_double("--vignette", v, &so->vignette);
        } else if (OPT("--drift")) {
            bad = m < 0 || parse_xy(v, &a->drift_x, &a->drift_y);
        } else if (OPT("--codec")) {
            bad = m < 0;
            a->codec_name = v;
        } else if (OPT("--quality")) {
            bad = m < 0 || cli_parse_ulong("--quality", v, &a->quality);
        } else if (OPT("--seed")) {
            bad = m < 0 || cli_parse_ulong("--seed", v, &a->seed);
        } else {
            cli_error("render: unknown option '%s' (see 'glissando help "
                      "render')", argv[i]);
            return 1;
        }
#undef OPT
        if (bad)
            return 1;
    }
    if (!a->input || !a->output) {
        cli_error("render: give TRAJ.csv and -o VIDEO");
        return 1;
    }
    return 0;
}

/* The trajectory's edges in pixels (*left, *right: n each, one block
 * freed with free(*left)) and its frame rate; non-zero after a message. */
static int read_edges(const render_args *a, double **left, double **right,
                      size_t *n_out, double *fps_out)
{
    static const char *const names[] = {"time_s", "left_mm", "right_mm"};
    static const int required[] = {1, 0, 0};
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_table *t = NULL;
    gls_status st = gls_table_read(a->input, names, required, 3, &t, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return 1;
    }
    int rc = 1;
    double *lp = NULL;
    const size_t n = t->rows;
    const double fps =
        n < 2 ? 0.0 : (double)(n - 1) / (t->data[(n - 1) * 3] - t->data[0]);
    if (!t->present[1] && !t->present[2]) {
        cli_error("%s: no left_mm or right_mm column", a->input);
    } else if (n < 2) {
        cli_error("%s: %zu sample; a video needs at least 2", a->input, n);
    } else if (!(fps > 0.0) || !isfinite(fps)) {
        cli_error("%s: time_s must increase", a->input);
    } else if (!(lp = malloc(2 * n * sizeof *lp))) {
        cli_error("render: out of memory");
    } else {
        rc = 0;
        for (size_t k = 0; k < n && rc == 0; k++) {
            const double l =
                t->present[1] ? t->data[k * 3 + 1] : t->data[k * 3 + 2];
            const double r = t->present[2] ? t->data[k * 3 + 2] : l;
            if (!(l >= 0.0) || !(r >= 0.0)) {
                cli_error("%s:%zu: distances must be >= 0 mm", a->input,
                          t->line[k]);
                rc = 1;
            }
            lp[k] = l / a->mm_per_px;
            lp[n + k] = r / a->mm_per_px;
        }
    }
    gls_table_free(t);
    if (rc != 0) {
        free(lp);
        return rc;
    }
    *left = lp;
    *right = lp + n;
    *n_out = n;
    *fps_out = fps;
    return 0;
}

int cmd_render(int argc, char **argv)
{
    render_args a;
    if (parse_args(argc, argv, &a))
        return CLI_USAGE;
    gls_video_write_options wo = gls_video_write_default_options();
    if (gls_vcodec_parse(a.codec_name, &wo.codec) != GLS_OK) {
        cli_error("--codec '%s': use ffv1, png, x264-lossless, x264 or mpeg4",
                  a.codec_name);
        return CLI_USAGE;
    }
    const gls_vcodec_type *ct = wo.codec;
    if (ct->quality_option && a.quality > 0 &&
        (a.quality < (unsigned long)ct->quality_min ||
         a.quality > (unsigned long)ct->quality_max)) {
        cli_error("--quality %lu: %s takes %d to %d", a.quality, ct->name,
                  ct->quality_min, ct->quality_max);
        return CLI_USAGE;
    }
    wo.quality = ct->quality_option ? (int)a.quality : 0;
    gls_synth_options so = a.synth;
    so.width = (size_t)a.width;
    so.height = (size_t)a.height;
    so.centre_x_px = 0.5 * (double)(a.width - 1);
    so.centre_y_px = 0.5 * (double)(a.height - 1);
    so.drift_x_px = a.drift_x;
    so.drift_y_px = a.drift_y;
    so.seed = a.seed;
    if (gls_same_file(a.input, a.output)) {
        cli_error("render: output %s is the input; choose another name",
                  a.output);
        return CLI_USAGE;
    }
    double *lp = NULL, *rp = NULL, fps = 0.0;
    size_t n = 0;
    if (read_edges(&a, &lp, &rp, &n, &fps))
        return CLI_DATA;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_clip *c = NULL;
    gls_status st = gls_synth_render(&so, lp, rp, n, &c, &diag);
    free(lp);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "render");
        return st == GLS_ERANGE ? CLI_USAGE : CLI_DATA;
    }
    wo.fps = fps;
    double stored = 0.0;
    st = gls_video_write(a.output, c, &wo, &stored, &diag);
    gls_clip_free(c);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    printf("render: %zu frames %lux%lu at %.10g fps -> %s (%s); the container "
           "states %.6g fps%s\n", n, a.width, a.height, fps, a.output,
           a.codec_name, stored,
           fabs(stored - fps) > 1e-6 * fps ? ": give extract --fps" : "");
    return CLI_OK;
}
