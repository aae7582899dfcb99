/* What the program prints besides its results: one-line errors and
 * progress on a terminal. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "glissando/columns.h"
#include "glissando/traj.h"

/* The last error line said (cli_last_error). */
static char last_error[1024];

const char *cli_last_error(void)
{
    return last_error;
}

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
    memcpy(last_error, msg, sizeof last_error);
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


static gls_warning_list *process_warnings;

gls_warning_list *cli_warnings(void)
{
    if (!process_warnings)
        process_warnings = gls_warning_list_alloc();
    return process_warnings;
}

void cli_warnings_print(size_t from)
{
    cli_warnings_print_range(from, gls_warning_list_count(cli_warnings()));
}

void cli_warnings_print_range(size_t from, size_t to)
{
    cli_warnings_print_list(cli_warnings(), from, to);
}

void cli_warnings_print_list(const gls_warning_list *l, size_t from, size_t to)
{
    for (size_t i = from; i < to && i < gls_warning_list_count(l); i++) {
        const gls_warning *w = gls_warning_list_get(l, i);
        fprintf(stderr, "glissando: %s: %s\n",
                gls_warning_severity_name(w->severity), w->message);
    }
}

/* Appends code over t0_s..t1_s; prints it when print is set. Out of
 * memory, the line is printed all the same. */
static void warn(int print, gls_warning_code code, double t0_s, double t1_s,
                 va_list ap)
{
    gls_warning_list *l = cli_warnings();
    const size_t n = gls_warning_list_count(l);
    va_list again;
    va_copy(again, ap);
    if (gls_warning_list_vadd(l, code, t0_s, t1_s, ap) == GLS_OK) {
        if (print)
            cli_warnings_print(n);
    } else {
        fprintf(stderr, "glissando: %s: ",
                gls_warning_severity_name(gls_warning_severity_of(code)));
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
        vfprintf(stderr, gls_warning_format(code), again);
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
        fputc('\n', stderr);
    }
    va_end(again);
}

void cli_warn(gls_warning_code code, ...)
{
    va_list ap;
    va_start(ap, code);
    warn(1, code, NAN, NAN, ap);
    va_end(ap);
}

void cli_warn_span(gls_warning_code code, double t0_s, double t1_s, ...)
{
    va_list ap;
    va_start(ap, t1_s);
    warn(1, code, t0_s, t1_s, ap);
    va_end(ap);
}

void cli_warn_later(gls_warning_code code, double t0_s, double t1_s, ...)
{
    va_list ap;
    va_start(ap, t1_s);
    warn(0, code, t0_s, t1_s, ap);
    va_end(ap);
}

int cli_test_warning(void)
{
#ifdef GLS_TESTING
    const char *v = getenv("GLS_TEST_WARNING");
    return v && strcmp(v, "1") == 0;
#else
    return 0;
#endif
}

int cli_exit_for(gls_status st)
{
    return st == GLS_OK ? CLI_OK : CLI_DATA;
}

const char *cli_meta_text(const char *s, char *buf, size_t cap)
{
    return gls_traj_meta_text(s, buf, cap);
}

void cli_column_names(const int *ids, size_t n, const char **names)
{
    for (size_t i = 0; i < n; i++)
        names[i] = gls_column_name((gls_column_id)ids[i]);
}

int cli_check_signal_options(const gls_signal_options *p, int have_window)
{
    if (have_window && !(p->window_s > 0.0)) {
        cli_error("--window %g must be > 0 s (leave it out for the default, "
                  "4 periods of --fmin)", p->window_s);
        return CLI_USAGE;
    }
    gls_diag diag;
    gls_diag_clear(&diag);
    if (gls_signal_options_check(p, &diag) != GLS_OK) {
        cli_diag_error(GLS_ERANGE, &diag, NULL);
        return CLI_USAGE;
    }
    return CLI_CONTINUE;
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
