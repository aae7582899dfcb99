/* Clips in memory and FFmpeg's messages (see glissando/video.h); reading
 * is in video_read.c, writing in video_write.c. */
#include "glissando/video.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libavutil/error.h>
#include <libavutil/log.h>

#include "common/block.h"
#include "extract/video_ff.h"

/* ---- FFmpeg's messages ---------------------------------------------------
 * The last error-level message, per thread, for diagnostics. Only the
 * callback that gls_video_log_capture installs writes it. */
static _Thread_local char ff_last_message[256];

static void ff_log_capture(void *avcl, int level, const char *fmt,
                           va_list ap)
{
    (void)avcl;
    if (level > AV_LOG_ERROR)
        return;
    vsnprintf(ff_last_message, sizeof ff_last_message, fmt, ap);
    for (char *c = ff_last_message; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    size_t n = strlen(ff_last_message);
    while (n > 0 && ff_last_message[n - 1] == ' ')
        ff_last_message[--n] = '\0';
}

void gls_video_log_capture(void)
{
    av_log_set_callback(ff_log_capture);
}

void gls_ff_forget(void)
{
    ff_last_message[0] = '\0';
}

const char *gls_ff_local(const char *path, char *buf, size_t n)
{
    if (!strchr(path, ':') || strncmp(path, "file:", 5) == 0)
        return path;
    snprintf(buf, n, "file:%s", path);
    return buf;
}

const char *gls_ff_err(int err, char *buf, size_t n)
{
    char e[64];
    if (av_strerror(err, e, sizeof e) < 0)
        snprintf(e, sizeof e, "FFmpeg error %d", err);
    if (ff_last_message[0])
        snprintf(buf, n, "%s; FFmpeg says: %.120s", e, ff_last_message);
    else
        snprintf(buf, n, "%s", e);
    return buf;
}

/* ---- memory --------------------------------------------------------------
 * A clip of 4000 frames of 256 x 256 is 262 MB, written once and read
 * many times. On this project's (virtual) machines a first touch of a
 * small page costs about 20 us, and a TLB miss is dear too: copying into
 * fresh 4 KiB pages ran at 190 MB/s, into 2 MiB pages, mapped at once, at
 * over 8 GB/s. So blocks of frames ask for large pages (common/block.h). */
gls_status gls_clip_alloc(gls_clip **out, size_t width, size_t height,
                          size_t n)
{
    *out = NULL;
    if (width == 0 || height == 0 || n == 0 || width > SIZE_MAX / height ||
        width * height > SIZE_MAX / n)
        return GLS_ERANGE;
    gls_clip *c = calloc(1, sizeof *c);
    if (!c)
        return GLS_ENOMEM;
    c->data = calloc(n, width * height);
    if (!c->data) {
        free(c);
        return GLS_ENOMEM;
    }
    gls_block_advise(c->data, n * width * height);
    c->width = width;
    c->height = height;
    c->n = n;
    *out = c;
    return GLS_OK;
}

void gls_clip_free(gls_clip *c)
{
    if (!c)
        return;
    free(c->data);
    free(c);
}
