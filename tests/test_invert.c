/* The inversion: every method of the table on a known glide (as GSL's
 * ODE test runs every stepper), the cost ratio between the fast and the
 * paper method, and recordings the model cannot or should not fit. */
#include <gsl/gsl_errno.h>
#include <string.h>

#include "glissando/invert_traj.h"
#include "glissando/camera.h"
#include "glissando/simulate.h"
#include "testutil.h"

/* A camera-like recording of the model under a ramp (left side, m). */
static double *record(double fs, double dur, double q0, double q1, double ps0,
                      double ps1, double noise_mm, size_t *n)
{
    return tu_glide(fs, dur, q0, q1, ps0, ps1, noise_mm, 0.02, 7, n);
}

/* Inverts x; returns the status and the result in *res. */
static gls_status invert_fmax(const double *x, size_t n, double fs,
                              const gls_invert_method_type *method,
                              double fmax_hz,
                              gls_invert_result **res, gls_diag *d)
{
    gls_signal_options sp = gls_signal_default_options();
    if (fmax_hz > 0)
        sp.fmax_hz = fmax_hz;
    sp.hop_s = 0.0; /* the method's frames */
    gls_invert_options o = gls_invert_default_options();
    o.method = method;
    return gls_invert_signal(fs, n, x, NULL, &o, &sp, res, NULL, d);
}

static gls_status invert(const double *x, size_t n, double fs,
                         const gls_invert_method_type *method,
                         gls_invert_result **res,
                         gls_diag *d)
{
    return invert_fmax(x, n, fs, method, 0.0, res, d);
}

static size_t count_flag(const gls_invert_result *r, unsigned bit)
{
    size_t c = 0;
    for (size_t k = 0; k < r->nframes; k++)
        c += (r->flags[k] & bit) != 0;
    return c;
}

/* Median of |est / truth - 1| over the central 90 % of a 0.27 s cosine
 * ramp (Q 1 -> 2, Ps 8 -> 15 cm H2O); an unfitted frame is a full miss. */
static void truth_errors(const gls_invert_result *r, double *med_q, double *med_ps)
{
    gls_schedule *truth = NULL;
    gls_diag d;
    gls_schedule_alloc_ramp(&truth, 0.27, 1.0, 2.0, 8.0 * GLS_PA_PER_CMH2O,
                            15.0 * GLS_PA_PER_CMH2O, 1.0, GLS_RAMP_COSINE, &d);
    double *eq = malloc(3 * r->nframes * sizeof *eq), *ep = eq + r->nframes;
    size_t m = 0;
    for (size_t k = 0; k < r->nframes; k++) {
        if (r->t_s[k] < 0.05 * 0.27 || r->t_s[k] > 0.95 * 0.27)
            continue;
        gls_schedule_value v;
        gls_schedule_eval(truth, r->t_s[k], NULL, &v);
        eq[m] = isfinite(r->q[k]) ? fabs(r->q[k] / v.q - 1.0) : INFINITY;
        ep[m] = isfinite(r->ps_pa[k]) ? fabs(r->ps_pa[k] / v.ps_pa - 1.0) : INFINITY;
        m++;
    }
    double *work = eq + 2 * r->nframes;
    if (m == 0 || gls_signal_median(eq, m, work, med_q) != GLS_OK ||
        gls_signal_median(ep, m, work, med_ps) != GLS_OK)
        *med_q = *med_ps = INFINITY;
    free(eq);
    gls_schedule_free(truth);
}

/* The table: names parse back to their methods, unknown names do not. */
static void check_table(void)
{
    const gls_invert_method_type *m = NULL;
    size_t i = 0;
    int named = 1;
    for (; (m = gls_invert_method_at(i)) != NULL; i++) {
        const gls_invert_method_type *back = NULL;
        named &= gls_invert_method_parse(gls_invert_method_name(m), &back) == GLS_OK &&
                 back == m && gls_invert_method_description(m)[0] != '\0' &&
                 gls_invert_method_iterations_name(m)[0] != '\0';
    }
    CHECK(i == gls_invert_method_count() && i >= 2 && named,
          "%zu methods in the table, each parses back from its name", i);
    CHECK(gls_invert_method_at(0) == gls_invert_method_fast &&
              gls_invert_default_options().method == gls_invert_method_fast,
          "the first method (fast) is the default");
    CHECK(gls_invert_method_parse("newton", &m) == GLS_EINVAL && m == NULL,
          "an unknown method name is refused");
}

/* Every method of the table on the seed's Fig. 3 glide, against the truth:
 * what any method must reach (the seed's own figure: correlation 0.96;
 * Q within 1 % and Ps within 5 % at the median). The fast and the paper
 * method's results are kept in *fast, *paper for the checks below (the
 * fast method's tighter bars, the cost ratio). */
static void check_every_method(const double *x, size_t n, gls_invert_result **fast,
                               gls_invert_result **paper)
{
    const gls_invert_method_type *m;
    for (size_t i = 0; (m = gls_invert_method_at(i)) != NULL; i++) {
        gls_invert_result *r = NULL;
        gls_diag d;
        gls_diag_clear(&d);
        const gls_status st = invert(x, n, 3704, m, &r, &d);
        CHECK(st == GLS_OK, "%s: inverts the glide (%s)", gls_invert_method_name(m),
              d.message);
        if (st != GLS_OK)
            continue;
        double med_q, med_ps;
        truth_errors(r, &med_q, &med_ps);
        CHECK(r->correlation >= 0.96 && med_q <= 0.01 && med_ps <= 0.05,
              "%s: correlation %.4f, median |dQ|/Q %.3f %%, |dPs|/Ps %.3f %% "
              "after %u %s", gls_invert_method_name(m), r->correlation,
              100 * med_q, 100 * med_ps, r->iterations,
              gls_invert_method_iterations_name(m));
        if (m == gls_invert_method_fast)
            *fast = r;
        else if (m == gls_invert_method_paper)
            *paper = r;
        else
            gls_invert_result_free(r);
    }
    /* Each method checks its own options. */
    gls_invert_input in = {n, 3704, x, 1, (const double[]){0.1}, gls_invert_analyzer_run,
                           NULL, NULL, NULL};
    gls_invert_options o = gls_invert_default_options();
    gls_invert_result *r = NULL;
    gls_diag d;
    o.fast.max_passes = 0;
    CHECK(gls_invert(&in, &o, &r, &d) == GLS_EINVAL, "fast: 0 passes refused");
    o = gls_invert_default_options();
    o.method = gls_invert_method_paper;
    o.paper.step = 0.6;
    CHECK(gls_invert(&in, &o, &r, &d) == GLS_EINVAL, "paper: a step of 0.6 refused");
    gls_invert_stage stage = GLS_INVERT_STAGE_NONE;
    CHECK(gls_invert_signal(3704.0, 0, x, NULL, NULL, NULL, &r, &stage, &d) ==
                  GLS_EINVAL &&
              r == NULL && stage == GLS_INVERT_STAGE_INPUT,
          "raw signal: 0 samples refused at the input");
    CHECK(gls_invert_signal(3704.0, 8, x, NULL, NULL, NULL, &r, &stage, &d) != GLS_OK &&
              r == NULL && stage != GLS_INVERT_STAGE_NONE && stage != GLS_INVERT_STAGE_INPUT,
          "raw signal: 8 samples (no whole cycle, shorter than a window) refused");
}

int main(void)
{
    /* The library checks GSL's returns; the host turns the aborting
     * handler off (glissando/invert.h). */
    gsl_set_error_handler_off();
    gls_diag d;
    gls_diag_clear(&d);
    size_t n = 0;
    check_table();

    /* 1. The seed's Fig. 3 glide, both methods on the same recording. */
    double *x = record(3704, 0.27, 1.0, 2.0, 8.0, 15.0, 0.01, &n);
    CHECK(x != NULL, "glide recording");
    gls_invert_result *fast = NULL, *paper = NULL;
    check_every_method(x, n, &fast, &paper);
    CHECK(fast && fast->converged, "fast method converges");
    if (fast && paper) {
        CHECK(fast->correlation >= 0.98, "fast: correlation %.4f >= 0.98",
              fast->correlation);
        double med_q, med_ps;
        truth_errors(fast, &med_q, &med_ps);
        CHECK(med_q <= 0.003 && med_ps <= 0.015,
              "fast: median |dQ|/Q %.3f %% <= 0.3 %%, |dPs|/Ps %.3f %% <= 1.5 %% "
              "(verify's bars)", 100 * med_q, 100 * med_ps);
        CHECK(paper->correlation >= 0.96, "paper: correlation %.4f >= 0.96 (seed)",
              paper->correlation);
        CHECK(paper->simulations >= 50 * fast->simulations,
              "fast needs %lu simulations, paper %lu: at most 1/50",
              fast->simulations, paper->simulations);
        CHECK(fast->f0_rel_rms < 0.01 && fast->env_rel_rms < 0.03,
              "fast: f0 rms %.4f, envelope rms %.4f of the recording's",
              fast->f0_rel_rms, fast->env_rel_rms);
        /* m and k follow from Q: the parameters stay physiological. */
        int sane = 1;
        for (size_t k = 0; k < fast->nframes; k++)
            if (isfinite(fast->q[k]))
                sane &= fast->q[k] > 0.9 && fast->q[k] < 2.1 &&
                        fast->ps_pa[k] > 7 * GLS_PA_PER_CMH2O &&
                        fast->ps_pa[k] < 16 * GLS_PA_PER_CMH2O;
        CHECK(sane, "fast: Q within 0.9..2.1, Ps within 7..16 cm H2O");
    }
    gls_invert_result_free(fast);
    gls_invert_result_free(paper);
    free(x);

    /* 2. A flat input and noise only: no phonation, said clearly. */
    const size_t m = 1000;
    double *flat = malloc(m * sizeof *flat);
    for (size_t k = 0; k < m; k++)
        flat[k] = 0.2e-3;
    gls_invert_result *r = NULL;
    gls_diag_clear(&d);
    CHECK(invert(flat, m, 3704, gls_invert_method_fast, &r, &d) == GLS_ENODATA &&
              strstr(d.message, "phonation"), "flat input: %s", d.message);
    gls_invert_result_free(r);
    for (size_t k = 0; k < m; k++)
        flat[k] = 0.0;
    gls_camera_apply(flat, m, 0.05e-3, 0.0, 3);
    gls_diag_clear(&d);
    CHECK(invert(flat, m, 3704, gls_invert_method_fast, &r, &d) == GLS_ENODATA,
          "noise only: %s", d.message);
    gls_invert_result_free(r);
    free(flat);

    /* 3. An octave jump in the middle: halves of a glide at f and 2f. */
    {
        size_t n1 = 0, n2 = 0;
        double *a = record(4000, 0.15, 1.2, 1.2, 10, 10, 0.01, &n1);
        double *b = record(4000, 0.15, 2.4, 2.4, 20, 20, 0.01, &n2);
        double *j = malloc((n1 + n2) * sizeof *j);
        memcpy(j, a, n1 * sizeof *j);
        memcpy(j + n1, b, n2 * sizeof *j);
        gls_diag_clear(&d);
        const gls_status st = invert(j, n1 + n2, 4000, gls_invert_method_fast, &r, &d);
        CHECK(st == GLS_OK, "octave jump: inverts (%s)", d.message);
        if (st == GLS_OK) {
            /* Q before and after the jump, away from it. */
            double q_lo = NAN, q_hi = NAN;
            for (size_t k = 0; k < r->nframes; k++) {
                if (fabs(r->t_s[k] - 0.06) < 0.003 && isfinite(r->q[k]))
                    q_lo = r->q[k];
                if (fabs(r->t_s[k] - 0.24) < 0.003 && isfinite(r->q[k]))
                    q_hi = r->q[k];
            }
            CHECK(fabs(q_lo / 1.2 - 1) < 0.02 && fabs(q_hi / 2.4 - 1) < 0.02,
                  "octave jump: Q %.3f before (1.2) and %.3f after (2.4)", q_lo, q_hi);
            printf("     octave jump: %zu frames flagged, correlation %.3f, "
                   "note: %s\n", count_flag(r, ~0u), r->correlation, r->note);
        }
        gls_invert_result_free(r);
        free(a);
        free(b);
        free(j);
    }

    /* 4. f0 beyond the model's reach: a clipped 1.6 kHz sinusoid needs
     * Q > 8 (the default q_max), and an amplitude of 8 mm is beyond H. */
    {
        const double fs = 20000;
        const size_t nn = 6000;
        double *s = malloc(nn * sizeof *s);
        for (size_t k = 0; k < nn; k++)
            s[k] = fmax(0.0, 0.35e-3 * sin(2 * M_PI * 1600.0 * (double)k / fs) + 0.1e-3);
        gls_diag_clear(&d);
        gls_status st = invert_fmax(s, nn, fs, gls_invert_method_fast, 2500.0, &r, &d);
        CHECK(st == GLS_OK && count_flag(r, GLS_FRAME_Q_RANGE) > r->nframes / 2 &&
                  strstr(r->note, "reach"),
              "1.6 kHz: frames flagged beyond reach: %s", r ? r->note : d.message);
        gls_invert_result_free(r);
        for (size_t k = 0; k < nn; k++)
            s[k] = fmax(0.0, 8e-3 * sin(2 * M_PI * 200.0 * (double)k / fs));
        gls_diag_clear(&d);
        st = invert(s, nn, fs, gls_invert_method_fast, &r, &d);
        CHECK(st == GLS_ENODATA && strstr(d.message, "reach"),
              "8 mm amplitude: %s", d.message);
        gls_invert_result_free(r);
        free(s);
    }

    /* 5. Ten times longer (2.7 s): finishes, fits, within the pass bound. */
    x = record(3704, 2.7, 1.0, 2.0, 8.0, 15.0, 0.01, &n);
    gls_diag_clear(&d);
    CHECK(x && invert(x, n, 3704, gls_invert_method_fast, &r, &d) == GLS_OK,
          "2.7 s recording inverts (%s)", d.message);
    if (r) {
        CHECK(r->correlation > 0.95 && r->iterations <= 12,
              "2.7 s: correlation %.4f after %u passes", r->correlation,
              r->iterations);
    }
    gls_invert_result_free(r);
    free(x);
    return tu_finish();
}
