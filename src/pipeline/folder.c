/* A recording's folder: its stamp (what was asked) and its status.txt
 * (how it went), the one writer and reader of that file (see
 * glissando/pipeline.h). */
#define _POSIX_C_SOURCE 200809L
#include "glissando/pipeline.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "glissando/output.h"
#include "glissando/traj.h"

#ifndef GLS_VERSION_TEXT
#define GLS_VERSION_TEXT "unknown"
#endif

const char *gls_version(void)
{
    return GLS_VERSION_TEXT;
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

int gls_pipeline_input_time(const char *abs, long long *seconds)
{
    struct stat sb;
    if (!abs || !seconds || stat_input(abs, &sb) != 0)
        return -1;
    *seconds = (long long)sb.st_mtime;
    return 0;
}

int gls_pipeline_stamp(const gls_pipeline_input *in, char *buf, size_t cap)
{
    if (!in || !in->input || !buf || cap == 0)
        return -1;
    char abs[PATH_MAX];
    struct stat sb;
    if (gls_pipeline_resolve_input(in->input, abs, sizeof abs) != 0 ||
        stat_input(abs, &sb) != 0) {
        snprintf(buf, cap, "%s: %s", in->input, strerror(errno));
        return -1;
    }
    const char *side =
        in->side && *in->side && strcmp(in->side, "both") != 0 ? in->side : "both";
    char text[PATH_MAX + 8];
    snprintf(buf, cap,
             "input=%s\nsize=%lld\nmtime=%lld.%09ld\nkind=%s\nfps=%.17g\n"
             "mm_per_px=%.17g\nside=%s\nswap_sides=%d\nversion=%s\n",
             gls_traj_meta_text(abs, text, sizeof text), (long long)sb.st_size,
             (long long)sb.st_mtim.tv_sec, (long)sb.st_mtim.tv_nsec,
             gls_pipeline_kind_name(in->kind), in->fps > 0.0 ? in->fps : 0.0,
             in->mm_per_px > 0.0 ? in->mm_per_px : 0.0, side, in->swap, gls_version());
    if (in->masks && *in->masks) { /* a stamp without masks as before */
        const size_t len = strlen(buf);
        snprintf(buf + len, cap > len ? cap - len : 0, "masks=%s\n",
                 gls_traj_meta_text(in->masks, text, sizeof text));
    }
    return 0;
}

int gls_pipeline_complete(const char *path, const char *stamp)
{
    FILE *fp = path && stamp ? fopen(path, "r") : NULL;
    if (!fp)
        return 0;
    const size_t n = strlen(stamp);
    char *head = malloc(n + 1);
    const int same = head && fread(head, 1, n, fp) == n && memcmp(head, stamp, n) == 0;
    free(head);
    fclose(fp);
    return same;
}

gls_status gls_pipeline_status_write(const char *path, const char *stamp,
                                     const char *status, const char *stage,
                                     const char *reason, const gls_warning_list *warnings,
                                     gls_output_batch *batch, gls_diag *diag)
{
    if (!path || !stamp || !status)
        return GLS_EINVAL;
    /* The warnings on one line, joined by " | ". */
    char w[GLS_PIPELINE_WARNINGS_TEXT + 1024];
    gls_warning_list_text(warnings, " | ", w, sizeof w);
    char r[2100];
    gls_output o;
    gls_status st = gls_output_open_in(&o, batch, path, diag);
    if (st != GLS_OK)
        return st;
    fprintf(o.fp, "%sstatus=%s\nstage=%s\nreason=%s\nwarnings=%s\n", stamp, status,
            stage ? stage : "", gls_traj_meta_text(reason ? reason : "", r, sizeof r), w);
    return gls_output_commit(&o, diag);
}

gls_status gls_pipeline_status_read(const char *path, gls_pipeline_status *s)
{
    if (!path || !s)
        return GLS_EINVAL;
    memset(s, 0, sizeof *s);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return GLS_EIO;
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
    return s->status[0] ? GLS_OK : GLS_EFORMAT;
}
