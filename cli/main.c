/* glissando: one program, subcommands from a table (as git.c does). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/video.h"

const cli_command cli_commands[] = {
    {"simulate", cmd_simulate, "simulate the two-mass model (a recording)",
     cmd_simulate_usage},
    {"analyze", cmd_analyze, "f0 contour, envelope and glottal cycles of a "
     "trajectory", cmd_analyze_usage},
    {"extract", cmd_extract, "vocal-fold edge trajectories from a high-speed "
     "video", cmd_extract_usage},
    {"render", cmd_render, "a synthetic high-speed video of a trajectory",
     cmd_render_usage},
    {"invert", cmd_invert, "fit the model to a trajectory: Q(t), m, k, Ps(t)",
     cmd_invert_usage},
    {"verify", cmd_verify, "the seed's synthetic verification (invert known "
     "glides)", cmd_verify_usage},
    {"plot", cmd_plot, "redraw the figures from saved CSV files",
     cmd_plot_usage},
    {"import-contours", cmd_import_contours,
     "segmented glottal contours to a trajectory CSV",
     cmd_import_contours_usage},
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

int main(int argc, char **argv)
{
    /* FFmpeg quiet, its last error quoted in the library's diagnostics:
     * process-wide, so the program sets it, once. */
    gls_video_log_capture();
    if (argc < 2) {
        print_overview(stderr);
        return CLI_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        print_overview(stdout);
        return CLI_OK;
    }
    if (strcmp(name, "--version") == 0) {
        puts("glissando 0.1.0");
        return CLI_OK;
    }
    if (strcmp(name, "help") == 0) {
        if (argc < 3) {
            print_overview(stdout);
            return CLI_OK;
        }
        if (cli_print_usage(argv[2]) != CLI_OK) {
            cli_error("no command '%s'; 'glissando --help' lists them", argv[2]);
            return CLI_USAGE;
        }
        return CLI_OK;
    }
    for (size_t i = 0; i < cli_command_count; i++) {
        if (strcmp(cli_commands[i].name, name) == 0) {
            if (cli_wants_help(name, argc - 1, argv + 1))
                return CLI_OK;
            return cli_commands[i].run(argc - 1, argv + 1);
        }
    }
    cli_error("no command '%s'; 'glissando --help' lists them", name);
    return CLI_USAGE;
}
