/* glissando verify: the seed's synthetic verification (its Fig. 3). A known
 * pitch raise is simulated, made to look like a camera's recording,
 * inverted, and the estimate compared with the truth. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands.h"
#include "glissando/invert_traj.h"
#include "glissando/signal.h"
#include "glissando/camera.h"
#include "glissando/simulate.h"
#include "glissando/plot.h"
#include "invert_out.h"

typedef struct {
    const char *name;
    const char *what;
    double fs_hz, duration_s;
    double q0, q1, ps0, ps1;   /* cm H2O */
    gls_ramp ramp;
    double noise_mm, quant_mm;
    double bar_q, bar_ps, bar_corr; /* fast method's bars */
} verify_case;

static const verify_case cases[] = {
    {"fig3", "seed Fig. 3 analogue: Q 1 -> 2, Ps 8 -> 15 cm H2O, 3704 Hz",
     3704.0, 0.27, 1.0, 2.0, 8.0, 15.0, GLS_RAMP_COSINE, 0.01, 0.02,
     0.003, 0.015, 0.98},
    {"female", "female-like raise 200 -> 500 Hz: Q 1.5 -> 3.7, Ps 8 -> 15",
     3704.0, 0.27, 1.5, 3.7, 8.0, 15.0, GLS_RAMP_COSINE, 0.01, 0.02,
     0.003, 0.015, 0.98},
    {"stationary", "stationary segment: Q 1.3, Ps 10 cm H2O, 4000 Hz",
     4000.0, 0.27, 1.3, 1.3, 10.0, 10.0, GLS_RAMP_LINEAR, 0.01, 0.02,
     0.003, 0.015, 0.98},
    {"coarse", "coarse noisy camera: the Fig. 3 glide at 2000 Hz, "
     "0.03 mm noise, 0.05 mm pixels",
     2000.0, 0.27, 1.0, 2.0, 8.0, 15.0, GLS_RAMP_COSINE, 0.03, 0.05,
     0.005, 0.04, 0.95},
};

typedef struct {
    double med_q, p95_q, med_ps, p95_ps, corr;
    double cov_ps, cov_rel; /* the 95 % intervals' coverage of Ps, ps_rel */
    unsigned long sims;
    double elapsed_s;
    int converged, pass;
} verify_result;

static int make_dir(const char *path)
{
    if (mkdir(path, 0755) == 0)
        return 0;
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode) ? 0 : -1;
}

/* Seed Fig. 3: truth against estimate for f0, Q and Ps, into dir (its
 * files in batch). */
static int verify_figure(const char *dir, const gls_schedule *truth,
                         const gls_invert_result *r, gls_output_batch *batch)
{
    const size_t n = r->nframes;
    double *truth_q = malloc(2 * n * sizeof *truth_q);
    if (!truth_q) {
        cli_error("verify: out of memory for the figure");
        return CLI_DATA;
    }
    double *truth_ps = truth_q + n;
    for (size_t k = 0; k < n; k++) {
        gls_schedule_value v;
        gls_schedule_eval(truth, r->t_s[k], NULL, &v);
        truth_q[k] = v.q;
        truth_ps[k] = v.ps_pa;
    }
    gls_plot_verify_data figure_data;
    memset(&figure_data, 0, sizeof figure_data);
    figure_data.truth_f0 = (gls_plot_curve){n, r->t_s, r->f0_exp_hz};
    figure_data.est_f0 = (gls_plot_curve){n, r->t_s, r->f0_model_hz};
    figure_data.truth_q = (gls_plot_curve){n, r->t_s, truth_q};
    figure_data.est_q = (gls_plot_curve){n, r->t_s, r->q};
    figure_data.truth_ps = (gls_plot_curve){n, r->t_s, truth_ps};
    figure_data.est_ps = (gls_plot_curve){n, r->t_s, r->ps_pa};
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_figure *f = NULL;
    gls_status st = gls_plot_verify(&figure_data, &f, &diag);
    if (st == GLS_OK)
        st = gls_figure_save(f, dir, GLS_PLOT_PNG | GLS_PLOT_SVG | GLS_PLOT_PDF,
                             batch, &diag);
    gls_figure_free(f);
    free(truth_q);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "verify --plot");
        return CLI_DATA;
    }
    return CLI_OK;
}

static int run_case(const verify_case *c, const gls_invert_method_type *method,
                    int observable, unsigned long seed, const char *out_dir, int plot,
                    gls_output_batch *batch, verify_result *scores)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_model_params p = gls_model_params_standard();
    gls_schedule *truth = NULL;
    gls_simulate_output *sim = NULL;
    gls_invert_result *res = NULL;
    double *x = NULL, *work = NULL, *err_q = NULL, *err_ps = NULL;
    int rc = CLI_DATA;
    gls_status st = gls_schedule_alloc_ramp(
        &truth, c->duration_s, c->q0, c->q1, c->ps0 * GLS_PA_PER_CMH2O,
        c->ps1 * GLS_PA_PER_CMH2O, 1.0, c->ramp, &diag);
    gls_simulate_options so = gls_simulate_default_options();
    so.fs_hz = c->fs_hz;
    so.duration_s = c->duration_s;
    so.warmup_s = 0.2;
    if (st == GLS_OK)
        st = gls_simulate_output_alloc(&sim, gls_simulate_samples(&so));
    if (st == GLS_OK)
        st = gls_simulate(&p, truth, &so, sim, NULL, &diag);
    if (st == GLS_OK) {
        x = malloc(sim->n * sizeof *x);
        if (!x)
            st = GLS_ENOMEM;
    }
    if (st == GLS_OK) {
        gls_simulate_observed(sim, observable, GLS_SIDE_LEFT, x);
        st = gls_camera_apply(x, sim->n, c->noise_mm * 1e-3, c->quant_mm * 1e-3,
                              seed);
    }
    if (st == GLS_OK) {
        gls_signal_options analysis = gls_signal_default_options();
        analysis.hop_s = 0.0; /* the method's frames */
        gls_invert_options options = gls_invert_default_options();
        options.method = method;
        options.observable = observable;
        /* The standard model simulated here: its tissue and its mm are
         * known exactly. */
        options.ps_scale.tissue_scale = 1.0;
        options.ps_scale.calibration = GLS_CALIBRATION_EXACT;
        st = gls_invert_signal(c->fs_hz, sim->n, x, NULL, &options, &analysis,
                               &res, NULL, &diag);
    }
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, c->name);
        goto out;
    }
    work = malloc(3 * res->nframes * sizeof *work);
    if (!work) {
        cli_error("verify: out of memory");
        goto out;
    }
    err_q = work + res->nframes;
    err_ps = work + 2 * res->nframes;
    /* ps_rel's truth: the true Ps over its mean at the fitted frames. */
    double true_mean = 0.0;
    size_t nf = 0;
    for (size_t k = 0; k < res->nframes; k++) {
        gls_schedule_value v;
        gls_schedule_eval(truth, res->t_s[k], NULL, &v);
        if (isfinite(res->ps_rel[k])) {
            true_mean += v.ps_pa;
            nf++;
        }
    }
    true_mean = nf ? true_mean / (double)nf : NAN;
    size_t m = 0, in_ps = 0, in_rel = 0, n_iv = 0;
    for (size_t k = 0; k < res->nframes; k++) {
        const double t = res->t_s[k];
        if (t < 0.05 * c->duration_s || t > 0.95 * c->duration_s)
            continue;
        gls_schedule_value v;
        gls_schedule_eval(truth, t, NULL, &v);
        if (res->ps_lo_pa && isfinite(res->ps_lo_pa[k])) {
            const double tr = v.ps_pa / true_mean;
            n_iv++;
            in_ps += res->ps_lo_pa[k] <= v.ps_pa && v.ps_pa <= res->ps_hi_pa[k];
            in_rel += res->ps_rel_lo[k] <= tr && tr <= res->ps_rel_hi[k];
        }
        /* An unfitted frame counts as a full miss. */
        err_q[m] = isfinite(res->q[k]) ? fabs(res->q[k] / v.q - 1.0) : INFINITY;
        err_ps[m] = isfinite(res->ps_pa[k]) ? fabs(res->ps_pa[k] / v.ps_pa - 1.0)
                                        : INFINITY;
        m++;
    }
    if (gls_signal_median(err_q, m, work, &scores->med_q) != GLS_OK ||
        gls_signal_percentile(err_q, m, 95.0, work, &scores->p95_q) != GLS_OK ||
        gls_signal_median(err_ps, m, work, &scores->med_ps) != GLS_OK ||
        gls_signal_percentile(err_ps, m, 95.0, work, &scores->p95_ps) != GLS_OK) {
        cli_error("verify: %s: no frame in the central 90 %%", c->name);
        goto out;
    }
    scores->cov_ps = n_iv ? (double)in_ps / (double)n_iv : NAN;
    scores->cov_rel = n_iv ? (double)in_rel / (double)n_iv : NAN;
    scores->corr = res->correlation;
    scores->sims = res->simulations;
    scores->elapsed_s = res->elapsed_s;
    scores->converged = res->converged;
    /* The cases' bars hold the fast method to the truth; the others to
     * the seed's figure (correlation). */
    scores->pass = method == gls_invert_method_fast
                   ? scores->med_q <= c->bar_q && scores->med_ps <= c->bar_ps &&
                         scores->corr >= c->bar_corr
                   : scores->corr >= 0.96;
    rc = CLI_OK;
    if (out_dir) {
        char dir[1024], params[1100], fit[1100], sum[1100], rec[1100];
        snprintf(dir, sizeof dir, "%s/%s", out_dir, c->name);
        if (make_dir(out_dir) != 0 || make_dir(dir) != 0) {
            cli_error("verify: cannot create %s", dir);
            rc = CLI_DATA;
            goto out;
        }
        snprintf(params, sizeof params, "%s/params.csv", dir);
        snprintf(fit, sizeof fit, "%s/fit.csv", dir);
        snprintf(sum, sizeof sum, "%s/summary.json", dir);
        snprintf(rec, sizeof rec, "%s/recording.csv", dir);
        const char *keys[] = {"median_rel_err_q", "p95_rel_err_q",
                              "median_rel_err_ps", "p95_rel_err_ps"};
        const double vals[] = {scores->med_q, scores->p95_q, scores->med_ps, scores->p95_ps};
        const invert_extra extra = {4, keys, vals};
        invert_outputs o = {params, fit, sum, plot ? dir : NULL, NULL, rec,
                            "left", gls_invert_method_name(method), NULL, NULL, 0,
                            batch, 0};
        rc = invert_write_outputs(&o, res, &extra);
        if (rc == CLI_OK && plot)
            rc = invert_check_extras(&o);
        if (rc == CLI_OK && plot)
            rc = invert_write_extras(&o, res);
        if (rc == CLI_OK && plot)
            rc = verify_figure(dir, truth, res, batch);
    }
out:
    free(work);
    free(x);
    gls_invert_result_free(res);
    gls_simulate_output_free(sim);
    gls_schedule_free(truth);
    return rc;
}

/* Case c over draws camera draws (seeds seed, seed + 1, ...) into *out:
 * per draw as run_case, then the medians of the errors, the correlation,
 * the simulations and the time, the mean of the coverage (pooled over the
 * draws' frames, which are as many each), and the bars on the medians. */
static int run_draws(const verify_case *c, const gls_invert_method_type *method,
                     int observable, unsigned long seed, size_t draws, const char *out_dir,
                     int plot, gls_output_batch *batch, verify_result *out)
{
    memset(out, 0, sizeof *out);
    if (draws == 1)
        return run_case(c, method, observable, seed, out_dir, plot, batch, out);
    double *v = malloc(8 * draws * sizeof *v);
    if (!v) {
        cli_error("verify: out of memory");
        return CLI_DATA;
    }
    double cov_ps = 0.0, cov_rel = 0.0;
    int converged = 1;
    for (size_t d = 0; d < draws; d++) {
        verify_result r;
        memset(&r, 0, sizeof r);
        if (run_case(c, method, observable, seed + d, NULL, 0, batch, &r) != CLI_OK) {
            free(v);
            return CLI_DATA;
        }
        v[d] = r.med_q;
        v[draws + d] = r.p95_q;
        v[2 * draws + d] = r.med_ps;
        v[3 * draws + d] = r.p95_ps;
        v[4 * draws + d] = r.corr;
        v[5 * draws + d] = (double)r.sims;
        v[6 * draws + d] = r.elapsed_s;
        cov_ps += r.cov_ps;
        cov_rel += r.cov_rel;
        converged &= r.converged;
    }
    double med[7];
    for (size_t i = 0; i < 7; i++)
        if (gls_signal_median(v + i * draws, draws, v + 7 * draws, &med[i]) != GLS_OK)
            med[i] = NAN;
    out->med_q = med[0];
    out->p95_q = med[1];
    out->med_ps = med[2];
    out->p95_ps = med[3];
    out->corr = med[4];
    out->sims = isfinite(med[5]) ? (unsigned long)lround(med[5]) : 0;
    out->elapsed_s = med[6];
    out->cov_ps = cov_ps / (double)draws;
    out->cov_rel = cov_rel / (double)draws;
    out->converged = converged;
    out->pass = method == gls_invert_method_fast
                    ? out->med_q <= c->bar_q && out->med_ps <= c->bar_ps &&
                          out->corr >= c->bar_corr
                    : out->corr >= 0.96;
    free(v);
    return CLI_OK;
}

static const char verify_usage[] =
    "usage: glissando verify [--case NAME] [--method fast|paper] [--draws N]\n"
    "                        [--out DIR [--plot]]\n";

static const char verify_description[] =
    "Simulates known glides with camera-like noise and pixel quantisation,\n"
    "inverts them, and compares Q(t) and Ps(t) with the truth over the\n"
    "central 90 % of each recording. Prints a table; exits 1 if a case\n"
    "misses its bars (median |dQ|/Q, median |dPs|/Ps, correlation).\n";

int cmd_verify(int argc, char **argv, gls_output_batch *batch)
{
    const char *only = NULL, *out_dir = NULL, *method_name = "fast", *obs_name = NULL;
    unsigned long seed = 1, draws = 1;
    int plot = 0;
    const cli_option options[] = {
        {CLI_OPTION("--case", CLI_OPT_STRING, &only, "NAME",
         "one case (default: all): fig3, female, stationary, coarse")},
        {CLI_OPTION("--method", CLI_OPT_STRING, &method_name, "M",
         "fast (default) or paper (the seed's scheme)")},
        {CLI_OPTION("--observable", CLI_OPT_STRING, &obs_name, "O",
         "what the recordings are and the fit compares: gap (default) or lower "
         "(the seed's lower-mass edge)")},
        {CLI_OPTION("--seed", CLI_OPT_ULONG, &seed, "N", "noise seed (default 1)")},
        {CLI_OPTION("--draws", CLI_OPT_ULONG, &draws, "N",
         "camera draws per case, seeds N.. on (default 1): the errors, correlation "
         "and bars are the draws' medians, the coverage their mean (one draw's "
         "coverage is no calibration: its errors are a smooth wave over the glide)")},
        {CLI_OPTION("--out", CLI_OPT_STRING, &out_dir, "DIR",
         "write each case's parameters, fit and summary into DIR/NAME/")},
        {CLI_OPTION("--plot", CLI_OPT_FLAG, &plot, NULL,
         "with --out, also the figures (the seed's Figs. 3-6)")},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"verify", verify_usage, verify_description,
                                   options, NULL, 0, NULL};
    const int parsed = cli_parse(&spec, argc, argv, NULL, NULL);
    if (parsed != CLI_CONTINUE)
        return parsed;
    const gls_invert_method_type *method = NULL;
    if (invert_parse_method(method_name, &method) != CLI_OK)
        return CLI_USAGE;
    int observable = gls_invert_default_options().observable;
    if (obs_name && gls_observable_parse(obs_name, &observable) != GLS_OK) {
        cli_error("--observable '%s': give gap or lower", obs_name);
        return CLI_USAGE;
    }
    if (draws < 1 || draws > 1000) {
        cli_error("--draws %lu: give 1 to 1000", draws);
        return CLI_USAGE;
    }
    if (draws > 1 && out_dir) {
        cli_error("verify: --out writes one draw's files; it takes no --draws");
        return CLI_USAGE;
    }
    if (plot && !out_dir) {
        cli_error("verify: --plot needs --out DIR");
        return CLI_USAGE;
    }
    const size_t ncase = sizeof cases / sizeof cases[0];
    int found = !only;
    for (size_t i = 0; i < ncase && !found; i++)
        found = strcmp(only, cases[i].name) == 0;
    if (!found) {
        cli_error("verify: no case '%s' (fig3, female, stationary, coarse)", only);
        return CLI_USAGE;
    }
    int all_pass = 1;
    printf("%-11s %9s %9s %9s %9s %8s %6s %6s %6s %9s  %s\n", "case", "med dQ/Q",
           "p95 dQ/Q", "med dPs", "p95 dPs", "corr", "cov Ps", "cov rel", "sims", "time ms",
           "result");
    for (size_t i = 0; i < ncase; i++) {
        if (only && strcmp(only, cases[i].name) != 0)
            continue;
        verify_result scores;
        if (run_draws(&cases[i], method, observable, seed, (size_t)draws, out_dir, plot,
                      batch, &scores) != CLI_OK)
            return CLI_DATA;
        printf("%-11s %8.3f%% %8.3f%% %8.3f%% %8.3f%% %8.4f %6.2f %7.2f %6lu %9.1f  %s%s\n",
               cases[i].name, 100 * scores.med_q, 100 * scores.p95_q, 100 * scores.med_ps,
               100 * scores.p95_ps, scores.corr, scores.cov_ps, scores.cov_rel, scores.sims,
               1e3 * scores.elapsed_s,
               scores.pass ? "pass" : "FAIL", scores.converged ? "" : " (not converged)");
        fflush(stdout);
        all_pass &= scores.pass;
    }
    if (method == gls_invert_method_fast)
        printf("bars (fast): median |dQ|/Q <= 0.3 %%, median |dPs|/Ps <= 1.5 %%, "
               "corr >= 0.98; coarse: 0.5 %%, 4 %%, 0.95; cov: the fraction of the "
               "central frames whose 95 %% interval holds the truth\n");
    else
        printf("bar (paper): corr >= 0.96 (the seed's figure)\n");
    if (!all_pass) {
        fprintf(stderr, "glissando: verify: a case missed its bars\n");
        return CLI_DATA;
    }
    return CLI_OK;
}
