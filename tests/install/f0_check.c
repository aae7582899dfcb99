/* A program outside the tree, built against the installed library through
 * pkg-config (tests/test_install.sh): simulates the standard parameter set
 * (Q = 1, Ps = 8 cm H2O, as `glissando simulate --duration 0.5 --fs
 * 20000` does: 0.2 s warm-up, linear ramp, hard step) and prints the mean
 * f0 (Hz) of the voiced analysis frames of the left edge, as the test
 * computes it from `glissando analyze`'s frames. Only public headers. */
#include <math.h>
#include <stdio.h>

#include <glissando/glissando.h>

static int fail(const char *what, gls_status st, const gls_diag *d)
{
    fprintf(stderr, "f0_check: %s: %s (%s)\n", what, gls_strerror(st),
            d->message);
    return 1;
}

int main(void)
{
    gls_diag d;
    gls_diag_clear(&d);
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = 20000.0;
    o.duration_s = 0.5;
    o.warmup_s = 0.2;
    gls_schedule *s = NULL;
    gls_status st = gls_schedule_alloc_ramp(&s, o.duration_s, 1.0, 1.0,
                                            8.0 * GLS_PA_PER_CMH2O,
                                            8.0 * GLS_PA_PER_CMH2O, 1.0,
                                            GLS_RAMP_LINEAR, &d);
    if (st != GLS_OK)
        return fail("schedule", st, &d);
    gls_simulate_output *out = NULL;
    st = gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
    if (st != GLS_OK)
        return fail("output", st, &d);
    const gls_model_params p = gls_model_params_standard();
    st = gls_simulate(&p, s, &o, out, NULL, &d);
    if (st != GLS_OK)
        return fail("simulate", st, &d);
    gls_signal_workspace *w = NULL;
    st = gls_signal_alloc(&w, out->fs_hz, out->n, NULL, &d);
    if (st != GLS_OK)
        return fail("signal", st, &d);
    gls_signal_track *t = NULL;
    st = gls_signal_track_alloc(&t, gls_signal_frames(w, out->n));
    if (st == GLS_OK)
        st = gls_signal_analyze(w, out->edge_m[GLS_SIDE_LEFT], out->n, t,
                                NULL, &d);
    if (st != GLS_OK)
        return fail("analyze", st, &d);
    double sum = 0.0;
    size_t n = 0;
    for (size_t k = 0; k < t->n; k++) {
        if (isfinite(t->f0_hz[k])) {
            sum += t->f0_hz[k];
            n++;
        }
    }
    if (n == 0) {
        fprintf(stderr, "f0_check: no voiced frame\n");
        return 1;
    }
    printf("%.6f\n", sum / (double)n);
    gls_signal_track_free(t);
    gls_signal_free(w);
    gls_simulate_output_free(out);
    gls_schedule_free(s);
    return 0;
}
