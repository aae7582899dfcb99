/* Kymogram and edge overlays as PNG (see glissando/glottis_draw.h). */
#include "glissando/glottis_draw.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/io.h"

gls_glottis_draw_options gls_glottis_draw_default_options(void)
{
    gls_glottis_draw_options o;
    o.fps = 0.0;
    o.mm_per_px = 0.0;
    return o;
}

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>

#include "extract/png_write.h"

int gls_glottis_draw_available(void)
{
    return 1;
}

/* Writes surf to path atomically (as an output of batch, NULL: none). */
static gls_status save_png(cairo_surface_t *surf, const char *path,
                           gls_output_batch *batch, gls_diag *diag)
{
    gls_output o;
    gls_status st = gls_output_open_in(&o, batch, path, diag);
    if (st != GLS_OK)
        return st;
    if (gls__png_write_surface(surf, o.fp) != GLS_OK) {
        gls_output_abort(&o);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write the PNG");
        return GLS_EIO;
    }
    return gls_output_commit(&o, diag);
}

/* A cairo RGB24 surface holding the grey values src (w x h, stride w). */
static cairo_surface_t *grey_surface(const uint8_t *src, size_t w, size_t h,
                                     size_t stride)
{
    cairo_surface_t *s =
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)w, (int)h);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
        return s;
    cairo_surface_flush(s);
    unsigned char *d = cairo_image_surface_get_data(s);
    const int ds = cairo_image_surface_get_stride(s);
    for (size_t y = 0; y < h; y++) {
        uint32_t *row = (uint32_t *)(void *)(d + (ptrdiff_t)y * ds);
        for (size_t x = 0; x < w; x++) {
            const uint32_t v = src[y * stride + x];
            row[x] = (v << 16) | (v << 8) | v;
        }
    }
    cairo_surface_mark_dirty(s);
    return s;
}

/* The kymogram's frame: margins (figure px) around the picture, for the
 * time axis and the legend below and the scale bar to the right. Longer
 * clips show every step-th frame, so that the picture is at most
 * KY_MAX_COLS px wide (a 2 s clip at 4000 fps, every 4th frame: still
 * five columns per cycle at 200 Hz). */
enum { KY_LEFT = 12, KY_TOP = 10, KY_BOTTOM = 64, KY_RIGHT = 84,
       KY_MAX_COLS = 2000 };

/* The largest of 1, 2, 5 x 10^k not above x (x > 0). */
static double nice_floor(double x)
{
    const double p = pow(10.0, floor(log10(x)));
    const double m = x / p;
    return (m >= 5.0 ? 5.0 : m >= 2.0 ? 2.0 : 1.0) * p;
}

/* The smallest of 1, 2, 5 x 10^k not below x (x > 0). */
static double nice_ceil(double x)
{
    const double p = pow(10.0, floor(log10(x)));
    const double m = x / p;
    return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * p;
}

/* The kymogram's picture and how it is laid out. */
typedef struct {
    size_t len, n, step, cols;
    double mag, tmag; /* figure px per sample across, per column */
    int W, H;         /* the picture, without margins */
} ky_layout;

/* Ticks and labels of the time axis under the picture (ms, or frames
 * without fps): every nice_ceil(duration / 10). */
static void draw_time_axis(cairo_t *cr, const ky_layout *L, double fps)
{
    const double per_frame = fps > 0.0 ? 1000.0 / fps : 1.0;
    const double span = (double)L->n * per_frame;
    const double tick = nice_ceil(span / 10.0);
    const double y0 = KY_TOP + L->H;
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, KY_LEFT, y0 + 0.5);
    cairo_line_to(cr, KY_LEFT + L->W, y0 + 0.5);
    cairo_stroke(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 11.0);
    char text[64];
    for (double t = 0.0; t <= span - per_frame + 1e-9 * tick; t += tick) {
        /* Frame t / per_frame sits at column centre (k / step + 0.5). */
        const double col = t / per_frame / (double)L->step;
        const double x = floor(KY_LEFT + (col + 0.5) * L->tmag) + 0.5;
        cairo_move_to(cr, x, y0);
        cairo_line_to(cr, x, y0 + 6.0);
        cairo_stroke(cr);
        snprintf(text, sizeof text, "%.6g", t);
        cairo_text_extents_t e;
        cairo_text_extents(cr, text, &e);
        cairo_move_to(cr, x - e.width / 2.0 - e.x_bearing, y0 + 19.0);
        cairo_show_text(cr, text);
    }
    if (L->step > 1)
        snprintf(text, sizeof text, "time (%s; one frame in %zu shown)",
                 fps > 0.0 ? "ms" : "frames", L->step);
    else
        snprintf(text, sizeof text, "time (%s)", fps > 0.0 ? "ms" : "frames");
    cairo_text_extents_t e;
    cairo_text_extents(cr, text, &e);
    cairo_move_to(cr, KY_LEFT + L->W / 2.0 - e.width / 2.0, y0 + 36.0);
    cairo_show_text(cr, text);
}

/* What the lines over the picture are, under the time axis. */
static void draw_legend(cairo_t *cr, const ky_layout *L)
{
    static const char *const what[3] = {"left edge", "right edge", "midline"};
    static const double rgb[3][3] = {
        {1.0, 0.15, 0.15}, {0.1, 0.9, 0.1}, {1.0, 0.9, 0.0}};
    double x = KY_LEFT;
    const double y = KY_TOP + L->H + 54.0;
    cairo_set_font_size(cr, 11.0);
    for (int i = 0; i < 3; i++) {
        cairo_set_source_rgb(cr, rgb[i][0], rgb[i][1], rgb[i][2]);
        cairo_set_line_width(cr, 2.0);
        cairo_move_to(cr, x, y - 4.0);
        cairo_line_to(cr, x + 18.0, y - 4.0);
        cairo_stroke(cr);
        cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
        cairo_move_to(cr, x + 22.0, y);
        cairo_show_text(cr, what[i]);
        cairo_text_extents_t e;
        cairo_text_extents(cr, what[i], &e);
        x += 22.0 + e.x_advance + 14.0;
    }
}

/* A vertical bar right of the picture: nice_floor(a third of the line
 * across), in mm with mm_per_px, else px. */
static void draw_scale_bar(cairo_t *cr, const ky_layout *L, double mm_per_px)
{
    const double across_px = (double)L->len;
    const double unit_px = mm_per_px > 0.0 ? 1.0 / mm_per_px : 1.0;
    const double value = nice_floor(across_px / unit_px / 3.0);
    const double bar = round(value * unit_px * L->mag); /* figure px */
    const double x = KY_LEFT + L->W + 10.0;
    const double y = KY_TOP + floor((L->H - bar) / 2.0);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_rectangle(cr, x, y, 4.0, bar);
    cairo_fill(cr);
    char text[64];
    snprintf(text, sizeof text, "%.6g %s", value, mm_per_px > 0.0 ? "mm" : "px");
    cairo_set_font_size(cr, 11.0);
    cairo_move_to(cr, x + 8.0, y + bar / 2.0 + 4.0);
    cairo_show_text(cr, text);
}

/* The midline (yellow) and the left (red) and right (green) edges over
 * the picture, in the picture's coordinates. */
static void draw_kymogram_edges(cairo_t *cr, const ky_layout *L,
                                const gls_glottis_series *ser)
{
    /* Sample j sits at r = j - half across the mean midline; row centre
     * (j + 0.5) * mag. */
    const double half = (double)(L->len - 1) / 2.0;
    cairo_set_line_width(cr, 1.0);
    for (int e = 0; e < 3; e++) {
        if (e == 0)
            cairo_set_source_rgba(cr, 1.0, 0.9, 0.0, 0.7);
        else if (e == 1)
            cairo_set_source_rgb(cr, 1.0, 0.15, 0.15);
        else
            cairo_set_source_rgb(cr, 0.1, 0.9, 0.1);
        for (size_t q = 0; q < L->cols; q++) {
            const size_t k = q * L->step;
            double r = ser->offset_px[k];
            if (e == 1)
                r -= ser->left_px[k];
            else if (e == 2)
                r += ser->right_px[k];
            const double y = (r + half + 0.5) * L->mag;
            const double x = ((double)q + 0.5) * L->tmag;
            if (q == 0)
                cairo_move_to(cr, x, y);
            else
                cairo_line_to(cr, x, y);
        }
        cairo_stroke(cr);
    }
}

/* The kymogram as a grey image, time to the right (cols x len). */
static uint8_t *kymogram_image(const gls_glottis *g, const ky_layout *L)
{
    uint8_t *ky = malloc(L->n * L->len);
    uint8_t *img = malloc(L->cols * L->len);
    if (ky && img) {
        gls_glottis_kymogram(g, ky);
        for (size_t q = 0; q < L->cols; q++)
            for (size_t j = 0; j < L->len; j++)
                img[j * L->cols + q] = ky[q * L->step * L->len + j];
    } else {
        free(img);
        img = NULL;
    }
    free(ky);
    return img;
}

gls_status gls_glottis_draw_kymogram(const char *path, const gls_glottis *g,
                                     const gls_clip *c,
                                     const gls_glottis_draw_options *o,
                                     gls_output_batch *batch,
                                     gls_diag *diag)
{
    const gls_glottis_draw_options opt =
        o ? *o : gls_glottis_draw_default_options();
    const gls_glottis_series ser = gls_glottis_get_series(g);
    if (ser.n == 0 || ser.n != c->n || !(opt.fps >= 0.0) ||
        !(opt.mm_per_px >= 0.0) || !isfinite(opt.fps) ||
        !isfinite(opt.mm_per_px)) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "a kymogram needs a finished extraction of this "
                     "clip and a frame rate and scale of at least 0");
        return GLS_EINVAL;
    }
    ky_layout L;
    L.len = gls_glottis_kymogram_len(g);
    L.n = c->n;
    L.step = L.n > KY_MAX_COLS ? (L.n + KY_MAX_COLS - 1) / KY_MAX_COLS : 1;
    L.cols = (L.n + L.step - 1) / L.step;
    /* Magnified to at least 600 px of time and 300 px across. */
    L.mag = fmax(3.0, ceil(300.0 / (double)L.len));
    L.tmag = fmin(20.0, fmax(1.0, floor(600.0 / (double)L.cols)));
    L.W = (int)((double)L.cols * L.tmag);
    L.H = (int)((double)L.len * L.mag);
    uint8_t *img = kymogram_image(g, &L);
    if (!img) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory drawing the kymogram");
        return GLS_ENOMEM;
    }
    cairo_surface_t *src = grey_surface(img, L.cols, L.len, L.cols);
    cairo_surface_t *out = cairo_image_surface_create(
        CAIRO_FORMAT_RGB24, KY_LEFT + L.W + KY_RIGHT, KY_TOP + L.H + KY_BOTTOM);
    gls_status st = GLS_OK;
    if (cairo_surface_status(src) != CAIRO_STATUS_SUCCESS ||
        cairo_surface_status(out) != CAIRO_STATUS_SUCCESS) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cairo cannot make a %dx%d image", L.W, L.H);
        st = GLS_ENOMEM;
    } else {
        cairo_t *cr = cairo_create(out);
        cairo_set_source_rgb(cr, 250.0 / 255.0, 250.0 / 255.0, 245.0 / 255.0);
        cairo_paint(cr);
        cairo_save(cr);
        cairo_translate(cr, KY_LEFT, KY_TOP);
        cairo_save(cr);
        cairo_scale(cr, L.tmag, L.mag);
        cairo_set_source_surface(cr, src, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
        cairo_rectangle(cr, 0, 0, (double)L.cols, (double)L.len);
        cairo_fill(cr);
        cairo_restore(cr);
        draw_kymogram_edges(cr, &L, &ser);
        cairo_restore(cr);
        draw_time_axis(cr, &L, opt.fps);
        draw_scale_bar(cr, &L, opt.mm_per_px);
        draw_legend(cr, &L);
        cairo_destroy(cr);
        cairo_surface_flush(out);
        st = save_png(out, path, batch, diag);
    }
    cairo_surface_destroy(src);
    cairo_surface_destroy(out);
    free(img);
    return st;
}

gls_status gls_glottis_draw_overlay(const char *path, const gls_glottis *g,
                                    const gls_clip *c, size_t k,
                                    gls_output_batch *batch,
                                    gls_diag *diag)
{
    const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
    const gls_glottis_series ser = gls_glottis_get_series(g);
    if (ser.n == 0 || k >= c->n) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "an overlay needs a finished extraction and a "
                     "frame of the clip (frame %zu of %zu)", k, c->n);
        return GLS_EINVAL;
    }
    const size_t w = c->width, h = c->height;
    /* A box around the glottis (its ends, the profiles' reach and a
     * margin), magnified so that the edges can be judged pixel by pixel. */
    const double pad = geo->profile_half_px + 16.0;
    double bx0 = fmin(geo->end_a_x, geo->end_b_x) - pad;
    double bx1 = fmax(geo->end_a_x, geo->end_b_x) + pad;
    double by0 = fmin(geo->end_a_y, geo->end_b_y) - pad;
    double by1 = fmax(geo->end_a_y, geo->end_b_y) + pad;
    bx0 = fmax(0.0, floor(bx0));
    by0 = fmax(0.0, floor(by0));
    bx1 = fmin((double)w, ceil(bx1));
    by1 = fmin((double)h, ceil(by1));
    if (bx1 - bx0 < 16.0 || by1 - by0 < 16.0) {
        bx0 = by0 = 0.0;
        bx1 = (double)w;
        by1 = (double)h;
    }
    const double big = fmax(bx1 - bx0, by1 - by0);
    const double mag = fmin(8.0, fmax(1.0, floor(640.0 / big)));
    const size_t maxp = geo->profiles;
    double *pl = malloc(4 * maxp * sizeof *pl);
    int *med = malloc(maxp * sizeof *med);
    if (!pl || !med) {
        free(pl);
        free(med);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory drawing an overlay");
        return GLS_ENOMEM;
    }
    double *pr = pl + 2 * maxp;
    const size_t np = gls_glottis_edges(g, k, pl, pr, med, maxp);
    cairo_surface_t *src = grey_surface(gls_clip_frame(c, k), w, h, w);
    const int W = (int)((bx1 - bx0) * mag), H = (int)((by1 - by0) * mag);
    cairo_surface_t *out = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    gls_status st = GLS_OK;
    if (cairo_surface_status(src) != CAIRO_STATUS_SUCCESS ||
        cairo_surface_status(out) != CAIRO_STATUS_SUCCESS) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cairo cannot make a %dx%d image", W, H);
        st = GLS_ENOMEM;
    } else {
        cairo_t *cr = cairo_create(out);
        cairo_scale(cr, mag, mag);
        cairo_translate(cr, -bx0, -by0);
        cairo_set_source_surface(cr, src, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
        cairo_paint(cr);
        /* Pixel centres are at integers; cairo's at +0.5. */
        cairo_translate(cr, 0.5, 0.5);
        const double lw = 1.0 / mag;
        cairo_set_line_width(cr, lw);
        cairo_set_source_rgba(cr, 0.3, 0.5, 1.0, 0.8);
        cairo_rectangle(cr, geo->roi_x - 0.5, geo->roi_y - 0.5, geo->roi_w,
                        geo->roi_h);
        cairo_stroke(cr);
        double mx[2], my[2];
        gls_glottis_midline(g, k, mx, my);
        cairo_set_source_rgba(cr, 1.0, 0.9, 0.0, 0.8);
        cairo_move_to(cr, mx[0], my[0]);
        cairo_line_to(cr, mx[1], my[1]);
        cairo_stroke(cr);
        /* Medial third limits, across the midline. */
        cairo_set_source_rgba(cr, 0.0, 0.9, 0.9, 0.8);
        const double span = geo->profile_half_px;
        const double dux = (mx[1] - mx[0]) / geo->length_px;
        const double duy = (my[1] - my[0]) / geo->length_px;
        const double m2[2] = {geo->medial_a_px, geo->medial_b_px};
        for (int e = 0; e < 2; e++) {
            const double px = mx[0] + m2[e] * dux, py = my[0] + m2[e] * duy;
            cairo_move_to(cr, px - span * geo->nx, py - span * geo->ny);
            cairo_line_to(cr, px + span * geo->nx, py + span * geo->ny);
        }
        cairo_stroke(cr);
        for (size_t i = 0; i < np; i++) {
            const double rad = med[i] ? 0.6 : 0.3; /* frame pixels */
            cairo_set_source_rgb(cr, 1.0, 0.15, 0.15);
            cairo_arc(cr, pl[2 * i], pl[2 * i + 1], rad, 0, 6.2832);
            cairo_fill(cr);
            cairo_set_source_rgb(cr, 0.1, 0.95, 0.1);
            cairo_arc(cr, pr[2 * i], pr[2 * i + 1], rad, 0, 6.2832);
            cairo_fill(cr);
        }
        cairo_destroy(cr);
        cairo_surface_flush(out);
        st = save_png(out, path, batch, diag);
    }
    cairo_surface_destroy(src);
    cairo_surface_destroy(out);
    free(pl);
    free(med);
    return st;
}

#else

int gls_glottis_draw_available(void)
{
    return 0;
}

gls_status gls_glottis_draw_kymogram(const char *path, const gls_glottis *g,
                                     const gls_clip *c,
                                     const gls_glottis_draw_options *o,
                                     gls_output_batch *batch,
                                     gls_diag *diag)
{
    (void)path;
    (void)g;
    (void)c;
    (void)o;
    (void)batch;
    gls_diag_at(diag, path, 0, 0, NULL);
    gls_diag_set(diag, "this build has no cairo: it cannot draw PNG images");
    return GLS_EUNSUPPORTED;
}

gls_status gls_glottis_draw_overlay(const char *path, const gls_glottis *g,
                                    const gls_clip *c, size_t k,
                                    gls_output_batch *batch,
                                    gls_diag *diag)
{
    (void)path;
    (void)g;
    (void)c;
    (void)k;
    (void)batch;
    gls_diag_at(diag, path, 0, 0, NULL);
    gls_diag_set(diag, "this build has no cairo: it cannot draw PNG images");
    return GLS_EUNSUPPORTED;
}

#endif
