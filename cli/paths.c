/* Every file a run reads or writes, checked against each other before any
 * work (see cli.h, cli_check_paths). */
#include <fnmatch.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "common/read_text.h"
#include "glissando/plot.h"

/* One concrete name to compare: a file, or a folder standing for "any file
 * in it" (overlays; an image-sequence pattern's frames). */
typedef struct {
    const cli_path *from;
    char name[PATH_MAX + 64]; /* the path as given, with the folder's file */
    char canon[PATH_MAX + 64];
    int folder;               /* files in the folder name that match glob */
    char glob[256];
} item;

/* The absolute, resolved form of path: realpath of the file, or of its
 * folder with the last name appended when the file does not exist yet;
 * path itself when the folder does not exist either. */
static void canonical(const char *path, char *out, size_t cap)
{
    char buf[PATH_MAX];
    if (realpath(path, buf)) {
        snprintf(out, cap, "%s", buf);
        return;
    }
    const char *slash = strrchr(path, '/');
    char dir[PATH_MAX];
    if (slash == path) {
        snprintf(dir, sizeof dir, "/");
    } else if (slash) {
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    } else {
        snprintf(dir, sizeof dir, ".");
    }
    if (realpath(dir, buf))
        snprintf(out, cap, "%s/%s", strcmp(buf, "/") == 0 ? "" : buf,
                 slash ? slash + 1 : path);
    else
        snprintf(out, cap, "%s", path);
}

static int is_pattern(const char *path)
{
    return strpbrk(path, "%*?") != NULL;
}

/* The folder of path ("." if none) into out. */
static void folder_of(const char *path, char *out, size_t cap)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(out, cap, ".");
    else if (slash == path)
        snprintf(out, cap, "/");
    else
        snprintf(out, cap, "%.*s", (int)(slash - path), path);
}

/* The glob of an image-sequence pattern's last name: "f_%04d.png" ->
 * "f_*.png"; globs stay as they are. */
static void pattern_glob(const char *path, char *out, size_t cap)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t n = 0;
    for (const char *c = base; *c && n + 2 < cap; c++) {
        if (*c == '%' && c[1] == '%') {
            out[n++] = '%';
            c++;
        } else if (*c == '%') {
            while (c[1] >= '0' && c[1] <= '9')
                c++;
            if (c[1])
                c++;
            out[n++] = '*';
        } else {
            out[n++] = *c;
        }
    }
    out[n] = '\0';
}

static void set_item(item *it, const cli_path *from, const char *name,
                     int folder)
{
    it->from = from;
    it->folder = folder;
    it->glob[0] = '\0';
    snprintf(it->name, sizeof it->name, "%s", name);
    canonical(name, it->canon, sizeof it->canon);
}

/* Non-zero if a and b may be the same file, or one is in the other's
 * folder where that stands for any file. */
static int clash(const item *a, const item *b)
{
    if (a->folder && b->folder)
        return strcmp(a->canon, b->canon) == 0;
    if (a->folder || b->folder) {
        const item *f = a->folder ? a : b, *x = a->folder ? b : a;
        char dir[PATH_MAX + 64];
        folder_of(x->canon, dir, sizeof dir);
        const char *base = strrchr(x->canon, '/');
        return strcmp(dir, f->canon) == 0 &&
               fnmatch(f->glob, base ? base + 1 : x->canon, 0) == 0;
    }
    if (strcmp(a->canon, b->canon) == 0)
        return 1;
    struct stat sa, sb;
    return stat(a->name, &sa) == 0 && stat(b->name, &sb) == 0 &&
           sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

static const char *const figure_ext[] = {"png", "svg", "pdf"};

/* Expands paths[0..n-1] into items (inputs first). Returns the count, or
 * (size_t)-1 when more than cap. */
static size_t expand(const cli_path *paths, size_t n, item *items, size_t cap,
                     size_t *ninputs)
{
    size_t m = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1)
            *ninputs = m;
        for (size_t i = 0; i < n; i++) {
            const cli_path *p = &paths[i];
            if (!p->path || (pass == 0) != (p->kind == CLI_PATH_INPUT))
                continue;
            if (p->kind != CLI_PATH_FOLDER || !p->names) {
                if (m >= cap)
                    return (size_t)-1;
                char dir[PATH_MAX + 64];
                const int pat = p->kind == CLI_PATH_INPUT && is_pattern(p->path);
                if (pat)
                    folder_of(p->path, dir, sizeof dir);
                item *it = &items[m++];
                set_item(it, p, pat ? dir : p->path,
                         pat || p->kind == CLI_PATH_FOLDER);
                if (pat)
                    pattern_glob(p->path, it->glob, sizeof it->glob);
                else if (p->kind == CLI_PATH_FOLDER)
                    snprintf(it->glob, sizeof it->glob, "%s",
                             p->glob ? p->glob : "*");
                continue;
            }
            for (size_t k = 0; p->names[k]; k++) {
                for (size_t e = 0; e < (p->figures ? 3u : 1u); e++) {
                    if (m >= cap)
                        return (size_t)-1;
                    char name[PATH_MAX + 64];
                    if (p->figures)
                        snprintf(name, sizeof name, "%s/%s.%s", p->path,
                                 p->names[k], figure_ext[e]);
                    else
                        snprintf(name, sizeof name, "%s/%s", p->path,
                                 p->names[k]);
                    set_item(&items[m++], p, name, 0);
                }
            }
        }
    }
    return m;
}

int cli_check_paths(const char *cmd, const cli_path *paths, size_t n)
{
    enum { CAP = 128 };
    item *items = malloc(CAP * sizeof *items);
    if (!items) {
        cli_error("%s: out of memory", cmd);
        return CLI_DATA;
    }
    size_t nin = 0;
    const size_t m = expand(paths, n, items, CAP, &nin);
    int rc = CLI_CONTINUE;
    if (m == (size_t)-1) {
        cli_error("%s: too many files to check", cmd);
        rc = CLI_USAGE;
    }
    for (size_t i = nin; i < m && rc == CLI_CONTINUE; i++) {
        const item *o = &items[i];
        struct stat sb;
        if (!o->folder && stat(o->name, &sb) == 0 && !S_ISREG(sb.st_mode)) {
            cli_error("%s: %s %s is not a regular file (%s); outputs are "
                      "written as files, give a file name", cmd,
                      o->from->option, o->name,
                      S_ISDIR(sb.st_mode) ? "a folder"
                                          : "a FIFO, socket or device");
            rc = CLI_USAGE;
        }
        for (size_t j = 0; j < i && rc == CLI_CONTINUE; j++) {
            const item *x = &items[j];
            if (!clash(o, x))
                continue;
            if (j < nin)
                cli_error("%s: output %s (%s) is the input %s (%s), which it "
                          "would replace; choose another name", cmd, o->name,
                          o->from->option, x->name, x->from->option);
            else
                cli_error("%s: outputs %s (%s) and %s (%s) are the same "
                          "file; give each output its own name", cmd, o->name,
                          o->from->option, x->name, x->from->option);
            rc = CLI_USAGE;
        }
    }
    free(items);
    return rc;
}

const char *const cli_figures_invert[] = {
    GLS_PLOT_NAME_TRAJECTORIES, GLS_PLOT_NAME_F0, GLS_PLOT_NAME_MASS_TENSION,
    GLS_PLOT_NAME_PRESSURE, GLS_PLOT_NAME_FIT, NULL};
const char *const cli_figures_simulate[] = {GLS_PLOT_NAME_SIMULATION, NULL};
const char *const cli_figures_analyze[] = {GLS_PLOT_NAME_TRAJECTORIES,
                                           GLS_PLOT_NAME_F0, NULL};
const char *const cli_figures_plot[] = {
    GLS_PLOT_NAME_TRAJECTORIES, GLS_PLOT_NAME_F0, GLS_PLOT_NAME_MASS_TENSION,
    GLS_PLOT_NAME_PRESSURE, GLS_PLOT_NAME_FIT, GLS_PLOT_NAME_VERIFY,
    GLS_PLOT_NAME_SIMULATION, NULL};

char *cli_read_text(const char *path)
{
    return gls__read_text(path);
}
