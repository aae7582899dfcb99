/* The figure engine's layout (see glissando/plot.h): where each frame
 * sits, its axis ranges and ticks, computed apart from drawing so that
 * gls_figure_map can tell tests where a value lands without rendering. */
#include "figure_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef GLS_HAVE_CAIRO
void gls_fig_set_font(cairo_t *cr, double size, int bold)
{
    cairo_select_font_face(cr, FONT_FAMILY, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD
                                : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

/* Unhinted metrics, so text is as wide on every surface. */
void gls_fig_set_font_options(cairo_t *cr)
{
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
}
#endif


double gls_fig_text_width(measurer *m, const char *s, double size, int bold)
{
    if (!s || !s[0])
        return 0.0;
#ifdef GLS_HAVE_CAIRO
    if (m->cr) {
        cairo_text_extents_t e;
        gls_fig_set_font(m->cr, size, bold);
        cairo_text_extents(m->cr, s, &e);
        return e.x_advance;
    }
#else
    (void)m;
    (void)bold;
#endif
    return 0.58 * size * (double)strlen(s);
}

/* Width of s[0..n) (a copy, so that s stays const). */
static double span_width(measurer *m, const char *s, size_t n, double size, char *tmp)
{
    memcpy(tmp, s, n);
    tmp[n] = '\0';
    return gls_fig_text_width(m, tmp, size, 0);
}

size_t gls_fig_wrap(measurer *m, const char *s, double size, double width,
                    size_t *start, size_t *len, size_t max)
{
    const size_t n = s ? strlen(s) : 0;
    if (n == 0 || max == 0)
        return 0;
    char *tmp = malloc(n + 1);
    if (!tmp || gls_fig_text_width(m, s, size, 0) <= width) {
        free(tmp);
        start[0] = 0;
        len[0] = n;
        return 1;
    }
    size_t lines = 0, b = 0;
    while (b < n && lines + 1 < max) {
        /* The longest run of whole words from b that fits (at least one). */
        size_t fit = 0;
        for (size_t e = b; e <= n; e++) {
            if (e < n && s[e] != ' ')
                continue;
            if (fit && span_width(m, s + b, e - b, size, tmp) > width)
                break;
            fit = e - b;
            if (e == n)
                break;
        }
        start[lines] = b;
        len[lines] = fit;
        lines++;
        b += fit;
        while (b < n && s[b] == ' ')
            b++;
    }
    if (b < n) {
        start[lines] = b;
        len[lines] = n - b;
        lines++;
    }
    free(tmp);
    return lines;
}

/* A "nice" step near span/target: 1, 2, 2.5 or 5 times a power of ten. */
static double nice_step(double span, double target)
{
    if (!(span > 0.0) || !(target > 0.0))
        return 1.0;
    const double raw = span / target;
    const double p10 = pow(10.0, floor(log10(raw)));
    const double r = raw / p10;
    double m;
    if (r < 1.5)
        m = 1.0;
    else if (r < 2.25)
        m = 2.0;
    else if (r < 3.5)
        m = 2.5;
    else if (r < 7.5)
        m = 5.0;
    else
        m = 10.0;
    return m * p10;
}

/* Data extent of panel p: x over all finite points (or the fixed range,
 * or the shared range xs if not NULL); y per axis over the points inside
 * the x range, and the hlines. */
static void data_extent(const panel *p, const double *xs, double xr[2],
                        double yr[2][2], int have_y[2])
{
    xr[0] = INFINITY;
    xr[1] = -INFINITY;
    if (xs && xs[0] <= xs[1]) {
        xr[0] = xs[0];
        xr[1] = xs[1];
    } else if (p->fixed_x) {
        xr[0] = p->xr[0];
        xr[1] = p->xr[1];
    } else {
        for (size_t k = 0; k < p->ns; k++) {
            const series *s = &p->s[k];
            for (size_t j = 0; j < s->n; j++) {
                if (isfinite(s->x[j]) && isfinite(s->y[j])) {
                    xr[0] = fmin(xr[0], s->x[j]);
                    xr[1] = fmax(xr[1], s->x[j]);
                }
            }
        }
    }
    for (int a = 0; a < 2; a++) {
        yr[a][0] = INFINITY;
        yr[a][1] = -INFINITY;
        have_y[a] = 0;
    }
    for (size_t k = 0; k < p->ns; k++) {
        const series *s = &p->s[k];
        const int a = s->st.y2 ? 1 : 0;
        for (size_t j = 0; j < s->n; j++) {
            if (isfinite(s->x[j]) && isfinite(s->y[j]) && s->x[j] >= xr[0] &&
                s->x[j] <= xr[1]) {
                yr[a][0] = fmin(yr[a][0], s->y[j]);
                yr[a][1] = fmax(yr[a][1], s->y[j]);
                have_y[a] = 1;
            }
        }
    }
    for (size_t k = 0; k < p->nh; k++) {
        const int a = p->h[k].st.y2 ? 1 : 0;
        yr[a][0] = fmin(yr[a][0], p->h[k].y);
        yr[a][1] = fmax(yr[a][1], p->h[k].y);
        have_y[a] = 1;
    }
}

double gls_fig_legend_width(measurer *m, const gls_figure *f, const panel *p)
{
    (void)f;
    double w = 0.0;
    for (size_t k = 0; k < p->nleg; k++) {
        const char *label = p->leg[k].kind == 0   ? p->s[p->leg[k].idx].label
                            : p->leg[k].kind == 1 ? p->h[p->leg[k].idx].label
                                                  : p->sp[p->leg[k].idx].label;
        w += (k ? LEGEND_GAP : 0.0) + LEGEND_SAMPLE + 7.0 +
             gls_fig_text_width(m, label, FS_LEGEND, 0);
    }
    return w;
}

static int same_label(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

gls_status gls_fig_layout(const gls_figure *f, layout *L)
{
    memset(L, 0, sizeof *L);
    L->width = GLS_PLOT_WIDTH_PX;
    L->height = GLS_PLOT_HEIGHT_PX;
    measurer m;
    memset(&m, 0, sizeof m);
#ifdef GLS_HAVE_CAIRO
    cairo_surface_t *scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 4, 4);
    m.cr = cairo_create(scratch);
    gls_fig_set_font_options(m.cr);
#endif
    int any_y2 = 0;
    for (size_t i = 0; i < f->npanels; i++)
        any_y2 |= f->p[i].y2label != NULL;
    const double left = GLS_PLOT_FRAME_LEFT_PX;
    const double right = L->width - (any_y2 ? GLS_PLOT_FRAME_RIGHT_Y2_PX
                                            : GLS_PLOT_FRAME_RIGHT_PX);
    const double fw = right - left;

    /* Fixed heights first, then the frames share what is left. */
    L->caption_n = f->caption ? gls_fig_wrap(&m, f->caption, FS_CAPTION, fw,
                                             L->caption_start, L->caption_len,
                                             CAPTION_MAX_LINES)
                              : 0;
    double fixed = (f->title ? TOP_WITH_TITLE : TOP_NO_TITLE) + BOTTOM_MARGIN +
                   (L->caption_n ? CAPTION_LINE + CAPTION_LEAD * (double)(L->caption_n - 1)
                                 : 0.0) +
                   PANEL_GAP * (double)(f->npanels - 1);
    for (size_t i = 0; i < f->npanels; i++) {
        const panel *p = &f->p[i];
        frame_layout *fr = &L->fr[i];
        const double tw = gls_fig_text_width(&m, p->title, FS_PANEL, 1);
        const double lw = gls_fig_legend_width(&m, f, p);
        fr->legend_below_title = tw > 0.0 && lw > 0.0 && tw + 30.0 + lw > fw;
        fr->draw_xlabel = p->xlabel &&
                          (i + 1 == f->npanels ||
                           !same_label(p->xlabel, f->p[i + 1].xlabel));
        fixed += HEADER_LINE * (fr->legend_below_title ? 2.0 : 1.0) +
                 BELOW_TICKS + (fr->draw_xlabel ? BELOW_XLABEL : 0.0);
    }
#ifdef GLS_HAVE_CAIRO
    cairo_destroy(m.cr);
    cairo_surface_destroy(scratch);
#endif
    const double fh = floor((L->height - fixed) / (double)f->npanels);
    if (fh < 60.0)
        return GLS_EINVAL;
    /* The union of the x extents of the panels that share x. */
    double shared[2] = {INFINITY, -INFINITY};
    if (f->share_x) {
        for (size_t i = 0; i < f->npanels; i++) {
            if (f->p[i].fixed_x)
                continue;
            double xr[2], yr[2][2];
            int have_y[2];
            data_extent(&f->p[i], NULL, xr, yr, have_y);
            shared[0] = fmin(shared[0], xr[0]);
            shared[1] = fmax(shared[1], xr[1]);
        }
    }
    double y = f->title ? TOP_WITH_TITLE : TOP_NO_TITLE;
    for (size_t i = 0; i < f->npanels; i++) {
        const panel *p = &f->p[i];
        frame_layout *fr = &L->fr[i];
        fr->header_top = y;
        y += HEADER_LINE * (fr->legend_below_title ? 2.0 : 1.0);
        fr->left = left;
        fr->top = y;
        fr->w = fw;
        fr->h = fh;
        fr->has_y2 = p->y2label != NULL;
        y += fh + BELOW_TICKS + (fr->draw_xlabel ? BELOW_XLABEL : 0.0) +
             PANEL_GAP;

        double xr[2], yr[2][2];
        int have_y[2];
        data_extent(p, f->share_x && !p->fixed_x ? shared : NULL, xr, yr,
                    have_y);
        if (!(xr[0] <= xr[1]) || (!have_y[0] && !have_y[1]))
            return GLS_ENODATA;
        if (xr[0] == xr[1]) {
            const double d = xr[0] != 0.0 ? 0.5 * fabs(xr[0]) : 1.0;
            xr[0] -= d;
            xr[1] += d;
        }
        fr->xr[0] = xr[0];
        fr->xr[1] = xr[1];
        fr->xstep = nice_step(xr[1] - xr[0], fmax(3.0, fw / 110.0));
        for (int a = 0; a < 2; a++) {
            const double target = fmax(3.0, fmin(8.0, fh / 42.0));
            if (p->fixed_y[a]) {
                fr->yr[a][0] = p->yr[a][0];
                fr->yr[a][1] = p->yr[a][1];
                fr->ystep[a] = nice_step(p->yr[a][1] - p->yr[a][0], target);
                continue;
            }
            double lo = have_y[a] ? yr[a][0] : 0.0;
            double hi = have_y[a] ? yr[a][1] : 1.0;
            if (hi - lo <= 1e-12 * fmax(fabs(lo), fabs(hi))) {
                const double d = lo != 0.0 ? 0.05 * fabs(lo) : 1.0;
                lo -= d;
                hi += d;
            }
            /* 3 % air around the data (so a closed glottis, distance 0,
             * shows above the frame line); then each end moves out to
             * the next tick if that costs less than 8 % of the span
             * and does not cross zero. */
            const double pad = 0.03 * (hi - lo);
            const double lo_p = lo - pad;
            const double hi_p = hi + pad;
            const double step = nice_step(hi_p - lo_p, target);
            const double span = hi_p - lo_p;
            const double lo_t = floor(lo_p / step + 1e-9) * step;
            const double hi_t = ceil(hi_p / step - 1e-9) * step;
            fr->ystep[a] = step;
            /* Never snap across zero: no negative tick for a distance. */
            const int lo_snap = lo_p - lo_t < 0.08 * span && !(lo >= 0.0 && lo_t < 0.0);
            const int hi_snap = hi_t - hi_p < 0.08 * span && !(hi <= 0.0 && hi_t > 0.0);
            fr->yr[a][0] = lo_snap ? lo_t : lo_p;
            fr->yr[a][1] = hi_snap ? hi_t : hi_p;
        }
    }
    return GLS_OK;
}

gls_status gls_figure_map(const gls_figure *f, size_t i, int y2, double x,
                          double y, double *px, double *py)
{
    if (!f || i >= f->npanels || !px || !py || (y2 && !f->p[i].y2label))
        return GLS_EINVAL;
    layout L;
    const gls_status st = gls_fig_layout(f, &L);
    if (st != GLS_OK)
        return st;
    gls_fig_map_point(&L.fr[i], y2 ? 1 : 0, x, y, px, py);
    return GLS_OK;
}

gls_status gls_figure_frame(const gls_figure *f, size_t i, double *left,
                            double *top, double *width, double *height,
                            double xr[2], double yr[2], double y2r[2])
{
    if (!f || i >= f->npanels)
        return GLS_EINVAL;
    layout L;
    const gls_status st = gls_fig_layout(f, &L);
    if (st != GLS_OK)
        return st;
    const frame_layout *fr = &L.fr[i];
    if (left)
        *left = fr->left;
    if (top)
        *top = fr->top;
    if (width)
        *width = fr->w;
    if (height)
        *height = fr->h;
    if (xr) {
        xr[0] = fr->xr[0];
        xr[1] = fr->xr[1];
    }
    if (yr) {
        yr[0] = fr->yr[0][0];
        yr[1] = fr->yr[0][1];
    }
    if (y2r) {
        y2r[0] = fr->yr[1][0];
        y2r[1] = fr->yr[1][1];
    }
    return GLS_OK;
}
