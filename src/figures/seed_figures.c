/* The seed paper's figures (see glissando/plot.h; docs/figures.md), built
 * from SI arrays on the public figure API alone: trajectories (Figs. 1,
 * 4), f0, mass and tension, pressure (Fig. 5), fit (Fig. 6), truth
 * against estimate (Fig. 3) and a simulation. */
#include "glissando/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/invert.h"
#include "glissando/model.h"
#include "glissando/signal.h"

/* Okabe-Ito colours (distinguishable with colour-vision deficiencies). */
#define C_BLACK 0x000000u
#define C_BLUE 0x0072B2u
#define C_VERMILLION 0xD55E00u
#define C_GREEN 0x009E73u
#define C_ORANGE 0xE69F00u

static gls_style style_with(unsigned rgb, double width, gls_dash dash)
{
    gls_style s = gls_style_line(rgb);
    s.width_px = width;
    s.dash = dash;
    return s;
}

#define CM_H2O "cm H\xE2\x82\x82O"  /* cm H2O with a subscript two */
#define EN_DASH "\xE2\x80\x93"
#define MIDDOT "\xC2\xB7"
#define SUP2 "\xC2\xB2"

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

/* Gives panel i's y axis a span of at least min_span (in the values'
 * units times vs) about the data of the nx arrays x[j] of n[j] values
 * (NULL ones skipped), so that a short clip's 0.5 % wobble does not fill
 * the axis. */
static gls_status min_y_span_of(gls_figure *f, size_t i,
                                const double *const *x, const size_t *n,
                                size_t nx, double vs, double min_span)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; j < nx; j++)
        for (size_t k = 0; x[j] && k < n[j]; k++)
            if (isfinite(x[j][k] * vs)) {
                lo = fmin(lo, x[j][k] * vs);
                hi = fmax(hi, x[j][k] * vs);
            }
    if (!(hi >= lo) || hi - lo >= min_span)
        return GLS_OK;
    const double mid = 0.5 * (lo + hi);
    return gls_figure_yrange(f, i, 0, mid - 0.5 * min_span, mid + 0.5 * min_span);
}

/* min_y_span_of for a (na values) and b (nb); either may be NULL. */
static gls_status min_y_span2(gls_figure *f, size_t i, const double *a,
                              size_t na, const double *b, size_t nb,
                              double vs, double min_span)
{
    const double *const x[2] = {a, b};
    const size_t n[2] = {na, nb};
    return min_y_span_of(f, i, x, n, 2, vs, min_span);
}

/* min_y_span2 for two series on one grid of n. */
static gls_status min_y_span(gls_figure *f, size_t i, const double *a,
                             const double *b, size_t n, double vs,
                             double min_span)
{
    return min_y_span2(f, i, a, n, b, n, vs, min_span);
}

/* The smallest f0 span drawn: 12 % of the mean f0 (two semitones), and the
 * smallest Ps span, 2 cm H2O: changes below these are within what the
 * inversion resolves on a short clip. */
#define F0_MIN_SPAN_FRACTION 0.12
#define PS_MIN_SPAN_CMH2O 2.0

static double mean_finite(const double *x, size_t n)
{
    double s = 0.0;
    size_t m = 0;
    for (size_t k = 0; x && k < n; k++)
        if (isfinite(x[k])) {
            s += x[k];
            m++;
        }
    return m ? s / (double)m : NAN;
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
    return gls_figure_add_series_scaled(f, i, label, t, v, n, ts, vs, st);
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

/* A curve of a few points (an analysis of a short clip: one frame per
 * cycle, perhaps one) gets a marker on each, so that even one point
 * shows. */
static void few_marks(gls_style *st, const gls_plot_curve *c)
{
    if (c->n <= 40) {
        st->mark = GLS_MARK_DOT;
        st->mark_px = 12.0;
        st->mark_every = 1;
    }
}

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
    const int with_edge = has_curve(&d->edge[0]) || has_curve(&d->edge[1]);
    const int with_f0 = has_curve(&d->f0[0]) || has_curve(&d->f0[1]);
    const int with_env = has_curve(&d->env[0]) || has_curve(&d->env[1]);
    if (!with_edge && !with_env) {
        gls_diag_set(diag, "trajectories figure: no left or right trajectory "
                     "or envelope");
        return GLS_ENODATA;
    }
    double span = 0.0;
    for (int side = 0; side < 2; side++)
        span = fmax(span, curve_span(with_edge ? &d->edge[side] : &d->env[side]));
    const time_unit tu = pick_time_unit(span);
    /* Metres shown in mm; a full-scale signal (EGG) as it is. */
    const double vs = d->full_scale ? 1.0 : 1e3;
    const char *what = d->full_scale ? "Signal" : "Vocal-fold edge trajectories";
    char title[128], ptitle[96];
    if (d->title)
        snprintf(title, sizeof title, "%s", d->title);
    else if (!with_edge)
        snprintf(title, sizeof title, "Envelopes of the %s",
                 d->full_scale ? "signal" : "vocal-fold edge trajectories");
    else
        snprintf(title, sizeof title, "%s%s", what,
                 !with_env        ? ""
                 : d->full_scale ? " with its envelope"
                                 : " with their envelopes");
    snprintf(ptitle, sizeof ptitle, "%s%s%s", with_f0 ? "a) " : "",
             d->full_scale ? "Signal" : "Edge distance from the midline",
             with_edge ? "" : ": envelope");
    gls_figure *fig = NULL;
    TRY(gls_figure_alloc(&fig, with_f0 ? 2 : 1, title,
                         GLS_PLOT_NAME_TRAJECTORIES));
    TRY(gls_figure_panel(fig, 0, ptitle, tu.label,
                         d->full_scale ? "signal (full scale)" : "distance (mm)",
                         NULL));
    TRY(gls_figure_share_x(fig, 1));
    const unsigned col[2] = {C_BLUE, C_VERMILLION};
    /* Left first and wider, right narrower on top: a symmetric pair
     * shows both colours. */
    for (int side = 0; side < 2; side++) {
        gls_style st = style_with(col[side], side ? 1.2 : 2.2, GLS_DASH_SOLID);
        TRY(add_curve(fig, 0, side_name(side), &d->edge[side], tu.scale, vs,
                      &st));
    }
    for (int side = 0; side < 2; side++) {
        char label[48];
        snprintf(label, sizeof label, "%s envelope", side_name(side));
        gls_style st = style_with(side ? 0x8A3B00u : 0x003F66u, 2.6,
                                  side ? GLS_DASH_DOTTED : GLS_DASH_DASHED);
        few_marks(&st, &d->env[side]);
        TRY(add_curve(fig, 0, label, &d->env[side], tu.scale, vs, &st));
    }
    if (with_f0) {
        TRY(gls_figure_panel(fig, 1, d->full_scale
                                         ? "b) Fundamental frequency"
                                         : "b) Fundamental frequency of each side",
                             tu.label, "f0 (Hz)", NULL));
        for (int side = 0; side < 2; side++) {
            char label[48];
            snprintf(label, sizeof label, "f0 %s", side_name(side));
            gls_style st = style_with(col[side], 2.2,
                                      side ? GLS_DASH_DASHED : GLS_DASH_SOLID);
            few_marks(&st, &d->f0[side]);
            TRY(add_curve(fig, 1, label, &d->f0[side], tu.scale, 1.0, &st));
        }
        /* As the f0 figure: a span of at least 12 % of the mean f0. */
        const gls_plot_curve *f0 = d->f0;
        const double f0_mean = has_curve(&f0[0]) ? mean_finite(f0[0].v, f0[0].n)
                                                 : mean_finite(f0[1].v, f0[1].n);
        if (isfinite(f0_mean))
            TRY(min_y_span2(fig, 1, has_curve(&f0[0]) ? f0[0].v : NULL, f0[0].n,
                            has_curve(&f0[1]) ? f0[1].v : NULL, f0[1].n, 1.0,
                            F0_MIN_SPAN_FRACTION * f0_mean));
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
    const int sides = d->f0_side_hz[0] || d->f0_side_hz[1];
    if (!d->f0_exp_hz && !d->f0_model_hz && !sides) {
        gls_diag_set(diag, "f0 figure: neither the recording's nor the "
                     "model's f0 is given");
        return GLS_ENODATA;
    }
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const time_unit tu = pick_time_unit(curve_span(&c));
    gls_figure *fig = NULL;
    const char *title = d->title ? d->title
                        : d->f0_exp_hz || d->f0_model_hz
                            ? "Pitch: recording against the fitted model"
                            : "Pitch of each side of the recording";
    TRY(gls_figure_alloc(&fig, 1, title, GLS_PLOT_NAME_F0));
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
    const unsigned col[2] = {C_BLUE, C_VERMILLION};
    for (int side = 0; side < 2; side++) {
        char label[32];
        snprintf(label, sizeof label, "%s f0", side_name(side));
        gls_style st = style_with(col[side], 2.2,
                                  side ? GLS_DASH_DASHED : GLS_DASH_SOLID);
        st.mark = GLS_MARK_PLUS;
        st.mark_px = 9.0;
        st.mark_every = every_for(d->n, 80);
        TRY(add_scaled(fig, 0, label, d->t_s, d->f0_side_hz[side], d->n,
                       tu.scale, 1.0, &st));
    }
    /* The span about every f0 drawn: the recording's and the model's, or
     * the two sides'. */
    const double *a = d->f0_exp_hz || d->f0_model_hz ? d->f0_exp_hz
                                                      : d->f0_side_hz[0];
    const double *b = d->f0_exp_hz || d->f0_model_hz ? d->f0_model_hz
                                                      : d->f0_side_hz[1];
    const double f0_mean = mean_finite(a ? a : b, d->n);
    if (isfinite(f0_mean))
        TRY(min_y_span(fig, 0, a, b, d->n, 1.0, F0_MIN_SPAN_FRACTION * f0_mean));
    *out = fig;
    return GLS_OK;
}

/* The right side's m1 = m0 / Q_right and k1 = k0 Q_right (dashed), into
 * panel 0 of fig; m and k are scratch for d->n values. */
static gls_status add_right_mass_tension(gls_figure *fig, const gls_plot_params_data *d,
                                         double *m, double *k, double tscale)
{
    const gls_model_params p0 = gls_model_params_standard();
    for (size_t i = 0; i < d->n; i++) {
        m[i] = p0.m1_kg / d->q_right[i];
        k[i] = p0.k1_n_per_m * d->q_right[i];
    }
    gls_style sm = style_with(C_BLUE, 1.8, GLS_DASH_DOTTED);
    gls_style sk = style_with(C_VERMILLION, 1.8, GLS_DASH_DOTTED);
    sk.y2 = 1;
    gls_status st = add_scaled(fig, 0, "m1(t) right", d->t_s, m, d->n, tscale, 1e3, &sm);
    if (st == GLS_OK)
        st = add_scaled(fig, 0, "k1(t) right (k0 Q_right)", d->t_s, k, d->n, tscale, 1.0,
                        &sk);
    return st;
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
    char ptitle[128] = "Mass and stiffness";
    if (d->rest_known && isfinite(d->rest_opening_m2) && isfinite(d->rest_opening_a02_m2) &&
        d->rest_opening_a02_m2 != d->rest_opening_m2)
        snprintf(ptitle, sizeof ptitle,
                 "Mass and stiffness; rest openings a01 = %.2f, a02 = %.2f mm" SUP2 " (%s)",
                 d->rest_opening_m2 * 1e6, d->rest_opening_a02_m2 * 1e6,
                 d->rest_fitted == 1 ? "fitted" : d->rest_fitted == 2 ? "the standard, matched" : "as given");
    else if (d->rest_known && isfinite(d->rest_opening_m2))
        snprintf(ptitle, sizeof ptitle,
                 "Mass and stiffness; rest opening a0 = %.2f mm" SUP2 " (%s), "
                 "edge at rest %.3f mm", d->rest_opening_m2 * 1e6,
                 d->rest_fitted == 1 ? "fitted" : d->rest_fitted == 2 ? "the standard, matched" : "as given",
                 0.5 * d->rest_opening_m2 / p0.l_m * 1e3);
    if (st == GLS_OK)
        st = gls_figure_panel(fig, 0, ptitle, tu.label,
                              "mass m1 (g)", "stiffness k1 (N/m)");
    if (st == GLS_OK)
        st = gls_figure_axis_color(fig, 0, 0, C_BLUE);
    if (st == GLS_OK)
        st = gls_figure_axis_color(fig, 0, 1, C_VERMILLION);
    gls_style sm = style_with(C_BLUE, 2.6, GLS_DASH_SOLID);
    gls_style sk = style_with(C_VERMILLION, 2.6, GLS_DASH_SOLID);
    sk.y2 = 1;
    if (st == GLS_OK)
        st = add_scaled(fig, 0, d->q_right ? "m1(t) left" : "m1(t)", d->t_s, m, d->n,
                        tu.scale, 1e3, &sm);
    if (st == GLS_OK)
        st = add_scaled(fig, 0, d->q_right ? "k1(t) left" : "k1(t)", d->t_s, k, d->n,
                        tu.scale, 1.0, &sk);
    if (st == GLS_OK && d->q_right)
        st = add_right_mass_tension(fig, d, m, k, tu.scale);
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

/* The smallest span of the Ps / mean axis: a quarter of the mean, as
 * PS_MIN_SPAN_CMH2O is of a typical 8 cm H2O. */
#define PS_REL_MIN_SPAN 0.25

/* What the pressure figure draws: Ps in cm H2O, or Ps over its mean where
 * the absolute scale is only a prior (SPEC section 1, "Scale"). */
typedef struct {
    const double *v, *lo, *hi; /* the curve and its band (NULL: none) */
    const double *mean;        /* its sliding mean as given, or NULL */
    double k;                  /* display units per SI unit */
    double min_span;           /* of the axis, display units */
    int rel;                   /* non-zero: Ps / mean */
} ps_view;

static int scale_is_prior(int source)
{
    return source == GLS_PS_SCALE_LENGTH || source == GLS_PS_SCALE_PRIOR;
}

static ps_view pick_ps_view(const gls_plot_params_data *d)
{
    ps_view v = {d->ps_pa, d->ps_lo_pa, d->ps_hi_pa, d->ps_mean_pa,
                 1.0 / GLS_PA_PER_CMH2O, PS_MIN_SPAN_CMH2O, 0};
    if (d->ps_rel && scale_is_prior(d->ps_scale_source))
        v = (ps_view){d->ps_rel, d->ps_rel_lo, d->ps_rel_hi, NULL, 1.0,
                      PS_REL_MIN_SPAN, 1};
    if (!v.lo || !v.hi)
        v.lo = v.hi = NULL;
    return v;
}

/* The scale in words, ASCII without parentheses as every caption. */
static const char *scale_words(int source)
{
    switch (source) {
    case GLS_PS_SCALE_REFERENCE:
        return "a measured reference pressure";
    case GLS_PS_SCALE_STATED:
        return "the recording's stated tissue";
    case GLS_PS_SCALE_LENGTH:
        return "the fold-length prior";
    default:
        return "SH95's tissue, the prior range of human folds";
    }
}

/* The pressure figure's caption: the scale Ps is on, then d->caption. */
static void pressure_caption(const gls_plot_params_data *d, const ps_view *v,
                             char *buf, size_t cap)
{
    const char *rest = d->caption ? d->caption : "";
    const char *sep = d->caption && d->ps_scale_source ? "; " : "";
    const double lo = d->ps_scale_range[0], hi = d->ps_scale_range[1];
    char range[64] = "";
    if (lo > 0.0 && isfinite(lo) && isfinite(hi) && hi > 1.001 * lo)
        snprintf(range, sizeof range, ", x%.2g-%.2g at 95 %%", lo, hi);
    else if (lo > 0.0 && isfinite(hi) && hi > 0.0)
        snprintf(range, sizeof range, ", exact");
    const char *words = scale_words(d->ps_scale_source);
    if (!d->ps_scale_source)
        snprintf(buf, cap, "%s", rest);
    else if (scale_is_prior(d->ps_scale_source))
        snprintf(buf, cap, "Absolute Ps not known: on %s%s, mean %.2g cm H2O%s%s%s",
                 words, range, mean_finite(d->ps_pa, d->n) / GLS_PA_PER_CMH2O,
                 v->rel ? "; the curve is Ps over its mean" : "", sep, rest);
    else
        snprintf(buf, cap, "Ps scale: %s%s%s%s", words, range, sep, rest);
}

/* The panel title: what is drawn, and why the sliding mean is not. */
static void pressure_panel_title(const ps_view *v, int with_mean, double span,
                                 double window, char *buf, size_t cap)
{
    const char *what = v->rel ? "Ps over its mean" : "Subglottal pressure";
    if (with_mean)
        snprintf(buf, cap, "%s and its sliding mean", what);
    else
        snprintf(buf, cap, "%s (no sliding mean: the %.1f ms of frames are less "
                 "than two of its %.0f ms windows)", what, span * 1e3, window * 1e3);
}

/* The curve of v, its band (dotted, listed only where drawn) and its
 * sliding mean (NULL: none) into panel 0 of fig; the axis holds all. */
static gls_status pressure_series(gls_figure *fig, const gls_plot_params_data *d,
                                  const ps_view *v, const double *mean,
                                  const char *mlabel, double ts)
{
    gls_style sp = style_with(C_VERMILLION, 1.4, GLS_DASH_SOLID);
    sp.mark = GLS_MARK_DOT;
    sp.mark_px = 5.0;
    sp.mark_every = every_for(d->n, 150);
    const gls_style sm = style_with(C_BLACK, 3.0, GLS_DASH_SOLID);
    gls_style sb = style_with(C_VERMILLION, 1.0, GLS_DASH_DOTTED);
    if (d->n <= 40) {
        /* Few frames (a stationary fit has one): the band's ends marked,
         * so that a lone frame's band shows too. */
        sb.mark = GLS_MARK_PLUS;
        sb.mark_px = 9.0;
        sb.mark_every = 1;
    }
    gls_status st = add_scaled(fig, 0, v->rel ? "Ps(t) / mean" : "Ps(t)", d->t_s,
                               v->v, d->n, ts, v->k, &sp);
    if (st == GLS_OK && mean)
        st = add_scaled(fig, 0, mlabel, d->t_s, mean, d->n, ts, v->k, &sm);
    if (st == GLS_OK && v->lo)
        st = add_scaled(fig, 0, "95 % band", d->t_s, v->lo, d->n, ts, v->k, &sb);
    if (st == GLS_OK && v->hi)
        st = add_scaled(fig, 0, NULL, d->t_s, v->hi, d->n, ts, v->k, &sb);
    const double *const x[4] = {v->v, mean, v->lo, v->hi};
    const size_t n[4] = {d->n, d->n, d->n, d->n};
    if (st == GLS_OK)
        st = min_y_span_of(fig, 0, x, n, 4, v->k, v->min_span);
    return st;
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
    const ps_view v = pick_ps_view(d);
    const double window = d->ps_mean_window_s > 0.0 ? d->ps_mean_window_s
                                                    : GLS_PS_MEAN_WINDOW_S;
    const gls_plot_curve c = {d->n, d->t_s, d->t_s};
    const double span = curve_span(&c);
    /* On a clip shorter than the window the sliding mean is the clip's
     * mean, a flat line, and up to two windows it is little else (its
     * ends only lean towards the clip's ends): it says nothing about the
     * course of Ps, so it is drawn only when the frames span at least two
     * windows, and else the panel says why. */
    const int with_mean = span >= 2.0 * window;
    double *mean = NULL;
    const double *use_mean = with_mean ? v.mean : NULL;
    if (with_mean && !use_mean) {
        mean = malloc(d->n * sizeof *mean);
        if (!mean)
            return GLS_ENOMEM;
        if (gls_signal_sliding_mean(d->t_s, v.v, d->n, window, mean) != GLS_OK) {
            free(mean);
            gls_diag_set(diag, "pressure figure: frame times must increase");
            return GLS_EINVAL;
        }
        use_mean = mean;
    }
    const time_unit tu = pick_time_unit(span);
    char mlabel[64], ptitle[160], caption[2048];
    pressure_panel_title(&v, with_mean, span, window, ptitle, sizeof ptitle);
    if (v.mean)
        snprintf(mlabel, sizeof mlabel, "sliding mean");
    else
        snprintf(mlabel, sizeof mlabel, "sliding mean (%.0f ms)", window * 1e3);
    pressure_caption(d, &v, caption, sizeof caption);
    const char *title = d->title ? d->title
                        : v.rel ? "Subglottal pressure over its mean, "
                                  "Ps(t) / mean: absolute Ps not known"
                                : "Subglottal pressure Ps(t)";
    gls_figure *fig = NULL;
    gls_status st = gls_figure_alloc(&fig, 1, title, GLS_PLOT_NAME_PRESSURE);
    if (st == GLS_OK)
        st = gls_figure_panel(fig, 0, ptitle, tu.label,
                              v.rel ? "Ps / mean" : "Ps (" CM_H2O ")", NULL);
    if (st == GLS_OK)
        st = pressure_series(fig, d, &v, use_mean, mlabel, tu.scale);
    if (st == GLS_OK && caption[0])
        st = gls_figure_caption(fig, caption);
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
    const int asked = isfinite(d->zoom_start_s) || d->zoom_len_s > 0.0;
    double len = d->zoom_len_s > 0.0 ? d->zoom_len_s : GLS_PLOT_ZOOM_S;
    /* A zoom that shows (nearly) all of the recording would repeat panel
     * a): the default zoom is drawn on recordings longer than twice its
     * length, one asked for when it leaves out at least 1 % of the
     * recording. Short clips (real ones are 7 to 40 ms) get one panel. */
    const int zoom = asked ? len < 0.99 * (t1 - t0) : t1 - t0 > 2.0 * len;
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
    char atitle[96];
    snprintf(atitle, sizeof atitle, "%sWhole recording (%.*f ms)%s",
             zoom ? "a) " : "", t1 - t0 < 0.02 ? 1 : 0, (t1 - t0) * 1e3,
             zoom ? "" : ": short enough to need no zoom");
    const size_t panels = zoom ? 2 : 1;
    gls_figure *fig = NULL;
    TRY(gls_figure_alloc(&fig, panels, title, GLS_PLOT_NAME_FIT));
    TRY(gls_figure_panel(fig, 0, atitle, tu.label, "distance (mm)", NULL));
    if (zoom) {
        TRY(gls_figure_panel(fig, 1, ztitle, tu.label, "distance (mm)", NULL));
        TRY(gls_figure_add_xspan(fig, 0, "zoom", z0 * tu.scale,
                                 (z0 + len) * tu.scale, C_ORANGE, 0.22));
    }
    for (size_t i = 0; i < panels; i++) {
        gls_style e = style_with(C_BLACK, i ? 2.0 : 1.3, GLS_DASH_SOLID);
        e.alpha = 0.55;
        gls_style m = style_with(C_BLUE, i ? 2.4 : 1.3, GLS_DASH_SOLID);
        m.alpha = 0.9;
        const int two = d->exp_right_m && d->model_right_m;
        TRY(add_scaled(fig, i, two ? "recording left" : "recording", d->t_s, d->exp_m,
                       d->n, tu.scale, 1e3, &e));
        TRY(add_scaled(fig, i, two ? "model left" : "model", d->t_s, d->model_m, d->n,
                       tu.scale, 1e3, &m));
        if (two) {
            /* The right side in warm colours, dashed recording. */
            gls_style er = style_with(C_BLACK, i ? 1.6 : 1.0, GLS_DASH_DASHED);
            er.alpha = 0.45;
            gls_style mr = style_with(C_VERMILLION, i ? 2.0 : 1.1, GLS_DASH_SOLID);
            mr.alpha = 0.85;
            TRY(add_scaled(fig, i, "recording right", d->t_s, d->exp_right_m, d->n,
                           tu.scale, 1e3, &er));
            TRY(add_scaled(fig, i, "model right", d->t_s, d->model_right_m, d->n,
                           tu.scale, 1e3, &mr));
        }
    }
    if (zoom)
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

gls_status gls_plot_params_figures(const gls_plot_params_data *d, gls_figure *out[3],
                                   gls_diag *diag)
{
    if (!out)
        return GLS_EINVAL;
    out[0] = out[1] = out[2] = NULL;
    if (!d)
        return GLS_EINVAL;
    gls_status (*const build[3])(const gls_plot_params_data *, gls_figure **,
                                 gls_diag *) = {gls_plot_f0,
                                                gls_plot_mass_tension,
                                                gls_plot_pressure};
    const int wanted[3] = {d->f0_exp_hz || d->f0_model_hz ||
                               d->f0_side_hz[0] || d->f0_side_hz[1],
                           (d->m1_kg && d->k1_n_per_m) || d->q, d->ps_pa != NULL};
    int built = 0;
    gls_status st = GLS_OK;
    for (int k = 0; st == GLS_OK && k < 3; k++) {
        if (!wanted[k])
            continue;
        st = build[k](d, &out[k], diag);
        /* The pressure figure sets its own caption: the scale, then this. */
        if (st == GLS_OK && d->caption && k != 2)
            st = gls_figure_caption(out[k], d->caption);
        built += st == GLS_OK;
    }
    if (st == GLS_OK && !built) {
        gls_diag_set(diag, "no f0, Q or Ps to plot");
        st = GLS_ENODATA;
    }
    if (st != GLS_OK)
        for (int k = 0; k < 3; k++) {
            gls_figure_free(out[k]);
            out[k] = NULL;
        }
    return st;
}

gls_status gls_plot_save_params(const gls_plot_params_data *d, const char *dir,
                                unsigned formats, gls_output_batch *batch,
                                gls_diag *diag)
{
    if (!d || !dir)
        return GLS_EINVAL;
    gls_figure *figs[3];
    gls_status st = gls_plot_params_figures(d, figs, diag);
    for (int k = 0; k < 3; k++) {
        if (st == GLS_OK && figs[k])
            st = gls_figure_save(figs[k], dir, formats, batch, diag);
        gls_figure_free(figs[k]);
    }
    return st;
}


gls_status gls_plot_save_analysis(const gls_plot_analysis_data *d,
                                  const char *dir, unsigned formats,
                                  gls_output_batch *batch,
                                  gls_diag *diag)
{
    if (!d || !dir)
        return GLS_EINVAL;
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    gls_plot_params_data pd;
    memset(&pd, 0, sizeof pd);
    pd.n = d->n;
    pd.t_s = d->t_s;
    td.full_scale = d->full_scale;
    for (int side = 0; side < 2; side++) {
        td.edge[side] = d->signal[side];
        td.env[side] = (gls_plot_curve){d->n, d->t_s, d->env[side]};
        td.f0[side] = (gls_plot_curve){d->n, d->t_s, d->f0_hz[side]};
        pd.f0_side_hz[side] = d->f0_hz[side];
    }
    gls_figure *figs[2] = {NULL, NULL};
    gls_status st = GLS_OK;
    int written = 0;
    const int wanted[2] = {
        has_curve(&td.edge[0]) || has_curve(&td.edge[1]) ||
            has_curve(&td.env[0]) || has_curve(&td.env[1]),
        d->f0_hz[0] || d->f0_hz[1]};
    for (int k = 0; k < 2 && st == GLS_OK; k++) {
        if (!wanted[k])
            continue;
        st = k == 0 ? gls_plot_trajectories(&td, &figs[k], diag)
                    : gls_plot_f0(&pd, &figs[k], diag);
        if (st == GLS_OK && d->caption)
            st = gls_figure_caption(figs[k], d->caption);
        if (st == GLS_OK)
            st = gls_figure_save(figs[k], dir, formats, batch, diag);
        gls_figure_free(figs[k]);
        written += st == GLS_OK;
    }
    if (st == GLS_OK && !written) {
        gls_diag_set(diag, "no signal, envelope or f0 to plot");
        return GLS_ENODATA;
    }
    return st;
}
