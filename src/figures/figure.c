/* The figure engine's model (see glissando/plot.h): figures, panels,
 * series, reference lines, spans and legends as data, the output formats
 * and the figure folder. figure_layout.c places them, figure_draw.c
 * draws them. */
#include "figure_impl.h"

#include "common/grow.h"
#include "glissando/output.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Replaces *dst by a copy of src; returns 0 or -1 (out of memory). */
static int set_str(char **dst, const char *src)
{
    char *c = NULL;
    if (src && src[0]) {
        c = strdup(src);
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

gls_status gls_plot_prepare_dir(const char *dir, gls_output_batch *batch,
                                gls_diag *diag)
{
    if (!dir || !dir[0])
        return GLS_EINVAL;
#ifndef GLS_HAVE_CAIRO
    (void)batch;
    gls_diag_set(diag, "figures need cairo, and this glissando was built "
                 "without it: install libcairo2-dev (bash "
                 "scripts/install-deps.sh) and rebuild");
    return GLS_EUNSUPPORTED;
#else
    struct stat sb;
    if (stat(dir, &sb) != 0) {
        if (errno != ENOENT || mkdir(dir, 0777) != 0) {
            gls_diag_at(diag, dir, 0, 0, NULL);
            gls_diag_set(diag, "cannot create the figure folder: %s",
                         strerror(errno));
            return GLS_EIO;
        }
        gls_output_folder_made(batch, dir); /* gone again if b fails */
        return GLS_OK;
    }
    if (!S_ISDIR(sb.st_mode)) {
        gls_diag_at(diag, dir, 0, 0, NULL);
        gls_diag_set(diag, "is not a folder; --plot needs a folder for the "
                     "figures");
        return GLS_EIO;
    }
    if (access(dir, W_OK) != 0) {
        gls_diag_at(diag, dir, 0, 0, NULL);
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
    free(f->caption);
    free(f);
}

gls_status gls_figure_caption(gls_figure *f, const char *caption)
{
    if (!f)
        return GLS_EINVAL;
    char *c = caption ? strdup(caption) : NULL;
    if (caption && !c)
        return GLS_ENOMEM;
    free(f->caption);
    f->caption = c;
    return GLS_OK;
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
        char *c = strdup(y2label);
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
    struct legend_ref *l =
        gls_grow(p->leg, &p->cap_leg, p->nleg + 1, sizeof *l);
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
    series *s = gls_grow(p->s, &p->cap_s, p->ns + 1, sizeof *s);
    if (!s)
        return NULL;
    p->s = s;
    series *ns = &s[p->ns];
    memset(ns, 0, sizeof *ns);
    ns->x = malloc(n * sizeof(double));
    ns->y = malloc(n * sizeof(double));
    if (!ns->x || !ns->y || set_str(&ns->label, label)) {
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

/* Non-zero if s draws something: a marker needs a finite point, a line
 * two finite points in a row (NaN breaks it). */
static int series_draws(const series *s)
{
    const int marks = s->st.mark != GLS_MARK_NONE;
    const int lines = s->st.dash != GLS_DASH_NONE && s->st.width_px > 0.0;
    int prev = 0;
    for (size_t j = 0; j < s->n; j++) {
        const int fin = isfinite(s->x[j]) && isfinite(s->y[j]);
        if (fin && (marks || (lines && prev)))
            return 1;
        prev = fin;
    }
    return 0;
}

/* Lists p's last series in the legend if it has a label and draws
 * something: a series of NaN alone, or a line of isolated points, is not
 * named. Returns GLS_OK or GLS_ENOMEM. */
static gls_status list_last_series(panel *p)
{
    const series *s = &p->s[p->ns - 1];
    if (!s->label || !series_draws(s))
        return GLS_OK;
    return add_legend(p, 0, p->ns - 1) ? GLS_ENOMEM : GLS_OK;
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
    return list_last_series(p);
}

gls_status gls_figure_add_series_scaled(gls_figure *f, size_t i,
                                        const char *label, const double *x,
                                        const double *y, size_t n,
                                        double xscale, double yscale,
                                        const gls_style *style)
{
    panel *p = get_panel(f, i);
    if (!p || !x || !y || n == 0 || !style_ok(p, style))
        return GLS_EINVAL;
    series *s = new_series(p, label, n, style);
    if (!s)
        return GLS_ENOMEM;
    for (size_t j = 0; j < n; j++) {
        s->x[j] = x[j] * xscale;
        s->y[j] = y[j] * yscale;
    }
    return list_last_series(p);
}

gls_status gls_figure_add_hline(gls_figure *f, size_t i, const char *label,
                                double y, const gls_style *style)
{
    panel *p = get_panel(f, i);
    if (!p || !isfinite(y) || !style_ok(p, style))
        return GLS_EINVAL;
    hline *h = gls_grow(p->h, &p->cap_h, p->nh + 1, sizeof *h);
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
    xspan *sp = gls_grow(p->sp, &p->cap_sp, p->nsp + 1, sizeof *sp);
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
