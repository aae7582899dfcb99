/* glissando invert: Q(t), m(t), k(t) and Ps(t) from an edge trajectory. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/invert.h"
#include "glissando/io.h"
#include "glissando/traj.h"
#include "invert_out.h"

const char cmd_invert_usage[] =
    "usage: glissando invert TRAJ.csv -o PARAMS.csv [--fit FIT.csv]\n"
    "                        [--summary SUM.json] [--method fast|paper]\n"
    "                        [--side left|right|mean] [--plot DIR] [--wav F]\n"
    "\n"
    "Fits the time-dependent two-mass model to the recording's edge\n"
    "trajectory and writes, per analysis frame, the recording's and the\n"
    "model's f0 and envelope, the tension factor Q, the subglottal pressure\n"
    "(and its sliding mean), the masses m1, m2 (g) and stiffnesses k1, k2, kc\n"
    "(N/m) of the fitted model (k = k0 Q, m = m0 / Q).\n"
    "\n"
    "  --method M        fast (default): similarity-law start and a few\n"
    "                    least-squares refinements; paper: the seed's scheme\n"
    "  --side S          which trajectory to fit: left (default when present),\n"
    "                    right, or mean (of both)\n"
    "  --fit F           CSV of the fitted model trajectory beside the recording\n"
    "  --summary F       JSON summary (method, convergence, correlation, ...)\n"
    "  --plot DIR        figures (PNG, SVG, PDF) into DIR\n"
    "  --wav F           the fitted model's voice (flow and its derivative)\n"
    "  --max-passes N    fast: refinement simulations at most (default 12)\n"
    "  --max-iterations N paper: iterations at most (default 4000)\n"
    "  --window S, --hop S, --fmin HZ, --fmax HZ   analysis settings\n"
    "                    (see 'glissando help analyze')\n"
    "  -o, --output F    parameter CSV to write\n";

static void on_progress(void *user, double f)
{
    (void)user;
    cli_progress("invert", f);
}

int cmd_invert(int argc, char **argv)
{
    const char *input = NULL, *output = NULL, *fit = NULL, *summary = NULL;
    const char *method = "fast", *side_name = NULL, *plot_dir = NULL, *wav = NULL;
    gls_invert_options io = gls_invert_default_options();
    gls_signal_params sp = gls_signal_default_params();
    int have_hop = 0;
    for (int i = 1; i < argc; i++) {
        const char *v = NULL;
        int m, bad = 0;
        unsigned long u = 0;
#define OPT(name) ((m = cli_match(name, argc, argv, &i, &v)) != 0)
        if (OPT("--output") || OPT("-o")) {
            bad = m < 0;
            output = v;
        } else if (OPT("--fit")) {
            bad = m < 0;
            fit = v;
        } else if (OPT("--summary")) {
            bad = m < 0;
            summary = v;
        } else if (OPT("--method")) {
            bad = m < 0;
            method = v;
        } else if (OPT("--side")) {
            bad = m < 0;
            side_name = v;
        } else if (OPT("--plot")) {
            bad = m < 0;
            plot_dir = v;
        } else if (OPT("--wav")) {
            bad = m < 0;
            wav = v;
        } else if (OPT("--max-passes")) {
            bad = m < 0 || cli_parse_ulong("--max-passes", v, &u);
            if (!bad && (u < 1 || u > 1000)) {
                cli_error("--max-passes %lu: use 1 to 1000", u);
                bad = 1;
            }
            io.fast.max_passes = (unsigned)u;
        } else if (OPT("--max-iterations")) {
            bad = m < 0 || cli_parse_ulong("--max-iterations", v, &u);
            if (!bad && (u < 1 || u > 1000000)) {
                cli_error("--max-iterations %lu: use 1 to 1000000", u);
                bad = 1;
            }
            io.paper.max_iterations = (unsigned)u;
        } else if (OPT("--window")) {
            bad = m < 0 || cli_parse_double("--window", v, &sp.window_s);
        } else if (OPT("--hop")) {
            bad = m < 0 || cli_parse_double("--hop", v, &sp.hop_s);
            have_hop = 1;
        } else if (OPT("--fmin")) {
            bad = m < 0 || cli_parse_double("--fmin", v, &sp.fmin_hz);
        } else if (OPT("--fmax")) {
            bad = m < 0 || cli_parse_double("--fmax", v, &sp.fmax_hz);
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            cli_error("invert: unknown option '%s' (see 'glissando help invert')",
                      argv[i]);
            return CLI_USAGE;
        } else if (!input) {
            input = argv[i];
        } else {
            cli_error("invert: one input trajectory only ('%s' is extra)", argv[i]);
            return CLI_USAGE;
        }
#undef OPT
        if (bad)
            return CLI_USAGE;
    }
    if (!input || !output) {
        cli_error("invert: give an input trajectory and -o PARAMS.csv");
        return CLI_USAGE;
    }
    if (invert_parse_method(method, &io.method) != CLI_OK)
        return CLI_USAGE;
    if (side_name && strcmp(side_name, "left") && strcmp(side_name, "right") &&
        strcmp(side_name, "mean")) {
        cli_error("--side '%s': use left, right or mean", side_name);
        return CLI_USAGE;
    }
    const char *outs[] = {output, fit, summary, wav};
    for (size_t k = 0; k < 4; k++) {
        if (outs[k] && gls_same_file(outs[k], input)) {
            cli_error("invert: output %s is the input; choose another name",
                      outs[k]);
            return CLI_USAGE;
        }
    }

    {
        const invert_outputs pre = {output, fit, summary, plot_dir, wav, input,
                                    "left", method};
        const int prc = invert_check_extras(&pre);
        if (prc != CLI_OK)
            return prc;
    }
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_traj *traj = NULL;
    gls_status st = gls_traj_read(input, &traj, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    int rc = CLI_OK;
    double *x = NULL;
    gls_invert_analyzer *an = NULL;
    gls_invert_result *res = NULL;
    const char *side = side_name;
    if (!side)
        side = traj->side_m[GLS_SIDE_LEFT] ? "left" : "right";
    if ((strcmp(side, "left") == 0 && !traj->side_m[GLS_SIDE_LEFT]) ||
        (strcmp(side, "right") == 0 && !traj->side_m[GLS_SIDE_RIGHT]) ||
        (strcmp(side, "mean") == 0 &&
         (!traj->side_m[GLS_SIDE_LEFT] || !traj->side_m[GLS_SIDE_RIGHT]))) {
        cli_error("%s: no %s trajectory to fit (--side)", input,
                  strcmp(side, "mean") == 0 ? "left and right" : side);
        gls_traj_free(traj);
        return CLI_DATA;
    }
    x = malloc(traj->n * sizeof *x);
    if (!x) {
        cli_error("invert: out of memory");
        gls_traj_free(traj);
        return CLI_DATA;
    }
    for (size_t k = 0; k < traj->n; k++) {
        if (strcmp(side, "mean") == 0)
            x[k] = 0.5 * (traj->side_m[0][k] + traj->side_m[1][k]);
        else
            x[k] = traj->side_m[strcmp(side, "left") == 0 ? 0 : 1][k];
    }
    if (!have_hop) /* the method's frames (glissando/invert.h) */
        sp.hop_s = gls_invert_method_hop_s(io.method, &sp);
    st = gls_invert_analyzer_alloc(&an, traj->fs_hz, traj->n, &sp, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, input);
        rc = st == GLS_ERANGE ? CLI_USAGE : CLI_DATA;
        goto out;
    }
    size_t nk = 0;
    const double *knots = gls_invert_analyzer_knots(an, &nk);
    gls_invert_input in = {traj->n, traj->fs_hz, x, nk, knots,
                           gls_invert_analyzer_run, an,
                               gls_invert_analyzer_local};
    io.progress = on_progress;
    st = gls_invert(&in, &io, &res, &diag);
    cli_progress_done();
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, input);
        rc = CLI_DATA;
        goto out;
    }
    {
        invert_outputs o = {output, fit, summary, plot_dir, wav, input, side,
                            method};
        rc = invert_write_outputs(&o, res, NULL);
        if (rc == CLI_OK)
            rc = invert_write_extras(&o, res);
    }
    if (rc == CLI_OK && !res->converged)
        fprintf(stderr, "glissando: warning: %s did not converge within %u %s; "
                "results written, frames flagged\n", method, res->iterations,
                gls_invert_method_iterations_name(io.method));
    if (rc == CLI_OK && res->note[0])
        fprintf(stderr, "glissando: note: %s\n", res->note);
out:
    gls_invert_result_free(res);
    gls_invert_analyzer_free(an);
    free(x);
    gls_traj_free(traj);
    return rc;
}
