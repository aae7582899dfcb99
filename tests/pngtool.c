/* A helper of the command-line tests (not a test itself), on cairo's PNG
 * reader:
 *   pngtool same A.png B.png   exit 0 if both have the same size and the
 *                              same pixels, 1 if not (a line says how)
 *   pngtool sum A.png ...      prints per file its size and a 64-bit FNV-1a
 *                              hash of its pixels (0xRRGGBB each), so
 *                              that equal images give equal lines
 *   pngtool ink A.png [LEVEL [TOP]]  prints the fraction of pixels
 *                              darker than LEVEL (grey mean of RGB,
 *                              default 200) in the image's top fraction
 *                              TOP (default 1; 0.93 leaves out a report
 *                              page's footer): 0 for a blank page
 *   pngtool cols A.png RRGGBB X0 X1 Y0 Y1   prints how many pixel columns
 *                              of the box [X0, X1) x [Y0, Y1) hold a pixel
 *                              of colour RRGGBB (each channel within 24):
 *                              how far a curve of that colour runs
 *   pngtool inkbox A.png X0 X1 Y0 Y1   prints the fraction of the box's
 *                              pixels darker than 200 (grey mean) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>

static cairo_surface_t *load(const char *path)
{
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
        fprintf(stderr, "pngtool: %s: %s\n", path,
                cairo_status_to_string(cairo_surface_status(s)));
        exit(2);
    }
    return s;
}

/* Pixel (x, y) as 0xRRGGBB, whatever the format. */
static unsigned pixel(cairo_surface_t *s, int x, int y)
{
    const unsigned char *d = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const cairo_format_t f = cairo_image_surface_get_format(s);
    if (f == CAIRO_FORMAT_A8)
        return d[y * stride + x] * 0x010101u;
    unsigned v;
    memcpy(&v, d + y * stride + 4 * x, 4);
    return v & 0xFFFFFFu;
}

int main(int argc, char **argv)
{
    if (argc >= 4 && strcmp(argv[1], "same") == 0) {
        cairo_surface_t *a = load(argv[2]), *b = load(argv[3]);
        const int w = cairo_image_surface_get_width(a),
                  h = cairo_image_surface_get_height(a);
        if (w != cairo_image_surface_get_width(b) ||
            h != cairo_image_surface_get_height(b)) {
            printf("sizes differ\n");
            return 1;
        }
        cairo_surface_flush(a);
        cairo_surface_flush(b);
        size_t differ = 0;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                differ += pixel(a, x, y) != pixel(b, x, y);
        cairo_surface_destroy(a);
        cairo_surface_destroy(b);
        if (differ)
            printf("%zu of %d pixels differ\n", differ, w * h);
        return differ != 0;
    }
    if (argc >= 3 && strcmp(argv[1], "sum") == 0) {
        for (int i = 2; i < argc; i++) {
            cairo_surface_t *a = load(argv[i]);
            cairo_surface_flush(a);
            const int w = cairo_image_surface_get_width(a),
                      h = cairo_image_surface_get_height(a);
            unsigned long long hash = 1469598103934665603ull;
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++) {
                    const unsigned p = pixel(a, x, y);
                    for (int b = 0; b < 3; b++) {
                        hash ^= (p >> (8 * b)) & 255u;
                        hash *= 1099511628211ull;
                    }
                }
            printf("%dx%d-%016llx %s\n", w, h, hash, argv[i]);
            cairo_surface_destroy(a);
        }
        return 0;
    }
    if (argc >= 3 && strcmp(argv[1], "ink") == 0) {
        const double level = argc > 3 ? atof(argv[3]) : 200.0;
        const double top = argc > 4 ? atof(argv[4]) : 1.0;
        cairo_surface_t *a = load(argv[2]);
        cairo_surface_flush(a);
        const int w = cairo_image_surface_get_width(a),
                  h = (int)(top * cairo_image_surface_get_height(a));
        size_t dark = 0;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                const unsigned p = pixel(a, x, y);
                const double g = ((p >> 16 & 255u) + (p >> 8 & 255u) + (p & 255u)) / 3.0;
                dark += g < level;
            }
        printf("%.6f\n", (double)dark / ((double)w * h));
        cairo_surface_destroy(a);
        return 0;
    }
    if ((argc >= 8 && strcmp(argv[1], "cols") == 0) ||
        (argc >= 7 && strcmp(argv[1], "inkbox") == 0)) {
        const int colour = strcmp(argv[1], "cols") == 0;
        const unsigned want = colour ? (unsigned)strtoul(argv[3], NULL, 16) : 0;
        int box[4];
        for (int i = 0; i < 4; i++)
            box[i] = atoi(argv[3 + colour + i]);
        cairo_surface_t *a = load(argv[2]);
        cairo_surface_flush(a);
        const int w = cairo_image_surface_get_width(a),
                  h = cairo_image_surface_get_height(a);
        size_t cols = 0, dark = 0, all = 0;
        for (int x = box[0] > 0 ? box[0] : 0; x < box[1] && x < w; x++) {
            int hit = 0;
            for (int y = box[2] > 0 ? box[2] : 0; y < box[3] && y < h; y++) {
                const unsigned p = pixel(a, x, y);
                int near = 1;
                for (int c = 0; c < 3; c++) {
                    const int d = (int)(p >> (8 * c) & 255u) - (int)(want >> (8 * c) & 255u);
                    near &= d >= -24 && d <= 24;
                }
                hit |= near;
                dark += ((p >> 16 & 255u) + (p >> 8 & 255u) + (p & 255u)) / 3.0 < 200.0;
                all++;
            }
            cols += (size_t)hit;
        }
        if (colour)
            printf("%zu\n", cols);
        else
            printf("%.6f\n", all ? (double)dark / (double)all : 0.0);
        cairo_surface_destroy(a);
        return 0;
    }
    fprintf(stderr, "usage: pngtool same A.png B.png | pngtool ink A.png [LEVEL] | "
            "pngtool cols A.png RRGGBB X0 X1 Y0 Y1 | pngtool inkbox A.png X0 X1 Y0 Y1\n");
    return 2;
}
#else
int main(void)
{
    fprintf(stderr, "pngtool: built without cairo\n");
    return 2;
}
#endif
