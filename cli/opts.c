/* Shared helpers of the subcommands: errors, numbers, progress. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

void cli_error(const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* One line, whatever the message holds. */
    for (char *c = msg; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    fprintf(stderr, "glissando: %s\n", msg);
}

void cli_diag_error(gls_status st, const gls_diag *diag, const char *context)
{
    char where[700] = "";
    const char *msg = gls_strerror(st);
    if (diag) {
        size_t n = 0;
        if (diag->file[0])
            n += (size_t)snprintf(where + n, sizeof where - n, "%s:", diag->file);
        if (diag->line && n < sizeof where)
            n += (size_t)snprintf(where + n, sizeof where - n, "%zu:", diag->line);
        if (diag->column && n < sizeof where)
            n += (size_t)snprintf(where + n, sizeof where - n, "%zu:",
                                  diag->column);
        if (diag->column_name[0] && n < sizeof where)
            n += (size_t)snprintf(where + n, sizeof where - n, " column %s:",
                                  diag->column_name);
        if (n > 0 && n < sizeof where)
            snprintf(where + n, sizeof where - n, " ");
        if (diag->message[0])
            msg = diag->message;
    }
    if (context && context[0])
        cli_error("%s%s: %s", where, context, msg);
    else
        cli_error("%s%s", where, msg);
}

int cli_exit_for(gls_status st)
{
    return st == GLS_OK ? CLI_OK : CLI_DATA;
}

int cli_print_usage(const char *name)
{
    for (size_t i = 0; i < cli_command_count; i++) {
        if (strcmp(cli_commands[i].name, name) == 0) {
            fputs(cli_commands[i].usage, stdout);
            return CLI_OK;
        }
    }
    return CLI_USAGE;
}

int cli_wants_help(const char *name, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            cli_print_usage(name);
            return 1;
        }
    }
    return 0;
}

int cli_parse_double(const char *opt, const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    const double v = text ? strtod(text, &end) : 0.0;
    if (!text || end == text || *end != '\0' || !isfinite(v) || errno == ERANGE) {
        cli_error("%s needs a finite number, got '%s'", opt, text ? text : "");
        return 1;
    }
    *out = v;
    return 0;
}

int cli_parse_pair(const char *opt, const char *text, double *a, double *b)
{
    const char *colon = strchr(text, ':');
    if (!colon) {
        if (cli_parse_double(opt, text, a))
            return 1;
        *b = *a;
        return 0;
    }
    char first[128];
    const size_t n = (size_t)(colon - text);
    if (n >= sizeof first) {
        cli_error("%s: '%s' is too long", opt, text);
        return 1;
    }
    memcpy(first, text, n);
    first[n] = '\0';
    if (strchr(colon + 1, ':')) {
        cli_error("%s takes A or A:B, got '%s'", opt, text);
        return 1;
    }
    return cli_parse_double(opt, first, a) || cli_parse_double(opt, colon + 1, b);
}

int cli_parse_ulong(const char *opt, const char *text, unsigned long *out)
{
    char *end = NULL;
    errno = 0;
    if (!text || text[0] == '-' || text[0] == '\0') {
        cli_error("%s needs a non-negative whole number, got '%s'", opt,
                  text ? text : "");
        return 1;
    }
    const unsigned long v = strtoul(text, &end, 10);
    if (*end != '\0' || errno == ERANGE) {
        cli_error("%s needs a non-negative whole number, got '%s'", opt, text);
        return 1;
    }
    *out = v;
    return 0;
}

static int progress_shown;

void cli_progress(const char *label, double fraction)
{
    if (!isatty(STDERR_FILENO))
        return;
    static int last = -1;
    const int pct = (int)lrint(100.0 * fmin(1.0, fmax(0.0, fraction)));
    if (pct == last && progress_shown)
        return;
    last = pct;
    fprintf(stderr, "\r%s %3d%%", label, pct);
    fflush(stderr);
    progress_shown = 1;
}

void cli_progress_done(void)
{
    if (progress_shown && isatty(STDERR_FILENO)) {
        fputs("\r\033[K", stderr);
        fflush(stderr);
    }
    progress_shown = 0;
}

int cli_match(const char *name, int argc, char **argv, int *i,
              const char **value)
{
    const char *arg = argv[*i];
    const size_t n = strlen(name);
    if (strncmp(arg, name, n) != 0)
        return 0;
    if (arg[n] == '=') {
        *value = arg + n + 1;
        return 1;
    }
    if (arg[n] != '\0')
        return 0;
    if (*i + 1 >= argc) {
        cli_error("%s needs a value", name);
        return -1;
    }
    *i += 1;
    *value = argv[*i];
    return 1;
}
