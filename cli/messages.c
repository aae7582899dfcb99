/* What the program prints besides its results: one-line errors and
 * progress on a terminal. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <unistd.h>

#include "cli.h"
#include "glissando/columns.h"
#include "glissando/traj.h"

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

int cli_in_pipeline = 0;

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
