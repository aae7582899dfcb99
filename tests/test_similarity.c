/* The similarity law and its build-time table: against SPEC's oracles, an
 * independent simulation at Q != 1, and the closed-form inversion. */
#include <string.h>

#include "glissando/similarity.h"
#include "glissando/simulate.h"
#include "testutil.h"

/* Steady f0 (Hz, by mean crossings) and peak of xi (m) of constant (q, ps)
 * from a 1 s run at 20 kHz output with 2.5 us steps, second half. */
static void steady_rest(double q, double ps_pa, double a0_m2, double *f0,
                        double *peak, double *oq);

static void steady(double q, double ps_pa, double *f0, double *peak)
{
    steady_rest(q, ps_pa, gls_model_params_standard().a01_m2, f0, peak, NULL);
}

/* The open quotient of xi over samples from..n: the fraction above
 * GLS_SIMILARITY_OQ_LEVEL of the peak, counted directly. */
static double open_fraction(const double *x, size_t from, size_t n)
{
    const double thr = GLS_SIMILARITY_OQ_LEVEL * tu_max(x, from, n);
    size_t open = 0;
    for (size_t i = from; i < n; i++)
        open += x[i] > thr;
    return (double)open / (double)(n - from);
}

/* As steady, at rest opening a0 (a01 = a02), with the open quotient. */
static void steady_rest(double q, double ps_pa, double a0_m2, double *f0,
                        double *peak, double *oq)
{
    gls_model_params p = gls_model_params_standard();
    p.a01_m2 = p.a02_m2 = a0_m2;
    gls_schedule *s = NULL;
    gls_diag d;
    gls_schedule_alloc_ramp(&s, 1.0, q, q, ps_pa, ps_pa, 1.0, GLS_RAMP_LINEAR, &d);
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = 20000;
    o.steps_per_sample = 20;
    o.duration_s = 1.0;
    /* Start 0.1 mm open: pressed folds (a0 < 0) need the air to flow. */
    o.y0[GLS_IDX(0, GLS_STATE_X1)] = o.y0[GLS_IDX(1, GLS_STATE_X1)] =
        1e-4 + fmax(0.0, -0.5 * a0_m2 / p.l_m);
    gls_simulate_output *out = NULL;
    gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
    *f0 = *peak = NAN;
    if (gls_simulate(&p, s, &o, out, NULL, &d) == GLS_OK) {
        *f0 = tu_crossing_f0(out->edge_m[0], out->n / 2, out->n, o.fs_hz);
        *peak = tu_max(out->edge_m[0], out->n / 2, out->n);
        if (oq)
            *oq = open_fraction(out->edge_m[0], out->n / 2, out->n);
    }
    gls_simulate_output_free(out);
    gls_schedule_free(s);
}

/* The rest table (u = a0 Q / Ps) against direct simulations at rest
 * openings, tensions and pressures off its sweep (which ran at Q = 1,
 * Ps = 8 cm H2O): the law's homogeneity and the table together. */
static void rest_law(void)
{
    gls_similarity *s = NULL;
    const double a0_std = gls_model_params_standard().a01_m2;
    CHECK(gls_similarity_alloc_rest(&s, gls_similarity_rest_builtin(), NULL, 0.0, a0_std) == GLS_OK,
          "rest table makes an interpolator");
    if (!s)
        return;
    const double pa8 = 8.0 * GLS_PA_PER_CMH2O;
    CHECK_REL(gls_similarity_f0_hz(s, pa8), 135.8, 0.003,
              "rest table at the standard a0: F(8 cm H2O) = SPEC's 135.8 Hz");
    CHECK_REL(gls_similarity_peak_m(s, pa8) * 1e3, 0.723, 0.02,
              "rest table at the standard a0: H(8 cm H2O) = SPEC's 0.723 mm");
    /* {Q, Ps cm H2O, a0 mm^2}: half and twice the standard, closed,
     * pressed, and wide open at a high tension. */
    const double cases[][3] = {{1.0, 8.0, 2.5}, {1.6, 11.0, 10.0}, {1.3, 9.0, 0.0},
                               {0.8, 12.0, -3.0}, {2.2, 30.0, 12.0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double q = cases[i][0], ps = cases[i][1] * GLS_PA_PER_CMH2O,
                     a0 = cases[i][2] * 1e-6;
        double f0 = NAN, peak = NAN, oq = NAN;
        steady_rest(q, ps, a0, &f0, &peak, &oq);
        gls_similarity_set_rest(s, a0);
        const double p = ps / q;
        char what[128];
        snprintf(what, sizeof what, "a0 %g mm^2, Q %g, Ps %g: f0 = Q F(a0 Q / Ps)",
                 cases[i][2], q, cases[i][1]);
        CHECK_REL(f0, q * gls_similarity_f0_hz(s, p), 0.002, what);
        snprintf(what, sizeof what, "a0 %g mm^2: peak = (Ps / Q) K(a0 Q / Ps) (mm)",
                 cases[i][2]);
        CHECK_REL(peak * 1e3, gls_similarity_peak_m(s, p) * 1e3, 0.005, what);
        const double oq_t = gls_similarity_open_quotient(s, p);
        CHECK(fabs(oq - oq_t) < 0.01, "a0 %g mm^2: open quotient %.4f, table %.4f",
              cases[i][2], oq, oq_t);
        /* Closed form back, at the known rest opening. */
        double qe = NAN, pse = NAN;
        CHECK(gls_similarity_invert(s, f0, peak, &qe, &pse) == GLS_OK &&
                  fabs(qe / q - 1.0) < 0.003 && fabs(pse / ps - 1.0) < 0.01,
              "a0 %g mm^2: closed-form Q %.4f (%.4f), Ps %.3f (%.3f) cm H2O",
              cases[i][2], qe, q, pse / GLS_PA_PER_CMH2O, cases[i][1]);
    }
    /* The reach: pressed folds stop (Theta(a1) cuts the driving pressure
     * while they touch) below some u < 0; the model needs a0 below the
     * phonation threshold's; both ends are where the table ends. */
    double lo, hi;
    gls_similarity_rest_reach(s, pa8, &lo, &hi);
    CHECK(lo < -2e-6 && hi > 10e-6, "at 8 cm H2O the rest table reaches a0 from "
          "%.2f to %.2f mm^2", lo * 1e6, hi * 1e6);
    gls_similarity_free(s);
}

int main(void)
{
    const gls_similarity_table *t = gls_similarity_builtin();
    gls_similarity *s = NULL;
    CHECK(t->n >= 50 && gls_similarity_alloc(&s, t) == GLS_OK,
          "built-in table (%zu points) makes an interpolator", t->n);
    if (!s)
        return tu_finish();
    const double pa8 = 8.0 * GLS_PA_PER_CMH2O;
    CHECK_REL(gls_similarity_f0_hz(s, pa8), 135.8, 0.003,
              "F(8 cm H2O) = SPEC's 135.8 Hz");
    CHECK_REL(gls_similarity_peak_m(s, pa8) * 1e3, 0.723, 0.02,
              "H(8 cm H2O) = SPEC's 0.723 mm");
    CHECK(t->p_pa[0] < 2.5 * GLS_PA_PER_CMH2O && t->p_pa[0] > 2.33 * GLS_PA_PER_CMH2O,
          "table starts just above the phonation threshold (%.3f cm H2O)",
          t->p_pa[0] / GLS_PA_PER_CMH2O);
    int monotone = 1;
    for (size_t i = 1; i < t->n; i++)
        monotone &= t->peak_m[i] > t->peak_m[i - 1];
    CHECK(monotone, "H(p) increases with p, so H^-1 exists");

    /* The law itself, against independent runs at Q != 1 with pressures
     * between the table's points. */
    const double cases[][2] = {{2.3, 5.3}, {0.7, 12.7}, {3.6, 3.1}};
    for (size_t i = 0; i < 3; i++) {
        const double q = cases[i][0], p = cases[i][1] * GLS_PA_PER_CMH2O;
        double f0, peak;
        steady(q, q * p, &f0, &peak);
        char what[96];
        snprintf(what, sizeof what, "f0(Q = %g, Ps = Q x %g) = Q F(p) (Hz)", q,
                 cases[i][1]);
        CHECK_REL(f0, q * gls_similarity_f0_hz(s, p), 0.001, what);
        snprintf(what, sizeof what, "peak at Q = %g = H(%g) (mm)", q, cases[i][1]);
        CHECK_REL(peak * 1e3, gls_similarity_peak_m(s, p) * 1e3, 0.005, what);
        /* Closed form back from the measurement. */
        double qe, pse;
        CHECK(gls_similarity_invert(s, f0, peak, &qe, &pse) == GLS_OK,
              "closed-form inversion of case %zu", i);
        CHECK_REL(qe, q, 0.002, "closed-form Q");
        CHECK_REL(pse, q * p, 0.01, "closed-form Ps");
    }

    /* Sensitivity d ln H / d ln p against a difference of H. */
    const double p6 = 6.0 * GLS_PA_PER_CMH2O;
    const double fd = (log(gls_similarity_peak_m(s, p6 * 1.001)) -
                       log(gls_similarity_peak_m(s, p6 / 1.001))) /
                      (2.0 * log(1.001));
    CHECK_REL(gls_similarity_dlnh_dlnp(s, p6), fd, 0.01, "d ln H / d ln p at 6 cm H2O");

    /* Out of reach is said, with the nearest end. */
    double p = 0.0;
    CHECK(gls_similarity_pressure_for_peak(s, 0.1e-3, &p) == GLS_ERANGE &&
              p == t->p_pa[0], "a peak below the rest distance is out of reach");
    CHECK(gls_similarity_pressure_for_peak(s, 50e-3, &p) == GLS_ERANGE &&
              p == t->p_pa[t->n - 1], "a 50 mm peak is out of reach");

    /* A measurement below threshold says so. */
    {
        const gls_model_params mp = gls_model_params_standard();
        double y[GLS_STATE_DIM] = {0}, f0, pk, lo;
        y[0] = y[GLS_IDX(1, GLS_STATE_X1)] = 1e-4;
        CHECK(gls_similarity_measure(&mp, 2.0 * GLS_PA_PER_CMH2O, 1e-5, 5.0, y,
                                     &f0, &pk, &lo) == GLS_ENODATA,
              "below threshold (2 cm H2O) no steady oscillation is found");
    }
    gls_similarity_free(s);
    rest_law();
    return tu_finish();
}
