/* glissando — documents: a multi-page A4 PDF of headings, paragraphs,
 * tables and images, laid out top to bottom with page breaks where the
 * next block does not fit, drawn with cairo (as the figures are). The
 * report of a recording (glissando report, run) is one.
 *
 * A page is A4 portrait (595.28 x 841.89 pt) with 48 pt margins; text in
 * DejaVu Sans (headings 14 pt, text 9.5 pt); every page carries a footer
 * with the document's title and its page number. Images are PNG files
 * placed at the text width (or smaller, two to a page), so a figure in the
 * document is the very PNG written beside it.
 *
 * Built without cairo every function returns GLS_EUNSUPPORTED. The
 * library never prints. */
#ifndef GLISSANDO_DOC_H
#define GLISSANDO_DOC_H

#include <stddef.h>

#include "glissando/output.h"
#include "glissando/plot.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gls_doc gls_doc;

typedef struct {
    const char *title;   /* the PDF's title and every page's footer */
    const char *subject; /* the PDF's subject, or NULL */
    /* The PDF's creation date, "YYYY-MM-DDThh:mm:ssZ", or NULL: the
     * environment's SOURCE_DATE_EPOCH if set, else the time of writing
     * (cairo's), in which case two documents of the same content differ. */
    const char *date;
    /* The batch the PDF joins (glissando/output.h: renamed into place
     * when the batch ends); NULL: by gls_doc_close. */
    gls_output_batch *batch;
} gls_doc_options;

/* Returns the options: no title, subject, date or batch. */
gls_doc_options gls_doc_default_options(void);

/* Starts a document to be written to path (through a temporary file, renamed
 * only by gls_doc_close, or when o's batch ends) in *out, its first page
 * begun. o may be NULL for the defaults. Returns GLS_OK, GLS_EINVAL, GLS_EIO
 * (diag says why), GLS_ENOMEM or GLS_EUNSUPPORTED (no cairo). Pair with
 * gls_doc_close or gls_doc_abort. */
gls_status gls_doc_open(gls_doc **out, const char *path,
                        const gls_doc_options *o, gls_diag *diag);

/* Adds a section heading (one line, bold), drawn with the block that
 * follows it (on a new page together with it when that does not fit).
 * Returns GLS_OK, GLS_EINVAL or GLS_ENOMEM. */
gls_status gls_doc_heading(gls_doc *d, const char *text);

/* Adds text wrapped at the text width ('\n' starts a new line; a word
 * longer than a line is broken). Returns GLS_OK or GLS_EINVAL. */
gls_status gls_doc_paragraph(gls_doc *d, const char *text);

/* Adds a table of rows x cols cells (row-major, NULL for empty), the
 * first row bold and underlined if header is non-zero, each column as
 * wide as its widest cell (narrowed in proportion, its cells wrapped,
 * when the table is wider than the text), rows split over pages.
 * Returns GLS_OK or GLS_EINVAL. */
gls_status gls_doc_table(gls_doc *d, size_t rows, size_t cols,
                         const char *const *cells, int header);

/* Adds the PNG at png_path at the text width (smaller if it would be
 * taller than half a page with a heading and caption, so that two
 * figures share a page), on a new page if it does not fit the rest of
 * this one, with a caption under it (NULL: none). Returns GLS_OK,
 * GLS_EINVAL, GLS_EIO with diag when the PNG cannot be read. */
gls_status gls_doc_image(gls_doc *d, const char *png_path,
                         const char *caption, gls_diag *diag);

/* Adds the figure f (glissando/plot.h) as gls_doc_image places a PNG of
 * it, drawn as vectors: sharp at any zoom, and no image to compress.
 * Returns GLS_OK, GLS_EINVAL, or GLS_ENODATA with diag for a figure with
 * a panel without data. */
gls_status gls_doc_figure(gls_doc *d, const gls_figure *f, const char *caption,
                          gls_diag *diag);

/* Ends the page (the next block starts a new one, unless the page is
 * still empty). Returns GLS_OK or GLS_EINVAL. */
gls_status gls_doc_page_break(gls_doc *d);

/* Returns the number of pages begun so far. */
size_t gls_doc_pages(const gls_doc *d);

/* Finishes the document, renames it into place and frees d. Returns
 * GLS_OK, or GLS_EIO / GLS_ENOMEM with diag when drawing or writing
 * failed (nothing is left behind then). */
gls_status gls_doc_close(gls_doc *d, gls_diag *diag);

/* Discards the document (no file written) and frees d; NULL is
 * allowed. */
void gls_doc_abort(gls_doc *d);

#ifdef __cplusplus
}
#endif

#endif
