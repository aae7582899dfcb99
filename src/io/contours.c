/* Glottal contours from segmented high-speed video, and the edge
 * trajectories they give (see glissando/contours.h). */
#include "glissando/contours.h"

#include "common/grow.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A row counts towards the glottal length if it is open in at least this
 * fraction of the frames of the most often open row. */
#define LENGTH_FRACTION 0.05
/* Huber's tuning constant (95 % efficiency under Gaussian residuals). */
#define HUBER_K 1.345
/* Floor on the residual scale of the midline fit (px): the centres are
 * means of integer columns, so a scale below a quarter pixel is
 * quantisation, not evidence. */
#define MIN_SCALE_PX 0.25

void gls_contours_free(gls_contours *c)
{
    if (!c)
        return;
    free(c->x_px);
    free(c);
}

/* Parses one contour line [s, s + len) into row[0..GLS_CONTOUR_ROWS);
 * returns 0, or -1 with the reason in diag. */
static int parse_line(const char *s, size_t len, int *row, gls_diag *diag)
{
    size_t count = 0;
    const char *p = s, *end = s + len;
    for (;;) {
        while (p < end && (*p == ' ' || *p == '\t'))
            p++;
        if (p == end)
            break;
        const char *tb = p;
        while (p < end && *p != ' ' && *p != '\t')
            p++;
        const size_t tl = (size_t)(p - tb);
        if (count == GLS_CONTOUR_ROWS) {
            gls_diag_set(diag, "more than %d values; each contour line holds "
                         "one edge column per image row", GLS_CONTOUR_ROWS);
            return -1;
        }
        /* The token as the message shows it: at most 20 bytes, control and
         * non-ASCII bytes as '?', so that the one error line stays text. */
        char tok[24];
        const size_t shown_n = tl > 20 ? 20 : tl;
        for (size_t i = 0; i < shown_n; i++)
            tok[i] = tb[i] >= 0x20 && tb[i] < 0x7f ? tb[i] : '?';
        tok[shown_n] = '\0';
        const int shown = (int)shown_n;
        const char *digits = tb;
        if (*tb == '-' && tl > 1) {
            gls_diag_set(diag, "value %zu '%.*s' is negative; edge columns "
                         "are >= 0 (0: not open)", count + 1, shown, tok);
            return -1;
        }
        if (*tb == '+' && tl > 1)
            digits++;
        long v = 0;
        for (const char *c = digits; c < p; c++) {
            if (*c < '0' || *c > '9') {
                gls_diag_set(diag, "value %zu '%.*s%s' is not a whole number",
                             count + 1, shown, tok, tl > 20 ? "..." : "");
                return -1;
            }
            v = 10 * v + (*c - '0');
            if (v > GLS_CONTOUR_MAX_PX) {
                gls_diag_set(diag, "value %zu '%.*s%s' is larger than any "
                             "image column (%d)", count + 1, shown, tok,
                             tl > 20 ? "..." : "", GLS_CONTOUR_MAX_PX);
                return -1;
            }
        }
        if (digits == p) {
            gls_diag_set(diag, "value %zu '%.*s' is not a whole number",
                         count + 1, shown, tok);
            return -1;
        }
        row[count++] = (int)v;
    }
    if (count != GLS_CONTOUR_ROWS) {
        gls_diag_set(diag, "%zu values; each contour line needs %d (one edge "
                     "column per image row, 0 where not open)", count,
                     GLS_CONTOUR_ROWS);
        return -1;
    }
    return 0;
}

gls_status gls_contours_read(const char *path, gls_contours **out,
                             gls_diag *diag)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot open: %s", strerror(errno));
        return GLS_EIO;
    }
    gls_contours *c = calloc(1, sizeof *c);
    char *buf = NULL;
    size_t cap = 0, lineno = 0, nlines = 0, lines_cap = 0, last_data = 0;
    int have_comment = 0;
    gls_status st = GLS_OK;
    if (!c) {
        st = GLS_ENOMEM;
        goto fail;
    }
    c->rows = GLS_CONTOUR_ROWS;
    for (;;) {
        errno = 0;
        const ssize_t got = getline(&buf, &cap, fp);
        if (got < 0) {
            if (ferror(fp)) {
                gls_diag_at(diag, path, lineno + 1, 0, NULL);
                gls_diag_set(diag, "read error: %s",
                             errno ? strerror(errno) : "unknown");
                st = GLS_EIO;
                goto fail;
            }
            break;
        }
        lineno++;
        size_t len = (size_t)got;
        if (memchr(buf, '\0', len)) {
            gls_diag_at(diag, path, lineno, 0, NULL);
            gls_diag_set(diag, "binary data (NUL byte): not a contour text "
                         "file");
            st = GLS_EFORMAT;
            goto fail;
        }
        while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
            len--;
        const char *s = buf;
        while (len > 0 && (*s == ' ' || *s == '\t')) {
            s++;
            len--;
        }
        if (len == 0)
            continue;
        if (*s == '#') {
            if (!have_comment) {
                const size_t n = len - 1 < sizeof c->comment - 1
                                     ? len - 1
                                     : sizeof c->comment - 1;
                memcpy(c->comment, s + 1, n);
                c->comment[n] = '\0';
                have_comment = 1;
            }
            continue;
        }
        int *nx = gls_grow(c->x_px, &lines_cap, nlines + 1,
                           GLS_CONTOUR_ROWS * sizeof *nx);
        if (!nx) {
            st = GLS_ENOMEM;
            goto fail;
        }
        c->x_px = nx;
        if (parse_line(s, len, c->x_px + nlines * GLS_CONTOUR_ROWS, diag)) {
            gls_diag_at(diag, path, lineno, 0, NULL);
            st = GLS_EFORMAT;
            goto fail;
        }
        nlines++;
        last_data = lineno;
    }
    if (nlines % 2) {
        gls_diag_at(diag, path, last_data, 0, NULL);
        gls_diag_set(diag, "odd number of contour lines (%zu): each frame "
                     "needs a left and a right line, and the last frame's "
                     "right line is missing", nlines);
        st = GLS_EFORMAT;
        goto fail;
    }
    c->frames = nlines / 2;
    if (c->frames < 2) {
        gls_diag_at(diag, path, lineno, 0, NULL);
        gls_diag_set(diag, "%zu frame%s of contours; a trajectory needs at "
                     "least 2", c->frames, c->frames == 1 ? "" : "s");
        st = GLS_ENODATA;
        goto fail;
    }
    free(buf);
    fclose(fp);
    *out = c;
    return GLS_OK;
fail:
    if (st == GLS_ENOMEM) {
        gls_diag_at(diag, path, lineno, 0, NULL);
        gls_diag_set(diag, "out of memory");
    }
    free(buf);
    fclose(fp);
    gls_contours_free(c);
    return st;
}

static int x_at(const gls_contours *c, size_t f, int line, size_t r)
{
    return c->x_px[(f * 2 + (size_t)line) * c->rows + r];
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Weighted least-squares line y = a + b x over the m points with w > 0.
 * With a single abscissa the line is flat through the weighted mean. */
static void wls_line(const double *x, const double *y, const double *w,
                     size_t m, double *a, double *b)
{
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (size_t i = 0; i < m; i++) {
        sw += w[i];
        sx += w[i] * x[i];
        sy += w[i] * y[i];
    }
    const double mx = sx / sw, my = sy / sw;
    double sxx = 0.0, sxy = 0.0;
    for (size_t i = 0; i < m; i++) {
        sxx += w[i] * (x[i] - mx) * (x[i] - mx);
        sxy += w[i] * (x[i] - mx) * (y[i] - my);
    }
    *b = sxx > 0.0 ? sxy / sxx : 0.0;
    *a = my - *b * mx;
}

gls_status gls_contours_geometry(const gls_contours *c,
                                 gls_contour_geometry *g, gls_diag *diag)
{
    memset(g, 0, sizeof *g);
    const size_t rows = c->rows, frames = c->frames;
    /* One block: per row the open count, the summed centre, and the fit's
     * abscissa, ordinate, prior and working weights, residuals. */
    double *work = calloc(7 * rows, sizeof *work);
    if (!work) {
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    double *cnt = work, *csum = work + rows, *fx = work + 2 * rows,
           *fy = work + 3 * rows, *fw0 = work + 4 * rows,
           *fw = work + 5 * rows, *res = work + 6 * rows;
    for (size_t f = 0; f < frames; f++) {
        for (size_t r = 0; r < rows; r++) {
            const int x0 = x_at(c, f, 0, r), x1 = x_at(c, f, 1, r);
            /* Open only where both edges are seen: one edge alone gives no
             * centre and no width. */
            if (x0 > 0 && x1 > 0) {
                cnt[r] += 1.0;
                csum[r] += 0.5 * (x0 + x1);
                g->open_cells++;
            }
        }
    }
    if (g->open_cells == 0) {
        free(work);
        gls_diag_set(diag, "the glottis is never open in the %zu frames: no "
                     "edges to measure", frames);
        return GLS_ENODATA;
    }
    double maxc = 0.0;
    for (size_t r = 0; r < rows; r++)
        maxc = fmax(maxc, cnt[r]);
    const double thr = fmax(1.0, LENGTH_FRACTION * maxc);
    size_t first = rows, last = 0;
    for (size_t r = 0; r < rows; r++) {
        if (cnt[r] >= thr) {
            if (first == rows)
                first = r;
            last = r;
        }
    }
    g->first_row = first;
    g->last_row = last;
    const size_t len = last - first + 1;
    if (len >= 3) {
        g->medial_first_row = first + len / 3;
        g->medial_last_row = first + (2 * len) / 3 - 1;
    } else {
        g->medial_first_row = first;
        g->medial_last_row = last;
    }

    /* Midline: Huber IRLS over the rows of the glottal length. */
    size_t m = 0;
    for (size_t r = first; r <= last; r++) {
        if (cnt[r] > 0.0) {
            fx[m] = (double)r;
            fy[m] = csum[r] / cnt[r];
            fw0[m] = cnt[r];
            fw[m] = cnt[r];
            m++;
        }
    }
    double a = 0.0, b = 0.0;
    wls_line(fx, fy, fw, m, &a, &b);
    for (int it = 0; it < 100; it++) {
        for (size_t i = 0; i < m; i++)
            res[i] = fabs(fy[i] - (a + b * fx[i]));
        /* Scale: 1.4826 MAD of the residuals (about the line), floored. */
        memcpy(fw, res, m * sizeof *fw);
        qsort(fw, m, sizeof *fw, cmp_double);
        const double mad = m % 2 ? fw[m / 2] : 0.5 * (fw[m / 2 - 1] + fw[m / 2]);
        const double scale = fmax(MIN_SCALE_PX, 1.4826 * mad);
        for (size_t i = 0; i < m; i++)
            fw[i] = fw0[i] *
                    (res[i] <= HUBER_K * scale ? 1.0 : HUBER_K * scale / res[i]);
        double na, nb;
        wls_line(fx, fy, fw, m, &na, &nb);
        const int done = fabs(na - a) < 1e-9 && fabs(nb - b) < 1e-12;
        a = na;
        b = nb;
        if (done)
            break;
    }
    g->midline_a_px = a;
    g->midline_b = b;
    g->cos_tilt = 1.0 / sqrt(1.0 + b * b);

    /* Which line is the image's left fold. */
    size_t left = 0, right = 0;
    for (size_t f = 0; f < frames; f++) {
        for (size_t r = 0; r < rows; r++) {
            const int x0 = x_at(c, f, 0, r), x1 = x_at(c, f, 1, r);
            if (x0 > 0 && x1 > 0) {
                const double mid = a + b * (double)r;
                left += x0 < mid;
                right += x0 > mid;
            }
        }
    }
    g->first_line_left_fraction =
        left + right ? (double)left / (double)(left + right) : 1.0;
    g->swapped = g->first_line_left_fraction < 0.5;
    free(work);
    return GLS_OK;
}

static gls_status meta_num(gls_traj *t, const char *key, const char *fmt,
                           double v)
{
    char text[64];
    snprintf(text, sizeof text, fmt, v);
    return gls_traj_meta_set(t, key, text);
}

gls_status gls_contours_to_traj(const gls_contours *c, double fps_hz,
                                double mm_per_px, gls_traj **out,
                                gls_contour_geometry *g_out, gls_diag *diag)
{
    *out = NULL;
    if (!(fps_hz > 0.0) || !isfinite(fps_hz) || !(mm_per_px > 0.0) ||
        !isfinite(mm_per_px)) {
        gls_diag_set(diag, "frame rate %g Hz and pixel size %g mm must be "
                     "finite and > 0", fps_hz, mm_per_px);
        return GLS_EINVAL;
    }
    gls_contour_geometry g;
    gls_status st = gls_contours_geometry(c, &g, diag);
    if (st != GLS_OK)
        return st;
    if (g_out)
        *g_out = g;
    gls_traj *t = NULL;
    st = gls_traj_alloc(&t, c->frames, fps_hz, 1, 1);
    if (st != GLS_OK) {
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    const int lline = g.swapped ? 1 : 0;
    const double nrows = (double)(g.medial_last_row - g.medial_first_row + 1);
    /* px of horizontal offset -> m perpendicular to the midline. */
    const double m_per_px = mm_per_px * 1e-3 * g.cos_tilt;
    for (size_t f = 0; f < c->frames; f++) {
        double sl = 0.0, sr = 0.0;
        for (size_t r = g.medial_first_row; r <= g.medial_last_row; r++) {
            const int xl = x_at(c, f, lline, r), xr = x_at(c, f, 1 - lline, r);
            if (xl > 0 && xr > 0) {
                const double mid = g.midline_a_px + g.midline_b * (double)r;
                /* An edge past the midline still means the folds touch. */
                sl += fmax(0.0, mid - xl);
                sr += fmax(0.0, xr - mid);
            }
        }
        t->side_m[0][f] = sl / nrows * m_per_px;
        t->side_m[1][f] = sr / nrows * m_per_px;
    }
    char rows_text[64];
    st = meta_num(t, "mm_per_px", "%.6g", mm_per_px);
    if (st == GLS_OK)
        st = meta_num(t, "frames", "%.0f", (double)c->frames);
    if (st == GLS_OK)
        st = meta_num(t, "midline_a_px", "%.4f", g.midline_a_px);
    if (st == GLS_OK)
        st = meta_num(t, "midline_b_px_per_row", "%.6f", g.midline_b);
    if (st == GLS_OK)
        st = meta_num(t, "midline_tilt_deg", "%.3f",
                      atan(g.midline_b) * 180.0 / M_PI);
    if (st == GLS_OK) {
        snprintf(rows_text, sizeof rows_text, "%zu-%zu", g.first_row,
                 g.last_row);
        st = gls_traj_meta_set(t, "glottis_rows", rows_text);
    }
    if (st == GLS_OK) {
        snprintf(rows_text, sizeof rows_text, "%zu-%zu", g.medial_first_row,
                 g.medial_last_row);
        st = gls_traj_meta_set(t, "medial_rows", rows_text);
    }
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "left_side",
                               g.swapped ? "image_left_smaller_x_second_line"
                                         : "image_left_smaller_x_first_line");
    if (st != GLS_OK) {
        gls_traj_free(t);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    *out = t;
    return GLS_OK;
}
