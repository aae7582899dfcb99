/* The phonovibrogram's data, CSV and raster (include/glissando/pvg.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/pvg.h"

#include "common/block.h"
#include "common/numfmt.h"

gls_status gls_pvg_alloc(gls_pvg **out, size_t frames, size_t positions,
                         double fs_hz)
{
    if (!out || !frames || !positions || !(fs_hz > 0.0))
        return GLS_EINVAL;
    *out = NULL;
    if (frames > SIZE_MAX / positions / 2 / sizeof(double))
        return GLS_ERANGE;
    const size_t cells = frames * positions;
    /* 13 MB for 4000 frames of 204 positions: large pages (block.h). */
    gls_pvg *p = gls_block_alloc(sizeof *p + 2 * cells * sizeof(double));
    if (!p)
        return GLS_ENOMEM;
    p->frames = frames;
    p->positions = positions;
    p->fs_hz = fs_hz;
    p->left = (double *)(p + 1);
    p->right = p->left + cells;
    for (size_t i = 0; i < 2 * cells; i++)
        p->left[i] = NAN;
    *out = p;
    return GLS_OK;
}

void gls_pvg_free(gls_pvg *p)
{
    free(p);
}

double gls_pvg_max(const gls_pvg *p)
{
    double m = 0.0;
    const size_t cells = p ? p->frames * p->positions : 0;
    for (size_t i = 0; i < 2 * cells; i++)
        if (isfinite(p->left[i]) && p->left[i] > m)
            m = p->left[i]; /* left and right are one block */
    return m;
}

/* ",v" at buf (room for GLS_FMT_G6_CAP + 1 bytes); returns the length. */
static size_t put(char *buf, double v)
{
    buf[0] = ',';
    if (!isfinite(v)) {
        memcpy(buf + 1, "nan", 4);
        return 4;
    }
    return 1 + gls__fmt_g6(buf + 1, v);
}

gls_status gls_pvg_write_csv(const gls_pvg *p, const char *unit, FILE *fp)
{
    if (!p || !unit || !fp)
        return GLS_EINVAL;
    const size_t P = p->positions;
    fprintf(fp, "# glissando phonovibrogram (Lohscheller et al. 2007): "
                "edge distance from the glottal midline per frame and "
                "position\n# frames=%zu\n# positions=%zu\n# fs_hz=%.10g\n"
                "# unit=%s\n# position 0 = anterior end, %zu = posterior "
                "end, equally spaced\n",
            p->frames, P, p->fs_hz, unit, P - 1);
    fputs(gls_column_name(GLS_COLUMN_TIME_S), fp);
    for (int s = 0; s < 2; s++)
        for (size_t j = 0; j < P; j++)
            fprintf(fp, ",%s_%zu", s ? "right" : "left", j);
    fputc('\n', fp);
    /* A row at a time: the numbers as "%.6g" (numfmt.h), one write. */
    if (P > (SIZE_MAX - 64) / 2 / (GLS_FMT_G6_CAP + 1))
        return GLS_ERANGE;
    char *row = malloc(64 + 2 * P * (GLS_FMT_G6_CAP + 1));
    if (!row)
        return GLS_ENOMEM;
    for (size_t k = 0; k < p->frames; k++) {
        int t = snprintf(row, 64, "%.9f", (double)k / p->fs_hz);
        size_t n = t <= 0 ? 0 : (t < 64 ? (size_t)t : 63);
        for (size_t j = 0; j < P; j++)
            n += put(row + n, p->left[k * P + j]);
        for (size_t j = 0; j < P; j++)
            n += put(row + n, p->right[k * P + j]);
        row[n++] = '\n';
        if (fwrite(row, 1, n, fp) != n)
            break;
    }
    free(row);
    return ferror(fp) ? GLS_EIO : GLS_OK;
}

/* The black-red-yellow-white ramp ("hot"): closed (0) black, so the
 * closed phase stands out, as in Lohscheller's figures. */
void gls_pvg_color(double u, uint8_t rgb[3])
{
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    const double r = fmin(1.0, 3.0 * u), g = fmin(1.0, fmax(0.0, 3.0 * u - 1.0));
    const double b = fmax(0.0, 3.0 * u - 2.0);
    rgb[0] = (uint8_t)lround(255.0 * r);
    rgb[1] = (uint8_t)lround(255.0 * g);
    rgb[2] = (uint8_t)lround(255.0 * b);
}

gls_status gls_pvg_raster(const gls_pvg *p, double vmax, uint8_t *rgb)
{
    if (!p || !rgb || !(vmax > 0.0))
        return GLS_EINVAL;
    const size_t P = p->positions, W = p->frames;
    for (size_t y = 0; y < 2 * P; y++) {
        /* Upper half: left fold, anterior (row 0) to posterior; lower
         * half: the right fold mirrored, posterior to anterior. */
        const int upper = y < P;
        const size_t j = upper ? y : 2 * P - 1 - y;
        const double *d = upper ? p->left : p->right;
        for (size_t k = 0; k < W; k++) {
            uint8_t *px = rgb + 3 * (y * W + k);
            const double v = d[k * P + j];
            if (isfinite(v))
                gls_pvg_color(v / vmax, px);
            else
                px[0] = px[1] = px[2] = 128;
        }
    }
    return GLS_OK;
}
