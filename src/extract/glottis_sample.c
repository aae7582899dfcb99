/* The bilinear samples of the profiles of one frame (see
 * glottis_private.h): the step every segmentation starts with, and the
 * costliest per frame after decoding. Each cell reads four pixels at an
 * offset laid out once per clip (glottis_layout) and weighs them,
 *
 *     v = ((q0 p00 + q1 p01) + q2 p10) + q3 p11,
 *
 * in single precision, in that order. Where the processor has AVX2 eight
 * cells are done at once, the pixels fetched with two gathers of 32-bit
 * words; every lane does the same operations in the same order as the
 * scalar loop (no fused multiply-add), so the numbers are the same bit
 * for bit (tests/test_glottis_sample.c checks it). */
#include "glottis_private.h"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define GLS_SAMPLE_AVX2 1
#include <immintrin.h>
#else
#define GLS_SAMPLE_AVX2 0
#endif

void glottis_sample_scalar(const gls_glottis *g, const uint8_t *f, float *out,
                           size_t from, size_t to)
{
    const size_t w = g->w;
    float lut[256]; /* (float)v: a load instead of a conversion */
    for (int v = 0; v < 256; v++)
        lut[v] = (float)v;
    for (size_t i = from; i < to; i++) {
        const uint8_t *p = f + g->off[i];
        const float *q = g->wt + GLOTTIS_WT(i, 0);
        const float v = q[0] * lut[p[0]] + q[8] * lut[p[1]] +
                        q[16] * lut[p[w]] + q[24] * lut[p[w + 1]];
        out[i] = g->invert ? 255.0f - v : v;
    }
}

#if GLS_SAMPLE_AVX2
/* The cells in blocks of eight; returns how many it did (the rest is the
 * scalar loop's). A gather reads the 32-bit word at each cell's offset
 * plus g->gather_shift (0, or -2 where the word at the offset would run
 * past the frame's last pixel), for the upper and for the lower pixel
 * pair. */
__attribute__((target("avx2"))) static size_t
sample_avx2(const gls_glottis *g, const uint8_t *f, float *out)
{
    const size_t n8 = g->rows * g->plen / 8 * 8;
    const int *base = (const int *)(const void *)f;
    const __m256i top = _mm256_set1_epi32(g->gather_shift);
    const __m256i bottom = _mm256_set1_epi32(g->gather_shift + (int)g->w);
    const __m128i bits = _mm_cvtsi32_si128(-8 * g->gather_shift);
    const __m256i byte = _mm256_set1_epi32(0xff);
    const __m256 white = _mm256_set1_ps(255.0f);
    for (size_t i = 0; i < n8; i += 8) {
        const __m256i o = _mm256_loadu_si256((const __m256i *)(const void *)(g->off + i));
        const __m256i t = _mm256_srl_epi32(
            _mm256_i32gather_epi32(base, _mm256_add_epi32(o, top), 1), bits);
        const __m256i b = _mm256_srl_epi32(
            _mm256_i32gather_epi32(base, _mm256_add_epi32(o, bottom), 1), bits);
        const __m256 p00 = _mm256_cvtepi32_ps(_mm256_and_si256(t, byte));
        const __m256 p01 = _mm256_cvtepi32_ps(
            _mm256_and_si256(_mm256_srli_epi32(t, 8), byte));
        const __m256 p10 = _mm256_cvtepi32_ps(_mm256_and_si256(b, byte));
        const __m256 p11 = _mm256_cvtepi32_ps(
            _mm256_and_si256(_mm256_srli_epi32(b, 8), byte));
        const float *q = g->wt + GLOTTIS_WT(i, 0);
        __m256 v = _mm256_mul_ps(_mm256_loadu_ps(q), p00);
        v = _mm256_add_ps(v, _mm256_mul_ps(_mm256_loadu_ps(q + 8), p01));
        v = _mm256_add_ps(v, _mm256_mul_ps(_mm256_loadu_ps(q + 16), p10));
        v = _mm256_add_ps(v, _mm256_mul_ps(_mm256_loadu_ps(q + 24), p11));
        if (g->invert)
            v = _mm256_sub_ps(white, v);
        _mm256_storeu_ps(out + i, v);
    }
    return n8;
}
#endif

int glottis_sample_vector_ok(const gls_glottis *g)
{
#if GLS_SAMPLE_AVX2
    return g->gather_ok && __builtin_cpu_supports("avx2");
#else
    (void)g;
    return 0;
#endif
}

void glottis_sample(const gls_glottis *g, const uint8_t *f, float *out)
{
    size_t done = 0;
#if GLS_SAMPLE_AVX2
    if (g->sample_vector)
        done = sample_avx2(g, f, out);
#endif
    glottis_sample_scalar(g, f, out, done, g->rows * g->plen);
}
