/* The per-frame kernels of the segmentation: glottis_quantile (with its
 * bucket step for many values) gives the value at rank round(q (n - 1))
 * of the sorted values exactly, on values with many ties; and the
 * profiles' bilinear sampling (src/extract/glottis_sample.c): the
 * vector loop gives the scalar loop's numbers bit for bit, on profiles
 * inside the frame and on profiles clamped at each of its edges (where
 * the gathers read at offset - 2, or the scalar loop does all), plain
 * and inverted; and the scalar loop is bilinear interpolation (against
 * the formula in double precision); the smoothing on spans of the rows
 * gives the whole smoothing's numbers there, bit for bit, and touches
 * nothing else. */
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

static int cmp_float(const void *x, const void *y)
{
    const float a = *(const float *)x, b = *(const float *)y;
    return (a > b) - (a < b);
}

/* glottis_quantile against the sorted values on n values (quarter levels
 * from 0 to 255, or from a narrow range, or all equal); returns the
 * mismatches. */
static size_t quantiles(size_t n, uint32_t *r, size_t *tried)
{
    float *a = malloc(n * sizeof *a), *c = malloc(n * sizeof *c);
    size_t bad = 0;
    for (int rep = 0; rep < 20; rep++) {
        const int kind = rep % 3;
        for (size_t i = 0; i < n; i++) {
            *r = *r * 1664525u + 1013904223u;
            a[i] = kind == 0   ? (float)(*r >> 22) * 0.25f
                   : kind == 1 ? 100.0f + (float)(*r >> 28) * 0.25f
                               : 42.0f;
        }
        memcpy(c, a, n * sizeof *c);
        qsort(c, n, sizeof *c, cmp_float);
        const double qs[3] = {0.1, 0.5, 0.7};
        for (int qi = 0; qi < 3; qi++) {
            size_t k = (size_t)(qs[qi] * (double)(n - 1) + 0.5);
            k = k < n ? k : n - 1;
            float *b = malloc(n * sizeof *b);
            memcpy(b, a, n * sizeof *b);
            const float got = glottis_quantile(b, n, qs[qi]);
            free(b);
            bad += memcmp(&got, &c[k], sizeof got) != 0;
            (*tried)++;
        }
    }
    free(a);
    free(c);
    return bad;
}

/* glottis_smooth3_spans against glottis_smooth3 on w x h random values
 * with spans of every kind (empty, touching either edge, the whole row,
 * narrower and wider than a vector of eight); returns the mismatches
 * (a span's value not the full smoothing's bit for bit, or a value
 * outside the spans touched). */
static size_t smooth_spans(size_t w, size_t h, uint32_t *r)
{
    float *in = malloc(w * h * sizeof *in), *full = malloc(w * h * sizeof *full);
    float *part = malloc(w * h * sizeof *part);
    int16_t *lo = malloc(h * sizeof *lo), *hi = malloc(h * sizeof *hi);
    for (size_t i = 0; i < w * h; i++) {
        *r = *r * 1664525u + 1013904223u;
        in[i] = (float)(*r >> 8) / 65536.0f;
        part[i] = -1.0f;
    }
    for (size_t i = 0; i < h; i++) {
        *r = *r * 1664525u + 1013904223u;
        const int a = (int)((*r >> 8) % w), b = (int)((*r >> 20) % w);
        const int kind = (int)(i % 5);
        lo[i] = (int16_t)(kind == 0 ? 0 : kind == 1 ? (a < b ? a : b) : kind == 2 ? a : 1);
        hi[i] = (int16_t)(kind == 0 ? (int)w - 1 : kind == 1 ? (a < b ? b : a)
                          : kind == 2 ? a - 1 : (int)w - 1);
    }
    glottis_smooth3(in, full, w, h);
    glottis_smooth3_spans(in, part, w, h, lo, hi);
    size_t bad = 0;
    for (size_t i = 0; i < h; i++)
        for (size_t j = 0; j < w; j++) {
            const float *x = &part[i * w + j];
            if ((int)j >= lo[i] && (int)j <= hi[i])
                bad += memcmp(x, &full[i * w + j], sizeof *x) != 0;
            else
                bad += *x != -1.0f;
        }
    free(in);
    free(full);
    free(part);
    free(lo);
    free(hi);
    return bad;
}

int main(void)
{
    uint32_t sr = 99;
    const size_t widths[] = {1, 2, 7, 9, 16, 63};
    for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
        const size_t bad = smooth_spans(widths[wi], 23, &sr);
        CHECK(bad == 0, "glottis_smooth3_spans on %zu x 23: %zu samples "
              "differ from glottis_smooth3's (or outside the spans, touched)",
              widths[wi], bad);
    }

    uint32_t seed = 777;
    const size_t sizes[] = {1, 5, 8, 49, 200, 511, 512, 700, 5000};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        size_t tried = 0;
        const size_t bad = quantiles(sizes[si], &seed, &tried);
        CHECK(bad == 0, "glottis_quantile on %zu values: %zu of %zu differ "
              "from the sorted values' rank", sizes[si], bad, tried);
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
