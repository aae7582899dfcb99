/* The inversion's measurements of the model against the recording (see
 * invert_impl.h). */
#include <math.h>
#include <stdlib.h>

#include "inversion/invert_impl.h"

/* The samples [lo, hi] of the recording around knot k and the lag search
 * span (samples) around the previous knot's lag. */
typedef struct {
    long lo, hi, span;
} lag_window;

/* The window at frame k of nk frames t_s for n samples at fs, f0_hz the
 * frame's f0. */
static lag_window frame_window(double fs, size_t n, const double *t_s,
                               size_t nk, size_t k, double f0_hz)
{
    const double period = 1.0 / f0_hz;
    double half = 1.25 * period;
    if (nk > 1) {
        const double spacing = k + 1 < nk ? t_s[k + 1] - t_s[k] : t_s[k] - t_s[k - 1];
        half = fmax(half, 0.5 * spacing);
    }
    const long c = lround(t_s[k] * fs);
    const long hw = lround(half * fs);
    lag_window win;
    win.lo = c - hw < 0 ? 0 : c - hw;
    win.hi = c + hw >= (long)n ? (long)n - 1 : c + hw;
    win.span = lround(0.5 * period * fs) + 1;
    return win;
}

static lag_window knot_window(const gls_invert_work *w, size_t k)
{
    const gls_invert_input *in = w->in;
    return frame_window(in->fs_hz, in->n, in->t_s, w->nk, k, gls__invert_knot_f0(w, k));
}

/* The lag (samples, with a parabolic sub-sample part) maximising the
 * normalised cross-correlation of recording and model over the window,
 * within win.span of prev_lag_s; returns 0 if no lag had a defined
 * correlation. *best_l is the integer lag. */
static int best_lag(double fs, const double *x, const double *model,
                    size_t n_model, lag_window win, double prev_lag_s,
                    double *lag, long *best_l_out)
{
    const long l0 = lround(prev_lag_s * fs) - win.span;
    const long l1 = lround(prev_lag_s * fs) + win.span;
    double best = -2.0, bm1 = NAN, bp1 = NAN;
    long best_l = 0;
    double corr_prev = NAN;
    for (long l = l0; l <= l1; l++) {
        double se = 0, sm = 0, see = 0, smm = 0, sem = 0;
        long cnt = 0;
        for (long i = win.lo; i <= win.hi; i++) {
            const long j = i + l;
            if (j < 0 || j >= (long)n_model)
                continue;
            const double e = x[i], m = model[j];
            se += e;
            sm += m;
            see += e * e;
            smm += m * m;
            sem += e * m;
            cnt++;
        }
        double r = -2.0;
        if (cnt > 4) {
            const double ve = see - se * se / (double)cnt;
            const double vm = smm - sm * sm / (double)cnt;
            if (ve > 0 && vm > 0)
                r = (sem - se * sm / (double)cnt) / sqrt(ve * vm);
        }
        if (r > best) {
            best = r;
            best_l = l;
            bm1 = corr_prev;
            bp1 = NAN;
        } else if (l == best_l + 1) {
            bp1 = r;
        }
        corr_prev = r;
    }
    if (best <= -1.5)
        return 0;
    double frac = 0.0;
    if (isfinite(bm1) && isfinite(bp1) && bm1 > -1.5 && bp1 > -1.5) {
        const double den = bm1 - 2.0 * best + bp1;
        if (den < 0.0)
            frac = 0.5 * (bm1 - bp1) / den;
    }
    *lag = (double)best_l + frac;
    *best_l_out = best_l;
    return 1;
}

/* Amplitude at knot k: regression slope of recording on model at integer
 * lag best_l, over the samples where the model is well open: near closure
 * the camera clips its noise at zero, which would bias the slope. Sets
 * w->amp_ratio[k] and the relative standard error w->amp_se[k]. */
/* The model at sample i + lag (samples; linear between samples), or NaN
 * outside it. With a whole lag it is the sample itself. */
static double model_at(const gls_invert_work *w, const double *model, long i,
                       double lag)
{
    const double fl = floor(lag);
    const long j = i + (long)fl;
    const double u = lag - fl;
    if (j < 0 || j >= (long)w->n_model || (u > 0.0 && j + 1 >= (long)w->n_model))
        return NAN;
    return u > 0.0 ? model[j] + u * (model[j + 1] - model[j]) : model[j];
}

static void amplitude(const gls_invert_work *w, const double *x,
                      const double *model, lag_window win, double lag,
                      double *ratio, double *se_out)
{
    double mmax = 0.0;
    for (long i = win.lo; i <= win.hi; i++) {
        const double m = model_at(w, model, i, lag);
        if (isfinite(m))
            mmax = fmax(mmax, m);
    }
    double se = 0, sm = 0, smm = 0, sem = 0, see = 0;
    long cnt = 0;
    for (long i = win.lo; i <= win.hi; i++) {
        const double m = model_at(w, model, i, lag);
        if (!(m >= 0.3 * mmax))
            continue;
        see += x[i] * x[i];
        se += x[i];
        sm += m;
        smm += m * m;
        sem += x[i] * m;
        cnt++;
    }
    const double vm = cnt > 4 ? smm - sm * sm / (double)cnt : 0.0;
    if (vm > 0.0) {
        const double a = (sem - se * sm / (double)cnt) / vm;
        const double ve = see - se * se / (double)cnt;
        const double ssr = fmax(0.0, ve - a * a * vm);
        *ratio = a;
        *se_out = sqrt(ssr / (double)(cnt - 2) / vm) / fabs(a);
    }
}

/* Each knot's lag is searched within half a period of the previous knot's
 * lag, which unwraps the phase. */
void gls__invert_measure_lags(gls_invert_work *w)
{
    const double fs = w->in->fs_hz;
    double prev_lag = 0.0;
    for (size_t k = 0; k < w->nk; k++) {
        w->lag_s[k] = NAN;
        w->amp_ratio[k] = NAN;
        if (!w->usable[k])
            continue;
        const lag_window win = knot_window(w, k);
        double lag = 0.0;
        long best_l = 0;
        if (!best_lag(fs, w->in->x_m, w->x_model, w->n_model, win, prev_lag, &lag, &best_l))
            continue;
        w->lag_s[k] = lag / fs;
        prev_lag = w->lag_s[k];
        amplitude(w, w->in->x_m, w->x_model, win, (double)best_l, &w->amp_ratio[k],
                  &w->amp_se[k]);
    }
}

void gls__invert_measure_lags_right(gls_invert_work *w)
{
    const double fs = w->in->fs_hz;
    for (size_t k = 0; k < w->nk; k++) {
        w->lag_r[k] = w->amp_r[k] = w->amp_se_r[k] = NAN;
        if (!w->usable[k] || !isfinite(w->lag_s[k]))
            continue;
        const lag_window win = knot_window(w, k);
        double lag = 0.0;
        long best_l = 0;
        if (!best_lag(fs, w->in->x_right_m, w->x_model_r, w->n_model, win, w->lag_s[k], &lag,
                      &best_l))
            continue;
        w->lag_r[k] = lag / fs;
        amplitude(w, w->in->x_right_m, w->x_model_r, win, (double)best_l, &w->amp_r[k],
                  &w->amp_se_r[k]);
    }
}

/* The open ratio's level: samples where the model is above this fraction
 * of its swing in the window. */
#define OPEN_RATIO_LEVEL 0.3

double gls__invert_open_ratio(const gls_invert_work *w, size_t k)
{
    const double fs = w->in->fs_hz;
    if (!isfinite(w->lag_s[k]))
        return NAN;
    const lag_window win = knot_window(w, k);
    const double lag = w->lag_s[k] * fs;
    double mmax = -INFINITY, mmin = INFINITY;
    for (long i = win.lo; i <= win.hi; i++) {
        const double m = model_at(w, w->x_model, i, lag);
        if (isfinite(m)) {
            mmax = fmax(mmax, m);
            mmin = fmin(mmin, m);
        }
    }
    const double level = mmin + OPEN_RATIO_LEVEL * (mmax - mmin);
    double sx = 0.0, sm = 0.0;
    for (long i = win.lo; i <= win.hi; i++) {
        const double m = model_at(w, w->x_model, i, lag);
        if (m >= level) {
            sx += w->in->x_m[i];
            sm += m;
        }
    }
    return sm > 0.0 && sx > 0.0 ? sx / sm : NAN;
}

void gls__invert_measure_amp_at_lag(gls_invert_work *w)
{
    const double fs = w->in->fs_hz;
    for (size_t k = 0; k < w->nk; k++)
        if (w->usable[k] && isfinite(w->lag_s[k]))
            amplitude(w, w->in->x_m, w->x_model, knot_window(w, k), w->lag_s[k] * fs,
                      &w->amp_ratio[k], &w->amp_se[k]);
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median over the frames with a finite f0 of the phase (degrees,
 * positive: r leads) of r against l, v scratch for nk values. */
static double lr_phase(double fs, size_t n, const double *t_s, size_t nk,
                       const double *f0_hz, const int *usable, const double *l,
                       const double *r, size_t nr, double *v)
{
    size_t m = 0;
    for (size_t k = 0; k < nk; k++) {
        if ((usable && !usable[k]) || !isfinite(f0_hz[k]) || !(f0_hz[k] > 0.0))
            continue;
        double lag = 0.0;
        long best_l = 0;
        if (best_lag(fs, l, r, nr, frame_window(fs, n, t_s, nk, k, f0_hz[k]), 0.0,
                     &lag, &best_l))
            v[m++] = -360.0 * lag / fs * f0_hz[k];
    }
    if (m == 0)
        return NAN;
    qsort(v, m, sizeof *v, cmp_double);
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

double gls__invert_lr_phase_deg(const gls_invert_work *w, const double *l,
                                const double *r, size_t nr)
{
    const gls_invert_input *in = w->in;
    double *f0 = w->scratch, *v = w->scratch + w->nk; /* free outside a step */
    for (size_t k = 0; k < w->nk; k++)
        f0[k] = gls__invert_knot_f0(w, k);
    return lr_phase(in->fs_hz, in->n, in->t_s, w->nk, f0, w->usable, l, r, nr, v);
}

double gls_invert_lr_phase_deg(const gls_invert_result *res, const double *left,
                               const double *right)
{
    double *v = malloc((res->nframes ? res->nframes : 1) * sizeof *v);
    if (!v)
        return NAN;
    const double d = lr_phase(res->fs_hz, res->n, res->t_s, res->nframes,
                              res->f0_exp_hz, NULL, left, right, res->n, v);
    free(v);
    return d;
}

void gls__invert_align_start(gls_invert_work *w, int scaled)
{
    for (size_t k = 0; k < w->nk; k++) {
        if (isfinite(w->lag_s[k])) {
            if (scaled)
                w->start_shift_s += w->lag_s[k] * gls__invert_knot_f0(w, k) /
                                    gls__invert_knot_f0(w, 0);
            else
                w->start_shift_s += w->lag_s[k];
            break;
        }
    }
}

gls_status gls__invert_analyze_model(gls_invert_work *w)
{
    const gls_invert_input *in = w->in;
    return in->analyze(in->analyze_user, w->x_model, in->n, in->fs_hz, w->nk,
                       in->t_s, w->f0_mod, w->env_mod);
}

/* The paper loop compares local (per-knot, cycle-based) measurements of
 * model and recording, made the same way on both. */
gls_status gls__invert_analyze_local(gls_invert_work *w, const double *x,
                                     double *f0, double *env)
{
    const gls_invert_input *in = w->in;
    gls_frame_analyzer f = in->local ? in->local : in->analyze;
    return f(in->analyze_user, x, in->n, in->fs_hz, w->nk, in->t_s, f0, env);
}

double gls__invert_correlation_right(const gls_invert_work *w)
{
    double r = NAN;
    if (gls_signal_correlation(w->in->x_right_m, w->x_model_r, w->in->n, &r) != GLS_OK)
        return NAN;
    return r;
}

double gls__invert_correlation(const gls_invert_work *w)
{
    double r = NAN;
    if (gls_signal_correlation(w->in->x_m, w->x_model, w->in->n, &r) != GLS_OK)
        return NAN;
    return r;
}
