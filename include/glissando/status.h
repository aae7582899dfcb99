/* glissando — status codes and diagnostics shared by every module.
 *
 * Every library function that can fail returns a gls_status: zero is
 * success, negative values are errors. The library never prints; where a
 * caller wants to know where bad data sits (file, line, column), it passes
 * a gls_diag that the failing function fills in. */
#ifndef GLISSANDO_STATUS_H
#define GLISSANDO_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One list builds both the enum and the message table (gls_strerror). */
#define GLS_STATUS_LIST(X)                                                   \
    X(GLS_OK, 0, "success")                                                  \
    X(GLS_EINVAL, -1, "invalid argument")                                    \
    X(GLS_ENOMEM, -2, "out of memory")                                       \
    X(GLS_ERANGE, -3, "value out of range")                                  \
    X(GLS_EIO, -4, "input/output error")                                     \
    X(GLS_EFORMAT, -5, "malformed data")                                     \
    X(GLS_EDIVERGE, -6, "simulation diverged (non-finite state)")            \
    X(GLS_ENOCONV, -7, "iteration did not converge")                         \
    X(GLS_ENODATA, -8, "not enough data")                                    \
    X(GLS_EUNSUPPORTED, -9, "not supported by this build")

typedef enum {
#define GLS_STATUS_ENUM(name, value, text) name = value,
    GLS_STATUS_LIST(GLS_STATUS_ENUM)
#undef GLS_STATUS_ENUM
} gls_status;

/* Returns a static, human-readable description of status; never NULL. */
const char *gls_strerror(gls_status status);

/* Where and what, for errors in data. Fields that do not apply are zero
 * (line, column) or empty strings. Owned by the caller. */
typedef struct {
    char file[512];     /* file name as given, or "" */
    size_t line;        /* 1-based line number, 0 if not applicable */
    size_t column;      /* 1-based column number, 0 if not applicable */
    char column_name[64]; /* header name of the column, or "" */
    char message[512];  /* what is wrong and, where possible, how to fix it */
} gls_diag;

/* Clears diag (which may be NULL). */
void gls_diag_clear(gls_diag *diag);

/* Records where bad data sit: file (NULL: ""), 1-based line and column (0:
 * not applicable) and the column's header name (NULL: ""); the message is
 * left alone. diag may be NULL. */
void gls_diag_at(gls_diag *diag, const char *file, size_t line, size_t column,
                 const char *column_name);

/* Fills diag->message from a printf-style format; diag may be NULL. */
void gls_diag_set(gls_diag *diag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#ifdef __cplusplus
}
#endif

#endif
