/* The glissando program: shared helpers of the subcommands. Only the
 * program prints and exits; the library reports through gls_status and
 * gls_diag. */
#ifndef GLISSANDO_CLI_H
#define GLISSANDO_CLI_H

#include <stddef.h>

#include "glissando/status.h"

/* Exit codes (SPEC §5). */
enum { CLI_OK = 0, CLI_DATA = 1, CLI_USAGE = 2 };

/* A subcommand: its entry point, a one-line summary and its usage text. */
typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
    const char *usage;
} cli_command;

/* The command table (cli/main.c). */
extern const cli_command cli_commands[];
extern const size_t cli_command_count;

/* Prints "glissando: <message>" as one line on stderr. */
void cli_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Prints a library failure as one line: "glissando: FILE:LINE:COL (NAME):
 * MESSAGE" with whatever parts diag has, or gls_strerror(st) as message. */
void cli_diag_error(gls_status st, const gls_diag *diag, const char *context);

/* Maps a library status to an exit code (data errors are 1). */
int cli_exit_for(gls_status st);

/* Prints the usage of command name to stdout. Returns CLI_OK, or
 * CLI_USAGE if there is no such command. */
int cli_print_usage(const char *name);

/* Option parsing helpers: each prints one error line and returns non-zero
 * if text is not what the option needs. */
int cli_parse_double(const char *opt, const char *text, double *out);
int cli_parse_pair(const char *opt, const char *text, double *a, double *b);
int cli_parse_ulong(const char *opt, const char *text, unsigned long *out);

/* Matches argv[*i] against option name ("--fs"), as "--fs V" or "--fs=V".
 * Returns 1 and sets *value (advancing *i past a separate value) on a
 * match, 0 if argv[*i] is another option, -1 (error printed) if the value
 * is missing. */
int cli_match(const char *name, int argc, char **argv, int *i,
              const char **value);

/* Handles the "--help"/"-h" convention for command name: returns 1 if argv
 * asks for help (usage is then printed), else 0. */
int cli_wants_help(const char *name, int argc, char **argv);

/* Progress on stderr, only when stderr is a terminal: fraction in [0, 1];
 * call cli_progress_done at the end. */
void cli_progress(const char *label, double fraction);
void cli_progress_done(void);

#endif
