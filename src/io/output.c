/* Outputs written whole or not at all (see glissando/output.h). */
#include "glissando/output.h"

#include <errno.h>
#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/syscall.h>
#endif

#include "common/grow.h"

/* The registry for the cleanup on a signal, the one process-wide state of
 * the library (a handler reaches nothing else): the temporary files and
 * folders, and the folders made for a batch, below. Everything else,
 * what a batch holds among it, is the caller's (gls_output_batch).
 *
 * The temporaries that exist now, for gls_output_remove_temporaries (a
 * signal handler's): lock-free atomic slots, so that the handler may read
 * them while the program adds or removes one. A program has a handful of
 * outputs open at a time; past MAX_TEMPS they are still written, only not
 * removed on a signal. */
enum { MAX_TEMPS = 1024 };
static char *_Atomic temps[MAX_TEMPS];

/* SIGINT and SIGTERM held back while a temporary is made and registered,
 * or removed and forgotten, so that the handler never sees a file that is
 * not yet (or no longer) in the slots. */
static void hold_signals(sigset_t *old)
{
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &s, old);
}

static void add_slot(char *_Atomic *slots, size_t n, char *p)
{
    for (size_t i = 0; i < n; i++) {
        char *expected = NULL;
        if (atomic_compare_exchange_strong(&slots[i], &expected, p))
            return;
    }
}

static void remove_folder(const char *dir);

/* The process id in a temporary's name NAME.tmp-PID-XXXXXX (or
 * .gls-tmp-PID-XXXXXX), or 0 if name is not one of glissando's. */
static long temporary_owner(const char *name)
{
    const size_t n = strlen(name);
    if (n < 14 || name[n - 7] != '-')
        return 0;
    const char *end = name + n - 7, *p = end;
    while (p > name && p[-1] >= '0' && p[-1] <= '9')
        p--;
    if (p == end || end - p > 18 || p - name < 5 ||
        memcmp(p - 4, "tmp-", 4) != 0 || (p[-5] != '.' && p[-5] != '-'))
        return 0;
    long pid = 0;
    for (const char *c = p; c < end; c++)
        pid = pid * 10 + (*c - '0');
    return pid;
}

/* Removes the temporaries that a glissando process which no longer runs
 * (killed by SIGKILL, or the machine stopped) left in the folder of
 * tmpl: whoever writes there next cleans up. A process that still runs
 * (or that cannot be asked: another user's) keeps its own. */
static void remove_stale(const char *tmpl)
{
    const char *slash = strrchr(tmpl, '/');
    char dir[PATH_MAX];
    if (slash) {
        const size_t len = (size_t)(slash - tmpl);
        if (len + 1 >= sizeof dir)
            return;
        memcpy(dir, tmpl, len);
        dir[len] = '\0';
        if (len == 0)
            strcpy(dir, "/");
    } else {
        strcpy(dir, ".");
    }
    DIR *d = opendir(dir);
    if (!d)
        return;
    const long self = (long)getpid();
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        const long pid = temporary_owner(e->d_name);
        if (pid <= 0 || pid == self || pid > INT_MAX ||
            kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue;
        char path[PATH_MAX];
        if (snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >=
            (int)sizeof path)
            continue;
        struct stat sb;
        if (lstat(path, &sb) != 0)
            continue;
        if (S_ISDIR(sb.st_mode))
            remove_folder(path);
        else if (S_ISREG(sb.st_mode))
            (void)unlink(path);
    }
    closedir(d);
}

int gls_output_temporary_name(char *buf, size_t cap, const char *path)
{
    const size_t n = strlen(path);
    const char *slash = strrchr(path, '/');
    const size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    const long pid = (long)getpid();
    int w;
    /* ".tmp-" PID "-XXXXXX": at most 5 + 20 + 7 letters added. */
    if (n - dir_len + 32 <= NAME_MAX)
        w = snprintf(buf, cap, "%s.tmp-%ld-XXXXXX", path, pid);
    else
        w = snprintf(buf, cap, "%.*s.gls-tmp-%ld-XXXXXX", (int)dir_len, path,
                     pid);
    return w < 0 || (size_t)w >= cap ? -1 : 0;
}

int gls_output_temporary_make(char *tmpl)
{
    remove_stale(tmpl);
    sigset_t old;
    hold_signals(&old);
    const int fd = mkstemp(tmpl);
    const int err = errno;
    if (fd >= 0)
        add_slot(temps, MAX_TEMPS, tmpl);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    errno = err;
    return fd;
}

void gls_output_temporary_remove(const char *tmp_path)
{
    for (size_t i = 0; i < MAX_TEMPS; i++) {
        char *expected = (char *)tmp_path;
        if (atomic_compare_exchange_strong(&temps[i], &expected, NULL))
            return;
    }
}

void gls_output_temporary_drop(const char *tmp_path)
{
    sigset_t old;
    hold_signals(&old);
    (void)unlink(tmp_path);
    gls_output_temporary_remove(tmp_path);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
}

/* Temporary folders (an image sequence's frames before they are moved
 * into place, a batch's recording folder before it is complete), as the
 * files above. */
enum { MAX_TEMP_DIRS = 300 }; /* run --jobs is at most 256 */
static char *_Atomic temp_dirs[MAX_TEMP_DIRS];

char *gls_output_temporary_dir_make(char *tmpl)
{
    remove_stale(tmpl);
    sigset_t old;
    hold_signals(&old);
    char *dir = mkdtemp(tmpl);
    const int err = errno;
    if (dir)
        add_slot(temp_dirs, MAX_TEMP_DIRS, dir);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    errno = err;
    return dir;
}

void gls_output_temporary_dir_remove(const char *dir_path)
{
    for (size_t i = 0; i < MAX_TEMP_DIRS; i++) {
        char *expected = (char *)dir_path;
        if (atomic_compare_exchange_strong(&temp_dirs[i], &expected, NULL))
            return;
    }
}

/* Removes the entries of the open folder fd and then, where depth
 * allows, the folders in it with theirs (a batch's recording folder holds
 * figures/), with async-signal-safe calls only: openat(2), unlinkat(2),
 * close(2), and the getdents64 system call to list it (readdir may
 * allocate). */
#if defined(__linux__) && defined(SYS_getdents64)
static void remove_entries(int fd, int depth)
{
    /* struct linux_dirent64: ino (8), off (8), reclen (2), type (1), then
     * the name. */
    _Alignas(8) char buf[4096];
    for (int removed = 1; removed;) {
        /* List the folder from its start until a pass removes nothing
         * (entries removed while listing may be skipped). */
        removed = 0;
        (void)lseek(fd, 0, SEEK_SET);
        long got;
        while ((got = syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0) {
            for (long at = 0; at < got;) {
                unsigned short reclen;
                memcpy(&reclen, buf + at + 16, sizeof reclen);
                const char *name = buf + at + 19;
                if (strcmp(name, ".") != 0 && strcmp(name, "..") != 0) {
                    if (unlinkat(fd, name, 0) == 0) {
                        removed = 1;
                    } else if (depth > 0 && (errno == EISDIR || errno == EPERM)) {
                        const int sub = openat(fd, name, O_RDONLY | O_DIRECTORY |
                                                             O_NOFOLLOW);
                        if (sub >= 0) {
                            remove_entries(sub, depth - 1);
                            close(sub);
                        }
                        if (unlinkat(fd, name, AT_REMOVEDIR) == 0)
                            removed = 1;
                    }
                }
                at += reclen;
            }
        }
    }
}
#endif

/* Removes the files in folder dir, and the folders in it with their
 * files (one level: a recording's figures/), then dir. Elsewhere than on
 * Linux only an empty folder is removed. */
static void remove_folder(const char *dir)
{
#if defined(__linux__) && defined(SYS_getdents64)
    const int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        remove_entries(fd, 1);
        close(fd);
    }
#endif
    (void)rmdir(dir);
}

/* Folders made for a batch's outputs (gls_output_folder_made), for
 * gls_output_remove_temporaries: removed where they are still empty when
 * a run is interrupted, latest first. The names are the batches'. */
enum { MAX_FOLDERS = 1024 };
static char *_Atomic folders[MAX_FOLDERS];

static void remove_empty_folders(void)
{
    for (size_t i = MAX_FOLDERS; i-- > 0;) {
        char *p = atomic_exchange(&folders[i], NULL);
        if (p)
            (void)rmdir(p); /* only an empty one goes */
    }
}

void gls_output_remove_temporaries(void)
{
    /* unlink is async-signal-safe; nothing here allocates or locks. */
    for (size_t i = 0; i < MAX_TEMPS; i++) {
        char *p = atomic_exchange(&temps[i], NULL);
        if (p)
            (void)unlink(p);
    }
    for (size_t i = 0; i < MAX_TEMP_DIRS; i++) {
        char *p = atomic_exchange(&temp_dirs[i], NULL);
        if (p)
            remove_folder(p);
    }
    remove_empty_folders();
}

/* A batch: its committed outputs' temporaries, renamed when it ends, and
 * the folders made for it, in the order made. The state is the caller's;
 * only the registrations above (for the signal handler) are the
 * process's. */
typedef struct {
    char *path, *tmp_path;
} batch_output;

struct gls_output_batch {
    batch_output *outs;
    size_t nouts, outs_cap;
    char **dirs;
    size_t ndirs, dirs_cap;
};

gls_output_batch *gls_output_batch_new(void)
{
    return calloc(1, sizeof(gls_output_batch));
}

void gls_output_folder_made(gls_output_batch *b, const char *dir)
{
    if (!b || !dir)
        return;
    char **d = gls_grow(b->dirs, &b->dirs_cap, b->ndirs + 1, sizeof *b->dirs);
    if (!d)
        return;
    b->dirs = d;
    char *p = strdup(dir);
    if (!p)
        return;
    b->dirs[b->ndirs++] = p;
    sigset_t old;
    hold_signals(&old);
    add_slot(folders, MAX_FOLDERS, p);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
}

gls_status gls_output_batch_end(gls_output_batch *b, int commit, gls_diag *diag)
{
    if (!b)
        return GLS_OK;
    /* The renames are not interrupted half-way: a signal waits until all
     * are done (or all removed). */
    sigset_t old;
    hold_signals(&old);
    gls_status st = GLS_OK;
    for (size_t i = 0; i < b->nouts; i++) {
        batch_output *h = &b->outs[i];
        if (commit && st == GLS_OK && rename(h->tmp_path, h->path) != 0) {
            gls_diag_at(diag, h->path, 0, 0, NULL);
            gls_diag_set(diag, "cannot write output: %s", strerror(errno));
            st = GLS_EIO;
        }
        if (!commit || st != GLS_OK)
            gls_output_temporary_drop(h->tmp_path);
        else
            gls_output_temporary_remove(h->tmp_path);
        free(h->tmp_path);
        free(h->path);
    }
    /* A failed run's folders go where it left them empty, the latest
     * first (a folder inside another before it). */
    const int remove = !commit || st != GLS_OK;
    for (size_t i = b->ndirs; i-- > 0;) {
        char *p = b->dirs[i];
        for (size_t k = 0; k < MAX_FOLDERS; k++) {
            char *expected = p;
            if (atomic_compare_exchange_strong(&folders[k], &expected, NULL))
                break;
        }
        if (remove)
            (void)rmdir(p); /* only an empty one goes */
        free(p);
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    free(b->outs);
    free(b->dirs);
    free(b);
    return st;
}

/* The temporary's name for path (gls_output_temporary_name). NULL when
 * out of memory. */
static char *temporary_name(const char *path)
{
    const size_t cap = strlen(path) + 48;
    char *tmp = malloc(cap);
    if (tmp && gls_output_temporary_name(tmp, cap, path) != 0) {
        free(tmp);
        tmp = NULL;
    }
    return tmp;
}

gls_status gls_output_open(gls_output *o, const char *path, gls_diag *diag)
{
    return gls_output_open_in(o, NULL, path, diag);
}

gls_status gls_output_open_in(gls_output *o, gls_output_batch *b,
                              const char *path, gls_diag *diag)
{
    memset(o, 0, sizeof *o);
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        /* Renaming over a FIFO, device or folder would replace it. */
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "not a regular file (%s); outputs are files",
                     S_ISDIR(sb.st_mode) ? "a folder" : "a FIFO, socket or "
                                                        "device");
        return GLS_EIO;
    }
    o->path = strdup(path);
    o->tmp_path = temporary_name(path);
    if (!o->path || !o->tmp_path) {
        free(o->path);
        free(o->tmp_path);
        memset(o, 0, sizeof *o);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    const int fd = gls_output_temporary_make(o->tmp_path);
    if (fd < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot create output: %s", strerror(errno));
        free(o->tmp_path);
        o->tmp_path = NULL;
        gls_output_abort(o);
        return GLS_EIO;
    }
    /* Outputs follow the umask, as files made by open(2) do (mkstemp makes
     * them 0600). */
    const mode_t mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        close(fd);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write output: %s", strerror(errno));
        gls_output_abort(o);
        return GLS_EIO;
    }
    o->batch = b;
    return GLS_OK;
}

gls_status gls_output_commit(gls_output *o, gls_diag *diag)
{
    int bad = ferror(o->fp);
    bad |= fflush(o->fp) != 0;
    bad |= fsync(fileno(o->fp)) != 0 && errno != EINVAL;
    bad |= fclose(o->fp) != 0;
    o->fp = NULL;
    gls_output_batch *b = o->batch;
    if (!bad && b) {
        batch_output *h = gls_grow(b->outs, &b->outs_cap, b->nouts + 1,
                                   sizeof *b->outs);
        if (h) {
            b->outs = h;
            b->outs[b->nouts++] = (batch_output){o->path, o->tmp_path};
            memset(o, 0, sizeof *o);
            return GLS_OK;
        }
        errno = ENOMEM;
        bad = 1;
    }
    if (!bad && rename(o->tmp_path, o->path) == 0) {
        gls_output_temporary_remove(o->tmp_path);
        free(o->tmp_path);
        free(o->path);
        memset(o, 0, sizeof *o);
        return GLS_OK;
    }
    gls_diag_at(diag, o->path, 0, 0, NULL);
    gls_diag_set(diag, "cannot write output: %s", strerror(errno));
    gls_output_abort(o);
    return GLS_EIO;
}

void gls_output_abort(gls_output *o)
{
    if (o->fp)
        fclose(o->fp);
    if (o->tmp_path)
        gls_output_temporary_drop(o->tmp_path);
    free(o->tmp_path);
    free(o->path);
    memset(o, 0, sizeof *o);
}

int gls_output_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}
