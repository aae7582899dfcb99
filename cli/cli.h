/* The glissando program: shared helpers of the subcommands. Only the
 * program prints and exits; the library reports through gls_status and
 * gls_diag. */
#ifndef GLISSANDO_CLI_H
#define GLISSANDO_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "glissando/columns.h"
#include "glissando/signal.h"
#include "glissando/status.h"
#include "glissando/warning.h"

/* Exit codes (SPEC §5). */
enum { CLI_OK = 0, CLI_DATA = 1, CLI_USAGE = 2 };

/* cli_parse's "go on": neither help was shown nor a usage error found. */
enum { CLI_CONTINUE = -1 };

/* The last line cli_error printed (without "glissando: "), "" before
 * any. */
const char *cli_last_error(void);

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


/* ---- Warnings and notes (glissando/warning.h) ----
 *
 * Every stage of the process appends its warnings to one list, the
 * process's: the program prints them from it ("glissando: warning: ..."),
 * invert's summary carries its own, and the worker of report and run
 * hands the list on to the report and the batch's status. */

/* The process's list (NULL only when out of memory). */
gls_warning_list *cli_warnings(void);

/* Appends code (the whole recording) with the table's format filled from
 * the arguments, and prints it as one line on stderr. */
void cli_warn(gls_warning_code code, ...);

/* cli_warn over the span t0_s to t1_s of the recording. */
void cli_warn_span(gls_warning_code code, double t0_s, double t1_s, ...);

/* cli_warn_span without printing (cli_warnings_print does, later). */
void cli_warn_later(gls_warning_code code, double t0_s, double t1_s, ...);

/* Prints the process's warnings from the from-th on, one line each. */
void cli_warnings_print(size_t from);

/* Prints the process's warnings from the from-th to before the to-th. */
void cli_warnings_print_range(size_t from, size_t to);

/* Prints l's warnings from the from-th to before the to-th, one line each
 * as cli_warnings_print does. */
void cli_warnings_print_list(const gls_warning_list *l, size_t from, size_t to);

/* Non-zero when this test build raises its test warning
 * (GLS_WARNING_TEST): built with GLS_TESTING (the test build
 * glissando_testhooks, tests/CMakeLists.txt) and GLS_TEST_WARNING=1 in
 * the environment. Always 0 in the program as installed. */
int cli_test_warning(void);

/* ---- Options from a table (as git's parse-options) ----
 *
 * Each subcommand describes its options in a table of cli_option, ended
 * by an entry with name NULL, and hands it to cli_parse in a
 * cli_command_spec. The same table gives the values (through target) and
 * the help text ('glissando help CMD', 'CMD --help'). */

typedef enum {
    CLI_OPT_FLAG,    /* no value; int *target set to 1 */
    CLI_OPT_STRING,  /* const char **target = the value */
    CLI_OPT_DOUBLE,  /* double *target, a finite number */
    CLI_OPT_ULONG,   /* unsigned long *target, a whole number >= 0 */
    CLI_OPT_RANGE,   /* "A" or "A:B" to double target[2] (B = A if absent) */
    CLI_OPT_DOUBLES, /* exactly count finite numbers, sep between them, to
                      * double target[count] */
    CLI_OPT_ULONGS,  /* the same with whole numbers, unsigned long[count] */
    CLI_OPT_CHOICE   /* one of choices (NULL-terminated); int *target = its
                      * index */
} cli_opt_kind;

typedef struct {
    const char *name;        /* long name, "--fs"; NULL ends a table */
    cli_opt_kind kind;
    void *target;            /* where the value goes (type: see the kind) */
    const char *placeholder; /* the value in the help, "HZ"; NULL for flags */
    const char *help;        /* one paragraph, wrapped when printed; a '\n'
                              * starts a new line */
    /* Optional, by designated initialiser: */
    const char *alias;       /* a short name, "-o" */
    int *seen;               /* set to 1 when the option is given */
    const char **text;       /* set to the value's text when given */
    const char *const *choices; /* CLI_OPT_CHOICE */
    unsigned count;          /* CLI_OPT_DOUBLES, CLI_OPT_ULONGS */
    char sep;                /* their separator, ',' if 0 */
    const char *what;        /* their error's wording after the placeholder:
                              * "--roi needs x,y,w,h <what>, got '...'" */
} cli_option;

/* A table entry's five common fields, designated so that the optional
 * ones may follow: {CLI_OPTION("--fs", CLI_OPT_DOUBLE, &fs, "HZ", "help"),
 * .seen = &have_fs}. */
#define CLI_OPTION(name_, kind_, target_, placeholder_, help_)               \
    .name = (name_), .kind = (kind_), .target = (target_),                   \
    .placeholder = (placeholder_), .help = (help_)
/* The end of a table. */
#define CLI_OPTIONS_END {.name = NULL}

typedef struct {
    const char *name;        /* the subcommand, "invert" */
    const char *usage;       /* synopsis line(s), "usage: glissando ..." */
    const char *description; /* paragraph(s) between usage and options */
    const cli_option *options;
    const char *epilogue;    /* printed after the options, or NULL */
    /* Arguments that are not options ("-" is one): at most this many, */
    size_t max_positional;
    /* named so in "NAME: one <positional_name> only ('X' is extra)". */
    const char *positional_name;
} cli_command_spec;

/* Parses argv[1..argc-1] (argv[0] is the subcommand's name) against
 * spec's table: "--name V", "--name=V", the alias, flags alone; other
 * arguments go to positional[0..max_positional-1] in order, their count to
 * *npositional (both may be NULL when max_positional is 0). "--help" or
 * "-h" anywhere prints the help to stdout. Returns CLI_CONTINUE to go on,
 * CLI_OK after help, CLI_USAGE after one error line (unknown option,
 * missing value, bad number, too many arguments). Targets of options not
 * given are left as they were: set the defaults first. */
int cli_parse(const cli_command_spec *spec, int argc, char **argv,
              const char **positional, size_t *npositional);

/* Prints spec's help (usage, description, options, epilogue) to fp. */
void cli_print_help(const cli_command_spec *spec, FILE *fp);

/* What cli_parse does on --help: spec's help, or its man page after
 * cli_help_as_man (cli/man.c). Returns CLI_OK. */
int cli_print_help_as_asked(const cli_command_spec *spec, FILE *fp);

/* Number parsing: each prints one error line naming opt and returns
 * non-zero if text is not what the option needs. */
int cli_parse_double(const char *opt, const char *text, double *out);
int cli_parse_pair(const char *opt, const char *text, double *a, double *b);
int cli_parse_ulong(const char *opt, const char *text, unsigned long *out);

/* ---- The files of a run ----
 *
 * Every command hands cli_check_paths all the files it will read and
 * write before any work, so that no output replaces an input or another
 * output of the same run, and no output replaces a FIFO, device or folder. */

typedef enum {
    CLI_PATH_INPUT,  /* a file read (an image-sequence pattern stands for
                      * the frames it matches) */
    CLI_PATH_OUTPUT, /* a file written */
    CLI_PATH_FOLDER  /* a folder written into: the files names[] (with
                      * .png, .svg, .pdf each if figures), or, with names
                      * NULL, any file matching glob ("*" if NULL) */
} cli_path_kind;

typedef struct {
    cli_path_kind kind;
    const char *option;       /* how the command line gave it: "-o" */
    const char *path;         /* NULL: not given, skipped */
    const char *const *names; /* CLI_PATH_FOLDER: NULL-terminated */
    int figures;
    const char *glob;
} cli_path;

/* Table entries: an input, an output file, a figure folder, a folder of
 * files matching glob. */
#define CLI_IN(opt, path) {CLI_PATH_INPUT, (opt), (path), NULL, 0, NULL}
#define CLI_OUT(opt, path) {CLI_PATH_OUTPUT, (opt), (path), NULL, 0, NULL}
#define CLI_FIGURES(opt, path, names)                                        \
    {CLI_PATH_FOLDER, (opt), (path), (names), 1, NULL}
#define CLI_FILES(opt, path, glob) {CLI_PATH_FOLDER, (opt), (path), NULL, 0, (glob)}

/* The figure names of each command's --plot folder (NULL-terminated). */
extern const char *const cli_figures_invert[];
extern const char *const cli_figures_simulate[];
extern const char *const cli_figures_analyze[];
extern const char *const cli_figures_plot[];

/* Checks paths[0..n-1]: no output (or file of an output folder) may be an
 * input or another output, and none may be an existing non-regular file.
 * Returns CLI_CONTINUE, or CLI_USAGE after one error line naming both. */
int cli_check_paths(const char *cmd, const cli_path *paths, size_t n);

/* The whole file at path as a NUL-terminated string (malloc'ed; the
 * caller frees it), or NULL when it cannot be opened (errno says why) or
 * memory runs out. */
char *cli_read_text(const char *path);

/* The one rule of analyze and invert for the analysis options, before any
 * work: --window, when given, is > 0 (0 is not "the default": leave it
 * out), and the rest passes gls_signal_options_check. Returns
 * CLI_CONTINUE, or CLI_USAGE after one error line. What depends on the
 * recording's rate is checked later, as the data's (exit 1). */
int cli_check_signal_options(const gls_signal_options *p, int have_window);

/* s as one metadata line's text: a line break as \n, a carriage return as
 * \r, a backslash as \\ (so that a file name with a line break cannot end
 * the '# key=value' line), into buf of cap bytes (truncated). Returns
 * buf. */
const char *cli_meta_text(const char *s, char *buf, size_t cap);

/* The names of the n columns ids (glissando/columns.h) into names: what
 * the readers of the program pass to gls_table_read. */
void cli_column_names(const int *ids, size_t n, const char **names);

/* The caption of the analysis figures (analyze --plot, plot --params of
 * its frames): the source as its metadata line has it, the rate, and
 * whether the frames are the cycles'. */
void cli_analysis_caption(char *buf, size_t cap, const char *source,
                          double fs_hz, int from_cycles);

/* Progress on stderr, only when stderr is a terminal: fraction in [0, 1];
 * call cli_progress_done at the end. */
void cli_progress(const char *label, double fraction);
void cli_progress_done(void);

#endif
