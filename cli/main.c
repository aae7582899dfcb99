/* glissando: one program, subcommands from a table (as git.c does). */
#include <gsl/gsl_errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "glissando/output.h"
#include "glissando/video.h"
#include "glissando_version.h"

const cli_command cli_commands[] = {
    {"simulate", cmd_simulate, "simulate the two-mass model (a recording)"},
    {"analyze", cmd_analyze, "f0 contour, envelope and glottal cycles of a "
     "trajectory"},
    {"extract", cmd_extract, "vocal-fold edge trajectories from a high-speed "
     "video"},
    {"render", cmd_render, "a synthetic high-speed video of a trajectory"},
    {"invert", cmd_invert, "fit the model to a trajectory: Q(t), m, k, Ps(t)"},
    {"verify", cmd_verify, "the seed's synthetic verification (invert known "
     "glides)"},
    {"plot", cmd_plot, "redraw the figures from saved CSV files"},
    {"import-contours", cmd_import_contours,
     "segmented glottal contours to a trajectory CSV"},
    {"measure", cmd_measure, "glottal-area-waveform measures per cycle "
     "(open quotient, jitter, ...)"},
    {"report", cmd_report, "one recording to a PDF report (extract, invert, "
     "measure, figures)"},
    {"run", cmd_run, "a batch of recordings to reports, a summary table and "
     "an index page"},
};
const size_t cli_command_count = sizeof cli_commands / sizeof cli_commands[0];

static void print_overview(FILE *fp)
{
    fputs("usage: glissando COMMAND [options]\n\n"
          "Vocal-fold two-mass model, its inversion from high-speed "
          "glottography, and the tools around it.\n\ncommands:\n", fp);
    for (size_t i = 0; i < cli_command_count; i++)
        fprintf(fp, "  %-16s %s\n", cli_commands[i].name,
                cli_commands[i].summary);
    fputs("  help COMMAND     print the usage of COMMAND\n\n"
          "Exit status: 0 success, 1 bad data or a failed run, 2 bad usage.\n",
          fp);
}

static const cli_command *find_command(const char *name)
{
    for (size_t i = 0; i < cli_command_count; i++)
        if (strcmp(cli_commands[i].name, name) == 0)
            return &cli_commands[i];
    cli_error("no command '%s'; 'glissando --help' lists them", name);
    return NULL;
}

/* SIGINT, SIGTERM: no temporary file is left behind (the older outputs
 * stay as they were), then the default action, so that the caller sees
 * the signal. Only async-signal-safe calls. */
static char interrupted[600];
static size_t interrupted_len;
static pid_t main_pid;
/* Set once the command's outputs are in place: a signal that came while
 * they were renamed (held until the renames were done) finds the run
 * finished, and is let pass (saying "nothing written" would be false). */
static volatile sig_atomic_t outputs_placed;

static void on_signal(int sig)
{
    if (outputs_placed)
        return;
    gls_output_remove_temporaries();
    /* What was left as it was, said once: by the program, not by the
     * workers it forked (run), which get the same Ctrl-C. */
    if (getpid() == main_pid && interrupted_len)
        (void)!write(STDERR_FILENO, interrupted, interrupted_len);
    signal(sig, SIG_DFL);
    raise(sig);
}

/* Runs c with a batch for its outputs: renamed into place together when
 * it succeeds and removed when it fails (a command writes all of its
 * outputs or none). */
static int run_command(const cli_command *c, int argc, char **argv)
{
    main_pid = getpid();
    if (strcmp(c->name, "run") == 0)
        snprintf(interrupted, sizeof interrupted,
                 "glissando: run: interrupted; the recordings finished so "
                 "far are kept: the same command again resumes\n");
    else
        snprintf(interrupted, sizeof interrupted,
                 "glissando: %s: interrupted; nothing written, the older "
                 "files as they were\n", c->name);
    interrupted_len = strlen(interrupted);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    gls_output_batch *batch = gls_output_batch_new();
    if (!batch) {
        cli_error("%s: out of memory", c->name);
        return CLI_DATA;
    }
    int rc = c->run(argc, argv, batch);
    gls_diag diag;
    gls_diag_clear(&diag);
    /* The renames and their outcome as one step for the signals. */
    sigset_t hold, old;
    sigemptyset(&hold);
    sigaddset(&hold, SIGINT);
    sigaddset(&hold, SIGTERM);
    sigprocmask(SIG_BLOCK, &hold, &old);
    const gls_status st = gls_output_batch_end(batch, rc == CLI_OK, &diag);
    outputs_placed = rc == CLI_OK && st == GLS_OK;
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (st != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, NULL);
        rc = CLI_DATA;
    }
    return rc;
}

/* 'glissando help [COMMAND]', and for the build (undocumented in the
 * overview): 'help --commands' lists the commands one a line, 'help --man
 * [COMMAND]' prints glissando(1) or glissando-COMMAND(1) (cli/man.c). */
static int run_help(int argc, char **argv)
{
    int man = 0;
    if (argc > 0 && strcmp(argv[0], "--commands") == 0) {
        for (size_t i = 0; i < cli_command_count; i++)
            puts(cli_commands[i].name);
        return CLI_OK;
    }
    if (argc > 0 && strcmp(argv[0], "--man") == 0) {
        man = 1;
        argc--;
        argv++;
    }
    if (argc < 1) {
        if (man)
            cli_print_man_overview(stdout, cli_commands, cli_command_count);
        else
            print_overview(stdout);
        return CLI_OK;
    }
    const cli_command *c = find_command(argv[0]);
    if (!c)
        return CLI_USAGE;
    if (man)
        cli_help_as_man(c);
    /* The command prints its own help, from its option table. */
    char help_flag[] = "--help";
    char *help_argv[] = {argv[0], help_flag, NULL};
    return c->run(2, help_argv, NULL);
}

int main(int argc, char **argv)
{
    /* The library checks every GSL return itself; GSL's default handler
     * would abort the program instead. */
    gsl_set_error_handler_off();
    /* FFmpeg quiet, its last error quoted in the library's diagnostics
     * (FFmpeg's log callback is process-wide: the program sets it). */
    gls_video_log_capture();
    if (argc < 2) {
        /* As git: the overview where it can be read or paged, and the exit
         * status of a usage error, with one line on stderr that says so
         * where only stderr is seen (a script's log). */
        print_overview(stdout);
        cli_error("no command given; 'glissando help COMMAND' prints a "
                  "command's options");
        return CLI_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        print_overview(stdout);
        return CLI_OK;
    }
    if (strcmp(name, "--version") == 0) {
        puts("glissando " GLISSANDO_VERSION);
        return CLI_OK;
    }
    if (strcmp(name, "help") == 0)
        return run_help(argc - 2, argv + 2);
    const cli_command *c = find_command(name);
    return c ? run_command(c, argc - 1, argv + 1) : CLI_USAGE;
}
