/* Private: images written as PNG faster than cairo writes them.
 *
 * cairo_surface_write_to_png compresses with libpng's defaults (zlib
 * level 6, the adaptive filter), which costs 25 to 75 ms for one
 * 1200 x 800 figure, most of the time a report spends on figures. The
 * same pixels written with zlib level 1 and the "up" filter take a fifth
 * of that, in files some 15 % larger; a decoder reads the same pixels
 * (tests/test_plot.c decodes both). gls__png_write_surface writes a
 * cairo RGB24 image surface so (other formats go through cairo's own
 * writer, as does every surface where glissando was built without
 * libpng), to fp; returns GLS_OK, GLS_ENOMEM or GLS_EIO. The caller opens
 * and commits the file (glissando/output.h). Built with cairo only. */
#ifndef GLS_EXTRACT_PNG_WRITE_H
#define GLS_EXTRACT_PNG_WRITE_H

#ifdef GLS_HAVE_CAIRO
#include <stdio.h>

#include <cairo.h>

#include "glissando/status.h"

gls_status gls__png_write_surface(cairo_surface_t *surf, FILE *fp);
#endif

#endif
