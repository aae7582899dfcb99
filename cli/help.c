/* The help of a subcommand, generated from its option table (cli.h):
 * usage, description, options in a column, positional arguments, notes,
 * wrapped to HELP_WIDTH. man.c prints the same tables as roff. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

enum {
    HELP_WIDTH = 79, /* characters per line at most (but for long words) */
    LEAD_MAX = 22    /* longer "  --name VALUE" leads do not set the column */
};

static size_t lead_width(const cli_option *o)
{
    size_t n = 2 + strlen(o->name);
    if (o->alias)
        n += strlen(o->alias) + 2;
    if (o->placeholder)
        n += 1 + strlen(o->placeholder);
    return n;
}

/* Prints text wrapped into columns [column, HELP_WIDTH), the cursor being
 * at column *at now; '\n' in text starts a new line. */
static void print_wrapped(FILE *fp, const char *text, size_t column, size_t at)
{
    const char *p = text;
    int first_word = 1;
    while (*p) {
        if (*p == '\n') {
            fprintf(fp, "\n%*s", (int)column, "");
            at = column;
            first_word = 1;
            p++;
            continue;
        }
        if (*p == ' ') {
            p++;
            continue;
        }
        const size_t len = strcspn(p, " \n");
        if (!first_word && at + 1 + len > HELP_WIDTH) {
            fprintf(fp, "\n%*s", (int)column, "");
            at = column;
            first_word = 1;
        }
        if (!first_word) {
            fputc(' ', fp);
            at++;
        }
        fwrite(p, 1, len, fp);
        at += len;
        p += len;
        first_word = 0;
    }
    fputc('\n', fp);
}

void cli_print_help(const cli_command_spec *spec, FILE *fp)
{
    fputs(spec->usage, fp);
    if (spec->description)
        fprintf(fp, "\n%s", spec->description);
    size_t column = 0;
    for (const cli_option *o = spec->options; o && o->name; o++) {
        const size_t w = lead_width(o);
        if (w <= LEAD_MAX && w > column)
            column = w;
    }
    column += 2;
    if (spec->options && spec->options->name)
        fputc('\n', fp);
    for (const cli_option *o = spec->options; o && o->name; o++) {
        fputs("  ", fp);
        if (o->alias)
            fprintf(fp, "%s, ", o->alias);
        fputs(o->name, fp);
        if (o->placeholder)
            fprintf(fp, " %s", o->placeholder);
        const size_t w = lead_width(o);
        const size_t pad = w + 2 <= column ? column - w : 2;
        fprintf(fp, "%*s", (int)pad, "");
        print_wrapped(fp, o->help, column, w + pad);
    }
    if (spec->epilogue)
        fprintf(fp, "\n%s", spec->epilogue);
}
