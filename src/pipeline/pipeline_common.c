/* What the stages of src/pipeline share (see pipeline_impl.h). */
#include "pipeline/pipeline_impl.h"

#include "glissando/pipeline.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

gls_status gls__pipeline_options_own(size_t got, size_t want, const char *what,
                                     const char *maker, gls_diag *diag)
{
    if (got == want)
        return GLS_OK;
    gls_diag_set(diag, "%s of %zu bytes, this library's have %zu: make them with %s "
                 "(a program built against another version of glissando?)",
                 what, got, want, maker);
    return GLS_EINVAL;
}

gls_pipeline_kind gls_pipeline_kind_of(const char *path)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    const char *slash = path ? strrchr(path, '/') : NULL;
    if (!dot || (slash && dot < slash))
        return GLS_PIPELINE_VIDEO;
    if (strcasecmp(dot, ".csv") == 0)
        return GLS_PIPELINE_TRAJECTORY;
    if (strcasecmp(dot, ".txt") == 0)
        return GLS_PIPELINE_CONTOURS;
    return GLS_PIPELINE_VIDEO;
}

const char *gls__pipeline_in_dir(const char *dir, const char *name, char *buf, size_t cap)
{
    if (!dir || !*dir || strcmp(dir, ".") == 0)
        return name;
    snprintf(buf, cap, "%s/%s", dir, name);
    return buf;
}

const char *gls_pipeline_kind_name(gls_pipeline_kind kind)
{
    return kind == GLS_PIPELINE_TRAJECTORY ? "trajectory"
           : kind == GLS_PIPELINE_CONTOURS ? "contours"
                                           : "video";
}
