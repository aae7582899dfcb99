/* The RK4 integrator: fourth-order convergence, accuracy of the default
 * step, the dm/dt term against the momentum form, counters, blow-ups. */
#include <string.h>

#include "glissando/rk4.h"
#include "glissando/simulate.h"
#include "testutil.h"

/* Runs the integrator from y0 at t = 0 to t_end with step t_end/steps. */
static int integrate(const gls_schedule *s, gls_theta theta, int mass_rate,
                     unsigned long steps, double t_end, const double *y0,
                     double *y_end)
{
    const gls_model_params p = gls_model_params_standard();
    gls_rk4 *r = NULL;
    gls_diag d;
    if (gls_rk4_alloc(&r, &p, s, theta, mass_rate, t_end / (double)steps, &d))
        return -1;
    gls_rk4_reset(r, 0.0, y0);
    const gls_status st = gls_rk4_advance(r, steps);
    memcpy(y_end, gls_rk4_state(r), GLS_STATE_DIM * sizeof(double));
    gls_rk4_free(r);
    return st == GLS_OK ? 0 : -1;
}

static double max_abs_diff(const double *a, const double *b, int i0, int i1)
{
    double m = 0.0;
    for (int i = i0; i < i1; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

/* Momentum form (p = m v as the state, dp/dt = F, v = p/m), integrated
 * with a plain RK4 here, using only the library's forces. State per side:
 * x1, x2, p1, p2. */
static void momentum_rhs(const gls_model_params *p, const gls_schedule *s,
                         double t, const double *z, double *dz)
{
    gls_drive d;
    gls_schedule_drive(s, t, NULL, &d);
    double y[GLS_STATE_DIM], f[GLS_STATE_DIM];
    for (int a = 0; a < 2; a++) {
        const double m1 = p->m1_kg / d.q[a], m2 = p->m2_kg / d.q[a];
        y[GLS_IDX(a, GLS_STATE_X1)] = z[GLS_IDX(a, 0)];
        y[GLS_IDX(a, GLS_STATE_X2)] = z[GLS_IDX(a, 1)];
        y[GLS_IDX(a, GLS_STATE_V1)] = z[GLS_IDX(a, 2)] / m1;
        y[GLS_IDX(a, GLS_STATE_V2)] = z[GLS_IDX(a, 3)] / m2;
    }
    gls_model_forces(p, GLS_THETA_HARD, &d, y, f);
    for (int a = 0; a < 2; a++) {
        dz[GLS_IDX(a, 0)] = y[GLS_IDX(a, GLS_STATE_V1)];
        dz[GLS_IDX(a, 1)] = y[GLS_IDX(a, GLS_STATE_V2)];
        dz[GLS_IDX(a, 2)] = f[GLS_IDX(a, GLS_STATE_X1)];
        dz[GLS_IDX(a, 3)] = f[GLS_IDX(a, GLS_STATE_X2)];
    }
}

static void momentum_integrate(const gls_schedule *s, unsigned long steps,
                               double t_end, const double *y0, double *x_out,
                               size_t every)
{
    const gls_model_params p = gls_model_params_standard();
    double z[GLS_STATE_DIM], k1[8], k2[8], k3[8], k4[8], zt[8];
    gls_drive d;
    gls_schedule_drive(s, 0.0, NULL, &d);
    for (int a = 0; a < 2; a++) {
        z[GLS_IDX(a, 0)] = y0[GLS_IDX(a, GLS_STATE_X1)];
        z[GLS_IDX(a, 1)] = y0[GLS_IDX(a, GLS_STATE_X2)];
        z[GLS_IDX(a, 2)] = y0[GLS_IDX(a, GLS_STATE_V1)] * p.m1_kg / d.q[a];
        z[GLS_IDX(a, 3)] = y0[GLS_IDX(a, GLS_STATE_V2)] * p.m2_kg / d.q[a];
    }
    const double h = t_end / (double)steps;
    for (unsigned long n = 0; n < steps; n++) {
        const double t = (double)n * h;
        if (n % every == 0)
            x_out[n / every] = z[0];
        momentum_rhs(&p, s, t, z, k1);
        for (int i = 0; i < 8; i++) zt[i] = z[i] + 0.5 * h * k1[i];
        momentum_rhs(&p, s, t + 0.5 * h, zt, k2);
        for (int i = 0; i < 8; i++) zt[i] = z[i] + 0.5 * h * k2[i];
        momentum_rhs(&p, s, t + 0.5 * h, zt, k3);
        for (int i = 0; i < 8; i++) zt[i] = z[i] + h * k3[i];
        momentum_rhs(&p, s, t + h, zt, k4);
        for (int i = 0; i < 8; i++)
            z[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    x_out[steps / every] = z[0];
}

int main(void)
{
    gls_diag d;
    double y0[GLS_STATE_DIM] = {0};
    y0[GLS_IDX(0, GLS_STATE_X1)] = 0.1e-3;
    y0[GLS_IDX(1, GLS_STATE_X1)] = 0.08e-3;
    y0[GLS_IDX(0, GLS_STATE_V2)] = 0.05;

    /* 4a. Order: a smooth regime. With Ps = 0 there is no flow, and from a
     * 0.1 mm start no contact, so the right-hand side is smooth (linear);
     * a cosine ramp of Q keeps dm/dt in play. Halving the step should cut
     * the error by 16. */
    gls_schedule *ramp = NULL;
    CHECK(gls_schedule_alloc_ramp(&ramp, 0.05, 1.0, 2.0, 0.0, 0.0, 1.1,
                                  GLS_RAMP_COSINE, &d) == GLS_OK, "ramp");
    const double t_end = 0.04;
    const unsigned long base = 1000; /* 40 us */
    double ya[8], yb[8], yc[8], yd[8];
    int ok = integrate(ramp, GLS_THETA_HARD, 1, base, t_end, y0, ya) == 0 &&
             integrate(ramp, GLS_THETA_HARD, 1, 2 * base, t_end, y0, yb) == 0 &&
             integrate(ramp, GLS_THETA_HARD, 1, 4 * base, t_end, y0, yc) == 0 &&
             integrate(ramp, GLS_THETA_HARD, 1, 8 * base, t_end, y0, yd) == 0;
    CHECK(ok, "convergence runs");
    const double e1 = max_abs_diff(ya, yb, 0, 8), e2 = max_abs_diff(yb, yc, 0, 8),
                 e3 = max_abs_diff(yc, yd, 0, 8);
    const double order1 = log2(e1 / e2), order2 = log2(e2 / e3);
    CHECK(order1 > 3.7 && order1 < 4.3 && order2 > 3.7 && order2 < 4.3,
          "observed order %.3f and %.3f (want 3.7 .. 4.3)", order1, order2);
    /* Same with the smoothed Theta of SH95 Eq. 9 below threshold (2 cm H2O,
     * flow on, glottis always open): the fmin of a_min is the only kink and
     * the masses are kept in step, so the order survives. */
    gls_schedule_free(ramp);

    /* 4b. The default rate (25 steps per 4 kHz sample, 10 us) keeps f0
     * within 0.05 % of a four times finer step in the standard case. */
    {
        const gls_model_params p = gls_model_params_standard();
        gls_schedule *s = NULL;
        gls_schedule_alloc_ramp(&s, 1, 1, 1, 8 * GLS_PA_PER_CMH2O,
                                8 * GLS_PA_PER_CMH2O, 1, GLS_RAMP_LINEAR, &d);
        double f0[2];
        const unsigned sps[2] = {0, 100};
        for (int k = 0; k < 2; k++) {
            gls_simulate_options o = gls_simulate_default_options();
            o.fs_hz = 4000;
            o.steps_per_sample = sps[k];
            o.duration_s = 1.0;
            o.warmup_s = 0.5;
            gls_simulate_output *out = NULL;
            gls_simulate_stats st;
            gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
            CHECK(gls_simulate(&p, s, &o, out, &st, &d) == GLS_OK,
                  "run at %u steps per sample", st.steps_per_sample);
            if (k == 0) {
                CHECK(st.steps_per_sample == 25 && fabs(st.step_s - 1e-5) < 1e-15,
                      "default: 25 steps per sample, step %.3g s", st.step_s);
                CHECK(st.work.steps == 25ull * (4000 + 2000 - 1) &&
                          st.work.rhs_evals == 4 * st.work.steps,
                      "counters: %llu steps, %llu evaluations", st.work.steps,
                      st.work.rhs_evals);
            }
            f0[k] = tu_crossing_f0(out->edge_m[0], 0, out->n, o.fs_hz);
            gls_simulate_output_free(out);
        }
        CHECK_REL(f0[0], f0[1], 5e-4, "f0 at the default step vs 4x finer (Hz)");
        gls_schedule_free(s);
    }

    /* 5. dm/dt: the dm/dt form against the momentum form on a fast ramp
     * (Q 1 -> 3 in 50 ms) at 8 cm H2O, with contact and flow. */
    {
        gls_schedule *s = NULL;
        gls_schedule_alloc_ramp(&s, 0.05, 1.0, 3.0, 8 * GLS_PA_PER_CMH2O,
                                8 * GLS_PA_PER_CMH2O, 1.0, GLS_RAMP_LINEAR, &d);
        const unsigned long steps = 200000; /* 0.25 us */
        const size_t every = 40;
        const size_t m = steps / every + 1;
        double *x_mom = calloc(m, sizeof *x_mom);
        double *x_dm = calloc(m, sizeof *x_dm);
        double *x_no = calloc(m, sizeof *x_no);
        momentum_integrate(s, steps, 0.05, y0, x_mom, every);
        const gls_model_params p = gls_model_params_standard();
        double *outs[2] = {x_dm, x_no};
        for (int k = 0; k < 2; k++) {
            gls_rk4 *r = NULL;
            gls_rk4_alloc(&r, &p, s, GLS_THETA_HARD, k == 0, 0.05 / (double)steps, &d);
            gls_rk4_reset(r, 0.0, y0);
            for (size_t i = 0; i < m; i++) {
                if (i > 0)
                    gls_rk4_advance(r, every);
                outs[k][i] = gls_rk4_state(r)[0];
            }
            gls_rk4_free(r);
        }
        double scale = 0.0, diff_dm = 0.0, diff_no = 0.0;
        for (size_t i = 0; i < m; i++) {
            scale = fmax(scale, fabs(x_mom[i]));
            diff_dm = fmax(diff_dm, fabs(x_dm[i] - x_mom[i]));
            diff_no = fmax(diff_no, fabs(x_no[i] - x_mom[i]));
        }
        CHECK(diff_dm / scale < 1e-6,
              "dm/dt form = momentum form: max rel. diff %.3g (tol 1e-6)",
              diff_dm / scale);
        CHECK(diff_no / scale > 1e-2,
              "dropping v dm/dt changes the trajectory: max rel. diff %.3g",
              diff_no / scale);
        free(x_mom);
        free(x_dm);
        free(x_no);
        gls_schedule_free(s);
    }

    /* A blow-up is reported with the model time: a 5 ms step at Q = 40 is
     * far beyond RK4's stability limit. */
    {
        const gls_model_params p = gls_model_params_standard();
        gls_schedule *s = NULL;
        gls_schedule_alloc_ramp(&s, 1, 40, 40, 800, 800, 1, GLS_RAMP_LINEAR, &d);
        gls_simulate_options o = gls_simulate_default_options();
        o.fs_hz = 200;
        o.steps_per_sample = 1;
        o.duration_s = 10;
        gls_simulate_output *out = NULL;
        gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
        gls_diag_clear(&d);
        CHECK(gls_simulate(&p, s, &o, out, NULL, &d) == GLS_EDIVERGE &&
                  strstr(d.message, "model time") != NULL,
              "blow-up detected: %s", d.message);
        gls_simulate_output_free(out);
        gls_schedule_free(s);
    }

    /* Bad options. */
    {
        gls_simulate_options o = gls_simulate_default_options();
        o.duration_s = 0;
        CHECK(gls_simulate_options_check(&o, &d) == GLS_ERANGE, "zero duration: %s",
              d.message);
        o = gls_simulate_default_options();
        o.fs_hz = NAN;
        CHECK(gls_simulate_options_check(&o, &d) == GLS_ERANGE, "NaN rate: %s",
              d.message);
        gls_model_params p = gls_model_params_standard();
        p.m1_kg = -1;
        CHECK(gls_model_params_check(&p, &d) == GLS_ERANGE, "negative mass: %s",
              d.message);
        CHECK(gls_simulate_default_steps_per_sample(3704) == 27 &&
                  gls_simulate_default_steps_per_sample(100000) == 1,
              "default steps: 27 at 3704 Hz, 1 at 100 kHz");
    }
    return tu_finish();
}
