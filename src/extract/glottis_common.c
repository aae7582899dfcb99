/* What every stage of the glottis extraction shares (glottis_private.h):
 * selection and quantiles of pixel values, the frames a plan samples,
 * the 3x3 smoothing, bilinear sampling and the plan's layout of the
 * profiles. The stages (glottis_locate.c, glottis_segment.c,
 * glottis_static.c, glottis_finish.c) and the driver (glottis.c) call
 * these; these call none of them. */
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

