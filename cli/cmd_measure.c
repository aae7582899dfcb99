/* glissando measure: glottal-area-waveform measures per cycle (CSV) and
 * their medians (JSON) of an extract, simulate or invert --fit output. */
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/measures.h"
#include "glissando/output.h"
#include "glissando/pipeline.h"

typedef struct {
    const char *input, *output, *summary, *column;
    double level, fmin_hz, fmax_hz;
} measure_args;

static const char measure_usage[] =
    "usage: glissando measure TRAJ -o MEASURES.csv [--summary M.json] "
    "[options]\n";

static const char measure_description[] =
    "Measures the glottal area waveform cycle by cycle: f0, open, closing,\n"
    "speed, rate and asymmetry quotients, speed index, amplitude symmetry and\n"
    "phase asymmetry of the left and right folds, glottal gap index, jitter\n"
    "and shimmer. TRAJ is an extract output (glottal_area_mm2 or _px2; the\n"
    "sides as partial areas left_area_*/right_area_* or glottal_area_left_*/\n"
    "glottal_area_right_*, else as edges left_mm/right_mm or left_px/\n"
    "right_px), a simulate output (the same names) or an invert --fit output\n"
    "(model_mm; no sides). Without an area column (import-contours' output)\n"
    "the waveform is the glottal width, left_mm + right_mm.\n";

static int parse_args(int argc, char **argv, measure_args *a)
{
    const gls_measures_options d = gls_measures_default_options();
    memset(a, 0, sizeof *a);
    a->level = d.level;
    a->fmin_hz = d.signal.fmin_hz;
    a->fmax_hz = d.signal.fmax_hz;
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &a->output, "F",
         "cycles CSV: cycle,t_start_s,t_end_s,f0_hz,open_quotient,... "
         "('nan' where a measure is not defined)"), .alias = "-o"},
        {CLI_OPTION("--summary", CLI_OPT_STRING, &a->summary, "F",
         "JSON: the median of each measure under its name, and the "
         "recording's jitter, shimmer and f0 statistics under 'recording'")},
        {CLI_OPTION("--column", CLI_OPT_STRING, &a->column, "NAME",
         "the area waveform's column (default: the first of "
         "glottal_area_mm2, glottal_area_px2, model_mm)")},
        {CLI_OPTION("--level", CLI_OPT_DOUBLE, &a->level, "F",
         "open/closed threshold, fraction of each cycle's range above its "
         "trough, in [0, 0.5) (default 0.05)")},
        {CLI_OPTION("--fmin", CLI_OPT_DOUBLE, &a->fmin_hz, "HZ",
         "lowest f0 looked for (default 80)")},
        {CLI_OPTION("--fmax", CLI_OPT_DOUBLE, &a->fmax_hz, "HZ",
         "highest f0 (default 1000)")},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {
        "measure", measure_usage, measure_description, options,
        "Definitions and their sources: docs/measures.md.\n", 1, "input"};
    const int rc = cli_parse(&spec, argc, argv, &a->input, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    if (!a->input) {
        cli_error("measure: no input; give a trajectory CSV");
        return CLI_USAGE;
    }
    if (!a->output) {
        cli_error("measure: no output file; give -o MEASURES.csv");
        return CLI_USAGE;
    }
    if (!(a->level >= 0.0 && a->level < 0.5)) {
        cli_error("--level %g must be in [0, 0.5)", a->level);
        return CLI_USAGE;
    }
    if (gls_output_same_file(a->input, a->output) ||
        (a->summary && gls_output_same_file(a->input, a->summary))) {
        cli_error("measure: an output is the input %s; choose another name",
                  a->input);
        return CLI_USAGE;
    }
    if (a->summary && (strcmp(a->summary, a->output) == 0 ||
                       gls_output_same_file(a->summary, a->output))) {
        cli_error("measure: --summary and -o name the same file %s",
                  a->output);
        return CLI_USAGE;
    }
    return CLI_CONTINUE;
}

void measure_print_failure(const char *input, const char *column, gls_status st,
                           const gls_diag *diag)
{
    if (diag->file[0]) /* the input's table, or an output */
        cli_diag_error(st, diag, NULL);
    else
        cli_error("measure: %s: %s%s", input,
                  diag->message[0] ? diag->message : gls_strerror(st),
                  st == GLS_EFORMAT && !column ? "; give --column" : "");
}

static int measure_stage(const char *input, const gls_pipeline_measure_options *o,
                         const char *csv, const char *summary)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    const size_t said = gls_warning_list_count(cli_warnings());
    const gls_status st = gls_pipeline_measure(input, o, csv, summary, cli_warnings(),
                                               &diag);
    cli_warnings_print(said);
    if (st == GLS_OK)
        return CLI_OK;
    measure_print_failure(input, o->column, st, &diag);
    return cli_exit_for(st);
}

int cmd_measure(int argc, char **argv, gls_output_batch *batch)
{
    measure_args a;
    const int rc = parse_args(argc, argv, &a);
    if (rc != CLI_CONTINUE)
        return rc;
    gls_pipeline_measure_options o = gls_pipeline_measure_default_options();
    o.column = a.column;
    o.level = a.level;
    o.fmin_hz = a.fmin_hz;
    o.fmax_hz = a.fmax_hz;
    o.batch = batch;
    return measure_stage(a.input, &o, a.output, a.summary);
}
