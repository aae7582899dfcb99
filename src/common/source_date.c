/* SOURCE_DATE_EPOCH (see source_date.h). */
#define _POSIX_C_SOURCE 200809L
#include "common/source_date.h"

#include <errno.h>
#include <stdlib.h>
#include <time.h>

const char *gls_source_date(char *buf, size_t cap)
{
    const char *s = getenv("SOURCE_DATE_EPOCH");
    if (!s || !*s || cap < 21)
        return NULL;
    char *end;
    errno = 0;
    const long long v = strtoll(s, &end, 10);
    if (*end || errno || v < 0)
        return NULL;
    const time_t t = (time_t)v;
    struct tm tm;
    if (!gmtime_r(&t, &tm) || strftime(buf, cap, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
        return NULL;
    return buf;
}
