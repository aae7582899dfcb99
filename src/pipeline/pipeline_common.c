/* What the stages of src/pipeline share (see pipeline_impl.h). */
#include "pipeline/pipeline_impl.h"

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
