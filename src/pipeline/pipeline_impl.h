/* Private: what the stages of src/pipeline share. */
#ifndef GLS_PIPELINE_IMPL_H
#define GLS_PIPELINE_IMPL_H

#include <stddef.h>

#include "glissando/status.h"

/* GLS_OK when a stage's options have this library's size (got == want),
 * else GLS_EINVAL with diag saying so: what the options are ("measure
 * options") and the function that makes them. */
gls_status gls__pipeline_options_own(size_t got, size_t want, const char *what,
                                     const char *maker, gls_diag *diag);

#endif
