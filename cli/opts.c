/* The option parser of every subcommand, driven by its table (cli.h).
 * The help generated from the same table is help.c; --help is answered
 * by man.c's cli_print_help_as_asked (the help, or the man page). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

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

/* CLI_OPT_DOUBLES and CLI_OPT_ULONGS: exactly o->count numbers between
 * separators, all or nothing. */
static int parse_list(const cli_option *o, const char *text)
{
    enum { MAX_COUNT = 8 };
    const char sep = o->sep ? o->sep : ',';
    double d[MAX_COUNT];
    unsigned long u[MAX_COUNT];
    const char *p = text;
    int bad = o->count == 0 || o->count > MAX_COUNT;
    for (unsigned i = 0; i < o->count && !bad; i++) {
        char *end = NULL;
        errno = 0;
        if (o->kind == CLI_OPT_ULONGS) {
            bad = *p < '0' || *p > '9';
            if (!bad)
                u[i] = strtoul(p, &end, 10);
        } else {
            d[i] = strtod(p, &end);
            bad = !isfinite(d[i]);
        }
        bad = bad || end == p || errno == ERANGE ||
              (i + 1 < o->count ? *end != sep : *end != '\0');
        p = end + 1;
    }
    if (bad) {
        cli_error("%s needs %s%s%s, got '%s'", o->name, o->placeholder,
                  o->what ? " " : "", o->what ? o->what : "", text);
        return 1;
    }
    if (o->kind == CLI_OPT_ULONGS)
        memcpy(o->target, u, o->count * sizeof u[0]);
    else
        memcpy(o->target, d, o->count * sizeof d[0]);
    return 0;
}

static int parse_choice(const cli_option *o, const char *text)
{
    size_t n = 0;
    while (o->choices[n])
        n++;
    for (size_t i = 0; i < n; i++) {
        if (strcmp(text, o->choices[i]) == 0) {
            *(int *)o->target = (int)i;
            return 0;
        }
    }
    /* "use a, b or c" */
    char list[256] = "";
    size_t len = 0;
    for (size_t i = 0; i < n && len < sizeof list; i++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s",
                                i == 0 ? "" : i + 1 == n ? " or " : ", ",
                                o->choices[i]);
    cli_error("%s '%s': use %s", o->name, text, list);
    return 1;
}

/* Stores text as option o's value. Returns 0, or 1 after an error line. */
static int take_value(const cli_option *o, const char *text)
{
    switch (o->kind) {
    case CLI_OPT_FLAG:
        *(int *)o->target = 1;
        return 0;
    case CLI_OPT_STRING:
        *(const char **)o->target = text;
        return 0;
    case CLI_OPT_DOUBLE:
        return cli_parse_double(o->name, text, o->target);
    case CLI_OPT_ULONG:
        return cli_parse_ulong(o->name, text, o->target);
    case CLI_OPT_RANGE: {
        double *ab = o->target;
        return cli_parse_pair(o->name, text, &ab[0], &ab[1]);
    }
    case CLI_OPT_DOUBLES:
    case CLI_OPT_ULONGS:
        return parse_list(o, text);
    case CLI_OPT_CHOICE:
        return parse_choice(o, text);
    }
    return 1;
}

/* Whether arg is spelling ("--fs") alone (*value NULL) or "--fs=V". */
static int spelled(const char *arg, const char *spelling, const char **value)
{
    const size_t n = strlen(spelling);
    if (strncmp(arg, spelling, n) != 0)
        return 0;
    if (arg[n] == '\0') {
        *value = NULL;
        return 1;
    }
    if (arg[n] == '=') {
        *value = arg + n + 1;
        return 1;
    }
    return 0;
}

static const cli_option *find_option(const cli_option *table, const char *arg,
                                     const char **spelling, const char **value)
{
    for (const cli_option *o = table; o && o->name; o++) {
        if (spelled(arg, o->name, value)) {
            *spelling = o->name;
            return o;
        }
        if (o->alias && spelled(arg, o->alias, value)) {
            *spelling = o->alias;
            return o;
        }
    }
    return NULL;
}

static int wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return 1;
    return 0;
}

int cli_parse(const cli_command_spec *spec, int argc, char **argv,
              const char **positional, size_t *npositional)
{
    if (wants_help(argc, argv))
        return cli_print_help_as_asked(spec, stdout);
    size_t npos = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (arg[0] != '-' || arg[1] == '\0') {
            if (npos < spec->max_positional) {
                positional[npos++] = arg;
                continue;
            }
            if (spec->max_positional == 0)
                cli_error("%s: unknown argument '%s' (see 'glissando help "
                          "%s')", spec->name, arg, spec->name);
            else
                cli_error("%s: one %s only ('%s' is extra)", spec->name,
                          spec->positional_name, arg);
            return CLI_USAGE;
        }
        const char *spelling = NULL, *value = NULL;
        const cli_option *o = find_option(spec->options, arg, &spelling, &value);
        if (!o) {
            cli_error("%s: unknown option '%s' (see 'glissando help %s')",
                      spec->name, arg, spec->name);
            return CLI_USAGE;
        }
        if (o->kind == CLI_OPT_FLAG && value) {
            cli_error("%s takes no value, got '%s'", spelling, arg);
            return CLI_USAGE;
        }
        if (o->kind != CLI_OPT_FLAG && !value) {
            if (i + 1 >= argc) {
                cli_error("%s needs a value", spelling);
                return CLI_USAGE;
            }
            value = argv[++i];
        }
        if (take_value(o, value))
            return CLI_USAGE;
        if (o->seen)
            *o->seen = 1;
        if (o->text)
            *o->text = value;
    }
    if (npositional)
        *npositional = npos;
    return CLI_CONTINUE;
}
