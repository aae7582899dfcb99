/* Simulations in SIMD lanes (see rk4_batch.h): rk4_lanes.h's kernel on
 * four lanes built for AVX2 (a register a quantity) and portably (SSE2 on
 * x86-64, two registers), and on eight lanes for AVX-512 (a register a
 * quantity); the choice made at run time as the extraction makes it
 * (src/extract/glottis.c). Lanes beyond the batch's are copies of lane 0,
 * computed and never read. */
#include "model/rk4_batch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/rk4_lanes.h"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define GLS_X86_AVX2 1
#else
#define GLS_X86_AVX2 0
#endif

struct gls__rk4_batch {
    gls__lanes lanes;
    gls_model_params params[GLS__LANES];
    size_t k;     /* lanes in use */
    int width;    /* lanes computed: 4 or 8 */
    int mass_rate;
    int isa;      /* the build that runs: GLS__ISA_* */
};

/* The kernel's builds: W lanes from lane o, portable and for AVX2. */
static void advance_portable4(gls__lanes *L, int o, unsigned long n)
{
    gls__lanes_advance(o, 4, L, n);
}

#if GLS_X86_AVX2
__attribute__((target("avx2"))) static void advance_avx2_4(gls__lanes *L, int o,
                                                           unsigned long n)
{
    gls__lanes_advance(o, 4, L, n);
}

/* GCC's generic tuning would split the vectors in two: ask for whole
 * registers (clang takes no such request in the attribute). */
#if defined(__clang__)
#define GLS_AVX512_TARGET "avx512f"
#else
#define GLS_AVX512_TARGET "avx512f,prefer-vector-width=512"
#endif
__attribute__((target(GLS_AVX512_TARGET))) static void
advance_avx512_8(gls__lanes *L, unsigned long n)
{
    gls__lanes_advance(0, 8, L, n);
}
#endif

/* Lane i's constants and schedule; lanes past k copy lane 0's. */
static void place_lane(gls__rk4_batch *b, size_t i)
{
    gls__lanes *L = &b->lanes;
    gls__lane_fixed_set(&L->fixed, (int)i, &b->params[i], b->mass_rate);
    L->cursor[i] = 0;
}

static void update_constant(gls__rk4_batch *b)
{
    gls__lanes *L = &b->lanes;
    L->constant = 1;
    for (int i = 0; i < b->width; i++)
        if (!gls_schedule_is_constant(L->sched[i]))
            L->constant = 0;
}

static gls_status check_lane(const gls_model_params *p, const gls_schedule *s,
                             size_t lane, gls_diag *diag)
{
    if (!s) {
        gls_diag_set(diag, "lane %zu has no schedule", lane);
        return GLS_EINVAL;
    }
    const gls_status st = gls_model_params_check(p, diag);
    if (st != GLS_OK && diag) {
        char why[sizeof diag->message];
        memcpy(why, diag->message, sizeof why);
        gls_diag_set(diag, "lane %zu: %s", lane, why);
    }
    return st;
}

gls_status gls__rk4_batch_alloc(gls__rk4_batch **out, size_t k,
                                const gls_model_params *p,
                                const gls_schedule *const *s, int mass_rate,
                                double h_s, gls_diag *diag)
{
    *out = NULL;
    if (k == 0 || k > GLS__LANES) {
        gls_diag_set(diag, "a batch holds 1 to %d lanes, not %zu", GLS__LANES, k);
        return GLS_ERANGE;
    }
    if (!isfinite(h_s) || h_s <= 0.0) {
        gls_diag_set(diag, "integration step %g s must be > 0", h_s);
        return GLS_ERANGE;
    }
    for (size_t i = 0; i < k; i++) {
        const gls_status st = check_lane(&p[i], s[i], i, diag);
        if (st != GLS_OK)
            return st;
    }
    gls__rk4_batch *b = calloc(1, sizeof *b);
    if (!b)
        return GLS_ENOMEM;
    b->k = k;
    b->width = k <= 4 ? 4 : 8;
    b->mass_rate = mass_rate != 0;
    b->isa = gls__rk4_batch_isa_best();
    b->lanes.h = h_s;
    for (int i = 0; i < b->width; i++) {
        const size_t from = (size_t)i < k ? (size_t)i : 0;
        b->params[i] = p[from];
        b->lanes.sched[i] = s[from];
        place_lane(b, (size_t)i);
    }
    update_constant(b);
    gls__rk4_batch_reset(b, 0.0, (const double[GLS_STATE_DIM]){0}, 0);
    *out = b;
    return GLS_OK;
}

void gls__rk4_batch_free(gls__rk4_batch *b) { free(b); }

size_t gls__rk4_batch_lanes(const gls__rk4_batch *b) { return b->k; }

int gls__rk4_batch_isa_best(void)
{
#if GLS_X86_AVX2
    if (__builtin_cpu_supports("avx512f"))
        return GLS__ISA_AVX512;
    if (__builtin_cpu_supports("avx2"))
        return GLS__ISA_AVX2;
#endif
    return GLS__ISA_PORTABLE;
}

int gls__rk4_batch_isa(const gls__rk4_batch *b) { return b->isa; }

void gls__rk4_batch_set_isa(gls__rk4_batch *b, int isa)
{
    const int best = gls__rk4_batch_isa_best();
    b->isa = isa < GLS__ISA_PORTABLE ? GLS__ISA_PORTABLE : isa > best ? best : isa;
}

gls_status gls__rk4_batch_set_lane(gls__rk4_batch *b, size_t lane,
                                   const gls_model_params *p, const gls_schedule *s,
                                   gls_diag *diag)
{
    if (lane >= b->k) {
        gls_diag_set(diag, "lane %zu of a batch of %zu", lane, b->k);
        return GLS_ERANGE;
    }
    const gls_status st = check_lane(p, s, lane, diag);
    if (st != GLS_OK)
        return st;
    b->params[lane] = *p;
    b->lanes.sched[lane] = s;
    place_lane(b, lane);
    for (size_t i = b->k; lane == 0 && i < (size_t)b->width; i++) {
        b->params[i] = *p;
        b->lanes.sched[i] = s;
        place_lane(b, i);
    }
    update_constant(b);
    return GLS_OK;
}

void gls__rk4_batch_reset(gls__rk4_batch *b, double t_s, const double *y,
                          size_t stride)
{
    gls__lanes *L = &b->lanes;
    L->t_start = t_s;
    L->since_reset = 0;
    for (int i = 0; i < b->width; i++) {
        const double *yi = y + ((size_t)i < b->k ? (size_t)i * stride : 0);
        for (int a = 0; a < 2; a++) {
            L->y.x1[a][i] = yi[GLS_IDX(a, GLS_STATE_X1)];
            L->y.x2[a][i] = yi[GLS_IDX(a, GLS_STATE_X2)];
            L->y.v1[a][i] = yi[GLS_IDX(a, GLS_STATE_V1)];
            L->y.v2[a][i] = yi[GLS_IDX(a, GLS_STATE_V2)];
        }
        L->cursor[i] = 0;
    }
    gls__lanes_fold_now(0, b->width, L);
}

void gls__rk4_batch_advance(gls__rk4_batch *b, unsigned long nsteps)
{
    gls__lanes *L = &b->lanes;
#if GLS_X86_AVX2
    if (b->isa == GLS__ISA_AVX512 && b->width == 8) {
        advance_avx512_8(L, nsteps);
        return;
    }
#endif
    /* Four lanes at a time (one AVX2 register a quantity), each group a
     * whole advance: eight lanes in one pass of AVX2 code spill the
     * registers and ran at half the speed of two passes of four. */
    const unsigned long long since = L->since_reset;
    for (int o = 0; o < b->width; o += 4) {
        L->since_reset = since;
#if GLS_X86_AVX2
        if (b->isa >= GLS__ISA_AVX2) {
            advance_avx2_4(L, o, nsteps);
            continue;
        }
#endif
        advance_portable4(L, o, nsteps);
    }
}

gls_status gls__rk4_batch_state(const gls__rk4_batch *b, size_t lane, double *y)
{
    const gls__lanes *L = &b->lanes;
    gls_status st = GLS_OK;
    for (int a = 0; a < 2; a++) {
        y[GLS_IDX(a, GLS_STATE_X1)] = L->y.x1[a][lane];
        y[GLS_IDX(a, GLS_STATE_X2)] = L->y.x2[a][lane];
        y[GLS_IDX(a, GLS_STATE_V1)] = L->y.v1[a][lane];
        y[GLS_IDX(a, GLS_STATE_V2)] = L->y.v2[a][lane];
        if (!(fabs(y[GLS_IDX(a, GLS_STATE_X1)]) <= 1.0) ||
            !(fabs(y[GLS_IDX(a, GLS_STATE_X2)]) <= 1.0) ||
            !isfinite(y[GLS_IDX(a, GLS_STATE_V1)]) ||
            !isfinite(y[GLS_IDX(a, GLS_STATE_V2)]))
            st = GLS_EDIVERGE;
    }
    return st;
}

double gls__rk4_batch_time(const gls__rk4_batch *b) { return gls__lanes_time(&b->lanes); }
