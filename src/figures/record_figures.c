/* The report's own figures (glissando/plot_record.h) on the public
 * figure API: the glottal area waveform and Q(t) (and q_asym(t)). */
#include "glissando/plot_record.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of the finite values of v (n); NaN if none or out of
 * memory. */
static double median_finite(const double *v, size_t n)
{
    double *w = malloc(n * sizeof *w);
    size_t m = 0;
    for (size_t k = 0; w && k < n; k++)
        if (isfinite(v[k]))
            w[m++] = v[k];
    double med = NAN;
    if (m > 0) {
        qsort(w, m, sizeof *w, cmp_double);
        med = m % 2 ? w[m / 2] : 0.5 * (w[m / 2 - 1] + w[m / 2]);
    }
    free(w);
    return med;
}

/* The lowest (highest if hi) finite value of v (n; NULL: none); NaN if
 * none. */
static double extreme_finite(const double *v, size_t n, int hi)
{
    double e = NAN;
    for (size_t k = 0; v && k < n; k++)
        if (isfinite(v[k]) && (!isfinite(e) || (hi ? v[k] > e : v[k] < e)))
            e = v[k];
    return e;
}

/* One quantity of the tension figure (v with its band lo, hi) on panel p:
 * per frame, or as one value across the recording (d->constant), its
 * numbers then appended to text (cap) as "NAME V (95 %: LO-HI)". */
static gls_status add_quantity(gls_figure *f, size_t p, const gls_plot_tension_data *d,
                               const char *label, const char *name, const double *v,
                               const double *lo, const double *hi, const gls_style *sv,
                               const gls_style *sb, char *text, size_t cap)
{
    char band[96];
    snprintf(band, sizeof band, "%s: 95 %% interval", label);
    if (!d->constant) {
        gls_status st = gls_figure_add_series_scaled(f, p, label, d->t_s, v, d->n, 1e3, 1.0, sv);
        if (st == GLS_OK && lo && hi)
            st = gls_figure_add_series_scaled(f, p, band, d->t_s, lo, d->n, 1e3, 1.0, sb);
        if (st == GLS_OK && lo && hi)
            st = gls_figure_add_series_scaled(f, p, NULL, d->t_s, hi, d->n, 1e3, 1.0, sb);
        return st;
    }
    const double m = median_finite(v, d->n);
    const double l = lo && hi ? extreme_finite(lo, d->n, 0) : NAN;
    const double h = lo && hi ? extreme_finite(hi, d->n, 1) : NAN;
    double t0 = d->t0_s, t1 = d->t1_s;
    if (!(t1 > t0)) { /* no span given: the frames', at least 2 ms */
        t0 = extreme_finite(d->t_s, d->n, 0) - 1e-3;
        t1 = extreme_finite(d->t_s, d->n, 1) + 1e-3;
    }
    const double tx[2] = {t0, t1};
    gls_style line = *sv;
    line.mark = GLS_MARK_NONE;
    const double y[2] = {m, m}, yl[2] = {l, l}, yh[2] = {h, h};
    gls_status st = gls_figure_add_series_scaled(f, p, label, tx, y, 2, 1e3, 1.0, &line);
    if (st == GLS_OK && isfinite(l) && isfinite(h)) {
        st = gls_figure_add_series_scaled(f, p, band, tx, yl, 2, 1e3, 1.0, sb);
        if (st == GLS_OK)
            st = gls_figure_add_series_scaled(f, p, NULL, tx, yh, 2, 1e3, 1.0, sb);
    }
    const size_t len = strlen(text);
    if (isfinite(l) && isfinite(h))
        snprintf(text + len, cap - len, "%s%s %.3g (95 %%: %.3g\xE2\x80\x93%.3g)",
                 len ? ", " : "", name, m, l, h);
    else
        snprintf(text + len, cap - len, "%s%s %.3g (no interval)", len ? ", " : "", name, m);
    return st;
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
    const int asym = d->q_asym != NULL;
    gls_figure *f = NULL;
    const char *title = d->constant ? "Tension factor Q: one value for the recording"
                                    : "Tension factor Q(t)";
    gls_status st = gls_figure_alloc(&f, asym ? 2 : 1, d->title ? d->title : title,
                                     GLS_PLOT_NAME_TENSION);
    char caption[300];
    if (d->constant && !d->caption)
        snprintf(caption, sizeof caption, "The frames do not resolve a change (%s): each "
                 "quantity drawn as one value across the recording, the median over the "
                 "frames, dotted the widest of their 95 %% intervals",
                 d->constant_why ? d->constant_why : "a stationary fit");
    TRY(gls_figure_caption(f, d->caption ? d->caption : d->constant ? caption : NULL));
    gls_style sq = line_of(C_BLUE, 2.4, GLS_DASH_SOLID);
    sq.mark = GLS_MARK_DOT;
    sq.mark_px = 5.0;
    gls_style sqr = line_of(C_VERMILLION, 2.4, GLS_DASH_DASHED);
    sqr.mark = GLS_MARK_DOT;
    sqr.mark_px = 5.0;
    gls_style sa = line_of(C_GREEN, 2.0, GLS_DASH_SOLID);
    sa.mark = GLS_MARK_DOT;
    sa.mark_px = 5.0;
    const gls_style bq = line_of(C_BLUE, 1.0, GLS_DASH_DOTTED);
    const gls_style bqr = line_of(C_VERMILLION, 1.0, GLS_DASH_DOTTED);
    const gls_style ba = line_of(C_GREEN, 1.0, GLS_DASH_DOTTED);
    /* Each quantity on a panel and an axis of its own (no second y axis:
     * Q and q_asym are different numbers). The titles are set after the
     * series, with the numbers of a constant fit. */
    char qtext[200] = "", atext[120] = "";
    TRY(gls_figure_panel(f, 0, "a) Q", "time (ms)", "Q", NULL));
    TRY(add_quantity(f, 0, d, d->q_right ? "Q (left)" : "Q", d->q_right ? "left" : "Q",
                     d->q, d->q_lo, d->q_hi, &sq, &bq, qtext, sizeof qtext));
    if (d->q_right)
        TRY(add_quantity(f, 0, d, "Q (right)", "right", d->q_right, d->q_right_lo,
                         d->q_right_hi, &sqr, &bqr, qtext, sizeof qtext));
    if (asym) {
        TRY(gls_figure_panel(f, 1, "b) q_asym", "time (ms)", "q_asym", NULL));
        TRY(add_quantity(f, 1, d, "q_asym", "q_asym", d->q_asym, d->q_asym_lo,
                         d->q_asym_hi, &sa, &ba, atext, sizeof atext));
    }
    char ptitle[400];
    if (d->constant)
        snprintf(ptitle, sizeof ptitle, "a) Q%s %s", d->q_right ? ":" : "", qtext);
    else
        snprintf(ptitle, sizeof ptitle, "a) Q per analysis frame (k = k0 Q, m = m0 / Q)");
    TRY(gls_figure_panel(f, 0, ptitle, "time (ms)", "Q", NULL));
    if (asym) {
        if (d->constant)
            snprintf(ptitle, sizeof ptitle, "b) %s = Q_right / Q", atext);
        else
            snprintf(ptitle, sizeof ptitle, "b) q_asym = Q_right / Q per analysis frame");
        TRY(gls_figure_panel(f, 1, ptitle, "time (ms)", "q_asym", NULL));
    }
    if (st != GLS_OK) {
        gls_figure_free(f);
        return st;
    }
    *out = f;
    return GLS_OK;
}
