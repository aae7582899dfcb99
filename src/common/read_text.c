/* A whole file read into memory (see read_text.h). */
#define _POSIX_C_SOURCE 200809L
#include "common/read_text.h"

#include <stdio.h>

char *gls__read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    if (mem) {
        char buf[8192];
        size_t got;
        while ((got = fread(buf, 1, sizeof buf, fp)) > 0)
            fwrite(buf, 1, got, mem);
        fclose(mem);
    }
    fclose(fp);
    return text;
}
