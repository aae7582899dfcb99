/* The subcommands: one cmd_<name>.c each, listed in main.c's table (as
 * git.c's). Each parses its own options from its table (cli.h), so that
 * 'glissando help NAME' is 'glissando NAME --help'.
 *
 * A new subcommand: cli/cmd_<name>.c with int cmd_<name>(int argc, char
 * **argv, gls_output_batch *batch), which sets its defaults, describes
 * its options in a cli_option table inside a cli_command_spec (usage,
 * description, options, positional arguments) and calls cli_parse
 * first; its declaration below; {name, cmd_<name>, summary} in main.c's
 * table; the file in CMakeLists.txt's glissando_cli sources.
 *
 * A new option: one entry in its command's table,
 *   {CLI_OPTION("--name", CLI_OPT_DOUBLE, &target, "VALUE",
 *               "what it does, in which unit (default X)")},
 * with .alias, .seen, .text, .choices or .count/.sep/.what as needed;
 * range checks that need the value follow cli_parse. The help follows the
 * table by itself. */
#ifndef GLISSANDO_COMMANDS_H
#define GLISSANDO_COMMANDS_H

#include "glissando/output.h"
#include "glissando/pipeline.h"

#include <stddef.h>
#include <stdio.h>

/* A subcommand: its name, its entry point (argv[0] is the name) and a
 * one-line summary for the overview. The entry point writes its outputs
 * into batch (glissando/output.h), which main.c ends after it: renamed
 * into place together when it succeeds, removed when it fails (a
 * command writes all of its outputs or none). batch is NULL for the
 * help, which writes nothing. */
typedef struct {
    const char *name;
    int (*run)(int argc, char **argv, gls_output_batch *batch);
    const char *summary;
} cli_command;

/* The table (cli/main.c). */
extern const cli_command cli_commands[];
extern const size_t cli_command_count;

/* Man pages (cli/man.c), from the same tables as the help: after
 * cli_help_as_man(c), c's --help prints its page glissando-NAME(1)
 * instead of the help; cli_print_man_overview prints glissando(1) with
 * the count commands of commands (main.c passes its table). */
void cli_help_as_man(const cli_command *c);
void cli_print_man_overview(FILE *fp, const cli_command *commands, size_t count);

int cmd_simulate(int argc, char **argv, gls_output_batch *batch);
int cmd_analyze(int argc, char **argv, gls_output_batch *batch);
int cmd_extract(int argc, char **argv, gls_output_batch *batch);

/* What the extract stage (gls_pipeline_extract with o) ended with, as
 * cmd_extract prints it: the error (st not GLS_OK), else what was found,
 * on stdout. For the report's worker too (its warnings printed before). */
void extract_print(const gls_pipeline_extract_options *o,
                   const gls_pipeline_extract_result *r, gls_status st,
                   const gls_diag *diag);
int cmd_render(int argc, char **argv, gls_output_batch *batch);
int cmd_invert(int argc, char **argv, gls_output_batch *batch);

/* Prints why gls_pipeline_invert_run of input failed with st (r and diag
 * its), with the options that would help, as cmd_invert says it. For the
 * report's worker too. */
void invert_print_failure(const char *input, gls_status st,
                          const gls_pipeline_invert_run_result *r, const gls_diag *diag);
int cmd_verify(int argc, char **argv, gls_output_batch *batch);
int cmd_plot(int argc, char **argv, gls_output_batch *batch);
int cmd_import_contours(int argc, char **argv, gls_output_batch *batch);

int cmd_measure(int argc, char **argv, gls_output_batch *batch);

/* Prints why gls_pipeline_measure of input failed with st and diag, as
 * cmd_measure says it (column: the column asked for, NULL: none). For the
 * report's worker too. */
void measure_print_failure(const char *input, const char *column, gls_status st,
                           const gls_diag *diag);
int cmd_report(int argc, char **argv, gls_output_batch *batch);
int cmd_run(int argc, char **argv, gls_output_batch *batch);

#endif
