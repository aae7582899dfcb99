/* glissando report: one recording (a video, a trajectory or segmented
 * contours) to a multi-page A4 PDF: the recording's facts, kymogram,
 * glottal area waveform, phonovibrogram, GAW measures, the model fit,
 * Q(t), m(t), k(t), Ps(t) and every warning of the run. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "glissando/output.h"
#include "glissando/plot.h"
#include "pipeline.h"

static const char report_usage[] =
    "usage: glissando report INPUT -o REPORT.pdf [--dir DIR] [--fps HZ]\n"
    "                        [--mm-per-px X] [--side S] [--swap-sides]\n";

static const char report_description[] =
    "Runs the whole analysis of one recording and writes its report, a\n"
    "multi-page A4 PDF: the recording's facts (file, frame rate and\n"
    "calibration with where they came from, duration, side convention,\n"
    "extraction quality), kymogram, glottal area waveform, phonovibrogram,\n"
    "GAW measures, the model fit of both sides, Q(t), m(t), k(t), Ps(t), and\n"
    "every warning the run produced. INPUT is a video (extract runs first),\n"
    "a trajectory CSV (extract's, simulate's, import-contours') or segmented\n"
    "contours (.txt, import-contours runs first); then invert and measure.\n"
    "The figures in the PDF are the PNG files written beside it (--dir).\n";

/* The side choices of invert, and "both" (its default). */
const char *const cli_run_sides[] = {"both", "left", "right", "mean", NULL};

/* Copies the lines of the stages' log: messages to stderr, the rest to
 * stdout, as the commands themselves would have printed them, with the
 * stages' files named as the user finds them (pipeline_name_files). */
static void replay_log(const char *work, const char *dir, const char *input)
{
    char path[PATH_MAX], line[4096];
    snprintf(path, sizeof path, "%s/%s", work, PIPELINE_LOG);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return;
    char named[8192];
    while (fgets(line, sizeof line, fp)) {
        pipeline_name_files(named, sizeof named, line, dir, input);
        fputs(named, strncmp(line, "glissando: ", 11) == 0 ? stderr : stdout);
    }
    fclose(fp);
}

/* Copies file src to dst through a temporary file, an output of batch. */
static int copy_file(const char *src, const char *dst, gls_output_batch *batch)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    FILE *in = fopen(src, "rb");
    if (!in) {
        cli_error("%s: %s", src, strerror(errno));
        return CLI_DATA;
    }
    gls_output o;
    if (gls_output_open_in(&o, batch, dst, &diag) != GLS_OK) {
        fclose(in);
        cli_diag_error(GLS_EIO, &diag, NULL);
        return CLI_DATA;
    }
    char buf[65536];
    size_t got;
    int bad = 0;
    while ((got = fread(buf, 1, sizeof buf, in)) > 0)
        bad |= fwrite(buf, 1, got, o.fp) != got;
    bad |= ferror(in);
    fclose(in);
    if (bad) {
        gls_output_abort(&o);
        cli_error("%s: cannot copy to %s", src, dst);
        return CLI_DATA;
    }
    if (gls_output_commit(&o, &diag) != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, NULL);
        return CLI_DATA;
    }
    return CLI_OK;
}

/* Removes the temporary folder dir that pipeline filled. */
static void remove_folder(const char *dir)
{
    char path[PATH_MAX];
    pipeline_clean(dir);
    snprintf(path, sizeof path, "%s/figures", dir);
    rmdir(path);
    rmdir(dir);
}

int cmd_report(int argc, char **argv, gls_output_batch *batch)
{
    const char *input = NULL, *output = NULL, *dir = NULL;
    pipeline_input in;
    memset(&in, 0, sizeof in);
    int side = 0;
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &output, "F",
         "the report (PDF) to write"), .alias = "-o"},
        {CLI_OPTION("--dir", CLI_OPT_STRING, &dir, "DIR",
         "keep every output of the run in DIR (the trajectory, parameters, "
         "measures, figures, log; made if missing, an earlier run's files "
         "replaced); default: a temporary folder, removed")},
        {CLI_OPTION("--fps", CLI_OPT_DOUBLE, &in.fps, "HZ",
         "the recording's frame rate (extract, import-contours --fps)")},
        {CLI_OPTION("--mm-per-px", CLI_OPT_DOUBLE, &in.mm_per_px, "X",
         "the calibration, needed for a video (extract, import-contours "
         "--mm-per-px)")},
        {CLI_OPTION("--side", CLI_OPT_CHOICE, &side, "S",
         "the fit: both (default: both sides jointly), left, right or mean "
         "(invert --side)"), .choices = cli_run_sides},
        {CLI_OPTION("--swap-sides", CLI_OPT_FLAG, &in.swap, NULL,
         "exchange left and right (extract --swap-sides)")},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {"report", report_usage, report_description,
                                   options, NULL, 1, "INPUT"};
    const int rc = cli_parse(&spec, argc, argv, &input, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    if (!input || !output) {
        cli_error("report: give INPUT and -o REPORT.pdf");
        return CLI_USAGE;
    }
    if (in.fps < 0.0 || in.mm_per_px < 0.0) {
        cli_error("report: --fps and --mm-per-px must be > 0");
        return CLI_USAGE;
    }
    const cli_path paths[] = {CLI_IN("INPUT", input), CLI_OUT("-o", output)};
    if (cli_check_paths("report", paths, 2) != CLI_CONTINUE)
        return CLI_USAGE;
    if (!gls_plot_available()) {
        cli_error("report: this build has no cairo, so it cannot draw; "
                  "install libcairo2-dev and rebuild");
        return CLI_USAGE;
    }
    in.input = input;
    in.kind = pipeline_classify(input);
    in.side = cli_run_sides[side];
    if (pipeline_needs_calibration(&in)) {
        /* Before the extraction: without mm the inversion cannot run. */
        cli_error("report: %s: no calibration: give --mm-per-px X, %s", input,
                  PIPELINE_CALIBRATION_HINT);
        return CLI_USAGE;
    }
    const double nominal = pipeline_nominal_fps(&in);
    if (nominal > 0.0) {
        cli_error("report: %s: the video states %g fps, too slow for any f0 of the folds: "
                  "give --fps HZ, %s", input, nominal, PIPELINE_FPS_HINT);
        return CLI_USAGE;
    }
    char stamp[PATH_MAX + 512];
    if (pipeline_stamp(&in, stamp, sizeof stamp) != 0) {
        cli_error("%s", stamp);
        return CLI_DATA;
    }
    char tmpdir[] = "/tmp/glissando-report-XXXXXX";
    const char *work = dir;
    if (!work) {
        if (!mkdtemp(tmpdir)) {
            cli_error("report: cannot make a temporary folder: %s",
                      strerror(errno));
            return CLI_DATA;
        }
        work = tmpdir;
    }
    if (pipeline_clean(work) != 0) {
        cli_error("%s: cannot use the folder: %s", work, strerror(errno));
        return CLI_DATA;
    }
    const pid_t pid = pipeline_start(&in, work, stamp);
    int wstatus = 0;
    if (pid < 0 || waitpid(pid, &wstatus, 0) != pid) {
        cli_error("report: cannot start the work: %s", strerror(errno));
        return CLI_DATA;
    }
    const int failed = pipeline_finish(work, stamp, wstatus, batch);
    replay_log(work, dir, input);
    int out = CLI_DATA;
    if (!failed) {
        char pdf[PATH_MAX];
        snprintf(pdf, sizeof pdf, "%s/%s", work, PIPELINE_REPORT);
        out = copy_file(pdf, output, batch);
        if (out == CLI_OK)
            printf("report: %s -> %s%s%s\n", input, output,
                   dir ? "; every output in " : "", dir ? dir : "");
    } else {
        pipeline_status s;
        if (pipeline_status_read(work, &s) == 0 && strcmp(s.stage, "worker") == 0)
            cli_error("report: %s: %s", input, s.reason);
    }
    if (!dir)
        remove_folder(work);
    return out;
}
