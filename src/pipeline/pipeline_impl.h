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

/* dir/name into buf (cap bytes), or name alone for the current folder
 * (dir NULL, "" or "."); returns what names the file (buf or name). */
const char *gls__pipeline_in_dir(const char *dir, const char *name, char *buf, size_t cap);

#endif
