/* Growing arrays (see grow.h). */
#include "common/grow.h"

#include <stdint.h>
#include <stdlib.h>

void *gls_grow(void *p, size_t *cap, size_t need, size_t elem)
{
    if (!cap || elem == 0)
        return NULL;
    if (p && need <= *cap)
        return p;
    size_t nc = *cap > SIZE_MAX / 2 ? SIZE_MAX : 2 * *cap;
    if (nc < need)
        nc = need;
    if (nc < 8)
        nc = 8;
    if (nc > SIZE_MAX / elem)
        return NULL;
    void *q = realloc(p, nc * elem);
    if (!q)
        return NULL;
    *cap = nc;
    return q;
}
