/* The similarity law and its build-time tables: against SPEC's oracles,
 * independent simulations at Q != 1 (also with unequal rest openings, the
 * gap's 2D table), and the closed-form inversion. */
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

/* The gap's steady state at constant (q, ps_pa) and rest openings a01,
 * a02, by direct simulation (1.5 s at 20 kHz, 2.5 us steps, second half):
 * f0 (Hz, the lower edge's mean crossings), the gap's peak (m) and open
 * quotient (above GLS_SIMILARITY_OQ_LEVEL of the peak). The start is
 * 0.5 mm open on the lower masses (divergent shapes are not self-excited
 * from near rest). Returns 1 if the folds oscillate (the lower edge swings
 * by more than 1 um), else 0. */
static int steady_gap(double q, double ps_pa, double a01_m2, double a02_m2,
                      double *f0, double *peak, double *oq)
{
    gls_model_params p = gls_model_params_standard();
    p.a01_m2 = a01_m2;
    p.a02_m2 = a02_m2;
    gls_schedule *s = NULL;
    gls_diag d;
    gls_schedule_alloc_ramp(&s, 1.0, q, q, ps_pa, ps_pa, 1.0, GLS_RAMP_LINEAR, &d);
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = 20000;
    o.steps_per_sample = 20;
    o.duration_s = 1.5;
    const double off = fmax(0.0, -0.5 * fmin(a01_m2, a02_m2) / p.l_m);
    o.y0[GLS_IDX(0, GLS_STATE_X1)] = o.y0[GLS_IDX(1, GLS_STATE_X1)] = 5e-4 + off;
    o.y0[GLS_IDX(0, GLS_STATE_X2)] = o.y0[GLS_IDX(1, GLS_STATE_X2)] = off;
    gls_simulate_output *out = NULL;
    gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
    double *gap = malloc(gls_simulate_samples(&o) * sizeof *gap);
    int oscillates = 0;
    *f0 = *peak = *oq = NAN;
    if (gap && gls_simulate(&p, s, &o, out, NULL, &d) == GLS_OK) {
        const size_t n = out->n, from = n / 2;
        for (size_t i = 0; i < n; i++)
            gap[i] = fmin(out->edge_m[0][i], out->edge2_m[0][i]);
        oscillates = tu_max(out->edge_m[0], from, n) - tu_min(out->edge_m[0], from, n) > 1e-6;
        *f0 = tu_crossing_f0(out->edge_m[0], from, n, o.fs_hz);
        *peak = tu_max(gap, from, n);
        *oq = open_fraction(gap, from, n);
    }
    free(gap);
    gls_simulate_output_free(out);
    gls_schedule_free(s);
    return oscillates;
}

/* The gap's tables at the standard rest opening against SPEC §1's figures
 * (f0 135.8 Hz, peak 0.679 mm, above 5 % of the peak 0.622 of the cycle),
 * the measurement of either observable, and the built-in accessors. */
static void gap_tables(void)
{
    CHECK(gls_similarity_builtin_obs(GLS_OBSERVABLE_LOWER) == gls_similarity_builtin() &&
              gls_similarity_rest_builtin_obs(GLS_OBSERVABLE_LOWER) ==
                  gls_similarity_rest_builtin() &&
              gls_similarity_builtin_obs(GLS_OBSERVABLE_GAP) != NULL &&
              gls_similarity_rest_builtin_obs(GLS_OBSERVABLE_GAP) != NULL &&
              gls_similarity_builtin_obs(7) == NULL &&
              gls_similarity_rest_builtin_obs(-1) == NULL,
          "built-in tables by observable (the old accessors are the lower edge's)");
    const double pa8 = 8.0 * GLS_PA_PER_CMH2O;
    gls_similarity *s = NULL;
    CHECK(gls_similarity_alloc(&s, gls_similarity_builtin_obs(GLS_OBSERVABLE_GAP)) ==
              GLS_OK, "the gap's pressure table makes an interpolator");
    if (s) {
        CHECK_REL(gls_similarity_f0_hz(s, pa8), 135.8, 0.002,
                  "gap pressure table: F(8 cm H2O) = SPEC's 135.8 Hz");
        CHECK_REL(gls_similarity_peak_m(s, pa8) * 1e3, 0.679, 0.005,
                  "gap pressure table: H(8 cm H2O) = SPEC's 0.679 mm");
        gls_similarity_free(s);
    }
    const double a0 = gls_model_params_standard().a01_m2;
    CHECK(gls_similarity_alloc_rest2(&s, GLS_OBSERVABLE_GAP, 1.6 * a0, 1.6 * a0) == GLS_OK,
          "the gap's rest tables make an interpolator");
    if (s) {
        gls_similarity_set_rest(s, a0);
        CHECK(fabs(gls_similarity_open_quotient(s, pa8) - 0.622) < 0.005,
              "gap rest table: open quotient at 8 cm H2O %.4f (SPEC 0.622)",
              gls_similarity_open_quotient(s, pa8));
        CHECK_REL(gls_similarity_peak_m(s, pa8) * 1e3, 0.679, 0.005,
                  "gap rest table: H(8 cm H2O) at the standard a0 (mm)");
        gls_similarity_set_rest(s, a0 * 1.000001);
        CHECK_REL(gls_similarity_peak_m(s, pa8) * 1e3, 0.679, 0.005,
                  "gap rest table: H(8 cm H2O) beside the standard a0 (mm)");
        gls_similarity_free(s);
    }
    const gls_model_params mp = gls_model_params_standard();
    double y[GLS_STATE_DIM] = {0}, y2[GLS_STATE_DIM] = {0}, y3[GLS_STATE_DIM] = {0};
    y[0] = y[GLS_IDX(1, GLS_STATE_X1)] = 1e-4;
    memcpy(y2, y, sizeof y);
    memcpy(y3, y, sizeof y);
    gls_similarity_point gap, lower, all[2];
    CHECK(gls_similarity_measure_point_obs(&mp, GLS_OBSERVABLE_GAP, pa8, 2.5e-6, 30.0, y,
                                           &gap) == GLS_OK &&
              gls_similarity_measure_point(&mp, pa8, 2.5e-6, 30.0, y2, &lower) == GLS_OK &&
              gls_similarity_measure_point_all(&mp, pa8, 2.5e-6, 30.0, y3, all) == GLS_OK,
          "steady states of the gap, the lower edge and both at 8 cm H2O");
    CHECK_REL(gap.peak_m * 1e3, 0.679, 0.005, "measured: the gap peaks at 0.679 mm");
    CHECK(fabs(gap.open_quotient - 0.622) < 0.005,
          "measured: the gap's open quotient %.4f (SPEC 0.622)", gap.open_quotient);
    CHECK_REL(lower.peak_m * 1e3, 0.723, 0.005, "measured: the lower edge peaks at 0.723 mm");
    CHECK(memcmp(&all[GLS_OBSERVABLE_LOWER], &lower, sizeof lower) == 0,
          "both at once: the lower edge's point is measure_point's, bit for bit");
    CHECK_REL(all[GLS_OBSERVABLE_GAP].peak_m, gap.peak_m, 1e-4,
              "both at once: the gap's peak as measured alone");
    CHECK(gls_similarity_measure_point_obs(&mp, 5, pa8, 1e-5, 1.0, y, &gap) == GLS_EINVAL &&
              gls_similarity_measure_point_tol(&mp, GLS_OBSERVABLE_GAP, pa8, 1e-5, 1.0, 0.0,
                                               y, &gap) == GLS_ERANGE,
          "an unknown observable or a tolerance <= 0 is refused");
}

/* mm^2 per cm H2O to m^2 per Pa. */
#define U_SI(u) ((u) * 1e-6 / GLS_PA_PER_CMH2O)

/* The gap's 2D table against direct simulations between its nodes, at a
 * tension and pressure off its sweep (Q = 1.3, Ps = 11 cm H2O; u_i =
 * a0i Q / Ps): convergent (a02 = a01 / 2), divergent (a02 = 2 a01),
 * pressed (u1 = -0.8) and beyond the diagonal's phonation threshold. */
static void rest2_against_model(const gls_similarity_rest2_table *t)
{
    const double q = 1.3, ps = 11.0 * GLS_PA_PER_CMH2O, p = ps / q;
    const double cases[][2] = {{0.45, 0.225}, {1.25, 0.63}, {-0.65, -0.325},
                               {0.35, 0.7},   {0.15, 0.3},  {-0.35, -0.7},
                               {-0.8, -0.65}, {-0.8, -0.45}, {0.65, 0.6},
                               {2.45, 2.05}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double u1 = cases[i][0], u2 = cases[i][1];
        gls_similarity_point k;
        const gls_status st = gls_similarity_rest2_eval(t, U_SI(u1), U_SI(u2), &k);
        double f0, peak, oq;
        const int osc = steady_gap(q, ps, U_SI(u1) * p, U_SI(u2) * p, &f0, &peak, &oq);
        CHECK(st == GLS_OK && osc, "u = (%g, %g) mm^2/cm H2O: in the table, and the "
              "model oscillates there", u1, u2);
        if (st != GLS_OK || !osc)
            continue;
        char what[128];
        snprintf(what, sizeof what, "u = (%g, %g): f0 = Q F2(u1, u2) (Hz)", u1, u2);
        CHECK_REL(f0, q * k.f0_hz, 0.003, what);
        snprintf(what, sizeof what, "u = (%g, %g): gap peak = (Ps / Q) K2 (mm)", u1, u2);
        CHECK_REL(peak * 1e3, p * k.peak_m * 1e3, 0.01, what);
        CHECK(fabs(oq - k.open_quotient) < 0.02, "u = (%g, %g): open quotient %.4f, "
              "table %.4f", u1, u2, oq, k.open_quotient);
    }
    /* Beyond the reach: a01 = 4, a02 = 8 mm^2 at 8 cm H2O is too divergent
     * to oscillate, even from the open start. */
    gls_similarity_point k;
    double f0, peak, oq;
    const int osc = steady_gap(1.0, 8.0 * GLS_PA_PER_CMH2O, 4e-6, 8e-6, &f0, &peak, &oq);
    CHECK(!osc && gls_similarity_rest2_eval(t, U_SI(0.5), U_SI(1.0), &k) == GLS_ERANGE,
          "a01 = 4, a02 = 8 mm^2 at 8 cm H2O: the model rests, the table says "
          "out of reach");
}

/* The 2D table's surface: continuous across the grid's lines, out of
 * reach said (with *out untouched), its diagonal the rest table's. */
static void rest2_surface(const gls_similarity_rest2_table *t)
{
    const double *x = t->u1_m2_per_pa, *y = t->u2_m2_per_pa;
    /* Nodes in the region (u = (0.3, 0.2), (-0.5, -0.4), (1.5, 1.2)). */
    const double nodes[][2] = {{0.3, 0.2}, {-0.5, -0.4}, {1.5, 1.2}};
    double worst = 0.0;
    for (size_t n = 0; n < 3; n++) {
        size_t i = 0, j = 0;
        while (i + 1 < t->n1 && x[i] < U_SI(nodes[n][0]) - 1e-15)
            i++;
        while (j + 1 < t->n2 && y[j] < U_SI(nodes[n][1]) - 1e-15)
            j++;
        const double e = 1e-9 * (x[i + 1] - x[i]), v = 0.37 * (y[j + 1] - y[j]);
        gls_similarity_point a, b, c, d;
        const int ok = gls_similarity_rest2_eval(t, x[i] - e, y[j] + v, &a) == GLS_OK &&
                       gls_similarity_rest2_eval(t, x[i] + e, y[j] + v, &b) == GLS_OK &&
                       gls_similarity_rest2_eval(t, x[i] + v, y[j] - e, &c) == GLS_OK &&
                       gls_similarity_rest2_eval(t, x[i] + v, y[j] + e, &d) == GLS_OK;
        CHECK(ok, "both sides of the grid lines through u = (%g, %g) are in reach",
              nodes[n][0], nodes[n][1]);
        if (ok)
            worst = fmax(worst, fmax(fabs(a.f0_hz / b.f0_hz - 1.0), fabs(c.f0_hz / d.f0_hz - 1.0)) +
                                    fmax(fabs(a.peak_m / b.peak_m - 1.0),
                                         fabs(c.peak_m / d.peak_m - 1.0)));
    }
    CHECK(worst < 1e-7, "the surface is continuous across grid lines (worst %.2g)", worst);
    gls_similarity_point k = {-1.0, -1.0, -1.0, -1.0};
    CHECK(gls_similarity_rest2_eval(t, 2.0 * x[t->n1 - 1], 0.0, &k) == GLS_ERANGE &&
              gls_similarity_rest2_eval(t, U_SI(0.5), U_SI(1.5), &k) == GLS_ERANGE &&
              k.f0_hz == -1.0 && k.peak_m == -1.0,
          "outside the grid and outside the region: out of reach, *out untouched");
    /* The diagonal (u1 = u2: 10 us steps) against the rest table (2.5 us). */
    gls_similarity *r = NULL;
    gls_similarity_alloc_rest(&r, gls_similarity_rest_builtin_obs(GLS_OBSERVABLE_GAP), NULL,
                              0.0, 0.0);
    double df = 0.0, dk = 0.0, doq = 0.0;
    size_t m = 0;
    for (size_t i = 0; r && i < t->n1; i++) {
        const double u = x[i];
        if (!(u >= U_SI(-0.8) && u <= U_SI(2.0)))
            continue;
        gls_similarity_point k2;
        if (gls_similarity_rest2_eval(t, u, u, &k2) != GLS_OK)
            continue;
        const double pp = 1000.0;
        gls_similarity_set_rest(r, u * pp);
        df = fmax(df, fabs(k2.f0_hz / gls_similarity_f0_hz(r, pp) - 1.0));
        dk = fmax(dk, fabs(k2.peak_m * pp / gls_similarity_peak_m(r, pp) - 1.0));
        doq = fmax(doq, fabs(k2.open_quotient - gls_similarity_open_quotient(r, pp)));
        m++;
    }
    CHECK(m >= 25 && df < 0.002 && dk < 0.005 && doq < 0.005,
          "the 2D table's diagonal (%zu nodes from u = -0.8 to 2) is the rest table's: "
          "f0 within %.2g, peak %.2g, open quotient %.2g", m, df, dk, doq);
    gls_similarity_free(r);
}

static void rest2_table(void)
{
    const gls_similarity_rest2_table *t = gls_similarity_rest2_builtin();
    CHECK(t && t->n1 >= 20 && t->n2 >= 20, "the gap's built-in 2D table (%zu x %zu)",
          t ? t->n1 : 0, t ? t->n2 : 0);
    if (!t)
        return;
    rest2_against_model(t);
    rest2_surface(t);
}

/* Whether the ray interpolator r and the rest interpolator s give the same
 * numbers, bit for bit, at pressure p_pa. */
static int same_numbers(const gls_similarity *r, const gls_similarity *s, double p_pa)
{
    double a[12], b[12];
    const gls_similarity *v[2] = {r, s};
    double *o[2] = {a, b};
    for (int k = 0; k < 2; k++) {
        double *w = o[k];
        w[0] = gls_similarity_f0_hz(v[k], p_pa);
        w[1] = gls_similarity_peak_m(v[k], p_pa);
        w[2] = gls_similarity_min_m(v[k], p_pa);
        w[3] = gls_similarity_open_quotient(v[k], p_pa);
        w[4] = gls_similarity_dlnh_dlnp(v[k], p_pa);
        w[5] = gls_similarity_p_min_pa(v[k]);
        w[6] = gls_similarity_p_max_pa(v[k]);
        w[7] = (double)gls_similarity_pressure_for_peak(v[k], 0.5e-3, &w[8]);
        gls_similarity_rest_reach(v[k], p_pa, &w[9], &w[10]);
        double q;
        w[11] = (double)gls_similarity_invert(v[k], 140.0, 0.6e-3, &q, &w[8]);
        w[11] += q;
    }
    return memcmp(a, b, sizeof a) == 0;
}

/* Along a ray with a01 == a02 every function gives what the rest
 * interpolator of that observable gives, and the API's refusals. */
static void ray_diagonal(void)
{
    const double a0_std = gls_model_params_standard().a01_m2;
    const int obs[2] = {GLS_OBSERVABLE_LOWER, GLS_OBSERVABLE_GAP};
    const double a0s[] = {a0_std, 2.5e-6, 10e-6, 0.0, -3e-6, -6e-6};
    const double ps[] = {2.5, 4.0, 8.0, 13.0, 30.0};
    for (int k = 0; k < 2; k++) {
        gls_similarity *r = NULL, *s = NULL;
        gls_similarity_alloc_rest(&s, gls_similarity_rest_builtin_obs(obs[k]),
                                  gls_similarity_builtin_obs(obs[k]), a0_std, a0_std);
        gls_similarity_alloc_rest2(&r, obs[k], a0_std, a0_std);
        CHECK(r && s, "%s: ray and rest interpolators", gls_observable_name(obs[k]));
        if (!r || !s) {
            gls_similarity_free(r);
            gls_similarity_free(s);
            continue;
        }
        int same = 1;
        for (size_t i = 0; i < sizeof a0s / sizeof a0s[0]; i++) {
            gls_similarity_set_rest2(r, a0s[i], a0s[i]);
            gls_similarity_set_rest(s, a0s[i]);
            for (size_t j = 0; j < sizeof ps / sizeof ps[0]; j++)
                same &= same_numbers(r, s, ps[j] * GLS_PA_PER_CMH2O);
        }
        CHECK(same, "%s: a01 == a02 gives the rest interpolator's numbers, bit for bit",
              gls_observable_name(obs[k]));
        double a1, a2;
        gls_similarity_set_rest2(r, 4e-6, 8e-6);
        gls_similarity_rest2_get(r, &a1, &a2);
        CHECK(obs[k] == GLS_OBSERVABLE_GAP ? a1 == 4e-6 && a2 == 8e-6
                                           : a1 == -6e-6 && a2 == -6e-6,
              "%s: set_rest2(4, 8 mm^2) %s", gls_observable_name(obs[k]),
              obs[k] == GLS_OBSERVABLE_GAP ? "is taken" : "leaves the lower edge's ray");
        gls_similarity_set_rest(r, 3e-6);
        gls_similarity_rest2_get(r, &a1, &a2);
        CHECK(a1 == 3e-6 && a2 == 3e-6 && gls_similarity_rest_m2(r) == 3e-6,
              "%s: set_rest sets a01 = a02", gls_observable_name(obs[k]));
        gls_similarity_free(r);
        gls_similarity_free(s);
    }
    gls_similarity *r = NULL;
    CHECK(gls_similarity_alloc_rest2(&r, GLS_OBSERVABLE_LOWER, 4e-6, 8e-6) == GLS_EINVAL &&
              !r && gls_similarity_alloc_rest2(&r, 9, 4e-6, 4e-6) == GLS_EINVAL && !r,
          "no ray of unequal openings for the lower edge, none for an unknown observable");
    gls_similarity_alloc(&r, gls_similarity_builtin());
    double a1 = 0.0, a2 = 0.0, lo = 0.0, hi = 0.0;
    if (r) {
        gls_similarity_rest2_get(r, &a1, &a2);
        gls_similarity_rest2_a01_reach(r, 800.0, 2e-6, &lo, &hi);
    }
    CHECK(isnan(a1) && isnan(a2) && isnan(lo) && isnan(hi),
          "a pressure table has no rest openings and no 2D reach");
    gls_similarity_free(r);
}

/* A ray of unequal openings against direct simulations: f0 = Q F(Ps/Q),
 * peak = H(Ps/Q) with F, H read from the 2D table along (a01, a02) / p;
 * and back in closed form. */
static void ray_against_model(gls_similarity *r)
{
    const double q = 1.2, ps = 10.0 * GLS_PA_PER_CMH2O;
    const double cases[][2] = {{3.0, 6.0}, {8.0, 4.0}, {-3.0, -1.5}, {2.0, -1.0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double a01 = cases[i][0] * 1e-6, a02 = cases[i][1] * 1e-6;
        gls_similarity_set_rest2(r, a01, a02);
        double f0, peak, oq;
        const int osc = steady_gap(q, ps, a01, a02, &f0, &peak, &oq);
        const double p = ps / q;
        gls_similarity_point k;
        const int same = gls_similarity_rest2_eval(gls_similarity_rest2_builtin(), a01 / p,
                                                   a02 / p, &k) == GLS_OK &&
                         k.f0_hz == gls_similarity_f0_hz(r, p) &&
                         fabs(p * k.peak_m / gls_similarity_peak_m(r, p) - 1.0) < 1e-14;
        CHECK(osc && same && p > gls_similarity_p_min_pa(r),
              "a01 %g, a02 %g mm^2: oscillates, in reach, F and H from the 2D table",
              cases[i][0], cases[i][1]);
        if (!osc)
            continue;
        char what[128];
        snprintf(what, sizeof what, "a01 %g, a02 %g mm^2: f0 = Q F(Ps/Q) (Hz)",
                 cases[i][0], cases[i][1]);
        CHECK_REL(f0, q * gls_similarity_f0_hz(r, p), 0.003, what);
        snprintf(what, sizeof what, "a01 %g, a02 %g mm^2: peak = H(Ps/Q) (mm)",
                 cases[i][0], cases[i][1]);
        CHECK_REL(peak * 1e3, gls_similarity_peak_m(r, p) * 1e3, 0.01, what);
        CHECK(fabs(oq - gls_similarity_open_quotient(r, p)) < 0.02,
              "a01 %g, a02 %g mm^2: open quotient %.4f, ray %.4f", cases[i][0],
              cases[i][1], oq, gls_similarity_open_quotient(r, p));
        double qe = NAN, pse = NAN;
        CHECK(gls_similarity_invert(r, f0, peak, &qe, &pse) == GLS_OK &&
                  fabs(qe / q - 1.0) < 0.003 && fabs(pse / ps - 1.0) < 0.015,
              "a01 %g, a02 %g mm^2: closed-form Q %.4f (%.4f), Ps %.3f (%.3f) cm H2O",
              cases[i][0], cases[i][1], qe, q, pse / GLS_PA_PER_CMH2O,
              ps / GLS_PA_PER_CMH2O);
    }
}

/* Along a ray: the slope of H, H^-1 and the reaches, against the table
 * they are read from. */
static void ray_reach(gls_similarity *r)
{
    const gls_similarity_rest2_table *t = gls_similarity_rest2_builtin();
    gls_similarity_set_rest2(r, 3e-6, 6e-6);
    const double p9 = 9.0 * GLS_PA_PER_CMH2O;
    const double fd = (log(gls_similarity_peak_m(r, p9 * 1.001)) -
                       log(gls_similarity_peak_m(r, p9 / 1.001))) / (2.0 * log(1.001));
    CHECK_REL(gls_similarity_dlnh_dlnp(r, p9), fd, 0.01, "ray: d ln H / d ln p at 9 cm H2O");
    double p = 0.0;
    const double h = gls_similarity_peak_m(r, 12.0 * GLS_PA_PER_CMH2O);
    CHECK(gls_similarity_pressure_for_peak(r, h, &p) == GLS_OK &&
              fabs(p / (12.0 * GLS_PA_PER_CMH2O) - 1.0) < 1e-6,
          "ray: H^-1(H(12 cm H2O)) = %.6f cm H2O", p / GLS_PA_PER_CMH2O);
    /* The ray leaves the region at its lowest pressure: a02 = 2 a01 stops
     * oscillating for u1 above about 0.4 mm^2 per cm H2O. */
    const double pl = gls_similarity_p_min_pa(r);
    gls_similarity_point k;
    CHECK(gls_similarity_rest2_eval(t, 3e-6 / (pl * 1.001), 6e-6 / (pl * 1.001), &k) ==
                  GLS_OK &&
              gls_similarity_rest2_eval(t, 3e-6 / (pl * 0.999), 6e-6 / (pl * 0.999), &k) ==
                  GLS_ERANGE &&
              pl > 6.0 * GLS_PA_PER_CMH2O && isfinite(gls_similarity_f0_hz(r, 0.5 * pl)),
          "ray (3, 6 mm^2): reach from %.2f cm H2O, where the table's region ends "
          "(clamped below)", pl / GLS_PA_PER_CMH2O);
    /* a01 at a fixed a02: from the most pressed lower mass that oscillates
     * to the most open. */
    const double p8 = 8.0 * GLS_PA_PER_CMH2O, e = U_SI(1e-3);
    double lo, hi;
    gls_similarity_set_rest2(r, 4e-6, 2e-6);
    gls_similarity_rest2_a01_reach(r, p8, 2e-6, &lo, &hi);
    CHECK(lo < 0.0 && hi > 4e-6 &&
              gls_similarity_rest2_eval(t, lo / p8 + e, 2e-6 / p8, &k) == GLS_OK &&
              gls_similarity_rest2_eval(t, lo / p8 - e, 2e-6 / p8, &k) == GLS_ERANGE &&
              gls_similarity_rest2_eval(t, hi / p8 - e, 2e-6 / p8, &k) == GLS_OK &&
              gls_similarity_rest2_eval(t, hi / p8 + e, 2e-6 / p8, &k) == GLS_ERANGE,
          "a02 = 2 mm^2 at 8 cm H2O: a01 reaches from %.2f to %.2f mm^2", lo * 1e6,
          hi * 1e6);
    /* Both shifted together (a02 - a01 kept): the mean opening's range. */
    gls_similarity_rest_reach(r, p8, &lo, &hi);
    const double d = 1e-6; /* half of a02 - a01 = -2 mm^2 */
    CHECK(lo < 3e-6 && hi > 3e-6 &&
              gls_similarity_rest2_eval(t, (lo + d) / p8 + e, (lo - d) / p8 + e, &k) == GLS_OK &&
              gls_similarity_rest2_eval(t, (lo + d) / p8 - e, (lo - d) / p8 - e, &k) == GLS_ERANGE &&
              gls_similarity_rest2_eval(t, (hi + d) / p8 - e, (hi - d) / p8 - e, &k) == GLS_OK &&
              gls_similarity_rest2_eval(t, (hi + d) / p8 + e, (hi - d) / p8 + e, &k) == GLS_ERANGE,
          "a01 = 4, a02 = 2 mm^2 at 8 cm H2O: the mean opening reaches from %.2f to "
          "%.2f mm^2", lo * 1e6, hi * 1e6);
}

static void ray_law(void)
{
    ray_diagonal();
    gls_similarity *r = NULL;
    CHECK(gls_similarity_alloc_rest2(&r, GLS_OBSERVABLE_GAP, 3e-6, 6e-6) == GLS_OK,
          "a ray of unequal openings for the gap");
    if (!r)
        return;
    ray_against_model(r);
    ray_reach(r);
    gls_similarity_free(r);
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
    gap_tables();
    rest2_table();
    ray_law();
    return tu_finish();
}
