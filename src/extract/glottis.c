/* Glottis extraction: options, the plan's layout, the driver, and what a
 * finished extraction gives (see glissando/glottis.h, docs/extract.md).
 * Finding the glottis: glottis_locate.c; one frame's segmentation:
 * glottis_segment.c; midline, ends, edges: glottis_finish.c. */
#include "glottis_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/block.h"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define GLS_X86_AVX2 1
#include <immintrin.h>
#else
#define GLS_X86_AVX2 0
#endif

gls_glottis_options gls_glottis_default_options(void)
{
    gls_glottis_options o;
    memset(&o, 0, sizeof o);
    o.locate_frames = 64;
    o.edge_level = 0.47;
    o.drift_window = 64;
    return o;
}

void gls_glottis_free(gls_glottis *g)
{
    if (!g)
        return;
    free(g->off);
    free(g->wt);
    free(g->corridor_lo);
    free(g->allow);
    free(g->img);
    free(g->cell);
    free(g->work);
    free(g->run);
    free(g->run_first);
    free(g->width);
    free(g->res);
    free(g);
}

/* ---- shared helpers ---------------------------------------------------- */

float glottis_select(float *a, size_t n, size_t k)
{
    ptrdiff_t lo = 0, hi = (ptrdiff_t)n - 1;
    const ptrdiff_t kk = (ptrdiff_t)k;
    while (lo < hi) {
        const float pivot = a[lo + (hi - lo) / 2];
        ptrdiff_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot)
                i++;
            while (a[j] > pivot)
                j--;
            if (i <= j) {
                const float t = a[i];
                a[i] = a[j];
                a[j] = t;
                i++;
                j--;
            }
        }
        if (kk <= j)
            hi = j;
        else if (kk >= i)
            lo = i;
        else
            return a[kk];
    }
    return a[kk];
}

/* The rank of the q-quantile among n > 0 values. */
static size_t quantile_rank(size_t n, double q)
{
    const size_t k = (size_t)(q * (double)(n - 1) + 0.5);
    return k < n ? k : n - 1;
}

/* Many values (a frame's tissue samples: thousands) are first sorted
 * into BUCKETS buckets of equal width between their least and greatest,
 * by a mapping that never puts a larger value in a lower bucket (each
 * step of bucket_of rounds monotonically); the k-th value is then the
 * bucket's (k - below)-th, selected among the bucket's values alone,
 * which are moved to the front of a (the others after them: a is only
 * reordered). Counting and moving take no branch that mispredicts often,
 * where a selection among all mispredicts about every other comparison;
 * where the processor has AVX2, the range, the buckets and the moving
 * test go eight values a step (the same mapping, so the same buckets,
 * and the same moves in the same order). The same value as
 * glottis_select: non-finite values, a range too narrow or too wide for
 * the mapping's single precision (or all equal) leave it to
 * glottis_select. */
#define BUCKET_MIN_N 512
#define BUCKETS 256

/* The bucket of v >= lo: (v - lo) scale lies in [0, BUCKETS) up to
 * rounding, which the clamp takes up. */
static inline size_t bucket_of(float v, float lo, float scale)
{
    const size_t b = (size_t)((v - lo) * scale);
    return b < BUCKETS ? b : BUCKETS - 1;
}

/* Non-zero if every value is finite; the least and greatest into *mn and
 * *mx. */
static int value_range(const float *a, size_t n, float *mn, float *mx)
{
    float lo = a[0], hi = a[0];
    int finite = 1;
    for (size_t j = 0; j < n; j++) {
        lo = a[j] < lo ? a[j] : lo;
        hi = a[j] > hi ? a[j] : hi;
        finite &= isfinite(a[j]) != 0;
    }
    *mn = lo;
    *mx = hi;
    return finite;
}

/* The buckets' counts of a[0..n) into count; the values of bucket bk
 * moved to the front of a, their number returned (bucket_pass with
 * bk < 0 only counts). */
static size_t bucket_pass(float *a, size_t n, float lo, float scale,
                          uint32_t *count, ptrdiff_t bk)
{
    size_t m = 0;
    if (bk < 0) {
        for (size_t j = 0; j < n; j++)
            count[bucket_of(a[j], lo, scale)]++;
        return 0;
    }
    for (size_t j = 0; j < n; j++) {
        if (bucket_of(a[j], lo, scale) == (size_t)bk) {
            const float t = a[m];
            a[m++] = a[j];
            a[j] = t;
        }
    }
    return m;
}

#if GLS_X86_AVX2
__attribute__((target("avx2"))) static int
value_range_avx2(const float *a, size_t n, float *mn, float *mx)
{
    const size_t n8 = n / 8 * 8;
    if (n8 == 0)
        return value_range(a, n, mn, mx);
    __m256 lo = _mm256_loadu_ps(a), hi = lo;
    const __m256 inf = _mm256_set1_ps(INFINITY);
    const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    __m256 ok = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    for (size_t j = 0; j < n8; j += 8) {
        const __m256 v = _mm256_loadu_ps(a + j);
        lo = _mm256_min_ps(v, lo);
        hi = _mm256_max_ps(v, hi);
        /* false for infinities and NaN */
        ok = _mm256_and_ps(ok, _mm256_cmp_ps(_mm256_and_ps(v, abs_mask), inf,
                                             _CMP_LT_OQ));
    }
    float l[8], h[8];
    _mm256_storeu_ps(l, lo);
    _mm256_storeu_ps(h, hi);
    float rl, rh;
    int finite = _mm256_movemask_ps(ok) == 0xff;
    finite &= value_range(l, 8, &rl, &rh);
    float tl, th;
    finite &= value_range(h, 8, &tl, &th);
    rh = th;
    if (n8 < n) {
        finite &= value_range(a + n8, n - n8, &tl, &th);
        rl = tl < rl ? tl : rl;
        rh = th > rh ? th : rh;
    }
    *mn = rl;
    *mx = rh;
    return finite;
}

__attribute__((target("avx2"))) static size_t
bucket_pass_avx2(float *a, size_t n, float lo, float scale, uint32_t *count,
                 ptrdiff_t bk)
{
    const size_t n8 = n / 8 * 8;
    const __m256 vlo = _mm256_set1_ps(lo), vscale = _mm256_set1_ps(scale);
    const __m256i top = _mm256_set1_epi32(BUCKETS - 1);
    size_t m = 0;
    if (bk < 0) {
        /* four sets of counts, so that equal buckets in a row do not wait
         * on each other's increments */
        uint32_t c4[4][BUCKETS];
        memset(c4, 0, sizeof c4);
        for (size_t j = 0; j < n8; j += 8) {
            const __m256 x = _mm256_mul_ps(
                _mm256_sub_ps(_mm256_loadu_ps(a + j), vlo), vscale);
            const __m256i b = _mm256_min_epi32(_mm256_cvttps_epi32(x), top);
            int32_t bi[8];
            _mm256_storeu_si256((__m256i *)(void *)bi, b);
            c4[0][bi[0]]++;
            c4[1][bi[1]]++;
            c4[2][bi[2]]++;
            c4[3][bi[3]]++;
            c4[0][bi[4]]++;
            c4[1][bi[5]]++;
            c4[2][bi[6]]++;
            c4[3][bi[7]]++;
        }
        for (size_t b = 0; b < BUCKETS; b++)
            count[b] += c4[0][b] + c4[1][b] + c4[2][b] + c4[3][b];
        (void)bucket_pass(a + n8, n - n8, lo, scale, count, -1);
        return 0;
    }
    const __m256i want = _mm256_set1_epi32((int)bk);
    for (size_t j = 0; j < n8; j += 8) {
        const __m256 x = _mm256_mul_ps(
            _mm256_sub_ps(_mm256_loadu_ps(a + j), vlo), vscale);
        const __m256i b = _mm256_min_epi32(_mm256_cvttps_epi32(x), top);
        unsigned hit = (unsigned)_mm256_movemask_ps(
            _mm256_castsi256_ps(_mm256_cmpeq_epi32(b, want)));
        /* A move at j + t touches only a[m] (m <= j + t) and a[j + t]:
         * the block's later values are still those the test saw. */
        while (hit) {
            const size_t jj = j + (size_t)__builtin_ctz(hit);
            const float t = a[m];
            a[m++] = a[jj];
            a[jj] = t;
            hit &= hit - 1;
        }
    }
    for (size_t j = n8; j < n; j++) {
        if (bucket_of(a[j], lo, scale) == (size_t)bk) {
            const float t = a[m];
            a[m++] = a[j];
            a[j] = t;
        }
    }
    return m;
}
#endif

static float bucket_select(float *a, size_t n, size_t k)
{
#if GLS_X86_AVX2
    const int vec = __builtin_cpu_supports("avx2");
#else
    const int vec = 0;
#endif
    float mn, mx;
    int finite;
#if GLS_X86_AVX2
    if (vec)
        finite = value_range_avx2(a, n, &mn, &mx);
    else
#endif
        finite = value_range(a, n, &mn, &mx);
    const float span = mx - mn;
    const float scale = (float)((BUCKETS - 1) / (double)span);
    if (!finite || !(mx > mn) || !isfinite(span) || !isfinite(scale))
        return glottis_select(a, n, k);
    uint32_t count[BUCKETS] = {0};
#if GLS_X86_AVX2
    if (vec)
        (void)bucket_pass_avx2(a, n, mn, scale, count, -1);
    else
#endif
        (void)bucket_pass(a, n, mn, scale, count, -1);
    size_t below = 0, bk = 0;
    while (below + count[bk] <= k)
        below += count[bk++];
    size_t m;
#if GLS_X86_AVX2
    if (vec)
        m = bucket_pass_avx2(a, n, mn, scale, count, (ptrdiff_t)bk);
    else
#endif
        m = bucket_pass(a, n, mn, scale, count, (ptrdiff_t)bk);
    return glottis_select(a, m, k - below);
}

float glottis_quantile(float *a, size_t n, double q)
{
    if (n == 0)
        return 0.0f;
    const size_t k = quantile_rank(n, q);
    return n >= BUCKET_MIN_N ? bucket_select(a, n, k) : glottis_select(a, n, k);
}

size_t glottis_sample_frame(const gls_glottis *g, size_t j, size_t K)
{
    return K > 1 ? j * (g->n - 1) / (K - 1) : 0;
}

/* One output sample of glottis_smooth3: rows a, b, c, columns jl, j, jr. */
static inline float smooth3_at(const float *a, const float *b, const float *c,
                               size_t jl, size_t j, size_t jr)
{
    const float col_l = a[jl] + 2.0f * b[jl] + c[jl];
    const float col_c = a[j] + 2.0f * b[j] + c[j];
    const float col_r = a[jr] + 2.0f * b[jr] + c[jr];
    return (col_l + 2.0f * col_c + col_r) * (1.0f / 16.0f);
}

/* Compiled twice where GCC can choose at load time: for AVX2 (eight
 * samples a step) and for the baseline; the same operations lane by
 * lane, so the same numbers. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__ELF__)
__attribute__((target_clones("avx2", "default")))
#endif
void glottis_smooth3(const float *in, float *out, size_t w, size_t h)
{
    for (size_t i = 0; i < h; i++) {
        const float *a = in + (i > 0 ? i - 1 : 0) * w;
        const float *b = in + i * w;
        const float *c = in + (i + 1 < h ? i + 1 : i) * w;
        float *o = out + i * w;
        /* The edge columns clamped, the interior without tests (so that
         * the compiler vectorises it). */
        o[0] = smooth3_at(a, b, c, 0, 0, w > 1 ? 1 : 0);
        for (size_t j = 1; j + 1 < w; j++)
            o[j] = smooth3_at(a, b, c, j - 1, j, j + 1);
        if (w > 1)
            o[w - 1] = smooth3_at(a, b, c, w - 2, w - 1, w - 1);
    }
}

#if GLS_X86_AVX2
/* smooth3_at on columns [j0, j1) of rows a, b, c (1 <= j0, j1 <= w - 1,
 * j1 - j0 >= 8), eight at a step, the last step overlapping the one
 * before where the span is not a multiple of eight: the same operations
 * in the same order, lane by lane, so the same values. */
__attribute__((target("avx2"))) static void
smooth3_inner_avx2(const float *a, const float *b, const float *c, float *o,
                   size_t j0, size_t j1)
{
    const __m256 two = _mm256_set1_ps(2.0f), sixteenth = _mm256_set1_ps(1.0f / 16.0f);
    for (size_t j = j0;; j += 8) {
        if (j + 8 > j1)
            j = j1 - 8;
        const __m256 col_l = _mm256_add_ps(
            _mm256_add_ps(_mm256_loadu_ps(a + j - 1),
                          _mm256_mul_ps(two, _mm256_loadu_ps(b + j - 1))),
            _mm256_loadu_ps(c + j - 1));
        const __m256 col_c = _mm256_add_ps(
            _mm256_add_ps(_mm256_loadu_ps(a + j),
                          _mm256_mul_ps(two, _mm256_loadu_ps(b + j))),
            _mm256_loadu_ps(c + j));
        const __m256 col_r = _mm256_add_ps(
            _mm256_add_ps(_mm256_loadu_ps(a + j + 1),
                          _mm256_mul_ps(two, _mm256_loadu_ps(b + j + 1))),
            _mm256_loadu_ps(c + j + 1));
        const __m256 v = _mm256_add_ps(
            _mm256_add_ps(col_l, _mm256_mul_ps(two, col_c)), col_r);
        _mm256_storeu_ps(o + j, _mm256_mul_ps(v, sixteenth));
        if (j + 8 >= j1)
            break;
    }
}
#endif

void glottis_smooth3_spans(const float *in, float *out, size_t w, size_t h,
                           const int16_t *lo, const int16_t *hi)
{
#if GLS_X86_AVX2
    const int vec = __builtin_cpu_supports("avx2");
#else
    const int vec = 0;
#endif
    for (size_t i = 0; i < h; i++) {
        if (hi[i] < lo[i])
            continue;
        const float *a = in + (i > 0 ? i - 1 : 0) * w;
        const float *b = in + i * w;
        const float *c = in + (i + 1 < h ? i + 1 : i) * w;
        float *o = out + i * w;
        size_t j = (size_t)lo[i];
        const size_t end = (size_t)hi[i] + 1;
        /* as glottis_smooth3: the edge columns clamped, the interior
         * without tests */
        if (j == 0) {
            o[0] = smooth3_at(a, b, c, 0, 0, w > 1 ? 1 : 0);
            j = 1;
        }
        const size_t inner = end < w ? end : w - 1;
#if GLS_X86_AVX2
        if (vec && inner >= j + 8) {
            smooth3_inner_avx2(a, b, c, o, j, inner);
            j = inner;
        }
#else
        (void)vec;
#endif
        for (; j < inner; j++)
            o[j] = smooth3_at(a, b, c, j - 1, j, j + 1);
        if (end == w && w > 1)
            o[w - 1] = smooth3_at(a, b, c, w - 2, w - 1, w - 1);
    }
}

/* The top-left pixel and weights of a bilinear sample at (x, y), clamped
 * to the frame. */
static void bilinear_at(size_t w, size_t h, double x, double y, size_t *off,
                        double q[4])
{
    const double xhi = (double)(w - 1), yhi = (double)(h - 1);
    x = fmin(fmax(x, 0.0), xhi);
    y = fmin(fmax(y, 0.0), yhi);
    double x0 = floor(x), y0 = floor(y);
    if (x0 > xhi - 1.0)
        x0 = xhi - 1.0;
    if (y0 > yhi - 1.0)
        y0 = yhi - 1.0;
    const double fx = x - x0, fy = y - y0;
    *off = (size_t)y0 * w + (size_t)x0;
    q[0] = (1.0 - fx) * (1.0 - fy);
    q[1] = fx * (1.0 - fy);
    q[2] = (1.0 - fx) * fy;
    q[3] = fx * fy;
}

double glottis_bilinear(const uint8_t *f, size_t w, size_t h, double x,
                        double y)
{
    size_t off;
    double q[4];
    bilinear_at(w, h, x, y, &off, q);
    const uint8_t *p = f + off;
    return q[0] * p[0] + q[1] * p[1] + q[2] * p[w] + q[3] * p[w + 1];
}

gls_status glottis_layout(gls_glottis *g)
{
    const size_t rows = g->rows, plen = g->plen;
    if (rows == 0 || rows > SIZE_MAX / plen / 16 || rows * plen > UINT32_MAX ||
        g->n > SIZE_MAX / rows / 16)
        return GLS_ENOMEM;
    const size_t cells = rows * plen;
    g->off = malloc(cells * sizeof *g->off);
    g->wt = malloc((cells + 7) / 8 * 32 * sizeof *g->wt);
    g->corridor_lo = malloc(8 * rows * sizeof *g->corridor_lo);
    g->img = malloc((2 * cells + 2 * rows) * sizeof *g->img);
    g->cell = calloc(cells, 1); /* outside the corridor never written */
    g->work = malloc(cells * sizeof *g->work);
    g->run = malloc((cells / 2 + rows) * sizeof *g->run);
    g->run_first = malloc((rows + 1) * sizeof *g->run_first);
    g->width = gls_block_alloc(4 * g->n * rows * sizeof *g->width);
    g->allow = malloc(cells);
    if (!g->off || !g->wt || !g->corridor_lo || !g->img || !g->cell ||
        !g->work || !g->run || !g->run_first || !g->width || !g->allow)
        return GLS_ENOMEM;
    memset(g->allow, 1, cells); /* until glottis_exclude_static */
    g->corridor_hi = g->corridor_lo + rows;
    g->seed_lo = g->corridor_hi + rows;
    g->seed_hi = g->seed_lo + rows;
    g->gap_lo = g->seed_hi + rows;
    g->gap_hi = g->gap_lo + rows;
    g->span_lo = g->gap_hi + rows;
    g->span_hi = g->span_lo + rows;
    g->tmp = g->img + cells;
    g->cap = g->tmp + cells;
    g->thr = g->cap + rows;
    for (size_t i = 0; i < rows; i++)
        g->cap[i] = INFINITY; /* until glottis_learn_levels */
    g->moment1 = g->width + g->n * rows;
    g->edge_lo = g->moment1 + g->n * rows;
    g->edge_hi = g->edge_lo + g->n * rows;
    g->fp_x0 = g->w;
    g->fp_y0 = g->h;
    g->fp_x1 = g->fp_y1 = 0;
    for (size_t i = 0; i < rows; i++) {
        const double s = g->s_first + (double)i;
        for (size_t j = 0; j < plen; j++) {
            const double r = (double)j - (double)g->half;
            size_t off;
            double q[4];
            bilinear_at(g->w, g->h, g->cx + s * g->ux + r * g->nx,
                        g->cy + s * g->uy + r * g->ny, &off, q);
            g->off[i * plen + j] = (int32_t)off;
            const size_t x = off % g->w, y = off / g->w;
            if (x < g->fp_x0)
                g->fp_x0 = x;
            if (y < g->fp_y0)
                g->fp_y0 = y;
            if (x + 2 > g->fp_x1)
                g->fp_x1 = x + 2;
            if (y + 2 > g->fp_y1)
                g->fp_y1 = y + 2;
            for (int c = 0; c < 4; c++)
                g->wt[GLOTTIS_WT(i * plen + j, c)] = (float)q[c];
        }
    }
    /* A gather reads the four bytes at an offset (the pixel pair and the
     * two after it), or at offset - 2 where those would pass the frame's
     * end; the clip's first frame has nothing before it. */
    size_t off_min = SIZE_MAX, off_max = 0;
    for (size_t i = 0; i < cells; i++) {
        const size_t o = (size_t)g->off[i];
        off_min = o < off_min ? o : off_min;
        off_max = o > off_max ? o : off_max;
    }
    const size_t frame = g->w * g->h;
    g->gather_ok = 1;
    g->gather_shift = 0;
    if (off_max + g->w + 4 > frame) {
        g->gather_shift = -2;
        g->gather_ok = off_min >= 2;
    }
    g->gather_ok = g->gather_ok && frame <= INT32_MAX - 4;
    g->sample_vector = glottis_sample_vector_ok(g);
    return GLS_OK;
}

/* ---- plan -------------------------------------------------------------- */

gls_status gls_glottis_options_check(const gls_glottis_options *o,
                                     size_t width, size_t height,
                                     gls_diag *diag)
{
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    if (!(opt.edge_level >= 0.2 && opt.edge_level <= 0.8) ||
        opt.locate_frames > 4096) {
        gls_diag_set(diag, "glottis options out of range (edge level "
                     "0.2-0.8, at most 4096 frames sampled)");
        return GLS_ERANGE;
    }
    if (opt.have_midline &&
        (!isfinite(opt.midline_x[0]) || !isfinite(opt.midline_y[0]) ||
         !isfinite(opt.midline_x[1]) || !isfinite(opt.midline_y[1]) ||
         hypot(opt.midline_x[1] - opt.midline_x[0],
               opt.midline_y[1] - opt.midline_y[0]) < 4.0)) {
        gls_diag_set(diag, "the midline needs two points at least 4 px apart");
        return GLS_ERANGE;
    }
    if (opt.have_roi &&
        (opt.roi_w < 16 || opt.roi_h < 16 || opt.roi_x >= width ||
         opt.roi_y >= height || opt.roi_w > width - opt.roi_x ||
         opt.roi_h > height - opt.roi_y)) {
        gls_diag_set(diag, "ROI %zu,%zu,%zu,%zu does not fit the %zux%zu "
                     "frames with at least 16x16 pixels", opt.roi_x,
                     opt.roi_y, opt.roi_w, opt.roi_h, width, height);
        return GLS_ERANGE;
    }
    return GLS_OK;
}

/* The clip's own checks, then the options' against its frame size. */
static gls_status check_options(const gls_clip *c,
                                const gls_glottis_options *o, gls_diag *diag)
{
    if (!c || c->n < 2) {
        gls_diag_set(diag, "the clip has %zu frame%s; extraction needs at "
                     "least 2 (better: several glottal cycles)",
                     c ? c->n : 0, c && c->n == 1 ? "" : "s");
        return GLS_ENODATA;
    }
    if (c->n > 65535 * 2) {
        gls_diag_set(diag, "the clip has %zu frames; at most %d are "
                     "extracted at once", c->n, 65535 * 2);
        return GLS_ERANGE;
    }
    if (c->width < 16 || c->height < 16) {
        gls_diag_set(diag, "frames of %zux%zu are too small (at least 16x16)",
                     c->width, c->height);
        return GLS_ERANGE;
    }
    return gls_glottis_options_check(o, c->width, c->height, diag);
}

gls_status gls_glottis_locate(const gls_clip *c, const gls_glottis_options *o,
                              gls_glottis **out, gls_diag *diag)
{
    *out = NULL;
    const gls_glottis_options opt = o ? *o : gls_glottis_default_options();
    gls_status st = check_options(c, &opt, diag);
    if (st != GLS_OK)
        return st;
    gls_glottis *g = calloc(1, sizeof *g);
    if (!g)
        return GLS_ENOMEM;
    g->clip = c;
    g->o = opt;
    g->w = c->width;
    g->h = c->height;
    g->n = c->n;
    g->rx0 = opt.have_roi ? opt.roi_x : 0;
    g->ry0 = opt.have_roi ? opt.roi_y : 0;
    g->rx1 = opt.have_roi ? opt.roi_x + opt.roi_w : g->w;
    g->ry1 = opt.have_roi ? opt.roi_y + opt.roi_h : g->h;
    g->geo.roi_x = (double)g->rx0;
    g->geo.roi_y = (double)g->ry0;
    g->geo.roi_w = (double)(g->rx1 - g->rx0);
    g->geo.roi_h = (double)(g->ry1 - g->ry0);
    st = glottis_find(g, diag);
    if (st == GLS_OK)
        st = glottis_learn_levels(g, diag);
    if (st == GLS_OK)
        glottis_plan_narrow(g);
    if (st != GLS_OK) {
        if (st == GLS_ENOMEM)
            gls_diag_set(diag, "out of memory locating the glottis");
        gls_glottis_free(g);
        return st;
    }
    *out = g;
    return GLS_OK;
}

gls_status gls_glottis_extract(const gls_clip *c, const gls_glottis_options *o,
                               gls_glottis **out, gls_diag *diag)
{
    gls_glottis *g = NULL;
    gls_status st = gls_glottis_locate(c, o, &g, diag);
    if (st != GLS_OK) {
        *out = NULL;
        return st;
    }
    for (size_t k = 0; k < c->n; k++)
        gls_glottis_measure(g, k);
    st = gls_glottis_finish(g, diag);
    if (st != GLS_OK) {
        gls_glottis_free(g);
        *out = NULL;
        return st;
    }
    *out = g;
    return GLS_OK;
}

/* ---- results ----------------------------------------------------------- */

const gls_glottis_geometry *gls_glottis_get_geometry(const gls_glottis *g)
{
    return &g->geo;
}

gls_glottis_series gls_glottis_get_series(const gls_glottis *g)
{
    gls_glottis_series s;
    s.n = g->finished ? g->n : 0;
    s.left_px = g->left;
    s.right_px = g->right;
    s.area_px2 = g->area;
    s.area_left_px2 = g->area_left;
    s.area_right_px2 = g->area_right;
    s.length_px = g->length;
    s.offset_px = g->offset;
    return s;
}

/* The midline of frame k across the profiles' frame at s (r, px). */
static double midline_r(const gls_glottis *g, size_t k, double s)
{
    return g->mid_r0 + g->mid_slope * (s - g->drift_s[k]) + g->drift_r[k];
}

size_t gls_glottis_edges(const gls_glottis *g, size_t k, double *xy_left,
                         double *xy_right, int *medial, size_t max)
{
    if (!g->finished || k >= g->n)
        return 0;
    size_t cnt = 0;
    const size_t rows = g->rows;
    const double dk = g->drift_s[k];
    for (size_t i = 0; i < rows && cnt < max; i++) {
        const double s = g->s_first + (double)i;
        if (s < g->end_a_s + dk || s > g->end_b_s + dk)
            continue;
        const double W = g->width[k * rows + i];
        const double m = midline_r(g, k, s);
        const double rl = W > 0.0 ? g->edge_lo[k * rows + i] : m;
        const double rr = W > 0.0 ? g->edge_hi[k * rows + i] : m;
        const double bx = g->cx + s * g->ux, by = g->cy + s * g->uy;
        xy_left[2 * cnt] = bx + rl * g->nx;
        xy_left[2 * cnt + 1] = by + rl * g->ny;
        xy_right[2 * cnt] = bx + rr * g->nx;
        xy_right[2 * cnt + 1] = by + rr * g->ny;
        if (medial)
            medial[cnt] = s >= g->medial_a_s + dk && s <= g->medial_b_s + dk;
        cnt++;
    }
    return cnt;
}

void gls_glottis_midline(const gls_glottis *g, size_t k, double x[2],
                         double y[2])
{
    const int have = k < g->n && g->finished;
    const double dk = have ? g->drift_s[k] : 0.0;
    const double sv[2] = {g->end_a_s + dk, g->end_b_s + dk};
    for (int e = 0; e < 2; e++) {
        const double s = sv[e];
        const double r = have ? midline_r(g, k, s) : g->mid_r0 + g->mid_slope * s;
        x[e] = g->cx + s * g->ux + r * g->nx;
        y[e] = g->cy + s * g->uy + r * g->ny;
    }
}

size_t gls_glottis_kymogram_len(const gls_glottis *g)
{
    return g->plen;
}

void gls_glottis_kymogram(const gls_glottis *g, uint8_t *out)
{
    const gls_glottis_geometry *geo = &g->geo;
    const double s = 0.5 * (g->medial_a_s + g->medial_b_s);
    const double r0 = g->mid_r0 + g->mid_slope * s;
    const double px = g->cx + s * g->ux + r0 * g->nx;
    const double py = g->cy + s * g->uy + r0 * g->ny;
    for (size_t k = 0; k < g->n; k++) {
        const uint8_t *f = gls_clip_frame(g->clip, k);
        for (size_t j = 0; j < g->plen; j++) {
            const double r = (double)j - (double)g->half;
            const double v = glottis_bilinear(f, g->w, g->h, px + r * geo->nx,
                                              py + r * geo->ny);
            out[k * g->plen + j] = (uint8_t)(v + 0.5);
        }
    }
}

void gls_glottis_mask(const gls_glottis *g, size_t k, uint8_t *out)
{
    memset(out, 0, g->w * g->h);
    if (k >= g->n || !g->width)
        return;
    const float *W = g->width + k * g->rows;
    const float *lo = g->edge_lo + k * g->rows, *hi = g->edge_hi + k * g->rows;
    for (size_t y = 0; y < g->h; y++)
        for (size_t x = 0; x < g->w; x++) {
            const double dx = (double)x - g->cx, dy = (double)y - g->cy;
            const double s = dx * g->ux + dy * g->uy;
            const double r = dx * g->nx + dy * g->ny;
            const double fi = floor(s - g->s_first + 0.5);
            if (fi < 0.0 || fi >= (double)g->rows)
                continue;
            const size_t i = (size_t)fi;
            if (W[i] > 0.0f && r >= lo[i] && r <= hi[i])
                out[y * g->w + x] = 255;
        }
}
