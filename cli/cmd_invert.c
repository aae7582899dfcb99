/* glissando invert: Q(t), m(t), k(t) and Ps(t) from an edge trajectory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/invert.h"
#include "glissando/invert_traj.h"
#include "glissando/io.h"
#include "glissando/pipeline.h"
#include "glissando/traj.h"
#include "invert_out.h"

/* What the command line asked for. */
typedef struct {
    const char *input, *output, *fit, *summary, *method, *plot_dir, *wav;
    const char *rest; /* --rest-opening: "fit" or mm^2 */
    int side;     /* index into side_names, or -1: both sides when
                     present, else the one there is */
    int have_hop; /* --hop given (else the method's default) */
    const char *observable; /* --observable: gap, lower (edge); NULL: the
                               recording's stated one, else the default */
    int fit_kind; /* index into fit_kind_names: GLS_FIT_KIND_* */
    int ps_resolution; /* index into ps_resolution_names: GLS_PS_RESOLUTION_* */
    const char *ps_reference; /* --ps-reference P[+-SD%][@T1:T2] */
    int ps_scale;      /* index into ps_scale_names: GLS_PS_SCALE_* */
    int mass_rule;     /* index into mass_rule_names: GLS_MASS_RULE_* */
    int calibration;   /* index into calibration_names: GLS_CALIBRATION_* */
    gls_invert_options options;
    gls_signal_options analysis;
} invert_args;

/* --side's choices, in the order of gls_invert_side (glissando/invert_traj.h). */
static const char *const side_names[] = {"left", "right", "mean", NULL};

/* --fit-kind's choices, in the order of GLS_FIT_KIND_*. */
static const char *const fit_kind_names[] = {"auto", "stationary", "time-dependent", NULL};
/* --ps-resolution's choices, in the order of GLS_PS_RESOLUTION_*. */
static const char *const ps_resolution_names[] = {"auto", "window", "cycles", NULL};

/* --ps-scale's, --mass-rule's and --calibration's choices, in the order of
 * GLS_PS_SCALE_*, GLS_MASS_RULE_*, GLS_CALIBRATION_* (glissando/invert.h). */
static const char *const ps_scale_names[] = {"auto", "reference", "stated", "length",
                                             "prior", NULL};
static const char *const mass_rule_names[] = {"auto", "seed", "length", NULL};
static const char *const calibration_names[] = {"auto", "unknown", "assumed", "estimated",
                                                "measured", "exact", NULL};

/* --ps-reference P[+-SD%][@T1:T2] (cm H2O; its relative uncertainty in
 * percent, default 5; the span in s) into o. Returns 0, or -1 with the
 * error printed. */
static int parse_reference(const char *text, gls_ps_scale_options *o)
{
    char *end = NULL;
    const double p = strtod(text, &end);
    if (end == text || !(p > 0.0 && p <= 200.0))
        goto bad;
    o->reference_pa = p * GLS_PA_PER_CMH2O;
    if (strncmp(end, "+-", 2) == 0) {
        const char *b = end + 2;
        const double sd = strtod(b, &end);
        if (end == b || *end != '%' || !(sd >= 0.0 && sd < 100.0))
            goto bad;
        o->reference_rel_sd = sd / 100.0;
        end++;
    }
    if (*end == '@') {
        const char *b = end + 1;
        const double t0 = strtod(b, &end);
        if (end == b || *end != ':')
            goto bad;
        b = end + 1;
        const double t1 = strtod(b, &end);
        if (end == b || !(t1 > t0) || !isfinite(t0) || !isfinite(t1))
            goto bad;
        o->reference_t0_s = t0;
        o->reference_t1_s = t1;
    }
    if (*end != '\0')
        goto bad;
    return 0;
bad:
    cli_error("--ps-reference '%s': give a measured pressure in cm H2O (0-200), "
              "optionally its uncertainty and span: 8, 8+-10%%, 8@0.1:0.3", text);
    return -1;
}

static const char invert_usage[] =
    "usage: glissando invert TRAJ.csv -o PARAMS.csv [--fit FIT.csv]\n"
    "                        [--summary SUM.json] [--method fast|paper]\n"
    "                        [--side left|right|mean] [--plot DIR] [--wav F]\n";

static const char invert_description[] =
    "Fits the time-dependent two-mass model to the recording's edge\n"
    "trajectory and writes, per analysis frame, the recording's and the\n"
    "model's f0 and envelope, the tension factor Q, the subglottal pressure\n"
    "(and its sliding mean), the masses m1, m2 (g) and stiffnesses k1, k2, kc\n"
    "(N/m) of the fitted model (k = k0 Q, m = m0 / Q).\n";

/* One rest opening in mm^2 within +-50 from text (the whole of it) into
 * *m2. Returns 0, or -1 if it is not one. */
static int rest_value(const char *text, const char *end_at, double *m2)
{
    char *end = NULL;
    const double v = strtod(text, &end);
    if (end == text || end != end_at || !(fabs(v) <= 50.0))
        return -1;
    /* Divided, not multiplied by 1e-6: 5 gives the standard 5e-6 to the
     * last bit (which the similarity tables key on). */
    *m2 = v / 1e6;
    return 0;
}

/* --rest-opening A or A01:A02 into o. Returns 0, or -1 with the error
 * printed. */
static int parse_rest(const char *text, gls_invert_options *o)
{
    const char *colon = strchr(text, ':');
    const char *end = text + strlen(text);
    double a01, a02;
    if (colon ? rest_value(text, colon, &a01) || rest_value(colon + 1, end, &a02)
              : rest_value(text, end, &a01)) {
        cli_error("--rest-opening '%s': give fit, a rest opening A or A01:A02 in "
                  "mm^2 within +-50", text);
        return -1;
    }
    o->rest_opening_m2 = a01;
    o->rest_opening_a02_m2 = colon ? a02 : a01;
    return 0;
}

/* Parses and checks the command line before any work. Returns
 * CLI_CONTINUE or the exit code. */
static int parse_args(int argc, char **argv, invert_args *a)
{
    memset(a, 0, sizeof *a);
    a->method = "fast";
    a->side = -1;
    a->options = gls_invert_default_options();
    a->analysis = gls_signal_default_options();
    unsigned long passes = a->options.fast.max_passes,
                  iterations = a->options.paper.max_iterations,
                  refits = a->options.ps_scale.noise_refits;
    int have_window = 0;
    const cli_option options[] = {
        {CLI_OPTION("--method", CLI_OPT_STRING, &a->method, "M",
         "fast (default): similarity-law start and a few least-squares "
         "refinements; paper: the seed's scheme")},
        {CLI_OPTION("--side", CLI_OPT_CHOICE, &a->side, "S",
         "fit one side with the symmetric model: left, right, or mean (of "
         "both); default: both sides jointly (Q, q_asym, Ps) when the "
         "recording has both, else the one it has"), .choices = side_names},
        {CLI_OPTION("--rest-opening", CLI_OPT_STRING, &a->rest, "A0",
         "the rest openings (mm^2, both sides together; <= 0: closed or "
         "pressed at rest): fit (default: a01 and, with the gap observable, "
         "a02 fitted, one constant each), A (a01 = a02 = A) or A01:A02")},
        {CLI_OPTION("--observable", CLI_OPT_STRING, &a->observable, "O",
         "what of the model the trajectory is: gap (default, what a camera "
         "sees from above: each fold's most medial point) or lower (the "
         "seed's lower-mass edge); default: the recording's observable= "
         "metadata if it states one")},
        {CLI_OPTION("--fit-kind", CLI_OPT_CHOICE, &a->fit_kind, "K",
         "auto (default: stationary when an analysis frame holds fewer than "
         "two whole cycles, else time-dependent, keeping the stationary fit "
         "where it matches better), stationary or time-dependent"),
         .choices = fit_kind_names},
        {CLI_OPTION("--ps-resolution", CLI_OPT_CHOICE, &a->ps_resolution, "R",
         "fast: how finely Ps(t) follows the recording: auto "
         "(default: the window envelope, three analysis windows, with Ps/Q "
         "assumed to change slowly, unless cross-validation shows faster "
         "changes, then cycle by cycle), window or cycles"),
         .choices = ps_resolution_names},
        {CLI_OPTION("--ps-reference", CLI_OPT_STRING, &a->ps_reference, "P",
         "a measured pressure in cm H2O that sets Ps's absolute scale (e.g. the "
         "intraoral pressure of /p/ at the same loudness): P, P+-SD% (default "
         "5 %), P@T1:T2 for the span it holds in s")},
        {CLI_OPTION("--ps-scale", CLI_OPT_CHOICE, &a->ps_scale, "S",
         "what sets absolute Ps: auto (default: the reference if given, else "
         "the recording's stated tissue (a simulation), else the fold's "
         "measured length (glottal_length_mm), else SH95's tissue with the "
         "prior range of human folds), reference, stated, length or prior"),
         .choices = ps_scale_names},
        {CLI_OPTION("--mass-rule", CLI_OPT_CHOICE, &a->mass_rule, "R",
         "how mass and stiffness follow tension: auto (default: length where "
         "the recording measures the vibrating length, else seed), seed (m = "
         "m0 / Q, k = k0 Q) or length (Titze & Story 2002: the fold thins as "
         "it lengthens)"), .choices = mass_rule_names},
        {CLI_OPTION("--calibration", CLI_OPT_CHOICE, &a->calibration, "C",
         "where the recording's mm per px came from: auto (default: its "
         "mm_per_px_source), unknown, assumed, estimated, measured or exact; "
         "its uncertainty (35, 35, 15, 3, 0 %, or the file's mm_per_px_rel_sd) "
         "enters Ps's interval"), .choices = calibration_names},
        {CLI_OPTION("--fit", CLI_OPT_STRING, &a->fit, "F",
         "CSV of the fitted model trajectory beside the recording")},
        {CLI_OPTION("--summary", CLI_OPT_STRING, &a->summary, "F",
         "JSON summary (method, convergence, correlation, ...)")},
        {CLI_OPTION("--plot", CLI_OPT_STRING, &a->plot_dir, "DIR",
         "figures (PNG, SVG, PDF) into DIR")},
        {CLI_OPTION("--wav", CLI_OPT_STRING, &a->wav, "F",
         "the fitted model's voice (flow and its derivative)")},
        {CLI_OPTION("--max-passes", CLI_OPT_ULONG, &passes, "N",
         "fast: refinement simulations at most (default 12)")},
        {CLI_OPTION("--noise-refits", CLI_OPT_ULONG, &refits, "N",
         "fast, time-dependent: fits to the fit's own model with the "
         "recording's noise whose spread widens the Ps and ps_rel intervals "
         "(default 4; 0: the noise's analytic variance alone, about four "
         "times faster; at most 32)")},
        {CLI_OPTION("--max-iterations", CLI_OPT_ULONG, &iterations, "N",
         "paper: iterations at most (default 4000)")},
        {CLI_OPTION("--window", CLI_OPT_DOUBLE, &a->analysis.window_s, "S",
         "analysis window in s, > 0 (default 4 periods of --fmin; see "
         "'glissando help analyze')"), .seen = &have_window},
        {CLI_OPTION("--hop", CLI_OPT_DOUBLE, &a->analysis.hop_s, "S",
         "frame step in s (default 0.005; paper: half the window)"),
         .seen = &a->have_hop},
        {CLI_OPTION("--fmin", CLI_OPT_DOUBLE, &a->analysis.fmin_hz, "HZ",
         "lowest f0 looked for (default 80)")},
        {CLI_OPTION("--fmax", CLI_OPT_DOUBLE, &a->analysis.fmax_hz, "HZ",
         "highest f0 (default 1000)")},
        {CLI_OPTION("--output", CLI_OPT_STRING, &a->output, "F", "parameter CSV to write"),
         .alias = "-o"},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"invert", invert_usage, invert_description,
                                   options, NULL, 1, "input trajectory"};
    size_t npos = 0;
    int rc = cli_parse(&spec, argc, argv, &a->input, &npos);
    if (rc != CLI_CONTINUE)
        return rc;
    if (cli_check_signal_options(&a->analysis, have_window) != CLI_CONTINUE)
        return CLI_USAGE;
    if (passes < 1 || passes > 1000) {
        cli_error("--max-passes %lu: use 1 to 1000", passes);
        return CLI_USAGE;
    }
    if (iterations < 1 || iterations > 1000000) {
        cli_error("--max-iterations %lu: use 1 to 1000000", iterations);
        return CLI_USAGE;
    }
    if (refits > GLS_NOISE_REFITS_MAX) {
        cli_error("--noise-refits %lu: use 0 to %d", refits, GLS_NOISE_REFITS_MAX);
        return CLI_USAGE;
    }
    a->options.fast.max_passes = (unsigned)passes;
    a->options.ps_scale.noise_refits = (unsigned)refits;
    a->options.fit_kind = a->fit_kind;
    if (a->observable &&
        gls_observable_parse(a->observable, &a->options.observable) != GLS_OK) {
        cli_error("--observable '%s': give gap or lower", a->observable);
        return CLI_USAGE;
    }
    a->options.ps_resolution = a->ps_resolution;
    a->options.ps_scale.scale = a->ps_scale;
    a->options.ps_scale.mass_rule = a->mass_rule;
    a->options.ps_scale.calibration = a->calibration;
    if (a->ps_reference && parse_reference(a->ps_reference, &a->options.ps_scale) != 0)
        return CLI_USAGE;
    if (a->ps_scale == GLS_PS_SCALE_REFERENCE && !a->ps_reference) {
        cli_error("--ps-scale reference: give the pressure with --ps-reference P");
        return CLI_USAGE;
    }
    a->options.paper.max_iterations = (unsigned)iterations;
    if (!a->input || !a->output) {
        cli_error("invert: give an input trajectory and -o PARAMS.csv");
        return CLI_USAGE;
    }
    if (invert_parse_method(a->method, &a->options.method) != CLI_OK)
        return CLI_USAGE;
    if (a->rest && strcmp(a->rest, "fit") != 0 && parse_rest(a->rest, &a->options) != 0)
        return CLI_USAGE;
    return CLI_CONTINUE;
}

static void on_progress(void *user, double f)
{
    (void)user;
    cli_progress("invert", f);
}

/* The files of the invert stage (NULL: not written), and the batch they
 * join (NULL: each renamed into place when written). */
typedef struct {
    const char *params, *fit, *summary, *plot_dir, *wav;
    gls_output_batch *batch;
} invert_files;

void invert_print_failure(const char *input, gls_status st,
                          const gls_pipeline_invert_run_result *r, const gls_diag *diag)
{
    if (r->failed == GLS_PIPELINE_INVERT_READ) {
        cli_diag_error(st, diag, NULL);
    } else if (r->failed == GLS_PIPELINE_INVERT_OBSERVABLE) {
        cli_error("%s: %s; give --observable", input, diag->message);
    } else if (r->failed == GLS_PIPELINE_INVERT_FIT && r->stage == GLS_INVERT_STAGE_SIDE &&
               st == GLS_EINVAL) {
        cli_error("%s: %s (--side)", input, diag->message);
    } else {
        gls_diag d = *diag;
        if (r->stage == GLS_INVERT_STAGE_ANALYSIS && st == GLS_ENODATA) {
            /* The library names no flags: the hint. */
            const size_t len = strlen(d.message);
            snprintf(d.message + len, sizeof d.message - len, " (--window S, --fmax HZ)");
        }
        /* The options were checked before any work: what the analysis
         * cannot work with is the recording's rate. */
        cli_diag_error(st, &d, input);
    }
}

static int invert_stage(const char *input, const gls_pipeline_invert_options *o,
                 const invert_files *f)
{
    const cli_path paths[] = {
        CLI_IN("TRAJ.csv", input),
        CLI_OUT("-o", f->params),
        CLI_OUT("--fit", f->fit),
        CLI_OUT("--summary", f->summary),
        CLI_OUT("--wav", f->wav),
        CLI_FIGURES("--plot", f->plot_dir, cli_figures_invert)};
    if (cli_check_paths("invert", paths, sizeof paths / sizeof paths[0]) != CLI_CONTINUE)
        return CLI_USAGE;
    invert_outputs out = {f->params, f->fit, f->summary, f->plot_dir, f->wav,
                          input, "left", o->method, NULL, NULL, 0, f->batch, 0};
    int rc = invert_check_extras(&out);
    if (rc != CLI_OK)
        return rc;
    gls_pipeline_invert_options po = *o;
    po.invert.progress = on_progress;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_invert_run_result r;
    const size_t mark = gls_warning_list_count(cli_warnings());
    const gls_status st = gls_pipeline_invert_run(input, &po, &r, cli_warnings(), &diag);
    cli_progress_done();
    if (st != GLS_OK) {
        invert_print_failure(input, st, &r, &diag);
        gls_pipeline_invert_clear(&r);
        return CLI_DATA;
    }
    /* The sides' warnings now, what the outputs say of the fit once they
     * are written (and in the summary). */
    cli_warnings_print_range(mark, r.post_fit);
    const gls_invert_result *res = r.result;
    if (cli_test_warning())
        cli_warn_later(GLS_WARNING_TEST, 0.0, (double)res->n / res->fs_hz, input, 0.0,
                       (double)res->n / res->fs_hz);
    out.side = gls_invert_side_name(r.fitted);
    out.recording = r.recording;
    out.warnings = cli_warnings();
    out.warnings_from = mark;
    rc = invert_write_outputs(&out, res, NULL);
    if (rc == CLI_OK)
        rc = invert_write_extras(&out, res);
    if (rc == CLI_OK)
        cli_warnings_print(r.post_fit);
    else /* said only of outputs written */
        gls_warning_list_truncate(cli_warnings(), r.post_fit);
    gls_pipeline_invert_clear(&r);
    return rc;
}

int cmd_invert(int argc, char **argv, gls_output_batch *batch)
{
    invert_args a;
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != CLI_CONTINUE)
        return parsed;
    gls_pipeline_invert_options o = gls_pipeline_invert_default_options();
    o.invert = a.options;
    o.analysis = a.analysis;
    if (!a.have_hop) /* the method's frames (glissando/invert_traj.h) */
        o.analysis.hop_s = 0.0;
    o.side = (gls_invert_side)a.side;
    o.observable_given = a.observable != NULL;
    o.method = a.method;
    o.side_option = "--side";
    o.method_option = "--method";
    /* invert's own option for more passes (report and run have none) */
    o.more_passes_option = "--max-passes";
    const invert_files f = {a.output, a.fit, a.summary, a.plot_dir, a.wav, batch};
    return invert_stage(a.input, &o, &f);
}
