/* The f0 contour (see glissando/signal.h; methods and reasons in
 * docs/analysis.md), in three stages per analysis frame:
 *  1. short-term Fourier analysis (Hann window, zero-padded r2c FFT) and a
 *     subharmonic summation over a log-frequency grid give candidates,
 *     each refined by log-parabolic interpolation of its harmonic peaks;
 *     the normalised autocorrelation (from the same spectrum, Boersma
 *     1993) at each candidate's period measures periodicity (voicing);
 *  2. a Viterbi path through the candidates of each voiced run, with a
 *     cost per octave jumped, removes octave errors;
 *  3. the contour is refined against the glide: the signal is demodulated
 *     by the phase of the contour itself (so that all harmonics of a fast
 *     glide become near-stationary), and the residual frequency of each
 *     harmonic is read from the derivative-window ratio (the reassignment
 *     or phase-vocoder instantaneous frequency) in a pitch-synchronous
 *     Hann window. Two passes; the second is relative to the contour at
 *     the frame centre, which removes the bias of a curved glide. */
#include "analysis_impl.h"

#include <math.h>
#include <string.h>

/* Autocorrelation of the frame in fft_in (zero-padded) into acf, through
 * the power spectrum (Wiener-Khinchin); also fills mag. */
void gls_analysis_spectrum_and_acf(gls_signal_workspace *w)
{
    fftw_execute(w->fwd);
    const size_t nb = w->nfft / 2 + 1;
    for (size_t k = 0; k < nb; k++) {
        const double re = w->spec[k][0], im = w->spec[k][1];
        const double p2 = re * re + im * im;
        w->mag[k] = sqrt(p2);
        w->pw[k][0] = p2;
        w->pw[k][1] = 0.0;
    }
    fftw_execute(w->inv);
}

/* ---- f0: stage 1, one frame ------------------------------------------ */

static unsigned harmonics_below(const gls_signal_workspace *w, double f)
{
    const double hmax = floor(NYQ_FRACTION * w->fs_hz / f);
    if (hmax < 1.0)
        return 1;
    return hmax < (double)w->p.harmonics ? (unsigned)hmax : w->p.harmonics;
}

void gls_analysis_shs_terms(gls_signal_workspace *w)
{
    const size_t nb = w->nfft / 2 + 1;
    for (size_t g = 0; g < w->ngrid; g++) {
        const double f = w->grid_f[g];
        const unsigned hm = harmonics_below(w, f);
        double wt = 1.0;
        unsigned m = 0;
        for (unsigned h = 1; h <= hm; h++) {
            /* The magnitude at h f, linearly interpolated between bins:
             * its bin and weights; beyond the spectrum it is 0, and so
             * for every higher harmonic: the sum stops. */
            const double b = (double)h * f * (double)w->nfft / w->fs_hz;
            const size_t k = (size_t)b;
            if (k + 1 >= nb)
                break;
            const size_t at = g * w->p.harmonics + m;
            w->shs_k[at] = k;
            w->shs_u[at] = b - (double)k;
            w->shs_omu[at] = 1.0 - w->shs_u[at];
            w->shs_wt[at] = wt;
            wt *= SHS_DECAY;
            m++;
        }
        w->shs_n[g] = m;
    }
}

/* Refines candidate f by log-parabolic interpolation of the harmonic
 * peaks near h f (h = 1..4): each gives f_h / h, weighted by the Fisher
 * information h^2 |X_h|^2. Keeps f if no harmonic has a clean peak. */
static double refine_by_peaks(const gls_signal_workspace *w, double f)
{
    const double bin_hz = w->fs_hz / (double)w->nfft;
    const size_t nb = w->nfft / 2 + 1;
    unsigned hmax = harmonics_below(w, f);
    if (hmax > 4)
        hmax = 4;
    double num = 0.0, den = 0.0;
    for (unsigned h = 1; h <= hmax; h++) {
        const double centre = (double)h * f / bin_hz;
        const double reach = 0.25 * f / bin_hz;
        size_t k0 = (size_t)fmax(1.0, floor(centre - reach));
        size_t k1 = (size_t)ceil(centre + reach);
        if (k1 + 1 >= nb)
            break;
        size_t km = k0;
        for (size_t k = k0; k <= k1; k++)
            if (w->mag[k] > w->mag[km])
                km = k;
        if (km == k0 || km == k1 || !(w->mag[km] > 0.0))
            continue; /* no interior maximum: no clean peak */
        const double a = log(w->mag[km - 1] + 1e-300),
                     b = log(w->mag[km]),
                     c = log(w->mag[km + 1] + 1e-300);
        const double curv = a - 2.0 * b + c;
        if (!(curv < 0.0))
            continue;
        const double d = 0.5 * (a - c) / curv;
        const double fh = ((double)km + d) * bin_hz / (double)h;
        const double wt = (double)(h * h) * w->mag[km] * w->mag[km];
        num += wt * fh;
        den += wt;
    }
    if (den > 0.0) {
        const double fr = num / den;
        if (fabs(fr - f) < 0.05 * f)
            return fr;
    }
    return f;
}

/* Normalised autocorrelation (window divided out) near lag fs/f: the
 * largest value within +-3 % of the lag, parabolically interpolated. */
static double periodicity_at(const gls_signal_workspace *w, double f)
{
    const double lag = w->fs_hz / f;
    if (!(w->acf[0] > 0.0))
        return 0.0;
    size_t l0 = (size_t)floor(0.97 * lag), l1 = (size_t)ceil(1.03 * lag);
    if (l0 < 1)
        l0 = 1;
    if (l1 + 1 > w->max_lag)
        l1 = w->max_lag - 1;
    if (l1 < l0)
        return 0.0;
    double best = -2.0;
    size_t lb = l0;
    for (size_t l = l0; l <= l1; l++) {
        const double r = w->win_acf[l] > 1e-3
                             ? w->acf[l] / w->acf[0] / w->win_acf[l]
                             : 0.0;
        if (r > best) {
            best = r;
            lb = l;
        }
    }
    if (lb > 1 && lb + 1 <= w->max_lag && w->win_acf[lb + 1] > 1e-3) {
        const double a = w->acf[lb - 1] / w->acf[0] / w->win_acf[lb - 1];
        const double c = w->acf[lb + 1] / w->acf[0] / w->win_acf[lb + 1];
        const double curv = a - 2.0 * best + c;
        if (curv < 0.0) {
            const double d = 0.5 * (a - c) / curv;
            if (fabs(d) <= 1.0)
                best -= 0.25 * (a - c) * d;
        }
    }
    return best;
}

/* Stage 1 for frame k: rms, spectrum, candidates with scores and
 * periodicities. */
void gls_analysis_f0_frame(gls_signal_workspace *w, const double *x, size_t k)
{
    const size_t N = w->win_n, s = k * w->hop_n;
    const double *win = w->win;
    double sw = 0.0, swx = 0.0;
    for (size_t j = 0; j < N; j++) {
        sw += win[j];
        swx += win[j] * x[s + j];
    }
    const double mean = swx / sw;
    double e = 0.0;
    for (size_t j = 0; j < N; j++) {
        const double v = x[s + j] - mean;
        w->fft_in[j] = win[j] * v;
        e += win[j] * v * v;
    }
    memset(w->fft_in + N, 0, (w->nfft - N) * sizeof(double));
    w->fr_rms[k] = sqrt(e / sw);
    w->ncand[k] = 0;
    if (!(e > 0.0))
        return;
    gls_analysis_spectrum_and_acf(w);

    /* Subharmonic summation (Hermes 1988) on the linear magnitude. */
    double smax = 0.0;
    /* Harmonic h's magnitude interpolated between its bins, weighted by
     * SHS_DECAY^h (the terms' table: gls_analysis_shs_terms). */
    const double *mag = w->mag;
    for (size_t g = 0; g < w->ngrid; g++) {
        const size_t base = g * w->p.harmonics;
        const size_t *kk = w->shs_k + base;
        const double *uu = w->shs_u + base, *om = w->shs_omu + base;
        const double *ww = w->shs_wt + base;
        double sc = 0.0;
        for (unsigned h = 0; h < w->shs_n[g]; h++)
            sc += ww[h] * (om[h] * mag[kk[h]] + uu[h] * mag[kk[h] + 1]);
        w->grid_s[g] = sc;
        smax = fmax(smax, sc);
    }
    if (!(smax > 0.0))
        return;
    /* Local maxima above 30 % of the best, strongest first. */
    double *cf = w->cand_f + k * MAX_CAND, *cs = w->cand_s + k * MAX_CAND,
           *cr = w->cand_r + k * MAX_CAND;
    unsigned nc = 0;
    for (size_t g = 0; g < w->ngrid; g++) {
        const double sc = w->grid_s[g];
        if (sc < 0.3 * smax)
            continue;
        if (g > 0 && w->grid_s[g - 1] >= sc)
            continue;
        if (g + 1 < w->ngrid && w->grid_s[g + 1] > sc)
            continue;
        double f = w->grid_f[g], fsc = sc;
        if (g > 0 && g + 1 < w->ngrid) {
            /* Parabola in log f through the three grid scores. */
            const double a = w->grid_s[g - 1], c = w->grid_s[g + 1];
            const double curv = a - 2.0 * sc + c;
            if (curv < 0.0) {
                const double d = 0.5 * (a - c) / curv;
                f *= exp2(d / SHS_PER_OCTAVE);
                fsc = sc - 0.25 * (a - c) * d;
            }
        }
        /* Insert, keeping the MAX_CAND strongest in order. */
        unsigned pos = nc;
        while (pos > 0 && cs[pos - 1] < fsc)
            pos--;
        if (pos >= MAX_CAND)
            continue;
        const unsigned last = nc < MAX_CAND ? nc : MAX_CAND - 1;
        for (unsigned q = last; q > pos; q--) {
            cf[q] = cf[q - 1];
            cs[q] = cs[q - 1];
        }
        cf[pos] = f;
        cs[pos] = fsc;
        if (nc < MAX_CAND)
            nc++;
    }
    const double sbest = cs[0];
    for (unsigned c = 0; c < nc; c++) {
        cf[c] = refine_by_peaks(w, cf[c]);
        cs[c] /= sbest;
        cr[c] = periodicity_at(w, cf[c]);
    }
    w->ncand[k] = (unsigned char)nc;
}

/* ---- voicing ---------------------------------------------------------- */

void gls_analysis_f0_voicing(gls_signal_workspace *w, const double *x,
                             size_t n, size_t K)
{
    const gls_signal_options *p = &w->p;
    /* Voicing: loud enough and periodic enough (docs/analysis.md). An rms
     * below 1e-9 of the signal's largest magnitude is rounding noise (a
     * constant signal minus its computed mean), not a vibration. */
    double scale = 0.0;
    for (size_t i = 0; i < n; i++)
        scale = fmax(scale, fabs(x[i]));
    const double ref = K ? gls_analysis_percentile(w->fr_rms, K, 90.0,
                                                 w->sortbuf) : 0.0;
    const double floor_rms = fmax(fmax(p->min_amplitude, p->silence_ratio * ref),
                                  1e-9 * scale);
    for (size_t k = 0; k < K; k++) {
        double rmax = -1.0;
        for (unsigned c = 0; c < w->ncand[k]; c++)
            rmax = fmax(rmax, w->cand_r[k * MAX_CAND + c]);
        w->fr_voiced[k] = w->ncand[k] > 0 && w->fr_rms[k] > 0.0 &&
                          w->fr_rms[k] >= floor_rms &&
                          rmax >= p->voicing_threshold;
        w->fr_f[k] = NAN;
        w->fr_str[k] = w->ncand[k] ? w->cand_r[k * MAX_CAND] : 0.0;
    }
}

/* ---- f0: stage 2, continuity ----------------------------------------- */

/* Viterbi path through frames [a, b] (all voiced, with candidates). */
void gls_analysis_f0_viterbi(gls_signal_workspace *w, size_t a, size_t b)
{
    double cost[MAX_CAND], prev[MAX_CAND];
    for (unsigned c = 0; c < w->ncand[a]; c++)
        prev[c] = 1.0 - w->cand_s[a * MAX_CAND + c];
    for (size_t k = a + 1; k <= b; k++) {
        const double *cf = w->cand_f + k * MAX_CAND;
        const double *pf = w->cand_f + (k - 1) * MAX_CAND;
        for (unsigned c = 0; c < w->ncand[k]; c++) {
            double best = INFINITY;
            unsigned arg = 0;
            for (unsigned q = 0; q < w->ncand[k - 1]; q++) {
                const double v =
                    prev[q] + OCTAVE_COST * fabs(log2(cf[c] / pf[q]));
                if (v < best) {
                    best = v;
                    arg = q;
                }
            }
            cost[c] = best + 1.0 - w->cand_s[k * MAX_CAND + c];
            w->cand_back[k * MAX_CAND + c] = (unsigned char)arg;
        }
        memcpy(prev, cost, w->ncand[k] * sizeof(double));
    }
    unsigned arg = 0;
    for (unsigned c = 1; c < w->ncand[b]; c++)
        if (prev[c] < prev[arg])
            arg = c;
    for (size_t k = b + 1; k-- > a;) {
        w->fr_f[k] = w->cand_f[k * MAX_CAND + arg];
        w->fr_str[k] = w->cand_r[k * MAX_CAND + arg];
        if (k > a)
            arg = w->cand_back[k * MAX_CAND + arg];
    }
}

/* ---- f0: stage 3, refinement against the glide ----------------------- */

/* Least-squares slope (Hz per hop) of the contour over frames [a, b]. */
static double slope_per_hop(const double *f, size_t a, size_t b)
{
    if (b <= a)
        return 0.0;
    const double m = 0.5 * (double)(b - a);
    double num = 0.0, den = 0.0, mean = 0.0;
    for (size_t k = a; k <= b; k++)
        mean += f[k];
    mean /= (double)(b - a + 1);
    for (size_t k = a; k <= b; k++) {
        const double u = (double)(k - a) - m;
        num += u * (f[k] - mean);
        den += u * u;
    }
    return num / den;
}

/* Builds the contour of frames [a, b] at the samples [s0, s1): linear
 * between frame centres, and beyond the first and last centres continued
 * with the slope fitted over up to six end frames (a constant there would
 * bend the phase model and bias the end frames of a glide); its phase Phi
 * by the trapezoidal rule (exact for a piecewise-linear f), and the
 * phasor exp(-i Phi). */
static void build_phase(gls_signal_workspace *w, size_t a, size_t b,
                        size_t s0, size_t s1)
{
    const size_t half = (w->win_n - 1) / 2, H = w->hop_n;
    const double *fr = w->fr_f;
    const double sa = slope_per_hop(fr, a, b - a > 5 ? a + 5 : b);
    const double sb = slope_per_hop(fr, b - a > 5 ? b - 5 : a, b);
    size_t k = a;
    double phi = 0.0;
    for (size_t i = s0; i < s1; i++) {
        while (k < b && i >= (k + 1) * H + half)
            k++;
        const size_t ck = k * H + half;
        double f;
        if (i < ck && k == a) {
            f = fr[a] - sa * (double)(ck - i) / (double)H;
            f = fmin(fmax(f, 0.5 * fr[a]), 2.0 * fr[a]);
        } else if (k == b) {
            f = fr[b] + sb * (double)(i - ck) / (double)H;
            f = fmin(fmax(f, 0.5 * fr[b]), 2.0 * fr[b]);
        } else {
            const double u = (double)(i - ck) / (double)H;
            f = (1.0 - u) * fr[k] + u * fr[k + 1];
        }
        if (i > s0)
            phi += M_PI * (w->trk_f[i - 1] + f) / w->fs_hz;
        w->trk_f[i] = f;
        w->ph_phi[i] = phi;
        w->ph_re[i] = cos(phi);
        w->ph_im[i] = -sin(phi);
    }
}


/* Residual frequency (Hz) of frame k against the phasor, from the
 * derivative-window ratio of each harmonic (Z'_h / Z_h = -i 2 pi h df for
 * a stationary residual), combined with weights h^2 |Z_h|^2 (inverse
 * variances). The window is a Hann window of a whole number of periods of
 * the frame's current f0 (the number nearest to the analysis window's, or
 * fewer if that does not fit in [s0, s1)): every other harmonic, and every
 * harmonic's negative-frequency image, then falls on a zero of the
 * window's transform, so they do not leak into Z_h (with a fixed window a
 * pure tone at 4.9 periods per window is off by 0.05 %). Sets *fref to the
 * window-weighted mean of the contour. Returns NaN if the frame has no
 * energy. */
static double residual_hz(gls_signal_workspace *w, const double *x, size_t k,
                          size_t s0, size_t s1, double *fref)
{
    enum { HMAX = 64 };
    double zr[HMAX], zi[HMAX], dr[HMAX], di[HMAX];
    const double fs = w->fs_hz, f = w->fr_f[k];
    const size_t c = k * w->hop_n + (w->win_n - 1) / 2;
    const unsigned hm = harmonics_below(w, f);
    double periods = nearbyint((double)w->win_n * f / fs);
    size_t L = 0;
    for (; periods >= 2.0; periods -= 1.0) {
        /* Samples strictly inside (-T/2, T/2). */
        L = (size_t)(ceil(0.5 * periods / f * fs) - 1.0);
        if (c >= s0 + L && c + L < s1)
            break;
    }
    if (periods < 2.0)
        return NAN;
    const double T = periods / f;
    const double step = 2.0 * M_PI / (T * fs);
    const double rc = cos(step), rs = sin(step);
    /* cos and sin of 2 pi t / T, advanced by rotation. */
    const double t0 = -(double)L / fs;
    double cw = cos(2.0 * M_PI * t0 / T), sn = sin(2.0 * M_PI * t0 / T);
    double sw = 0.0, swx = 0.0, swf = 0.0;
    const size_t first = c - L, count = 2 * L + 1;
    for (size_t j = 0; j < count; j++) {
        const double wj = 0.5 * (1.0 + cw);
        sw += wj;
        swx += wj * x[first + j];
        swf += wj * w->trk_f[first + j];
        const double t = cw * rc - sn * rs;
        sn = sn * rc + cw * rs;
        cw = t;
    }
    if (!(sw > 0.0))
        return NAN;
    const double mean = swx / sw;
    *fref = swf / sw;
    for (unsigned h = 0; h < hm; h++)
        zr[h] = zi[h] = dr[h] = di[h] = 0.0;
    cw = cos(2.0 * M_PI * t0 / T);
    sn = sin(2.0 * M_PI * t0 / T);
    if (count <= w->res_cap) {
        /* Harmonic by harmonic over the samples: each sum in the
         * samples' order and each power of the phasor by the same
         * products as sample by sample (below), so the same numbers, but
         * the samples' products are independent and the sums' chains
         * interleave two harmonics. */
        double *ta = w->res_a, *td = w->res_d, *qr = w->res_qr, *qi = w->res_qi;
        const double *pr = w->ph_re + first, *pim = w->ph_im + first;
        for (size_t j = 0; j < count; j++) {
            const double v = x[first + j] - mean;
            ta[j] = 0.5 * (1.0 + cw) * v;
            td[j] = -(M_PI / T) * sn * v;
            qr[j] = pr[j];
            qi[j] = pim[j];
            const double t = cw * rc - sn * rs;
            sn = sn * rc + cw * rs;
            cw = t;
        }
        unsigned h = 0;
        for (; h + 1 < hm; h += 2) {
            double zr0 = 0.0, zi0 = 0.0, dr0 = 0.0, di0 = 0.0;
            double zr1 = 0.0, zi1 = 0.0, dr1 = 0.0, di1 = 0.0;
            for (size_t j = 0; j < count; j++) {
                const double a = ta[j], d = td[j], p_r = pr[j], p_i = pim[j];
                double q_r = qr[j], q_i = qi[j];
                zr0 += a * q_r;
                zi0 += a * q_i;
                dr0 += d * q_r;
                di0 += d * q_i;
                double t = q_r * p_r - q_i * p_i;
                q_i = q_r * p_i + q_i * p_r;
                q_r = t;
                zr1 += a * q_r;
                zi1 += a * q_i;
                dr1 += d * q_r;
                di1 += d * q_i;
                t = q_r * p_r - q_i * p_i;
                qi[j] = q_r * p_i + q_i * p_r;
                qr[j] = t;
            }
            zr[h] = zr0, zi[h] = zi0, dr[h] = dr0, di[h] = di0;
            zr[h + 1] = zr1, zi[h + 1] = zi1, dr[h + 1] = dr1, di[h + 1] = di1;
        }
        for (; h < hm; h++) {
            double zr0 = 0.0, zi0 = 0.0, dr0 = 0.0, di0 = 0.0;
            for (size_t j = 0; j < count; j++) {
                zr0 += ta[j] * qr[j];
                zi0 += ta[j] * qi[j];
                dr0 += td[j] * qr[j];
                di0 += td[j] * qi[j];
            }
            zr[h] = zr0, zi[h] = zi0, dr[h] = dr0, di[h] = di0;
        }
    } else {
        for (size_t j = 0; j < count; j++) {
            const double v = x[first + j] - mean;
            const double a = 0.5 * (1.0 + cw) * v, d = -(M_PI / T) * sn * v;
            const double pr = w->ph_re[first + j], pi = w->ph_im[first + j];
            double qr = pr, qi = pi; /* phasor^h */
            for (unsigned h = 0; h < hm; h++) {
                zr[h] += a * qr;
                zi[h] += a * qi;
                dr[h] += d * qr;
                di[h] += d * qi;
                const double t = qr * pr - qi * pi;
                qi = qr * pi + qi * pr;
                qr = t;
            }
            const double t = cw * rc - sn * rs;
            sn = sn * rc + cw * rs;
            cw = t;
        }
    }
    /* df = -Im(Z' conj Z) / (2 pi h |Z|^2), weighted by h^2 |Z|^2. */
    double num = 0.0, den = 0.0;
    for (unsigned h = 0; h < hm; h++) {
        const double hh = (double)(h + 1);
        const double im = di[h] * zr[h] - dr[h] * zi[h];
        num += -hh * im / (2.0 * M_PI);
        den += hh * hh * (zr[h] * zr[h] + zi[h] * zi[h]);
    }
    return den > 0.0 ? num / den : NAN;
}

void gls_analysis_run_span(const gls_signal_workspace *w, size_t n, size_t a,
                           size_t b, size_t *s0, size_t *s1)
{
    *s0 = a * w->hop_n;
    *s1 = b * w->hop_n + w->win_n;
    if (*s1 > n)
        *s1 = n;
}

/* Stage 3 on the voiced run of frames [a, b] of x; the final contour's
 * phase stays in the workspace for the envelope (envelope.c). */
void gls_analysis_f0_refine(gls_signal_workspace *w, const double *x,
                            size_t n, size_t a, size_t b)
{
    size_t s0, s1;
    gls_analysis_run_span(w, n, a, b, &s0, &s1);
    for (int pass = 0; pass < REFINE_PASSES; pass++) {
        build_phase(w, a, b, s0, s1);
        for (size_t k = a; k <= b; k++) {
            double fref;
            const double df = residual_hz(w, x, k, s0, s1, &fref);
            /* First pass: relative to the window-mean of the (jittery)
             * coarse contour; later passes: relative to the smooth contour
             * at the frame centre, which removes the glide's curvature
             * bias (the window-weighted mean of f differs from f at the
             * centre by about f'' sigma_t^2 / 2). */
            const double base =
                pass == 0 ? fref : w->trk_f[k * w->hop_n + (w->win_n - 1) / 2];
            const double f = base + df;
            w->fr_tmp[k] =
                isfinite(f) && fabs(f - w->fr_f[k]) < 0.05 * w->fr_f[k]
                    ? f
                    : w->fr_f[k];
        }
        memcpy(w->fr_f + a, w->fr_tmp + a, (b - a + 1) * sizeof(double));
    }
    build_phase(w, a, b, s0, s1);
}
