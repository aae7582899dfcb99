/* The rest opening (adduction) in the inversion: a0 = a01 = a02 (SPEC §1),
 * one value for the recording, fitted so that the model's closed phase
 * matches the recording's (docs/inversion.md, "The closed phase").
 *
 * What identifies a0: the similarity law extended (glissando/similarity.h)
 * says the steady waveform's shape depends on u = a0 Q / Ps alone, while
 * f0 and the amplitude are carried by Q and Ps. The shape is measured by
 * a closure index, the open quotient plus the trough over the peak of xi
 * beyond GLS_SIMILARITY_OQ_LEVEL (the open quotient says how long the folds
 * close while they do; the trough how far they stay apart when they do
 * not; where they close, the trough is camera noise and does not count),
 * which increases with u throughout the model's reach and is continuous
 * (the open quotient reaches 1 where the trough passes the level). Per
 * knot it is measured over one period of the recording, and the same way
 * on the model seen through the recording's camera (its noise and pixel,
 * estimated from the recording), so that sampling, windowing and the
 * camera cancel between the two. */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/camera.h"
#include "inversion/invert_impl.h"

/* The trough of a window: the mean of its lowest REST_TROUGH_FRACTION of
 * samples (noise averages out; the same on model and recording). */
#define REST_TROUGH_FRACTION 0.1
/* Stay this fraction inside the pressed limit (near it the oscillation of
 * a time-varying model may die). */
#define REST_MARGIN 0.9
/* Largest change of a0 per pass (m^2), and the convergence test's. */
#define REST_MAX_STEP_M2 2e-6
#define REST_TOL_M2 0.02e-6
/* The closure index's resolution on a camera's recording: camera noise
 * near closure makes the recording look more open than the model
 * (verify's cameras: by up to 0.01 with 0.01 mm noise and 0.02 mm pixels,
 * by 0.07 with 0.03 mm and 0.05 mm at 2 kHz), and an extraction from video
 * that misses the narrowest openings makes it look more closed (by about
 * 0.025 on test_cli_video_e2e's clean video). A recording whose index is
 * within REST_GATE + REST_GATE_NOISE (sigma / peak)^2 of the standard rest
 * opening's starts at the standard, and the first pass decides, with the
 * model seen through the camera, whether it is fitted after all
 * (REST_GATE_MATCHED); beyond, a0 is fitted from the closed form. sigma
 * is the camera's noise (pixels included), from the residual of a
 * 5-point quadratic smoothing (Savitzky-Golay), whose
 * standard deviation is 0.72 sigma for white noise; the (sigma / peak)^2
 * law is an empirical bound (the tail of the noise past the open level),
 * fitted to verify's cameras. */
#define REST_GATE 0.03
#define REST_GATE_NOISE 40.0
/* The gate once the model is measured through the recording's camera
 * (the first pass): what is left is the extraction's own bias (an
 * extraction from video that misses the narrowest openings: 0.025 on
 * test_cli_video_e2e's clean video). */
#define REST_GATE_MATCHED 0.03
/* The closure index's resolution on a good camera (verify's: 0.01 mm
 * noise, 0.02 mm pixels, bias up to 0.01; see REST_GATE), as a sigma
 * (a uniform spread over +-0.01), the floor of a01's uncertainty. */
#define REST_CLOSURE_RESOLUTION (0.01 / 1.7320508)
/* The start's search: a0 from REST_GRID_LO to REST_GRID_HI (m^2). */
#define REST_GRID_LO (-8e-6)
#define REST_GRID_HI (17e-6)
#define REST_GRID_N 101
/* Draws of the recording's camera noise put on the model per measurement
 * (the mean over them: the model's closure as the camera would see it). */
#define REST_CAMERA_DRAWS 4

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

gls_status gls__rest_alloc(gls_invert_work *w, int method_fits)
{
    gls__rest *r = &w->rest;
    const size_t nk = w->nk;
    const gls_invert_options *o = w->o;
    r->fit = method_fits && !isfinite(o->rest_opening_m2);
    r->a0_m2 = isfinite(o->rest_opening_m2) ? o->rest_opening_m2 : w->mp.a01_m2;
    /* a02: tied to a01 with the lower edge (the seed's) or a single given
     * rest opening; given; or, fitted with the gap, tied until the start
     * estimates it (rest_a02). */
    r->a02_tied = o->observable != GLS_OBSERVABLE_GAP || !isfinite(o->rest_opening_a02_m2) ||
                  o->rest_a02_tied;
    r->a02_m2 = r->a02_tied ? r->a0_m2 : o->rest_opening_a02_m2;
    r->a01_lo_m2 = r->a01_hi_m2 = r->a02_lo_m2 = r->a02_hi_m2 = r->a12_corr = NAN;
    r->a01_sigma_m2 = NAN;
    r->lo_m2 = -INFINITY;
    r->hi_m2 = INFINITY;
    /* A period at the slowest f0 the analysis reports (50 Hz floor). */
    r->win_cap = (size_t)ceil(w->in->fs_hz / 40.0) + 4;
    if (w->in->n > (SIZE_MAX / sizeof(double) - 15 * nk - r->win_cap) / 2)
        return GLS_ENOMEM;
    /* The window, then (at the start only) room for the noise estimate,
     * which then holds the model's camera copies; the draws' sums. */
    r->buf = malloc((15 * nk + r->win_cap + 2 * w->in->n) * sizeof(double));
    if (!r->buf)
        return GLS_ENOMEM;
    r->cam = r->buf + 10 * nk + r->win_cap;
    r->cam_sum = r->cam + 2 * w->in->n;
    r->cam_sigma_m = r->cam_quant_m = r->cam_noise_m = 0.0;
    r->cam_signal_off = 0;
    r->gated = 0;
    r->c_exp = r->buf;
    r->c_mod = r->buf + nk;
    for (int a = 0; a < 2; a++) {
        r->oq_exp[a] = r->buf + (2 + 4 * (size_t)a) * nk;
        r->oq_mod[a] = r->oq_exp[a] + nk;
        r->ci_exp[a] = r->oq_exp[a] + 2 * nk;
        r->ci_mod[a] = r->oq_exp[a] + 3 * nk;
    }
    r->win = r->buf + 10 * nk;
    return GLS_OK;
}

void gls__rest_free(gls_invert_work *w) { free(w->rest.buf); }

/* Open quotient and closure index of x (n samples at fs) over one period
 * 1/f0 centred on t; NaN if the window holds too few samples. */
static void window_closure(gls__rest *r, const double *x, size_t n, double fs,
                           double t, double f0, double *oq, double *ci)
{
    *oq = *ci = NAN;
    const double half = 0.5 / f0;
    long lo = lround((t - half) * fs), hi = lround((t + half) * fs) - 1;
    if (lo < 0)
        lo = 0;
    if (hi >= (long)n)
        hi = (long)n - 1;
    if (hi - lo + 1 < 6 || (size_t)(hi - lo + 1) > r->win_cap)
        return;
    const size_t m = (size_t)(hi - lo + 1);
    /* A median of three first: it leaves monotone runs (a model's flanks
     * and closed phase) exactly as they are and takes out the camera
     * noise's isolated spikes in the closed phase, which would count as
     * open (the same on model and recording). */
    double peak = 0.0;
    for (size_t i = 0; i < m; i++) {
        const long j = lo + (long)i;
        const double a = x[j > 0 ? j - 1 : j], b = x[j], c = x[j + 1 < (long)n ? j + 1 : j];
        r->win[i] = fmax(fmin(a, b), fmin(fmax(a, b), c));
        peak = fmax(peak, r->win[i]);
    }
    if (!(peak > 0.0))
        return;
    /* Time above the level, linear between samples (a count of samples
     * would step by a whole sample per period). */
    const double thr = GLS_SIMILARITY_OQ_LEVEL * peak;
    double open = 0.0;
    for (size_t i = 0; i + 1 < m; i++) {
        const double a = r->win[i] - thr, b = r->win[i + 1] - thr;
        if (a > 0.0 && b > 0.0)
            open += 1.0;
        else if (a > 0.0 || b > 0.0)
            open += fmax(a, b) / fabs(b - a);
    }
    qsort(r->win, m, sizeof *r->win, cmp_double);
    size_t nt = (size_t)ceil(REST_TROUGH_FRACTION * (double)m);
    double trough = 0.0;
    for (size_t i = 0; i < nt; i++)
        trough += r->win[i];
    trough /= (double)nt;
    *oq = open / (double)(m - 1);
    *ci = *oq + fmax(0.0, trough / peak - GLS_SIMILARITY_OQ_LEVEL);

}

/* The closure of one pair of trajectories (the model's, or the
 * recording's) at the knots with a measured f0, into oq[side], ci[side]
 * and their mean over the sides in c. */
static void measure_pair(gls_invert_work *w, const double *l, const double *rt,
                         size_t n, double *const oq[2], double *const ci[2],
                         double *c)
{
    gls__rest *r = &w->rest;
    const gls_invert_input *in = w->in;
    for (size_t k = 0; k < w->nk; k++) {
        const double f0 = w->f0_exp[k];
        oq[0][k] = ci[0][k] = oq[1][k] = ci[1][k] = c[k] = NAN;
        if (!(f0 > 0.0) || !isfinite(f0))
            continue;
        window_closure(r, l, n, in->fs_hz, in->t_s[k], f0, &oq[0][k], &ci[0][k]);
        c[k] = ci[0][k];
        if (rt) {
            window_closure(r, rt, n, in->fs_hz, in->t_s[k], f0, &oq[1][k], &ci[1][k]);
            c[k] = 0.5 * (ci[0][k] + ci[1][k]);
        }
    }
}

/* The model's closure measured through the recording's camera: the mean
 * over REST_CAMERA_DRAWS draws of its noise (fixed seeds, so every pass
 * and run sees the same draws) and its pixel; as measure_pair without a
 * camera. */
static void measure_model(gls_invert_work *w)
{
    gls__rest *r = &w->rest;
    const size_t n = w->n_model < w->in->n ? w->n_model : w->in->n, nk = w->nk;
    if (!r->cam_signal_off && n >= 8) {
        /* The smoothing residual of the clean model is the signal's share
         * of the recording's: only the rest is the camera's noise. */
        double sig = gls__camera_noise(w->x_model, n, r->cam);
        if (w->x_model_r)
            sig = fmax(sig, gls__camera_noise(w->x_model_r, n, r->cam));
        const double v = r->cam_noise_m * r->cam_noise_m - sig * sig -
                         r->cam_quant_m * r->cam_quant_m / 12.0;
        r->cam_sigma_m = sqrt(fmax(0.0, v));
        r->cam_signal_off = 1;
    }
    if (!(r->cam_sigma_m > 0.0) && !(r->cam_quant_m > 0.0)) {
        measure_pair(w, w->x_model, w->x_model_r, n, r->oq_mod, r->ci_mod, r->c_mod);
        return;
    }
    double *sum = r->cam_sum;
    memset(sum, 0, 5 * nk * sizeof *sum);
    double *l = r->cam, *rt = w->x_model_r ? r->cam + n : NULL;
    for (unsigned d = 0; d < REST_CAMERA_DRAWS; d++) {
        memcpy(l, w->x_model, n * sizeof *l);
        gls_status st = gls_camera_apply(l, n, r->cam_sigma_m, r->cam_quant_m, 1 + d);
        if (rt && st == GLS_OK) {
            memcpy(rt, w->x_model_r, n * sizeof *rt);
            st = gls_camera_apply(rt, n, r->cam_sigma_m, r->cam_quant_m, 101 + d);
        }
        if (st != GLS_OK) { /* out of memory for the noise: measured clean */
            measure_pair(w, w->x_model, w->x_model_r, n, r->oq_mod, r->ci_mod, r->c_mod);
            return;
        }
        measure_pair(w, l, rt, n, r->oq_mod, r->ci_mod, r->c_mod);
        const double *v[5] = {r->oq_mod[0], r->oq_mod[1], r->ci_mod[0], r->ci_mod[1], r->c_mod};
        for (size_t j = 0; j < 5; j++)
            for (size_t k = 0; k < nk; k++)
                sum[j * nk + k] += v[j][k];
    }
    double *v[5] = {r->oq_mod[0], r->oq_mod[1], r->ci_mod[0], r->ci_mod[1], r->c_mod};
    for (size_t j = 0; j < 5; j++)
        for (size_t k = 0; k < nk; k++)
            v[j][k] = sum[j * nk + k] / REST_CAMERA_DRAWS;
}

/* The closure index the table predicts at knot pressure p_pa (the model at
 * its current rest opening). */
static double table_closure(const gls_similarity *s, double p_pa)
{
    const double pk = gls_similarity_peak_m(s, p_pa);
    return gls_similarity_open_quotient(s, p_pa) +
           (pk > 0.0 ? fmax(0.0, gls_similarity_min_m(s, p_pa) / pk - GLS_SIMILARITY_OQ_LEVEL)
                     : 0.0);
}

/* The tables at lower rest opening a01_m2 (a02 tied or the recording's). */
static void sim_at(gls_invert_work *w, double a01_m2)
{
    const gls__rest *r = &w->rest;
    gls_similarity_set_rest2(w->sim, a01_m2, r->a02_tied ? a01_m2 : r->a02_m2);
}

/* The reach of a01 (m^2) at knot pressure p_pa (a02 tied or held). */
static void a01_reach(gls_invert_work *w, double p_pa, double *lo, double *hi)
{
    const gls__rest *r = &w->rest;
    if (r->a02_tied)
        gls_similarity_rest_reach(w->sim, p_pa, lo, hi);
    else
        gls_similarity_rest2_a01_reach(w->sim, p_pa, r->a02_m2, lo, hi);
}

/* Sets the rest opening everywhere the model reads it: the model's
 * constants (the observable too), both integrators, the tables. */
static gls_status rest_set(gls_invert_work *w, double a0_m2)
{
    gls__rest *r = &w->rest;
    r->a0_m2 = a0_m2;
    w->mp.a01_m2 = a0_m2;
    w->mp.a02_m2 = r->a02_tied ? a0_m2 : r->a02_m2;
    sim_at(w, a0_m2);
    gls_status st = GLS_OK;
    if (w->rk4)
        st = gls_rk4_set_params(w->rk4, &w->mp, NULL);
    if (st == GLS_OK && w->warm_rk4)
        st = gls_rk4_set_params(w->warm_rk4, &w->mp, NULL);
    return st;
}

/* The median of the finite values of v (n), in scratch; NaN if none. */
static double median_finite(const double *v, size_t n, double *scratch)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]))
            scratch[m++] = v[i];
    if (m == 0)
        return NAN;
    qsort(scratch, m, sizeof *scratch, cmp_double);
    return m % 2 ? scratch[m / 2] : 0.5 * (scratch[m / 2 - 1] + scratch[m / 2]);
}

/* The closure index the table gives a steady segment of peak env_m at
 * rest opening a0 (p from H^-1 at a0); NaN if env is out of reach. */
static double closure_at(gls_invert_work *w, double a0_m2, double env_m, double *p_pa)
{
    sim_at(w, a0_m2);
    if (gls_similarity_pressure_for_peak(w->sim, env_m, p_pa) != GLS_OK)
        return NAN;
    return table_closure(w->sim, *p_pa);
}

/* The stationary fits of REST_A02_PERIODS periods (a glide changes little
 * over them) about REST_A02_WINDOWS knots spread over the recording: a02
 * for the recording (held by the passes, which fit a01 from *a01_m2) and
 * the start's a01, each the median of the windows' (a01 and a02 are
 * constants of the recording, while u = a0 Q / Ps moves along a glide;
 * one window of a noisy camera scatters a02 by some 25 %), and both
 * intervals: the windows' median half-width and their scatter, each
 * over the root of their number, in quadrature. */
#define REST_A02_PERIODS 4.0
#define REST_A02_WINDOWS 3

/* One window's stationary fit about knot km into *st; GLS_OK with a
 * limit cycle inside +-50 mm^2, else an error. */
static gls_status rest_a02_window(gls_invert_work *w, size_t km, double *model,
                                  gls__stationary *st)
{
    const gls_invert_input *in = w->in;
    const double half = 0.5 * REST_A02_PERIODS / w->f0_exp[km];
    const double j0d = fmax(0.0, (in->t_s[km] - half) * in->fs_hz);
    const double j1d = fmin((double)in->n, (in->t_s[km] + half) * in->fs_hz);
    const size_t j0 = (size_t)j0d, j1 = (size_t)j1d;
    if (j1 <= j0 + 16)
        return GLS_ENODATA;
    const size_t m = j1 - j0;
    const gls__stationary_input si = {
        m, in->fs_hz, {in->x_m + j0, in->x_right_m ? in->x_right_m + j0 : NULL},
        {model, model + m}, GLS_OBSERVABLE_GAP, NAN, NAN, w->o->steps_per_sample};
    gls_status rc = gls__stationary_fit(&si, st, NULL);
    w->simulations += st->simulations;
    if (rc == GLS_OK && !(st->limit_cycle && fabs(st->a02_m2) <= 50e-6 &&
                          fabs(st->a01_m2) <= 50e-6))
        rc = GLS_ENOCONV;
    return rc;
}

/* The median of v (n > 0, reordered) and the standard deviation of the
 * values about their mean into *sd. */
static double median_sd(double *v, size_t n, double *sd)
{
    double mean = 0.0, ss = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += v[i] / (double)n;
    for (size_t i = 0; i < n; i++)
        ss += (v[i] - mean) * (v[i] - mean);
    *sd = n > 1 ? sqrt(ss / (double)(n - 1)) : 0.0;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static gls_status rest_a02(gls_invert_work *w, double *a01_m2)
{
    gls__rest *r = &w->rest;
    const gls_invert_input *in = w->in;
    if (!isnan(w->o->rest_opening_a02_m2) || isfinite(w->o->rest_opening_m2))
        return GLS_EINVAL;
    /* The knots with an f0, and the one nearest each window's centre. */
    size_t nf = 0;
    for (size_t k = 0; k < w->nk; k++)
        nf += isfinite(w->f0_exp[k]) && w->f0_exp[k] > 0.0;
    if (nf == 0)
        return GLS_ENODATA;
    /* The windows that lie whole inside the recording, apart; a
     * recording too short for them has its middle one (as far as it
     * reaches). */
    size_t km[REST_A02_WINDOWS + 1];
    size_t nw = 0;
    const double dur = (double)(in->n - 1) / in->fs_hz;
    for (int i = 0; i <= REST_A02_WINDOWS; i++) {
        const int middle = i == REST_A02_WINDOWS;
        if (middle && nw > 1)
            break;
        const double t_c = middle ? 0.5 * dur : (0.5 + (double)i) / REST_A02_WINDOWS * dur;
        size_t best = SIZE_MAX;
        for (size_t k = 0; k < w->nk; k++)
            if (isfinite(w->f0_exp[k]) && w->f0_exp[k] > 0.0 &&
                (best == SIZE_MAX || fabs(in->t_s[k] - t_c) < fabs(in->t_s[best] - t_c)))
                best = k;
        const double half = 0.5 * REST_A02_PERIODS / w->f0_exp[best];
        const int whole = in->t_s[best] - half >= 0.0 && in->t_s[best] + half <= dur &&
                          (nw == 0 || in->t_s[best] - half >= in->t_s[km[nw - 1]] +
                                                                  0.5 * REST_A02_PERIODS /
                                                                      w->f0_exp[km[nw - 1]]);
        if (middle) {
            nw = 0;
            km[nw++] = best;
        } else if (whole) {
            km[nw++] = best;
        }
    }
    double *model = malloc(2 * in->n * sizeof *model);
    gls__stationary *st = malloc(sizeof *st);
    if (!model || !st) {
        free(model);
        free(st);
        return GLS_ENOMEM;
    }
    double v01[REST_A02_WINDOWS], v02[REST_A02_WINDOWS], h01[REST_A02_WINDOWS],
        h02[REST_A02_WINDOWS], vc[REST_A02_WINDOWS];
    size_t ok = 0;
    gls_status rc = GLS_ENOCONV;
    for (size_t i = 0; i < nw; i++) {
        const gls_status s1 = rest_a02_window(w, km[i], model, st);
        if (s1 == GLS_ENOMEM) {
            rc = s1;
            break;
        }
        if (s1 != GLS_OK)
            continue;
        v01[ok] = st->a01_m2;
        v02[ok] = st->a02_m2;
        h01[ok] = 0.5 * (st->a01_hi_m2 - st->a01_lo_m2);
        h02[ok] = 0.5 * (st->a02_hi_m2 - st->a02_lo_m2);
        vc[ok] = st->a01_a02_corr;
        ok++;
    }
    if (rc != GLS_ENOMEM && ok > 0) {
        double sd01, sd02, sdh, sdc;
        const double a01 = median_sd(v01, ok, &sd01), a02 = median_sd(v02, ok, &sd02);
        const double root = sqrt((double)ok);
        const double z = 1.959964;
        /* A window's fit without intervals leaves them NaN. */
        const double w01 = hypot(median_sd(h01, ok, &sdh), z * sd01) / root;
        const double w02 = hypot(median_sd(h02, ok, &sdh), z * sd02) / root;
        r->a02_m2 = a02;
        r->a02_tied = 0;
        r->a01_lo_m2 = a01 - w01;
        r->a01_hi_m2 = a01 + w01;
        r->a02_lo_m2 = a02 - w02;
        r->a02_hi_m2 = a02 + w02;
        r->a12_corr = median_sd(vc, ok, &sdc);
        *a01_m2 = a01;
        rc = GLS_OK;
    }
    free(model);
    free(st);
    return rc;
}

gls_status gls__rest_start(gls_invert_work *w)
{
    gls__rest *r = &w->rest;
    const gls_invert_input *in = w->in;
    measure_pair(w, in->x_m, in->x_right_m, in->n, r->oq_exp, r->ci_exp, r->c_exp);
    double noise = gls__camera_noise(in->x_m, in->n, r->win + r->win_cap);
    if (in->x_right_m)
        noise = fmax(noise, gls__camera_noise(in->x_right_m, in->n, r->win + r->win_cap));
    /* The camera to put on the model: the pixel, and the Gaussian part of
     * the noise (the pixel's own, q^2 / 12, taken off). */
    r->cam_quant_m = gls__camera_pixel(in->x_m, in->n, r->win + r->win_cap);
    r->cam_sigma_m = sqrt(fmax(0.0, noise * noise - r->cam_quant_m * r->cam_quant_m / 12.0));
    r->cam_noise_m = noise;
    r->cam_signal_off = 0;
    if (!r->fit)
        return rest_set(w, r->a0_m2);
    /* Closed form on the median knot: the a0 whose steady state at the
     * median envelope has the median closure index. The index increases
     * with u, and u with a0, so the grid's sign change brackets it. */
    double *scratch = r->c_mod;
    const double c_med = median_finite(r->c_exp, w->nk, scratch);
    const double env_med = median_finite(w->env_exp, w->nk, scratch);
    if (!isfinite(c_med) || !isfinite(env_med))
        return rest_set(w, r->a0_m2);
    double p_std;
    const double c_std = closure_at(w, r->a0_m2, env_med, &p_std);
    const double rel = noise / env_med;
    const double gate = REST_GATE + REST_GATE_NOISE * rel * rel;
    if (isfinite(c_std) && fabs(c_med - c_std) < gate) {
        r->gated = 1;
        return rest_set(w, r->a0_m2);
    }
    /* With the gap, a02 beside a01, from the stationary fit of a few
     * cycles at the middle; its a01 is the start. */
    double a01_stat = NAN;
    if (w->o->observable == GLS_OBSERVABLE_GAP && !w->o->rest_a02_tied &&
        rest_a02(w, &a01_stat) == GLS_OK) {
        /* Both held: the closure passes fit a01 worse than the waveform
         * did where camera noise fills the pressed folds' closed phase
         * (docs/inversion.md, "The closed phase"). Inside the reach at
         * every knot. */
        r->fit = 0;
        rest_set(w, a01_stat);
        for (size_t k = 0; k < w->nk; k++) {
            if (!isfinite(w->env_exp[k]) || !isfinite(w->f0_exp[k]))
                continue;
            double p, lo, hi;
            if (gls_similarity_pressure_for_peak(w->sim, w->env_exp[k], &p) != GLS_OK)
                continue;
            a01_reach(w, p, &lo, &hi);
            if (isfinite(lo))
                a01_stat = fmax(a01_stat, REST_MARGIN * lo);
        }
        return rest_set(w, a01_stat);
    }
    double best = r->a0_m2, best_err = INFINITY, prev_a0 = NAN, prev_d = NAN;
    for (int i = 0; i < REST_GRID_N; i++) {
        const double a0 = REST_GRID_LO + (REST_GRID_HI - REST_GRID_LO) * i / (REST_GRID_N - 1);
        double p;
        const double d = closure_at(w, a0, env_med, &p) - c_med;
        if (!isfinite(d))
            continue;
        if (fabs(d) < best_err) {
            best_err = fabs(d);
            best = a0;
        }
        if (isfinite(prev_d) && (prev_d < 0.0) != (d < 0.0)) {
            /* Linear between the grid points. */
            best = prev_a0 + (a0 - prev_a0) * (-prev_d) / (d - prev_d);
            break;
        }
        prev_a0 = a0;
        prev_d = d;
    }
    /* Inside the pressed limit at the median pressure. */
    double p_med = 0.0, a_lo, a_hi;
    if (isfinite(closure_at(w, best, env_med, &p_med))) {
        a01_reach(w, p_med, &a_lo, &a_hi);
        best = fmax(best, REST_MARGIN * a_lo);
    }
    return rest_set(w, best);
}

/* Remaps every knot to rest opening a0_new keeping its steady f0 and
 * amplitude (p from H^-1, Q by F's change), so that the phase and
 * amplitude steps see only what they measured. */
static gls_status remap_knots(gls_invert_work *w, double a0_old, double a0_new)
{
    for (size_t k = 0; k < w->nk; k++) {
        sim_at(w, a0_old);
        const double p_old = w->ps[k] / w->q[k];
        const double h = gls_similarity_peak_m(w->sim, p_old);
        const double f = gls_similarity_f0_hz(w->sim, p_old);
        sim_at(w, a0_new);
        double p_new = p_old;
        if (gls_similarity_pressure_for_peak(w->sim, h, &p_new) != GLS_OK)
            p_new = fmin(fmax(p_old, gls_similarity_p_min_pa(w->sim)),
                         gls_similarity_p_max_pa(w->sim));
        const double q_new = fmin(fmax(w->q[k] * f / gls_similarity_f0_hz(w->sim, p_new),
                                       w->o->q_min), w->o->q_max);
        w->q[k] = q_new;
        w->ps[k] = q_new * p_new;
    }
    return rest_set(w, a0_new);
}

gls_status gls__rest_step(gls_invert_work *w, double gain, double *step_m2)
{
    gls__rest *r = &w->rest;
    *step_m2 = 0.0;
    /* A fixed rest opening needs no measurement here (the report measures
     * the final model). */
    if (!r->fit)
        return GLS_OK;
    measure_model(w);
    /* Newton on the mean closure error through the table's slope at each
     * knot (d c / d a0 = c'(u) / p), kept within the bracket the signs of
     * the errors so far have closed. */
    const double a0 = r->a0_m2, da = 0.05e-6;
    double se = 0.0, se2 = 0.0, sg = 0.0;
    size_t m = 0;
    for (size_t k = 0; k < w->nk; k++) {
        if (!w->usable[k] || !isfinite(r->c_exp[k]) || !isfinite(r->c_mod[k]))
            continue;
        const double p = w->ps[k] / w->q[k];
        sim_at(w, a0 + da);
        const double c1 = table_closure(w->sim, p);
        sim_at(w, a0 - da);
        const double c0 = table_closure(w->sim, p);
        se += r->c_exp[k] - r->c_mod[k];
        se2 += (r->c_exp[k] - r->c_mod[k]) * (r->c_exp[k] - r->c_mod[k]);
        sg += (c1 - c0) / (2.0 * da);
        m++;
    }
    sim_at(w, a0);
    if (m == 0)
        return GLS_OK;
    const double err = se / (double)m, slope = sg / (double)m;
    {
        const double v = m > 1 ? fmax(0.0, se2 - (double)m * err * err) / (double)(m - 1) : 0.0;
        r->a01_sigma_m2 = sqrt(v / (double)m + REST_CLOSURE_RESOLUTION * REST_CLOSURE_RESOLUTION) /
                          fmax(slope, 0.005e6);
    }
    if (r->gated) {
        /* The first pass at the gated start: the model through the
         * recording's camera against the recording. Within
         * REST_GATE_MATCHED, or within twice the standard error of the
         * mean over the knots (each knot's closure is measured over its
         * own period: a chance difference of the camera's noise, 95 %),
         * the start stays (not fitted). */
        r->gated = 0;
        const double var = m > 1 ? fmax(0.0, se2 - (double)m * err * err) / (double)(m - 1)
                                 : INFINITY;
        if (fabs(err) < fmax(REST_GATE_MATCHED, 2.0 * sqrt(var / (double)m))) {
            r->fit = 0;
            return GLS_OK;
        }
    }
    if (err > 0.0)
        r->lo_m2 = fmax(r->lo_m2, a0);
    else
        r->hi_m2 = fmin(r->hi_m2, a0);
    /* The slope is small where the folds close for long (the open
     * quotient changes slowly with u there): at least 0.005 per mm^2. */
    double step = gain * err / fmax(slope, 0.005e6);
    step = fmax(-REST_MAX_STEP_M2, fmin(REST_MAX_STEP_M2, step));
    double a_new = a0 + step;
    if (a_new <= r->lo_m2 || a_new >= r->hi_m2)
        a_new = isfinite(r->lo_m2) && isfinite(r->hi_m2) ? 0.5 * (r->lo_m2 + r->hi_m2) : a_new;
    /* Within the model's reach at every knot (REST_MARGIN inside the
     * pressed limit, below the phonation threshold). */
    for (size_t k = 0; k < w->nk; k++) {
        if (!w->usable[k])
            continue;
        double lo, hi;
        a01_reach(w, w->ps[k] / w->q[k], &lo, &hi);
        a_new = fmin(fmax(a_new, REST_MARGIN * lo), REST_MARGIN * hi);
    }
    *step_m2 = a_new - a0;
    if (fabs(*step_m2) < 1e-12)
        return GLS_OK;
    return remap_knots(w, a0, a_new);
}

gls_status gls__rest_abandon(gls_invert_work *w)
{
    gls__rest *r = &w->rest;
    const double std = gls_model_params_standard().a01_m2;
    if (!r->fit || (r->a0_m2 == std && (r->a02_tied || r->a02_m2 == std)))
        return GLS_ENODATA;
    r->fit = 0;
    const double a0_old = r->a0_m2;
    /* The remap reads the old tables first: tie a02 only for the new. */
    gls_status st = remap_knots(w, a0_old, std);
    r->a02_tied = 1;
    r->a02_m2 = std;
    if (st == GLS_OK)
        st = rest_set(w, std);
    return st;
}

int gls__rest_converged(const gls_invert_work *w, double step_m2)
{
    return !w->rest.fit || fabs(step_m2) < REST_TOL_M2;
}

gls_status gls__rest_restore(gls_invert_work *w, double a0_m2)
{
    return rest_set(w, a0_m2);
}

/* The median over the fitted knots of v; NaN if none. */
static double median_usable(gls_invert_work *w, const double *v, double *scratch)
{
    size_t m = 0;
    for (size_t k = 0; k < w->nk; k++)
        if (w->usable[k] && isfinite(v[k]))
            scratch[m++] = v[k];
    if (m == 0)
        return NAN;
    qsort(scratch, m, sizeof *scratch, cmp_double);
    return m % 2 ? scratch[m / 2] : 0.5 * (scratch[m / 2 - 1] + scratch[m / 2]);
}

/* Appends printf-style text to buf (cap bytes), truncating. */
static void append(char *buf, size_t cap, const char *fmt, ...)
{
    const size_t len = strlen(buf);
    if (len + 1 >= cap)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + len, cap - len, fmt, ap);
    va_end(ap);
}

/* The model's reach (docs/inversion.md, "The model's reach"): which of
 * GLS_REACH_* hold, with the numbers, into res (after the open quotients).
 * The text has no parentheses, so that a figure's caption can carry it. */
static void reach_report(gls_invert_work *w, gls_invert_result *res, double *scratch)
{
    gls__rest *r = &w->rest;
    res->reach = 0;
    res->reach_text[0] = '\0';
    res->observable = w->o->observable;
    res->open_quotient_floor = gls__open_quotient_floor(w->o->observable);
    /* The pressed limit the fit keeps: REST_MARGIN inside the table's at
     * every fitted knot, so the least pressed of them. */
    double limit = -INFINITY;
    size_t m = 0;
    for (size_t k = 0; k < w->nk; k++) {
        if (!w->usable[k])
            continue;
        double lo, hi;
        a01_reach(w, w->ps[k] / w->q[k], &lo, &hi);
        if (isfinite(lo))
            limit = fmax(limit, REST_MARGIN * lo);
        scratch[m++] = w->ps[k];
    }
    res->rest_pressed_limit_m2 = isfinite(limit) ? limit : NAN;
    qsort(scratch, m, sizeof *scratch, cmp_double);
    res->ps_median_pa = m == 0 ? NAN
                        : m % 2 ? scratch[m / 2]
                                : 0.5 * (scratch[m / 2 - 1] + scratch[m / 2]);
    /* Pressed as far as it goes: at the limit, or pressed and the model
     * still open longer than the recording beyond the tolerance (the fit
     * was still being pushed towards the limit; each step that presses the
     * folds more asks for more Ps, which moves the limit on). */
    const int sides = w->two_sided ? 2 : 1;
    int model_open_longer = 0;
    for (int a = 0; a < sides; a++) {
        if (res->open_quotient_exp[a] < res->open_quotient_floor - GLS_REACH_OQ_TOL)
            res->reach |= GLS_REACH_OQ_BELOW;
        if (res->open_quotient_model[a] > res->open_quotient_exp[a] + GLS_REACH_OQ_TOL)
            model_open_longer = 1;
    }
    /* ... or pressed and made up for by a Ps beyond physiology: the
     * amplitude the pressed folds lack is bought with pressure. */
    if (r->fit && isfinite(limit) && r->a0_m2 < 0.0 &&
        (r->a0_m2 <= limit + 0.05 * fabs(limit) || model_open_longer ||
         res->ps_median_pa > GLS_REACH_PS_MAX_PA))
        res->reach |= GLS_REACH_REST_PRESSED;
    if (res->reach && res->ps_median_pa > GLS_REACH_PS_MAX_PA)
        res->reach |= GLS_REACH_PS_HIGH;
    if (!res->reach)
        return;
    char *b = res->reach_text;
    const size_t cap = sizeof res->reach_text;
    append(b, cap, "beyond the model's reach:");
    const char *sep = " ";
    if (res->reach & GLS_REACH_OQ_BELOW) {
        append(b, cap, " open quotient of the recording %.2f", res->open_quotient_exp[0]);
        if (sides == 2)
            append(b, cap, " left, %.2f right", res->open_quotient_exp[1]);
        append(b, cap, ", the model's floor %.2f at any rest opening", res->open_quotient_floor);
        sep = "; ";
    }
    if (res->reach & GLS_REACH_REST_PRESSED) {
        append(b, cap, "%srest opening %.3g mm^2 pressed towards its limit %.3g mm^2, "
               "the model open %.2f", sep, r->a0_m2 * 1e6, limit * 1e6,
               res->open_quotient_model[0]);
        if (sides == 2)
            append(b, cap, ", %.2f", res->open_quotient_model[1]);
        sep = "; ";
    }
    if (res->reach & GLS_REACH_PS_HIGH)
        append(b, cap, "%sPs median %.0f cm H2O, above %.0f, makes up the pressed folds' "
               "amplitude", sep, res->ps_median_pa / GLS_PA_PER_CMH2O,
               GLS_REACH_PS_MAX_PA / GLS_PA_PER_CMH2O);
    append(b, cap, "; the closed phase is not matched");
}

void gls__rest_report(gls_invert_work *w, gls_invert_result *res)
{
    gls__rest *r = &w->rest;
    measure_model(w);
    double *scratch = r->c_mod; /* c_mod is not needed past here */
    res->rest_opening_m2 = r->a0_m2;
    res->rest_fitted = r->fit && !r->gated;
    if (isfinite(w->o->rest_opening_m2))
        res->rest_source = GLS_REST_SOURCE_GIVEN;
    else if (res->rest_fitted || r->a0_m2 != gls_model_params_standard().a01_m2)
        res->rest_source = GLS_REST_SOURCE_FITTED;
    else
        res->rest_source = GLS_REST_SOURCE_STANDARD;
    for (int a = 0; a < 2; a++) {
        const int have = a == 0 || w->two_sided;
        res->open_quotient_exp[a] = have ? median_usable(w, r->oq_exp[a], scratch) : NAN;
        res->open_quotient_model[a] = have ? median_usable(w, r->oq_mod[a], scratch) : NAN;
    }
    reach_report(w, res, scratch);
}

/* The peak of the left observable over nper periods of period_s of the
 * warm-up integrator (with its current schedule); -1 if it blew up. */
static double warm_peak(gls_invert_work *w, double period_s, double nper)
{
    const unsigned long steps = (unsigned long)ceil(nper * period_s / w->h);
    double pk = 0.0;
    for (unsigned long i = 0; i < steps; i++) {
        if (gls_rk4_advance(w->warm_rk4, 1) != GLS_OK)
            return -1.0;
        const double *y = gls_rk4_state(w->warm_rk4);
        pk = fmax(pk, gls_model_observe_m(&w->mp, w->o->observable,
                                          y[GLS_IDX(0, GLS_STATE_X1)],
                                          y[GLS_IDX(0, GLS_STATE_X2)]));
    }
    return pk;
}

/* Is the oscillation at the most pressed fitted knot self-sustained? By
 * the table, a knot whose u lies beyond half of the pressed limit's is
 * far from it; nearer, the knot's constant parameters are simulated from
 * the limit cycle for LIMIT_PERIODS and must keep their peak (a decaying
 * transient near the limit loses it). */
#define LIMIT_PERIODS 150
#define LIMIT_DECAY 0.02
void gls__invert_limit_check(gls_invert_work *w, gls_invert_result *res)
{
    res->limit_cycle = 1;
    res->limit_text[0] = '\0';
    size_t worst = SIZE_MAX;
    double worst_frac = 0.0;
    for (size_t k = 0; k < w->nk; k++) {
        if (!w->usable[k])
            continue;
        double lo, hi;
        const double p = w->ps[k] / w->q[k];
        a01_reach(w, p, &lo, &hi);
        const double a0 = w->mp.a01_m2;
        const double frac = isfinite(lo) && lo < 0.0 && a0 < 0.0 ? a0 / lo : 0.0;
        if (frac > worst_frac) {
            worst_frac = frac;
            worst = k;
        }
    }
    if (worst == SIZE_MAX || worst_frac < 0.5 || !w->have_limit)
        return;
    const double q = w->q[worst], ps = w->ps[worst], qa = w->qa[worst];
    if (gls_schedule_update(w->warm_sched, &q, &ps, &qa, NULL) != GLS_OK)
        return;
    gls_rk4_set_schedule(w->warm_rk4, w->warm_sched);
    gls_rk4_reset(w->warm_rk4, 0.0, w->y_limit);
    const double period = 1.0 / gls__invert_knot_f0(w, worst);
    (void)warm_peak(w, period, 20);
    const double a = warm_peak(w, period, 10);
    (void)warm_peak(w, period, LIMIT_PERIODS - 40);
    const double b = warm_peak(w, period, 10);
    if (!(a > 0.0) || !(b > (1.0 - LIMIT_DECAY) * a)) {
        res->limit_cycle = 0;
        snprintf(res->limit_text, sizeof res->limit_text,
                 "the fitted state at %.3f s does not persist as a limit cycle "
                 "(its peak falls from %.3g to %.3g mm in %d periods): a decaying "
                 "transient near the pressed limit", w->in->t_s[worst], a * 1e3,
                 fmax(b, 0.0) * 1e3, LIMIT_PERIODS - 20);
    }
}

