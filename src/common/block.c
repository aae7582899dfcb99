/* Large working blocks (see block.h). */
#include "common/block.h"

#include <stdint.h>
#include <stdlib.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#define LARGE_PAGE ((size_t)2 << 20)

void gls_block_advise(void *p, size_t n)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t a = ((uintptr_t)p + LARGE_PAGE - 1) & ~(uintptr_t)(LARGE_PAGE - 1);
    const uintptr_t b = ((uintptr_t)p + n) & ~(uintptr_t)(LARGE_PAGE - 1);
    if (b <= a)
        return;
    (void)madvise((void *)a, (size_t)(b - a), MADV_HUGEPAGE);
#if defined(MADV_POPULATE_WRITE)
    (void)madvise((void *)a, (size_t)(b - a), MADV_POPULATE_WRITE);
#endif
#else
    (void)p;
    (void)n;
#endif
}

void *gls_block_alloc(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= GLS_BLOCK_MIN && bytes <= SIZE_MAX - LARGE_PAGE) {
        /* Whole large pages: the last one partly used costs less mapped
         * at once than its small pages touched one by one. */
        const size_t whole = (bytes + LARGE_PAGE - 1) & ~(LARGE_PAGE - 1);
        void *p = NULL;
        if (posix_memalign(&p, LARGE_PAGE, whole) != 0)
            return NULL;
        gls_block_advise(p, whole);
        return p;
    }
#endif
    return malloc(bytes);
}
