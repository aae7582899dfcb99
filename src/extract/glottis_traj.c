/* A finished glottis measurement as a trajectory (glissando/glottis_traj.h):
 * extract's file, its metadata keys and columns, in one place. */
#include "glissando/glottis_traj.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glottis_private.h"

static const char title[] =
    "glissando extract: vocal-fold edges from a high-speed video: distance "
    "of each fold's edge from the glottal midline, mean over the medial "
    "third (seed 2.2)";

static const char columns_note[] =
    "columns: left/right edge distance from the midline, mean over the "
    "medial third; glottal_area = the segmented gap's area, left/right_area "
    "= its parts either side of the midline; glottal_length = the gap's "
    "extent along the midline; midline_offset = the midline's shift across "
    "the glottis (camera drift)";

/* The columns after time_s, in file order: their names in mm and in px,
 * and the power of mm_per_px that turns px into mm (1 distances, 2
 * areas). The first two are the sides. */
enum { COL_LEFT, COL_RIGHT, COL_AREA, COL_AREA_LEFT, COL_AREA_RIGHT,
       COL_LENGTH, COL_OFFSET, NCOL };
static const struct {
    gls_column_id mm, px;
    int power;
} col[NCOL] = {
    [COL_LEFT] = {GLS_COLUMN_LEFT_MM, GLS_COLUMN_LEFT_PX, 1},
    [COL_RIGHT] = {GLS_COLUMN_RIGHT_MM, GLS_COLUMN_RIGHT_PX, 1},
    [COL_AREA] = {GLS_COLUMN_GLOTTAL_AREA_MM2, GLS_COLUMN_GLOTTAL_AREA_PX2, 2},
    [COL_AREA_LEFT] = {GLS_COLUMN_LEFT_AREA_MM2, GLS_COLUMN_LEFT_AREA_PX2, 2},
    [COL_AREA_RIGHT] = {GLS_COLUMN_RIGHT_AREA_MM2, GLS_COLUMN_RIGHT_AREA_PX2, 2},
    [COL_LENGTH] = {GLS_COLUMN_GLOTTAL_LENGTH_MM, GLS_COLUMN_GLOTTAL_LENGTH_PX, 1},
    [COL_OFFSET] = {GLS_COLUMN_MIDLINE_OFFSET_MM, GLS_COLUMN_MIDLINE_OFFSET_PX, 1},
};

_Static_assert(NCOL == GLS_GLOTTIS_TRAJ_MAX_COLUMNS,
               "the extra columns of a glottis trajectory");

gls_glottis_traj_options gls_glottis_traj_default_options(void)
{
    gls_glottis_traj_options o;
    memset(&o, 0, sizeof o);
    o.fps_source = "given";
    return o;
}

void gls_glottis_traj_free(gls_glottis_traj *x)
{
    if (!x)
        return;
    gls_traj_free(x->traj);
    free(x->values);
    free(x);
}

/* Appends key=printf(fmt, ...) to t's metadata; keeps the first failure
 * in *st. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static void meta(gls_traj *t, gls_status *st, const char *key, const char *fmt,
                 ...)
{
    if (*st != GLS_OK)
        return;
    char value[8400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(value, sizeof value, fmt, ap);
    va_end(ap);
    *st = gls_traj_meta_set(t, key, value);
}

/* A quality figure, or "none" where it does not apply (masks have no
 * brightness). */
static void figure(gls_traj *t, gls_status *st, const char *key,
                   const char *fmt, double v)
{
    if (isfinite(v))
        meta(t, st, key, fmt, v);
    else
        meta(t, st, key, "none (read from masks)");
}

/* A path as a metadata value (line breaks escaped). */
static void path_meta(gls_traj *t, gls_status *st, const char *key,
                      const char *prefix, const char *path)
{
    if (*st != GLS_OK)
        return;
    const size_t cap = 2 * strlen(path) + 4;
    char *text = malloc(cap);
    if (!text) {
        *st = GLS_ENOMEM;
        return;
    }
    meta(t, st, key, "%s%s", prefix, gls_traj_meta_text(path, text, cap));
    free(text);
}

/* Where the segmentation came from, and what was found in the masks. */
static void segmentation_meta(gls_traj *t, gls_status *st,
                              const gls_glottis_traj_options *o)
{
    if (!o->masks) {
        meta(t, st, "segmentation", "glissando");
        return;
    }
    const gls_glottis_masks_info *i = o->masks_info;
    path_meta(t, st, "segmentation", "external:", o->masks);
    meta(t, st, "segmentation_mask_size_px", "%zux%zu", i->mask_width,
         i->mask_height);
    meta(t, st, "segmentation_mask_scale", "%.6g", i->scale);
    meta(t, st, "segmentation_mask_threshold", "%u", i->threshold);
    meta(t, st, "segmentation_mask_offset_frames", "%zu", o->frame_offset);
    meta(t, st, "segmentation_multi_blob_frames", "%zu", i->multi_blob_frames);
    meta(t, st, "segmentation_blobs_left_out_frames", "%zu", i->dropped_frames);
    meta(t, st, "segmentation_mask_edges", "%s",
         i->subpixel_rows ? "subpixel (glissando's own masks, the rows they "
                            "carry)"
                          : "pixels");
    const gls_glottis_agreement *a = o->agreement;
    if (!a)
        return;
    meta(t, st, "segmentation_vs_glissando_area_r", "%.4f", a->area_r);
    meta(t, st, "segmentation_vs_glissando_left_median_px", "%.3f",
         a->left_median_px);
    meta(t, st, "segmentation_vs_glissando_right_median_px", "%.3f",
         a->right_median_px);
    meta(t, st, "segmentation_vs_glissando_midline_deg", "%.3f", a->angle_deg);
}

/* The recording's metadata, in file order. */
static gls_status all_meta(gls_traj *t, const gls_glottis *g, const gls_clip *c,
                           const gls_glottis_traj_options *o)
{
    const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
    const size_t n = gls_glottis_get_series(g).n;
    const int mm = o->mm_per_px > 0.0;
    gls_status st = GLS_OK;
    path_meta(t, &st, "source", "", o->source);
    meta(t, &st, "video_format", "%s", c->format);
    meta(t, &st, "video_codec", "%s", c->codec);
    meta(t, &st, "video_colour", "%d", c->colour);
    meta(t, &st, "frames", "%zu", n);
    meta(t, &st, "frame_width_px", "%zu", c->width);
    meta(t, &st, "frame_height_px", "%zu", c->height);
    segmentation_meta(t, &st, o);
    meta(t, &st, "fs_hz", "%.10g", o->fs_hz);
    meta(t, &st, "fps_source", "%s", o->fps_source);
    meta(t, &st, "fps_container", "%.10g", c->fps_container);
    meta(t, &st, "units", "%s", mm ? "mm" : "px");
    if (mm) {
        meta(t, &st, "mm_per_px", "%.10g", o->mm_per_px);
        meta(t, &st, "mm_per_px_source", "%s", o->mm_per_px_source);
        meta(t, &st, "mm_per_px_rel_sd", "%.4g", o->mm_per_px_rel_sd);
    } else {
        meta(t, &st, "mm_per_px", "none (distances in pixels: give "
                                  "--mm-per-px for mm)");
        meta(t, &st, "mm_per_px_source", "none");
    }
    meta(t, &st, "left_side", "%s",
         o->swap_sides ? "image_right_larger_x (--swap-sides)"
                       : "image_left_smaller_x");
    meta(t, &st, "sides", "%s; whether that is the patient's left depends on "
                          "the endoscope's view",
         o->swap_sides ? "left_* is the fold on the image's right (--swap-sides)"
                       : "left_* is the fold on the image's left");
    meta(t, &st, "midline_angle_deg", "%.4f", geo->angle_deg);
    meta(t, &st, "midline_source", "%s", g->o.have_midline ? "--midline" : "fitted");
    meta(t, &st, "midline_end_a_x_px", "%.3f", geo->end_a_x);
    meta(t, &st, "midline_end_a_y_px", "%.3f", geo->end_a_y);
    meta(t, &st, "midline_end_b_x_px", "%.3f", geo->end_b_x);
    meta(t, &st, "midline_end_b_y_px", "%.3f", geo->end_b_y);
    /* The clip's glottal length (a figure, under the column's name). */
    meta(t, &st, gls_column_name(GLS_COLUMN_GLOTTAL_LENGTH_PX), "%.3f",
         geo->length_px);
    meta(t, &st, "medial_third_px", "%.3f:%.3f", geo->medial_a_px,
         geo->medial_b_px);
    meta(t, &st, "midline_drift_along_px", "%.3f", geo->drift_along_px);
    figure(t, &st, "gap_to_tissue_brightness", "%.4f", geo->gap_ratio);
    meta(t, &st, "midline_drift_px", "%.3f", geo->drift_px);
    meta(t, &st, "open_frames", "%zu", geo->open_frames);
    meta(t, &st, "roi_px", "%g,%g,%g,%g", geo->roi_x, geo->roi_y, geo->roi_w,
         geo->roi_h);
    meta(t, &st, "drift_window_frames", "%lu", (unsigned long)g->o.drift_window);
    figure(t, &st, "quality_contrast", "%.4f", geo->contrast);
    meta(t, &st, "quality_segmented_fraction", "%.4f",
         (double)geo->segmented_frames / (double)n);
    meta(t, &st, "quality_midline_stability_deg", "%.3f",
         geo->midline_stability_deg);
    meta(t, &st, "quality_midline_stability_px", "%.3f",
         geo->midline_stability_px);
    return st;
}

static gls_status bad(gls_diag *diag, const char *what)
{
    gls_diag_set(diag, "cannot make the trajectory: %s", what);
    return GLS_EINVAL;
}

gls_status gls_glottis_to_traj(const gls_glottis *g, const gls_clip *c,
                               const gls_glottis_traj_options *o,
                               gls_glottis_traj **out, gls_diag *diag)
{
    if (out)
        *out = NULL;
    if (!g || !c || !o || !out)
        return bad(diag, "no measurement, frames or options");
    const gls_glottis_series s = gls_glottis_get_series(g);
    const int mm = o->mm_per_px > 0.0;
    if (!(o->fs_hz > 0.0) || !isfinite(o->fs_hz))
        return bad(diag, "the frame rate must be finite and > 0");
    if (!(o->mm_per_px >= 0.0) || !isfinite(o->mm_per_px))
        return bad(diag, "mm per px must be finite and > 0 (or 0: pixels)");
    if (mm && (!o->mm_per_px_source || !(o->mm_per_px_rel_sd >= 0.0)))
        return bad(diag, "a calibration needs its source and a relative sd "
                         ">= 0");
    if (!o->source || !o->fps_source)
        return bad(diag, "the recording's source and the frame rate's are "
                         "required");
    if (o->masks && !o->masks_info)
        return bad(diag, "masks need what was found in them (masks_info)");
    if (s.n < 2 || c->n != s.n)
        return bad(diag, "the frames are not those measured");

    gls_glottis_traj *x = calloc(1, sizeof *x);
    double *values = calloc(NCOL * s.n, sizeof *values);
    gls_status st = x && values ? GLS_OK : GLS_ENOMEM;
    /* In pixels the sides are extra columns: the trajectory has none (its
     * one block still holds the times). */
    if (st == GLS_OK)
        st = gls_traj_alloc(&x->traj, s.n, o->fs_hz, 1, mm);
    if (st == GLS_OK && !mm)
        x->traj->side_m[0] = NULL;
    if (st != GLS_OK) {
        free(values);
        gls_glottis_traj_free(x);
        gls_diag_set(diag, "out of memory for %zu frames", s.n);
        return st;
    }
    x->values = values;
    gls_traj *t = x->traj;
    const double f = mm ? o->mm_per_px : 1.0;
    const double *src[NCOL] = {
        [COL_LEFT] = o->swap_sides ? s.right_px : s.left_px,
        [COL_RIGHT] = o->swap_sides ? s.left_px : s.right_px,
        [COL_AREA] = s.area_px2,
        [COL_AREA_LEFT] = o->swap_sides ? s.area_right_px2 : s.area_left_px2,
        [COL_AREA_RIGHT] = o->swap_sides ? s.area_left_px2 : s.area_right_px2,
        [COL_LENGTH] = s.length_px,
        [COL_OFFSET] = s.offset_px,
    };
    for (size_t k = 0; k < s.n; k++)
        t->t_s[k] = (double)(k + o->frame_offset) / o->fs_hz;
    for (size_t j = 0; j < NCOL; j++) {
        double *v = values + x->ncolumns * s.n;
        /* x f f, not x (f f): the numbers extract has always written. */
        for (size_t k = 0; k < s.n; k++)
            v[k] = col[j].power == 2 ? src[j][k] * f * f : src[j][k] * f;
        if (mm && j < 2) /* the sides, also in m */
            for (size_t k = 0; k < s.n; k++)
                t->side_m[j][k] = v[k] * 1e-3;
        x->columns[x->ncolumns++] =
            (gls_traj_column){gls_column_name(mm ? col[j].mm : col[j].px), v,
                              "%.6f"};
    }
    st = all_meta(t, g, c, o);
    if (st != GLS_OK) {
        gls_glottis_traj_free(x);
        gls_diag_set(diag, st == GLS_ENOMEM ? "out of memory for the metadata"
                                            : "a metadata value holds a line "
                                              "break");
        return st;
    }
    *out = x;
    return GLS_OK;
}

gls_status gls_glottis_traj_write(const char *path, const gls_glottis_traj *x,
                                  gls_output_batch *batch,
                                  gls_diag *diag)
{
    if (!x || !x->traj) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write trajectory: no trajectory");
        return GLS_EINVAL;
    }
    /* The title comes first, then the metadata in its order (fs_hz among
     * it): all as comment lines of a view of the trajectory without
     * metadata of its own. */
    const gls_traj *t = x->traj;
    const size_t nlines = t->nmeta + 2;
    const char **lines = calloc(nlines, sizeof *lines);
    char **owned = calloc(t->nmeta + 1, sizeof *owned);
    gls_status st = lines && owned ? GLS_OK : GLS_ENOMEM;
    size_t nl = 0;
    if (st == GLS_OK)
        lines[nl++] = title;
    for (size_t i = 0; st == GLS_OK && i < t->nmeta; i++) {
        const size_t len = strlen(t->meta_key[i]) + strlen(t->meta_value[i]) + 2;
        owned[i] = malloc(len);
        if (!owned[i]) {
            st = GLS_ENOMEM;
            break;
        }
        snprintf(owned[i], len, "%s=%s", t->meta_key[i], t->meta_value[i]);
        lines[nl++] = owned[i];
    }
    if (st == GLS_OK) {
        lines[nl++] = columns_note;
        gls_traj view = *t;
        view.nmeta = 0;
        view.meta_key = view.meta_value = NULL;
        /* With a calibration the sides are the trajectory's own. */
        const size_t skip = t->side_m[0] ? 2 : 0;
        st = gls_traj_write_columns(path, &view, lines, nl, x->columns + skip,
                                    x->ncolumns - skip, batch, diag);
    } else {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory");
    }
    for (size_t i = 0; owned && i < t->nmeta; i++)
        free(owned[i]);
    free(owned);
    free(lines);
    return st;
}
