/* Documents: paged A4 PDF with cairo (include/glissando/doc.h). */
#include "glissando/doc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/source_date.h"
#include "figures/figure_impl.h"
#include "glissando/output.h"

gls_doc_options gls_doc_default_options(void)
{
    gls_doc_options o = {NULL, NULL, NULL, NULL};
    return o;
}

#ifdef GLS_HAVE_CAIRO
#include <cairo-pdf.h>
#include <cairo.h>

/* A4 in points, the margins and the type sizes (pt). */
#define PAGE_W 595.28
#define PAGE_H 841.89
#define MARGIN 48.0
#define TEXT_W (PAGE_W - 2.0 * MARGIN)
#define BODY_BOTTOM (PAGE_H - MARGIN - 16.0) /* room for the footer */
#define SIZE_HEADING 14.0
#define SIZE_TEXT 9.5
#define SIZE_SMALL 8.0
#define LEAD 1.3 /* line height / type size */
#define CELL_PAD 4.0
#define FONT "DejaVu Sans"

struct gls_doc {
    gls_output out;
    cairo_surface_t *surf;
    cairo_t *cr;
    char *title;
    size_t pages;
    double y;      /* top of the next block */
    int empty;     /* nothing on the current page yet */
    int broken;    /* a page break asked for */
    char *heading; /* a heading not drawn yet: it goes with the next block */
};

static cairo_status_t write_stream(void *closure, const unsigned char *data,
                                   unsigned int length)
{
    FILE *fp = closure;
    return fwrite(data, 1, length, fp) == length ? CAIRO_STATUS_SUCCESS
                                                 : CAIRO_STATUS_WRITE_ERROR;
}

static void font(gls_doc *d, double size, int bold)
{
    cairo_select_font_face(d->cr, FONT, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD
                                : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(d->cr, size);
}

/* The footer of the page just filled, then a fresh page. */
static void next_page(gls_doc *d)
{
    char buf[64];
    font(d, SIZE_SMALL, 0);
    cairo_set_source_rgb(d->cr, 0.35, 0.35, 0.35);
    cairo_move_to(d->cr, MARGIN, PAGE_H - MARGIN + 4.0);
    cairo_show_text(d->cr, d->title);
    snprintf(buf, sizeof buf, "page %zu", d->pages);
    cairo_text_extents_t e;
    cairo_text_extents(d->cr, buf, &e);
    cairo_move_to(d->cr, PAGE_W - MARGIN - e.x_advance, PAGE_H - MARGIN + 4.0);
    cairo_show_text(d->cr, buf);
    cairo_set_source_rgb(d->cr, 0, 0, 0);
    cairo_show_page(d->cr);
    d->pages++;
    d->y = MARGIN;
    d->empty = 1;
    d->broken = 0;
}

/* Makes room for a block of height h: a new page when it does not fit
 * (or a break was asked for), unless the page is empty. */
static void room(gls_doc *d, double h)
{
    if (!d->empty && (d->broken || d->y + h > BODY_BOTTOM))
        next_page(d);
    d->empty = 0;
}

/* The start of the UTF-8 character after the one at p (at most end). */
static const char *utf8_next(const char *p, const char *end)
{
    if (p < end)
        p++;
    while (p < end && ((unsigned char)*p & 0xC0u) == 0x80u)
        p++;
    return p;
}

/* len shortened to fit cap - 1 bytes without cutting a UTF-8 character. */
static size_t utf8_fit(const char *s, size_t len, size_t cap)
{
    if (len < cap)
        return len;
    len = cap - 1;
    while (len > 0 && ((unsigned char)s[len] & 0xC0u) == 0x80u)
        len--;
    return len;
}

static double text_width(gls_doc *d, const char *s, size_t len)
{
    char buf[1024];
    len = utf8_fit(s, len, sizeof buf);
    memcpy(buf, s, len);
    buf[len] = '\0';
    cairo_text_extents_t e;
    cairo_text_extents(d->cr, buf, &e);
    return e.x_advance;
}

/* Splits text into lines no wider than width in the current font; calls
 * emit(user, start, len) for each when emit is not NULL. Returns the
 * number of lines (at least 1). */
static size_t wrap(gls_doc *d, const char *text, double width,
                   void (*emit)(gls_doc *, const char *, size_t, void *),
                   void *user)
{
    size_t lines = 0;
    const char *p = text;
    for (;;) {
        const char *nl = strchr(p, '\n');
        const char *end = nl ? nl : p + strlen(p);
        /* One paragraph line [p, end): greedy on spaces. */
        do {
            const char *line_end = p, *q = p;
            while (q < end) {
                const char *w = q;
                while (w < end && *w != ' ')
                    w++;
                if (text_width(d, p, (size_t)(w - p)) > width)
                    break;
                line_end = w;
                q = w < end ? w + 1 : w;
            }
            if (line_end == p && p < end) {
                /* A word wider than the line: as many characters as fit,
                 * whole UTF-8 sequences (a cut one is no string to cairo). */
                line_end = utf8_next(p, end);
                for (const char *n = utf8_next(line_end, end);
                     line_end < end && text_width(d, p, (size_t)(n - p)) <= width;
                     n = utf8_next(n, end))
                    line_end = n;
            }
            if (emit)
                emit(d, p, (size_t)(line_end - p), user);
            lines++;
            p = line_end;
            while (p < end && *p == ' ')
                p++;
        } while (p < end);
        if (!nl)
            break;
        p = nl + 1;
    }
    return lines ? lines : 1;
}

typedef struct {
    double x, y, lead;
} line_pen;

static void show_line(gls_doc *d, const char *s, size_t len, void *user)
{
    line_pen *pen = user;
    char buf[1024];
    len = utf8_fit(s, len, sizeof buf);
    memcpy(buf, s, len);
    buf[len] = '\0';
    cairo_move_to(d->cr, pen->x, pen->y);
    cairo_show_text(d->cr, buf);
    pen->y += pen->lead;
}

gls_status gls_doc_open(gls_doc **out, const char *path,
                        const gls_doc_options *o, gls_diag *diag)
{
    if (!out || !path)
        return GLS_EINVAL;
    *out = NULL;
    const gls_doc_options def = gls_doc_default_options();
    if (!o)
        o = &def;
    gls_doc *d = calloc(1, sizeof *d);
    if (!d)
        return GLS_ENOMEM;
    const char *title = o->title ? o->title : "";
    d->title = malloc(strlen(title) + 1);
    if (!d->title) {
        free(d);
        return GLS_ENOMEM;
    }
    strcpy(d->title, title);
    gls_status st = gls_output_open_in(&d->out, o->batch, path, diag);
    if (st != GLS_OK) {
        free(d->title);
        free(d);
        return st;
    }
    d->surf = cairo_pdf_surface_create_for_stream(write_stream, d->out.fp,
                                                  PAGE_W, PAGE_H);
    cairo_pdf_surface_set_metadata(d->surf, CAIRO_PDF_METADATA_CREATOR,
                                   "glissando");
    if (o->title)
        cairo_pdf_surface_set_metadata(d->surf, CAIRO_PDF_METADATA_TITLE,
                                       o->title);
    if (o->subject)
        cairo_pdf_surface_set_metadata(d->surf, CAIRO_PDF_METADATA_SUBJECT,
                                       o->subject);
    char env_date[32];
    const char *date = o->date ? o->date : gls_source_date(env_date, sizeof env_date);
    if (date)
        cairo_pdf_surface_set_metadata(d->surf, CAIRO_PDF_METADATA_CREATE_DATE,
                                       date);
    d->cr = cairo_create(d->surf);
    if (cairo_status(d->cr) != CAIRO_STATUS_SUCCESS) {
        gls_doc_abort(d);
        return GLS_ENOMEM;
    }
    d->pages = 1;
    d->y = MARGIN;
    d->empty = 1;
    *out = d;
    return GLS_OK;
}

#define HEADING_H (SIZE_HEADING * LEAD + 10.0)

/* Makes room for a block whose first part is h high, together with the
 * heading before it, if any, which is drawn now (a heading never ends a
 * page alone). */
static void begin_block(gls_doc *d, double h)
{
    if (!d->heading) {
        room(d, h);
        return;
    }
    room(d, HEADING_H + h);
    if (d->y > MARGIN)
        d->y += 6.0;
    font(d, SIZE_HEADING, 1);
    cairo_move_to(d->cr, MARGIN, d->y + SIZE_HEADING);
    cairo_show_text(d->cr, d->heading);
    d->y += HEADING_H - 6.0;
    free(d->heading);
    d->heading = NULL;
}

gls_status gls_doc_heading(gls_doc *d, const char *text)
{
    if (!d || !text)
        return GLS_EINVAL;
    if (d->heading) /* two headings in a row: the first one alone */
        begin_block(d, 0.0);
    d->heading = malloc(strlen(text) + 1);
    if (!d->heading)
        return GLS_ENOMEM;
    strcpy(d->heading, text);
    return GLS_OK;
}

gls_status gls_doc_paragraph(gls_doc *d, const char *text)
{
    if (!d || !text)
        return GLS_EINVAL;
    font(d, SIZE_TEXT, 0);
    const double lead = SIZE_TEXT * LEAD;
    line_pen pen = {MARGIN, 0.0, lead};
    /* Line by line, so that a long paragraph runs on to the next page. */
    const char *p = text;
    while (*p) {
        const char *nl = strchr(p, '\n');
        const size_t len = nl ? (size_t)(nl - p) : strlen(p);
        char *one = malloc(len + 1);
        if (!one)
            return GLS_ENOMEM;
        memcpy(one, p, len);
        one[len] = '\0';
        const size_t lines = wrap(d, one, TEXT_W, NULL, NULL);
        begin_block(d, (double)lines * lead);
        font(d, SIZE_TEXT, 0);
        pen.y = d->y + SIZE_TEXT;
        wrap(d, one, TEXT_W, show_line, &pen);
        d->y += (double)lines * lead;
        free(one);
        p = nl ? nl + 1 : p + len;
    }
    d->y += 0.4 * lead;
    return GLS_OK;
}

/* Column widths of a table: natural widths, narrowed in proportion to
 * the text width. */
static void table_widths(gls_doc *d, size_t rows, size_t cols,
                         const char *const *cells, int header, double *w)
{
    double total = 0.0;
    for (size_t c = 0; c < cols; c++) {
        w[c] = 0.0;
        for (size_t r = 0; r < rows; r++) {
            const char *s = cells[r * cols + c];
            font(d, SIZE_TEXT, header && r == 0);
            if (s)
                w[c] = fmax(w[c], text_width(d, s, strlen(s)) + 2.0 * CELL_PAD);
        }
        w[c] = fmax(w[c], 3.0 * CELL_PAD);
        total += w[c];
    }
    if (total > TEXT_W) {
        /* Narrow the wide columns first: each keeps at least its share. */
        const double fair = TEXT_W / (double)cols;
        double over = 0.0, wide = 0.0;
        for (size_t c = 0; c < cols; c++)
            if (w[c] > fair)
                wide += w[c] - fair;
        over = total - TEXT_W;
        for (size_t c = 0; c < cols; c++)
            if (w[c] > fair)
                w[c] -= over * (w[c] - fair) / wide;
    }
}

gls_status gls_doc_table(gls_doc *d, size_t rows, size_t cols,
                         const char *const *cells, int header)
{
    if (!d || !cells || rows == 0 || cols == 0 || cols > 64)
        return GLS_EINVAL;
    double w[64];
    table_widths(d, rows, cols, cells, header, w);
    const double lead = SIZE_TEXT * LEAD;
    for (size_t r = 0; r < rows; r++) {
        const int bold = header && r == 0;
        font(d, SIZE_TEXT, bold);
        size_t lines = 1;
        for (size_t c = 0; c < cols; c++) {
            const char *s = cells[r * cols + c];
            if (s && *s) {
                const size_t l = wrap(d, s, w[c] - 2.0 * CELL_PAD, NULL, NULL);
                lines = l > lines ? l : lines;
            }
        }
        const double h = (double)lines * lead + 2.0;
        begin_block(d, h);
        font(d, SIZE_TEXT, bold);
        double x = MARGIN;
        for (size_t c = 0; c < cols; c++) {
            const char *s = cells[r * cols + c];
            if (s && *s) {
                line_pen pen = {x + CELL_PAD, d->y + SIZE_TEXT, lead};
                wrap(d, s, w[c] - 2.0 * CELL_PAD, show_line, &pen);
            }
            x += w[c];
        }
        d->y += h;
        cairo_set_line_width(d->cr, bold ? 0.8 : 0.3);
        cairo_set_source_rgb(d->cr, bold ? 0.0 : 0.7, bold ? 0.0 : 0.7,
                             bold ? 0.0 : 0.7);
        cairo_move_to(d->cr, MARGIN, d->y - 1.0);
        cairo_line_to(d->cr, x, d->y - 1.0);
        cairo_stroke(d->cr);
        cairo_set_source_rgb(d->cr, 0, 0, 0);
    }
    d->y += 0.6 * lead;
    return GLS_OK;
}

/* Where a picture of iw x ih (px) goes with its caption: the text's width,
 * or less so that two such blocks fit a page; begins its block. Into *w
 * and *h its size (pt) at (MARGIN, d->y). */
static void place(gls_doc *d, double iw, double ih, const char *caption, double *w,
                  double *h)
{
    const double cap_h = caption ? SIZE_SMALL * LEAD * 2.0 + 4.0 : 4.0;
    *w = TEXT_W;
    *h = *w * ih / iw;
    /* Half a page with a heading and a caption: two figures to a page. */
    const double hmax = 0.5 * (BODY_BOTTOM - MARGIN) - cap_h - HEADING_H - 8.0;
    if (*h > hmax) {
        *h = hmax;
        *w = *h * iw / ih;
    }
    begin_block(d, *h + cap_h);
}

/* Below a picture of height h: its caption, and the space after. */
static void picture_caption(gls_doc *d, double h, const char *caption)
{
    d->y += h + 4.0;
    if (caption) {
        font(d, SIZE_SMALL, 0);
        const double lead = SIZE_SMALL * LEAD;
        line_pen pen = {MARGIN, d->y + SIZE_SMALL, lead};
        const size_t lines = wrap(d, caption, TEXT_W, show_line, &pen);
        d->y += (double)lines * lead + 4.0;
    }
    d->y += 6.0;
}

gls_status gls_doc_image(gls_doc *d, const char *png_path, const char *caption,
                         gls_diag *diag)
{
    if (!d || !png_path)
        return GLS_EINVAL;
    cairo_surface_t *img = cairo_image_surface_create_from_png(png_path);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        gls_diag_at(diag, png_path, 0, 0, NULL);
        gls_diag_set(diag, "cannot read the PNG %s: %s", png_path,
                     cairo_status_to_string(cairo_surface_status(img)));
        cairo_surface_destroy(img);
        return GLS_EIO;
    }
    const double iw = cairo_image_surface_get_width(img),
                 ih = cairo_image_surface_get_height(img);
    double w, h;
    place(d, iw, ih, caption, &w, &h);
    cairo_save(d->cr);
    cairo_rectangle(d->cr, MARGIN, d->y, w, h);
    cairo_clip(d->cr);
    cairo_translate(d->cr, MARGIN, d->y);
    cairo_scale(d->cr, w / iw, h / ih);
    cairo_set_source_surface(d->cr, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(d->cr), CAIRO_FILTER_GOOD);
    cairo_paint(d->cr);
    cairo_restore(d->cr);
    cairo_surface_destroy(img);
    picture_caption(d, h, caption);
    return GLS_OK;
}

gls_status gls_doc_figure(gls_doc *d, const gls_figure *f, const char *caption,
                          gls_diag *diag)
{
    if (!d || !f)
        return GLS_EINVAL;
    const double iw = GLS_PLOT_WIDTH_PX, ih = GLS_PLOT_HEIGHT_PX;
    double w, h;
    place(d, iw, ih, caption, &w, &h);
    cairo_save(d->cr);
    cairo_translate(d->cr, MARGIN, d->y);
    cairo_scale(d->cr, w / iw, h / ih);
    const gls_status st = gls__figure_render(f, d->cr);
    cairo_restore(d->cr);
    if (st != GLS_OK) {
        gls_diag_set(diag, "figure %s cannot be drawn: %s", gls_figure_name(f),
                     st == GLS_ENODATA ? "a panel without data" : "too many panels");
        return st;
    }
    picture_caption(d, h, caption);
    return GLS_OK;
}

gls_status gls_doc_page_break(gls_doc *d)
{
    if (!d)
        return GLS_EINVAL;
    if (!d->empty)
        d->broken = 1;
    return GLS_OK;
}

size_t gls_doc_pages(const gls_doc *d)
{
    return d ? d->pages : 0;
}

gls_status gls_doc_close(gls_doc *d, gls_diag *diag)
{
    if (!d)
        return GLS_EINVAL;
    if (d->heading)
        begin_block(d, 0.0);
    /* The last page's footer; next_page counts a page that is not begun. */
    next_page(d);
    d->pages--;
    cairo_status_t cs = cairo_status(d->cr);
    cairo_destroy(d->cr);
    d->cr = NULL;
    cairo_surface_finish(d->surf);
    if (cs == CAIRO_STATUS_SUCCESS)
        cs = cairo_surface_status(d->surf);
    cairo_surface_destroy(d->surf);
    d->surf = NULL;
    gls_status st = GLS_OK;
    if (cs != CAIRO_STATUS_SUCCESS) {
        gls_output_abort(&d->out);
        gls_diag_at(diag, d->out.path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write the document: %s",
                     cairo_status_to_string(cs));
        st = cs == CAIRO_STATUS_NO_MEMORY ? GLS_ENOMEM : GLS_EIO;
    } else {
        st = gls_output_commit(&d->out, diag);
    }
    free(d->title);
    free(d);
    return st;
}

void gls_doc_abort(gls_doc *d)
{
    if (!d)
        return;
    if (d->cr)
        cairo_destroy(d->cr);
    if (d->surf) {
        cairo_surface_finish(d->surf);
        cairo_surface_destroy(d->surf);
    }
    gls_output_abort(&d->out);
    free(d->heading);
    free(d->title);
    free(d);
}

#else /* no cairo */

gls_status gls_doc_open(gls_doc **out, const char *path,
                        const gls_doc_options *o, gls_diag *diag)
{
    (void)path;
    (void)o;
    if (out)
        *out = NULL;
    gls_diag_set(diag, "documents need cairo, and this glissando was built "
                       "without it; install libcairo2-dev and rebuild");
    return GLS_EUNSUPPORTED;
}

gls_status gls_doc_heading(gls_doc *d, const char *text)
{
    (void)d;
    (void)text;
    return GLS_EUNSUPPORTED;
}

gls_status gls_doc_paragraph(gls_doc *d, const char *text)
{
    (void)d;
    (void)text;
    return GLS_EUNSUPPORTED;
}

gls_status gls_doc_table(gls_doc *d, size_t rows, size_t cols,
                         const char *const *cells, int header)
{
    (void)d;
    (void)rows;
    (void)cols;
    (void)cells;
    (void)header;
    return GLS_EUNSUPPORTED;
}

gls_status gls_doc_image(gls_doc *d, const char *png_path, const char *caption,
                         gls_diag *diag)
{
    (void)d;
    (void)png_path;
    (void)caption;
    (void)diag;
    return GLS_EUNSUPPORTED;
}

gls_status gls_doc_figure(gls_doc *d, const gls_figure *f, const char *caption,
                          gls_diag *diag)
{
    (void)d;
    (void)f;
    (void)caption;
    (void)diag;
    return GLS_EUNSUPPORTED;
}

gls_status gls_doc_page_break(gls_doc *d)
{
    (void)d;
    return GLS_EUNSUPPORTED;
}

size_t gls_doc_pages(const gls_doc *d)
{
    (void)d;
    return 0;
}

gls_status gls_doc_close(gls_doc *d, gls_diag *diag)
{
    (void)d;
    (void)diag;
    return GLS_EUNSUPPORTED;
}

void gls_doc_abort(gls_doc *d)
{
    (void)d;
}

#endif
