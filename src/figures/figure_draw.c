/* The figure engine's drawing (see glissando/plot.h): one routine for
 * PNG, SVG and PDF surfaces, and the files written whole or not at all. */
#include "figure_impl.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/source_date.h"
#include "extract/png_write.h"
#include "glissando/output.h"

#ifdef GLS_HAVE_CAIRO
#if CAIRO_HAS_SVG_SURFACE
#include <cairo-svg.h>
#endif
#if CAIRO_HAS_PDF_SURFACE
#include <cairo-pdf.h>
#endif
#endif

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
        gls_fig_map_point(fr, a, s->x[j], s->y[j], &px_, &py_);                      \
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
        gls_fig_map_point(fr, a, s->x[j], s->y[j], &px, &py);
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
    const double w = gls_fig_legend_width(&m, f, p);
    const double base = fr->header_top + HEADER_LINE *
                        (fr->legend_below_title ? 2.0 : 1.0) - 9.0;
    double x = fr->left + fr->w - w;
    gls_fig_set_font(cr, FS_LEGEND, 0);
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
        gls_fig_set_font(cr, FS_LEGEND, 0);
        draw_text(cr, label, x + LEGEND_SAMPLE + 7.0, base, 0.0, 0);
        x += LEGEND_SAMPLE + 7.0 + gls_fig_text_width(&m, label, FS_LEGEND, 0) +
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
        gls_fig_map_point(fr, 0, xv, fr->yr[0][0], &px, &py);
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
        gls_fig_map_point(fr, ya, fr->xr[0], yv, &px, &py);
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
        gls_fig_map_point(fr, 0, p->sp[k].x0, 0.0, &a, &py);
        gls_fig_map_point(fr, 0, p->sp[k].x1, 0.0, &b, &py);
        set_rgb(cr, p->sp[k].rgb, p->sp[k].alpha);
        cairo_rectangle(cr, a, T, b - a, H);
        cairo_fill(cr);
    }
    for (size_t k = 0; k < p->nh; k++) {
        const hline *h = &p->h[k];
        double px, py;
        gls_fig_map_point(fr, h->st.y2 ? 1 : 0, fr->xr[0], h->y, &px, &py);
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
                gls_fig_map_point(fr, s->st.y2 ? 1 : 0, s->x[j], s->y[j], &px, &py);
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
    gls_fig_set_font(cr, FS_TICK, 0);
    for (int k = 0; k < 200; k++) {
        const double xv = x0 + k * fr->xstep;
        if (xv > fr->xr[1] + 1e-9 * fr->xstep)
            break;
        double px, py;
        gls_fig_map_point(fr, 0, xv, fr->yr[0][0], &px, &py);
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
            gls_fig_map_point(fr, a, fr->xr[0], yv, &px, &py);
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
    gls_fig_set_font(cr, FS_LABEL, 0);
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
    gls_fig_set_font(cr, FS_PANEL, 1);
    set_rgb(cr, C_TEXT, 1.0);
    draw_text(cr, p->title, L, fr->header_top + HEADER_LINE - 9.0, 0.0, 0);
    draw_legend(cr, f, p, fr);
}

static void draw_figure(cairo_t *cr, const gls_figure *f, const layout *Lo)
{
    gls_fig_set_font_options(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    if (f->title) {
        gls_fig_set_font(cr, FS_TITLE, 1);
        set_rgb(cr, C_TEXT, 1.0);
        draw_text(cr, f->title, 0.5 * Lo->width, 34.0, 0.5, 0);
    }
    for (size_t i = 0; i < f->npanels; i++)
        draw_panel(cr, f, &f->p[i], &Lo->fr[i]);
    if (f->caption && Lo->caption_n) {
        gls_fig_set_font(cr, FS_CAPTION, 0);
        set_rgb(cr, C_TEXT, 1.0);
        char *line = malloc(strlen(f->caption) + 1);
        for (size_t i = 0; line && i < Lo->caption_n; i++) {
            memcpy(line, f->caption + Lo->caption_start[i], Lo->caption_len[i]);
            line[Lo->caption_len[i]] = '\0';
            draw_text(cr, line, GLS_PLOT_FRAME_LEFT_PX,
                      Lo->height - BOTTOM_MARGIN - 6.0 -
                          CAPTION_LEAD * (double)(Lo->caption_n - 1 - i),
                      0.0, 0);
        }
        free(line);
    }
}

gls_status gls__figure_render(const gls_figure *f, cairo_t *cr)
{
    layout L;
    const gls_status st = f && cr ? gls_fig_layout(f, &L) : GLS_EINVAL;
    if (st != GLS_OK)
        return st;
    cairo_save(cr);
    cairo_rectangle(cr, 0.0, 0.0, GLS_PLOT_WIDTH_PX, GLS_PLOT_HEIGHT_PX);
    cairo_clip(cr);
    draw_figure(cr, f, &L);
    cairo_restore(cr);
    return GLS_OK;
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
                            gls_plot_format fmt, gls_output_batch *batch,
                            gls_diag *diag)
{
    if (!f || !path || !gls_plot_format_ext(fmt))
        return GLS_EINVAL;
#ifndef GLS_HAVE_CAIRO
    (void)batch;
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
    gls_status st = gls_fig_layout(f, &L);
    if (st == GLS_ENODATA) {
        gls_diag_set(diag, "figure %s has a panel without data", f->name);
        return st;
    }
    if (st != GLS_OK) {
        gls_diag_set(diag, "figure %s has too many panels for its size", f->name);
        return st;
    }
    gls_output o;
    st = gls_output_open_in(&o, batch, path, diag);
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
        /* SOURCE_DATE_EPOCH's date, else none: the time of drawing says
         * nothing of the data, and the same data give the same bytes
         * (cairo takes an empty date as none). */
        char date[32];
        cairo_pdf_surface_set_metadata(
            surf, CAIRO_PDF_METADATA_CREATE_DATE,
            gls_source_date(date, sizeof date) ? date : "");
        if (f->caption)
            cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_SUBJECT,
                                           f->caption);
#endif
    }
#endif
    cairo_status_t cs = surf ? cairo_surface_status(surf) : CAIRO_STATUS_NO_MEMORY;
    if (cs == CAIRO_STATUS_SUCCESS) {
        cairo_t *cr = cairo_create(surf);
        draw_figure(cr, f, &L);
        cs = cairo_status(cr);
        cairo_destroy(cr);
        if (cs == CAIRO_STATUS_SUCCESS && fmt == GLS_PLOT_PNG) {
            const gls_status ps = gls__png_write_surface(surf, o.fp);
            cs = ps == GLS_OK       ? CAIRO_STATUS_SUCCESS
                 : ps == GLS_ENOMEM ? CAIRO_STATUS_NO_MEMORY
                                    : CAIRO_STATUS_WRITE_ERROR;
        }
        cairo_surface_finish(surf);
        if (cs == CAIRO_STATUS_SUCCESS)
            cs = cairo_surface_status(surf);
    }
    if (surf)
        cairo_surface_destroy(surf);
    if (cs != CAIRO_STATUS_SUCCESS) {
        gls_output_abort(&o);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot draw %s: %s", path,
                     cairo_status_to_string(cs));
        return cs == CAIRO_STATUS_NO_MEMORY ? GLS_ENOMEM : GLS_EIO;
    }
    return gls_output_commit(&o, diag);
#endif
}

gls_status gls_figure_save(const gls_figure *f, const char *dir,
                           unsigned formats, gls_output_batch *batch,
                           gls_diag *diag)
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
        const gls_status st = gls_figure_write(f, path, order[k], batch, diag);
        free(path);
        if (st != GLS_OK)
            return st;
    }
    return GLS_OK;
}
