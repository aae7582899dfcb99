/* The per-frame kernels of the segmentation: glottis_quantile_near
 * (whatever window it starts from, and with its vector step) gives
 * glottis_quantile's value exactly, on values with many ties; and the
 * profiles' bilinear sampling (src/extract/glottis_sample.c): the
 * vector loop gives the scalar loop's numbers bit for bit, on profiles
 * inside the frame and on profiles clamped at each of its edges (where
 * the gathers read at offset - 2, or the scalar loop does all), plain
 * and inverted; and the scalar loop is bilinear interpolation (against
 * the formula in double precision). */
#include "extract/glottis_private.h"
#include "testutil.h"

#include <stdint.h>

/* A plan of rows x (2 half + 1) profiles through (cx, cy) at angle deg,
 * laid out for w x h frames. */
static gls_glottis *plan(size_t w, size_t h, double cx, double cy, double deg,
                         size_t rows, size_t half, int invert)
{
    gls_glottis *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    g->w = w;
    g->h = h;
    g->n = 1;
    g->cx = cx;
    g->cy = cy;
    g->ux = cos(deg * M_PI / 180.0);
    g->uy = sin(deg * M_PI / 180.0);
    g->nx = -g->uy;
    g->ny = g->ux;
    g->rows = rows;
    g->s_first = -0.5 * (double)rows + 0.3;
    g->half = half;
    g->plen = 2 * half + 1;
    g->invert = invert;
    if (glottis_layout(g) != GLS_OK) {
        gls_glottis_free(g);
        return NULL;
    }
    return g;
}

/* The bilinear value at (x, y), clamped to the frame, in double. */
static double bilinear(const uint8_t *f, size_t w, size_t h, double x, double y)
{
    x = fmin(fmax(x, 0.0), (double)(w - 1));
    y = fmin(fmax(y, 0.0), (double)(h - 1));
    const double x0 = fmin(floor(x), (double)(w - 2));
    const double y0 = fmin(floor(y), (double)(h - 2));
    const double fx = x - x0, fy = y - y0;
    const uint8_t *p = f + (size_t)y0 * w + (size_t)x0;
    return (1 - fx) * (1 - fy) * p[0] + fx * (1 - fy) * p[1] +
           (1 - fx) * fy * p[w] + fx * fy * p[w + 1];
}

/* glottis_quantile_near against glottis_quantile on n values, guesses
 * near and far and windows narrow and wide; returns the mismatches. */
static size_t quantiles(size_t n, uint32_t *r, size_t *tried)
{
    float *a = malloc(n * sizeof *a), *c = malloc(n * sizeof *c);
    float *buf = malloc(n * sizeof *buf);
    size_t bad = 0;
    for (int rep = 0; rep < 50; rep++) {
        for (size_t i = 0; i < n; i++) {
            *r = *r * 1664525u + 1013904223u;
            /* quarter levels from 0 to 255: ties are common */
            a[i] = (float)(*r >> 22) * 0.25f;
        }
        const double qs[3] = {0.1, 0.5, 0.7};
        for (int qi = 0; qi < 3; qi++) {
            memcpy(c, a, n * sizeof *c);
            const float want = glottis_quantile(c, n, qs[qi]);
            const float guesses[4] = {want, want + 0.3f, want - 7.0f, 300.0f};
            const float ds[3] = {0.0f, 0.25f, 4.0f};
            for (int gi = 0; gi < 4; gi++)
                for (int di = 0; di < 3; di++) {
                    const float got = glottis_quantile_near(a, n, qs[qi],
                                                            guesses[gi], ds[di], buf);
                    bad += memcmp(&got, &want, sizeof got) != 0;
                    (*tried)++;
                }
        }
    }
    free(a);
    free(c);
    free(buf);
    return bad;
}

int main(void)
{
    uint32_t seed = 777;
    const size_t sizes[] = {1, 5, 8, 49, 63, 71, 200};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        size_t tried = 0;
        const size_t bad = quantiles(sizes[si], &seed, &tried);
        CHECK(bad == 0, "quantile_near on %zu values: %zu of %zu differ from "
              "glottis_quantile", sizes[si], bad, tried);
    }

    const size_t w = 61, h = 47; /* odd sizes: rows not aligned */
    uint8_t *frame = malloc(w * h);
    uint32_t r = 12345;
    for (size_t i = 0; i < w * h; i++) {
        r = r * 1664525u + 1013904223u;
        frame[i] = (uint8_t)(r >> 24);
    }
    /* Inside; past the right and bottom edges (offset - 2); past every
     * edge (scalar only); at a steep angle. */
    const struct {
        double cx, cy, deg;
        size_t rows, half;
        const char *what;
    } cases[] = {
        {30.0, 23.0, 20.0, 21, 7, "inside the frame"},
        {55.0, 42.0, 35.0, 23, 9, "clamped at the right and bottom edges"},
        {30.0, 23.0, 10.0, 90, 40, "clamped at every edge"},
        {3.0, 40.0, -80.0, 37, 5, "clamped at the left and top edges"},
    };
    int vector_runs = 0;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int invert = 0; invert < 2; invert++) {
            gls_glottis *g = plan(w, h, cases[c].cx, cases[c].cy, cases[c].deg,
                                  cases[c].rows, cases[c].half, invert);
            if (!g) {
                CHECK(0, "layout of case %zu", c);
                continue;
            }
            const size_t cells = g->rows * g->plen;
            float *a = malloc(cells * sizeof *a), *b = malloc(cells * sizeof *b);
            glottis_sample(g, frame, a);
            glottis_sample_scalar(g, frame, b, 0, cells);
            size_t same = 0;
            double err = 0.0;
            for (size_t i = 0; i < cells; i++) {
                same += memcmp(&a[i], &b[i], sizeof a[i]) == 0;
                const size_t row = i / g->plen, col = i % g->plen;
                const double s = g->s_first + (double)row;
                const double rr = (double)col - (double)g->half;
                double v = bilinear(frame, w, h, g->cx + s * g->ux + rr * g->nx,
                                    g->cy + s * g->uy + rr * g->ny);
                if (invert)
                    v = 255.0 - v;
                err = fmax(err, fabs((double)b[i] - v));
            }
            vector_runs += g->sample_vector;
            CHECK(same == cells, "%s%s (%s loop, gathers at offset %+d): %zu "
                  "of %zu cells as the scalar loop's, bit for bit",
                  cases[c].what, invert ? ", inverted" : "",
                  g->sample_vector ? "vector" : "scalar", g->gather_shift,
                  same, cells);
            /* float weights and sums: a few ulps of 255 */
            CHECK(err < 1e-4, "%s%s: bilinear within %.2g grey levels of "
                  "the double-precision formula (tol 1e-4)", cases[c].what,
                  invert ? ", inverted" : "", err);
            free(a);
            free(b);
            gls_glottis_free(g);
        }
    free(frame);
    if (vector_runs == 0) {
        printf("skip the vector loop: this processor (or build) has no "
               "AVX2, only the scalar loop ran\n");
        tu_skips++;
    }
    return tu_finish();
}
