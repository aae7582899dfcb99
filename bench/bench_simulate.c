/* Forward-model speed, every figure beside its reference in the same run:
 * RK4 steps per second of the asymmetric model (q_asym = 0.8, Q = 1.2,
 * Ps = 10 cm H2O) at the default rate (4000 Hz output, 25 steps of 10 us
 * per sample), through gls_simulate with all its output columns, against
 * the reference loop of the same equations (ref_loop.h) built with
 * -O3 -march=native and with -ffast-math; the same with Q/Ps ramps; and
 * K = 8 parameter sets at once through gls_simulate_batch against the
 * single runs. Each figure is the median of ROUNDS runs taken in turn
 * (library, plain, fast-math, ...), so that a machine whose speed drifts
 * slows all alike; the ratios are medians of the per-round ratios. An
 * argument sets the model seconds per run (default 1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "glissando/simulate.h"
#include "model/rk4_batch.h"
#include "ref_loop_api.h"

#define ROUNDS 7
#define BATCH_K 8

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct {
    gls_model_params p;
    gls_schedule *s;
    gls_simulate_options o;
    gls_simulate_output *out;
} lib_case;

static int lib_case_init(lib_case *c, double dur, int ramp, double q, double qa)
{
    gls_diag d;
    c->p = gls_model_params_standard();
    c->s = NULL;
    c->out = NULL;
    if (gls_schedule_alloc_ramp(&c->s, dur, q, ramp ? 2.0 * q : q,
                                10 * GLS_PA_PER_CMH2O,
                                (ramp ? 16 : 10) * GLS_PA_PER_CMH2O, qa,
                                GLS_RAMP_LINEAR, &d) != GLS_OK)
        return -1;
    c->o = gls_simulate_default_options();
    c->o.duration_s = dur;
    return gls_simulate_output_alloc(&c->out, gls_simulate_samples(&c->o)) == GLS_OK
               ? 0
               : -1;
}

static void lib_case_free(lib_case *c)
{
    gls_schedule_free(c->s);
    gls_simulate_output_free(c->out);
}

/* One library run: steps per second (0 on failure). */
static double lib_rate(lib_case *c)
{
    gls_simulate_stats st;
    gls_diag d;
    const double t0 = now_s();
    const gls_status rc = gls_simulate(&c->p, c->s, &c->o, c->out, &st, &d);
    const double wall = now_s() - t0;
    if (rc != GLS_OK) {
        fprintf(stderr, "simulate failed: %s\n", d.message);
        return 0.0;
    }
    return (double)st.work.steps / wall;
}

/* The reference's model: the library's standard parameters, constants. */
static ref_model ref_of(const lib_case *c, double q, double qa)
{
    const gls_model_params *p = &c->p;
    ref_model m = {p->m1_kg, p->m2_kg, p->k1_n_per_m, p->k2_n_per_m, p->kc_n_per_m,
                   p->c1_n_per_m, p->c2_n_per_m, p->r1_kg_per_s, p->r2_kg_per_s,
                   p->d1_m, p->l_m, p->a01_m2, p->a02_m2, {q, q * qa}, {0.0, 0.0},
                   10 * GLS_PA_PER_CMH2O};
    return m;
}

/* K parameter sets (Q, Ps, q_asym, rest opening apart) through one
 * gls_simulate_batch: steps per second summed over the lanes. */
typedef struct {
    gls_model_params p[BATCH_K];
    gls_schedule *s[BATCH_K];
    gls_simulate_output *out[BATCH_K];
    gls_simulate_options o;
} batch_case;

static int batch_case_init(batch_case *b, double dur, int ramp)
{
    gls_diag d;
    b->o = gls_simulate_default_options();
    b->o.duration_s = dur;
    for (int i = 0; i < BATCH_K; i++) {
        const double q = 1.0 + 0.05 * i, ps = (9.0 + 0.5 * i) * GLS_PA_PER_CMH2O;
        b->p[i] = gls_model_params_standard();
        b->p[i].a01_m2 = b->p[i].a02_m2 = (4.0 + 0.25 * i) * 1e-6;
        b->s[i] = NULL;
        b->out[i] = NULL;
        if (gls_schedule_alloc_ramp(&b->s[i], dur, q, ramp ? 2.0 * q : q, ps,
                                    ramp ? 1.6 * ps : ps, 0.8 + 0.02 * i,
                                    GLS_RAMP_LINEAR, &d) != GLS_OK ||
            gls_simulate_output_alloc(&b->out[i], gls_simulate_samples(&b->o)) != GLS_OK)
            return -1;
    }
    return 0;
}

static void batch_case_free(batch_case *b)
{
    for (int i = 0; i < BATCH_K; i++) {
        gls_schedule_free(b->s[i]);
        gls_simulate_output_free(b->out[i]);
    }
}

static double batch_rate(batch_case *b)
{
    gls_simulate_stats st;
    gls_diag d;
    const double t0 = now_s();
    const gls_status rc = gls_simulate_batch(BATCH_K, b->p,
                                             (const gls_schedule *const *)b->s, &b->o,
                                             b->out, NULL, &st, &d);
    const double wall = now_s() - t0;
    if (rc != GLS_OK) {
        fprintf(stderr, "batch failed: %s\n", d.message);
        return 0.0;
    }
    return (double)st.work.steps / wall;
}

/* The integrators alone (no recording): eight constant parameter sets
 * through gls_rk4 one after the other, and through the batch integrator
 * built for isa; advances of 25 steps, as gls_simulate makes. Returns
 * steps per second summed over the sets. */
static double kernel_rate(const batch_case *b, int isa, double dur)
{
    const double h = 1.0 / (4000.0 * 25);
    const unsigned long samples = (unsigned long)(dur * 4000.0);
    gls_diag d;
    double t0, wall;
    if (isa < 0) {
        t0 = now_s();
        for (int i = 0; i < BATCH_K; i++) {
            gls_rk4 *r = NULL;
            if (gls_rk4_alloc(&r, &b->p[i], b->s[i], GLS_THETA_HARD, 1, h, &d) != GLS_OK)
                return 0.0;
            gls_rk4_reset(r, 0.0, b->o.y0);
            for (unsigned long k = 0; k < samples; k++)
                gls_rk4_advance(r, 25);
            gls_rk4_free(r);
        }
        wall = now_s() - t0;
    } else {
        gls__rk4_batch *r = NULL;
        if (gls__rk4_batch_alloc(&r, BATCH_K, b->p, (const gls_schedule *const *)b->s, 1,
                                 h, &d) != GLS_OK)
            return 0.0;
        gls__rk4_batch_set_isa(r, isa);
        t0 = now_s();
        gls__rk4_batch_reset(r, 0.0, b->o.y0, 0);
        for (unsigned long k = 0; k < samples; k++)
            gls__rk4_batch_advance(r, 25);
        wall = now_s() - t0;
        gls__rk4_batch_free(r);
    }
    return (double)BATCH_K * (double)samples * 25.0 / wall;
}

typedef double (*ref_fn)(const ref_model *, double, unsigned, size_t, double *,
                         double *, double *);

/* One reference run over the same samples and steps as c; *dev gets the
 * largest difference of its left gap from the library's (m). */
static double ref_rate(ref_fn fn, const lib_case *c, const ref_model *m,
                       double *gl, double *gr, double *dev)
{
    const unsigned sps = gls_simulate_steps_per_sample(&c->o);
    const size_t n = gls_simulate_samples(&c->o);
    const double h = 1.0 / (c->o.fs_hz * (double)sps);
    double y[8] = {0};
    for (int i = 0; i < 8; i++)
        y[i] = c->o.y0[i];
    gl[0] = gr[0] = 0.0;
    const double t0 = now_s();
    /* The library records its first sample at the start state: so here. */
    volatile double sink = fn(m, h, sps, n - 1, y, gl + 1, gr + 1);
    const double wall = now_s() - t0;
    (void)sink;
    double e = 0.0;
    for (size_t k = 1; k < n; k++) {
        const double lib = fmin(c->out->edge_m[0][k], c->out->edge2_m[0][k]);
        e = fmax(e, fabs(gl[k] - lib));
    }
    *dev = e;
    return (double)(n - 1) * sps / wall;
}

int main(int argc, char **argv)
{
    const double dur = argc > 1 ? atof(argv[1]) : 1.0;
    if (!(dur > 0.0 && dur <= 100.0)) {
        fprintf(stderr, "usage: bench_simulate [MODEL_SECONDS (0-100], default 1]\n");
        return 2;
    }
    const double q = 1.2, qa = 0.8;
    lib_case con, ramp;
    if (lib_case_init(&con, dur, 0, q, qa) || lib_case_init(&ramp, dur, 1, q, qa)) {
        fprintf(stderr, "cannot set up the cases\n");
        return 1;
    }
    const size_t n = gls_simulate_samples(&con.o);
    double *gl = malloc(2 * n * sizeof *gl), *gr = gl + n;
    if (!gl)
        return 1;
    const ref_model m = ref_of(&con, q, qa);
    batch_case bcon, bramp;
    if (batch_case_init(&bcon, dur, 0) || batch_case_init(&bramp, dur, 1)) {
        fprintf(stderr, "cannot set up the batches\n");
        return 1;
    }
    double r_lib[ROUNDS], r_ramp[ROUNDS], r_plain[ROUNDS], r_fast[ROUNDS];
    double x_plain[ROUNDS], x_fast[ROUNDS], x_ramp[ROUNDS];
    double r_batch[ROUNDS], r_bramp[ROUNDS], x_batch[ROUNDS], x_bramp[ROUNDS];
    const int best = gls__rk4_batch_isa_best();
    double r_k1[ROUNDS], r_kisa[3][ROUNDS], x_kisa[3][ROUNDS];
    double dev_plain = 0.0, dev_fast = 0.0;
    /* A warm-up of each, then the rounds. */
    lib_rate(&con);
    lib_rate(&ramp);
    ref_rate(gls_bench_ref_plain, &con, &m, gl, gr, &dev_plain);
    ref_rate(gls_bench_ref_fast, &con, &m, gl, gr, &dev_fast);
    batch_rate(&bcon);
    batch_rate(&bramp);
    for (int r = 0; r < ROUNDS; r++) {
        r_lib[r] = lib_rate(&con);
        r_batch[r] = batch_rate(&bcon);
        r_bramp[r] = batch_rate(&bramp);
        r_plain[r] = ref_rate(gls_bench_ref_plain, &con, &m, gl, gr, &dev_plain);
        r_fast[r] = ref_rate(gls_bench_ref_fast, &con, &m, gl, gr, &dev_fast);
        r_ramp[r] = lib_rate(&ramp);
        x_plain[r] = r_lib[r] / r_plain[r];
        x_fast[r] = r_lib[r] / r_fast[r];
        x_ramp[r] = r_ramp[r] / r_plain[r];
        x_batch[r] = r_batch[r] / r_lib[r];
        x_bramp[r] = r_bramp[r] / r_ramp[r];
        r_k1[r] = kernel_rate(&bcon, -1, dur / 4);
        for (int isa = 0; isa <= best; isa++) {
            r_kisa[isa][r] = kernel_rate(&bcon, isa, dur / 4);
            x_kisa[isa][r] = r_kisa[isa][r] / r_k1[r];
        }
    }
    const double amp = 0.5e-3;
    printf("forward RK4, %g model s a run, 4000 Hz x 25 steps, q_asym %.1f; "
           "median of %d rounds\n", dur, qa, ROUNDS);
    printf("%-40s %10s %12s %8s\n", "case", "Msteps/s", "reference", "ratio");
    printf("%-40s %10.2f %12s %8s\n", "reference loop, -O3 -march=native",
           median(r_plain, ROUNDS) / 1e6, "-", "-");
    printf("%-40s %10.2f %12s %8s\n", "reference loop, + -ffast-math",
           median(r_fast, ROUNDS) / 1e6, "-", "-");
    printf("%-40s %10.2f %12s %8.2fx\n", "library, asym, constant",
           median(r_lib, ROUNDS) / 1e6, "plain", median(x_plain, ROUNDS));
    printf("%-40s %10s %12s %8.2fx\n", "", "", "fast-math", median(x_fast, ROUNDS));
    printf("%-40s %10.2f %12s %8.2fx\n", "library, asym, Q/Ps ramps",
           median(r_ramp, ROUNDS) / 1e6, "plain (const)", median(x_ramp, ROUNDS));
    printf("%-40s %10.2f %12s %8.2fx\n", "batch of 8, constant (steps of all lanes)",
           median(r_batch, ROUNDS) / 1e6, "single run", median(x_batch, ROUNDS));
    printf("%-40s %10.2f %12s %8.2fx\n", "batch of 8, Q/Ps ramps",
           median(r_bramp, ROUNDS) / 1e6, "single ramp", median(x_bramp, ROUNDS));
    static const char *const isa_name[3] = {"portable (SSE2)", "AVX2", "AVX-512"};
    printf("integrators alone, 8 constant sets, %g model s each:\n", dur / 4);
    printf("%-40s %10.2f %12s %8s\n", "gls_rk4, one set after another",
           median(r_k1, ROUNDS) / 1e6, "-", "-");
    for (int isa = 0; isa <= best; isa++) {
        char label[64];
        snprintf(label, sizeof label, "batch integrator, %s build", isa_name[isa]);
        printf("%-40s %10.2f %12s %8.2fx\n", label, median(r_kisa[isa], ROUNDS) / 1e6,
               "gls_rk4", median(x_kisa[isa], ROUNDS));
    }
    printf("(gls_simulate_batch runs the %s build on this processor)\n",
           isa_name[best]);
    printf("largest gap difference library - reference (relative to 0.5 mm): "
           "plain %.2g, fast-math %.2g\n", dev_plain / amp, dev_fast / amp);
    free(gl);
    lib_case_free(&con);
    lib_case_free(&ramp);
    batch_case_free(&bcon);
    batch_case_free(&bramp);
    return 0;
}
