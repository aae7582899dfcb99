/* The extraction's pictures: the kymogram's content, its time axis (ticks
 * under the frames they name) and scale bar (as long as it says), the
 * overlay, and the refusals. The pictures are read back with cairo. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "glissando/glottis.h"
#include "glissando/glottis_draw.h"
#include "glissando/synthvideo.h"
#include "glissando/video.h"
#include "testutil.h"

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>

static char tmpdir[256];

/* A picture read back: RGB per pixel. */
typedef struct {
    int w, h;
    uint8_t *rgb;
} picture;

static int read_png(const char *path, picture *p)
{
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(s);
        return -1;
    }
    cairo_surface_flush(s);
    p->w = cairo_image_surface_get_width(s);
    p->h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char *d = cairo_image_surface_get_data(s);
    p->rgb = malloc((size_t)p->w * (size_t)p->h * 3);
    for (int y = 0; y < p->h; y++)
        for (int x = 0; x < p->w; x++) {
            uint32_t v;
            memcpy(&v, d + y * stride + 4 * x, 4);
            uint8_t *o = p->rgb + 3 * ((size_t)y * (size_t)p->w + (size_t)x);
            o[0] = (uint8_t)(v >> 16);
            o[1] = (uint8_t)(v >> 8);
            o[2] = (uint8_t)v;
        }
    cairo_surface_destroy(s);
    return 0;
}

static const uint8_t *px(const picture *p, int x, int y)
{
    return p->rgb + 3 * ((size_t)y * (size_t)p->w + (size_t)x);
}

static int is_background(const uint8_t *c)
{
    return c[0] == 250 && c[1] == 250 && c[2] == 245;
}

static int is_black(const uint8_t *c)
{
    return c[0] < 40 && c[1] < 40 && c[2] < 40;
}

/* 1, 2, 5 x 10^k at or above x and at or below x, computed here. */
static double nice_up(double x)
{
    double v = 1e-9;
    for (;;)
        for (int i = 0; i < 3; i++) {
            const double c = v * (i == 0 ? 1.0 : i == 1 ? 2.0 : 5.0);
            if (c >= x * (1.0 - 1e-12))
                return c;
            if (i == 2)
                v *= 10.0;
        }
}

static double nice_down(double x)
{
    double v = nice_up(x);
    if (v <= x * (1.0 + 1e-12))
        return v;
    double d = 1e-9, best = d;
    while (d <= x) {
        for (int i = 0; i < 3; i++) {
            const double c = d * (i == 0 ? 1.0 : i == 1 ? 2.0 : 5.0);
            if (c <= x * (1.0 + 1e-12))
                best = c;
        }
        d *= 10.0;
    }
    return best;
}

/* A clip with a glottis: n frames, a 10-frame cycle, 12 px peak. */
static gls_clip *clip_of(size_t n)
{
    gls_synth_options o = gls_synth_default_options();
    o.width = 128;
    o.height = 160;
    o.centre_x_px = 63.5;
    o.centre_y_px = 79.5;
    o.length_px = 100.0;
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    for (size_t k = 0; k < n; k++) {
        const double s = sin(2.0 * M_PI * (double)k / 10.0) + 0.2;
        l[k] = r[k] = s > 0 ? 10.0 * s : 0.0;
    }
    gls_clip *c = NULL;
    gls_diag d;
    gls_synth_render(&o, l, r, n, &c, &d);
    free(l);
    free(r);
    return c;
}

/* The picture's place in the figure: its corner, width and height (the
 * axis is the first row under it that is black all across). */
static int find_picture(const picture *p, int *x0, int *y0, int *W, int *H)
{
    *x0 = *y0 = -1;
    for (int y = 0; y < p->h && *y0 < 0; y++)
        for (int x = 0; x < p->w / 2; x++)
            if (!is_background(px(p, x, y))) {
                *x0 = x;
                *y0 = y;
                break;
            }
    if (*x0 < 0)
        return -1;
    *W = 0;
    while (*x0 + *W < p->w && !is_background(px(p, *x0 + *W, *y0 + 1)))
        (*W)++;
    for (int y = *y0 + 1; y < p->h; y++) {
        int all = 1;
        for (int x = *x0; x < *x0 + *W && all; x++)
            all = is_black(px(p, x, y));
        if (all) {
            *H = y - *y0;
            return 0;
        }
    }
    return -1;
}

/* Draws the kymogram of n frames with fps and mm_per_px and checks its
 * content, ticks and scale bar against what they say. */
static void check_kymogram(size_t n, double fps, double mm_per_px)
{
    gls_clip *c = clip_of(n);
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(c && gls_glottis_extract(c, NULL, &g, &d) == GLS_OK,
          "%zu frames extracted (%s)", n, d.message);
    if (!g) {
        gls_clip_free(c);
        return;
    }
    char path[512];
    snprintf(path, sizeof path, "%s/ky.png", tmpdir);
    gls_glottis_draw_options o = gls_glottis_draw_default_options();
    o.fps = fps;
    o.mm_per_px = mm_per_px;
    gls_status st = gls_glottis_draw_kymogram(path, g, c, &o, NULL, &d);
    picture p = {0, 0, NULL};
    CHECK(st == GLS_OK && read_png(path, &p) == 0, "kymogram drawn (%s)",
          d.message);
    int x0, y0, W, H;
    const size_t len = gls_glottis_kymogram_len(g);
    if (p.rgb && find_picture(&p, &x0, &y0, &W, &H) == 0) {
        const double tmag = (double)W / (double)n, mag = (double)H / (double)len;
        CHECK(tmag >= 1.0 && fabs(tmag - floor(tmag)) < 1e-9 && mag >= 3.0 &&
                  fabs(mag - floor(mag)) < 1e-9,
              "picture %dx%d px: %.0f px per frame, %.0f per sample", W, H,
              tmag, mag);
        /* Content: the first row across (tissue, no edge drawn there). */
        uint8_t *ky = malloc(n * len);
        gls_glottis_kymogram(g, ky);
        size_t bad = 0;
        for (size_t k = 0; k < n; k++) {
            const uint8_t *q = px(&p, x0 + (int)(((double)k + 0.5) * tmag),
                                  y0 + (int)(0.5 * mag));
            if (q[0] != ky[k * len] || q[1] != q[0] || q[2] != q[0])
                bad++;
        }
        CHECK(bad == 0, "first line across equals the kymogram in %zu of %zu "
              "frames", n - bad, n);
        free(ky);
        /* Ticks: black just under the axis, every nice_up(span / 10). */
        const double per = fps > 0.0 ? 1000.0 / fps : 1.0;
        const double step = nice_up((double)n * per / 10.0);
        size_t ticks = 0, misplaced = 0;
        for (int x = x0; x < x0 + W; x++) {
            if (!is_black(px(&p, x, y0 + H + 3)))
                continue;
            const double frame = ((double)(x - x0) + 0.5) / tmag - 0.5;
            const double t = frame * per;
            const double off = fabs(t - step * floor(t / step + 0.5));
            if (off > per * (0.5 + 1.0 / tmag) + 1e-9)
                misplaced++;
            ticks++;
        }
        const size_t want = (size_t)floor(((double)n - 1.0) * per / step) + 1;
        CHECK(ticks == want && misplaced == 0,
              "%zu ticks every %.6g %s, want %zu, %zu off their frame", ticks,
              step, fps > 0 ? "ms" : "frames", want, misplaced);
        /* Scale bar: a black run right of the picture. */
        const double unit = mm_per_px > 0.0 ? 1.0 / mm_per_px : 1.0;
        const double value = nice_down((double)len / unit / 3.0);
        int run = 0;
        for (int y = y0; y < y0 + H; y++)
            run += is_black(px(&p, x0 + W + 11, y));
        CHECK(fabs((double)run - value * unit * mag) <= 1.0,
              "scale bar %d px for %.6g %s (%.1f px wanted)", run, value,
              mm_per_px > 0.0 ? "mm" : "px", value * unit * mag);
    } else {
        CHECK(0, "the kymogram's picture is found in the figure");
    }
    free(p.rgb);
    unlink(path);
    gls_glottis_free(g);
    gls_clip_free(c);
}

/* A long clip (8000 frames, a 2 s recording at 4000 fps) is drawn at a
 * readable width: every 4th frame, 2000 columns; and every kymogram has a
 * legend of its lines (red, green, yellow) under the time axis. */
static void check_long_kymogram(void)
{
    enum { N = 8000 };
    gls_clip *c = clip_of(N);
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(c && gls_glottis_extract(c, NULL, &g, &d) == GLS_OK,
          "%d frames extracted (%s)", N, d.message);
    char path[512];
    snprintf(path, sizeof path, "%s/long.png", tmpdir);
    gls_glottis_draw_options o = gls_glottis_draw_default_options();
    o.fps = 4000.0;
    picture p = {0, 0, NULL};
    CHECK(g && gls_glottis_draw_kymogram(path, g, c, &o, NULL, &d) == GLS_OK &&
              read_png(path, &p) == 0,
          "long kymogram drawn (%s)", d.message);
    int x0, y0, W, H;
    if (p.rgb && find_picture(&p, &x0, &y0, &W, &H) == 0) {
        CHECK(W == 2000 && p.w <= 2200, "8000 frames: picture %d px wide "
              "(2000: every 4th frame), image %d px", W, p.w);
        /* Legend: the three colours under the axis labels. */
        long red = 0, green = 0, yellow = 0;
        for (int y = y0 + H + 38; y < p.h; y++)
            for (int x = 0; x < p.w; x++) {
                const uint8_t *q = px(&p, x, y);
                red += q[0] > 200 && q[1] < 80 && q[2] < 80;
                green += q[0] < 80 && q[1] > 180 && q[2] < 80;
                yellow += q[0] > 200 && q[1] > 180 && q[2] < 80;
            }
        CHECK(red > 10 && green > 10 && yellow > 10,
              "legend under the axis: %ld red, %ld green, %ld yellow pixels",
              red, green, yellow);
    } else {
        CHECK(0, "the long kymogram's picture is found in the figure");
    }
    free(p.rgb);
    unlink(path);
    gls_glottis_free(g);
    gls_clip_free(c);
}

static void test_refusals(void)
{
    gls_clip *c = clip_of(60), *other = clip_of(50);
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    if (gls_glottis_extract(c, NULL, &g, &d) != GLS_OK) {
        CHECK(0, "extract for refusals: %s", d.message);
        return;
    }
    char path[512];
    snprintf(path, sizeof path, "%s/bad.png", tmpdir);
    gls_glottis_draw_options o = gls_glottis_draw_default_options();
    o.fps = -1.0;
    CHECK(gls_glottis_draw_kymogram(path, g, c, &o, NULL, &d) == GLS_EINVAL &&
              access(path, F_OK) != 0,
          "a negative frame rate is refused, nothing drawn");
    CHECK(gls_glottis_draw_kymogram(path, g, other, NULL, NULL, &d) == GLS_EINVAL &&
              access(path, F_OK) != 0,
          "another clip's extraction is refused");
    CHECK(gls_glottis_draw_overlay(path, g, c, 60, NULL, &d) == GLS_EINVAL &&
              access(path, F_OK) != 0,
          "an overlay past the last frame is refused");
    snprintf(path, sizeof path, "%s/no/such/dir/ky.png", tmpdir);
    gls_diag_clear(&d);
    CHECK(gls_glottis_draw_kymogram(path, g, c, NULL, NULL, &d) == GLS_EIO &&
              d.message[0],
          "an unwritable kymogram: %s", d.message);
    /* The overlay: a PNG of the frame, magnified by a whole factor. */
    snprintf(path, sizeof path, "%s/ov.png", tmpdir);
    picture p = {0, 0, NULL};
    CHECK(gls_glottis_draw_overlay(path, g, c, 7, NULL, &d) == GLS_OK &&
              read_png(path, &p) == 0 && p.w >= 16 && p.h >= 16,
          "overlay of frame 7 drawn: %dx%d", p.w, p.h);
    free(p.rgb);
    unlink(path);
    gls_glottis_free(g);
    gls_clip_free(c);
    gls_clip_free(other);
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/gls_test_glottis_draw_XXXXXX");
    if (!mkdtemp(tmpdir)) {
        printf("cannot make a temporary directory\n");
        return 1;
    }
    CHECK(gls_glottis_draw_available(), "this build draws");
    check_kymogram(60, 4000.0, 0.04);   /* ms, mm; 10 px per frame */
    check_kymogram(400, 0.0, 0.0);      /* frames, px */
    check_kymogram(1000, 3704.0, 0.0);  /* ms, px; 1 px per frame */
    check_long_kymogram();
    test_refusals();
    rmdir(tmpdir);
    return tu_finish();
}

#else

int main(void)
{
    gls_diag d;
    CHECK(!gls_glottis_draw_available(), "this build has no cairo");
    CHECK(gls_glottis_draw_kymogram("x.png", NULL, NULL, NULL, NULL, &d) ==
              GLS_EUNSUPPORTED,
          "without cairo, drawing is refused: %s", d.message);
    return tu_finish();
}

#endif
