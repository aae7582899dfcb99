/* The extract stage: a high-speed video (or masks made elsewhere) to
 * vocal-fold edge trajectories, with the kymogram, the phonovibrogram,
 * overlays and masks (seed §2.2; see glissando/pipeline.h). What
 * `glissando extract` and the report's pipeline run. */
#define _POSIX_C_SOURCE 200809L
#include "glissando/pipeline.h"

#include "pipeline/pipeline_impl.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "glissando/glottis_draw.h"
#include "glissando/glottis_traj.h"
#include "glissando/output.h"
#include "glissando/pvg.h"
#include "glissando/traj.h"
#include "glissando/video.h"

gls_pipeline_extract_options gls_pipeline_extract_default_options(void)
{
    gls_pipeline_extract_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.mm_per_px_rel_sd = NAN;
    o.calibration = GLS_CALIBRATION_ASSUMED;
    o.glottis = gls_glottis_default_options();
    o.overlay_frames = 12;
    return o;
}

/* Puts "context: " before diag's message (gls_strerror(st)'s where it
 * has none), so that the message says what failed. Returns st. */
static gls_status in_context(gls_status st, gls_diag *diag, const char *context)
{
    const size_t cap = sizeof diag->message;
    char msg[sizeof diag->message];
    snprintf(msg, sizeof msg, "%s", diag->message[0] ? diag->message : gls_strerror(st));
    const int k = snprintf(diag->message, cap, "%s: ", context);
    const size_t at = k > 0 && (size_t)k < cap ? (size_t)k : cap - 1;
    size_t m = strlen(msg);
    if (m > cap - 1 - at)
        m = cap - 1 - at;
    memcpy(diag->message + at, msg, m);
    diag->message[at + m] = '\0';
    return st;
}

/* A failure about file: diag names it, the message formatted. Returns st. */
static gls_status fail_at(gls_status st, gls_diag *diag, const char *file, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static gls_status fail_at(gls_status st, gls_diag *diag, const char *file, const char *fmt, ...)
{
    gls_diag_clear(diag);
    gls_diag_at(diag, file, 0, 0, NULL);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(diag->message, sizeof diag->message, fmt, ap);
    va_end(ap);
    return st;
}

/* Appends a warning; out of memory the list stays as it was (a warning
 * is not worth failing the stage for, and the outputs are written). */
static void warn(gls_warning_list *l, gls_warning_code code, ...)
{
    if (!l)
        return;
    va_list ap;
    va_start(ap, code);
    (void)gls_warning_list_vadd(l, code, NAN, NAN, ap);
    va_end(ap);
}

/* The inputs and the measurement of one run. */
typedef struct {
    const gls_pipeline_extract_options *o;
    gls_warning_list *warnings;
    gls_diag *diag;
    gls_pipeline_extract_failure failed; /* where it stopped */
    char masks_read[4200];    /* what is read for the masks (a BAGLS folder:
                                 its N_seg.png files as a pattern) */
    gls_clip *video, *masks;  /* owned; either may be NULL */
    gls_clip view;            /* the video's frames the masks cover */
    const gls_clip *c;        /* the frames measured */
    gls_glottis *g;
    gls_glottis_masks_info info;
    gls_glottis_agreement agree;
    int have_agree;
    double fps;
    const char *fps_source;
} extract_run;

static void run_free(extract_run *r)
{
    gls_glottis_free(r->g);
    gls_clip_free(r->masks);
    gls_clip_free(r->video);
}

/* The video into r->video, the segmentation's options checked against
 * its first frame before the whole clip is decoded (check 0: not, the
 * masks say where the glottis is). */
static gls_status read_video(extract_run *r, int check)
{
    const gls_pipeline_extract_options *o = r->o;
    gls_diag *diag = r->diag;
    gls_video_read_options first = gls_video_read_default_options();
    first.max_frames = 1;
    gls_status st = gls_video_read(o->video, &first, &r->video, diag);
    if (st == GLS_OK) {
        const gls_status ost =
            check ? gls_glottis_options_check(&o->glottis, r->video->width, r->video->height,
                                              diag)
                  : GLS_OK;
        gls_clip_free(r->video);
        r->video = NULL;
        if (ost != GLS_OK) {
            r->failed = GLS_PIPELINE_EXTRACT_OPTIONS;
            return in_context(ost, diag, o->video);
        }
        st = gls_video_read(o->video, NULL, &r->video, diag);
    }
    if (st != GLS_OK)
        return st;
    if (r->video->n < 2)
        return fail_at(GLS_ENODATA, diag, o->video,
                       "one image, not a clip: extraction needs at least 2 frames (a video, "
                       "or an image sequence such as DIR/frame_%%04d.png)");
    return GLS_OK;
}

/* What the masks name as something gls_video_read reads, into
 * r->masks_read: a folder of BAGLS-style N_seg.png files becomes the
 * pattern DIR/%d_seg.png (numbered from 0 to 4, as FFmpeg looks for the
 * first). */
static gls_status resolve_masks(extract_run *r)
{
    const char *masks = r->o->masks;
    struct stat sb;
    snprintf(r->masks_read, sizeof r->masks_read, "%s", masks);
    if (stat(masks, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return GLS_OK;
    DIR *d = opendir(masks);
    if (!d)
        return fail_at(GLS_EIO, r->diag, masks, "cannot open the masks' folder: %s",
                       strerror(errno));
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
    if (count == 0 || first > 4)
        return fail_at(GLS_ENODATA, r->diag, masks,
                       "%s; give the masks as a pattern ('DIR/m_%%04d.png') or a video",
                       count ? "its N_seg.png files are numbered from above 4"
                             : "no BAGLS-style N_seg.png masks in this folder");
    const size_t len = strlen(masks);
    snprintf(r->masks_read, sizeof r->masks_read, "%s%s%%d_seg.png", masks,
             len && masks[len - 1] == '/' ? "" : "/");
    return GLS_OK;
}

/* The frames of the video that the masks (n of them) cover, from the
 * mask offset, as a view into the video (not to be freed) in r->view. */
static gls_status mask_view(extract_run *r, size_t n)
{
    const gls_pipeline_extract_options *o = r->o;
    const gls_clip *v = r->video;
    const size_t off = o->mask_offset;
    const char *opt = o->mask_offset_option;
    if (!o->have_mask_offset && n != v->n) {
        if (opt)
            return fail_at(GLS_ENODATA, r->diag, o->masks,
                           "%zu masks for the %zu frames of %s; every frame needs its mask, "
                           "or give %s N if they start at video frame N",
                           n, v->n, o->video, opt);
        return fail_at(GLS_ENODATA, r->diag, o->masks,
                       "%zu masks for the %zu frames of %s; every frame needs its mask, or "
                       "a mask offset if they start later", n, v->n, o->video);
    }
    if (off >= v->n || n > v->n - off)
        return fail_at(GLS_ENODATA, r->diag, o->masks,
                       "%zu masks from frame %zu run past the %zu frames of %s; check %s",
                       n, off, v->n, o->video, opt ? opt : "the mask offset");
    r->view = *v;
    r->view.n = n;
    r->view.data = gls_clip_frame(v, off);
    return GLS_OK;
}

/* With a video: glissando's own segmentation of it, to check that the
 * masks mark its glottis (the masks' medial centre within a quarter of
 * the glottal length, at least 10 px, of its midline) and to say how the
 * two agree, into r->agree (r->have_agree 0 if the video's own
 * segmentation finds no glottis: a warning). */
static gls_status check_against_video(extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    r->have_agree = 0;
    gls_diag own_diag;
    gls_diag_clear(&own_diag);
    gls_glottis *own = NULL;
    const gls_status st = gls_glottis_extract(r->video, &o->glottis, &own, &own_diag);
    if (st != GLS_OK) {
        warn(r->warnings, GLS_WARNING_MASKS_UNCHECKED, o->video, own_diag.message);
        return GLS_OK;
    }
    const gls_status cst = gls_glottis_compare(own, r->g, o->mask_offset, &r->agree);
    gls_glottis_free(own);
    if (cst != GLS_OK)
        return fail_at(cst, r->diag, o->masks, "cannot compare the masks with the video (%s)",
                       gls_strerror(cst));
    const double reach = fmax(10.0, 0.25 * r->agree.own_length_px);
    if (r->agree.centre_px > reach) {
        char again[300] = "";
        if (o->mask_offset_option)
            snprintf(again, sizeof again, " (and %s)", o->mask_offset_option);
        return fail_at(GLS_EFORMAT, r->diag, o->masks,
                       "the masks' glottis lies %.0f px from the glottis in %s (its "
                       "midline, %.0f px long): they do not mark this video's glottis; check "
                       "the masks belong to this clip%s", r->agree.centre_px, o->video,
                       r->agree.own_length_px, again);
    }
    r->have_agree = 1;
    return GLS_OK;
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

/* Reads the masks and measures the glottis from them (over the video's
 * frames they cover, if there is a video). */
static gls_status measure_masks(extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    gls_status st = resolve_masks(r);
    if (st != GLS_OK)
        return st;
    mask_texts texts = {NULL, 0, 0, 0};
    gls_video_read_options ro = gls_video_read_default_options();
    ro.frame_text_key = GLS_GLOTTIS_MASK_TEXT_KEY;
    ro.frame_text = keep_text;
    ro.frame_text_user = &texts;
    st = gls_video_read(r->masks_read, &ro, &r->masks, r->diag);
    if (st != GLS_OK) {
        texts_free(&texts);
        return in_context(st, r->diag, o->masks);
    }
    r->c = r->masks;
    if (r->video) {
        st = mask_view(r, r->masks->n);
        if (st != GLS_OK) {
            texts_free(&texts);
            return st;
        }
        r->c = &r->view;
    }
    /* every frame's (some may be NULL: the masks are then read from
     * their pixels) */
    const int have_texts = texts.n == r->masks->n && !texts.failed;
    st = gls_glottis_from_masks(r->masks, r->video ? &r->view : NULL,
                                have_texts ? (const char *const *)texts.text : NULL,
                                &o->glottis, &r->info, &r->g, r->diag);
    texts_free(&texts);
    if (st != GLS_OK) {
        r->failed = GLS_PIPELINE_EXTRACT_SEGMENT;
        return in_context(st, r->diag, o->masks);
    }
    if (2 * r->info.dropped_frames > r->masks->n)
        warn(r->warnings, GLS_WARNING_MASK_BLOBS, o->masks, r->info.dropped_frames,
             r->masks->n, r->info.dropped_px);
    if (r->video) {
        st = check_against_video(r);
        if (st != GLS_OK)
            r->failed = GLS_PIPELINE_EXTRACT_SEGMENT;
    }
    return st;
}

/* Segments the video with glissando's own method. */
static gls_status measure_video(extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    gls_diag *diag = r->diag;
    r->c = r->video;
    const gls_status st = gls_glottis_extract(r->video, &o->glottis, &r->g, diag);
    if (st == GLS_OK)
        return GLS_OK;
    r->failed = GLS_PIPELINE_EXTRACT_SEGMENT;
    if (st == GLS_ENODATA && !o->glottis.have_roi && diag->message[0] && o->roi_option) {
        /* The library says why, and what to try. */
        const size_t len = strlen(diag->message);
        snprintf(diag->message + len, sizeof diag->message - len,
                 "; check the clip or give %s", o->roi_option);
    }
    return in_context(st, diag, o->video);
}

/* The frame rate: the given one, or the container's (warned about when
 * below high-speed rates). */
static gls_status frame_rate(extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    const gls_clip *c = o->video ? r->video : r->masks;
    const char *name = o->video ? o->video : o->masks;
    r->fps = o->fps_hz;
    r->fps_source = "given";
    if (o->fps_hz > 0.0)
        return GLS_OK;
    r->fps = c->fps_container;
    r->fps_source = "container";
    char advice[300];
    if (!(r->fps > 0.0)) {
        r->failed = GLS_PIPELINE_EXTRACT_FPS;
        return fail_at(GLS_ENODATA, r->diag, name,
                       "the container states no frame rate; give %s",
                       o->fps_option ? o->fps_option : "the recording's frame rate");
    }
    if (r->fps < 1000.0) {
        if (o->fps_option)
            snprintf(advice, sizeof advice, "give %s, the camera's recording rate",
                     o->fps_option);
        else
            snprintf(advice, sizeof advice, "give the camera's recording rate");
        warn(r->warnings, GLS_WARNING_CONTAINER_FPS_SLOW, name, r->fps, advice);
    }
    return GLS_OK;
}

/* The trajectory CSV: the library's conversion of the measurement, with
 * what the options say of the recording, and its writer. */
static gls_status write_csv(const extract_run *r)
{
    const gls_pipeline_extract_options *a = r->o;
    gls_glottis_traj_options o = gls_glottis_traj_default_options();
    o.fs_hz = r->fps;
    o.fps_source = r->fps_source;
    if (a->mm_per_px > 0.0) {
        const int src = a->calibration;
        o.mm_per_px = a->mm_per_px;
        o.mm_per_px_source = gls_calibration_name(src);
        o.mm_per_px_rel_sd = isfinite(a->mm_per_px_rel_sd)
                                 ? a->mm_per_px_rel_sd
                                 : gls_calibration_default_rel_sd(src);
    }
    o.swap_sides = a->swap_sides;
    o.frame_offset = a->masks && a->video ? a->mask_offset : 0;
    o.source = a->video ? a->video : a->masks;
    if (a->masks) {
        o.masks = a->masks;
        o.masks_info = &r->info;
        o.agreement = r->have_agree ? &r->agree : NULL;
    }
    gls_glottis_traj *x = NULL;
    gls_status st = gls_glottis_to_traj(r->g, r->c, &o, &x, r->diag);
    if (st == GLS_OK)
        st = gls_glottis_traj_write(a->trajectory, x, a->batch, r->diag);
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
 * their frame's sub-pixel rows so that masks read back exactly). */
static gls_status write_mask(const extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    const gls_clip *c = r->c;
    gls_diag *diag = r->diag;
    gls_clip *m = NULL;
    gls_status st = gls_clip_alloc(&m, c->width, c->height, c->n);
    if (st != GLS_OK)
        return fail_at(st, diag, o->mask, "cannot hold the masks (%s)", gls_strerror(st));
    for (size_t k = 0; k < c->n; k++) /* c: the frames measured */
        gls_glottis_mask(r->g, k, gls_clip_frame(m, k));
    gls_video_write_options wo;
    mask_text_ctx t = {r->g, NULL, gls_glottis_mask_text_len(r->g)};
    st = gls_video_mask_options(o->mask, r->fps, &wo, diag);
    if (st == GLS_OK && wo.codec == gls_vcodec_png) {
        t.buf = malloc(t.cap);
        st = t.buf ? GLS_OK : GLS_ENOMEM;
        wo.frame_text_key = GLS_GLOTTIS_MASK_TEXT_KEY;
        wo.frame_text = mask_text;
        wo.frame_text_user = &t;
    }
    if (st == GLS_OK)
        st = gls_video_write(o->mask, m, &wo, NULL, diag);
    free(t.buf);
    gls_clip_free(m);
    return st == GLS_OK ? GLS_OK : in_context(st, diag, o->mask_option ? o->mask_option : "masks");
}

/* The phonovibrogram of the segmentation: its matrix and image, in mm
 * with a calibration, else in px. */
static gls_status write_pvg(const extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    gls_diag *diag = r->diag;
    const int have_mm = o->mm_per_px > 0.0;
    gls_pvg *p = NULL;
    const char *unit = have_mm ? "mm" : "px";
    gls_status st = gls_pvg_from_glottis(r->g, r->fps, have_mm ? o->mm_per_px : 1.0, &p, diag);
    if (st == GLS_OK && o->swap_sides) { /* the sides as the CSV names them */
        double *t = p->left;
        p->left = p->right;
        p->right = t;
    }
    if (st == GLS_OK && o->pvg) {
        gls_output out;
        st = gls_output_open_in(&out, o->batch, o->pvg, diag);
        if (st == GLS_OK) {
            char source[4200];
            fprintf(out.fp, "# glissando extract: phonovibrogram of %s\n"
                    "# position 0 is the midline's end a (midline_end_a_* of "
                    "the trajectory CSV): extraction does not tell the "
                    "anterior end from the posterior one\n",
                    gls_traj_meta_text(o->video, source, sizeof source));
            st = gls_pvg_write_csv(p, unit, out.fp);
            if (st == GLS_OK)
                st = gls_output_commit(&out, diag);
            else
                gls_output_abort(&out);
        }
    }
    if (st == GLS_OK && o->pvg_plot) {
        const double vmax = gls_pvg_max(p);
        st = gls_pvg_draw_png(p, vmax > 0.0 ? vmax : 1.0, unit, o->pvg_plot, o->batch,
                              diag);
    }
    gls_pvg_free(p);
    return st == GLS_OK ? GLS_OK : in_context(st, diag, "phonovibrogram");
}

/* Everything but the trajectory CSV: kymogram, overlays, masks, PVG. */
static gls_status write_extras(const extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    const gls_clip *c = r->c;
    gls_diag *diag = r->diag;
    if (o->kymogram) {
        gls_glottis_draw_options dro = gls_glottis_draw_default_options();
        dro.fps = r->fps;
        dro.mm_per_px = o->mm_per_px > 0.0 ? o->mm_per_px : 0.0;
        const gls_status st =
            gls_glottis_draw_kymogram(o->kymogram, r->g, c, &dro, o->batch, diag);
        if (st != GLS_OK)
            return in_context(st, diag, "kymogram");
    }
    if (o->overlay) {
        if (mkdir(o->overlay, 0755) != 0 && errno != EEXIST)
            return fail_at(GLS_EIO, diag, o->overlay, "cannot make the overlay folder: %s",
                           strerror(errno));
        const size_t want =
            o->overlay_frames == 0 || o->overlay_frames > c->n ? c->n : o->overlay_frames;
        for (size_t j = 0; j < want; j++) {
            const size_t k = want > 1 ? j * (c->n - 1) / (want - 1) : 0;
            char path[4200];
            snprintf(path, sizeof path, "%s/overlay_%06zu.png", o->overlay, k);
            const gls_status st =
                gls_glottis_draw_overlay(path, r->g, c, k, o->batch, diag);
            if (st != GLS_OK)
                return in_context(st, diag, "overlay");
        }
    }
    if (o->mask) {
        const gls_status st = write_mask(r);
        if (st != GLS_OK)
            return st;
    }
    if (o->pvg || o->pvg_plot)
        return write_pvg(r);
    return GLS_OK;
}

/* One warning per poor quality figure (the outputs are written all the
 * same: the user decides). */
static void warn_quality(const extract_run *r, const gls_glottis_geometry *geo, size_t n)
{
    const gls_pipeline_extract_options *o = r->o;
    char what[300];
    if (geo->contrast < 0.3) {
        if (o->overlay_option)
            snprintf(what, sizeof what, "the overlays (%s)", o->overlay_option);
        else
            snprintf(what, sizeof what, "the kymogram");
        warn(r->warnings, GLS_WARNING_LOW_CONTRAST, 100.0 * geo->contrast, what);
    }
    if ((double)geo->segmented_frames < 0.2 * (double)n)
        warn(r->warnings, GLS_WARNING_FEW_SEGMENTED, geo->segmented_frames, n);
    if (geo->midline_stability_deg > 3.0 || geo->midline_stability_px > 2.0) {
        if (o->midline_option)
            snprintf(what, sizeof what, "consider %s", o->midline_option);
        else
            snprintf(what, sizeof what,
                     "the edges may be measured from a tilted midline (check the kymogram)");
        warn(r->warnings, GLS_WARNING_MIDLINE_UNSTABLE, geo->midline_stability_deg,
             geo->midline_stability_px, what);
    }
}

/* The steps in order; r->failed says where one stopped. */
static gls_status run_steps(extract_run *r)
{
    const gls_pipeline_extract_options *o = r->o;
    r->failed = GLS_PIPELINE_EXTRACT_INPUT;
    gls_status st = o->video ? read_video(r, !o->masks) : GLS_OK;
    if (st != GLS_OK)
        return st;
    st = o->masks ? measure_masks(r) : measure_video(r);
    if (st != GLS_OK)
        return st;
    st = frame_rate(r);
    if (st != GLS_OK)
        return st;
    r->failed = GLS_PIPELINE_EXTRACT_OUTPUT;
    st = write_csv(r);
    if (st == GLS_OK)
        st = write_extras(r);
    if (st != GLS_OK)
        return st;
    r->failed = GLS_PIPELINE_EXTRACT_NONE;
    return GLS_OK;
}

gls_status gls_pipeline_extract(const gls_pipeline_extract_options *o,
                                gls_pipeline_extract_result *res,
                                gls_warning_list *warnings, gls_diag *diag)
{
    gls_diag local;
    if (!diag)
        diag = &local;
    gls_diag_clear(diag);
    if (!o || !res)
        return GLS_EINVAL;
    memset(res, 0, sizeof *res);
    const gls_status own = gls__pipeline_options_own(o->struct_size, sizeof *o, "extract options",
                                                     "gls_pipeline_extract_default_options", diag);
    if (own != GLS_OK)
        return own;
    if ((!o->video && !o->masks) || !o->trajectory) {
        gls_diag_set(diag, "extract: %s", !o->trajectory ? "no trajectory file to write"
                                                         : "no video and no masks");
        return GLS_EINVAL;
    }
    extract_run r;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.warnings = warnings;
    r.diag = diag;
    const gls_status st = run_steps(&r);
    res->failed = r.failed;
    if (st == GLS_OK) {
        const gls_clip *c = r.c;
        res->frames = c->n;
        res->width = c->width;
        res->height = c->height;
        snprintf(res->codec, sizeof res->codec, "%s", c->codec);
        res->colour = c->colour;
        res->fps_hz = r.fps;
        res->fps_source = r.fps_source;
        res->fps_container = c->fps_container;
        res->have_agreement = r.have_agree;
        res->agreement = r.agree;
        res->geometry = *gls_glottis_get_geometry(r.g);
        warn_quality(&r, &res->geometry, c->n);
    }
    run_free(&r);
    return st;
}
