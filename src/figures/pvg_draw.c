/* The phonovibrogram as a PNG (include/glissando/pvg.h), with cairo. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "glissando/output.h"
#include "glissando/pvg.h"

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>

#include "extract/png_write.h"

/* The raster of p as a cairo surface (frames x 2 positions). */
static cairo_surface_t *raster_surface(const gls_pvg *p, const uint8_t *rgb)
{
    const size_t W = p->frames, H = 2 * p->positions;
    cairo_surface_t *s =
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)W, (int)H);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
        return s;
    cairo_surface_flush(s);
    unsigned char *d = cairo_image_surface_get_data(s);
    const int ds = cairo_image_surface_get_stride(s);
    for (size_t y = 0; y < H; y++) {
        uint32_t *row = (uint32_t *)(void *)(d + (ptrdiff_t)y * ds);
        for (size_t x = 0; x < W; x++) {
            const uint8_t *c = rgb + 3 * (y * W + x);
            row[x] = ((uint32_t)c[0] << 16) | ((uint32_t)c[1] << 8) | c[2];
        }
    }
    cairo_surface_mark_dirty(s);
    return s;
}

static void text_at(cairo_t *cr, const char *s, double x, double y, double ha)
{
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_move_to(cr, x - ha * e.x_advance, y);
    cairo_show_text(cr, s);
}

/* A tick step of 1, 2 or 5 times a power of ten giving about n ticks. */
static double nice_step(double range, double n)
{
    const double raw = range / n, p = pow(10.0, floor(log10(raw)));
    const double m = raw / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

/* Axes, labels and colour bar around the image at (x0, y0, w, h). */
static void decorate(cairo_t *cr, const gls_pvg *p, double vmax,
                     const char *unit, double x0, double y0, double w,
                     double h)
{
    char buf[64];
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13.0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_move_to(cr, x0, y0 + 0.5 * h);
    cairo_line_to(cr, x0 + w, y0 + 0.5 * h);
    cairo_stroke(cr);
    const double dur = (double)p->frames / p->fs_hz;
    const double step = nice_step(dur, 8.0);
    for (double t = 0.0; t <= dur + 1e-12; t += step) {
        const double x = x0 + w * t / dur;
        cairo_move_to(cr, x, y0 + h);
        cairo_line_to(cr, x, y0 + h + 5.0);
        cairo_stroke(cr);
        snprintf(buf, sizeof buf, "%g", t);
        text_at(cr, buf, x, y0 + h + 19.0, 0.5);
    }
    text_at(cr, "time (s)", x0 + 0.5 * w, y0 + h + 38.0, 0.5);
    text_at(cr, "phonovibrogram", x0, y0 - 10.0, 0.0);
    text_at(cr, "left", x0 - 8.0, y0 + 0.25 * h, 1.0);
    text_at(cr, "right", x0 - 8.0, y0 + 0.75 * h, 1.0);
    cairo_set_font_size(cr, 10.0);
    text_at(cr, "ant.", x0 - 8.0, y0 + 10.0, 1.0);
    text_at(cr, "post.", x0 - 8.0, y0 + 0.5 * h + 4.0, 1.0);
    text_at(cr, "ant.", x0 - 8.0, y0 + h - 2.0, 1.0);
    /* Colour bar: the same ramp as the raster, 0 at the bottom. */
    const double bx = x0 + w + 20.0, bw = 16.0;
    for (int i = 0; i < 256; i++) {
        uint8_t c[3];
        gls_pvg_color(i / 255.0, c);
        cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
        cairo_rectangle(cr, bx, y0 + h * (1.0 - (i + 1) / 256.0), bw,
                        h / 256.0 + 0.5);
        cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, bx, y0, bw, h);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 12.0);
    snprintf(buf, sizeof buf, "%.3g %s", vmax, unit);
    text_at(cr, buf, bx, y0 - 6.0, 0.0);
    text_at(cr, "0", bx + bw + 4.0, y0 + h, 0.0);
}

gls_status gls_pvg_draw_png(const gls_pvg *p, double vmax, const char *unit,
                            const char *path, gls_output_batch *batch,
                            gls_diag *diag)
{
    if (!p || !unit || !path || !(vmax > 0.0))
        return GLS_EINVAL;
    uint8_t *rgb = malloc(3 * p->frames * 2 * p->positions);
    if (!rgb)
        return GLS_ENOMEM;
    gls_pvg_raster(p, vmax, rgb);
    const double w = fmax(800.0, fmin((double)p->frames, 2000.0)), h = 400.0;
    const double x0 = 80.0, y0 = 40.0;
    const int W = (int)(x0 + w + 110.0), H = (int)(y0 + h + 60.0);
    cairo_surface_t *img = raster_surface(p, rgb);
    free(rgb);
    cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(surf);
    gls_status st = GLS_OK;
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS ||
        cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        st = GLS_ENOMEM;
    if (st == GLS_OK) {
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        cairo_save(cr);
        cairo_translate(cr, x0, y0);
        cairo_scale(cr, w / (double)p->frames, h / (2.0 * (double)p->positions));
        cairo_set_source_surface(cr, img, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
        cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
        /* The raster's rectangle only: a paint would pad its edge colours
         * over the whole figure, labels and colour bar included. */
        cairo_rectangle(cr, 0.0, 0.0, (double)p->frames,
                        2.0 * (double)p->positions);
        cairo_fill(cr);
        cairo_restore(cr);
        decorate(cr, p, vmax, unit, x0, y0, w, h);
        cairo_surface_flush(surf);
        gls_output o;
        st = gls_output_open_in(&o, batch, path, diag);
        if (st == GLS_OK) {
            if (gls__png_write_surface(surf, o.fp) != GLS_OK) {
                gls_output_abort(&o);
                gls_diag_at(diag, path, 0, 0, NULL);
                gls_diag_set(diag, "cannot write the PNG");
                st = GLS_EIO;
            } else {
                st = gls_output_commit(&o, diag);
            }
        }
    }
    cairo_destroy(cr);
    cairo_surface_destroy(surf);
    cairo_surface_destroy(img);
    return st;
}

#else

gls_status gls_pvg_draw_png(const gls_pvg *p, double vmax, const char *unit,
                            const char *path, gls_output_batch *batch,
                            gls_diag *diag)
{
    (void)p;
    (void)vmax;
    (void)unit;
    (void)path;
    (void)batch;
    gls_diag_set(diag, "the phonovibrogram figure needs cairo, and this "
                       "glissando was built without it");
    return GLS_EUNSUPPORTED;
}

#endif
