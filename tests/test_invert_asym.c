/* The two-sided inversion (SPEC §1: Q_R = Q q_asym): recordings of both
 * sides simulated with a known q_asym (constant 0.8 and 1.2, a ramp
 * 1.0 -> 0.85, and symmetric), inverted jointly; each side's Q, Ps and
 * q_asym are checked at the frames against the schedule that made them. */
#include <gsl/gsl_errno.h>
#include <string.h>

#include "glissando/invert_traj.h"
#include "glissando/schedule.h"
#include "testutil.h"

#define FS 4000.0
#define DUR 0.3

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t m)
{
    if (m == 0)
        return NAN;
    qsort(v, m, sizeof *v, cmp_double);
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

/* Simulates s (both sides, camera pixels of 0.02 mm), inverts both sides
 * jointly, and checks the medians of the relative errors over the fitted
 * frames. */
static void run_case(const char *label, const gls_schedule *s, double tol_qa)
{
    gls_simulate_output *out = tu_simulate(s, FS, DUR, 0.2);
    CHECK(out != NULL, "%s: simulated", label);
    if (!out)
        return;
    const size_t n = out->n;
    double *l = malloc(2 * n * sizeof *l), *r = l + n;
    const int obs = gls_invert_default_options().observable;
    gls_simulate_observed(out, obs, 0, l);
    gls_simulate_observed(out, obs, 1, r);
    gls_camera_apply(l, n, 0.0, 2e-5, 1);
    gls_camera_apply(r, n, 0.0, 2e-5, 2);
    gls_simulate_output_free(out);
    gls_diag d;
    gls_diag_clear(&d);
    gls_invert_result *res = NULL;
    gls_status st = gls_invert_signal(FS, n, l, r, NULL, NULL, &res, NULL, &d);
    CHECK(st == GLS_OK && res && res->two_sided, "%s: inverted (%s)", label,
          st == GLS_OK ? "ok" : d.message);
    if (st == GLS_OK && res) {
        const size_t nf = res->nframes;
        double *eq = malloc(4 * nf * sizeof *eq), *eqr = eq + nf, *ep = eq + 2 * nf,
               *ea = eq + 3 * nf;
        size_t m = 0, cursor = 0;
        for (size_t k = 0; k < nf; k++) {
            /* frames within the recording, whole windows inside */
            if (!isfinite(res->q[k]) || res->t_s[k] < 0.02 || res->t_s[k] > DUR - 0.02)
                continue;
            gls_schedule_value v;
            gls_schedule_eval(s, res->t_s[k], &cursor, &v);
            eq[m] = fabs(res->q[k] / v.q - 1.0);
            eqr[m] = fabs(res->q[k] * res->q_asym[k] / (v.q * v.q_asym) - 1.0);
            ep[m] = fabs(res->ps_pa[k] / v.ps_pa - 1.0);
            ea[m] = fabs(res->q_asym[k] / v.q_asym - 1.0);
            m++;
        }
        CHECK(m > nf / 2, "%s: %zu of %zu frames fitted", label, m, nf);
        const double mq = median(eq, m), mqr = median(eqr, m), mp = median(ep, m),
                     ma = median(ea, m);
        CHECK(mq <= 0.005, "%s: left Q median rel. error %.4f (tol 0.005)", label, mq);
        CHECK(mqr <= 0.005, "%s: right Q median rel. error %.4f (tol 0.005)", label, mqr);
        CHECK(mp <= 0.02, "%s: Ps median rel. error %.4f (tol 0.02)", label, mp);
        CHECK(ma <= tol_qa, "%s: q_asym median rel. error %.4f (tol %.3f)", label,
              ma, tol_qa);
        CHECK(res->correlation_left > 0.98 && res->correlation_right > 0.98,
              "%s: correlation left %.4f right %.4f; phase L/R recording %.1f, "
              "model %.1f deg", label, res->correlation_left, res->correlation_right,
              res->phase_lr_exp_deg, res->phase_lr_model_deg);
        CHECK(fabs(res->phase_lr_exp_deg - res->phase_lr_model_deg) < 2.0,
              "%s: the model's phase difference matches the recording's", label);
        free(eq);
    }
    gls_invert_result_free(res);
    free(l);
}

/* A glide of Q 1 -> 1.4 and Ps 8 -> 12 cm H2O, with q_asym qa0 -> qa1
 * (linear in time). */
static gls_schedule *glide(double qa0, double qa1)
{
    enum { K = 7 };
    double t[K], q[K], ps[K], qa[K];
    for (size_t k = 0; k < K; k++) {
        const double u = (double)k / (K - 1);
        t[k] = DUR * u;
        q[k] = 1.0 + 0.4 * u;
        ps[k] = (8.0 + 4.0 * u) * GLS_PA_PER_CMH2O;
        qa[k] = qa0 + (qa1 - qa0) * u;
    }
    gls_schedule *s = NULL;
    gls_diag d;
    if (gls_schedule_alloc_knots(&s, K, t, q, ps, qa, &d) != GLS_OK)
        return NULL;
    return s;
}

int main(void)
{
    gsl_set_error_handler_off();
    static const struct {
        const char *label;
        double qa0, qa1, tol;
    } cases[] = {
        {"q_asym 0.8", 0.8, 0.8, 0.005},
        {"q_asym 1.2", 1.2, 1.2, 0.005},
        {"q_asym ramp 1.0 -> 0.85", 1.0, 0.85, 0.005},
        {"symmetric", 1.0, 1.0, 0.003},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gls_schedule *s = glide(cases[i].qa0, cases[i].qa1);
        CHECK(s != NULL, "%s: schedule", cases[i].label);
        if (s)
            run_case(cases[i].label, s, cases[i].tol);
        gls_schedule_free(s);
    }
    return tu_finish();
}
