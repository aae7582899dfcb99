/* The reproducible-builds convention SOURCE_DATE_EPOCH
 * (https://reproducible-builds.org/specs/source-date-epoch/): when the
 * environment sets it, files that would carry the time of writing (a
 * PDF's creation date) carry that time instead, so that the same input
 * gives the same bytes. Newer cairo versions read it themselves; 1.16,
 * Debian 12's, does not. */
#ifndef GLS_COMMON_SOURCE_DATE_H
#define GLS_COMMON_SOURCE_DATE_H

#include <stddef.h>

/* Writes SOURCE_DATE_EPOCH as "YYYY-MM-DDThh:mm:ssZ" (a PDF metadata
 * date for cairo) into buf (cap >= 21) and returns buf, or returns NULL
 * when it is unset or not a whole number of seconds. */
const char *gls_source_date(char *buf, size_t cap);

#endif
