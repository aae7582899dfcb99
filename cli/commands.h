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

/* The extract stage as cmd_extract runs it: the paths checked, then
 * gls_pipeline_extract, its warnings and error printed and, done, what
 * was found on stdout: for the report's pipeline too. Returns the exit
 * code. */
int extract_stage(const gls_pipeline_extract_options *o);

/* Names in o's advice the options that extract, report and run share
 * (--fps, --roi, --mask-offset, --mask). */
void extract_name_options(gls_pipeline_extract_options *o);
int cmd_render(int argc, char **argv, gls_output_batch *batch);
int cmd_invert(int argc, char **argv, gls_output_batch *batch);

/* The files of the invert stage (NULL: not written), and the batch they
 * join (NULL: each renamed into place when written, as in the worker of
 * report and run, whose stages follow one another). */
typedef struct {
    const char *params, *fit, *summary, *plot_dir, *wav;
    gls_output_batch *batch;
} invert_files;

/* The invert stage as cmd_invert runs it: the paths checked and the
 * figures' folder made, then gls_pipeline_invert_run and the library's
 * writers, the warnings and errors printed (with the options that would
 * help): for the report's pipeline too. Returns the exit code. */
int invert_stage(const char *input, const gls_pipeline_invert_options *o,
                 const invert_files *f);
int cmd_verify(int argc, char **argv, gls_output_batch *batch);
int cmd_plot(int argc, char **argv, gls_output_batch *batch);
int cmd_import_contours(int argc, char **argv, gls_output_batch *batch);

/* The import-contours stage as cmd_import_contours runs it
 * (gls_pipeline_import_contours), its notes and error printed: for the
 * report's pipeline too. Returns the exit code. */
int contours_stage(const char *input, const gls_pipeline_contours_options *o,
                   const char *output);
int cmd_measure(int argc, char **argv, gls_output_batch *batch);

/* The measure stage as cmd_measure runs it (gls_pipeline_measure), its
 * note and error printed: for the report's pipeline too. Returns the exit
 * code. */
int measure_stage(const char *input, const gls_pipeline_measure_options *o,
                  const char *csv, const char *summary);
int cmd_report(int argc, char **argv, gls_output_batch *batch);
int cmd_run(int argc, char **argv, gls_output_batch *batch);

#endif
