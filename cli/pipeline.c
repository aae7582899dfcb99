/* One recording to a folder of outputs (see pipeline.h). */
#define _POSIX_C_SOURCE 200809L
#include "pipeline.h"

#include "glissando/video.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "glissando/output.h"
#include "glissando_version.h"

pipeline_kind pipeline_classify(const char *path)
{
    return gls_pipeline_kind_of(path);
}

int pipeline_needs_calibration(const pipeline_input *in)
{
    return in->kind == PIPELINE_VIDEO && !(in->mm_per_px > 0.0);
}

double pipeline_nominal_fps(const pipeline_input *in)
{
    if (in->kind != PIPELINE_VIDEO || in->fps > 0.0)
        return 0.0;
    gls_video_read_options o = gls_video_read_default_options();
    o.max_frames = 1;
    gls_clip *c = NULL;
    gls_diag diag;
    gls_diag_clear(&diag);
    double fps = 0.0;
    if (gls_video_read(in->input, &o, &c, &diag) == GLS_OK && c->fps_container > 0.0 &&
        c->fps_container < PIPELINE_FPS_MIN)
        fps = c->fps_container;
    gls_clip_free(c);
    return fps;
}

int pipeline_stamp(const pipeline_input *in, char *buf, size_t cap)
{
    return gls_pipeline_stamp(in, buf, cap);
}

/* dir/name into buf. */
static const char *join(char *buf, size_t cap, const char *dir,
                        const char *name)
{
    snprintf(buf, cap, "%s/%s", dir, name);
    return buf;
}

int pipeline_complete(const char *dir, const char *stamp)
{
    char path[PATH_MAX];
    return gls_pipeline_complete(join(path, sizeof path, dir, PIPELINE_STATUS), stamp);
}

/* Removes the regular files of dir (not its folders). */
static int remove_files(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return errno == ENOENT ? 0 : -1;
    struct dirent *e;
    char path[PATH_MAX];
    int rc = 0;
    while ((e = readdir(d)) != NULL) {
        struct stat sb;
        join(path, sizeof path, dir, e->d_name);
        if (lstat(path, &sb) == 0 && S_ISREG(sb.st_mode) && unlink(path) != 0)
            rc = -1;
    }
    closedir(d);
    return rc;
}

int pipeline_clean(const char *dir)
{
    char path[PATH_MAX];
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return -1;
    if (remove_files(join(path, sizeof path, dir, "figures")) != 0)
        return -1;
    return remove_files(dir);
}

/* ---- A recording's folder, whole or not at all ---- */

/* This host's name with '-' and '/' as '_' (a part's name keeps its
 * fields apart by '-' and '.'). */
static void host_name(char *buf, size_t cap)
{
    if (gethostname(buf, cap) != 0 || !buf[0])
        snprintf(buf, cap, "host");
    buf[cap - 1] = '\0';
    for (char *p = buf; *p; p++)
        if (*p == '-' || *p == '/' || *p == '.')
            *p = '_';
}

/* Removes path and what it holds (a recording's folder or a part: files
 * and a level of folders below). */
static void remove_tree(const char *path, int depth)
{
    DIR *d = opendir(path);
    if (d) {
        struct dirent *e;
        char sub[PATH_MAX];
        while ((e = readdir(d)) != NULL) {
            struct stat sb;
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            const int w = snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
            if (w < 0 || (size_t)w >= sizeof sub || lstat(sub, &sb) != 0)
                continue;
            if (S_ISDIR(sb.st_mode) && depth > 0)
                remove_tree(sub, depth - 1);
            else
                (void)unlink(sub);
        }
        closedir(d);
    }
    (void)rmdir(path);
}

/* The parent folder and the name of dir ("out/t01": "out", "t01"). */
static void split_dir(const char *dir, char *parent, size_t pcap,
                      const char **name)
{
    const char *slash = strrchr(dir, '/');
    if (slash) {
        snprintf(parent, pcap, "%.*s", (int)(slash - dir), dir);
        if (!parent[0])
            snprintf(parent, pcap, "/");
        *name = slash + 1;
    } else {
        snprintf(parent, pcap, ".");
        *name = dir;
    }
}

/* Removes the parts that earlier runs left for the recording name in
 * parent: ".NAME.part-PID.HOST-XXXXXX" (and its ".old", a replaced
 * folder) of a process of this host that no longer runs, or of another
 * host (a task killed there: the folder's recording is this run's). */
static void remove_stale_parts(const char *parent, const char *name,
                               const char *host)
{
    char prefix[NAME_MAX + 16];
    snprintf(prefix, sizeof prefix, ".%s.part-", name);
    const size_t np = strlen(prefix);
    DIR *d = opendir(parent);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, prefix, np) != 0)
            continue;
        char *end;
        const long pid = strtol(e->d_name + np, &end, 10);
        const char *dash = strrchr(e->d_name, '-');
        if (*end != '.' || !dash || dash < end)
            continue;
        const size_t hl = (size_t)(dash - end - 1);
        const int here = strlen(host) == hl && strncmp(end + 1, host, hl) == 0;
        if (here && (pid == (long)getpid() ||
                     !(pid > 0 && pid <= INT_MAX && kill((pid_t)pid, 0) != 0 &&
                       errno == ESRCH)))
            continue; /* this host's, and its process still runs */
        char path[PATH_MAX];
        const int w = snprintf(path, sizeof path, "%s/%s", parent, e->d_name);
        if (w > 0 && (size_t)w < sizeof path)
            remove_tree(path, 2);
    }
    closedir(d);
}

int pipeline_part_make(const char *dir, char *buf, size_t cap)
{
    char parent[PATH_MAX], host[64];
    const char *name;
    split_dir(dir, parent, sizeof parent, &name);
    host_name(host, sizeof host);
    remove_stale_parts(parent, name, host);
    const int w = snprintf(buf, cap, "%s/.%s.part-%ld.%s-XXXXXX", parent, name,
                           (long)getpid(), host);
    if (w < 0 || (size_t)w >= cap) {
        errno = ENAMETOOLONG;
        return -1;
    }
    if (!gls_output_temporary_dir_make(buf))
        return -1;
    /* mkdtemp's 0700 as a folder made with mkdir would be: a batch's
     * folders are read by others on a shared file system. */
    const mode_t mask = umask(0);
    umask(mask);
    if (chmod(buf, 0777 & ~mask) != 0) {
        const int err = errno;
        pipeline_part_drop(buf);
        errno = err;
        return -1;
    }
    return 0;
}

int pipeline_part_commit(char *part, const char *dir)
{
    sigset_t hold, old;
    sigemptyset(&hold);
    sigaddset(&hold, SIGINT);
    sigaddset(&hold, SIGTERM);
    sigprocmask(SIG_BLOCK, &hold, &old);
    char trash[PATH_MAX + 8] = "";
    int rc = rename(part, dir);
    if (rc != 0 && (errno == ENOTEMPTY || errno == EEXIST)) {
        /* An earlier run's folder: aside under the part's name (removed
         * below, or as a stale part if this process is killed first). */
        snprintf(trash, sizeof trash, "%s.old", part);
        rc = rename(dir, trash);
        if (rc != 0)
            trash[0] = '\0';
        else if ((rc = rename(part, dir)) != 0) {
            const int e = errno;
            (void)rename(trash, dir); /* the earlier folder stays */
            trash[0] = '\0';
            errno = e;
        }
    }
    const int err = errno;
    if (rc == 0)
        gls_output_temporary_dir_remove(part);
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (rc != 0)
        pipeline_part_drop(part);
    if (trash[0])
        remove_tree(trash, 2);
    errno = err;
    return rc;
}

void pipeline_part_drop(char *part)
{
    remove_tree(part, 2);
    gls_output_temporary_dir_remove(part);
}

/* ---- The child: the stages ---- */

void pipeline_name_files(char *out, size_t cap, const char *line, const char *dir,
                         const char *input)
{
    gls_pipeline_name_files(out, cap, line, NULL, dir, input);
}

/* The folder's status.txt (the current folder's: the worker's). */
static void write_status(const char *stamp, const char *status,
                         const char *stage_name, const char *reason,
                         const gls_warning_list *warnings)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    (void)gls_pipeline_status_write(PIPELINE_STATUS, stamp, status, stage_name, reason,
                                    warnings, NULL, &diag);
}

/* The worker's log of the run: each stage's messages as its subcommand
 * prints them (the library prints none). */
typedef struct {
    const gls_pipeline_result *r;
} child_log;

static void print_warnings(const gls_pipeline_event *e, size_t from, size_t to)
{
    cli_warnings_print_list(e->warnings, from, to);
}

static void on_stage(void *ctx, const gls_pipeline_event *e)
{
    (void)ctx;
    switch (e->stage) {
    case GLS_PIPELINE_STAGE_INPUT:
        print_warnings(e, e->from, e->to);
        if (e->status != GLS_OK)
            cli_error("%s", e->diag->message);
        break;
    case GLS_PIPELINE_STAGE_IMPORT:
        if (e->status != GLS_OK)
            cli_diag_error(e->status, e->diag, NULL);
        print_warnings(e, e->from, e->to);
        break;
    case GLS_PIPELINE_STAGE_EXTRACT:
        print_warnings(e, e->from, e->to);
        extract_print(e->extract_options, e->extract, e->status, e->diag);
        break;
    case GLS_PIPELINE_STAGE_INVERT:
        if (e->invert->failed != GLS_PIPELINE_INVERT_NONE) {
            invert_print_failure(e->input, e->status, e->invert, e->diag);
        } else if (!e->invert->result) { /* before the fit: its figures' folder */
            cli_diag_error(e->status, e->diag, "--plot");
        } else {
            /* The sides' warnings, and what the outputs say of the fit once
             * they are written. */
            print_warnings(e, e->from, e->invert->post_fit);
            if (e->status != GLS_OK)
                cli_diag_error(e->status, e->diag, NULL);
            else
                print_warnings(e, e->invert->post_fit, e->to);
        }
        break;
    case GLS_PIPELINE_STAGE_MEASURE:
        print_warnings(e, e->from, e->to);
        if (e->status != GLS_OK)
            measure_print_failure(e->input, NULL, e->status, e->diag);
        break;
    case GLS_PIPELINE_STAGE_REPORT:
        if (e->status != GLS_OK)
            cli_diag_error(e->status, e->diag, "report");
        break;
    case GLS_PIPELINE_STAGE_NONE:
        break;
    }
    fflush(stdout);
    fflush(stderr);
}

/* The test build's warning (GLS_TESTING): one over the whole recording,
 * to show that a warning of the table reaches every output. */
static void on_fit(void *ctx, const gls_invert_result *res, gls_warning_list *w)
{
    const child_log *log = ctx;
    if (cli_test_warning())
        gls_warning_list_add(w, GLS_WARNING_TEST, 0.0, (double)res->n / res->fs_hz,
                             log->r->trajectory, 0.0, (double)res->n / res->fs_hz);
}

/* The stages, in the current folder (in->input resolved to abs before the
 * worker changed into it). Returns the exit code. */
static int child_stages(const pipeline_input *in, const char *abs, const char *stamp)
{
    gls_pipeline_result r;
    child_log log = {&r};
    gls_pipeline_options o = gls_pipeline_default_options();
    o.input = *in;
    o.input_path = abs;
    o.on_stage = on_stage;
    o.on_fit = on_fit;
    o.ctx = &log;
    const gls_status st = gls_pipeline_run(&o, &r);
    fflush(stdout);
    fflush(stderr);
    char reason[1024];
    gls_pipeline_name_files(reason, sizeof reason, cli_last_error(), NULL, NULL, in->input);
    if (st == GLS_OK)
        write_status(stamp, "ok", "", "", r.warnings);
    else
        write_status(stamp, "failed", gls_pipeline_stage_name(r.failed),
                     reason[0] ? reason : "failed without a message", r.warnings);
    gls_pipeline_clear(&r);
    return st == GLS_OK ? CLI_OK
           : r.failed == GLS_PIPELINE_STAGE_NONE ? CLI_USAGE : CLI_DATA;
}

pid_t pipeline_start(const pipeline_input *in, const char *dir,
                     const char *stamp)
{
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid != 0)
        return pid;
    /* The child. Each stage's outputs must be in place for the next: they
     * join none of the program's batch (the parent's, main.c), each is
     * renamed into place when written or when its stage's own batch ends
     * (invert's, gls_pipeline_run). */
    signal(SIGPIPE, SIG_DFL);
    /* The recording's warnings are its stages' only, not what the parent
     * said before the fork (a shard's note). */
    gls_warning_list_truncate(cli_warnings(), 0);
    char abs[PATH_MAX];
    const int found = gls_pipeline_resolve_input(in->input, abs, sizeof abs) == 0;
    const int err = errno;
    /* The masks from the folder the run began in (a pattern has no
     * realpath). */
    char masks[PATH_MAX + 8] = "", cwd[PATH_MAX];
    if (in->masks && *in->masks) {
        if (in->masks[0] == '/' || !getcwd(cwd, sizeof cwd))
            snprintf(masks, sizeof masks, "%s", in->masks);
        else
            snprintf(masks, sizeof masks, "%.*s/%s", PATH_MAX / 2, cwd,
                     in->masks);
    }
    if (chdir(dir) != 0)
        _exit(CLI_DATA);
    const int fd = open(PIPELINE_LOG, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0)
        _exit(CLI_DATA);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    /* Every PDF of the folder (figures, report) dated by the recording's
     * time of change, not the time of writing (SOURCE_DATE_EPOCH, the
     * reproducible-builds convention), unless the caller set one. */
    long long mtime;
    if (found && !getenv("SOURCE_DATE_EPOCH") && gls_pipeline_input_time(abs, &mtime) == 0) {
        char epoch[32];
        snprintf(epoch, sizeof epoch, "%lld", mtime);
        setenv("SOURCE_DATE_EPOCH", epoch, 1);
    }
    int rc;
    if (!found) {
        cli_error("%s: %s", in->input, strerror(err));
        fflush(stderr);
        char reason[1024];
        gls_pipeline_name_files(reason, sizeof reason, cli_last_error(), NULL, NULL,
                                in->input);
        write_status(stamp, "failed", "input", reason, NULL);
        rc = CLI_DATA;
    } else {
        pipeline_input at = *in;
        at.masks = masks;
        rc = child_stages(&at, abs, stamp);
    }
    fflush(stdout);
    fflush(stderr);
    _exit(rc);
}

int pipeline_finish(const char *dir, const char *stamp, int wstatus,
                    gls_output_batch *batch)
{
    if (!(WIFEXITED(wstatus) && pipeline_complete(dir, stamp))) {
        /* The child ended without its status (a crash, a kill). */
        char path[PATH_MAX], reason[200];
        if (WIFSIGNALED(wstatus))
            snprintf(reason, sizeof reason, "the worker was ended by signal "
                     "%d (%s)", WTERMSIG(wstatus), strsignal(WTERMSIG(wstatus)));
        else
            snprintf(reason, sizeof reason, "the worker ended (exit %d) "
                     "without a status", WEXITSTATUS(wstatus));
        gls_diag diag;
        gls_diag_clear(&diag);
        (void)gls_pipeline_status_write(join(path, sizeof path, dir, PIPELINE_STATUS), stamp,
                                        "failed", "worker", reason, NULL, batch, &diag);
    }
    pipeline_status s;
    return pipeline_status_read(dir, &s) == 0 && strcmp(s.status, "ok") == 0
               ? 0 : 1;
}

int pipeline_status_read(const char *dir, pipeline_status *s)
{
    char path[PATH_MAX];
    return gls_pipeline_status_read(join(path, sizeof path, dir, PIPELINE_STATUS), s) == GLS_OK
               ? 0 : -1;
}
