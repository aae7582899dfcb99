/* The time-dependent fit on synthetic recordings with known Q(t), Ps(t): honest status
 * (converged means the fit's bars hold, the flags and the status agree),
 * Ps tremor and steps, vibrato, phonation gaps. `test_invert_status
 * report` prints every case's scores instead of checking. */
#include <gsl/gsl_errno.h>
#include <string.h>

#include "invert_cases.h"

static const ic_case cases[] = {
    {"glide", ic_glide, {0.27}, 0.27, 3704, 0.01, 0.02, 0, 0},
    {"tremor2", ic_tremor, {1.3, 10, 0.2, 2}, 0.6, 4000, 0.01, 0.02, 0, 0},
    {"tremor5", ic_tremor, {1.3, 10, 0.2, 5}, 0.6, 4000, 0.01, 0.02, 0, 0},
    {"tremor10", ic_tremor, {1.3, 10, 0.1, 10}, 0.6, 4000, 0.01, 0.02, 0, 0},
    {"tremor10x20", ic_tremor, {1.3, 10, 0.2, 10}, 0.6, 4000, 0.01, 0.02, 0, 0},
    {"step18", ic_step, {1.3, 8, 16, 0.2, 0.018}, 0.4, 4000, 0.01, 0.02, 0, 0},
    {"step30", ic_step, {1.3, 8, 16, 0.2, 0.030}, 0.4, 4000, 0.01, 0.02, 0, 0},
    {"vibrato5", ic_vibrato, {1.3, 10, 0.03, 5}, 0.6, 4000, 0.01, 0.02, 0, 0},
    {"vibrato6", ic_vibrato, {1.3, 10, 0.03, 6}, 0.6, 4000, 0.01, 0.02, 0, 0},
    {"gap20", ic_gap, {1.3, 10, 0.2, 0.020, 0.005}, 0.45, 4000, 0.01, 0.02, 0, 0},
    {"gap30", ic_gap, {1.3, 10, 0.2, 0.030, 0.005}, 0.45, 4000, 0.01, 0.02, 0, 0},
};
#define NCASES (sizeof cases / sizeof cases[0])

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
               ic_count_flags(r, ~0u), r->nframes, r->converged ? "converged" : "NOT: ",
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

/* The stationary recording the bursts are cut into (Q 1.3, Ps 10). */
static const ic_case burst_case = {"burst", ic_tremor, {1.3, 10, 0, 1}, 0.4, 4000,
                                   0.01, 0.02, 0, 0};

static void report_burst(double gain, double len)
{
    size_t n = 0;
    double *right = NULL;
    double *x = ic_burst_record(&burst_case, gain, 0.2, len, &n, &right);
    gls_invert_result *r = NULL;
    gls_diag d;
    if (ic_invert(x, n, 4000, NULL, &r, &d) == GLS_OK) {
        printf("burst x%.2f %.0f ms: %s %s; %zu flagged; note %s\n", gain, 1e3 * len,
               r->converged ? "converged" : "NOT", r->status, ic_count_flags(r, ~0u), r->note);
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
        CHECK(r->converged && r->status[0] == '\0' && ic_count_flags(r, ~0u) == 0,
              "glide: converged, status '%s', %zu frames flagged", r->status,
              ic_count_flags(r, ~0u));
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
    gls_invert_options o = tu_invert_options();
    o.method = gls_invert_method_paper;
    o.paper.max_iterations = 40;
    gls_diag_clear(&d);
    CHECK(ic_invert(x, n, 3704, &o, &r, &d) == GLS_OK, "paper, 40 iterations (%s)",
          d.message);
    if (r) {
        CHECK(!r->converged && strstr(r->status, "paper method's own test") &&
                  status_count(r, "outside the method's own thresholds") ==
                      ic_count_flags(r, GLS_FRAME_UNFIT) &&
                  ic_count_flags(r, GLS_FRAME_UNFIT) > 0 && isfinite(r->phase_rms_cycles),
              "paper stopped early: status '%s', %zu frames unfit, phase rms %.4f",
              r->status, ic_count_flags(r, GLS_FRAME_UNFIT), r->phase_rms_cycles);
    }
    gls_invert_result_free(r);
    free(x);
    /* An envelope the model cannot follow: a 30 ms burst of 1.5 times the
     * amplitude from 0.2 s. */
    double *right = NULL;
    x = ic_burst_record(&burst_case, 1.5, 0.2, 0.03, &n, &right);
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
                      ic_count_flags(r, GLS_FRAME_ENV_MISFIT),
              "burst: not converged (%s); %zu frames flagged within 0.1 s of "
              "the burst, %zu elsewhere; note: %s", r->status, near, far, r->note);
    }
    gls_invert_result_free(r);
    free(x);
}

/* Inverts case name (seed 1) and scores it over the central 90 %. */
static ic_scores run_case(const char *name, gls_invert_result **out)
{
    ic_scores sc = {INFINITY, INFINITY, INFINITY, INFINITY, NAN, 0, NAN, NAN};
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

/* Item 1: Ps at the resolution of the cycles (the time-dependent fit's bars). */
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

/* Median |dPs|/Ps of case c at seed with Ps's resolution forced to res
 * (GLS_PS_RESOLUTION_*), and the resolution the fit reports. */
static double ps_error_with(const ic_case *c, unsigned long seed, int res, int *used)
{
    gls_invert_options o = tu_invert_options();
    o.ps_resolution = res;
    gls_invert_result *r = NULL;
    gls_diag d;
    double e = INFINITY;
    *used = -1;
    if (ic_run_with(c, seed, &o, &r, &d) == GLS_OK) {
        e = ic_score(c, r, 0.05 * c->duration_s, 0.95 * c->duration_s, INFINITY, -INFINITY)
                .med_ps;
        *used = r->ps_resolution;
    }
    gls_invert_result_free(r);
    return e;
}

/* Window or cycles (docs/inversion.md): the window where the recording
 * changes slowly, which the cycles' noise cannot beat there (the Fig. 3
 * glide: Ps / Q runs 8 -> 7.5 along it); the cycles where Ps changes
 * within the window (tremor, a step) or Q does at constant Ps (vibrato),
 * which the window cannot follow. Each measured against the other
 * resolution forced, over seeds. */
/* The options and the result carry their layout's size: options of
 * another layout are refused with a message, before any work; a result
 * says the size of the structure it is. */
static void check_layout_fence(void)
{
    size_t n = 0;
    double *x = ic_record(&cases[0], 1, &n);
    gls_invert_options o = tu_invert_options();
    gls_invert_result *r = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(o.struct_size == sizeof o, "default options' struct_size %zu, sizeof %zu",
          o.struct_size, sizeof o);
    o.struct_size = sizeof o - 8;
    const gls_status st = ic_invert(x, n, 3704, &o, &r, &d);
    CHECK(st == GLS_EINVAL && !r && strstr(d.message, "gls_invert_default_options"),
          "options of another layout: status %d, message '%s'", (int)st, d.message);
    gls_invert_result_free(r);
    r = NULL;
    o.struct_size = sizeof o;
    gls_diag_clear(&d);
    CHECK(ic_invert(x, n, 3704, &o, &r, &d) == GLS_OK && r &&
              r->struct_size == sizeof *r,
          "result struct_size %zu, sizeof %zu (%s)", r ? r->struct_size : 0, sizeof *r,
          d.message);
    gls_invert_result_free(r);
    free(x);
}

static void check_resolution(void)
{
    static const char *const fast[] = {"tremor5", "tremor10", "step30", "vibrato5"};
    const ic_case *g = ic_case_named(cases, NCASES, "glide");
    double auto_sum = 0.0, cyc_sum = 0.0;
    unsigned window_chosen = 0;
    const unsigned seeds = 6;
    for (unsigned long seed = 1; seed <= seeds; seed++) {
        int used = 0, used_c = 0;
        auto_sum += ps_error_with(g, seed, GLS_PS_RESOLUTION_AUTO, &used);
        cyc_sum += ps_error_with(g, seed, GLS_PS_RESOLUTION_CYCLES, &used_c);
        window_chosen += used == GLS_PS_RESOLUTION_WINDOW;
    }
    CHECK(window_chosen >= seeds - 1 && auto_sum < 0.85 * cyc_sum,
          "the Fig. 3 glide: the window chosen at %u of %u seeds; mean median "
          "|dPs|/Ps %.3f %% (auto) against %.3f %% with the cycles forced "
          "(at least 15 %% better)", window_chosen, seeds, 100 * auto_sum / seeds,
          100 * cyc_sum / seeds);
    for (size_t i = 0; i < sizeof fast / sizeof fast[0]; i++) {
        const ic_case *c = ic_case_named(cases, NCASES, fast[i]);
        int used = 0, used_w = 0;
        const double ea = ps_error_with(c, 1, GLS_PS_RESOLUTION_AUTO, &used);
        const double ew = ps_error_with(c, 1, GLS_PS_RESOLUTION_WINDOW, &used_w);
        CHECK(used == GLS_PS_RESOLUTION_CYCLES && used_w == GLS_PS_RESOLUTION_WINDOW &&
                  ea < 0.5 * ew,
              "%s: the cycles chosen (%s); median |dPs|/Ps %.2f %%, with the "
              "window forced %.2f %% (at least twice as far off)", c->name,
              gls_invert_ps_resolution_name(used), 100 * ea, 100 * ew);
    }
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    /* The time-dependent machinery's bars below were set on the seed's
     * lower-mass edge and hold there; the gap's glides are checked by
     * test_invert, test_invert_asym and verify. */
    tu_set_observable(GLS_OBSERVABLE_LOWER);
    if (argc > 1 && strcmp(argv[1], "report") == 0) {
        report(argc > 2 ? argv[2] : NULL);
        const ic_coverage_scores cv =
            ic_coverage(&cases[0], argc > 3 ? (unsigned)atoi(argv[3]) : 10);
        printf("coverage: Q %.5f (half-width %.3f %%), Ps %.5f (half-width %.3f %%)\n",
               cv.q, 100 * cv.width_q, cv.ps, 100 * cv.width_ps);
        report_burst(1.5, 0.03);
        report_burst(0.6, 0.03);
        report_burst(1.5, 0.01);
        report_burst(0.6, 0.01);
        return 0;
    }
    check_status();
    check_fast_changes();
    check_resolution();
    check_layout_fence();
    ic_check_gap(ic_case_named(cases, NCASES, "gap20"));
    ic_check_gap(ic_case_named(cases, NCASES, "gap30"));
    /* The intervals' bar: on 50 noisy realisations of the Fig. 3
     * glide, the 95 % intervals hold the truth at 90-98 % of the frames.
     * The frames of one recording are correlated (the intervals come
     * from one smoothing), so the fraction's own spread is about
     * sqrt(0.05 0.95 / (50 x 5)) = 1.4 points: the band is 95 +- 2-3 of
     * them, as the bar states it. */
    const ic_coverage_scores cv = ic_coverage(ic_case_named(cases, NCASES, "glide"), 50);
    CHECK(cv.q >= 0.90 && cv.q <= 0.98 && cv.ps >= 0.90 && cv.ps <= 0.98,
          "coverage of the 95 %% intervals over 50 seeds: Q %.4f, Ps %.4f (90-98 %%); "
          "mean half-widths Q %.3f %%, Ps %.3f %%", cv.q, cv.ps, 100 * cv.width_q,
          100 * cv.width_ps);
    return tu_finish();
}
