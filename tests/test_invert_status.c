/* Issue 12 on synthetic recordings with known Q(t), Ps(t): honest status
 * (converged means the fit's bars hold, the flags and the status agree),
 * Ps tremor and steps, vibrato, phonation gaps. `test_invert_status
 * report` prints every case's scores instead of checking. */
#include <gsl/gsl_errno.h>
#include <string.h>

#include "invert_cases.h"

static const ic_case cases[] = {
    {"glide", ic_glide, {0.27}, 0.27, 3704, 0.01, 0.02},
    {"tremor2", ic_tremor, {1.3, 10, 0.2, 2}, 0.6, 4000, 0.01, 0.02},
    {"tremor5", ic_tremor, {1.3, 10, 0.2, 5}, 0.6, 4000, 0.01, 0.02},
    {"tremor10", ic_tremor, {1.3, 10, 0.1, 10}, 0.6, 4000, 0.01, 0.02},
    {"tremor10x20", ic_tremor, {1.3, 10, 0.2, 10}, 0.6, 4000, 0.01, 0.02},
    {"step18", ic_step, {1.3, 8, 16, 0.2, 0.018}, 0.4, 4000, 0.01, 0.02},
    {"step30", ic_step, {1.3, 8, 16, 0.2, 0.030}, 0.4, 4000, 0.01, 0.02},
    {"vibrato5", ic_vibrato, {1.3, 10, 0.03, 5}, 0.6, 4000, 0.01, 0.02},
    {"vibrato6", ic_vibrato, {1.3, 10, 0.03, 6}, 0.6, 4000, 0.01, 0.02},
    {"gap20", ic_gap, {1.3, 10, 0.2, 0.020, 0.005}, 0.45, 4000, 0.01, 0.02},
    {"gap30", ic_gap, {1.3, 10, 0.2, 0.030, 0.005}, 0.45, 4000, 0.01, 0.02},
};
#define NCASES (sizeof cases / sizeof cases[0])

static size_t count_flagged(const gls_invert_result *r)
{
    size_t c = 0;
    for (size_t k = 0; k < r->nframes; k++)
        c += r->flags[k] != 0;
    return c;
}

static void report(const char *only)
{
    printf("%-12s %7s %7s %7s %7s %6s %5s %4s %5s %s\n", "case", "med dQ", "p95 dQ",
           "med dPs", "p95 dPs", "swing", "corr", "sims", "flag", "status");
    for (size_t i = 0; i < NCASES; i++) {
        const ic_case *c = &cases[i];
        if (only && strcmp(only, c->name) != 0)
            continue;
        gls_invert_result *r = NULL;
        gls_diag d;
        const gls_status st = ic_run(c, 1, &r, &d);
        if (st != GLS_OK) {
            printf("%-12s failed: %s (%s)\n", c->name, gls_strerror(st), d.message);
            continue;
        }
        const double T = c->duration_s;
        double s0 = INFINITY, s1 = -INFINITY;
        if (c->truth == ic_gap)
            s0 = c->par[2] - 0.02, s1 = c->par[2] + c->par[3] + 2 * c->par[4] + 0.02;
        const ic_scores sc = ic_score(c, r, 0.05 * T, 0.95 * T, s0, s1);
        printf("%-12s %6.2f%% %6.2f%% %6.2f%% %6.2f%% %6.3f %5.3f %4lu %2zu/%zu %s%s\n",
               c->name, 100 * sc.med_q, 100 * sc.p95_q, 100 * sc.med_ps,
               100 * sc.p95_ps, sc.swing_ps, r->correlation, r->simulations,
               count_flagged(r), r->nframes, r->converged ? "converged" : "NOT: ",
               r->status);
        if (getenv("IC_FRAMES"))
            for (size_t k = 0; k < r->nframes; k++) {
                double q, ps;
                c->truth(c->par, r->t_s[k], &q, &ps);
                printf("  %.4f Q %.4f/%.4f Ps %.3f/%.3f f0 %.1f/%.1f env %.4f/%.4f ph %.3f fl %u\n",
                       r->t_s[k], r->q[k], q, r->ps_pa[k] / GLS_PA_PER_CMH2O, ps,
                       r->f0_exp_hz[k], r->f0_model_hz[k], 1e3 * r->env_exp_m[k],
                       1e3 * r->env_model_m[k], r->phase_err_cycles[k], r->flags[k]);
            }
        gls_invert_result_free(r);
    }
}

/* A recording whose envelope the model cannot follow: a stationary
 * recording (Q 1.3, Ps 10) whose samples in [t0, t0 + len] are scaled by
 * gain (the edges step from one sample to the next, faster than the
 * limit cycle's amplitude can answer any pressure). */
static double *burst_record(double gain, double t0, double len, size_t *n)
{
    const ic_case c = {"burst", ic_tremor, {1.3, 10, 0, 1}, 0.4, 4000, 0.01, 0.02};
    double *x = ic_record(&c, 3, n);
    for (size_t i = 0; x && i < *n; i++) {
        const double t = (double)i / c.fs_hz;
        if (t >= t0 && t <= t0 + len)
            x[i] *= gain;
    }
    return x;
}

static void report_burst(double gain, double len)
{
    size_t n = 0;
    double *x = burst_record(gain, 0.2, len, &n);
    gls_invert_result *r = NULL;
    gls_diag d;
    if (ic_invert(x, n, 4000, NULL, &r, &d) == GLS_OK) {
        printf("burst x%.2f %.0f ms: %s %s; %zu flagged; note %s\n", gain, 1e3 * len,
               r->converged ? "converged" : "NOT", r->status, count_flagged(r), r->note);
        gls_invert_result_free(r);
    }
    free(x);
}

/* The number N in the result's status "N frame(s) WHAT", or 0. */
static size_t status_count(const gls_invert_result *r, const char *what)
{
    const char *p = strstr(r->status, what);
    if (!p)
        return 0;
    while (p > r->status && p[-1] != ';')
        p--;
    return (size_t)strtoul(p[0] == ' ' ? p + 1 : p, NULL, 10);
}

static size_t count_bits(const gls_invert_result *r, unsigned bits)
{
    size_t c = 0;
    for (size_t k = 0; k < r->nframes; k++)
        c += (r->flags[k] & bits) != 0;
    return c;
}

/* Item 3: converged means the bars hold; the status, the flags and
 * phase_rms_cycles agree with what was measured. */
static void check_status(void)
{
    gls_diag d;
    gls_invert_result *r = NULL;
    size_t n = 0;
    double *x = ic_record(&cases[0], 7, &n);
    /* A clean glide: converged, nothing flagged, the phase measured. */
    gls_diag_clear(&d);
    CHECK(x && ic_invert(x, n, 3704, NULL, &r, &d) == GLS_OK, "glide inverts (%s)",
          d.message);
    if (r) {
        CHECK(r->converged && r->status[0] == '\0' && count_flagged(r) == 0,
              "glide: converged, status '%s', %zu frames flagged", r->status,
              count_flagged(r));
        size_t measured = 0;
        for (size_t k = 0; k < r->nframes; k++)
            measured += isfinite(r->phase_err_cycles[k]) ? 1u : 0u;
        CHECK(isfinite(r->phase_rms_cycles) && r->phase_rms_cycles > 0 &&
                  r->phase_rms_cycles < 0.02 && measured > r->nframes * 9 / 10,
              "glide: phase_rms_cycles %.5f measured at %zu of %zu frames",
              r->phase_rms_cycles, measured, r->nframes);
    }
    gls_invert_result_free(r);
    /* The paper method stopped early: not converged, its own test named,
     * and as many frames flagged as the status counts. */
    gls_invert_options o = gls_invert_default_options();
    o.method = gls_invert_method_paper;
    o.paper.max_iterations = 40;
    gls_diag_clear(&d);
    CHECK(ic_invert(x, n, 3704, &o, &r, &d) == GLS_OK, "paper, 40 iterations (%s)",
          d.message);
    if (r) {
        CHECK(!r->converged && strstr(r->status, "paper method's own test") &&
                  status_count(r, "outside the method's own thresholds") ==
                      count_bits(r, GLS_FRAME_UNFIT) &&
                  count_bits(r, GLS_FRAME_UNFIT) > 0 && isfinite(r->phase_rms_cycles),
              "paper stopped early: status '%s', %zu frames unfit, phase rms %.4f",
              r->status, count_bits(r, GLS_FRAME_UNFIT), r->phase_rms_cycles);
    }
    gls_invert_result_free(r);
    free(x);
    /* An envelope the model cannot follow: a 30 ms burst of 1.5 times the
     * amplitude from 0.2 s. */
    x = burst_record(1.5, 0.2, 0.03, &n);
    gls_diag_clear(&d);
    CHECK(x && ic_invert(x, n, 4000, NULL, &r, &d) == GLS_OK, "burst inverts (%s)",
          d.message);
    if (r) {
        size_t near = 0, far = 0;
        for (size_t k = 0; k < r->nframes; k++) {
            if (!(r->flags[k] & GLS_FRAME_ENV_MISFIT))
                continue;
            if (r->t_s[k] > 0.1 && r->t_s[k] < 0.33)
                near++;
            else
                far++;
        }
        CHECK(!r->converged && near >= 1 && far == 0 &&
                  status_count(r, "beyond the envelope bar") ==
                      count_bits(r, GLS_FRAME_ENV_MISFIT),
              "burst: not converged (%s); %zu frames flagged within 0.1 s of "
              "the burst, %zu elsewhere; note: %s", r->status, near, far, r->note);
    }
    gls_invert_result_free(r);
    free(x);
}

/* Inverts case name (seed 1) and scores it over the central 90 %. */
static ic_scores run_case(const char *name, gls_invert_result **out)
{
    ic_scores sc = {INFINITY, INFINITY, INFINITY, INFINITY, NAN, 0};
    for (size_t i = 0; i < NCASES; i++) {
        const ic_case *c = &cases[i];
        if (strcmp(c->name, name) != 0)
            continue;
        gls_invert_result *r = NULL;
        gls_diag d;
        if (ic_run(c, 1, &r, &d) == GLS_OK)
            sc = ic_score(c, r, 0.05 * c->duration_s, 0.95 * c->duration_s, INFINITY,
                          -INFINITY);
        if (out)
            *out = r;
        else
            gls_invert_result_free(r);
    }
    return sc;
}

/* Item 1: Ps at the resolution of the cycles (issue 12's bars). */
static void check_fast_changes(void)
{
    static const struct {
        const char *name, *what;
        double bar_ps;
    } bars[] = {
        {"tremor5", "Ps tremor +-20 % at 5 Hz", 0.03},
        {"tremor10", "Ps tremor +-10 % at 10 Hz", 0.03},
        {"step30", "Ps step 8 -> 16 cm H2O in 30 ms", 0.02},
        {"vibrato5", "vibrato 5 Hz (Q +-3 %) at constant Ps", 0.015},
        {"vibrato6", "vibrato 6 Hz (Q +-3 %) at constant Ps", 0.015},
        {"glide", "the Fig. 3 glide (verify's bars: Q 0.3 %)", 0.015},
    };
    for (size_t i = 0; i < sizeof bars / sizeof bars[0]; i++) {
        const ic_scores sc = run_case(bars[i].name, NULL);
        CHECK(sc.med_ps <= bars[i].bar_ps && sc.med_q <= 0.003,
              "%s: median |dPs|/Ps %.2f %% <= %.1f %% (95th %.2f %%), |dQ|/Q %.3f %%, "
              "swing of ln Ps kept %.3f", bars[i].what, 100 * sc.med_ps,
              100 * bars[i].bar_ps, 100 * sc.p95_ps, 100 * sc.med_q, sc.swing_ps);
    }
    /* The tremor's swing is kept (it was 0.43 at 5 Hz and 0.07 at 10 Hz
     * with the fixed prior). */
    const ic_scores t5 = run_case("tremor5", NULL), t10 = run_case("tremor10", NULL);
    CHECK(t5.swing_ps > 0.9 && t10.swing_ps > 0.7,
          "tremor swing kept: %.3f at 5 Hz (> 0.9), %.3f at 10 Hz (> 0.7)", t5.swing_ps,
          t10.swing_ps);
}

/* Item 2: a phonation gap (Ps 10 -> 0 in 5 ms, 0 for hold_s, back in 5
 * ms from 0.2 s). The frames without phonation are those where the
 * noise-free truth's swing within half a period of the frame is below a
 * tenth of its median swing (the folds still): each must be flagged, no
 * frame more than 20 ms from the gap may be, and outside the gap +- 20 ms
 * Q and Ps must meet verify's bars (median 0.3 %, 1.5 %). */
static void check_gap(const char *name)
{
    const ic_case *c = NULL;
    for (size_t i = 0; i < NCASES; i++)
        if (strcmp(cases[i].name, name) == 0)
            c = &cases[i];
    gls_invert_result *r = NULL;
    gls_diag d;
    if (!c || ic_run(c, 1, &r, &d) != GLS_OK) {
        CHECK(0, "%s: inverts (%s)", name, d.message);
        return;
    }
    gls_schedule *s = ic_schedule(c);
    gls_simulate_output *truth = s ? tu_simulate(s, c->fs_hz, c->duration_s, 0.2) : NULL;
    const double g0 = c->par[2], g1 = c->par[2] + c->par[3] + 2 * c->par[4];
    size_t still = 0, missed = 0, far = 0;
    if (truth) {
        const double *x = truth->edge_m[0];
        const long half = lround(0.5 * c->fs_hz / 176.0); /* Q 1.3: 176 Hz */
        double *sw = malloc(2 * r->nframes * sizeof *sw), *srt = sw + r->nframes;
        for (size_t k = 0; k < r->nframes; k++) {
            const long i0 = lround(r->t_s[k] * c->fs_hz);
            double lo = INFINITY, hi = -INFINITY;
            for (long i = i0 - half; i <= i0 + half; i++)
                if (i >= 0 && i < (long)truth->n)
                    lo = fmin(lo, x[i]), hi = fmax(hi, x[i]);
            sw[k] = srt[k] = hi - lo;
        }
        qsort(srt, r->nframes, sizeof *srt, ic_cmp);
        const double bar = 0.1 * srt[r->nframes / 2];
        for (size_t k = 0; k < r->nframes; k++) {
            const int flagged = (r->flags[k] & GLS_FRAME_UNVOICED) != 0;
            if (sw[k] < bar) {
                still++;
                missed += !flagged;
            }
            if (flagged && (r->t_s[k] < g0 - 0.02 || r->t_s[k] > g1 + 0.02))
                far++;
        }
        free(sw);
    }
    CHECK(truth && still >= 2 && missed == 0 && far == 0,
          "%s: %zu frames without phonation in the truth, %zu of them not flagged; "
          "%zu frames flagged unvoiced beyond the gap +- 20 ms; note: %s", name, still,
          missed, far, r->note);
    const ic_scores sc = ic_score(c, r, 0.05 * c->duration_s, 0.95 * c->duration_s,
                                  g0 - 0.02, g1 + 0.02);
    CHECK(sc.med_q <= 0.003 && sc.med_ps <= 0.015,
          "%s: outside the gap +- 20 ms, median |dQ|/Q %.3f %% <= 0.3 %%, |dPs|/Ps "
          "%.2f %% <= 1.5 %% (95th %.2f %%, %.2f %%)", name, 100 * sc.med_q,
          100 * sc.med_ps, 100 * sc.p95_q, 100 * sc.p95_ps);
    gls_simulate_output_free(truth);
    gls_schedule_free(s);
    gls_invert_result_free(r);
}

/* Item 4: on 50 noisy realisations of one glide (seeds 1-50), the
 * fraction of the frames in the central 90 % whose truth lies inside the
 * 95 % interval, for Q and for Ps. */
static void coverage(const char *name, unsigned seeds, double *cov_q, double *cov_ps,
                     double *width_q, double *width_ps)
{
    const ic_case *c = NULL;
    for (size_t i = 0; i < NCASES; i++)
        if (strcmp(cases[i].name, name) == 0)
            c = &cases[i];
    size_t nq = 0, np = 0, inq = 0, inp = 0;
    double wq = 0.0, wp = 0.0;
    for (unsigned seed = 1; c && seed <= seeds; seed++) {
        gls_invert_result *r = NULL;
        gls_diag d;
        if (ic_run(c, seed, &r, &d) != GLS_OK)
            continue;
        for (size_t k = 0; k < r->nframes; k++) {
            const double t = r->t_s[k];
            if (t < 0.05 * c->duration_s || t > 0.95 * c->duration_s)
                continue;
            double q, ps;
            c->truth(c->par, t, &q, &ps);
            ps *= GLS_PA_PER_CMH2O;
            nq++, np++; /* a frame without an interval counts as a miss */
            if (r->q_lo[k] <= q && q <= r->q_hi[k]) {
                inq++;
                wq += 0.5 * (r->q_hi[k] - r->q_lo[k]) / r->q[k];
            }
            if (r->ps_lo_pa[k] <= ps && ps <= r->ps_hi_pa[k]) {
                inp++;
                wp += 0.5 * (r->ps_hi_pa[k] - r->ps_lo_pa[k]) / r->ps_pa[k];
            }
        }
        gls_invert_result_free(r);
    }
    *cov_q = nq ? (double)inq / (double)nq : 0.0;
    *cov_ps = np ? (double)inp / (double)np : 0.0;
    *width_q = inq ? wq / (double)inq : NAN;
    *width_ps = inp ? wp / (double)inp : NAN;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc > 1 && strcmp(argv[1], "report") == 0) {
        report(argc > 2 ? argv[2] : NULL);
        double cq, cp, wq, wp;
        coverage("glide", argc > 3 ? (unsigned)atoi(argv[3]) : 10, &cq, &cp, &wq, &wp);
        printf("coverage: Q %.5f (half-width %.3f %%), Ps %.5f (half-width %.3f %%)\n",
               cq, 100 * wq, cp, 100 * wp);
        report_burst(1.5, 0.03);
        report_burst(0.6, 0.03);
        report_burst(1.5, 0.01);
        report_burst(0.6, 0.01);
        return 0;
    }
    check_status();
    check_fast_changes();
    check_gap("gap20");
    check_gap("gap30");
    /* Item 4, the bar: on 50 noisy realisations of the Fig. 3
     * glide, the 95 % intervals hold the truth at 90-98 % of the frames.
     * The frames of one recording are correlated (the intervals come
     * from one smoothing), so the fraction's own spread is about
     * sqrt(0.05 0.95 / (50 x 5)) = 1.4 points: the band is 95 +- 2-3 of
     * them, as the issue states it. */
    double cq, cp, wq, wp;
    coverage("glide", 50, &cq, &cp, &wq, &wp);
    CHECK(cq >= 0.90 && cq <= 0.98 && cp >= 0.90 && cp <= 0.98,
          "coverage of the 95 %% intervals over 50 seeds: Q %.4f, Ps %.4f (90-98 %%); "
          "mean half-widths Q %.3f %%, Ps %.3f %%", cq, cp, 100 * wq, 100 * wp);
    return tu_finish();
}
