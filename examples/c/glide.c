/* A first program on the installed library: simulates a pitch raise of
 * the two-mass model (Q from 1 to 2 over half a second at a subglottal
 * pressure of 8 cm H2O, a 20 kHz camera) and prints the f0 the analysis
 * finds at its start and at its end. Build it, after `cmake --install`,
 * with
 *
 *     cc glide.c $(pkg-config --cflags --libs glissando) -o glide
 *
 * (and, if the library went to a folder that the dynamic linker does not
 * search, add -Wl,-rpath,$(pkg-config --variable=libdir glissando)).
 * Only the public headers; every call says what went wrong in gls_diag. */
#include <math.h>
#include <stdio.h>

#include <glissando/glissando.h>

static int fail(const char *what, gls_status st, const gls_diag *d)
{
    fprintf(stderr, "glide: %s: %s (%s)\n", what, gls_strerror(st),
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
    o.warmup_s = 0.1;
    const double ps_pa = 8.0 * GLS_PA_PER_CMH2O;
    gls_schedule *s = NULL;
    gls_status st = gls_schedule_alloc_ramp(&s, o.duration_s, 1.0, 2.0, ps_pa,
                                            ps_pa, 1.0, GLS_RAMP_LINEAR, &d);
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
        return fail("analysis", st, &d);
    gls_signal_track *t = NULL;
    st = gls_signal_track_alloc(&t, gls_signal_frames(w, out->n));
    if (st == GLS_OK)
        st = gls_signal_analyze(w, out->edge_m[GLS_SIDE_LEFT], out->n, t,
                                NULL, &d);
    if (st != GLS_OK)
        return fail("analysis", st, &d);
    /* The first and the last voiced frame (f0 is NaN where unvoiced). */
    size_t first = t->n, last = t->n;
    for (size_t k = 0; k < t->n; k++) {
        if (isfinite(t->f0_hz[k])) {
            if (first == t->n)
                first = k;
            last = k;
        }
    }
    if (first == t->n) {
        fprintf(stderr, "glide: no voiced frame\n");
        return 1;
    }
    printf("Q 1 -> 2 at Ps 8 cm H2O: f0 %.1f Hz at %.3f s, %.1f Hz at "
           "%.3f s\n", t->f0_hz[first], t->t_s[first], t->f0_hz[last],
           t->t_s[last]);
    gls_signal_track_free(t);
    gls_signal_free(w);
    gls_simulate_output_free(out);
    gls_schedule_free(s);
    return 0;
}
