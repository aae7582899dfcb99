/* glissando extract: a high-speed video in, vocal-fold edge trajectories
 * out (seed §2.2). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands.h"
#include "glissando/glottis.h"
#include "glissando/glottis_draw.h"
#include "glissando/glottis_traj.h"
#include "glissando/io.h"
#include "glissando/invert.h"
#include "glissando/pvg.h"
#include "glissando/video.h"

typedef struct {
    const char *video, *output, *kymogram, *overlay, *mask, *pvg, *pvg_plot;
    const char *masks;       /* --masks: a segmentation made elsewhere */
    char masks_read[4200];   /* what is read for it (a BAGLS folder: its
                                N_seg.png files as a pattern) */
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

/* Where the segmentation came from: glissando's own (info NULL), or
 * masks, what was found in them and, with a video, how they agree with
 * glissando's own segmentation of it (agree NULL: not compared). */
typedef struct {
    const gls_glottis_masks_info *info;
    const gls_glottis_agreement *agree;
    size_t offset;            /* the video frame of the first mask */
} extract_seg;

/* The trajectory CSV: the library's conversion of the measurement, with
 * what the command line says of the recording, and its writer. */
static gls_status write_csv(const extract_args *a, const gls_clip *c, double fps,
                            const char *fps_source, const gls_glottis *g,
                            const extract_seg *seg, gls_diag *diag)
{
    gls_glottis_traj_options o = gls_glottis_traj_default_options();
    o.fs_hz = fps;
    o.fps_source = fps_source;
    if (a->have_mm) {
        const int src = GLS_CALIBRATION_ASSUMED + a->calibration;
        o.mm_per_px = a->mm_per_px;
        o.mm_per_px_source = gls_calibration_name(src);
        o.mm_per_px_rel_sd = isfinite(a->mm_rel_sd)
                                 ? a->mm_rel_sd
                                 : gls_calibration_default_rel_sd(src);
    }
    o.swap_sides = a->swap;
    o.frame_offset = seg->offset;
    o.source = a->video ? a->video : a->masks;
    if (seg->info) {
        o.masks = a->masks;
        o.masks_info = seg->info;
        o.agreement = seg->agree;
    }
    gls_glottis_traj *x = NULL;
    gls_status st = gls_glottis_to_traj(g, c, &o, &x, diag);
    if (st == GLS_OK)
        st = gls_glottis_traj_write(a->output, x, diag);
    gls_glottis_traj_free(x);
    return st;
}

/* Each PNG mask's text: the sub-pixel rows of its frame. */
typedef struct {
    const gls_glottis *g;
    char *buf;
    size_t cap;
} mask_text_ctx;

static const char *mask_text(void *user, size_t k)
{
    mask_text_ctx *t = user;
    return gls_glottis_mask_text(t->g, k, t->buf, t->cap) ? t->buf : NULL;
}

/* The segmentation of every frame, white on black, written losslessly
 * (FFV1 for video containers, PNG frames for a .png pattern, which carry
 * their frame's sub-pixel rows so that --masks reads them back exactly). */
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
    for (size_t k = 0; k < c->n; k++) /* c: the frames measured */
        gls_glottis_mask(g, k, gls_clip_frame(m, k));
    gls_video_write_options wo;
    mask_text_ctx t = {g, NULL, gls_glottis_mask_text_len(g)};
    st = gls_video_mask_options(a->mask, fps, &wo, &diag);
    if (st == GLS_OK && wo.codec == gls_vcodec_png) {
        t.buf = malloc(t.cap);
        st = t.buf ? GLS_OK : GLS_ENOMEM;
        wo.frame_text_key = GLS_GLOTTIS_MASK_TEXT_KEY;
        wo.frame_text = mask_text;
        wo.frame_text_user = &t;
    }
    if (st == GLS_OK)
        st = gls_video_write(a->mask, m, &wo, NULL, &diag);
    free(t.buf);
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
        cli_warn(GLS_WARNING_LOW_CONTRAST, 100.0 * geo->contrast,
                 cli_in_pipeline ? "the kymogram" : "the overlays (--overlay)");
    if ((double)geo->segmented_frames < 0.2 * (double)n)
        cli_warn(GLS_WARNING_FEW_SEGMENTED, geo->segmented_frames, n);
    if (geo->midline_stability_deg > 3.0 || geo->midline_stability_px > 2.0)
        cli_warn(GLS_WARNING_MIDLINE_UNSTABLE, geo->midline_stability_deg,
                 geo->midline_stability_px,
                 cli_in_pipeline ? "the edges may be measured from a tilted midline "
                                  "(check the kymogram)"
                                : "consider --midline");
}

/* The video (a->video) into *c, its options checked against the first
 * frame before the whole clip is decoded (check: go, NULL: none).
 * Returns CLI_OK or the exit code, the error printed. */
static int read_video(const extract_args *a, const gls_glottis_options *check,
                      gls_clip **c)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_video_read_options first = gls_video_read_default_options();
    first.max_frames = 1;
    *c = NULL;
    gls_status st = gls_video_read(a->video, &first, c, &diag);
    if (st == GLS_OK) {
        const gls_status ost =
            check ? gls_glottis_options_check(check, (*c)->width, (*c)->height,
                                              &diag)
                  : GLS_OK;
        gls_clip_free(*c);
        *c = NULL;
        if (ost != GLS_OK) {
            cli_diag_error(ost, &diag, a->video);
            return CLI_USAGE;
        }
        st = gls_video_read(a->video, NULL, c, &diag);
    }
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    if ((*c)->n < 2) {
        cli_error("%s: one image, not a clip: extraction needs at least 2 frames "
                  "(a video, or an image sequence such as DIR/frame_%%04d.png)", a->video);
        gls_clip_free(*c);
        *c = NULL;
        return CLI_DATA;
    }
    return CLI_OK;
}

/* What --masks names as something gls_video_read reads, into
 * a->masks_read: a folder of BAGLS-style N_seg.png files becomes the
 * pattern DIR/%d_seg.png (numbered from 0 to 4, as FFmpeg looks for the
 * first). Returns CLI_OK, or CLI_DATA with the error printed. */
static int resolve_masks(extract_args *a)
{
    struct stat sb;
    snprintf(a->masks_read, sizeof a->masks_read, "%s", a->masks);
    if (stat(a->masks, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return CLI_OK;
    DIR *d = opendir(a->masks);
    if (!d) {
        cli_error("%s: cannot open the masks' folder: %s", a->masks,
                  strerror(errno));
        return CLI_DATA;
    }
    long first = -1;
    size_t count = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        char *end = NULL;
        const long v = strtol(e->d_name, &end, 10);
        if (end == e->d_name || e->d_name[0] == '-' || e->d_name[0] == '+' ||
            strcmp(end, "_seg.png") != 0)
            continue;
        count++;
        if (first < 0 || v < first)
            first = v;
    }
    closedir(d);
    if (count == 0 || first > 4) {
        cli_error("%s: %s; give the masks as a pattern ('DIR/m_%%04d.png') "
                  "or a video", a->masks,
                  count ? "its N_seg.png files are numbered from above 4"
                        : "no BAGLS-style N_seg.png masks in this folder");
        return CLI_DATA;
    }
    const size_t len = strlen(a->masks);
    snprintf(a->masks_read, sizeof a->masks_read, "%s%s%%d_seg.png", a->masks,
             len && a->masks[len - 1] == '/' ? "" : "/");
    return CLI_OK;
}

/* The frames of video v that the masks (n of them) cover, from a's
 * --mask-offset, as a view into v (not to be freed) in *view. Returns
 * CLI_OK, or CLI_DATA with the error printed. */
static int mask_view(const extract_args *a, const gls_clip *v, size_t n,
                     gls_clip *view)
{
    const size_t off = a->mask_offset;
    if (!a->have_offset && n != v->n) {
        cli_error("%s: %zu masks for the %zu frames of %s; every frame needs "
                  "its mask, or give --mask-offset N if they start at video "
                  "frame N", a->masks, n, v->n, a->video);
        return CLI_DATA;
    }
    if (off >= v->n || n > v->n - off) {
        cli_error("%s: %zu masks from frame %zu run past the %zu frames of "
                  "%s; check --mask-offset", a->masks, n, off, v->n, a->video);
        return CLI_DATA;
    }
    *view = *v;
    view->n = n;
    view->data = gls_clip_frame(v, off);
    return CLI_OK;
}

/* With a video: glissando's own segmentation of it, to check that the
 * masks mark its glottis (the masks' medial centre within a quarter of
 * the glottal length, at least 10 px, of its midline) and to say how the
 * two agree, into *agree. Returns CLI_OK (*have 0 if the video's own
 * segmentation finds no glottis: a warning), or CLI_DATA with the error
 * printed. */
static int check_against_video(const extract_args *a, const gls_clip *video,
                               const gls_glottis_options *go,
                               const gls_glottis *ext,
                               gls_glottis_agreement *agree, int *have)
{
    *have = 0;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_glottis *own = NULL;
    const gls_status st = gls_glottis_extract(video, go, &own, &diag);
    if (st != GLS_OK) {
        cli_warn(GLS_WARNING_MASKS_UNCHECKED, a->video, diag.message);
        return CLI_OK;
    }
    const gls_status cst = gls_glottis_compare(own, ext, a->mask_offset, agree);
    gls_glottis_free(own);
    if (cst != GLS_OK) {
        cli_error("%s: cannot compare the masks with the video (%s)", a->masks,
                  gls_strerror(cst));
        return CLI_DATA;
    }
    const double reach = fmax(10.0, 0.25 * agree->own_length_px);
    if (agree->centre_px > reach) {
        cli_error("%s: the masks' glottis lies %.0f px from the glottis in %s "
                  "(its midline, %.0f px long): they do not mark this video's "
                  "glottis; check the masks belong to this clip (and "
                  "--mask-offset)", a->masks, agree->centre_px, a->video,
                  agree->own_length_px);
        return CLI_DATA;
    }
    *have = 1;
    return CLI_OK;
}

/* The frame rate: --fps, or the container's (warned about when below
 * high-speed rates). Returns 0, or -1 with the error printed. */
static int frame_rate(const extract_args *a, const gls_clip *c, double *fps,
                      const char **fps_source)
{
    const char *name = a->video ? a->video : a->masks;
    *fps = a->fps;
    *fps_source = "given";
    if (a->have_fps)
        return 0;
    *fps = c->fps_container;
    *fps_source = "container";
    if (!(*fps > 0.0)) {
        cli_error("%s: the container states no frame rate; give --fps HZ",
                  name);
        return -1;
    }
    if (*fps < 1000.0)
        cli_warn(GLS_WARNING_CONTAINER_FPS_SLOW, name, *fps,
                 "give --fps HZ, the camera's recording rate");
    return 0;
}

/* The masks' texts, one per frame (NULL where none), as read. */
typedef struct {
    char **text;
    size_t n, cap;            /* frames seen (the last with a text + 1) */
    int failed;               /* out of memory: texts not kept */
} mask_texts;

static void keep_text(void *user, size_t k, const char *text)
{
    mask_texts *t = user;
    if (t->failed)
        return;
    if (k >= t->cap) {
        const size_t cap = k + 1 > 2 * t->cap ? k + 1 : 2 * t->cap;
        char **p = realloc(t->text, cap * sizeof *p);
        if (!p) {
            t->failed = 1;
            return;
        }
        memset(p + t->cap, 0, (cap - t->cap) * sizeof *p);
        t->text = p;
        t->cap = cap;
    }
    if (k >= t->n)
        t->n = k + 1;
    free(t->text[k]);
    t->text[k] = strdup(text);
    t->failed = !t->text[k];
}

static void texts_free(mask_texts *t)
{
    for (size_t k = 0; k < t->cap; k++)
        free(t->text[k]);
    free(t->text);
}

/* The inputs and the measurement of one run. */
typedef struct {
    gls_clip *video, *masks;  /* owned; either may be NULL */
    gls_clip view;            /* the video's frames the masks cover */
    const gls_clip *c;        /* the frames measured */
    gls_glottis *g;
    gls_glottis_masks_info info;
    gls_glottis_agreement agree;
    int have_agree;
} extract_run;

static void run_free(extract_run *r)
{
    gls_glottis_free(r->g);
    gls_clip_free(r->masks);
    gls_clip_free(r->video);
}

/* Reads the masks and measures the glottis from them (over the video's
 * frames they cover, if there is a video). Returns CLI_OK or the exit
 * code, the error printed. */
static int measure_masks(extract_args *a, const gls_glottis_options *go,
                         extract_run *r)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    int rc = resolve_masks(a);
    if (rc != CLI_OK)
        return rc;
    mask_texts texts = {NULL, 0, 0, 0};
    gls_video_read_options ro = gls_video_read_default_options();
    ro.frame_text_key = GLS_GLOTTIS_MASK_TEXT_KEY;
    ro.frame_text = keep_text;
    ro.frame_text_user = &texts;
    gls_status st = gls_video_read(a->masks_read, &ro, &r->masks, &diag);
    if (st != GLS_OK) {
        texts_free(&texts);
        cli_diag_error(st, &diag, a->masks);
        return CLI_DATA;
    }
    r->c = r->masks;
    if (r->video) {
        rc = mask_view(a, r->video, r->masks->n, &r->view);
        if (rc != CLI_OK) {
            texts_free(&texts);
            return rc;
        }
        r->c = &r->view;
    }
    /* every frame's (some may be NULL: the masks are then read from
     * their pixels) */
    const int have_texts = texts.n == r->masks->n && !texts.failed;
    st = gls_glottis_from_masks(r->masks, r->video ? &r->view : NULL,
                                have_texts ? (const char *const *)texts.text
                                           : NULL,
                                go, &r->info, &r->g, &diag);
    texts_free(&texts);
    if (st != GLS_OK) {
        char ctx[4300];
        snprintf(ctx, sizeof ctx, "%s", a->masks);
        cli_diag_error(st, &diag, ctx);
        return CLI_DATA;
    }
    if (2 * r->info.dropped_frames > r->masks->n)
        cli_warn(GLS_WARNING_MASK_BLOBS, a->masks, r->info.dropped_frames,
                 r->masks->n, r->info.dropped_px);
    if (r->video)
        return check_against_video(a, r->video, go, r->g, &r->agree,
                                   &r->have_agree);
    return CLI_OK;
}

/* Segments the video with glissando's own method. Returns CLI_OK or the
 * exit code, the error printed. */
static int measure_video(const extract_args *a, const gls_glottis_options *go,
                         extract_run *r)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    r->c = r->video;
    const gls_status st = gls_glottis_extract(r->video, go, &r->g, &diag);
    if (st == GLS_OK)
        return CLI_OK;
    if (st == GLS_ENODATA && !a->have_roi && diag.message[0]) {
        /* The library says why; the program says what to try. */
        const size_t len = strlen(diag.message);
        snprintf(diag.message + len, sizeof diag.message - len,
                 "; check the clip or give --roi x,y,w,h");
    }
    cli_diag_error(st, &diag, a->video);
    /* The options were checked against the frames: what is left is the
     * clip's. */
    return CLI_DATA;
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

/* Everything but the trajectory CSV: kymogram, overlays, masks, PVG. */
static int write_extras(const extract_args *a, const extract_run *r,
                        double fps)
{
    const gls_clip *c = r->c;
    const gls_glottis *g = r->g;
    gls_diag diag;
    gls_diag_clear(&diag);
    int rc = CLI_OK;
    if (a->kymogram) {
        gls_glottis_draw_options dro = gls_glottis_draw_default_options();
        dro.fps = fps;
        dro.mm_per_px = a->have_mm ? a->mm_per_px : 0.0;
        const gls_status st = gls_glottis_draw_kymogram(a->kymogram, g, c, &dro,
                                                        &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, "kymogram");
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK && a->overlay) {
        if (mkdir(a->overlay, 0755) != 0 && errno != EEXIST) {
            cli_error("%s: cannot make the overlay folder: %s", a->overlay,
                      strerror(errno));
            rc = CLI_DATA;
        }
        const size_t want =
            a->overlay_frames == 0 || a->overlay_frames > c->n ? c->n
                                                               : a->overlay_frames;
        for (size_t j = 0; j < want && rc == CLI_OK; j++) {
            const size_t k = want > 1 ? j * (c->n - 1) / (want - 1) : 0;
            char path[4200];
            snprintf(path, sizeof path, "%s/overlay_%06zu.png", a->overlay, k);
            const gls_status st = gls_glottis_draw_overlay(path, g, c, k, &diag);
            if (st != GLS_OK) {
                cli_diag_error(st, &diag, "overlay");
                rc = CLI_DATA;
            }
        }
    }
    if (rc == CLI_OK && a->mask)
        rc = write_mask(a, c, fps, g);
    if (rc == CLI_OK && (a->pvg || a->pvg_plot))
        rc = write_pvg(a, fps, g);
    return rc;
}

int cmd_extract(int argc, char **argv)
{
    extract_args a;
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != CLI_CONTINUE)
        return parsed;
    const cli_path paths[] = {
        CLI_IN("VIDEO", a.video),
        CLI_IN("--masks", a.masks),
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
    const gls_glottis_options go = glottis_options(&a);
    extract_run r;
    memset(&r, 0, sizeof r);
    int rc = a.video ? read_video(&a, a.masks ? NULL : &go, &r.video) : CLI_OK;
    if (rc == CLI_OK)
        rc = a.masks ? measure_masks(&a, &go, &r) : measure_video(&a, &go, &r);
    double fps = 0.0;
    const char *fps_source = NULL;
    if (rc == CLI_OK && frame_rate(&a, a.video ? r.video : r.masks, &fps,
                                   &fps_source) != 0)
        rc = CLI_DATA;
    if (rc != CLI_OK) {
        run_free(&r);
        return rc;
    }
    const extract_seg seg = {a.masks ? &r.info : NULL,
                             r.have_agree ? &r.agree : NULL,
                             a.masks && a.video ? a.mask_offset : 0};
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st = write_csv(&a, r.c, fps, fps_source, r.g, &seg, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        rc = CLI_DATA;
    }
    if (rc == CLI_OK)
        rc = write_extras(&a, &r, fps);
    if (rc == CLI_OK) {
        const gls_clip *c = r.c;
        const gls_glottis_geometry *geo = gls_glottis_get_geometry(r.g);
        warn_quality(geo, c->n);
        printf("extract: %s: %zu frames %zux%zu (%s, %s), %.10g fps (%s)",
               a.video ? a.video : a.masks, c->n, c->width, c->height,
               c->codec, c->colour ? "colour" : "grey", fps, fps_source);
        if (a.have_fps && c->fps_container > 0.0)
            printf(" (the container states %.6g)", c->fps_container);
        if (a.masks)
            printf("\nextract: segmentation from the masks %s%s", a.masks,
                   r.have_agree ? "" : " (not compared with the video's)");
        if (r.have_agree)
            printf(" (against glissando's own: area r %.3f, edges %.2f/%.2f "
                   "px median, midline %.2f deg)", r.agree.area_r,
                   r.agree.left_median_px, r.agree.right_median_px,
                   r.agree.angle_deg);
        printf("\nextract: midline %.2f deg, glottal length %.1f px, "
               "open in %zu frames, drift %.2f px; distances in %s -> %s\n",
               geo->angle_deg, geo->length_px, geo->open_frames, geo->drift_px,
               a.have_mm ? "mm" : "PIXELS (no --mm-per-px)", a.output);
    }
    run_free(&r);
    return rc;
}
