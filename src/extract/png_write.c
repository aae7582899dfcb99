/* Images written as PNG (see png_write.h). */
#include "extract/png_write.h"

#ifdef GLS_HAVE_CAIRO
#include <stdint.h>
#include <stdlib.h>

#ifdef GLS_HAVE_LIBPNG
#include <png.h>
#include <zlib.h>
#endif

static cairo_status_t write_stream(void *closure, const unsigned char *data,
                                   unsigned int length)
{
    FILE *fp = closure;
    return fwrite(data, 1, length, fp) == length ? CAIRO_STATUS_SUCCESS
                                                 : CAIRO_STATUS_WRITE_ERROR;
}

static gls_status with_cairo(cairo_surface_t *surf, FILE *fp)
{
    const cairo_status_t cs = cairo_surface_write_to_png_stream(surf, write_stream, fp);
    if (cs == CAIRO_STATUS_SUCCESS)
        return GLS_OK;
    return cs == CAIRO_STATUS_NO_MEMORY ? GLS_ENOMEM : GLS_EIO;
}

#ifdef GLS_HAVE_LIBPNG
typedef struct {
    FILE *fp;
    int failed;
} sink;

static void sink_write(png_structp png, png_bytep data, size_t length)
{
    sink *s = png_get_io_ptr(png);
    if (!s->failed && fwrite(data, 1, length, s->fp) != length)
        s->failed = 1;
}

static void sink_flush(png_structp png)
{
    (void)png;
}

/* The library never prints: libpng's messages are dropped, its errors
 * end the image (GLS_EIO). */
static void png_fail(png_structp png, png_const_charp msg)
{
    (void)msg;
    png_longjmp(png, 1);
}

static void png_note(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* libpng reports errors by longjmp; nothing of this frame's own is
 * changed between setjmp and the jump but through the pointers, which
 * are set before it. */
static int encode(png_structp png, png_infop info, const unsigned char *data,
                  int stride, int w, int h, unsigned char *row)
{
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    /* Level 1 with the "up" filter: figures are mostly runs of one
     * colour, and rows repeat the row above. */
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        /* RGB24: one native-endian 32-bit word a pixel, x R G B. */
        const uint32_t *src = (const uint32_t *)(const void *)(data + (size_t)y * (size_t)stride);
        for (int x = 0; x < w; x++) {
            const uint32_t v = src[x];
            row[3 * x] = (unsigned char)(v >> 16);
            row[3 * x + 1] = (unsigned char)(v >> 8);
            row[3 * x + 2] = (unsigned char)v;
        }
        png_write_row(png, row);
    }
    png_write_end(png, info);
    return 0;
}
#endif

gls_status gls__png_write_surface(cairo_surface_t *surf, FILE *fp)
{
    if (!surf || !fp)
        return GLS_EINVAL;
#ifndef GLS_HAVE_LIBPNG
    return with_cairo(surf, fp);
#else
    if (cairo_surface_get_type(surf) != CAIRO_SURFACE_TYPE_IMAGE ||
        cairo_image_surface_get_format(surf) != CAIRO_FORMAT_RGB24)
        return with_cairo(surf, fp);
    cairo_surface_flush(surf);
    const unsigned char *data = cairo_image_surface_get_data(surf);
    const int w = cairo_image_surface_get_width(surf),
              h = cairo_image_surface_get_height(surf),
              stride = cairo_image_surface_get_stride(surf);
    if (!data || w <= 0 || h <= 0)
        return with_cairo(surf, fp);
    unsigned char *row = malloc(3 * (size_t)w);
    png_structp png = row ? png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL,
                                                    png_fail, png_note)
                          : NULL;
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        free(row);
        return GLS_ENOMEM;
    }
    sink s = {fp, 0};
    png_set_write_fn(png, &s, sink_write, sink_flush);
    const int rc = encode(png, info, data, stride, w, h, row);
    png_destroy_write_struct(&png, &info);
    free(row);
    return rc == 0 && !s.failed ? GLS_OK : GLS_EIO;
#endif
}
#endif
