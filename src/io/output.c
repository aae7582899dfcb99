/* Outputs written whole or not at all (see glissando/output.h). */
#include "glissando/output.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

gls_status gls_output_open(gls_output *o, const char *path, gls_diag *diag)
{
    memset(o, 0, sizeof *o);
    const size_t n = strlen(path);
    o->path = strdup(path);
    o->tmp_path = malloc(n + 16);
    if (!o->path || !o->tmp_path) {
        free(o->path);
        free(o->tmp_path);
        memset(o, 0, sizeof *o);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    snprintf(o->tmp_path, n + 16, "%s.tmp-XXXXXX", path);
    const int fd = mkstemp(o->tmp_path);
    if (fd < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot create output: %s", strerror(errno));
        free(o->tmp_path);
        o->tmp_path = NULL;
        gls_output_abort(o);
        return GLS_EIO;
    }
    (void)fchmod(fd, 0644);
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        close(fd);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write output: %s", strerror(errno));
        gls_output_abort(o);
        return GLS_EIO;
    }
    return GLS_OK;
}

gls_status gls_output_commit(gls_output *o, gls_diag *diag)
{
    int bad = ferror(o->fp);
    bad |= fflush(o->fp) != 0;
    bad |= fsync(fileno(o->fp)) != 0 && errno != EINVAL;
    bad |= fclose(o->fp) != 0;
    o->fp = NULL;
    if (!bad && rename(o->tmp_path, o->path) == 0) {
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
        unlink(o->tmp_path);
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
