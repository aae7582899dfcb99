/* The two-mass model against SPEC §1's oracles (independent integrations)
 * for both observables, the similarity law (also with unequal rest
 * openings), the phonation threshold and left/right symmetry. */
#include <string.h>

#include "glissando/simulate.h"
#include "testutil.h"

/* Simulates constant (q, ps_cmh2o, q_asym) for duration_s at fs_hz with
 * steps_per_sample; returns the output (caller frees). */
static gls_simulate_output *run(double q, double ps_cmh2o, double q_asym,
                           double duration_s, double fs_hz, unsigned sps,
                           gls_theta theta, const double *y0)
{
    const gls_model_params p = gls_model_params_standard();
    gls_schedule *s = NULL;
    gls_diag d;
    if (gls_schedule_alloc_ramp(&s, 1.0, q, q, ps_cmh2o * GLS_PA_PER_CMH2O,
                                ps_cmh2o * GLS_PA_PER_CMH2O, q_asym,
                                GLS_RAMP_LINEAR, &d) != GLS_OK)
        return NULL;
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = fs_hz;
    o.steps_per_sample = sps;
    o.duration_s = duration_s;
    o.theta = theta;
    if (y0)
        memcpy(o.y0, y0, sizeof o.y0);
    gls_simulate_output *out = NULL;
    if (gls_simulate_output_alloc(&out, gls_simulate_samples(&o)) != GLS_OK ||
        gls_simulate(&p, s, &o, out, NULL, &d) != GLS_OK) {
        printf("simulation failed: %s\n", d.message);
        gls_simulate_output_free(out);
        out = NULL;
    }
    gls_schedule_free(s);
    return out;
}

/* Simulates model p at constant (q, ps_pa) for duration_s at fs_hz with
 * steps_per_sample from state y0 (hard step); returns the output (caller
 * frees) or NULL. */
static gls_simulate_output *run_p(const gls_model_params *p, double q, double ps_pa,
                                  double duration_s, double fs_hz, unsigned sps,
                                  const double *y0)
{
    gls_schedule *s = NULL;
    gls_diag d;
    if (gls_schedule_alloc_ramp(&s, 1.0, q, q, ps_pa, ps_pa, 1.0, GLS_RAMP_LINEAR,
                                &d) != GLS_OK)
        return NULL;
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = fs_hz;
    o.steps_per_sample = sps;
    o.duration_s = duration_s;
    memcpy(o.y0, y0, sizeof o.y0);
    gls_simulate_output *out = NULL;
    if (gls_simulate_output_alloc(&out, gls_simulate_samples(&o)) != GLS_OK ||
        gls_simulate(p, s, &o, out, NULL, &d) != GLS_OK) {
        gls_simulate_output_free(out);
        out = NULL;
    }
    gls_schedule_free(s);
    return out;
}

/* The left side's gap (SPEC §1, "Observable") of sample i: the narrower
 * of the two masses' openings. */
static double gap_at(const gls_simulate_output *o, size_t i)
{
    return fmin(o->edge_m[0][i], o->edge2_m[0][i]);
}

/* Over samples from..n of o: the gap's peak, the fraction of samples with
 * the gap above level times its peak, and with the lower edge above level
 * times its peak (level 0: open at all). */
static void gap_stats(const gls_simulate_output *o, size_t from, double level,
                      double *peak, double *open_gap, double *open_lower)
{
    double pk = 0.0;
    for (size_t i = from; i < o->n; i++)
        pk = fmax(pk, gap_at(o, i));
    const double pk_lower = tu_max(o->edge_m[0], from, o->n);
    size_t ng = 0, nl = 0;
    for (size_t i = from; i < o->n; i++) {
        ng += gap_at(o, i) > level * pk;
        nl += o->edge_m[0][i] > level * pk_lower;
    }
    *peak = pk;
    *open_gap = (double)ng / (double)(o->n - from);
    *open_lower = (double)nl / (double)(o->n - from);
}

/* SPEC §1's figures for both observables at Q = 1, Ps = 8 cm H2O (hard
 * step, standard set), from a run with 2.5 us steps. */
static void observables_oracle(void)
{
    const gls_model_params p = gls_model_params_standard();
    double y0[GLS_STATE_DIM] = {0};
    y0[GLS_IDX(0, GLS_STATE_X1)] = y0[GLS_IDX(1, GLS_STATE_X1)] = 1e-4;
    gls_simulate_output *o = run_p(&p, 1.0, 8.0 * GLS_PA_PER_CMH2O, 1.0, 20000.0, 20, y0);
    CHECK(o != NULL, "observables run");
    if (!o)
        return;
    const size_t half = o->n / 2;
    double peak, open_gap, open_lower, oq_gap, oq_lower;
    gap_stats(o, half, 0.0, &peak, &open_gap, &open_lower);
    gap_stats(o, half, 0.05, &peak, &oq_gap, &oq_lower);
    CHECK_REL(tu_crossing_f0(o->edge_m[0], half, o->n, 20000.0), 135.8, 0.002,
              "SPEC: f0 at 8 cm H2O (Hz)");
    CHECK_REL(tu_max(o->edge_m[0], half, o->n) * 1e3, 0.723, 0.005,
              "SPEC: the lower edge peaks at 0.723 mm");
    CHECK(fabs(open_lower - 0.804) < 0.005, "SPEC: the lower edge is open %.4f of "
          "the cycle (0.804)", open_lower);
    CHECK_REL(peak * 1e3, 0.679, 0.005, "SPEC: the gap peaks at 0.679 mm");
    CHECK(fabs(open_gap - 0.662) < 0.005, "SPEC: the gap is open %.4f of the "
          "cycle (0.662)", open_gap);
    CHECK(fabs(oq_gap - 0.622) < 0.005, "SPEC: the gap is above 5 %% of its peak "
          "%.4f of the cycle (0.622)", oq_gap);
    gls_simulate_output_free(o);
}

/* Steady f0 (Hz, the lower edge's crossings), gap peak (m) and open
 * quotient (above 5 % of the peak) over the second half of o. */
static void steady_gap(const gls_simulate_output *o, double *f0, double *peak,
                       double *oq)
{
    double open_lower;
    gap_stats(o, o->n / 2, 0.05, peak, oq, &open_lower);
    *f0 = tu_crossing_f0(o->edge_m[0], o->n / 2, o->n, o->fs_hz);
}

/* The similarity law with unequal rest openings (SPEC §1): Q = 2, Ps = 16
 * cm H2O is Q = 1, Ps = 8 with time scaled by 2 (run at half the step, so
 * that RK4 sees the same equations in tau: equal to rounding), and the
 * equations are homogeneous of degree one in (x, a01, a02, Ps): all
 * doubled at Q = 1, every distance doubles and f0 stays. Divergent (a02 =
 * 2 a01) and pressed (a01 = -3, a02 = -1.5 mm^2) shapes; the divergent one
 * is not self-excited from near rest, so both start 0.5 mm open. */
static void unequal_law(void)
{
    const double cases[][2] = {{3.0, 6.0}, {-3.0, -1.5}};
    for (size_t c = 0; c < 2; c++) {
        gls_model_params p = gls_model_params_standard();
        p.a01_m2 = cases[c][0] * 1e-6;
        p.a02_m2 = cases[c][1] * 1e-6;
        const double off = fmax(0.0, -0.5 * fmin(p.a01_m2, p.a02_m2) / p.l_m);
        double y0[GLS_STATE_DIM] = {0};
        y0[GLS_IDX(0, GLS_STATE_X1)] = y0[GLS_IDX(1, GLS_STATE_X1)] = 5e-4 + off;
        y0[GLS_IDX(0, GLS_STATE_X2)] = y0[GLS_IDX(1, GLS_STATE_X2)] = off;
        const double ps = 8.0 * GLS_PA_PER_CMH2O;
        gls_simulate_output *a = run_p(&p, 1.0, ps, 1.0, 20000.0, 20, y0);
        gls_simulate_output *b = run_p(&p, 2.0, 2.0 * ps, 0.5, 40000.0, 20, y0);
        gls_model_params p2 = p;
        p2.a01_m2 *= 2.0;
        p2.a02_m2 *= 2.0;
        double y2[GLS_STATE_DIM];
        for (int i = 0; i < GLS_STATE_DIM; i++)
            y2[i] = 2.0 * y0[i];
        gls_simulate_output *h = run_p(&p2, 1.0, 2.0 * ps, 1.0, 20000.0, 20, y2);
        CHECK(a && b && h, "unequal openings: runs");
        if (a && b && h) {
            double fa, pa, oa, fb, pb, ob, fh, ph, oh;
            steady_gap(a, &fa, &pa, &oa);
            steady_gap(b, &fb, &pb, &ob);
            steady_gap(h, &fh, &ph, &oh);
            CHECK(fa > 100.0 && pa > 0.1e-3 && oa < 0.9, "a01 %g, a02 %g mm^2: the "
                  "folds oscillate and close (f0 %.2f Hz, peak %.4f mm, OQ %.3f)",
                  cases[c][0], cases[c][1], fa, pa * 1e3, oa);
            CHECK_REL(fb, 2.0 * fa, 1e-6, "Q = 2, Ps = 16: twice the f0 (Hz)");
            CHECK_REL(pb, pa, 1e-6, "Q = 2, Ps = 16: the same gap peak (m)");
            CHECK(fabs(ob - oa) < 1e-6, "Q = 2, Ps = 16: the same open quotient "
                  "(%.6f vs %.6f)", ob, oa);
            CHECK_REL(fh, fa, 1e-9, "(a01, a02, Ps) doubled: the same f0 (Hz)");
            CHECK_REL(ph, 2.0 * pa, 1e-9, "(a01, a02, Ps) doubled: twice the gap "
                      "peak (m)");
            CHECK(oh == oa, "(a01, a02, Ps) doubled: the same open quotient");
        }
        gls_simulate_output_free(a);
        gls_simulate_output_free(b);
        gls_simulate_output_free(h);
    }
}

int main(void)
{
    const double fs = 20000.0; /* fine sampling for the measurement */
    const unsigned sps = 5;    /* 10 us steps, the default bound */

    /* 1. Standard set: f0 = 135.8 Hz (0.3 %), xi peak 0.723 mm (2 %). The
     * last half second of a one-second run is steady. */
    gls_simulate_output *std = run(1.0, 8.0, 1.0, 1.0, fs, sps, GLS_THETA_HARD, NULL);
    CHECK(std != NULL, "standard simulation runs");
    if (!std)
        return tu_finish();
    const size_t half = std->n / 2;
    const double f0_std = tu_crossing_f0(std->edge_m[0], half, std->n, fs);
    const double peak_std = tu_max(std->edge_m[0], half, std->n);
    CHECK_REL(f0_std, 135.8, 0.003, "f0 of the standard set (Hz)");
    CHECK_REL(peak_std * 1e3, 0.723, 0.02, "peak of xi, standard set (mm)");
    CHECK(tu_min(std->edge_m[0], half, std->n) == 0.0,
          "the folds close (xi reaches 0) in the standard set");

    /* 2. Similarity law: (Q, Q x 8 cm H2O) is the standard model with time
     * scaled by Q. */
    const double qs[] = {1.7, 2.9};
    for (size_t i = 0; i < 2; i++) {
        const double q = qs[i];
        gls_simulate_output *o = run(q, 8.0 * q, 1.0, 1.0, fs, sps, GLS_THETA_HARD, NULL);
        CHECK(o != NULL, "similarity run Q = %g", q);
        if (!o)
            continue;
        char what[96];
        snprintf(what, sizeof what, "f0(Q = %g, Ps = %g) / Q (Hz)", q, 8.0 * q);
        CHECK_REL(tu_crossing_f0(o->edge_m[0], half, o->n, fs) / q, f0_std,
                  0.001, what);
        snprintf(what, sizeof what, "peak xi at Q = %g (mm)", q);
        CHECK_REL(tu_max(o->edge_m[0], half, o->n) * 1e3, peak_std * 1e3,
                  0.005, what);
        gls_simulate_output_free(o);
    }

    /* 3. Threshold near 2.4 cm H2O: compare the swing of x1 early and late. */
    const double ps_thr[] = {2.0, 3.0};
    double swing_late[2] = {0, 0}, swing_early[2] = {0, 0};
    for (size_t i = 0; i < 2; i++) {
        gls_simulate_output *o = run(1.0, ps_thr[i], 1.0, 2.0, 4000.0, 25,
                                GLS_THETA_HARD, NULL);
        CHECK(o != NULL, "threshold run Ps = %g", ps_thr[i]);
        if (!o)
            continue;
        const size_t q1 = o->n / 4;
        swing_early[i] = tu_max(o->edge_m[0], 0, q1) - tu_min(o->edge_m[0], 0, q1);
        swing_late[i] = tu_max(o->edge_m[0], o->n - q1, o->n) -
                        tu_min(o->edge_m[0], o->n - q1, o->n);
        gls_simulate_output_free(o);
    }
    CHECK(swing_late[0] < 1e-3 * swing_early[0],
          "Ps = 2.0 cm H2O dies out: late swing %.3g mm vs early %.3g mm",
          swing_late[0] * 1e3, swing_early[0] * 1e3);
    CHECK(swing_late[1] > 0.05e-3 && swing_late[1] >= 0.9 * swing_early[1],
          "Ps = 3.0 cm H2O is self-sustained: late swing %.3g mm vs early "
          "%.3g mm", swing_late[1] * 1e3, swing_early[1] * 1e3);

    /* Static equilibrium at rest is exact for a01 = a02 (SPEC §1). */
    const double rest[GLS_STATE_DIM] = {0};
    gls_simulate_output *still = run(1.0, 8.0, 1.0, 0.2, 4000.0, 25, GLS_THETA_HARD, rest);
    if (still) {
        const double dev = tu_max(still->edge_m[0], 0, still->n) -
                           tu_min(still->edge_m[0], 0, still->n);
        CHECK(dev == 0.0, "a start at rest never oscillates (swing %.3g m)", dev);
        const gls_model_params p = gls_model_params_standard();
        const double u_rest = sqrt(2.0 * 8.0 * GLS_PA_PER_CMH2O / p.rho_kg_per_m3) *
                              p.a01_m2;
        CHECK_REL(still->flow_m3_per_s[still->n - 1], u_rest, 1e-12,
                  "flow at rest = sqrt(2 Ps / rho) a0 (m^3/s)");
        gls_simulate_output_free(still);
    }

    /* 6. Symmetry. */
    gls_simulate_output *sym = run(1.3, 10.0, 1.0, 0.3, 4000.0, 25, GLS_THETA_HARD, NULL);
    gls_simulate_output *asy = run(1.3, 10.0, 0.8, 0.3, 4000.0, 25, GLS_THETA_HARD, NULL);
    CHECK(sym && asy, "symmetry runs");
    if (sym && asy) {
        CHECK(memcmp(sym->edge_m[0], sym->edge_m[1], sym->n * sizeof(double)) == 0,
              "q_asym = 1: left and right are bit-identical");
        const size_t from = asy->n / 2;
        const double amp_l = tu_max(asy->edge_m[0], from, asy->n);
        const double amp_r = tu_max(asy->edge_m[1], from, asy->n);
        CHECK(fabs(amp_l - amp_r) > 0.01 * amp_l,
              "q_asym = 0.8: amplitudes differ (%.4f vs %.4f mm)", amp_l * 1e3,
              amp_r * 1e3);
        /* Phase: lag of the cross-correlation maximum, in samples. */
        int best_lag = 0;
        double best = -INFINITY;
        for (int lag = -20; lag <= 20; lag++) {
            double acc = 0.0;
            for (size_t k = from; k + 20 < asy->n; k++)
                acc += asy->edge_m[0][k] * asy->edge_m[1][(size_t)((long)k + lag)];
            if (acc > best) {
                best = acc;
                best_lag = lag;
            }
        }
        CHECK(best_lag != 0, "q_asym = 0.8: right lags left by %d samples",
              best_lag);
    }
    gls_simulate_output_free(sym);
    gls_simulate_output_free(asy);
    gls_simulate_output_free(std);
    observables_oracle();
    unequal_law();
    return tu_finish();
}
