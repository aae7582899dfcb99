/* What the stages of src/pipeline share (see pipeline_impl.h). */
#include "pipeline/pipeline_impl.h"

#include "glissando/pipeline.h"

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

const char *gls_pipeline_kind_name(gls_pipeline_kind kind)
{
    return kind == GLS_PIPELINE_TRAJECTORY ? "trajectory"
           : kind == GLS_PIPELINE_CONTOURS ? "contours"
                                           : "video";
}
