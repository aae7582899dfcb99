/* Inversion speed: a 1000-frame recording (270 ms at 3704 Hz), fast and
 * paper methods side by side, the fast method on both sides (q_asym 0.9),
 * both sides with a rest opening that is fitted (a01 = a02 = 2.5 mm^2),
 * each as the fit alone and with its uncertainty ensemble (the rest
 * shape's refits and the noise refits, as glissando invert runs it), and
 * the fast method on 0.27, 2.7 and 27 s
 * (the cost should grow linearly). One core; prints figures. An argument
 * runs only the cases whose label contains it (`bench_invert fast`). */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "glissando/invert_traj.h"
#include "glissando/camera.h"
#include "glissando/simulate.h"
#include "testutil.h"

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Cases whose label does not contain this (argv[1]; NULL: all) are skipped. */
static const char *only;

/* A glide; with right non-NULL both sides (q_asym 0.9, no noise beyond
 * 0.01 um), the right side into *right (freed with the left). */
/* The recordings' rest opening (m^2, both sides together). */
static double rest_a0_m2 = 5e-6;

static double *record_sides(double fs, double dur, size_t *n, double **right)
{
    gls_schedule *s = NULL;
    gls_diag d;
    /* A glide that repeats every 0.27 s, so long recordings stay in range. */
    const size_t knots = (size_t)(dur / 0.027) + 2;
    double *t = malloc(knots * 3 * sizeof *t), *q = t + knots, *ps = t + 2 * knots;
    for (size_t k = 0; k < knots; k++) {
        t[k] = 0.027 * (double)k;
        const double u = 0.5 - 0.5 * cos(2 * M_PI * t[k] / 0.54);
        q[k] = 1.0 + u;
        ps[k] = (8.0 + 7.0 * u) * GLS_PA_PER_CMH2O;
    }
    double *qa = malloc(knots * sizeof *qa);
    for (size_t k = 0; k < knots; k++)
        qa[k] = right ? 0.9 : 1.0;
    gls_schedule_alloc_knots(&s, knots, t, q, ps, qa, &d);
    free(qa);
    double *x = NULL;
    if (!right) {
        x = tu_record(s, fs, dur, 0.01, 0.02, 1, n);
    } else {
        gls_model_params p = gls_model_params_standard();
        p.a01_m2 = p.a02_m2 = rest_a0_m2;
        gls_simulate_options so = gls_simulate_default_options();
        so.fs_hz = fs;
        so.duration_s = dur;
        so.warmup_s = 0.2;
        gls_simulate_output *out = NULL;
        if (gls_simulate_output_alloc(&out, gls_simulate_samples(&so)) != GLS_OK ||
            gls_simulate(&p, s, &so, out, NULL, &d) != GLS_OK) {
            gls_simulate_output_free(out);
            out = NULL;
        }
        x = out ? malloc(2 * out->n * sizeof *x) : NULL;
        if (x) {
            *n = out->n;
            *right = x + out->n;
            const int obs = gls_invert_default_options().observable;
            gls_simulate_observed(out, obs, 0, x);
            gls_simulate_observed(out, obs, 1, *right);
            gls_camera_apply(x, out->n, 1e-5, 2e-5, 1);
            gls_camera_apply(*right, out->n, 1e-5, 2e-5, 2);
        }
        gls_simulate_output_free(out);
    }
    gls_schedule_free(s);
    free(t);
    return x;
}

static double *record(double fs, double dur, size_t *n)
{
    return record_sides(fs, dur, n, NULL);
}

static void run_sides(const char *label, double dur,
                      const gls_invert_method_type *method, int both, int ensemble)
{
    if (only && !strstr(label, only))
        return;
    const double fs = 3704.0;
    size_t n = 0;
    double *right = NULL;
    double *x = both ? record_sides(fs, dur, &n, &right) : record(fs, dur, &n);
    gls_diag d;
    gls_signal_options sp = gls_signal_default_options();
    sp.hop_s = 0.0; /* the method's frames */
    gls_invert_options o = gls_invert_default_options();
    o.method = method;
    /* The fit alone, or with its uncertainty ensemble (the rest shape's
     * refits and the noise refits, as glissando invert runs it). */
    o.ps_scale.rest_ensemble = ensemble;
    if (!ensemble)
        o.ps_scale.noise_refits = 0;

    const double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    gls_invert_result *r = NULL;
    gls_invert_signal(fs, n, x, right, &o, &sp, &r, NULL, &d);
    const double wall = clock_s(CLOCK_MONOTONIC) - t0;
    const double cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (r)
        printf("%-22s %8.2f %8zu %10.1f %8.1f %12.2f %6lu %8.4f %s\n", label, dur, n,
               1e3 * wall, 1e3 * cpu, 1e3 * wall / dur, r->simulations, r->correlation,
               r->converged ? "yes" : "no");
    if (r && !r->converged)
        fprintf(stderr, "  %s: %s\n", label, r->status);
    if (r && r->fit_kind == GLS_FIT_KIND_STATIONARY)
        fprintf(stderr, "  %s: %s\n", label, r->fit_kind_text);
    if (!r)
        printf("%-22s failed: %s\n", label, d.message);
    gls_invert_result_free(r);
    free(x);
}

static void run(const char *label, double dur, const gls_invert_method_type *method)
{
    run_sides(label, dur, method, 0, 0);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off(); /* the library checks GSL's returns */
    only = argc > 1 ? argv[1] : NULL;
    /* cpu ms: the process's CPU time (one thread), which other work on the
     * machine does not inflate as it does the wall time. */
    printf("%-22s %8s %8s %10s %8s %12s %6s %8s %s\n", "case", "rec s", "samples",
           "wall ms", "cpu ms", "ms per rec s", "sims", "corr", "converged");
    run("fast, 1000 frames", 0.27, gls_invert_method_fast);
    run_sides("fast, 1000, ensemble", 0.27, gls_invert_method_fast, 0, 1);
    run_sides("fast, both sides, 1000", 0.27, gls_invert_method_fast, 1, 0);
    run_sides("both sides, ensemble", 0.27, gls_invert_method_fast, 1, 1);
    rest_a0_m2 = 2.5e-6;
    run_sides("both, a0 2.5, ensemble", 0.27, gls_invert_method_fast, 1, 1);
    run_sides("both, a0 2.5, fit alone", 0.27, gls_invert_method_fast, 1, 0);
    rest_a0_m2 = 5e-6;
    run("paper, 1000 frames", 0.27, gls_invert_method_paper);
    run("fast", 2.7, gls_invert_method_fast);
    run("fast", 27.0, gls_invert_method_fast);
    return 0;
}
