/* glissando simulate: the forward model as a synthetic recording. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/camera.h"
#include "glissando/invert.h"
#include "glissando/io.h"
#include "glissando/plot.h"
#include "glissando/simulate.h"
#include "glissando/simulate_csv.h"
#include "glissando/wav.h"
#include "glissando/traj.h"

typedef struct {
    double duration_s, fs_hz, rate_hz, q[2], ps[2], q_asym, warmup_s;
    double noise_mm, quant_mm;
    double a0_mm2; /* rest opening a01 (mm^2; may be <= 0: pressed) */
    double a02_mm2; /* the upper mass's, a02 (mm^2); NaN: a01's */
    const char *observable_text; /* --observable: gap, lower */
    int observable; /* GLS_OBSERVABLE_* */
    unsigned long seed;
    const char *ramp, *schedule, *output;
    int theta; /* index into theta_names */
    const char *plot_dir, *wav;
    int have_duration, have_q, have_ps, have_qasym;
    const char *q_text, *ps_text;
    gls_ramp ramp_shape;
    gls_simulate_options options; /* theta and steps_per_sample from the above */
    gls_output_batch *batch; /* the command's outputs (main.c's) */
} simulate_args;

static const char *const theta_names[] = {"hard", "smooth", NULL};

/* The standard model (SPEC §1) with the rest opening of --a0. */
static gls_model_params model_params(const simulate_args *a)
{
    gls_model_params p = gls_model_params_standard();
    p.a01_m2 = a->a0_mm2 / 1e6; /* 5 -> the standard to the bit */
    p.a02_m2 = isfinite(a->a02_mm2) ? a->a02_mm2 / 1e6 : p.a01_m2;
    return p;
}

static const char simulate_usage[] =
    "usage: glissando simulate [options] -o TRAJ.csv\n";

static const char simulate_description[] =
    "Simulates the time-dependent two-mass model and writes the vocal-fold\n"
    "edge trajectories (distance from the glottal midline, mm) as a camera\n"
    "would see them, with upper-mass edges, glottal areas and flow.\n"
    "Work is bounded: at most 1e9 samples and 1e9 RK4 steps (the warm-up\n"
    "included; about three minutes), so --duration, --warmup, --fs and\n"
    "--rate beyond that are refused before any work.\n";

/* The checks of the values given, before any work (CLI_USAGE after an
 * error line, else CLI_CONTINUE). */
static int check_args(simulate_args *a)
{
    if (!a->output) {
        cli_error("simulate: no output file; give -o TRAJ.csv");
        return CLI_USAGE;
    }
    const cli_path paths[] = {
        CLI_IN("--schedule", a->schedule),
        CLI_OUT("-o", a->output),
        CLI_OUT("--wav", a->wav),
        CLI_FIGURES("--plot", a->plot_dir, cli_figures_simulate)};
    if (cli_check_paths("simulate", paths, sizeof paths / sizeof paths[0]) !=
        CLI_CONTINUE)
        return CLI_USAGE;
    if (a->schedule && (a->have_q || a->have_ps)) {
        cli_error("simulate: --schedule replaces --q and --ps; give one or "
                  "the other");
        return CLI_USAGE;
    }
    if (a->schedule && a->have_qasym) {
        cli_error("simulate: with --schedule, put q_asym in the schedule's "
                  "q_asym column");
        return CLI_USAGE;
    }
    if (a->duration_s <= 0.0) {
        cli_error("--duration %g must be > 0", a->duration_s);
        return CLI_USAGE;
    }
    if (a->fs_hz <= 0.0 || a->fs_hz > 1e7) {
        cli_error("--fs %g must be > 0 and at most 1e7 Hz", a->fs_hz);
        return CLI_USAGE;
    }
    if (a->q[0] <= 0.0 || a->q[1] <= 0.0) {
        cli_error("--q %s: Q must be > 0", a->q_text);
        return CLI_USAGE;
    }
    if (a->ps[0] < 0.0 || a->ps[1] < 0.0) {
        cli_error("--ps %s: pressure must be >= 0 cm H2O", a->ps_text);
        return CLI_USAGE;
    }
    if (a->q_asym <= 0.0) {
        cli_error("--q-asym %g must be > 0", a->q_asym);
        return CLI_USAGE;
    }
    if (!(fabs(a->a0_mm2) <= 50.0)) {
        cli_error("--a0 %g must be a rest opening within +-50 mm^2", a->a0_mm2);
        return CLI_USAGE;
    }
    if (!isnan(a->a02_mm2) && !(fabs(a->a02_mm2) <= 50.0)) {
        cli_error("--a02 %g must be a rest opening within +-50 mm^2", a->a02_mm2);
        return CLI_USAGE;
    }
    if (a->observable_text &&
        gls_observable_parse(a->observable_text, &a->observable) != GLS_OK) {
        cli_error("--observable '%s': give gap or lower", a->observable_text);
        return CLI_USAGE;
    }
    if (a->warmup_s < 0.0) {
        cli_error("--warmup %g must be >= 0", a->warmup_s);
        return CLI_USAGE;
    }
    if (a->noise_mm < 0.0 || a->quant_mm < 0.0) {
        cli_error("--noise and --quant must be >= 0 mm");
        return CLI_USAGE;
    }
    if (gls_schedule_ramp_parse(a->ramp, &a->ramp_shape) != GLS_OK) {
        cli_error("--ramp '%s': use linear or cosine", a->ramp);
        return CLI_USAGE;
    }
    a->options.theta = a->theta == 0 ? GLS_THETA_HARD : GLS_THETA_SMOOTH;
    if (a->rate_hz > 0.0) {
        const double ratio = a->rate_hz / a->fs_hz;
        const double whole = nearbyint(ratio);
        if (whole < 1.0 || fabs(ratio - whole) > 1e-9 * ratio ||
            whole > 1e6) {
            cli_error("--rate %g Hz must be an integer multiple of --fs %g Hz "
                      "(for example %g)", a->rate_hz, a->fs_hz,
                      a->fs_hz * (double)gls_simulate_default_steps_per_sample(a->fs_hz));
            return CLI_USAGE;
        }
        a->options.steps_per_sample = (unsigned)whole;
    }
    return CLI_CONTINUE;
}

static int parse_args(int argc, char **argv, simulate_args *a)
{
    memset(a, 0, sizeof *a);
    a->duration_s = 0.5;
    a->fs_hz = 4000.0;
    a->q[0] = a->q[1] = 1.0;
    a->ps[0] = a->ps[1] = 8.0;
    a->q_asym = 1.0;
    a->a0_mm2 = gls_model_params_standard().a01_m2 * 1e6;
    a->a02_mm2 = NAN;
    a->observable = gls_invert_default_options().observable;
    a->warmup_s = 0.2;
    a->seed = 1;
    a->ramp = "linear";
    a->q_text = "1";
    a->ps_text = "8";
    a->options = gls_simulate_default_options();
    int have_rate = 0;
    const cli_option options[] = {
        {CLI_OPTION("--duration", CLI_OPT_DOUBLE, &a->duration_s, "S",
         "recorded time in s (default 0.5; with --schedule, the last knot "
         "time)"), .seen = &a->have_duration},
        {CLI_OPTION("--fs", CLI_OPT_DOUBLE, &a->fs_hz, "HZ",
         "output (camera) rate (default 4000)")},
        {CLI_OPTION("--rate", CLI_OPT_DOUBLE, &a->rate_hz, "HZ",
         "RK4 rate, an integer multiple of fs (default: the smallest with a "
         "step of at most 10 us)"), .seen = &have_rate},
        {CLI_OPTION("--q", CLI_OPT_RANGE, a->q, "A[:B]",
         "tension factor Q, constant or ramp A -> B (default 1)"),
         .seen = &a->have_q, .text = &a->q_text},
        {CLI_OPTION("--ps", CLI_OPT_RANGE, a->ps, "A[:B]",
         "subglottal pressure, cm H2O (default 8)"), .seen = &a->have_ps,
         .text = &a->ps_text},
        {CLI_OPTION("--ramp", CLI_OPT_STRING, &a->ramp, "SHAPE",
         "linear or cosine (default linear)")},
        {CLI_OPTION("--schedule", CLI_OPT_STRING, &a->schedule, "F",
         "CSV time_s,Q,ps_cmH2O[,q_asym] instead of --q/--ps")},
        {CLI_OPTION("--q-asym", CLI_OPT_DOUBLE, &a->q_asym, "X",
         "right/left tension ratio (default 1: symmetric)"),
         .seen = &a->have_qasym},
        {CLI_OPTION("--a0", CLI_OPT_DOUBLE, &a->a0_mm2, "MM2",
         "rest opening a01 of the lower masses, both sides together, mm^2 "
         "(default 5; 0 closed, negative pressed); also a02 unless --a02")},
        {CLI_OPTION("--a02", CLI_OPT_DOUBLE, &a->a02_mm2, "MM2",
         "rest opening a02 of the upper masses, mm^2 (default: --a0's; "
         "smaller: convergent, larger: divergent)")},
        {CLI_OPTION("--observable", CLI_OPT_STRING, &a->observable_text, "O",
         "what left_mm/right_mm are: gap (default, the per-side gap a camera "
         "sees from above, the narrower of the two masses' openings) or "
         "lower (the lower mass's edge, the seed's)")},
        {CLI_OPTION("--warmup", CLI_OPT_DOUBLE, &a->warmup_s, "S",
         "seconds simulated before t = 0 and discarded, so the recording "
         "starts in steady oscillation (default 0.2)")},
        {CLI_OPTION("--theta", CLI_OPT_CHOICE, &a->theta, "KIND",
         "hard or smooth unit step, SH95 Eq. 9 (default hard)"),
         .choices = theta_names},
        {CLI_OPTION("--noise", CLI_OPT_DOUBLE, &a->noise_mm, "MM",
         "Gaussian camera noise on the edges (default 0)")},
        {CLI_OPTION("--quant", CLI_OPT_DOUBLE, &a->quant_mm, "MM",
         "pixel size: edges rounded to multiples (default 0)")},
        {CLI_OPTION("--seed", CLI_OPT_ULONG, &a->seed, "N", "noise seed (default 1)")},
        {CLI_OPTION("--plot", CLI_OPT_STRING, &a->plot_dir, "DIR",
         "also draw DIR/simulation.png, .svg and .pdf: trajectories, glottal "
         "flow, Q(t) and Ps(t) (DIR is created if missing; needs cairo)")},
        {CLI_OPTION("--wav", CLI_OPT_STRING, &a->wav, "FILE",
         "also write the model's voice: a 2-channel WAV at 44.1 kHz (1: "
         "glottal flow minus its mean, 2: its time derivative, a crude "
         "radiated sound), each normalised to peak 0.9; the model is "
         "simulated again at 44.1 kHz with the same schedule")},
        {CLI_OPTION("--output", CLI_OPT_STRING, &a->output, "F", "trajectory CSV to write"),
         .alias = "-o"},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"simulate", simulate_usage,
                                   simulate_description, options, NULL, 0,
                                   NULL};
    const int rc = cli_parse(&spec, argc, argv, NULL, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    if (have_rate && !(a->rate_hz > 0.0)) {
        cli_error("--rate %g must be > 0", a->rate_hz);
        return CLI_USAGE;
    }
    return check_args(a);
}

/* Writes the recording through the library's simulate CSV
 * (gls_simulate_csv_write), which checks it (finite, non-negative,
 * uniform) and writes it whole or not at all. */
static gls_status write_csv(const char *path, const simulate_args *a,
                            const gls_schedule *s, const gls_simulate_output *out,
                            const gls_simulate_stats *st, const double *edge_mm[2],
                            gls_diag *diag)
{
    const gls_model_params p = model_params(a);
    gls_simulate_csv_info info;
    memset(&info, 0, sizeof info);
    info.schedule = a->schedule;
    info.schedule_kind = gls_schedule_kind(s);
    info.q[0] = a->q[0];
    info.q[1] = a->q[1];
    info.ps_cmh2o[0] = a->ps[0];
    info.ps_cmh2o[1] = a->ps[1];
    info.ramp = a->ramp;
    info.q_asym = a->q_asym;
    info.duration_s = a->duration_s;
    info.warmup_s = a->warmup_s;
    info.theta = theta_names[a->theta];
    info.noise_mm = a->noise_mm;
    info.quant_mm = a->quant_mm;
    info.seed = a->seed;
    info.observable = a->observable;
    const double *const sides[2] = {edge_mm[0], edge_mm[1]};
    return gls_simulate_csv_write(path, out, sides, st, &p, &info, a->batch, diag);
}

/* Draws DIR/simulation.{png,svg,pdf}; edges in mm as written. */
static int plot_simulation(const char *dir, const gls_simulate_output *out,
                           const double *edge_mm[2], gls_output_batch *batch)
{
    double *edge_m = malloc(2 * out->n * sizeof *edge_m);
    if (!edge_m) {
        cli_error("simulate: out of memory for the figure");
        return CLI_DATA;
    }
    gls_plot_sim_data d;
    memset(&d, 0, sizeof d);
    d.n = out->n;
    d.t_s = out->t_s;
    for (int side = 0; side < 2; side++) {
        for (size_t k = 0; k < out->n; k++)
            edge_m[(size_t)side * out->n + k] = edge_mm[side][k] * 1e-3;
        d.edge_m[side] = edge_m + (size_t)side * out->n;
    }
    d.flow_m3_per_s = out->flow_m3_per_s;
    d.q = out->q;
    d.ps_pa = out->ps_pa;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_figure *fig = NULL;
    gls_status st = gls_plot_simulation(&d, &fig, &diag);
    if (st == GLS_OK)
        st = gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, batch, &diag);
    gls_figure_free(fig);
    free(edge_m);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--plot");
        return CLI_DATA;
    }
    return CLI_OK;
}

static void on_progress(void *user, double f)
{
    (void)user;
    cli_progress("simulate", f);
}

/* The schedule the command line names: --schedule's file or the ramp of
 * --q and --ps. NULL after an error line, *rc its exit code. */
static gls_schedule *make_schedule(simulate_args *a, int *rc)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_schedule *s = NULL;
    gls_status st;
    if (a->schedule) {
        st = gls_schedule_csv_read(a->schedule, &s, &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, NULL);
            *rc = CLI_DATA;
            return NULL;
        }
        if (!a->have_duration) {
            /* The knots span the recording. */
            a->duration_s = gls_schedule_end_s(s);
            if (!(a->duration_s > 0.0)) {
                cli_error("simulate: %s ends at t = %g s; give --duration",
                          a->schedule, a->duration_s);
                gls_schedule_free(s);
                *rc = CLI_DATA;
                return NULL;
            }
        }
        return s;
    }
    st = gls_schedule_alloc_ramp(&s, a->duration_s, a->q[0], a->q[1],
                                 a->ps[0] * GLS_PA_PER_CMH2O,
                                 a->ps[1] * GLS_PA_PER_CMH2O, a->q_asym,
                                 a->ramp_shape, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "simulate");
        gls_schedule_free(s);
        *rc = CLI_USAGE;
        return NULL;
    }
    return s;
}

/* The camera's view of out (edges in mm, with noise and pixels) into the
 * trajectory CSV, then the figure and the voice if asked. */
static int write_outputs(const simulate_args *a, const gls_schedule *s,
                         const gls_simulate_output *out, const gls_simulate_stats *stats)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    double *edge_mm[2] = {malloc(out->n * sizeof(double)),
                          malloc(out->n * sizeof(double))};
    int rc = CLI_OK;
    if (!edge_mm[0] || !edge_mm[1]) {
        cli_error("simulate: out of memory");
        rc = CLI_DATA;
    }
    for (int side = 0; side < 2 && rc == CLI_OK; side++) {
        gls_simulate_observed(out, a->observable, side, edge_mm[side]);
        for (size_t k = 0; k < out->n; k++)
            edge_mm[side][k] *= 1e3;
        const gls_status st =
            gls_camera_apply(edge_mm[side], out->n, a->noise_mm, a->quant_mm,
                             a->seed * 2 + (unsigned long)side);
        if (st != GLS_OK) {
            cli_error("simulate: camera model: %s", gls_strerror(st));
            rc = CLI_DATA;
        }
    }
    const double *cols[2] = {edge_mm[0], edge_mm[1]};
    if (rc == CLI_OK) {
        const gls_status st =
            write_csv(a->output, a, s, out, stats, cols, &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, NULL);
            rc = CLI_DATA;
        }
    }
    /* What the CSV holds: the camera's edges, the clean flow. */
    if (rc == CLI_OK && a->plot_dir)
        rc = plot_simulation(a->plot_dir, out, cols, a->batch);
    if (rc == CLI_OK && a->wav) {
        const gls_model_params p = model_params(a);
        const gls_status st =
            gls_wav_simulate_voice(a->wav, &p, s, &a->options, a->batch, &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, "--wav");
            rc = CLI_DATA;
        }
    }
    free(edge_mm[0]);
    free(edge_mm[1]);
    return rc;
}

int cmd_simulate(int argc, char **argv, gls_output_batch *batch)
{
    simulate_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc != CLI_CONTINUE)
        return rc;
    a.batch = batch;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st;
    if (a.plot_dir) {
        st = gls_plot_prepare_dir(a.plot_dir, batch, &diag);
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, "--plot");
            return CLI_DATA;
        }
    }
    gls_schedule *s = make_schedule(&a, &rc);
    if (!s)
        return rc;
    gls_simulate_options *o = &a.options;
    o->fs_hz = a.fs_hz;
    o->duration_s = a.duration_s;
    o->warmup_s = a.warmup_s;
    st = gls_simulate_options_check(o, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "simulate");
        gls_schedule_free(s);
        return CLI_USAGE;
    }
    gls_simulate_output *out = NULL;
    st = gls_simulate_output_alloc(&out, gls_simulate_samples(o));
    if (st != GLS_OK) {
        cli_error("simulate: cannot hold %zu samples: %s", gls_simulate_samples(o),
                  gls_strerror(st));
        gls_schedule_free(s);
        return CLI_DATA;
    }
    const gls_model_params p = model_params(&a);
    /* Pressed folds (a01 or a02 < 0) start open, both masses, so that the
     * air can set them going: 0.1 mm as open ones do, 0.3 mm when pressed
     * (near the pressed limit the rest state and the oscillation coexist,
     * and a start near rest decays). */
    const double kick = fmin(p.a01_m2, p.a02_m2) < 0.0 ? 3e-4 : 0.0;
    for (int side = 0; side < 2; side++) {
        o->y0[GLS_IDX(side, GLS_STATE_X1)] += fmax(0.0, -0.5 * p.a01_m2 / p.l_m) + kick;
        o->y0[GLS_IDX(side, GLS_STATE_X2)] += fmax(0.0, -0.5 * p.a02_m2 / p.l_m) + kick;
    }
    gls_simulate_stats stats;
    o->progress = on_progress;
    st = gls_simulate(&p, s, o, out, &stats, &diag);
    cli_progress_done();
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "simulate");
        rc = CLI_DATA;
    } else {
        rc = write_outputs(&a, s, out, &stats);
    }
    gls_simulate_output_free(out);
    gls_schedule_free(s);
    return rc;
}
