/* Private: growing arrays, one rule for every module.
 *
 * gls_grow(p, &cap, need, elem) returns a block of at least need elements
 * of elem bytes that holds p's first *cap elements: p itself when it is
 * large enough, else p reallocated to the larger of need and twice *cap
 * (so n appends cost O(n) copies). On success *cap is the new capacity;
 * on failure (out of memory, or need * elem overflowing size_t) it returns
 * NULL and leaves p and *cap untouched, so the caller still owns p. */
#ifndef GLS_COMMON_GROW_H
#define GLS_COMMON_GROW_H

#include <stddef.h>

void *gls_grow(void *p, size_t *cap, size_t need, size_t elem);

#endif
