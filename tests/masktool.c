/* A helper of the command-line tests (not a test itself): makes bad or
 * altered masks from good ones, through the library's reader and mask
 * writer (FFV1 .mkv or a PNG pattern, by the output's name):
 *   masktool empty IN OUT        every frame black
 *   masktool disc IN OUT R X Y   a disc of radius R px at (X, Y) added to
 *                                every frame (a second blob)
 *   masktool shift IN OUT DX DY  the masks moved by (DX, DY) px
 *   masktool crop IN OUT W H     the top-left W x H px (another size)
 *   masktool half IN OUT         every other pixel and row (half the size)
 *   masktool drop IN OUT N       the first N frames left out
 *   masktool copy IN OUT         as they are (the pixels only)
 *   masktool invert IN OUT       black for white
 *   masktool unstack IN OUT N    one tall image of N frames stacked top to
 *                                bottom (video-ref's NAME.mask.png) as N
 *                                frames
 * Exit 0, or 1 with a line on stderr. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/video.h"

static int fail(const char *what, const gls_diag *d)
{
    fprintf(stderr, "masktool: %s: %s\n", what, d ? d->message : "bad use");
    return 1;
}

/* A new clip of n frames w x h, or NULL. */
static gls_clip *clip_new(size_t w, size_t h, size_t n)
{
    gls_clip *c = NULL;
    return gls_clip_alloc(&c, w, h, n) == GLS_OK ? c : NULL;
}

static gls_clip *transform(const char *kind, const gls_clip *in, char **arg,
                           int nargs)
{
    const size_t w = in->width, h = in->height, n = in->n;
    const double a0 = nargs > 0 ? atof(arg[0]) : 0.0;
    const double a1 = nargs > 1 ? atof(arg[1]) : 0.0;
    const double a2 = nargs > 2 ? atof(arg[2]) : 0.0;
    gls_clip *out = NULL;
    if (!strcmp(kind, "crop")) {
        out = clip_new((size_t)a0, (size_t)a1, n);
        for (size_t k = 0; out && k < n; k++)
            for (size_t y = 0; y < out->height && y < h; y++)
                memcpy(gls_clip_frame(out, k) + y * out->width,
                       gls_clip_frame(in, k) + y * w,
                       out->width < w ? out->width : w);
        return out;
    }
    if (!strcmp(kind, "half")) {
        out = clip_new(w / 2, h / 2, n);
        for (size_t k = 0; out && k < n; k++)
            for (size_t y = 0; y < h / 2; y++)
                for (size_t x = 0; x < w / 2; x++)
                    gls_clip_frame(out, k)[y * (w / 2) + x] =
                        gls_clip_frame(in, k)[2 * y * w + 2 * x];
        return out;
    }
    if (!strcmp(kind, "unstack")) {
        const size_t parts = (size_t)a0;
        if (parts == 0 || n != 1 || h % parts)
            return NULL;
        out = clip_new(w, h / parts, parts);
        if (out)
            memcpy(out->data, in->data, w * h);
        return out;
    }
    if (!strcmp(kind, "drop")) {
        const size_t d = (size_t)a0;
        if (d >= n)
            return NULL;
        out = clip_new(w, h, n - d);
        if (out)
            memcpy(out->data, gls_clip_frame(in, d), (n - d) * w * h);
        return out;
    }
    out = clip_new(w, h, n);
    if (!out)
        return NULL;
    if (!strcmp(kind, "empty"))
        return out;
    memcpy(out->data, in->data, n * w * h);
    if (!strcmp(kind, "copy"))
        return out;
    if (!strcmp(kind, "invert")) {
        for (size_t i = 0; i < n * w * h; i++)
            out->data[i] = (uint8_t)(255 - out->data[i]);
        return out;
    }
    for (size_t k = 0; k < n; k++) {
        uint8_t *f = gls_clip_frame(out, k);
        const uint8_t *s = gls_clip_frame(in, k);
        for (size_t y = 0; y < h; y++)
            for (size_t x = 0; x < w; x++) {
                const double dx = (double)x, dy = (double)y;
                if (!strcmp(kind, "disc")) {
                    if ((dx - a1) * (dx - a1) + (dy - a2) * (dy - a2) <= a0 * a0)
                        f[y * w + x] = 255;
                } else if (!strcmp(kind, "shift")) {
                    const long sx = (long)x - (long)a0, sy = (long)y - (long)a1;
                    f[y * w + x] = sx >= 0 && sy >= 0 && sx < (long)w &&
                                           sy < (long)h
                                       ? s[(size_t)sy * w + (size_t)sx]
                                       : 0;
                } else {
                    gls_clip_free(out);
                    return NULL;
                }
            }
    }
    return out;
}

int main(int argc, char **argv)
{
    if (argc < 4)
        return fail("usage: masktool KIND IN OUT [ARGS]", NULL);
    gls_diag d;
    gls_diag_clear(&d);
    gls_clip *in = NULL;
    if (gls_video_read(argv[2], NULL, &in, &d) != GLS_OK)
        return fail(argv[2], &d);
    gls_clip *out = transform(argv[1], in, argv + 4, argc - 4);
    gls_clip_free(in);
    if (!out)
        return fail(argv[1], NULL);
    const gls_status st = gls_video_write_mask(argv[3], out, 4000.0, NULL, &d);
    gls_clip_free(out);
    return st == GLS_OK ? 0 : fail(argv[3], &d);
}
