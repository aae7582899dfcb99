/* The phonovibrogram (src/analysis/pvg.c, src/figures/pvg_draw.c) on
 * synthetic folds: a sine vibration whose amplitude is largest mid-way
 * along the glottis, the right fold a known fraction of the left. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/numfmt.h"
#include "glissando/pvg.h"
#include "glissando/table.h"
#include "synthclip.h"
#include "testutil.h"

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>
#endif

#define FRAMES 200
#define POS 16
#define FS 4000.0

/* Left fold: 0.3 mm at mid-glottis, sin(pi x) along it, open half a
 * cycle at 200 Hz; right = ratio x left. */
static double left_at(size_t k, size_t j)
{
    const double a = 0.3 * sin(M_PI * ((double)j + 0.5) / POS);
    return a * fmax(0.0, sin(2.0 * M_PI * 200.0 * (double)k / FS));
}

static gls_pvg *make(double ratio)
{
    gls_pvg *p = NULL;
    CHECK(gls_pvg_alloc(&p, FRAMES, POS, FS) == GLS_OK && p, "alloc");
    for (size_t k = 0; p && k < FRAMES; k++)
        for (size_t j = 0; j < POS; j++) {
            p->left[k * POS + j] = left_at(k, j);
            p->right[k * POS + j] = ratio * left_at(k, j);
        }
    return p;
}

static void test_raster(void)
{
    gls_pvg *p = make(1.0);
    if (!p)
        return;
    const double vmax = gls_pvg_max(p);
    CHECK(fabs(vmax - 0.3 * sin(M_PI * 7.5 / POS)) < 1e-12,
          "max: %.6f (the mid-glottis peak)", vmax);
    uint8_t *img = malloc(3 * FRAMES * 2 * POS), want[3];
    CHECK(gls_pvg_raster(p, vmax, img) == GLS_OK, "raster");
    /* Row j is the left fold's position j; a symmetric vibration mirrors
     * about the centre line (row y equals row 2 POS - 1 - y). */
    size_t wrong = 0, asym = 0;
    for (size_t y = 0; y < 2 * POS; y++)
        for (size_t k = 0; k < FRAMES; k++) {
            const size_t j = y < POS ? y : 2 * POS - 1 - y;
            gls_pvg_color(left_at(k, j) / vmax, want);
            if (memcmp(img + 3 * (y * FRAMES + k), want, 3))
                wrong++;
            if (memcmp(img + 3 * (y * FRAMES + k),
                       img + 3 * ((2 * POS - 1 - y) * FRAMES + k), 3))
                asym++;
        }
    CHECK(wrong == 0 && asym == 0,
          "symmetric folds: every pixel the ramp's colour (%zu off), image "
          "mirror-symmetric (%zu off)", wrong, asym);
    /* Closed frames are black; the peak white. */
    CHECK(!img[0] && !img[1] && !img[2], "closed: black");
    gls_pvg_color(1.0, want);
    CHECK(want[0] == 255 && want[1] == 255 && want[2] == 255, "1: white");
    gls_pvg_free(p);
    /* Right fold at 0.5: the lower half is the upper half at half the
     * distance. */
    p = make(0.5);
    gls_pvg_raster(p, vmax, img);
    wrong = 0;
    for (size_t y = POS; y < 2 * POS; y++)
        for (size_t k = 0; k < FRAMES; k++) {
            gls_pvg_color(0.5 * left_at(k, 2 * POS - 1 - y) / vmax, want);
            if (memcmp(img + 3 * (y * FRAMES + k), want, 3))
                wrong++;
        }
    CHECK(wrong == 0, "right at half amplitude, mirrored below (%zu off)",
          wrong);
    p->left[3 * POS + 2] = NAN;
    gls_pvg_raster(p, vmax, img);
    const uint8_t *g = img + 3 * (2 * FRAMES + 3);
    CHECK(g[0] == 128 && g[1] == 128 && g[2] == 128, "NaN: grey");
    free(img);
    gls_pvg_free(p);
}

static void test_csv_png(void)
{
    gls_pvg *p = make(0.8);
    if (!p)
        return;
    char path[64] = "/tmp/test_pvg_XXXXXX"; /* room for ".png" */
    const int fd = mkstemp(path);
    FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    CHECK(fp && gls_pvg_write_csv(p, "mm", fp) == GLS_OK, "CSV written");
    if (fp)
        fclose(fp);
    const char *names[] = {"time_s", "left_0", "left_8", "right_8",
                           "right_15"};
    gls_table *t = NULL;
    gls_diag d = {0};
    CHECK(gls_table_read(path, names, NULL, 5, &t, &d) == GLS_OK &&
              t->rows == FRAMES, "CSV read back: %zu rows (%s)",
          t ? t->rows : 0, d.message);
    double err = 0.0;
    for (size_t k = 0; t && k < t->rows; k++) {
        const double *r = t->data + k * 5;
        err = fmax(err, fabs(r[0] - (double)k / FS));
        err = fmax(err, fabs(r[1] - left_at(k, 0)));
        err = fmax(err, fabs(r[2] - left_at(k, 8)));
        err = fmax(err, fabs(r[3] - 0.8 * left_at(k, 8)));
        err = fmax(err, fabs(r[4] - 0.8 * left_at(k, 15)));
    }
    CHECK(t && err < 1e-6, "CSV values: max error %.3g (6 digits)", err);
    CHECK(t && gls_table_meta(t, "positions") &&
              !strcmp(gls_table_meta(t, "positions"), "16") &&
              !strcmp(gls_table_meta(t, "unit"), "mm"),
          "CSV metadata");
    gls_table_free(t);
    strcat(path, ".png");
    const gls_status st = gls_pvg_draw_png(p, gls_pvg_max(p), "mm", path, NULL, &d);
#ifdef GLS_HAVE_CAIRO
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    CHECK(st == GLS_OK && cairo_surface_status(s) == CAIRO_STATUS_SUCCESS &&
              cairo_image_surface_get_width(s) == 990 &&
              cairo_image_surface_get_height(s) == 500,
          "PNG 990 x 500 written (%s)", d.message);
    cairo_surface_destroy(s);
#else
    CHECK(st == GLS_EUNSUPPORTED, "no cairo: GLS_EUNSUPPORTED");
#endif
    remove(path);
    path[strlen(path) - 4] = '\0';
    remove(path);
    gls_pvg_free(p);
}

static void test_errors(void)
{
    gls_pvg *p = NULL;
    CHECK(gls_pvg_alloc(&p, 0, 4, FS) == GLS_EINVAL &&
              gls_pvg_alloc(&p, 4, 4, 0.0) == GLS_EINVAL &&
              gls_pvg_alloc(&p, SIZE_MAX / 2, 4, FS) == GLS_ERANGE,
          "bad sizes refused");
    CHECK(gls_pvg_alloc(&p, 2, 3, FS) == GLS_OK && isnan(p->left[0]) &&
              isnan(p->right[5]) && gls_pvg_max(p) == 0.0,
          "a new PVG: NaN, max 0");
    uint8_t rgb[3 * 2 * 6];
    CHECK(gls_pvg_raster(p, 0.0, rgb) == GLS_EINVAL, "vmax 0 refused");
    CHECK(gls_pvg_write_csv(p, "px", NULL) == GLS_EINVAL, "NULL stream");
    gls_pvg_free(p);
    gls_pvg_free(NULL);
}

/* From a synthetic video: 64 frames, lens-shaped gap opening to 7 px on
 * the left and 6 px on the right mid-glottis (tests/synthclip.h). */
static void test_from_glottis(void)
{
    gls_clip *c = small_clip();
    gls_glottis *g = NULL;
    gls_diag d = {0};
    const gls_glottis_options o = gls_glottis_default_options();
    CHECK(c && gls_glottis_extract(c, &o, &g, &d) == GLS_OK,
          "synthetic clip extracted (%s)", d.message);
    gls_pvg *p = NULL;
    CHECK(g && gls_pvg_from_glottis(g, 4000.0, 1.0, &p, &d) == GLS_OK && p &&
              p->frames == 64,
          "PVG from the glottis: %zu frames x %zu positions",
          p ? p->frames : 0, p ? p->positions : 0);
    if (p) {
        /* The profiles span more than the gap, so look for the peak over
         * positions; the ends of the profile range lie beyond the gap. */
        const size_t P = p->positions;
        double lmax = 0.0, rmax = 0.0, lend = 0.0, lclosed = 0.0;
        for (size_t k = 0; k < p->frames; k++)
            for (size_t j = 0; j < P; j++) {
                const double l = p->left[k * P + j], r = p->right[k * P + j];
                if (!isfinite(l) || !isfinite(r))
                    continue;
                lmax = fmax(lmax, l);
                rmax = fmax(rmax, r);
                if (j == 0 || j == P - 1)
                    lend = fmax(lend, l);
                if (k % 12 >= 7)
                    lclosed = fmax(lclosed, fmax(l, r)); /* closed phase */
            }
        CHECK(fabs(lmax - 7.0) < 1.0 && fabs(rmax - 6.0) < 1.0 && lmax > rmax,
              "peaks: left %.2f px (7), right %.2f px (6), within 1 px, "
              "left wider", lmax, rmax);
        CHECK(lend < 0.5 * lmax, "the lens: near 0 at the profile range's "
              "ends (%.2f px)", lend);
        CHECK(lclosed < 1.0, "closed phase: %.2f px (< 1)", lclosed);
    }
    gls_pvg_free(p);
    gls_glottis_free(g);
    gls_clip_free(c);
}

/* The CSV's number writer (common/numfmt.h) against snprintf's "%.6g":
 * a million values of every magnitude from 1e-30 to 1e30 with random
 * mantissas, both signs; the decades' edges and the sixth digit's ties,
 * exact in binary (100000.5, 0.5 steps) and near (x.xxxxx5); zeros,
 * NaN, infinities, subnormals. */
static void test_number_text(void)
{
    uint64_t s = 0x9E3779B97F4A7C15u;
    size_t bad = 0, n = 0;
    char a[GLS_FMT_G6_CAP], b[GLS_FMT_G6_CAP], first[80] = "";
    for (int i = 0; i < 1200000; i++) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        const double u = (double)(s >> 11) / 9007199254740992.0;
        double v;
        if (i % 4 == 3) /* the sixth digit's near-ties */
            v = (floor(u * 900000.0) + 100000.5) * pow(10.0, (double)(i % 13) - 9.0);
        else
            v = pow(10.0, (i % 8 < 4 ? -7.0 + 15.0 * u : -30.0 + 60.0 * u));
        if (i & 1)
            v = -v;
        const size_t la = gls__fmt_g6(a, v);
        snprintf(b, sizeof b, "%.6g", v);
        n++;
        if (strcmp(a, b) != 0 || la != strlen(b)) {
            if (!bad++)
                snprintf(first, sizeof first, "%.17g: %s, not %s", v, a, b);
        }
    }
    const double edge[] = {0.0, -0.0, NAN, INFINITY, -INFINITY, 5e-324, 1e-4,
                           9.99995e-5, 0.000099999949, 0.00010000005, 1.0,
                           0.99999949, 0.9999995, 9.999995, 99999.95, 100000.5,
                           100001.5, 999999.4, 999999.5, 999999.6, 1e6, 123456.5,
                           0.1234565, 2.5, 0.125, 1.5e-4, 3.0, 10.0, 1e5,
                           2.72913e-16, 1e-17, 9.999995e-18, 1e22, 1.5e27, 1e100,
                           1e-100, 1.234565e-16, 2.2250738585072014e-308};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++) {
        const size_t la = gls__fmt_g6(a, edge[i]);
        snprintf(b, sizeof b, "%.6g", edge[i]);
        n++;
        if (strcmp(a, b) != 0 || la != strlen(b)) {
            if (!bad++)
                snprintf(first, sizeof first, "%.17g: %s, not %s", edge[i], a, b);
        }
    }
    CHECK(bad == 0, "numbers written as %%.6g writes them: %zu of %zu differ%s%s", bad,
          n, bad ? "; first " : "", first);
}

int main(void)
{
    test_from_glottis();
    test_raster();
    test_csv_png();
    test_errors();
    test_number_text();
    return tu_finish();
}
