/* One recording to a folder of outputs (see pipeline.h). */
#define _POSIX_C_SOURCE 200809L
#include "pipeline.h"

#include "glissando/video.h"

#include <cjson/cJSON.h>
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
#include "report.h"

pipeline_kind pipeline_classify(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash))
        return PIPELINE_VIDEO;
    if (strcasecmp(dot, ".csv") == 0)
        return PIPELINE_TRAJECTORY;
    if (strcasecmp(dot, ".txt") == 0)
        return PIPELINE_CONTOURS;
    return PIPELINE_VIDEO;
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

static const char *side_of(const pipeline_input *in)
{
    return in->side && *in->side && strcmp(in->side, "both") != 0 ? in->side
                                                                   : "both";
}

/* The absolute form of path into abs (PATH_MAX bytes): its realpath, or
 * for an image sequence (a pattern with '%', '*' or '?', which names no
 * one file) its folder's realpath and the pattern. Returns 0, or -1 with
 * errno set. */
static int resolve_input(const char *path, char *abs)
{
    if (realpath(path, abs))
        return 0;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (!strpbrk(base, "%*?"))
        return -1;
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%.*s", base == path ? 1 : (int)(base - path), base == path ? "." : path);
    char rdir[PATH_MAX];
    if (!realpath(dir, rdir))
        return -1;
    if (strlen(rdir) + 1 + strlen(base) >= PATH_MAX) {
        errno = ENAMETOOLONG;
        return -1;
    }
    const size_t n = strlen(rdir);
    memcpy(abs, rdir, n);
    abs[n] = '/';
    memcpy(abs + n + 1, base, strlen(base) + 1);
    return 0;
}

/* stat of what abs names: the file, or an image sequence's folder (its
 * time of change moves as frames come and go). */
static int stat_input(const char *abs, struct stat *sb)
{
    if (stat(abs, sb) == 0)
        return 0;
    const char *base = strrchr(abs, '/');
    if (!base || !strpbrk(base, "%*?"))
        return -1;
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%.*s", (int)(base - abs), abs);
    return stat(dir, sb);
}

int pipeline_stamp(const pipeline_input *in, char *buf, size_t cap)
{
    char abs[PATH_MAX];
    struct stat sb;
    if (resolve_input(in->input, abs) != 0 || stat_input(abs, &sb) != 0) {
        snprintf(buf, cap, "%s: %s", in->input, strerror(errno));
        return -1;
    }
    char text[PATH_MAX + 8];
    snprintf(buf, cap,
             "input=%s\nsize=%lld\nmtime=%lld.%09ld\nkind=%s\nfps=%.17g\n"
             "mm_per_px=%.17g\nside=%s\nswap_sides=%d\nversion=%s\n",
             cli_meta_text(abs, text, sizeof text), (long long)sb.st_size,
             (long long)sb.st_mtim.tv_sec, (long)sb.st_mtim.tv_nsec,
             pipeline_kind_name(in->kind), in->fps > 0.0 ? in->fps : 0.0,
             in->mm_per_px > 0.0 ? in->mm_per_px : 0.0, side_of(in), in->swap,
             GLISSANDO_VERSION);
    if (in->masks && *in->masks) { /* a stamp without masks as before */
        const size_t len = strlen(buf);
        snprintf(buf + len, cap > len ? cap - len : 0, "masks=%s\n",
                 cli_meta_text(in->masks, text, sizeof text));
    }
    return 0;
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
    FILE *fp = fopen(join(path, sizeof path, dir, PIPELINE_STATUS), "r");
    if (!fp)
        return 0;
    const size_t n = strlen(stamp);
    char *head = malloc(n + 1);
    const int same = head && fread(head, 1, n, fp) == n &&
                     memcmp(head, stamp, n) == 0;
    free(head);
    fclose(fp);
    return same;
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

/* The run's time measurement is not a result: it goes to the run's log
 * (glissando run), not into the folder, so that the folder's files depend
 * on the recording only. */
static void strip_elapsed(const char *path)
{
    cJSON *j = report_read_json(path);
    if (!j)
        return;
    cJSON_DeleteItemFromObject(j, "elapsed_s");
    char *out = cJSON_Print(j);
    cJSON_Delete(j);
    gls_output o;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (out && gls_output_open(&o, path, &diag) == GLS_OK) {
        fprintf(o.fp, "%s\n", out);
        gls_output_commit(&o, &diag);
    }
    free(out);
}

/* The files the stages write in the work folder, by the names the stages
 * print. */
static const char *const stage_files[] = {
    "traj.csv", "params.csv", "fit.csv", "invert.json", "measures.csv",
    "measures.json", "kymogram.png", "pvg.csv", "pvg.png", "figures", NULL};

/* The length of the stage file name at p that stands as a word of its own
 * (at the start or after a blank, before an end, blank or ':,;'); 0 for
 * none. */
static size_t stage_file_at(const char *line, const char *p)
{
    if (p != line && p[-1] != ' ')
        return 0;
    for (size_t i = 0; stage_files[i]; i++) {
        const size_t n = strlen(stage_files[i]);
        if (strncmp(p, stage_files[i], n) == 0 && strchr(" :,;\n", p[n]))
            return n;
    }
    return 0;
}

void pipeline_name_files(char *out, size_t cap, const char *line, const char *dir,
                         const char *input)
{
    size_t o = 0;
    for (const char *p = line; *p && o + 1 < cap;) {
        const size_t n = stage_file_at(line, p);
        if (!n) {
            out[o++] = *p++;
            continue;
        }
        int k;
        if (dir)
            k = snprintf(out + o, cap - o, "%s/%.*s", dir, (int)n, p);
        else if (strncmp(p, "traj.csv", n) == 0)
            k = snprintf(out + o, cap - o, "%s's trajectory", input);
        else
            k = snprintf(out + o, cap - o, "%s's %.*s", input, (int)n, p);
        o += k > 0 ? ((size_t)k < cap - o ? (size_t)k : cap - o - 1) : 0;
        p += n;
    }
    out[o < cap ? o : cap - 1] = '\0';
}

/* From the log: the last error line (without "glissando: ") into reason,
 * the stages' files named as input's (pipeline_name_files). Warnings and
 * notes are not read here: they are data (run_warnings). */
static void scan_log(const char *input, char *reason, size_t rcap)
{
    reason[0] = '\0';
    FILE *fp = fopen(PIPELINE_LOG, "r");
    if (!fp)
        return;
    char raw[2048], line[4096];
    while (fgets(raw, sizeof raw, fp)) {
        raw[strcspn(raw, "\n")] = '\0';
        if (strncmp(raw, "glissando: ", 11) != 0)
            continue;
        pipeline_name_files(line, sizeof line, raw, NULL, input);
        const char *msg = line + 11;
        if (strncmp(msg, "warning: ", 9) != 0 && strncmp(msg, "note: ", 6) != 0) {
            size_t m = strlen(msg);
            m = m < rcap ? m : rcap - 1;
            memcpy(reason, msg, m);
            reason[m] = '\0';
        }
    }
    fclose(fp);
}

/* The text of what a run's list may hold: as many as this many bytes of
 * its lines ("warning: MESSAGE\n"). */
enum { RUN_WARNINGS_TEXT = 8192 };

gls_warning_list *pipeline_run_warnings(const gls_warning_list *all, const char *input)
{
    gls_warning_list *run = gls_warning_list_alloc();
    char text[RUN_WARNINGS_TEXT] = "", msg[4096], line[4200];
    size_t len = 0;
    for (size_t i = 0; run && i < gls_warning_list_count(all); i++) {
        const gls_warning *w = gls_warning_list_get(all, i);
        pipeline_name_files(msg, sizeof msg, w->message, NULL, input);
        snprintf(line, sizeof line, "%s: %s", gls_warning_severity_name(w->severity), msg);
        if (strstr(text, line)) /* the same message from two stages */
            continue;
        const int k = snprintf(text + len, sizeof text - len, "%s\n", line);
        if (k > 0 && (size_t)k < sizeof text - len &&
            gls_warning_list_add_message(run, w->code, w->t0_s, w->t1_s, msg) == GLS_OK)
            len += (size_t)k;
        else
            text[len] = '\0';
    }
    return run;
}

static void write_status(const char *stamp, const char *status,
                         const char *stage_name, const char *reason,
                         const gls_warning_list *warnings)
{
    gls_output o;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (gls_output_open(&o, PIPELINE_STATUS, &diag) != GLS_OK)
        return;
    char r[2100];
    /* One line: the warnings joined by " | ". */
    char w[RUN_WARNINGS_TEXT + 1024];
    cli_warnings_text(warnings, " | ", w, sizeof w);
    fprintf(o.fp, "%sstatus=%s\nstage=%s\nreason=%s\nwarnings=%s\n", stamp,
            status, stage_name, cli_meta_text(reason, r, sizeof r), w);
    gls_output_commit(&o, &diag);
}

/* The stages, in dir (the current folder). Returns the exit code. */
static int child_stages(const pipeline_input *in, const char *abs,
                        const char *masks, const char *stamp)
{
    const char *failed = "";
    int rc = CLI_OK;
    const char *traj = abs;
    if (in->kind == PIPELINE_CONTOURS) {
        gls_pipeline_contours_options co = gls_pipeline_contours_default_options();
        co.fps_hz = in->fps > 0.0 ? in->fps : 0.0;
        co.mm_per_px = in->mm_per_px > 0.0 ? in->mm_per_px : 0.0;
        co.fps_name = "--fps"; /* report's and run's options, as the note says */
        co.mm_per_px_name = "--mm-per-px";
        rc = contours_stage(abs, &co, "traj.csv");
        fflush(stdout);
        fflush(stderr);
        failed = "import-contours";
        traj = "traj.csv";
    } else if (in->kind == PIPELINE_VIDEO) {
        gls_pipeline_extract_options eo = gls_pipeline_extract_default_options();
        eo.video = abs;
        eo.masks = masks && *masks ? masks : NULL;
        eo.fps_hz = in->fps > 0.0 ? in->fps : 0.0;
        eo.mm_per_px = in->mm_per_px > 0.0 ? in->mm_per_px : 0.0;
        eo.swap_sides = in->swap;
        eo.trajectory = "traj.csv";
        eo.kymogram = "kymogram.png";
        eo.pvg = "pvg.csv";
        eo.pvg_plot = "pvg.png";
        extract_name_options(&eo);
        rc = extract_stage(&eo);
        fflush(stdout);
        fflush(stderr);
        failed = "extract";
        traj = "traj.csv";
    } else if (in->fps > 0.0 || in->mm_per_px > 0.0 || in->swap ||
               (in->masks && *in->masks)) {
        cli_warn(GLS_WARNING_TRAJECTORY_OWN, in->input);
    }
    if (rc == CLI_OK) {
        gls_pipeline_invert_options io = gls_pipeline_invert_default_options();
        if (strcmp(side_of(in), "both") != 0 &&
            gls_invert_side_parse(in->side, &io.side) != GLS_OK) {
            cli_error("invert: --side '%s': give left, right or mean", in->side);
            rc = CLI_USAGE;
        }
        io.side_option = "--side"; /* report's and run's options too */
        io.method_option = "--method";
        /* The stage's own batch, ended (its files renamed) before the next
         * stage reads them: so that its figure folder goes again, where
         * empty, if the worker is interrupted. */
        gls_output_batch *batch = gls_output_batch_new();
        const invert_files files = {"params.csv", "fit.csv", "invert.json", "figures",
                                    NULL, batch};
        if (rc == CLI_OK)
            rc = invert_stage(traj, &io, &files);
        gls_diag diag;
        gls_diag_clear(&diag);
        if (gls_output_batch_end(batch, 1, &diag) != GLS_OK && rc == CLI_OK) {
            cli_diag_error(GLS_EIO, &diag, NULL);
            rc = CLI_DATA;
        }
        fflush(stdout);
        fflush(stderr);
        failed = "invert";
        if (rc == CLI_OK)
            strip_elapsed("invert.json");
    }
    if (rc == CLI_OK) {
        const gls_pipeline_measure_options mo = gls_pipeline_measure_default_options();
        rc = measure_stage(traj, &mo, "measures.csv", "measures.json");
        fflush(stdout);
        fflush(stderr);
        failed = "measure";
    }
    /* Every stage's warnings and notes, as data. */
    gls_warning_list *warn = pipeline_run_warnings(cli_warnings(), in->input);
    if (rc == CLI_OK) {
        rc = report_write(in, abs, traj, warn, PIPELINE_REPORT);
        fflush(stdout);
        fflush(stderr);
        failed = "report";
    }
    char reason[1024];
    scan_log(in->input, reason, sizeof reason);
    if (rc == CLI_OK)
        write_status(stamp, "ok", "", "", warn);
    else
        write_status(stamp, "failed", failed,
                     reason[0] ? reason : "failed without a message", warn);
    gls_warning_list_free(warn);
    return rc;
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
     * (invert's, child_stages). */
    signal(SIGPIPE, SIG_DFL);
    cli_in_pipeline = 1;
    /* The recording's warnings are its stages' only, not what the parent
     * said before the fork (a shard's note). */
    gls_warning_list_truncate(cli_warnings(), 0);
    char abs[PATH_MAX];
    const int found = resolve_input(in->input, abs) == 0;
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
    struct stat sb;
    if (found && !getenv("SOURCE_DATE_EPOCH") && stat_input(abs, &sb) == 0) {
        char epoch[32];
        snprintf(epoch, sizeof epoch, "%lld", (long long)sb.st_mtime);
        setenv("SOURCE_DATE_EPOCH", epoch, 1);
    }
    int rc;
    if (!found) {
        fprintf(stderr, "glissando: %s: %s\n", in->input, strerror(err));
        fflush(stderr);
        char reason[1024];
        scan_log(in->input, reason, sizeof reason);
        write_status(stamp, "failed", "input", reason, NULL);
        rc = CLI_DATA;
    } else {
        rc = child_stages(in, abs, masks, stamp);
    }
    if (rc != CLI_OK)
        (void)rmdir("figures"); /* a failed recording's, where left empty */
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
        gls_output o;
        gls_diag diag;
        gls_diag_clear(&diag);
        if (gls_output_open_in(&o, batch,
                               join(path, sizeof path, dir, PIPELINE_STATUS),
                               &diag) == GLS_OK) {
            fprintf(o.fp, "%sstatus=failed\nstage=worker\nreason=%s\n"
                          "warnings=\n", stamp, reason);
            gls_output_commit(&o, &diag);
        }
    }
    pipeline_status s;
    return pipeline_status_read(dir, &s) == 0 && strcmp(s.status, "ok") == 0
               ? 0 : 1;
}

int pipeline_status_read(const char *dir, pipeline_status *s)
{
    memset(s, 0, sizeof *s);
    char path[PATH_MAX];
    FILE *fp = fopen(join(path, sizeof path, dir, PIPELINE_STATUS), "r");
    if (!fp)
        return -1;
    char line[8192];
    while (fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\n")] = '\0';
        char *eq = strchr(line, '=');
        if (!eq)
            continue;
        *eq = '\0';
        const char *v = eq + 1;
        if (strcmp(line, "status") == 0)
            snprintf(s->status, sizeof s->status, "%s", v);
        else if (strcmp(line, "stage") == 0)
            snprintf(s->stage, sizeof s->stage, "%s", v);
        else if (strcmp(line, "reason") == 0)
            snprintf(s->reason, sizeof s->reason, "%s", v);
        else if (strcmp(line, "warnings") == 0)
            snprintf(s->warnings, sizeof s->warnings, "%s", v);
    }
    fclose(fp);
    return s->status[0] ? 0 : -1;
}
