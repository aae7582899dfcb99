/* Figures with cairo (see glissando/plot.h).
 *
 * One drawing routine serves PNG, SVG and PDF surfaces. The layout
 * (where each frame sits, the axis ranges and ticks) is computed apart
 * from drawing, so gls_figure_map can tell tests where a value lands
 * without rendering. */
#include "glissando/plot.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "glissando/invert.h"
#include "glissando/output.h"
#include "glissando/signal.h"
#include "glissando/model.h"

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>
#if CAIRO_HAS_SVG_SURFACE
#include <cairo-svg.h>
#endif
#if CAIRO_HAS_PDF_SURFACE
#include <cairo-pdf.h>
#endif
#endif

/* ---- Look --------------------------------------------------------- */

#define FONT_FAMILY "DejaVu Sans"
#define FS_TITLE 20.0      /* figure title, bold */
#define FS_PANEL 16.0      /* panel title, bold */
#define FS_LABEL 16.0      /* axis labels */
#define FS_TICK 15.0       /* tick labels */
#define FS_LEGEND 15.0     /* legend entries */

#define TOP_WITH_TITLE 54.0  /* figure title band */
#define TOP_NO_TITLE 14.0
#define BOTTOM_MARGIN 12.0
#define HEADER_LINE 28.0     /* one line of panel title / legend */
#define BELOW_TICKS 28.0     /* x tick labels under a frame */
#define BELOW_XLABEL 26.0    /* x axis label under the tick labels */
#define PANEL_GAP 12.0
#define TICK_LEN 6.0
#define LEGEND_SAMPLE 30.0   /* line sample in a legend entry */
#define LEGEND_GAP 22.0      /* between legend entries */

/* Okabe-Ito colours (distinguishable with colour-vision deficiencies). */
#define C_BLACK 0x000000u
#define C_BLUE 0x0072B2u
#define C_VERMILLION 0xD55E00u
#define C_GREEN 0x009E73u
#define C_ORANGE 0xE69F00u
#define C_FRAME 0x3A3A3Au
#define C_GRID 0xE4E4E4u
#define C_TEXT 0x1A1A1Au

/* ---- The figure ----------------------------------------------------- */

typedef struct {
    double *x, *y;
    size_t n;
    char *label;
    gls_style st;
} series;

typedef struct {
    double y;
    char *label;
    gls_style st;
} hline;

typedef struct {
    double x0, x1;
    unsigned rgb;
    double alpha;
    char *label;
} xspan;

typedef struct {
    char *title, *xlabel, *ylabel, *y2label;
    unsigned axis_rgb[2];
    int axis_colored[2];
    int fixed_x, fixed_y[2];
    double xr[2], yr[2][2];
    series *s;
    size_t ns;
    hline *h;
    size_t nh;
    xspan *sp;
    size_t nsp;
    /* Legend order: kind 0 series, 1 hline, 2 span, with index. */
    struct legend_ref { int kind; size_t idx; } *leg;
    size_t nleg;
} panel;

struct gls_figure {
    size_t npanels;
    int share_x;             /* panels without a fixed range share x */
    panel p[GLS_PLOT_MAX_PANELS];
    char *title;
    char *name;
};

static char *dup_str(const char *s)
{
    if (!s)
        return NULL;
    const size_t n = strlen(s);
    char *d = malloc(n + 1);
    if (d)
        memcpy(d, s, n + 1);
    return d;
}

/* Replaces *dst by a copy of src; returns 0 or -1 (out of memory). */
static int set_str(char **dst, const char *src)
{
    char *c = NULL;
    if (src && src[0]) {
        c = dup_str(src);
        if (!c)
            return -1;
    }
    free(*dst);
    *dst = c;
    return 0;
}

int gls_plot_available(void)
{
#ifdef GLS_HAVE_CAIRO
    return 1;
#else
    return 0;
#endif
}

gls_status gls_plot_prepare_dir(const char *dir, gls_diag *diag)
{
    if (!dir || !dir[0])
        return GLS_EINVAL;
#ifndef GLS_HAVE_CAIRO
    gls_diag_set(diag, "figures need cairo, and this glissando was built "
                 "without it: install libcairo2-dev (bash "
                 "scripts/install-deps.sh) and rebuild");
    return GLS_EUNSUPPORTED;
#else
    struct stat sb;
    if (stat(dir, &sb) != 0) {
        if (errno != ENOENT || mkdir(dir, 0777) != 0) {
            if (diag)
                snprintf(diag->file, sizeof diag->file, "%s", dir);
            gls_diag_set(diag, "cannot create the figure folder: %s",
                         strerror(errno));
            return GLS_EIO;
        }
        return GLS_OK;
    }
    if (!S_ISDIR(sb.st_mode)) {
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", dir);
        gls_diag_set(diag, "is not a folder; --plot needs a folder for the "
                     "figures");
        return GLS_EIO;
    }
    if (access(dir, W_OK) != 0) {
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", dir);
        gls_diag_set(diag, "cannot write into the figure folder: %s",
                     strerror(errno));
        return GLS_EIO;
    }
    return GLS_OK;
#endif
}

const char *gls_plot_format_ext(gls_plot_format f)
{
    switch (f) {
    case GLS_PLOT_PNG:
        return "png";
    case GLS_PLOT_SVG:
        return "svg";
    case GLS_PLOT_PDF:
        return "pdf";
    }
    return NULL;
}

gls_status gls_plot_parse_formats(const char *text, unsigned *formats)
{
    if (!text || !formats)
        return GLS_EINVAL;
    unsigned f = 0;
    const char *c = text;
    while (*c) {
        const char *e = strchr(c, ',');
        const size_t n = e ? (size_t)(e - c) : strlen(c);
        if (n == 3 && strncmp(c, "png", 3) == 0)
            f |= GLS_PLOT_PNG;
        else if (n == 3 && strncmp(c, "svg", 3) == 0)
            f |= GLS_PLOT_SVG;
        else if (n == 3 && strncmp(c, "pdf", 3) == 0)
            f |= GLS_PLOT_PDF;
        else if (n == 3 && strncmp(c, "all", 3) == 0)
            f |= GLS_PLOT_ALL_FORMATS;
        else
            return GLS_EINVAL;
        c += n;
        if (*c == ',')
            c++;
    }
    if (f == 0)
        return GLS_EINVAL;
    *formats = f;
    return GLS_OK;
}

gls_style gls_style_line(unsigned rgb)
{
    gls_style s;
    memset(&s, 0, sizeof s);
    s.rgb = rgb;
    s.alpha = 1.0;
    s.width_px = 2.0;
    s.dash = GLS_DASH_SOLID;
    s.mark = GLS_MARK_NONE;
    s.mark_px = 9.0;
    s.mark_every = 1;
    s.y2 = 0;
    return s;
}

static gls_style style_with(unsigned rgb, double width, gls_dash dash)
{
    gls_style s = gls_style_line(rgb);
    s.width_px = width;
    s.dash = dash;
    return s;
}

gls_status gls_figure_alloc(gls_figure **out, size_t panels, const char *title,
                            const char *name)
{
    if (!out)
        return GLS_EINVAL;
    *out = NULL;
    if (panels < 1 || panels > GLS_PLOT_MAX_PANELS)
        return GLS_EINVAL;
    gls_figure *f = calloc(1, sizeof *f);
    if (!f)
        return GLS_ENOMEM;
    f->npanels = panels;
    if (set_str(&f->title, title) || set_str(&f->name, name ? name : "figure")) {
        gls_figure_free(f);
        return GLS_ENOMEM;
    }
    *out = f;
    return GLS_OK;
}

void gls_figure_free(gls_figure *f)
{
    if (!f)
        return;
    for (size_t i = 0; i < f->npanels; i++) {
        panel *p = &f->p[i];
        free(p->title);
        free(p->xlabel);
        free(p->ylabel);
        free(p->y2label);
        for (size_t k = 0; k < p->ns; k++) {
            free(p->s[k].x);
            free(p->s[k].y);
            free(p->s[k].label);
        }
        for (size_t k = 0; k < p->nh; k++)
            free(p->h[k].label);
        for (size_t k = 0; k < p->nsp; k++)
            free(p->sp[k].label);
        free(p->s);
        free(p->h);
        free(p->sp);
        free(p->leg);
    }
    free(f->title);
    free(f->name);
    free(f);
}

gls_status gls_figure_share_x(gls_figure *f, int on)
{
    if (!f)
        return GLS_EINVAL;
    f->share_x = on != 0;
    return GLS_OK;
}

const char *gls_figure_name(const gls_figure *f)
{
    return f && f->name ? f->name : "figure";
}

static panel *get_panel(gls_figure *f, size_t i)
{
    return f && i < f->npanels ? &f->p[i] : NULL;
}

gls_status gls_figure_panel(gls_figure *f, size_t i, const char *title,
                            const char *xlabel, const char *ylabel,
                            const char *y2label)
{
    panel *p = get_panel(f, i);
    if (!p)
        return GLS_EINVAL;
    if (set_str(&p->title, title) || set_str(&p->xlabel, xlabel) ||
        set_str(&p->ylabel, ylabel))
        return GLS_ENOMEM;
    if (y2label) {
        /* An empty label still asks for the axis. */
        char *c = dup_str(y2label);
        if (!c)
            return GLS_ENOMEM;
        free(p->y2label);
        p->y2label = c;
    }
    return GLS_OK;
}

gls_status gls_figure_axis_color(gls_figure *f, size_t i, int y2, unsigned rgb)
{
    panel *p = get_panel(f, i);
    if (!p)
        return GLS_EINVAL;
    p->axis_rgb[y2 ? 1 : 0] = rgb & 0xFFFFFFu;
    p->axis_colored[y2 ? 1 : 0] = 1;
    return GLS_OK;
}

gls_status gls_figure_xrange(gls_figure *f, size_t i, double lo, double hi)
{
    panel *p = get_panel(f, i);
    if (!p || !isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return GLS_EINVAL;
    p->fixed_x = 1;
    p->xr[0] = lo;
    p->xr[1] = hi;
    return GLS_OK;
}

gls_status gls_figure_yrange(gls_figure *f, size_t i, int y2, double lo,
                             double hi)
{
    panel *p = get_panel(f, i);
    if (!p || !isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return GLS_EINVAL;
    const int a = y2 ? 1 : 0;
    p->fixed_y[a] = 1;
    p->yr[a][0] = lo;
    p->yr[a][1] = hi;
    return GLS_OK;
}

static int style_ok(const panel *p, const gls_style *st)
{
    return st && (!st->y2 || p->y2label) && isfinite(st->alpha) &&
           isfinite(st->width_px) && st->width_px >= 0.0 &&
           isfinite(st->mark_px) && st->mark_px >= 0.0;
}

static int add_legend(panel *p, int kind, size_t idx)
{
    struct legend_ref *l = realloc(p->leg, (p->nleg + 1) * sizeof *l);
    if (!l)
        return -1;
    p->leg = l;
    l[p->nleg].kind = kind;
    l[p->nleg].idx = idx;
    p->nleg++;
    return 0;
}

/* Appends an empty series of n points to p; its arrays are for the caller
 * to fill. Returns the series or NULL (out of memory). */
static series *new_series(panel *p, const char *label, size_t n,
                          const gls_style *st)
{
    if (n > SIZE_MAX / sizeof(double))
        return NULL;
    series *s = realloc(p->s, (p->ns + 1) * sizeof *s);
    if (!s)
        return NULL;
    p->s = s;
    series *ns = &s[p->ns];
    memset(ns, 0, sizeof *ns);
    ns->x = malloc(n * sizeof(double));
    ns->y = malloc(n * sizeof(double));
    if (!ns->x || !ns->y || set_str(&ns->label, label) ||
        (ns->label && add_legend(p, 0, p->ns))) {
        free(ns->x);
        free(ns->y);
        free(ns->label);
        return NULL;
    }
    ns->n = n;
    ns->st = *st;
    ns->st.alpha = fmin(1.0, fmax(0.0, st->alpha));
    p->ns++;
    return ns;
}

gls_status gls_figure_add_series(gls_figure *f, size_t i, const char *label,
                                 const double *x, const double *y, size_t n,
                                 const gls_style *style)
{
    panel *p = get_panel(f, i);
    if (!p || !x || !y || n == 0 || !style_ok(p, style))
        return GLS_EINVAL;
    series *s = new_series(p, label, n, style);
    if (!s)
        return GLS_ENOMEM;
    memcpy(s->x, x, n * sizeof(double));
    memcpy(s->y, y, n * sizeof(double));
    return GLS_OK;
}

gls_status gls_figure_add_hline(gls_figure *f, size_t i, const char *label,
                                double y, const gls_style *style)
{
    panel *p = get_panel(f, i);
    if (!p || !isfinite(y) || !style_ok(p, style))
        return GLS_EINVAL;
    hline *h = realloc(p->h, (p->nh + 1) * sizeof *h);
    if (!h)
        return GLS_ENOMEM;
    p->h = h;
    memset(&h[p->nh], 0, sizeof h[p->nh]);
    if (set_str(&h[p->nh].label, label) ||
        (h[p->nh].label && add_legend(p, 1, p->nh))) {
        free(h[p->nh].label);
        return GLS_ENOMEM;
    }
    h[p->nh].y = y;
    h[p->nh].st = *style;
    p->nh++;
    return GLS_OK;
}

gls_status gls_figure_add_xspan(gls_figure *f, size_t i, const char *label,
                                double x0, double x1, unsigned rgb,
                                double alpha)
{
    panel *p = get_panel(f, i);
    if (!p || !isfinite(x0) || !isfinite(x1) || !(x0 < x1) || !isfinite(alpha))
        return GLS_EINVAL;
    xspan *sp = realloc(p->sp, (p->nsp + 1) * sizeof *sp);
    if (!sp)
        return GLS_ENOMEM;
    p->sp = sp;
    memset(&sp[p->nsp], 0, sizeof sp[p->nsp]);
    if (set_str(&sp[p->nsp].label, label) ||
        (sp[p->nsp].label && add_legend(p, 2, p->nsp))) {
        free(sp[p->nsp].label);
        return GLS_ENOMEM;
    }
    sp[p->nsp].x0 = x0;
    sp[p->nsp].x1 = x1;
    sp[p->nsp].rgb = rgb & 0xFFFFFFu;
    sp[p->nsp].alpha = fmin(1.0, fmax(0.0, alpha));
    p->nsp++;
    return GLS_OK;
}

/* ---- Layout --------------------------------------------------------- */

typedef struct {
    double left, top, w, h;
    double xr[2];
    double yr[2][2];
    double xstep, ystep[2];
    int has_y2;
    int draw_xlabel;
    double header_top;
    int legend_below_title; /* legend on a second header line */
} frame_layout;

typedef struct {
    double width, height;
    frame_layout fr[GLS_PLOT_MAX_PANELS];
} layout;

/* Text widths: measured with cairo where there is cairo, else estimated. */
typedef struct {
#ifdef GLS_HAVE_CAIRO
    cairo_t *cr;
#else
    int unused;
#endif
} measurer;

#ifdef GLS_HAVE_CAIRO
static void set_font(cairo_t *cr, double size, int bold)
{
    cairo_select_font_face(cr, FONT_FAMILY, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD
                                : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

/* Unhinted metrics, so text is as wide on every surface. */
static void set_font_options(cairo_t *cr)
{
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
}
#endif

static double text_width(measurer *m, const char *s, double size, int bold)
{
    if (!s || !s[0])
        return 0.0;
#ifdef GLS_HAVE_CAIRO
    if (m->cr) {
        cairo_text_extents_t e;
        set_font(m->cr, size, bold);
        cairo_text_extents(m->cr, s, &e);
        return e.x_advance;
    }
#else
    (void)m;
    (void)bold;
#endif
    return 0.58 * size * (double)strlen(s);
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

static double legend_width(measurer *m, const gls_figure *f, const panel *p)
{
    (void)f;
    double w = 0.0;
    for (size_t k = 0; k < p->nleg; k++) {
        const char *label = p->leg[k].kind == 0   ? p->s[p->leg[k].idx].label
                            : p->leg[k].kind == 1 ? p->h[p->leg[k].idx].label
                                                  : p->sp[p->leg[k].idx].label;
        w += (k ? LEGEND_GAP : 0.0) + LEGEND_SAMPLE + 7.0 +
             text_width(m, label, FS_LEGEND, 0);
    }
    return w;
}

static int same_label(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

static gls_status compute_layout(const gls_figure *f, layout *L)
{
    memset(L, 0, sizeof *L);
    L->width = GLS_PLOT_WIDTH_PX;
    L->height = GLS_PLOT_HEIGHT_PX;
    measurer m;
    memset(&m, 0, sizeof m);
#ifdef GLS_HAVE_CAIRO
    cairo_surface_t *scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 4, 4);
    m.cr = cairo_create(scratch);
    set_font_options(m.cr);
#endif
    int any_y2 = 0;
    for (size_t i = 0; i < f->npanels; i++)
        any_y2 |= f->p[i].y2label != NULL;
    const double left = GLS_PLOT_FRAME_LEFT_PX;
    const double right = L->width - (any_y2 ? GLS_PLOT_FRAME_RIGHT_Y2_PX
                                            : GLS_PLOT_FRAME_RIGHT_PX);
    const double fw = right - left;

    /* Fixed heights first, then the frames share what is left. */
    double fixed = (f->title ? TOP_WITH_TITLE : TOP_NO_TITLE) + BOTTOM_MARGIN +
                   PANEL_GAP * (double)(f->npanels - 1);
    for (size_t i = 0; i < f->npanels; i++) {
        const panel *p = &f->p[i];
        frame_layout *fr = &L->fr[i];
        const double tw = text_width(&m, p->title, FS_PANEL, 1);
        const double lw = legend_width(&m, f, p);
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

static void map_point(const frame_layout *fr, int a, double x, double y,
                      double *px, double *py)
{
    *px = fr->left + (x - fr->xr[0]) / (fr->xr[1] - fr->xr[0]) * fr->w;
    *py = fr->top + fr->h -
          (y - fr->yr[a][0]) / (fr->yr[a][1] - fr->yr[a][0]) * fr->h;
}

gls_status gls_figure_map(const gls_figure *f, size_t i, int y2, double x,
                          double y, double *px, double *py)
{
    if (!f || i >= f->npanels || !px || !py || (y2 && !f->p[i].y2label))
        return GLS_EINVAL;
    layout L;
    const gls_status st = compute_layout(f, &L);
    if (st != GLS_OK)
        return st;
    map_point(&L.fr[i], y2 ? 1 : 0, x, y, px, py);
    return GLS_OK;
}

gls_status gls_figure_frame(const gls_figure *f, size_t i, double *left,
                            double *top, double *width, double *height,
                            double xr[2], double yr[2], double y2r[2])
{
    if (!f || i >= f->npanels)
        return GLS_EINVAL;
    layout L;
    const gls_status st = compute_layout(f, &L);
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

/* ---- Drawing -------------------------------------------------------- */

#ifdef GLS_HAVE_CAIRO

static void set_rgb(cairo_t *cr, unsigned rgb, double alpha)
{
    cairo_set_source_rgba(cr, (double)((rgb >> 16) & 0xFFu) / 255.0,
                          (double)((rgb >> 8) & 0xFFu) / 255.0,
                          (double)(rgb & 0xFFu) / 255.0, alpha);
}

static void set_dash(cairo_t *cr, gls_dash dash, double width)
{
    const double dashed[2] = {9.0, 5.0};
    const double dotted[2] = {0.01, fmax(4.0, 2.2 * width)};
    switch (dash) {
    case GLS_DASH_DASHED:
        cairo_set_dash(cr, dashed, 2, 0.0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        break;
    case GLS_DASH_DOTTED:
        cairo_set_dash(cr, dotted, 2, 0.0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        break;
    default:
        cairo_set_dash(cr, NULL, 0, 0.0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        break;
    }
}

/* Text anchored at (x, y): ha 0 left, 0.5 centre, 1 right; y is the
 * baseline, or the vertical centre of digits if vcentre. */
static void draw_text(cairo_t *cr, const char *s, double x, double y,
                      double ha, int vcentre)
{
    if (!s || !s[0])
        return;
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    double by = y;
    if (vcentre) {
        /* Centre on the digits' height, whatever the label holds. */
        cairo_text_extents_t z;
        cairo_text_extents(cr, "0", &z);
        by = y - (z.y_bearing + 0.5 * z.height);
    }
    cairo_move_to(cr, x - ha * e.x_advance, by);
    cairo_show_text(cr, s);
}

static void draw_text_vertical(cairo_t *cr, const char *s, double x, double y)
{
    if (!s || !s[0])
        return;
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_rotate(cr, -M_PI / 2.0);
    cairo_move_to(cr, -0.5 * e.x_advance, 0.0);
    cairo_show_text(cr, s);
    cairo_restore(cr);
}

/* Tick label of v for ticks step apart: as few decimals as the step
 * needs, a true minus sign, never "-0". */
static void tick_label(double v, double step, char *buf, size_t size)
{
    int dec = 0;
    for (dec = 0; dec < 8; dec++) {
        const double s = step * pow(10.0, dec);
        if (fabs(s - nearbyint(s)) < 1e-6 * fmax(1.0, s))
            break;
    }
    if (fabs(v) < 0.5 * step * 1e-6)
        v = 0.0;
    char tmp[48];
    if (fabs(v) >= 1e7 || (v != 0.0 && fabs(v) < 1e-5))
        snprintf(tmp, sizeof tmp, "%.3g", v);
    else
        snprintf(tmp, sizeof tmp, "%.*f", dec, v);
    if (tmp[0] == '-')
        snprintf(buf, size, "\xE2\x88\x92%s", tmp + 1);
    else
        snprintf(buf, size, "%s", tmp);
}

static void draw_marker(cairo_t *cr, gls_mark mark, double x, double y,
                        double size)
{
    const double r = 0.5 * size;
    switch (mark) {
    case GLS_MARK_PLUS:
        cairo_move_to(cr, x - r, y);
        cairo_line_to(cr, x + r, y);
        cairo_move_to(cr, x, y - r);
        cairo_line_to(cr, x, y + r);
        cairo_stroke(cr);
        break;
    case GLS_MARK_CROSS:
        cairo_move_to(cr, x - 0.75 * r, y - 0.75 * r);
        cairo_line_to(cr, x + 0.75 * r, y + 0.75 * r);
        cairo_move_to(cr, x - 0.75 * r, y + 0.75 * r);
        cairo_line_to(cr, x + 0.75 * r, y - 0.75 * r);
        cairo_stroke(cr);
        break;
    case GLS_MARK_CIRCLE:
        cairo_new_sub_path(cr);
        cairo_arc(cr, x, y, 0.8 * r, 0.0, 2.0 * M_PI);
        cairo_stroke(cr);
        break;
    case GLS_MARK_DOT:
        cairo_new_sub_path(cr);
        cairo_arc(cr, x, y, 0.6 * r, 0.0, 2.0 * M_PI);
        cairo_fill(cr);
        break;
    default:
        break;
    }
}

/* The line of series s. Long series are reduced, per pixel column, to the
 * first, lowest, highest and last point, in their order: the same picture
 * with a bounded number of path elements (SVG and PDF stay small). */
static void path_series(cairo_t *cr, const frame_layout *fr, const series *s)
{
    const int a = s->st.y2 ? 1 : 0;
    int increasing = 1;
    for (size_t j = 1; j < s->n && increasing; j++)
        if (isfinite(s->x[j]) && isfinite(s->x[j - 1]) && s->x[j] < s->x[j - 1])
            increasing = 0;
    const int reduce = increasing && (double)s->n > 4.0 * fr->w;
    int pen = 0;
    /* Bucket of the current pixel column, as indices into s. */
    long col = LONG_MIN;
    size_t first = 0, lo = 0, hi = 0, last = 0;
    int have = 0;
#define EMIT(j)                                                              \
    do {                                                                     \
        double px_, py_;                                                     \
        map_point(fr, a, s->x[j], s->y[j], &px_, &py_);                      \
        if (pen)                                                             \
            cairo_line_to(cr, px_, py_);                                     \
        else                                                                 \
            cairo_move_to(cr, px_, py_);                                     \
        pen = 1;                                                             \
    } while (0)
#define FLUSH()                                                              \
    do {                                                                     \
        if (have) {                                                          \
            size_t o_[4] = {first, lo < hi ? lo : hi, lo < hi ? hi : lo, last}; \
            size_t prev_ = SIZE_MAX;                                         \
            for (int q_ = 0; q_ < 4; q_++) {                                 \
                if (o_[q_] != prev_)                                         \
                    EMIT(o_[q_]);                                            \
                prev_ = o_[q_];                                              \
            }                                                                \
        }                                                                    \
        have = 0;                                                            \
    } while (0)
    for (size_t j = 0; j < s->n; j++) {
        if (!isfinite(s->x[j]) || !isfinite(s->y[j])) {
            if (reduce)
                FLUSH();
            pen = 0;
            continue;
        }
        if (!reduce) {
            EMIT(j);
            continue;
        }
        double px, py;
        map_point(fr, a, s->x[j], s->y[j], &px, &py);
        const long c = (long)floor(px);
        if (!have || c != col) {
            FLUSH();
            col = c;
            first = lo = hi = last = j;
            have = 1;
        } else {
            last = j;
            if (s->y[j] < s->y[lo])
                lo = j;
            if (s->y[j] > s->y[hi])
                hi = j;
        }
    }
    if (reduce)
        FLUSH();
#undef FLUSH
#undef EMIT
}

static void legend_sample(cairo_t *cr, const gls_style *st, double x, double y)
{
    set_rgb(cr, st->rgb, st->alpha);
    if (st->dash != GLS_DASH_NONE) {
        cairo_set_line_width(cr, fmax(1.5, st->width_px));
        set_dash(cr, st->dash, st->width_px);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x + LEGEND_SAMPLE, y);
        cairo_stroke(cr);
    }
    if (st->mark != GLS_MARK_NONE) {
        cairo_set_dash(cr, NULL, 0, 0.0);
        cairo_set_line_width(cr, 1.6);
        draw_marker(cr, st->mark, x + 0.5 * LEGEND_SAMPLE, y, st->mark_px);
    }
}

static void draw_legend(cairo_t *cr, const gls_figure *f, const panel *p,
                        const frame_layout *fr)
{
    if (p->nleg == 0)
        return;
    measurer m;
    m.cr = cr;
    const double w = legend_width(&m, f, p);
    const double base = fr->header_top + HEADER_LINE *
                        (fr->legend_below_title ? 2.0 : 1.0) - 9.0;
    double x = fr->left + fr->w - w;
    set_font(cr, FS_LEGEND, 0);
    for (size_t k = 0; k < p->nleg; k++) {
        const size_t idx = p->leg[k].idx;
        const double ym = base - 5.0; /* middle of lower-case letters */
        const char *label;
        if (p->leg[k].kind == 0) {
            legend_sample(cr, &p->s[idx].st, x, ym);
            label = p->s[idx].label;
        } else if (p->leg[k].kind == 1) {
            legend_sample(cr, &p->h[idx].st, x, ym);
            label = p->h[idx].label;
        } else {
            set_rgb(cr, p->sp[idx].rgb, fmin(1.0, p->sp[idx].alpha * 1.6));
            cairo_rectangle(cr, x + 3.0, ym - 7.0, LEGEND_SAMPLE - 6.0, 14.0);
            cairo_fill(cr);
            label = p->sp[idx].label;
        }
        set_rgb(cr, C_TEXT, 1.0);
        set_font(cr, FS_LEGEND, 0);
        draw_text(cr, label, x + LEGEND_SAMPLE + 7.0, base, 0.0, 0);
        x += LEGEND_SAMPLE + 7.0 + text_width(&m, label, FS_LEGEND, 0) +
             LEGEND_GAP;
    }
}

static void draw_panel(cairo_t *cr, const gls_figure *f, const panel *p,
                       const frame_layout *fr)
{
    const double L = fr->left, T = fr->top, W = fr->w, H = fr->h;
    char buf[64];

    /* Grid, behind everything. */
    cairo_set_dash(cr, NULL, 0, 0.0);
    cairo_set_line_width(cr, 1.0);
    set_rgb(cr, C_GRID, 1.0);
    const double x0 = ceil(fr->xr[0] / fr->xstep - 1e-9) * fr->xstep;
    for (int k = 0; k < 200; k++) {
        const double xv = x0 + k * fr->xstep;
        if (xv > fr->xr[1] + 1e-9 * fr->xstep)
            break;
        double px, py;
        map_point(fr, 0, xv, fr->yr[0][0], &px, &py);
        cairo_move_to(cr, floor(px) + 0.5, T);
        cairo_line_to(cr, floor(px) + 0.5, T + H);
    }
    const int ya = (p->ns || p->nh) ? 0 : 1;
    const double yg0 = ceil(fr->yr[ya][0] / fr->ystep[ya] - 1e-9) * fr->ystep[ya];
    for (int k = 0; k < 200; k++) {
        const double yv = yg0 + k * fr->ystep[ya];
        if (yv > fr->yr[ya][1] + 1e-9 * fr->ystep[ya])
            break;
        double px, py;
        map_point(fr, ya, fr->xr[0], yv, &px, &py);
        cairo_move_to(cr, L, floor(py) + 0.5);
        cairo_line_to(cr, L + W, floor(py) + 0.5);
    }
    cairo_stroke(cr);

    /* Data, clipped to the frame. */
    cairo_save(cr);
    cairo_rectangle(cr, L, T, W, H);
    cairo_clip(cr);
    for (size_t k = 0; k < p->nsp; k++) {
        double a, b, py;
        map_point(fr, 0, p->sp[k].x0, 0.0, &a, &py);
        map_point(fr, 0, p->sp[k].x1, 0.0, &b, &py);
        set_rgb(cr, p->sp[k].rgb, p->sp[k].alpha);
        cairo_rectangle(cr, a, T, b - a, H);
        cairo_fill(cr);
    }
    for (size_t k = 0; k < p->nh; k++) {
        const hline *h = &p->h[k];
        double px, py;
        map_point(fr, h->st.y2 ? 1 : 0, fr->xr[0], h->y, &px, &py);
        set_rgb(cr, h->st.rgb, h->st.alpha);
        cairo_set_line_width(cr, h->st.width_px);
        set_dash(cr, h->st.dash, h->st.width_px);
        cairo_move_to(cr, L, py);
        cairo_line_to(cr, L + W, py);
        cairo_stroke(cr);
    }
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (size_t k = 0; k < p->ns; k++) {
        const series *s = &p->s[k];
        if (s->st.dash != GLS_DASH_NONE && s->st.width_px > 0.0) {
            set_rgb(cr, s->st.rgb, s->st.alpha);
            cairo_set_line_width(cr, s->st.width_px);
            set_dash(cr, s->st.dash, s->st.width_px);
            cairo_new_path(cr);
            path_series(cr, fr, s);
            cairo_stroke(cr);
        }
        if (s->st.mark != GLS_MARK_NONE) {
            set_rgb(cr, s->st.rgb, s->st.alpha);
            cairo_set_dash(cr, NULL, 0, 0.0);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
            cairo_set_line_width(cr, 1.6);
            const size_t every = s->st.mark_every > 1 ? s->st.mark_every : 1;
            for (size_t j = 0; j < s->n; j += every) {
                if (!isfinite(s->x[j]) || !isfinite(s->y[j]))
                    continue;
                double px, py;
                map_point(fr, s->st.y2 ? 1 : 0, s->x[j], s->y[j], &px, &py);
                draw_marker(cr, s->st.mark, px, py, s->st.mark_px);
            }
        }
    }
    cairo_restore(cr);

    /* Frame and ticks. */
    cairo_set_dash(cr, NULL, 0, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    set_rgb(cr, C_FRAME, 1.0);
    cairo_set_line_width(cr, 1.2);
    cairo_rectangle(cr, L + 0.5, T + 0.5, W - 1.0, H - 1.0);
    cairo_stroke(cr);
    set_font(cr, FS_TICK, 0);
    for (int k = 0; k < 200; k++) {
        const double xv = x0 + k * fr->xstep;
        if (xv > fr->xr[1] + 1e-9 * fr->xstep)
            break;
        double px, py;
        map_point(fr, 0, xv, fr->yr[0][0], &px, &py);
        set_rgb(cr, C_FRAME, 1.0);
        cairo_move_to(cr, floor(px) + 0.5, T + H);
        cairo_line_to(cr, floor(px) + 0.5, T + H + TICK_LEN);
        cairo_stroke(cr);
        tick_label(xv, fr->xstep, buf, sizeof buf);
        set_rgb(cr, C_TEXT, 1.0);
        draw_text(cr, buf, px, T + H + TICK_LEN + 16.0, 0.5, 0);
    }
    for (int a = 0; a < (fr->has_y2 ? 2 : 1); a++) {
        const unsigned col = p->axis_colored[a] ? p->axis_rgb[a] : C_TEXT;
        const double y0 = ceil(fr->yr[a][0] / fr->ystep[a] - 1e-9) * fr->ystep[a];
        for (int k = 0; k < 200; k++) {
            const double yv = y0 + k * fr->ystep[a];
            if (yv > fr->yr[a][1] + 1e-9 * fr->ystep[a])
                break;
            double px, py;
            map_point(fr, a, fr->xr[0], yv, &px, &py);
            const double xe = a ? L + W : L;
            const double dir = a ? 1.0 : -1.0;
            set_rgb(cr, p->axis_colored[a] ? col : C_FRAME, 1.0);
            cairo_move_to(cr, xe, floor(py) + 0.5);
            cairo_line_to(cr, xe + dir * TICK_LEN, floor(py) + 0.5);
            cairo_stroke(cr);
            tick_label(yv, fr->ystep[a], buf, sizeof buf);
            set_rgb(cr, col, 1.0);
            draw_text(cr, buf, xe + dir * (TICK_LEN + 4.0), py, a ? 0.0 : 1.0, 1);
        }
    }

    /* Axis labels. */
    set_font(cr, FS_LABEL, 0);
    set_rgb(cr, C_TEXT, 1.0);
    if (fr->draw_xlabel)
        draw_text(cr, p->xlabel, L + 0.5 * W, T + H + BELOW_TICKS + 20.0, 0.5, 0);
    set_rgb(cr, p->axis_colored[0] ? p->axis_rgb[0] : C_TEXT, 1.0);
    draw_text_vertical(cr, p->ylabel, 24.0, T + 0.5 * H);
    if (fr->has_y2) {
        set_rgb(cr, p->axis_colored[1] ? p->axis_rgb[1] : C_TEXT, 1.0);
        draw_text_vertical(cr, p->y2label, L + W + GLS_PLOT_FRAME_RIGHT_Y2_PX - 18.0,
                           T + 0.5 * H);
    }

    /* Header: panel title left, legend right. */
    set_font(cr, FS_PANEL, 1);
    set_rgb(cr, C_TEXT, 1.0);
    draw_text(cr, p->title, L, fr->header_top + HEADER_LINE - 9.0, 0.0, 0);
    draw_legend(cr, f, p, fr);
}

static void draw_figure(cairo_t *cr, const gls_figure *f, const layout *Lo)
{
    set_font_options(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    if (f->title) {
        set_font(cr, FS_TITLE, 1);
        set_rgb(cr, C_TEXT, 1.0);
        draw_text(cr, f->title, 0.5 * Lo->width, 34.0, 0.5, 0);
    }
    for (size_t i = 0; i < f->npanels; i++)
        draw_panel(cr, f, &f->p[i], &Lo->fr[i]);
}

static cairo_status_t write_stream(void *closure, const unsigned char *data,
                                   unsigned int length)
{
    FILE *fp = closure;
    return fwrite(data, 1, length, fp) == length ? CAIRO_STATUS_SUCCESS
                                                 : CAIRO_STATUS_WRITE_ERROR;
}

#endif /* GLS_HAVE_CAIRO */

gls_status gls_figure_write(const gls_figure *f, const char *path,
                            gls_plot_format fmt, gls_diag *diag)
{
    if (!f || !path || !gls_plot_format_ext(fmt))
        return GLS_EINVAL;
#ifndef GLS_HAVE_CAIRO
    gls_diag_set(diag, "this glissando was built without cairo, so it cannot "
                 "draw %s; install libcairo2-dev and rebuild", path);
    return GLS_EUNSUPPORTED;
#else
#if !CAIRO_HAS_SVG_SURFACE
    if (fmt == GLS_PLOT_SVG) {
        gls_diag_set(diag, "this cairo has no SVG backend; cannot write %s", path);
        return GLS_EUNSUPPORTED;
    }
#endif
#if !CAIRO_HAS_PDF_SURFACE
    if (fmt == GLS_PLOT_PDF) {
        gls_diag_set(diag, "this cairo has no PDF backend; cannot write %s", path);
        return GLS_EUNSUPPORTED;
    }
#endif
    layout L;
    gls_status st = compute_layout(f, &L);
    if (st == GLS_ENODATA) {
        gls_diag_set(diag, "figure %s has a panel without data", f->name);
        return st;
    }
    if (st != GLS_OK) {
        gls_diag_set(diag, "figure %s has too many panels for its size", f->name);
        return st;
    }
    gls_output o;
    st = gls_output_open(&o, path, diag);
    if (st != GLS_OK)
        return st;
    cairo_surface_t *surf = NULL;
    const int w = GLS_PLOT_WIDTH_PX, h = GLS_PLOT_HEIGHT_PX;
    if (fmt == GLS_PLOT_PNG)
        surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
#if CAIRO_HAS_SVG_SURFACE
    else if (fmt == GLS_PLOT_SVG) {
        surf = cairo_svg_surface_create_for_stream(write_stream, o.fp, w, h);
#if CAIRO_VERSION >= CAIRO_VERSION_ENCODE(1, 16, 0)
        /* 1200 px wide in a browser at 100 %, as the PNG (not 1200 pt). */
        cairo_svg_surface_set_document_unit(surf, CAIRO_SVG_UNIT_PX);
#endif
    }
#endif
#if CAIRO_HAS_PDF_SURFACE
    else if (fmt == GLS_PLOT_PDF) {
        surf = cairo_pdf_surface_create_for_stream(write_stream, o.fp, w, h);
#if CAIRO_VERSION >= CAIRO_VERSION_ENCODE(1, 15, 4)
        if (f->title)
            cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_TITLE,
                                           f->title);
        cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATOR,
                                       "glissando");
#endif
    }
#endif
    cairo_status_t cs = surf ? cairo_surface_status(surf) : CAIRO_STATUS_NO_MEMORY;
    if (cs == CAIRO_STATUS_SUCCESS) {
        cairo_t *cr = cairo_create(surf);
        draw_figure(cr, f, &L);
        cs = cairo_status(cr);
        cairo_destroy(cr);
        if (cs == CAIRO_STATUS_SUCCESS && fmt == GLS_PLOT_PNG)
            cs = cairo_surface_write_to_png_stream(surf, write_stream, o.fp);
        cairo_surface_finish(surf);
        if (cs == CAIRO_STATUS_SUCCESS)
            cs = cairo_surface_status(surf);
    }
    if (surf)
        cairo_surface_destroy(surf);
    if (cs != CAIRO_STATUS_SUCCESS) {
        gls_output_abort(&o);
        if (diag) {
            snprintf(diag->file, sizeof diag->file, "%s", path);
            gls_diag_set(diag, "cannot draw %s: %s", path,
                         cairo_status_to_string(cs));
        }
        return cs == CAIRO_STATUS_NO_MEMORY ? GLS_ENOMEM : GLS_EIO;
    }
    return gls_output_commit(&o, diag);
#endif
}

gls_status gls_figure_save(const gls_figure *f, const char *dir,
                           unsigned formats, gls_diag *diag)
{
    if (!f || !dir || formats == 0 || (formats & ~(unsigned)GLS_PLOT_ALL_FORMATS))
        return GLS_EINVAL;
    const gls_plot_format order[3] = {GLS_PLOT_PNG, GLS_PLOT_SVG, GLS_PLOT_PDF};
    for (int k = 0; k < 3; k++) {
        if (!(formats & order[k]))
            continue;
        const size_t n = strlen(dir) + strlen(gls_figure_name(f)) + 8;
        char *path = malloc(n);
        if (!path)
            return GLS_ENOMEM;
        snprintf(path, n, "%s/%s.%s", dir, gls_figure_name(f),
                 gls_plot_format_ext(order[k]));
        const gls_status st = gls_figure_write(f, path, order[k], diag);
        free(path);
        if (st != GLS_OK)
            return st;
    }
    return GLS_OK;
}

/* ---- The seed's figures --------------------------------------------- */

#define CM_H2O "cm H\xE2\x82\x82O"  /* cm H2O with a subscript two */
#define EN_DASH "\xE2\x80\x93"
#define MIDDOT "\xC2\xB7"

/* Display unit of time: ms for records up to 2 s, else s. */
typedef struct {
    double scale;
    const char *label;
} time_unit;

static time_unit pick_time_unit(double span_s)
{
    time_unit u = {1e3, "time (ms)"};
    if (span_s > 2.0) {
        u.scale = 1.0;
        u.label = "time (s)";
    }
    return u;
}

static double curve_span(const gls_plot_curve *c)
{
    if (!c->t_s || !c->v || c->n == 0)
        return 0.0;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < c->n; i++) {
        if (isfinite(c->t_s[i])) {
            lo = fmin(lo, c->t_s[i]);
            hi = fmax(hi, c->t_s[i]);
        }
    }
    return hi > lo ? hi - lo : 0.0;
}

static int has_curve(const gls_plot_curve *c)
{
    return c->t_s && c->v && c->n > 0;
}

/* Adds (t * ts, v * vs) as a series; t or v NULL adds nothing. */
static gls_status add_scaled(gls_figure *f, size_t i, const char *label,
                             const double *t, const double *v, size_t n,
                             double ts, double vs, const gls_style *st)
{
    if (!t || !v || n == 0)
        return GLS_OK;
    panel *p = get_panel(f, i);
    if (!p || !style_ok(p, st))
        return GLS_EINVAL;
    series *s = new_series(p, label, n, st);
    if (!s)
        return GLS_ENOMEM;
    for (size_t j = 0; j < n; j++) {
        s->x[j] = t[j] * ts;
        s->y[j] = v[j] * vs;
    }
    return GLS_OK;
}

static gls_status add_curve(gls_figure *f, size_t i, const char *label,
                            const gls_plot_curve *c, double ts, double vs,
                            const gls_style *st)
{
    return add_scaled(f, i, label, c->t_s, c->v, c->n, ts, vs, st);
}

/* Marker spacing so that a curve of n points shows about want markers. */
static size_t every_for(size_t n, size_t want)
{
    return n > want ? (n + want - 1) / want : 1;
}

/* Runs a builder step; on failure frees the figure and returns. */
#define TRY(expr)                                                            \
    do {                                                                     \
        const gls_status st_ = (expr);                                       \
        if (st_ != GLS_OK) {                                                 \
            gls_figure_free(fig);                                            \
            if (st_ == GLS_ENOMEM)                                           \
                gls_diag_set(diag, "out of memory building a figure");       \
            return st_;                                                      \
        }                                                                    \
    } while (0)

static const char *side_name(int side)
{
    return side == GLS_SIDE_LEFT ? "left" : "right";
}

gls_status gls_plot_trajectories(const gls_plot_traj_data *d, gls_figure **out,
                                 gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!has_curve(&d->edge[0]) && !has_curve(&d->edge[1])) {
        gls_diag_set(diag, "trajectories figure: no left or right trajectory");
        return GLS_ENODATA;
    }
    const int with_f0 = has_curve(&d->f0[0]) || has_curve(&d->f0[1]);
    const int with_env = has_curve(&d->env[0]) || has_curve(&d->env[1]);
    const time_unit tu =
        pick_time_unit(fmax(curve_span(&d->edge[0]), curve_span(&d->edge[1])));
    gls_figure *fig = NULL;
    const char *title =
        d->title ? d->title
        : with_env ? "Vocal-fold edge trajectories with their envelopes"
                   : "Vocal-fold edge trajectories";
    TRY(gls_figure_alloc(&fig, with_f0 ? 2 : 1, title,
                         GLS_PLOT_NAME_TRAJECTORIES));
    TRY(gls_figure_panel(fig, 0, with_f0 ? "a) Edge distance from the midline"
                                         : "Edge distance from the midline",
                         tu.label, "distance (mm)", NULL));
    TRY(gls_figure_share_x(fig, 1));
    const unsigned col[2] = {C_BLUE, C_VERMILLION};
    /* Left first and wider, right narrower on top: a symmetric pair
     * shows both colours. */
    for (int side = 0; side < 2; side++) {
        gls_style st = style_with(col[side], side ? 1.2 : 2.2, GLS_DASH_SOLID);
        TRY(add_curve(fig, 0, side_name(side), &d->edge[side], tu.scale, 1e3,
                      &st));
    }
    for (int side = 0; side < 2; side++) {
        char label[48];
        snprintf(label, sizeof label, "%s envelope", side_name(side));
        gls_style st = style_with(side ? 0x8A3B00u : 0x003F66u, 2.6,
                                  side ? GLS_DASH_DOTTED : GLS_DASH_DASHED);
        TRY(add_curve(fig, 0, label, &d->env[side], tu.scale, 1e3, &st));
    }
    if (with_f0) {
        TRY(gls_figure_panel(fig, 1, "b) Fundamental frequency of each side",
                             tu.label, "f0 (Hz)", NULL));
        for (int side = 0; side < 2; side++) {
            char label[48];
            snprintf(label, sizeof label, "f0 %s", side_name(side));
            gls_style st = style_with(col[side], 2.2,
                                      side ? GLS_DASH_DASHED : GLS_DASH_SOLID);
            TRY(add_curve(fig, 1, label, &d->f0[side], tu.scale, 1.0, &st));
        }
    }
    *out = fig;
    return GLS_OK;
}

static int params_ok(const gls_plot_params_data *d, gls_diag *diag,
                     const char *what)
{
    if (!d->t_s || d->n == 0) {
        gls_diag_set(diag, "%s figure: no frames", what);
        return 0;
    }
    return 1;
}

gls_status gls_plot_f0(const gls_plot_params_data *d, gls_figure **out,
                       gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!params_ok(d, diag, "f0"))
        return GLS_ENODATA;
    if (!d->f0_exp_hz && !d->f0_model_hz) {
        gls_diag_set(diag, "f0 figure: neither the recording's nor the "
                     "model's f0 is given");
        return GLS_ENODATA;
    }
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const time_unit tu = pick_time_unit(curve_span(&c));
    gls_figure *fig = NULL;
    TRY(gls_figure_alloc(&fig, 1,
                         d->title ? d->title
                                  : "Pitch: recording against the fitted model",
                         GLS_PLOT_NAME_F0));
    TRY(gls_figure_panel(fig, 0, "Fundamental frequency f0(t)", tu.label,
                         "f0 (Hz)", NULL));
    gls_style e = style_with(C_BLACK, 1.6, GLS_DASH_DOTTED);
    e.mark = GLS_MARK_PLUS;
    e.mark_px = 9.0;
    e.mark_every = every_for(d->n, 80);
    TRY(add_scaled(fig, 0, "recording f0", d->t_s, d->f0_exp_hz, d->n,
                   tu.scale, 1.0, &e));
    gls_style m = style_with(C_BLUE, 2.6, GLS_DASH_SOLID);
    TRY(add_scaled(fig, 0, "model f0", d->t_s, d->f0_model_hz, d->n, tu.scale,
                   1.0, &m));
    *out = fig;
    return GLS_OK;
}

gls_status gls_plot_mass_tension(const gls_plot_params_data *d,
                                 gls_figure **out, gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!params_ok(d, diag, "mass_tension"))
        return GLS_ENODATA;
    if ((!d->m1_kg || !d->k1_n_per_m) && !d->q) {
        gls_diag_set(diag, "mass_tension figure: needs m1 and k1, or Q");
        return GLS_ENODATA;
    }
    const gls_model_params p0 = gls_model_params_standard();
    double *m = malloc(d->n * sizeof *m), *k = malloc(d->n * sizeof *k);
    if (!m || !k) {
        free(m);
        free(k);
        return GLS_ENOMEM;
    }
    for (size_t i = 0; i < d->n; i++) {
        /* Seed Eq. 2: m = m0 / Q, k = k0 Q. */
        m[i] = d->m1_kg ? d->m1_kg[i] : p0.m1_kg / d->q[i];
        k[i] = d->k1_n_per_m ? d->k1_n_per_m[i] : p0.k1_n_per_m * d->q[i];
    }
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const time_unit tu = pick_time_unit(curve_span(&c));
    gls_figure *fig = NULL;
    gls_status st = gls_figure_alloc(
        &fig, 1,
        d->title ? d->title
                 : "Lower mass m1(t) and stiffness k1(t) (seed Eq. 2: m = m0/Q, "
                   "k = k0" MIDDOT "Q)",
        GLS_PLOT_NAME_MASS_TENSION);
    if (st == GLS_OK)
        st = gls_figure_panel(fig, 0, "Mass and stiffness", tu.label,
                              "mass m1 (g)", "stiffness k1 (N/m)");
    if (st == GLS_OK)
        st = gls_figure_axis_color(fig, 0, 0, C_BLUE);
    if (st == GLS_OK)
        st = gls_figure_axis_color(fig, 0, 1, C_VERMILLION);
    gls_style sm = style_with(C_BLUE, 2.6, GLS_DASH_SOLID);
    gls_style sk = style_with(C_VERMILLION, 2.6, GLS_DASH_SOLID);
    sk.y2 = 1;
    if (st == GLS_OK)
        st = add_scaled(fig, 0, "m1(t)", d->t_s, m, d->n, tu.scale, 1e3, &sm);
    if (st == GLS_OK)
        st = add_scaled(fig, 0, "k1(t)", d->t_s, k, d->n, tu.scale, 1.0, &sk);
    free(m);
    free(k);
    char lm[64], lk[64];
    snprintf(lm, sizeof lm, "standard m0 = %.3g g", p0.m1_kg * 1e3);
    snprintf(lk, sizeof lk, "standard k0 = %.3g N/m", p0.k1_n_per_m);
    gls_style hm = style_with(C_BLUE, 1.4, GLS_DASH_DASHED);
    gls_style hk = style_with(C_VERMILLION, 1.4, GLS_DASH_DASHED);
    hk.y2 = 1;
    if (st == GLS_OK)
        st = gls_figure_add_hline(fig, 0, lm, p0.m1_kg * 1e3, &hm);
    if (st == GLS_OK)
        st = gls_figure_add_hline(fig, 0, lk, p0.k1_n_per_m, &hk);
    TRY(st);
    *out = fig;
    return GLS_OK;
}

gls_status gls_plot_pressure(const gls_plot_params_data *d, gls_figure **out,
                             gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!params_ok(d, diag, "pressure"))
        return GLS_ENODATA;
    if (!d->ps_pa) {
        gls_diag_set(diag, "pressure figure: no Ps(t)");
        return GLS_ENODATA;
    }
    const double window = d->ps_mean_window_s > 0.0 ? d->ps_mean_window_s
                                                    : GLS_PS_MEAN_WINDOW_S;
    double *mean = NULL;
    const double *use_mean = d->ps_mean_pa;
    if (!use_mean) {
        mean = malloc(d->n * sizeof *mean);
        if (!mean)
            return GLS_ENOMEM;
        if (gls_signal_sliding_mean(d->t_s, d->ps_pa, d->n, window, mean) !=
            GLS_OK) {
            free(mean);
            gls_diag_set(diag, "pressure figure: frame times must increase");
            return GLS_EINVAL;
        }
        use_mean = mean;
    }
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const time_unit tu = pick_time_unit(curve_span(&c));
    char mlabel[64];
    if (d->ps_mean_pa)
        snprintf(mlabel, sizeof mlabel, "sliding mean");
    else
        snprintf(mlabel, sizeof mlabel, "sliding mean (%.0f ms)", window * 1e3);
    gls_figure *fig = NULL;
    gls_status st = gls_figure_alloc(
        &fig, 1, d->title ? d->title : "Subglottal pressure Ps(t)",
        GLS_PLOT_NAME_PRESSURE);
    if (st == GLS_OK)
        st = gls_figure_panel(fig, 0, "Subglottal pressure and its sliding mean",
                              tu.label, "Ps (" CM_H2O ")", NULL);
    gls_style sp = style_with(C_VERMILLION, 1.4, GLS_DASH_SOLID);
    sp.mark = GLS_MARK_DOT;
    sp.mark_px = 5.0;
    sp.mark_every = every_for(d->n, 150);
    gls_style sm = style_with(C_BLACK, 3.0, GLS_DASH_SOLID);
    const double k = 1.0 / GLS_PA_PER_CMH2O;
    if (st == GLS_OK)
        st = add_scaled(fig, 0, "Ps(t)", d->t_s, d->ps_pa, d->n, tu.scale, k, &sp);
    if (st == GLS_OK)
        st = add_scaled(fig, 0, mlabel, d->t_s, use_mean, d->n, tu.scale, k, &sm);
    free(mean);
    TRY(st);
    *out = fig;
    return GLS_OK;
}

gls_status gls_plot_fit(const gls_plot_fit_data *d, gls_figure **out,
                        gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!d->t_s || !d->exp_m || !d->model_m || d->n < 2) {
        gls_diag_set(diag, "fit figure: needs time, experimental and model "
                     "trajectories of at least two samples");
        return GLS_ENODATA;
    }
    const double t0 = d->t_s[0], t1 = d->t_s[d->n - 1];
    if (!(t1 > t0)) {
        gls_diag_set(diag, "fit figure: times must increase");
        return GLS_EINVAL;
    }
    double r = d->correlation;
    if (!isfinite(r))
        if (gls_signal_correlation(d->exp_m, d->model_m, d->n, &r) != GLS_OK)
            r = NAN;
    double len = d->zoom_len_s > 0.0 ? d->zoom_len_s : GLS_PLOT_ZOOM_S;
    len = fmin(len, t1 - t0);
    double z0 = isfinite(d->zoom_start_s) ? d->zoom_start_s
                                          : 0.5 * (t0 + t1) - 0.5 * len;
    z0 = fmax(t0, fmin(z0, t1 - len));
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const time_unit tu = pick_time_unit(curve_span(&c));

    char title[160], ztitle[128];
    const char *side = d->side && d->side[0] ? d->side : NULL;
    if (d->title)
        snprintf(title, sizeof title, "%s", d->title);
    else if (isfinite(r))
        snprintf(title, sizeof title,
                 "Fitted model over the recording%s%s%s: correlation r = %.3f",
                 side ? " (" : "", side ? side : "", side ? ")" : "", r);
    else
        snprintf(title, sizeof title,
                 "Fitted model over the recording%s%s%s: correlation undefined",
                 side ? " (" : "", side ? side : "", side ? ")" : "");
    snprintf(ztitle, sizeof ztitle, "b) Zoom: %.1f" EN_DASH "%.1f ms (%.0f ms)",
             z0 * 1e3, (z0 + len) * 1e3, len * 1e3);
    char atitle[64];
    snprintf(atitle, sizeof atitle, "a) Whole recording (%.0f ms)",
             (t1 - t0) * 1e3);
    gls_figure *fig = NULL;
    TRY(gls_figure_alloc(&fig, 2, title, GLS_PLOT_NAME_FIT));
    TRY(gls_figure_panel(fig, 0, atitle, tu.label, "distance (mm)", NULL));
    TRY(gls_figure_panel(fig, 1, ztitle, tu.label, "distance (mm)", NULL));
    TRY(gls_figure_add_xspan(fig, 0, "zoom", z0 * tu.scale,
                             (z0 + len) * tu.scale, C_ORANGE, 0.22));
    for (size_t i = 0; i < 2; i++) {
        gls_style e = style_with(C_BLACK, i ? 2.0 : 1.3, GLS_DASH_SOLID);
        e.alpha = 0.55;
        gls_style m = style_with(C_BLUE, i ? 2.4 : 1.3, GLS_DASH_SOLID);
        m.alpha = 0.9;
        TRY(add_scaled(fig, i, "recording", d->t_s, d->exp_m, d->n, tu.scale,
                       1e3, &e));
        TRY(add_scaled(fig, i, "model", d->t_s, d->model_m, d->n, tu.scale,
                       1e3, &m));
    }
    TRY(gls_figure_xrange(fig, 1, z0 * tu.scale, (z0 + len) * tu.scale));
    *out = fig;
    return GLS_OK;
}

gls_status gls_plot_verify(const gls_plot_verify_data *d, gls_figure **out,
                           gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    const gls_plot_curve *tr[3] = {&d->truth_f0, &d->truth_q, &d->truth_ps};
    const gls_plot_curve *es[3] = {&d->est_f0, &d->est_q, &d->est_ps};
    size_t np = 0;
    double span = 0.0;
    for (int k = 0; k < 3; k++) {
        if (has_curve(tr[k]) || has_curve(es[k]))
            np++;
        span = fmax(span, fmax(curve_span(tr[k]), curve_span(es[k])));
    }
    if (np == 0) {
        gls_diag_set(diag, "verify figure: no truth or estimate given");
        return GLS_ENODATA;
    }
    const time_unit tu = pick_time_unit(span);
    static const char *const names[3] = {"Fundamental frequency f0",
                                         "Tension factor Q = k/k0 = m0/m",
                                         "Subglottal pressure Ps"};
    static const char *const ylabels[3] = {"f0 (Hz)", "Q", "Ps (" CM_H2O ")"};
    const double scale[3] = {1.0, 1.0, 1.0 / GLS_PA_PER_CMH2O};
    gls_figure *fig = NULL;
    TRY(gls_figure_alloc(&fig, np,
                         d->title ? d->title
                                  : "Synthetic pitch raise: predefined truth "
                                    "against the inversion's estimate",
                         GLS_PLOT_NAME_VERIFY));
    TRY(gls_figure_share_x(fig, 1));
    size_t i = 0;
    for (int k = 0; k < 3; k++) {
        if (!has_curve(tr[k]) && !has_curve(es[k]))
            continue;
        char t[96];
        snprintf(t, sizeof t, "%c) %s", (char)('a' + i), names[k]);
        TRY(gls_figure_panel(fig, i, t, tu.label, ylabels[k], NULL));
        /* Seed Fig. 3: predefined as + and dashed, estimate solid. */
        gls_style ts = style_with(C_BLACK, 1.5, GLS_DASH_DASHED);
        ts.mark = GLS_MARK_PLUS;
        ts.mark_px = 10.0;
        ts.mark_every = every_for(tr[k]->n, 40);
        gls_style ms = style_with(C_BLUE, 2.6, GLS_DASH_SOLID);
        ms.alpha = 0.9;
        TRY(add_curve(fig, i, "predefined (truth)", tr[k], tu.scale, scale[k],
                      &ts));
        TRY(add_curve(fig, i, "estimate", es[k], tu.scale, scale[k], &ms));
        i++;
    }
    *out = fig;
    return GLS_OK;
}

gls_status gls_plot_simulation(const gls_plot_sim_data *d, gls_figure **out,
                               gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!d->t_s || d->n == 0 || (!d->edge_m[0] && !d->edge_m[1])) {
        gls_diag_set(diag, "simulation figure: no trajectories");
        return GLS_ENODATA;
    }
    if (!d->q != !d->ps_pa) {
        gls_diag_set(diag, "simulation figure: give both Q and Ps, or neither");
        return GLS_EINVAL;
    }
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const time_unit tu = pick_time_unit(curve_span(&c));
    const size_t np = 1 + (d->flow_m3_per_s ? 1u : 0u) + (d->q ? 1u : 0u);
    gls_figure *fig = NULL;
    TRY(gls_figure_alloc(&fig, np,
                         d->title ? d->title : "Two-mass model simulation",
                         GLS_PLOT_NAME_SIMULATION));
    TRY(gls_figure_share_x(fig, 1));
    size_t i = 0;
    TRY(gls_figure_panel(fig, i, "a) Edge distance from the midline", tu.label,
                         "distance (mm)", NULL));
    const unsigned col[2] = {C_BLUE, C_VERMILLION};
    for (int side = 0; side < 2; side++) {
        /* As in the trajectories figure: left wide under a narrow right. */
        gls_style st = style_with(col[side], side ? 1.2 : 2.2, GLS_DASH_SOLID);
        TRY(add_scaled(fig, i, side_name(side), d->t_s, d->edge_m[side], d->n,
                       tu.scale, 1e3, &st));
    }
    i++;
    if (d->flow_m3_per_s) {
        char t[48];
        snprintf(t, sizeof t, "%c) Glottal volume flow", (char)('a' + i));
        TRY(gls_figure_panel(fig, i, t, tu.label, "flow (ml/s)", NULL));
        gls_style st = style_with(C_GREEN, 1.8, GLS_DASH_SOLID);
        TRY(add_scaled(fig, i, "U(t)", d->t_s, d->flow_m3_per_s, d->n, tu.scale,
                       1e6, &st));
        i++;
    }
    if (d->q) {
        char t[48];
        snprintf(t, sizeof t, "%c) Schedule", (char)('a' + i));
        TRY(gls_figure_panel(fig, i, t, tu.label, "tension factor Q",
                             "Ps (" CM_H2O ")"));
        TRY(gls_figure_axis_color(fig, i, 0, C_BLACK));
        TRY(gls_figure_axis_color(fig, i, 1, C_VERMILLION));
        gls_style sq = style_with(C_BLACK, 2.4, GLS_DASH_SOLID);
        gls_style sp = style_with(C_VERMILLION, 2.4, GLS_DASH_DASHED);
        sp.y2 = 1;
        TRY(add_scaled(fig, i, "Q(t)", d->t_s, d->q, d->n, tu.scale, 1.0, &sq));
        TRY(add_scaled(fig, i, "Ps(t)", d->t_s, d->ps_pa, d->n, tu.scale,
                       1.0 / GLS_PA_PER_CMH2O, &sp));
    }
    *out = fig;
    return GLS_OK;
}

#undef TRY

gls_status gls_plot_save_params(const gls_plot_params_data *d, const char *dir,
                                unsigned formats, gls_diag *diag)
{
    if (!d || !dir)
        return GLS_EINVAL;
    gls_status (*const build[3])(const gls_plot_params_data *, gls_figure **,
                                 gls_diag *) = {gls_plot_f0,
                                                gls_plot_mass_tension,
                                                gls_plot_pressure};
    const int wanted[3] = {d->f0_exp_hz || d->f0_model_hz,
                           (d->m1_kg && d->k1_n_per_m) || d->q, d->ps_pa != NULL};
    int written = 0;
    for (int k = 0; k < 3; k++) {
        if (!wanted[k])
            continue;
        gls_figure *fig = NULL;
        gls_status st = build[k](d, &fig, diag);
        if (st == GLS_OK)
            st = gls_figure_save(fig, dir, formats, diag);
        gls_figure_free(fig);
        if (st != GLS_OK)
            return st;
        written++;
    }
    if (!written) {
        gls_diag_set(diag, "no f0, Q or Ps to plot");
        return GLS_ENODATA;
    }
    return GLS_OK;
}
