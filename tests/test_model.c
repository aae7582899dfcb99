/* The two-mass model against SPEC §1's oracles (independent integrations),
 * the similarity law, the phonation threshold and left/right symmetry. */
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
    return tu_finish();
}
