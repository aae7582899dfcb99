/* Private to src/figures/: the figure as the engine holds it (figure.c
 * builds it, figure_layout.c places it, figure_draw.c draws it with
 * cairo), the look shared by the three, and their cross-file calls. The
 * seed figures (seed_figures.c) use only the public glissando/plot.h. */
#ifndef GLS_FIGURE_IMPL_H
#define GLS_FIGURE_IMPL_H

#include <stddef.h>

#include "glissando/plot.h"

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>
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
#define CAPTION_LINE 24.0    /* the caption's band under the panels */
#define FS_CAPTION 13.0
#define HEADER_LINE 28.0     /* one line of panel title / legend */
#define BELOW_TICKS 28.0     /* x tick labels under a frame */
#define BELOW_XLABEL 26.0    /* x axis label under the tick labels */
#define PANEL_GAP 12.0
#define TICK_LEN 6.0
#define LEGEND_SAMPLE 30.0   /* line sample in a legend entry */
#define LEGEND_GAP 22.0      /* between legend entries */

/* The engine's own colours: frames, grid lines, text. */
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
    size_t ns, cap_s;
    hline *h;
    size_t nh, cap_h;
    xspan *sp;
    size_t nsp, cap_sp;
    /* Legend order: kind 0 series, 1 hline, 2 span, with index. */
    struct legend_ref { int kind; size_t idx; } *leg;
    size_t nleg, cap_leg;
} panel;

struct gls_figure {
    size_t npanels;
    int share_x;             /* panels without a fixed range share x */
    panel p[GLS_PLOT_MAX_PANELS];
    char *title;
    char *name;
    char *caption;           /* one line under the panels, or NULL */
};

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

/* A caption longer than the frames' width wraps at spaces onto at most
 * CAPTION_MAX_LINES lines, CAPTION_LEAD apart (the last line where a
 * one-line caption sits). */
#define CAPTION_MAX_LINES 4
#define CAPTION_LEAD 17.0

typedef struct {
    double width, height;
    frame_layout fr[GLS_PLOT_MAX_PANELS];
    size_t caption_n;                    /* lines of the caption */
    size_t caption_start[CAPTION_MAX_LINES], caption_len[CAPTION_MAX_LINES];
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
/* Selects the figure font at size px, bold or not. */
void gls_fig_set_font(cairo_t *cr, double size, int bold);

/* Unhinted metrics, so text is as wide on every surface. */
void gls_fig_set_font_options(cairo_t *cr);

/* Draws f into cr as on its own surface: GLS_PLOT_WIDTH_PX x
 * GLS_PLOT_HEIGHT_PX units of cr's user space from its origin (scale cr
 * first to place it), as vectors on a vector surface. Returns GLS_OK,
 * GLS_ENODATA (a panel without data) or GLS_EINVAL (too many panels). */
gls_status gls__figure_render(const gls_figure *f, cairo_t *cr);
#endif

/* Width (px) of s in the figure font at size px: measured with cairo
 * where there is cairo, else estimated. */
double gls_fig_text_width(measurer *m, const char *s, double size, int bold);

/* Breaks s into at most max lines no wider than width px (at spaces;
 * the last line takes the rest), into start[] and len[]; returns the
 * count (0 for an empty s). */
size_t gls_fig_wrap(measurer *m, const char *s, double size, double width,
                    size_t *start, size_t *len, size_t max);

/* Width (px) of panel p's legend on one line. */
double gls_fig_legend_width(measurer *m, const gls_figure *f, const panel *p);

/* Computes where every frame of f sits and its axis ranges and ticks.
 * Returns GLS_OK, GLS_ENODATA (a panel without data) or GLS_EINVAL (too
 * many panels for the height). */
gls_status gls_fig_layout(const gls_figure *f, layout *L);

/* Maps data point (x, y) against axis a (0: y, 1: y2) of frame fr to
 * image coordinates. Inline: the drawing calls it for every point. */
static inline void gls_fig_map_point(const frame_layout *fr, int a, double x, double y,
                                     double *px, double *py)
{
    *px = fr->left + (x - fr->xr[0]) / (fr->xr[1] - fr->xr[0]) * fr->w;
    *py = fr->top + fr->h -
          (y - fr->yr[a][0]) / (fr->yr[a][1] - fr->yr[a][0]) * fr->h;
}

#endif
