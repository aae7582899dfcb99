/* The report's own figures (glissando/plot_record.h) on the public
 * figure API: the glottal area waveform and Q(t) (and q_asym(t)). */
#include "glissando/plot_record.h"

#include <math.h>
#include <stdio.h>

/* Okabe-Ito colours, as the seed's figures. */
#define C_BLACK 0x000000u
#define C_BLUE 0x0072B2u
#define C_VERMILLION 0xD55E00u
#define C_GREEN 0x009E73u

#define TRY(expr)                                                             \
    do {                                                                      \
        if (st == GLS_OK)                                                     \
            st = (expr);                                                      \
    } while (0)

static gls_style line_of(unsigned rgb, double width, gls_dash dash)
{
    gls_style s = gls_style_line(rgb);
    s.width_px = width;
    s.dash = dash;
    return s;
}

gls_status gls_plot_area(const gls_plot_area_data *d, gls_figure **out,
                         gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!d->t_s || !d->area || d->n < 2 || !(d->t_s[d->n - 1] > d->t_s[0])) {
        gls_diag_set(diag, "area figure: needs at least two samples at "
                     "increasing times");
        return GLS_ENODATA;
    }
    const double t0 = d->t_s[0], t1 = d->t_s[d->n - 1];
    const double len = fmin(d->zoom_len_s > 0.0 ? d->zoom_len_s : 0.025, t1 - t0);
    char ylabel[64], ztitle[96];
    snprintf(ylabel, sizeof ylabel, "area%s%s%s", d->unit ? " (" : "",
             d->unit ? d->unit : "", d->unit ? ")" : "");
    snprintf(ztitle, sizeof ztitle, "b) The first %.0f ms", len * 1e3);
    gls_figure *f = NULL;
    gls_status st = gls_figure_alloc(&f, 2, d->title ? d->title
                                     : "Glottal area waveform", GLS_PLOT_NAME_AREA);
    TRY(gls_figure_caption(f, d->caption));
    TRY(gls_figure_panel(f, 0, "a) The whole recording", "time (ms)", ylabel, NULL));
    TRY(gls_figure_panel(f, 1, ztitle, "time (ms)", ylabel, NULL));
    TRY(gls_figure_xrange(f, 1, t0 * 1e3, (t0 + len) * 1e3));
    const gls_style sa = line_of(C_BLACK, 1.6, GLS_DASH_SOLID);
    const gls_style sl = line_of(C_BLUE, 1.0, GLS_DASH_SOLID);
    const gls_style sr = line_of(C_VERMILLION, 1.0, GLS_DASH_DASHED);
    for (size_t p = 0; p < 2; p++) {
        TRY(gls_figure_add_series_scaled(f, p, p ? NULL : "glottal area", d->t_s,
                                         d->area, d->n, 1e3, 1.0, &sa));
        if (d->left && d->right) {
            TRY(gls_figure_add_series_scaled(f, p, p ? NULL : "left part",
                                             d->t_s, d->left, d->n, 1e3, 1.0, &sl));
            TRY(gls_figure_add_series_scaled(f, p, p ? NULL : "right part",
                                             d->t_s, d->right, d->n, 1e3, 1.0, &sr));
        }
    }
    if (st != GLS_OK) {
        gls_figure_free(f);
        return st;
    }
    *out = f;
    return GLS_OK;
}

gls_status gls_plot_tension(const gls_plot_tension_data *d, gls_figure **out,
                            gls_diag *diag)
{
    if (!d || !out)
        return GLS_EINVAL;
    *out = NULL;
    if (!d->t_s || !d->q || d->n == 0) {
        gls_diag_set(diag, "tension figure: needs the frames' times and Q");
        return GLS_ENODATA;
    }
    gls_figure *f = NULL;
    gls_status st = gls_figure_alloc(&f, 1, d->title ? d->title
                                     : "Tension factor Q(t)", GLS_PLOT_NAME_TENSION);
    TRY(gls_figure_caption(f, d->caption));
    TRY(gls_figure_panel(f, 0, "Q per analysis frame (k = k0 Q, m = m0 / Q)",
                         "time (ms)", "Q", d->q_asym ? "q_asym = Q_right / Q" : NULL));
    gls_style sq = line_of(C_BLUE, 2.4, GLS_DASH_SOLID);
    sq.mark = GLS_MARK_DOT;
    sq.mark_px = 5.0;
    gls_style sqr = line_of(C_VERMILLION, 2.4, GLS_DASH_DASHED);
    sqr.mark = GLS_MARK_DOT;
    sqr.mark_px = 5.0;
    const gls_style bq = line_of(C_BLUE, 1.0, GLS_DASH_DOTTED);
    const gls_style bqr = line_of(C_VERMILLION, 1.0, GLS_DASH_DOTTED);
    TRY(gls_figure_add_series_scaled(f, 0, d->q_right ? "Q (left)" : "Q",
                                     d->t_s, d->q, d->n, 1e3, 1.0, &sq));
    if (d->q_lo && d->q_hi) {
        TRY(gls_figure_add_series_scaled(f, 0, "Q band", d->t_s, d->q_lo, d->n,
                                         1e3, 1.0, &bq));
        TRY(gls_figure_add_series_scaled(f, 0, NULL, d->t_s, d->q_hi, d->n,
                                         1e3, 1.0, &bq));
    }
    if (d->q_right)
        TRY(gls_figure_add_series_scaled(f, 0, "Q (right)", d->t_s, d->q_right,
                                         d->n, 1e3, 1.0, &sqr));
    if (d->q_right && d->q_right_lo && d->q_right_hi) {
        TRY(gls_figure_add_series_scaled(f, 0, "Q (right) band", d->t_s,
                                         d->q_right_lo, d->n, 1e3, 1.0, &bqr));
        TRY(gls_figure_add_series_scaled(f, 0, NULL, d->t_s, d->q_right_hi,
                                         d->n, 1e3, 1.0, &bqr));
    }
    if (d->q_asym) {
        /* q_asym on the right axis, its band dotted about it */
        gls_style sa = line_of(C_GREEN, 1.6, GLS_DASH_SOLID);
        gls_style ba = line_of(C_GREEN, 1.0, GLS_DASH_DOTTED);
        sa.y2 = ba.y2 = 1;
        TRY(gls_figure_add_series_scaled(f, 0, "q_asym", d->t_s, d->q_asym, d->n, 1e3,
                                         1.0, &sa));
        if (d->q_asym_lo && d->q_asym_hi) {
            TRY(gls_figure_add_series_scaled(f, 0, "q_asym band", d->t_s, d->q_asym_lo,
                                             d->n, 1e3, 1.0, &ba));
            TRY(gls_figure_add_series_scaled(f, 0, NULL, d->t_s, d->q_asym_hi, d->n,
                                             1e3, 1.0, &ba));
        }
    }
    if (st != GLS_OK) {
        gls_figure_free(f);
        return st;
    }
    *out = f;
    return GLS_OK;
}
