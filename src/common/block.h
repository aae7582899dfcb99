/* Private: large working blocks (megabytes), one rule for every module.
 *
 * On this project's (virtual) machines the first touch of a small page
 * costs about 20 us, so a block of 13 MB written page by page spends
 * some 60 ms in faults; backed by 2 MiB pages and mapped at once it
 * spends a few. gls_block_alloc(bytes) returns such a block (on Linux:
 * aligned to a large page, advised to use them and mapped now; elsewhere,
 * or under GLS_BLOCK_MIN bytes, plain malloc), uninitialised, freed with
 * free() and resizable with realloc() like any other. NULL when out of
 * memory. gls_block_advise(p, n) gives the same advice for the whole
 * large pages inside [p, p + n) of a block allocated otherwise; the
 * contents are kept. Both are advice: where the system refuses, pages
 * are small, not wrong. */
#ifndef GLS_COMMON_BLOCK_H
#define GLS_COMMON_BLOCK_H

#include <stddef.h>

/* Below this a block is plain malloc (a large page would be mostly
 * waste). */
#define GLS_BLOCK_MIN ((size_t)1 << 20)

void *gls_block_alloc(size_t bytes);
void gls_block_advise(void *p, size_t n);

#endif
