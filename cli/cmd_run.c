/* glissando run: a batch of recordings, each to DIR/NAME/ (pipeline.h),
 * with DIR/summary.csv and DIR/index.html; resumable, in parallel. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "glissando/output.h"
#include "glissando/plot.h"
#include "run.h"

static const char run_usage[] =
    "usage: glissando run INPUT... --out DIR [--jobs N] [--manifest FILE]\n"
    "                     [--force] [--fps HZ] [--mm-per-px X] [--side S]\n"
    "                     [--shard I/N | --only NAME] [--list]\n"
    "       glissando run --merge DIR [INPUT... | --manifest FILE]\n";

static const char run_description[] =
    "Runs 'glissando report' over many recordings: for each INPUT (a video,\n"
    "a trajectory .csv or segmented contours .txt; a folder stands for its\n"
    "files of those kinds, by header and content, in name order; never DIR's\n"
    "own outputs) extract or import-contours, invert,\n"
    "measure and the report into DIR/NAME/ (NAME: the file's name without\n"
    "its extension; DIR/NAME/report.pdf), then DIR/summary.csv (one row per\n"
    "input: status ok, flagged, beyond reach, not settled or failed, f0, Q\n"
    "and Ps ranges, open quotient, asymmetry indices, correlation, warnings)\n"
    "and DIR/index.html (the table, each name linking its report). An input\n"
    "that fails does not stop the others: its row says where and why, and\n"
    "the exit status is 1. An input whose folder is complete for the same\n"
    "file (path, size, time of change) and options is not worked on again\n"
    "(a failure neither) unless --force, so an interrupted run resumes. The\n"
    "results do not depend on --jobs; the only time stamps are in\n"
    "DIR/run.log. DIR must be new, empty or a run's: one holding other files\n"
    "is refused unless --force. A recording's folder appears whole or not at\n"
    "all: it is made in a hidden part beside it, renamed into place when done\n"
    "(an interrupted or killed worker leaves the folder as it was).\n"
    "\n"
    "On a cluster (docs/cluster.md): --shard I/N works on the I-th of N\n"
    "disjoint parts of the inputs (a recording's part follows from its file\n"
    "name alone, so it does not depend on the order of listing or on what\n"
    "else the batch holds), writing its recordings' folders and its record\n"
    "DIR/shard-I-of-N.txt but no summary, so that the shards run at once;\n"
    "inside a Slurm array task I and N come from SLURM_ARRAY_TASK_ID and\n"
    "_MIN, _MAX. Then --merge DIR makes summary.csv, index.html and run.log\n"
    "from the folders, the same bytes as one run of the whole batch, and\n"
    "names the inputs without a finished folder. A shard (or --only) exits 0\n"
    "once each of its recordings has a finished folder, whether it succeeded\n"
    "or failed: the merge reports the failures.\n";

static const char run_epilogue[] =
    "The manifest is a CSV with the header path,fps,mm_per_px,side and one\n"
    "recording a row; an empty cell means the command line's value (or the\n"
    "default); a relative path is taken from the manifest's folder. A fifth\n"
    "column, masks (header path,fps,mm_per_px,side,masks), gives a video's\n"
    "glottis masks made elsewhere (extract --masks); empty: glissando\n"
    "segments the video. Every video needs a calibration (--mm-per-px, or\n"
    "its row's mm_per_px) and a recording rate (--fps, or its row's fps,\n"
    "where its container states too slow a rate): run checks them all\n"
    "(a shard or --only: its own) before it works on any input.\n"
    "\n"
    "--merge takes the batch from the shard records in DIR, or from the\n"
    "INPUT... and --manifest given with it (the batch of --only's jobs, as\n"
    "workflow/Snakefile runs them); it works on no recording. Exit status of\n"
    "--merge: 0 when every input has a finished folder that succeeded, 1\n"
    "when one failed or has none.\n";

typedef struct {
    run_item *items;
    size_t n, cap;
} run_list;

static int list_add(run_list *l, const char *path, const pipeline_input *base)
{
    if (l->n == l->cap) {
        const size_t cap = l->cap ? 2 * l->cap : 32;
        run_item *t = realloc(l->items, cap * sizeof *t);
        if (!t)
            return -1;
        l->items = t;
        l->cap = cap;
    }
    run_item *it = &l->items[l->n];
    memset(it, 0, sizeof *it);
    it->in = *base;
    it->input = strdup(path);
    it->side = base->side ? strdup(base->side) : NULL;
    it->masks = base->masks && *base->masks ? strdup(base->masks) : NULL;
    if (!it->input || (base->side && !it->side) ||
        (base->masks && *base->masks && !it->masks))
        return -1;
    it->in.input = it->input;
    it->in.side = it->side;
    it->in.masks = it->masks;
    it->in.kind = pipeline_classify(path);
    l->n++;
    return 0;
}

static void list_free(run_list *l)
{
    run_items_free(l->items, l->n);
}

/* A folder's files that are recordings: videos, .csv, .txt. */
static int recording_name(const char *name)
{
    static const char *const ext[] = {
        ".mp4", ".avi", ".mkv", ".mov", ".webm", ".m4v", ".mpg", ".mpeg",
        ".wmv", ".flv", ".csv", ".txt", NULL};
    const char *dot = strrchr(name, '.');
    if (name[0] == '.' || !dot)
        return 0;
    for (size_t i = 0; ext[i]; i++)
        if (strcasecmp(dot, ext[i]) == 0)
            return 1;
    return 0;
}

/* The first line of path that is neither blank nor a '#' comment, into
 * buf (cap bytes, cut there); 0 if there is one. */
static int first_line(const char *path, char *buf, size_t cap)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return -1;
    int found = -1;
    for (int lines = 0; found != 0 && lines < 1000 && fgets(buf, (int)cap, fp);
         lines++) {
        buf[strcspn(buf, "\r\n")] = '\0';
        const char *b = buf + strspn(buf, " \t");
        if (strncmp(b, "\xEF\xBB\xBF", 3) == 0)
            b += 3;
        if (*b && *b != '#') {
            memmove(buf, b, strlen(b) + 1);
            found = 0;
        }
    }
    fclose(fp);
    return found;
}

/* Whether the file full (named name) in a folder is a recording run can
 * take: a video by its extension, a trajectory table by its header
 * (time_s with a side's distance), segmented contours by their rows of
 * numbers. Anything else there (a reference gt.csv, a README.txt, a
 * summary.csv) is not an input. */
static int recording_file(const char *full, const char *name)
{
    if (!recording_name(name))
        return 0;
    const char *dot = strrchr(name, '.');
    const int csv = strcasecmp(dot, ".csv") == 0;
    if (!csv && strcasecmp(dot, ".txt") != 0)
        return 1;
    char line[4096];
    if (first_line(full, line, sizeof line) != 0)
        return 0;
    if (!csv)
        return strspn(line, "0123456789.-+eE \t") == strlen(line) &&
               strpbrk(line, "0123456789") != NULL;
    int time = 0, side = 0;
    for (char *c = strtok(line, ","); c; c = strtok(NULL, ",")) {
        c += strspn(c, " \t\"");
        const size_t n = strcspn(c, " \t\"");
        c[n] = '\0';
        time |= gls_column_find(c) == GLS_COLUMN_TIME_S;
        side |= gls_column_find(c) >= GLS_COLUMN_LEFT_MM && gls_column_find(c) <= GLS_COLUMN_RIGHT_PX;
    }
    return time && side;
}

/* The files run writes at the top of its --out folder. */
static int own_output(const char *name)
{
    return strcmp(name, "summary.csv") == 0 || strcmp(name, "index.html") == 0 ||
           strcmp(name, "run.log") == 0 || run_shard_record_name(name);
}

/* Whether name is a temporary of glissando's output writers
 * (NAME.tmp-PID-XXXXXX, .gls-tmp-PID-XXXXXX): another shard's, being
 * written. */
static int temporary(const char *name)
{
    const char *t = strstr(name, ".tmp-");
    if (!t)
        t = strstr(name, ".gls-tmp-");
    if (!t)
        return 0;
    t = strchr(t, '-') + 1;
    const size_t digits = strspn(t, "0123456789");
    return digits > 0 && t[digits] == '-' && strlen(t + digits + 1) == 6;
}

/* Whether entry name of the --out folder out is glissando's: its summary,
 * index and log, or a recording's folder (its status or log inside, or
 * empty: one being made). */
static int ours(const char *out, const char *name)
{
    char path[PATH_MAX + 300], line[256];
    snprintf(path, sizeof path, "%s/%s", out, name);
    struct stat sb;
    if (stat(path, &sb) != 0)
        return 1; /* gone meanwhile */
    if (S_ISDIR(sb.st_mode)) {
        DIR *d = opendir(path);
        if (!d)
            return 0;
        int any = 0, mine = 0;
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            any = 1;
            mine |= strcmp(e->d_name, PIPELINE_STATUS) == 0 ||
                    strcmp(e->d_name, PIPELINE_LOG) == 0;
        }
        closedir(d);
        return mine || !any;
    }
    if (S_ISREG(sb.st_mode) && temporary(name))
        return 1;
    if (!S_ISREG(sb.st_mode) || !own_output(name))
        return 0;
    if (strcmp(name, "run.log") == 0)
        return 1;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    const size_t got = fread(line, 1, sizeof line - 1, fp);
    fclose(fp);
    line[got] = '\0';
    if (run_shard_record_name(name))
        return strncmp(line, "# glissando run: shard ", 23) == 0;
    return strcmp(name, "summary.csv") == 0
               ? strncmp(line, "# glissando run:", 16) == 0
               : strstr(line, "<title>glissando run") != NULL;
}

/* Returns 0 if the --out folder out is missing, empty or glissando's
 * (a run's earlier outputs), else names a file there that run did not
 * write and returns -1: run replaces its own files only. */
static int check_out(const char *out, int merging)
{
    DIR *d = opendir(out);
    if (!d)
        return 0;
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        if (!ours(out, e->d_name) && merging) {
            cli_error("run --merge: %s/%s is not glissando's: not the folder of a "
                      "run (the merge writes only into a run's own)", out, e->d_name);
            rc = -1;
        } else if (!ours(out, e->d_name)) {
            cli_error("run: %s/%s is not glissando's: --out must be a new or "
                      "empty folder, or one a run wrote (give --force to "
                      "write beside other files, replacing any summary.csv "
                      "and index.html there)", out, e->d_name);
            rc = -1;
        }
    }
    closedir(d);
    return rc;
}

static int by_name(const struct dirent **a, const struct dirent **b)
{
    return strcmp((*a)->d_name, (*b)->d_name);
}

static int add_input(run_list *l, const char *path, const char *out,
                     const pipeline_input *base)
{
    struct stat sb;
    if (stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return list_add(l, path, base); /* a missing file fails in its row */
    struct dirent **e = NULL;
    const int n = scandir(path, &e, NULL, by_name);
    if (n < 0) {
        cli_error("run: %s: %s", path, strerror(errno));
        return -1;
    }
    /* The --out folder given as an input: its own outputs are not. */
    char a[PATH_MAX], b[PATH_MAX];
    const int is_out = realpath(path, a) && realpath(out, b) && strcmp(a, b) == 0;
    int rc = 0;
    for (int i = 0; i < n; i++) {
        char full[PATH_MAX];
        snprintf(full, sizeof full, "%s/%s", path, e[i]->d_name);
        if (rc == 0 && !(is_out && own_output(e[i]->d_name)) &&
            stat(full, &sb) == 0 && S_ISREG(sb.st_mode) &&
            recording_file(full, e[i]->d_name))
            rc = list_add(l, full, base);
        free(e[i]);
    }
    free(e);
    return rc;
}

/* The names of the inputs a check refuses, for its one line: the first
 * three file names (each with what, "" or " 10 fps"), counted in *n, and
 * "and N more" after them. */
typedef struct {
    size_t n, len;
    char names[512], more[48];
} refused;

static void refuse(refused *r, const char *input, const char *what)
{
    if (r->n < 3 && r->len < sizeof r->names) {
        const char *base = strrchr(input, '/');
        r->len += (size_t)snprintf(r->names + r->len, sizeof r->names - r->len, "%s%s%s",
                                   r->n ? ", " : "", base ? base + 1 : input, what);
    }
    r->n++;
    if (r->n > 3)
        snprintf(r->more, sizeof r->more, " and %zu more", r->n - 3);
}

/* Refuses the batch, before any work, when videos have no calibration
 * (their inversion could not run: the model needs mm), naming the first
 * few and the option (and the manifest's column when one was read).
 * Returns 0 when every video has one. */
static int check_calibrations(const run_list *l, int manifest)
{
    refused r = {0};
    for (size_t i = 0; i < l->n; i++) {
        struct stat sb;
        if (pipeline_needs_calibration(&l->items[i].in) &&
            stat(l->items[i].input, &sb) == 0) /* a missing file fails in its row */
            refuse(&r, l->items[i].input, "");
    }
    if (r.n == 0)
        return 0;
    cli_error("run: %zu of %zu input%s %s video%s without a calibration (%s%s): "
              "give --mm-per-px X%s, %s; nothing was worked on", r.n, l->n,
              l->n == 1 ? "" : "s", r.n == 1 ? "is a" : "are", r.n == 1 ? "" : "s",
              r.names, r.more, manifest ? " (or the manifest's mm_per_px)" : "",
              PIPELINE_CALIBRATION_HINT);
    return -1;
}

/* Refuses the batch, before any work, when videos without a given rate
 * state one too slow for any f0 of the folds (a nominal rate), naming the
 * first few. Returns 0 when none does. */
static int check_rates(const run_list *l, int manifest)
{
    refused r = {0};
    for (size_t i = 0; i < l->n; i++) {
        const double fps = pipeline_nominal_fps(&l->items[i].in);
        char what[48];
        snprintf(what, sizeof what, " %g fps", fps);
        if (fps > 0.0)
            refuse(&r, l->items[i].input, what);
    }
    if (r.n == 0)
        return 0;
    cli_error("run: %zu of %zu input%s state%s a frame rate too slow for any f0 of the "
              "folds (%s%s): give --fps HZ%s, %s; nothing was worked on", r.n, l->n,
              l->n == 1 ? "" : "s", r.n == 1 ? "s" : "", r.names, r.more,
              manifest ? " (or the manifest's fps)" : "", PIPELINE_FPS_HINT);
    return -1;
}

/* One manifest cell: a number > 0, or empty for the default. */
static int manifest_number(const char *file, size_t line, const char *what,
                           const char *cell, double *out)
{
    if (!*cell)
        return 0;
    char *end;
    const double v = strtod(cell, &end);
    if (*end || !(v > 0.0)) {
        cli_error("%s:%zu: %s '%s' is not a number > 0", file, line, what, cell);
        return -1;
    }
    *out = v;
    return 0;
}

static int read_manifest(run_list *l, const char *file, const pipeline_input *base)
{
    FILE *fp = fopen(file, "r");
    if (!fp) {
        cli_error("%s: %s", file, strerror(errno));
        return -1;
    }
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", file);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash[1] = '\0';
    else
        dir[0] = '\0';
    char line[PATH_MAX + 256];
    size_t no = 0;
    int rc = 0, header = 0;
    size_t ncells = 4;
    while (rc == 0 && fgets(line, sizeof line, fp)) {
        no++;
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (!header) {
            header = 1;
            if (strcmp(line, "path,fps,mm_per_px,side") == 0)
                ncells = 4;
            else if (strcmp(line, "path,fps,mm_per_px,side,masks") == 0)
                ncells = 5;
            else {
                cli_error("%s:%zu: the header must be path,fps,mm_per_px,side "
                          "(and optionally ,masks)", file, no);
                rc = -1;
            }
            continue;
        }
        char *cell[5] = {line, "", "", "", ""};
        size_t k = 1;
        for (char *p = line; *p && k < ncells; p++)
            if (*p == ',') {
                *p = '\0';
                cell[k++] = p + 1;
            }
        if (strchr(cell[ncells - 1], ',')) {
            cli_error("%s:%zu: more than %zu cells", file, no, ncells);
            rc = -1;
            break;
        }
        pipeline_input in = *base;
        if (manifest_number(file, no, "fps", cell[1], &in.fps) != 0 ||
            manifest_number(file, no, "mm_per_px", cell[2], &in.mm_per_px) != 0) {
            rc = -1;
            break;
        }
        if (*cell[3]) {
            size_t s = 0;
            while (cli_run_sides[s] && strcmp(cli_run_sides[s], cell[3]) != 0)
                s++;
            if (!cli_run_sides[s]) {
                cli_error("%s:%zu: side '%s' is not both, left, right or mean",
                          file, no, cell[3]);
                rc = -1;
                break;
            }
            in.side = cli_run_sides[s];
        }
        char path[2 * PATH_MAX], masks[2 * PATH_MAX];
        snprintf(path, sizeof path, "%s%s", cell[0][0] == '/' ? "" : dir, cell[0]);
        if (*cell[4]) { /* a video's masks, from the manifest's folder */
            snprintf(masks, sizeof masks, "%s%s", cell[4][0] == '/' ? "" : dir,
                     cell[4]);
            in.masks = masks;
        }
        if (!cell[0][0]) {
            cli_error("%s:%zu: no path", file, no);
            rc = -1;
        } else {
            rc = list_add(l, path, &in);
        }
    }
    fclose(fp);
    if (rc == 0 && !header) {
        cli_error("%s: no header path,fps,mm_per_px,side", file);
        rc = -1;
    }
    return rc;
}

/* Each item's folder name: the file's name without its extension, other
 * characters than letters, digits, '.', '-' and '_' as '_', "-2", "-3"
 * after a name already taken (in input order). */
static int name_items(run_list *l)
{
    const char **taken = malloc((l->n ? l->n : 1) * sizeof *taken);
    if (!taken)
        return -1;
    for (size_t i = 0; i < l->n; i++) {
        char unique[300];
        gls_pipeline_folder_name(l->items[i].input, taken, i, unique, sizeof unique);
        l->items[i].name = strdup(unique);
        if (!l->items[i].name) {
            free(taken);
            return -1;
        }
        taken[i] = l->items[i].name;
    }
    free(taken);
    return 0;
}

/* The state of one item during the run. */
typedef struct {
    char dir[PATH_MAX];
    char part[PATH_MAX + 400]; /* where its worker writes (pipeline_part_make) */
    pid_t pid;
    int todo, failed, interrupted;
    struct timespec started;
    double seconds;
} run_state;

static double since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

static void utc_now(char *when, size_t cap)
{
    const time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(when, cap, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* The batch's one place for time: a line per recording worked on, then
 * the run's (what, "run" or "run: shard 2/4"). */
static void log_times(FILE *fp, const char *what, const run_item *items,
                      const run_state *s, size_t n, unsigned long jobs,
                      double total)
{
    char when[32];
    utc_now(when, sizeof when);
    size_t done = 0;
    for (size_t i = 0; i < n; i++)
        if (s[i].todo) {
            fprintf(fp, "%s %s %s %.3f s\n", when, items[i].name,
                    s[i].interrupted ? "interrupted" : s[i].failed ? "failed" : "ok",
                    s[i].seconds);
            done++;
        }
    fprintf(fp, "%s %s: %zu of %zu inputs worked on with --jobs %lu in "
                "%.3f s\n", when, what, done, n, jobs, total);
}

static void progress(size_t done, size_t total, size_t failed, const char *last)
{
    if (!isatty(2))
        return;
    fprintf(stderr, "\rrun: %zu/%zu done, %zu failed; last: %-40.40s", done,
            total, failed, last);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}

/* Whether a worker ended by sig was stopped from outside (Ctrl-C, kill,
 * scancel, the out-of-memory killer) rather than failing on its input:
 * its recording is left to be worked on again. */
static int interruption(int sig)
{
    return sig == SIGINT || sig == SIGTERM || sig == SIGKILL || sig == SIGHUP ||
           sig == SIGQUIT;
}

/* Starts item i's worker in a part of its own. Returns 0, or -1 after one
 * error line (the item failed). */
static int start(const run_item *it, run_state *s)
{
    clock_gettime(CLOCK_MONOTONIC, &s->started);
    if (pipeline_part_make(s->dir, s->part, sizeof s->part) != 0) {
        cli_error("%s: cannot make its folder: %s", s->dir, strerror(errno));
        s->part[0] = '\0';
        return -1;
    }
    s->pid = pipeline_start(&it->in, s->part, it->stamp);
    if (s->pid < 0) {
        cli_error("run: cannot start a worker: %s", strerror(errno));
        pipeline_part_drop(s->part);
        return -1;
    }
    return 0;
}

/* After the worker of s ended with wstatus: its part in the folder's
 * place, or (interrupted) dropped. Returns 1 if the item failed. */
static int finish(const run_item *it, run_state *s, int wstatus)
{
    s->seconds = since(&s->started);
    s->pid = 0;
    if (WIFSIGNALED(wstatus) && interruption(WTERMSIG(wstatus))) {
        pipeline_part_drop(s->part);
        s->interrupted = 1;
        return 1;
    }
    const int failed = pipeline_finish(s->part, it->stamp, wstatus, NULL);
    if (pipeline_part_commit(s->part, s->dir) != 0) {
        cli_error("%s: cannot put the recording's folder in place: %s", s->dir,
                  strerror(errno));
        return 1;
    }
    return failed;
}

/* Works on every item marked todo, at most jobs at a time. */
static void work(const run_item *items, run_state *s, size_t n,
                 unsigned long jobs, size_t todo)
{
    size_t next = 0, running = 0, done = 0, failed = 0;
    while (done < todo) {
        while (running < jobs && next < n) {
            if (!s[next].todo) {
                next++;
                continue;
            }
            if (start(&items[next], &s[next]) != 0) {
                s[next].failed = 1;
                done++;
            } else {
                running++;
            }
            next++;
        }
        if (running == 0)
            break;
        int wstatus = 0;
        const pid_t pid = waitpid(-1, &wstatus, 0);
        if (pid < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (size_t i = 0; i < n; i++)
            if (s[i].todo && s[i].pid == pid) {
                s[i].failed = finish(&items[i], &s[i], wstatus);
                failed += (size_t)s[i].failed;
                running--;
                done++;
                progress(done, todo, failed, items[i].name);
            }
    }
}

/* Writes path whole (a temporary, then the rename) with text. Returns a
 * CLI exit code. */
static int write_text(const char *path, const char *text)
{
    gls_output o;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st = gls_output_open(&o, path, &diag);
    if (st == GLS_OK) {
        fputs(text, o.fp);
        st = gls_output_commit(&o, &diag);
    }
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    return CLI_OK;
}

/* The group step: summary.csv, index.html and run.log of the folder dir
 * from its recordings' folders, for the batch items (nshards > 0: as its
 * shard records gave it, whose log lines are log). Works on nothing. */
static int merge(const char *dir, const run_item *items, size_t n,
                 unsigned long nshards, const char *log)
{
    int rc = run_summary_write(dir, items, n);
    size_t failed = 0, unfinished = 0, records = 0;
    for (unsigned long k = 1; k <= nshards; k++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/shard-%lu-of-%lu.txt", dir, k, nshards);
        records += access(path, F_OK) == 0;
    }
    for (size_t i = 0; i < n; i++) {
        char folder[PATH_MAX + 300];
        snprintf(folder, sizeof folder, "%s/%s", dir, items[i].name);
        pipeline_status st;
        if (!run_item_finished(dir, &items[i])) {
            unfinished++;
            char path[PATH_MAX];
            snprintf(path, sizeof path, "%s/shard-%lu-of-%lu.txt", dir,
                     items[i].shard, nshards);
            if (nshards)
                cli_error("run --merge: %s has no finished folder (%s): shard "
                          "%lu/%lu %s; run that shard again", items[i].input,
                          folder, items[i].shard, nshards,
                          access(path, F_OK) == 0 ? "did not finish it"
                                                  : "has not run (no record)");
            else
                cli_error("run --merge: %s has no finished folder (%s): run its "
                          "recording again", items[i].input, folder);
        } else if (pipeline_status_read(folder, &st) == 0 &&
                   strcmp(st.status, "ok") != 0) {
            failed++;
            cli_error("run: %s: %s%s%s", items[i].input, st.stage,
                      st.stage[0] ? ": " : "", st.reason);
        }
    }
    /* The run log: the shards' lines (or the folder's own log), then the
     * merge's. */
    char path[PATH_MAX], when[32];
    snprintf(path, sizeof path, "%s/run.log", dir);
    char *old = nshards ? NULL : cli_read_text(path);
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    if (mem) {
        utc_now(when, sizeof when);
        fputs(nshards ? log : old ? old : "", mem);
        fprintf(mem, "%s run --merge: %zu inputs", when, n);
        if (nshards)
            fprintf(mem, " from %zu of %lu shard records", records, nshards);
        fprintf(mem, ": %zu ok, %zu failed, %zu not finished\n",
                n - failed - unfinished, failed, unfinished);
        fclose(mem);
    }
    free(old);
    if (!text) {
        cli_error("run --merge: out of memory");
        return CLI_DATA;
    }
    if (rc == CLI_OK)
        rc = write_text(path, text);
    free(text);
    if (rc != CLI_OK)
        return rc;
    printf("run --merge: %zu input%s: %zu ok, %zu failed, %zu without a finished "
           "folder -> %s/summary.csv, %s/index.html\n", n, n == 1 ? "" : "s",
           n - failed - unfinished, failed, unfinished, dir, dir);
    return failed || unfinished ? CLI_DATA : CLI_OK;
}

int cmd_run(int argc, char **argv, gls_output_batch *batch)
{
    /* run puts each recording's folder, the summary and the index in
     * place as it goes, so that an interrupted batch resumes: none of its
     * outputs joins the command's batch. */
    (void)batch;
    const char *out = NULL, *manifest = NULL, *shard_text = NULL, *merge_dir = NULL,
               *only = NULL;
    unsigned long jobs = 1;
    int force = 0, side = 0, list = 0;
    pipeline_input base;
    memset(&base, 0, sizeof base);
    const cli_option options[] = {
        {CLI_OPTION("--out", CLI_OPT_STRING, &out, "DIR",
         "the batch's folder (made if missing)")},
        {CLI_OPTION("--jobs", CLI_OPT_ULONG, &jobs, "N",
         "recordings worked on at once, each in a process of its own "
         "(default 1)"), .alias = "-j"},
        {CLI_OPTION("--manifest", CLI_OPT_STRING, &manifest, "FILE",
         "more recordings, with their own frame rate, calibration and side "
         "(CSV: path,fps,mm_per_px,side[,masks])")},
        {CLI_OPTION("--force", CLI_OPT_FLAG, &force, NULL,
         "work on every input again, even where its folder is complete; "
         "and write into an --out folder that holds other files")},
        {CLI_OPTION("--fps", CLI_OPT_DOUBLE, &base.fps, "HZ",
         "the videos' and contours' frame rate (default: the container's, "
         "the file name's convention)")},
        {CLI_OPTION("--mm-per-px", CLI_OPT_DOUBLE, &base.mm_per_px, "X",
         "their calibration, needed for videos (mm per pixel; contours "
         "default to 0.1, a trajectory has its own)")},
        {CLI_OPTION("--side", CLI_OPT_CHOICE, &side, "S",
         "the fit: both (default), left, right or mean"),
         .choices = cli_run_sides},
        {CLI_OPTION("--swap-sides", CLI_OPT_FLAG, &base.swap, NULL,
         "exchange left and right in the videos (extract --swap-sides)")},
        {CLI_OPTION("--shard", CLI_OPT_STRING, &shard_text, "I/N",
         "work on the I-th of N disjoint parts of the inputs only (1 <= I <= "
         "N), writing DIR/shard-I-of-N.txt and no summary; default inside a "
         "Slurm array task: from SLURM_ARRAY_TASK_ID, _MIN and _MAX")},
        {CLI_OPTION("--only", CLI_OPT_STRING, &only, "NAME",
         "work on the recording of folder NAME only, writing no summary (a "
         "workflow's job per recording)")},
        {CLI_OPTION("--list", CLI_OPT_FLAG, &list, NULL,
         "print the batch's recordings (of the shard, with --shard), one a "
         "line: the folder's name, a tab, the input; work on none")},
        {CLI_OPTION("--merge", CLI_OPT_STRING, &merge_dir, "DIR",
         "the group step: summary.csv, index.html and run.log of DIR from its "
         "recordings' folders (the batch from DIR's shard records, or from "
         "the INPUT... and --manifest given)")},
        CLI_OPTIONS_END,
    };
    const char **inputs = calloc((size_t)argc + 1, sizeof *inputs);
    if (!inputs) {
        cli_error("run: out of memory");
        return CLI_DATA;
    }
    const cli_command_spec spec = {"run", run_usage, run_description, options,
                                   run_epilogue, (size_t)argc, "INPUT"};
    size_t ninputs = 0;
    int rc = cli_parse(&spec, argc, argv, inputs, &ninputs);
    run_shard shard = {0, 0};
    if (rc == CLI_CONTINUE && merge_dir &&
        (out || shard_text || only || list || force)) {
        cli_error("run: --merge DIR takes no %s (DIR is the batch's folder; the "
                  "merge works on no recording)", out ? "--out" : shard_text ? "--shard"
                  : only ? "--only" : list ? "--list" : "--force");
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && !out && !merge_dir && !list) {
        cli_error("run: give --out DIR");
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && ninputs == 0 && !manifest && !merge_dir) {
        cli_error("run: no INPUT and no --manifest");
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && (jobs < 1 || jobs > 256)) {
        cli_error("--jobs %lu: use 1 to 256", jobs);
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && (base.fps < 0.0 || base.mm_per_px < 0.0)) {
        cli_error("run: --fps and --mm-per-px must be > 0");
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && shard_text && only) {
        cli_error("run: --shard and --only are two ways of taking part of a "
                  "batch: give one");
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && shard_text && run_shard_parse(shard_text, &shard) != 0)
        rc = CLI_USAGE;
    /* In a Slurm array task, its shard (unless --only, or the merge). */
    if (rc == CLI_CONTINUE && !shard_text && !only && !merge_dir &&
        run_shard_from_slurm(&shard) < 0)
        rc = CLI_USAGE;
    if (rc == CLI_CONTINUE && !list && !merge_dir && !gls_plot_available()) {
        cli_error("run: this build has no cairo, so it cannot draw the "
                  "reports; install libcairo2-dev and rebuild");
        rc = CLI_USAGE;
    }
    if (rc == CLI_CONTINUE && merge_dir) {
        struct stat sb;
        if (stat(merge_dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
            cli_error("run --merge: %s: %s", merge_dir,
                      errno == 0 || S_ISREG(sb.st_mode) ? "not a folder"
                                                        : strerror(errno));
            rc = CLI_USAGE;
        } else if (check_out(merge_dir, 1) != 0) {
            rc = CLI_USAGE;
        }
        out = merge_dir;
    }
    if (rc != CLI_CONTINUE) {
        free(inputs);
        return rc;
    }
    if (merge_dir && ninputs == 0 && !manifest) {
        /* The batch as its shards recorded it. */
        free(inputs);
        run_item *items;
        size_t n;
        unsigned long nshards;
        char *log;
        const int got = run_shard_records_read(merge_dir, &items, &n, &nshards, &log);
        if (got == 1)
            cli_error("run --merge: %s holds no shard record (shard-I-of-N.txt): "
                      "not the folder of a batch run with --shard; give the "
                      "batch's INPUT... or --manifest to merge it without", merge_dir);
        if (got != 0)
            return CLI_USAGE;
        /* Its outputs are the merge's, each in place when written. */
        rc = merge(merge_dir, items, n, nshards, log);
        run_items_free(items, n);
        free(log);
        return rc;
    }
    base.side = cli_run_sides[side];
    run_list l = {NULL, 0, 0};
    int bad = 0;
    for (size_t i = 0; !bad && i < ninputs; i++)
        bad = add_input(&l, inputs[i], out ? out : ".", &base) != 0;
    free(inputs);
    if (!bad && manifest)
        bad = read_manifest(&l, manifest, &base) != 0;
    if (!bad && name_items(&l) != 0) {
        cli_error("run: out of memory");
        bad = 1;
    }
    if (bad || l.n == 0) {
        if (!bad)
            cli_error("run: no recordings among the inputs");
        list_free(&l);
        return CLI_USAGE;
    }
    /* The part of the batch this run works on. */
    size_t only_at = l.n;
    for (size_t i = 0; i < l.n; i++) {
        l.items[i].shard = shard.n ? run_shard_of(l.items[i].input, shard.n) : 0;
        if (only && strcmp(l.items[i].name, only) == 0)
            only_at = i;
    }
    if (only && only_at == l.n) {
        cli_error("run: --only %s: no recording of the batch has that folder's "
                  "name (--list names them)", only);
        list_free(&l);
        return CLI_USAGE;
    }
#define MINE(i) (only ? (i) == only_at : !shard.n || l.items[i].shard == shard.i)
    if (list) {
        for (size_t i = 0; i < l.n; i++)
            if (MINE(i))
                printf("%s\t%s\n", l.items[i].name, l.items[i].input);
        list_free(&l);
        return CLI_OK;
    }
    if (merge_dir) {
        /* The batch given: stamps as a run would make them. */
        for (size_t i = 0; i < l.n; i++) {
            char stamp[PATH_MAX + 512];
            if (pipeline_stamp(&l.items[i].in, stamp, sizeof stamp) != 0)
                snprintf(stamp, sizeof stamp, "input=%s\nmissing=1\n",
                         l.items[i].input);
            l.items[i].stamp = strdup(stamp);
        }
        rc = merge(merge_dir, l.items, l.n, 0, NULL);
        list_free(&l);
        return rc;
    }
    /* The checks of the recordings this run works on (a shard's or
     * --only's: a job per recording does not read every video's header). */
    run_list part = {calloc(l.n, sizeof *l.items), 0, l.n};
    if (!part.items) {
        cli_error("run: out of memory");
        list_free(&l);
        return CLI_DATA;
    }
    for (size_t i = 0; i < l.n; i++)
        if (MINE(i))
            part.items[part.n++] = l.items[i];
    const int checks_fail = check_calibrations(&part, manifest != NULL) != 0 ||
                        check_rates(&part, manifest != NULL) != 0;
    free(part.items); /* a view: the items are l's */
    if (checks_fail || (!force && check_out(out, 0) != 0)) {
        list_free(&l);
        return CLI_USAGE;
    }
    /* Each recording's folder is committed as it goes, outside the
     * command's batch (main.c's, unused): a batch with failures still
     * keeps its summary. */
    if (mkdir(out, 0777) != 0 && errno != EEXIST) {
        cli_error("%s: cannot make the folder: %s", out, strerror(errno));
        list_free(&l);
        return CLI_DATA;
    }
    run_state *s = calloc(l.n, sizeof *s);
    if (!s) {
        cli_error("run: out of memory");
        list_free(&l);
        return CLI_DATA;
    }
    size_t todo = 0, mine = 0;
    for (size_t i = 0; i < l.n; i++) {
        char stamp[PATH_MAX + 512];
        snprintf(s[i].dir, sizeof s[i].dir, "%s/%s", out, l.items[i].name);
        if (pipeline_stamp(&l.items[i].in, stamp, sizeof stamp) != 0)
            /* A missing input: its stamp says so and the worker fails it. */
            snprintf(stamp, sizeof stamp, "input=%s\nmissing=1\n", l.items[i].input);
        l.items[i].stamp = strdup(stamp);
        if (!l.items[i].stamp) {
            cli_error("run: out of memory");
            free(s);
            list_free(&l);
            return CLI_DATA;
        }
        if (!MINE(i))
            continue;
        mine++;
        if (!force && pipeline_complete(s[i].dir, l.items[i].stamp))
            continue;
        s[i].todo = 1;
        todo++;
    }
    char what[64] = "run";
    rc = CLI_OK;
    if (shard.n) {
        snprintf(what, sizeof what, "run: shard %lu/%lu", shard.i, shard.n);
        /* The record first: a merge knows the whole batch even while (or
         * if) this shard's work is cut short. */
        rc = run_shard_record_write(out, &shard, l.items, l.n, NULL);
        if (rc != CLI_OK) {
            free(s);
            list_free(&l);
            return rc;
        }
    }
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    work(l.items, s, l.n, jobs, todo);
    const double total = since(&t0);
    if (shard.n) {
        char *log = NULL;
        size_t len = 0;
        FILE *mem = open_memstream(&log, &len);
        if (mem) {
            log_times(mem, what, l.items, s, l.n, jobs, total);
            fclose(mem);
        }
        rc = run_shard_record_write(out, &shard, l.items, l.n, log);
        free(log);
    } else if (!only) {
        if (todo) {
            char path[PATH_MAX];
            snprintf(path, sizeof path, "%s/run.log", out);
            FILE *fp = fopen(path, "a");
            if (fp) {
                log_times(fp, what, l.items, s, l.n, jobs, total);
                fclose(fp);
            }
        }
        rc = run_summary_write(out, l.items, l.n);
    }
    size_t failed = 0, unfinished = 0;
    for (size_t i = 0; i < l.n; i++) {
        if (!MINE(i))
            continue;
        pipeline_status st;
        if (!run_item_finished(out, &l.items[i])) {
            unfinished++;
            failed++;
            cli_error("run: %s: %s", l.items[i].input,
                      s[i].interrupted ? "interrupted: its folder is left as it "
                                         "was, the same command again works on it"
                                       : "no finished folder");
        } else if (pipeline_status_read(s[i].dir, &st) == 0 &&
                   strcmp(st.status, "ok") != 0) {
            failed++;
            cli_error("run: %s: %s%s%s", l.items[i].input, st.stage,
                      st.stage[0] ? ": " : "", st.reason);
        }
    }
    if (shard.n || only)
        printf("%s: %zu of %zu inputs: %zu ok, %zu failed; %zu worked on (%.1f s, "
               "--jobs %lu), %zu up to date -> %s/ (glissando run --merge %s makes "
               "the summary)\n", shard.n ? what : "run --only", mine, l.n,
               mine - failed, failed, todo, total, jobs, mine - todo, out, out);
    else
        printf("run: %zu input%s: %zu ok, %zu failed; %zu worked on (%.1f s, "
               "--jobs %lu), %zu up to date -> %s/summary.csv, %s/index.html\n",
               l.n, l.n == 1 ? "" : "s", l.n - failed, failed, todo, total, jobs,
               l.n - todo, out, out);
#undef MINE
    free(s);
    list_free(&l);
    if (rc != CLI_OK)
        return rc;
    /* A part of a batch has done its work once every recording of it has
     * a finished folder, failed or not (the merge reports the failures). */
    if (shard.n || only)
        return unfinished ? CLI_DATA : CLI_OK;
    return failed ? CLI_DATA : CLI_OK;
}
