/* Masks made elsewhere (gls_glottis_from_masks): a lens-shaped glottis
 * drawn on the pixel grid, upright and tilted, at the video's size and at
 * half of it, measured through the same finishing as a segmentation;
 * glissando's own masks with their texts read back bit for bit; blobs
 * beside the glottis left out, an opening along it kept; and every error
 * path. Tolerances: the pixel grid (half a pixel on an edge, a pixel's
 * worth of rows on an area). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/glottis.h"
#include "glissando/video.h"
#include "testutil.h"

#define W 128
#define H 160
#define N 40
#define LEN 100.0   /* glottal length (px) */
#define PEAK 6.0    /* peak half-width at the middle (px) */

/* The half-width of frame k at the middle: open half of a 20-frame cycle. */
static double opening(size_t k)
{
    return fmax(0.0, PEAK * sin(2.0 * M_PI * (double)k / 20.0));
}

/* Draws frame k of a glottis centred at (cx, cy), tilted by tilt_deg
 * (clockwise from the vertical), scaled by 1 / sc, into f (w x h): pixel
 * centres within the lens |r| <= a (1 - (2 s / L)^2). extra: also a disc
 * of radius 6 at (12, 12) (1) or a second opening past the lens's upper
 * end (2). */
static void draw(uint8_t *f, size_t w, size_t h, size_t k, double tilt_deg,
                 double sc, int extra)
{
    const double t = tilt_deg * M_PI / 180.0;
    const double ux = sin(t), uy = -cos(t), nx = -uy, ny = ux;
    const double cx = 0.5 * (double)w * sc - 0.3, cy = 0.5 * (double)h * sc + 0.2;
    const double a = opening(k);
    memset(f, 0, w * h);
    for (size_t y = 0; y < h; y++)
        for (size_t x = 0; x < w; x++) {
            const double X = ((double)x + 0.5) * sc - 0.5 - cx;
            const double Y = ((double)y + 0.5) * sc - 0.5 - cy;
            const double s = X * ux + Y * uy, r = X * nx + Y * ny;
            const double p = 1.0 - 4.0 * s * s / (LEN * LEN);
            if (p > 0.0 && fabs(r) <= a * p)
                f[y * w + x] = 255;
            if (extra == 1 && hypot((double)x - 12.0, (double)y - 12.0) <= 6.0)
                f[y * w + x] = 255;
            if (extra == 2 && s > 0.5 * LEN + 4.0 && s < 0.5 * LEN + 12.0 &&
                fabs(r) <= 1.5)
                f[y * w + x] = 255;
        }
}

static gls_clip *masks_of(size_t w, size_t h, double tilt, double sc, int extra)
{
    gls_clip *c = NULL;
    if (gls_clip_alloc(&c, w, h, N) != GLS_OK)
        return NULL;
    for (size_t k = 0; k < N; k++)
        draw(gls_clip_frame(c, k), w, h, k, tilt, sc, extra);
    return c;
}

/* The medial-third mean of the lens profile (1 - (2 s / L)^2 over
 * |s| <= L / 6): 1 - 1/27. */
#define MEDIAL_MEAN (1.0 - 1.0 / 27.0)

/* The measurement g of the drawn lens against its shape, distances in
 * px of the video (scale: per mask px, 1 here), the masks' pixels q video
 * px wide (the grid's resolution). */
static void check_lens(const gls_glottis *g, double tilt, double scale,
                       double q, const char *what)
{
    const gls_glottis_series s = gls_glottis_get_series(g);
    const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
    CHECK(fabs(geo->angle_deg - tilt) < 0.2, "%s: midline %.3f deg (drawn %.0f)",
          what, geo->angle_deg, tilt);
    CHECK(fabs(geo->length_px - LEN * scale) <= 4.0 * q,
          "%s: glottal length %.1f px (drawn %.0f)", what, geo->length_px,
          LEN * scale);
    double worst = 0.0, worst_area = 0.0;
    for (size_t k = 0; k < s.n; k++) {
        const double a = opening(k) * scale;
        const double want = a * MEDIAL_MEAN;
        worst = fmax(worst, fmax(fabs(s.left_px[k] - want),
                                 fabs(s.right_px[k] - want)));
        /* the lens's area, 4/3 a L, on the pixel grid */
        worst_area = fmax(worst_area,
                          fabs(s.area_px2[k] - 4.0 / 3.0 * a * LEN * scale));
    }
    CHECK(worst <= 0.5 * q + 0.05, "%s: edges within %.3f px of the drawn "
          "lens's medial third", what, worst);
    CHECK(worst_area <= 0.03 * q * 4.0 / 3.0 * PEAK * LEN * scale * scale,
          "%s: areas within %.1f px^2 of the drawn lens's", what, worst_area);
}

static void test_lens(void)
{
    const double tilts[] = {0.0, 20.0};
    for (int t = 0; t < 2; t++) {
        gls_clip *m = masks_of(W, H, tilts[t], 1.0, 0);
        gls_glottis *g = NULL;
        gls_diag d;
        gls_diag_clear(&d);
        gls_glottis_masks_info info;
        const gls_status st = gls_glottis_from_masks(m, NULL, NULL, NULL, &info,
                                                     &g, &d);
        CHECK(st == GLS_OK, "lens tilted %.0f deg: measured (%s)", tilts[t],
              d.message);
        if (st == GLS_OK) {
            char what[64];
            snprintf(what, sizeof what, "lens tilted %.0f deg", tilts[t]);
            check_lens(g, tilts[t], 1.0, 1.0, what);
            size_t closed = 0;
            for (size_t k = 0; k < N; k++) {
                size_t on = 0;
                for (size_t p = 0; p < (size_t)W * H; p++)
                    on += gls_clip_frame(m, k)[p] != 0;
                closed += on == 0;
            }
            /* (a slit's tips break into blobs on the grid: all kept) */
            CHECK(info.threshold == 128 && info.empty_frames == closed &&
                  info.dropped_px == 0 && !info.subpixel_rows,
                  "lens: threshold %u, %zu closed frames (drawn %zu), nothing "
                  "left out (%zu frames of several blobs), from the pixels",
                  info.threshold, info.empty_frames, closed,
                  info.multi_blob_frames);
        }
        gls_glottis_free(g);
        gls_clip_free(m);
    }
}

/* Masks at half the video's size: distances in the video's pixels. */
static void test_scaled(void)
{
    gls_clip *m = masks_of(W / 2, H / 2, 0.0, 2.0, 0);
    gls_clip *v = NULL;
    (void)gls_clip_alloc(&v, W, H, N);
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_glottis_masks_info info;
    const gls_status st = gls_glottis_from_masks(m, v, NULL, NULL, &info, &g, &d);
    CHECK(st == GLS_OK && info.scale == 2.0, "half-size masks: scale %g (%s)",
          info.scale, d.message);
    if (st == GLS_OK)
        check_lens(g, 0.0, 1.0, 2.0, "half-size masks, in the video's px");
    gls_glottis_free(g);
    gls_clip_free(v);
    gls_clip_free(m);
}

/* glissando's own masks and texts: the same series, bit for bit; one
 * pixel changed: the pixels are read. */
static void test_texts(void)
{
    gls_clip *m = masks_of(W, H, 12.0, 1.0, 0);
    gls_glottis *g = NULL, *g2 = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    if (gls_glottis_from_masks(m, NULL, NULL, NULL, NULL, &g, &d) != GLS_OK) {
        CHECK(0, "texts: the first measurement (%s)", d.message);
        gls_clip_free(m);
        return;
    }
    const size_t cap = gls_glottis_mask_text_len(g);
    char **texts = calloc(N, sizeof *texts);
    gls_clip *drawn = NULL;
    (void)gls_clip_alloc(&drawn, W, H, N);
    size_t written = 0;
    for (size_t k = 0; k < N; k++) {
        texts[k] = malloc(cap);
        written += gls_glottis_mask_text(g, k, texts[k], cap) > 0;
        gls_glottis_mask(g, k, gls_clip_frame(drawn, k));
    }
    CHECK(written == N && gls_glottis_mask_text(g, N, texts[0], cap) == 0 &&
              gls_glottis_mask_text(g, 0, texts[0], 10) == 0,
          "texts: one a frame; none past the clip or into too small a buffer");
    (void)gls_glottis_mask_text(g, 0, texts[0], cap);
    gls_glottis_masks_info info;
    gls_status st = gls_glottis_from_masks(drawn, NULL,
                                           (const char *const *)texts, NULL,
                                           &info, &g2, &d);
    const gls_glottis_series a = gls_glottis_get_series(g);
    int same = st == GLS_OK && info.subpixel_rows;
    if (same) {
        const gls_glottis_series b = gls_glottis_get_series(g2);
        for (size_t k = 0; k < N; k++)
            same = same && a.left_px[k] == b.left_px[k] &&
                   a.right_px[k] == b.right_px[k] &&
                   a.area_px2[k] == b.area_px2[k] &&
                   a.length_px[k] == b.length_px[k];
    }
    CHECK(same, "texts: glissando's masks with their rows give the same "
          "series bit for bit");
    gls_glottis_free(g2);
    g2 = NULL;
    uint8_t *f = gls_clip_frame(drawn, 5);
    for (size_t p = 0; p < (size_t)W * H; p++)
        if (f[p]) {
            f[p] = 0; /* an edit */
            break;
        }
    st = gls_glottis_from_masks(drawn, NULL, (const char *const *)texts, NULL,
                                &info, &g2, &d);
    CHECK(st == GLS_OK && !info.subpixel_rows,
          "texts: a mask edited: read from its pixels");
    gls_glottis_free(g2);
    for (size_t k = 0; k < N; k++)
        free(texts[k]);
    free(texts);
    gls_clip_free(drawn);
    gls_glottis_free(g);
    gls_clip_free(m);
}

/* A disc in a corner of every frame: left out, the lens as without it;
 * a second opening past the lens's end: kept. */
static void test_blobs(void)
{
    for (int extra = 1; extra <= 2; extra++) {
        gls_clip *m = masks_of(W, H, 0.0, 1.0, extra);
        gls_glottis *g = NULL;
        gls_diag d;
        gls_diag_clear(&d);
        gls_glottis_masks_info info;
        const gls_status st = gls_glottis_from_masks(m, NULL, NULL, NULL, &info,
                                                     &g, &d);
        if (extra == 1) {
            CHECK(st == GLS_OK && info.dropped_frames == N &&
                  info.dropped_px > 0,
                  "a disc beside the glottis: left out in %zu of %d frames",
                  info.dropped_frames, N);
            if (st == GLS_OK)
                check_lens(g, 0.0, 1.0, 1.0, "lens beside a disc");
        } else {
            CHECK(st == GLS_OK && info.dropped_px == 0 &&
                      info.multi_blob_frames > 0,
                  "an opening along the glottis kept (%zu frames with two "
                  "blobs, %zu px left out)", info.multi_blob_frames,
                  info.dropped_px);
        }
        gls_glottis_free(g);
        gls_clip_free(m);
    }
}

/* Every refusal, with its status and sentence. */
static void test_errors(void)
{
    gls_glottis *g = NULL;
    gls_diag d;
    gls_clip *m = masks_of(W, H, 0.0, 1.0, 0);
    gls_clip *v = NULL;
    struct {
        const char *what, *says;
        gls_status st;
        void (*make)(gls_clip *m);
    } cases[] = {{"empty", "empty in every frame", GLS_ENODATA, NULL},
                 {"grey", "not binary", GLS_EFORMAT, NULL},
                 {"inverted", "are they inverted", GLS_EFORMAT, NULL}};
    for (size_t i = 0; i < 3; i++) {
        gls_clip *x = NULL;
        (void)gls_clip_alloc(&x, W, H, N);
        for (size_t p = 0; p < (size_t)W * H * N; p++)
            x->data[p] = i == 0 ? 0 : i == 1 ? (uint8_t)(100 + p % 50)
                                             : (uint8_t)(255 - m->data[p]);
        gls_diag_clear(&d);
        const gls_status st = gls_glottis_from_masks(x, NULL, NULL, NULL, NULL,
                                                     &g, &d);
        CHECK(st == cases[i].st && strstr(d.message, cases[i].says) && !g,
              "%s masks: %s (%s)", cases[i].what, gls_strerror(st), d.message);
        gls_clip_free(x);
    }
    (void)gls_clip_alloc(&v, W + 10, H, N);
    gls_diag_clear(&d);
    gls_status st = gls_glottis_from_masks(m, v, NULL, NULL, NULL, &g, &d);
    CHECK(st == GLS_ERANGE && strstr(d.message, "neither the same size"),
          "another size: %s (%s)", gls_strerror(st), d.message);
    gls_clip_free(v);
    v = NULL;
    (void)gls_clip_alloc(&v, W, H, N + 1);
    gls_diag_clear(&d);
    st = gls_glottis_from_masks(m, v, NULL, NULL, NULL, &g, &d);
    CHECK(st == GLS_ERANGE && strstr(d.message, "every frame needs its mask"),
          "another frame count: %s (%s)", gls_strerror(st), d.message);
    gls_clip_free(v);
    const size_t n = m->n;
    m->n = 1;
    gls_diag_clear(&d);
    st = gls_glottis_from_masks(m, NULL, NULL, NULL, NULL, &g, &d);
    CHECK(st == GLS_ENODATA && strstr(d.message, "at least 2"),
          "one mask: %s (%s)", gls_strerror(st), d.message);
    m->n = n;
    gls_clip_free(m);
}

int main(void)
{
    test_lens();
    test_scaled();
    test_texts();
    test_blobs();
    test_errors();
    printf("%d checks, %d failed\n", tu_checks, tu_failures);
    return tu_failures ? 1 : 0;
}
