/* Warnings and notes as data (see glissando/warning.h). */
#include "glissando/warning.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/grow.h"

static const struct {
    gls_warning_severity severity;
    const char *name, *format;
} table[GLS_WARNING_COUNT] = {
#define GLS_WARNING_ENTRY(code, severity, name, format)                      \
    [code] = {GLS_WARNING_SEVERITY_##severity, name, format},
    GLS_WARNING_TABLE(GLS_WARNING_ENTRY)
#undef GLS_WARNING_ENTRY
};

struct gls_warning_list {
    gls_warning *item; /* each message malloc'd */
    size_t n, cap;
};

static int known(gls_warning_code code)
{
    return (int)code >= 0 && code < GLS_WARNING_COUNT;
}

const char *gls_warning_name(gls_warning_code code)
{
    return known(code) ? table[code].name : NULL;
}

const char *gls_warning_format(gls_warning_code code)
{
    return known(code) ? table[code].format : NULL;
}

gls_warning_severity gls_warning_severity_of(gls_warning_code code)
{
    return known(code) ? table[code].severity : GLS_WARNING_SEVERITY_WARNING;
}

const char *gls_warning_severity_name(gls_warning_severity severity)
{
    return severity == GLS_WARNING_SEVERITY_NOTE ? "note" : "warning";
}

gls_warning_list *gls_warning_list_alloc(void)
{
    return calloc(1, sizeof(gls_warning_list));
}

void gls_warning_list_free(gls_warning_list *l)
{
    if (!l)
        return;
    gls_warning_list_truncate(l, 0);
    free(l->item);
    free(l);
}

/* Appends code with message (taken: the list frees it). */
static gls_status append(gls_warning_list *l, gls_warning_code code,
                         double t0_s, double t1_s, char *message)
{
    gls_warning *item = gls_grow(l->item, &l->cap, l->n + 1, sizeof *item);
    if (!item) {
        free(message);
        return GLS_ENOMEM;
    }
    l->item = item;
    item[l->n++] = (gls_warning){code, table[code].severity, message, t0_s,
                                 t1_s};
    return GLS_OK;
}

gls_status gls_warning_list_vadd(gls_warning_list *l, gls_warning_code code,
                                 double t0_s, double t1_s, va_list ap)
{
    if (!l || !known(code))
        return GLS_EINVAL;
    va_list again;
    va_copy(again, ap);
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
    /* The format is the table's: its arguments are the caller's promise,
     * as with printf. */
    const int len = vsnprintf(NULL, 0, table[code].format, ap);
    char *message = len >= 0 ? malloc((size_t)len + 1) : NULL;
    if (message)
        vsnprintf(message, (size_t)len + 1, table[code].format, again);
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
    va_end(again);
    if (!message)
        return len >= 0 ? GLS_ENOMEM : GLS_EINVAL;
    return append(l, code, t0_s, t1_s, message);
}

gls_status gls_warning_list_add(gls_warning_list *l, gls_warning_code code,
                                double t0_s, double t1_s, ...)
{
    va_list ap;
    va_start(ap, t1_s);
    const gls_status st = gls_warning_list_vadd(l, code, t0_s, t1_s, ap);
    va_end(ap);
    return st;
}

gls_status gls_warning_list_add_message(gls_warning_list *l,
                                        gls_warning_code code, double t0_s,
                                        double t1_s, const char *message)
{
    if (!l || !known(code) || !message)
        return GLS_EINVAL;
    const size_t n = strlen(message) + 1;
    char *copy = malloc(n);
    if (!copy)
        return GLS_ENOMEM;
    memcpy(copy, message, n);
    return append(l, code, t0_s, t1_s, copy);
}

size_t gls_warning_list_count(const gls_warning_list *l)
{
    return l ? l->n : 0;
}

const gls_warning *gls_warning_list_get(const gls_warning_list *l, size_t i)
{
    return l && i < l->n ? &l->item[i] : NULL;
}

void gls_warning_list_truncate(gls_warning_list *l, size_t n)
{
    if (!l)
        return;
    while (l->n > n)
        free((char *)(uintptr_t)l->item[--l->n].message);
}

char *gls_warning_list_text(const gls_warning_list *l, const char *sep, char *buf,
                            size_t cap)
{
    if (!buf || cap == 0)
        return buf;
    size_t len = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < gls_warning_list_count(l) && len < cap; i++) {
        const gls_warning *w = gls_warning_list_get(l, i);
        const int k = snprintf(buf + len, cap - len, "%s%s: %s", i ? sep : "",
                               gls_warning_severity_name(w->severity), w->message);
        len += k > 0 ? (size_t)k : 0;
    }
    return buf;
}
