/* Status messages and diagnostics (see glissando/status.h). */
#include "glissando/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *gls_strerror(gls_status status)
{
    switch (status) {
#define GLS_STATUS_CASE(name, value, text)                                   \
    case name:                                                               \
        return text;
        GLS_STATUS_LIST(GLS_STATUS_CASE)
#undef GLS_STATUS_CASE
    }
    return "unknown status";
}

void gls_diag_clear(gls_diag *diag)
{
    if (diag)
        memset(diag, 0, sizeof *diag);
}

void gls_diag_set(gls_diag *diag, const char *fmt, ...)
{
    va_list ap;
    if (!diag)
        return;
    va_start(ap, fmt);
    vsnprintf(diag->message, sizeof diag->message, fmt, ap);
    va_end(ap);
}

void gls_diag_at(gls_diag *diag, const char *file, size_t line, size_t column,
                 const char *column_name)
{
    if (!diag)
        return;
    snprintf(diag->file, sizeof diag->file, "%s", file ? file : "");
    diag->line = line;
    diag->column = column;
    snprintf(diag->column_name, sizeof diag->column_name, "%s",
             column_name ? column_name : "");
}
