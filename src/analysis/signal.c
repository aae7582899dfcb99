/* Signal analysis: f0 contour, envelope, glottal cycles and metrics (see
 * glissando/signal.h; the methods and their reasons are in
 * docs/analysis.md).
 *
 * f0 in three stages, per analysis frame:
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
 *     the frame centre, which removes the bias of a curved glide.
 * The envelope folds the samples around each frame onto that phase and
 * fits the peak of the average cycle. Cycles are found independently, by
 * rising crossings of a level between the running minimum and maximum. */
#include "glissando/signal.h"

#include "common/linsolve.h"

#include <fftw3.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Candidates kept per frame for the Viterbi search. */
enum { MAX_CAND = 5 };
/* Subharmonic-summation grid density (points per octave) and the weight
 * ratio of successive harmonics (Hermes 1988 uses 0.84). */
#define SHS_PER_OCTAVE 96.0
#define SHS_DECAY 0.84
/* Viterbi cost of an octave jump between neighbouring frames, against a
 * local cost 1 - S/S_best in [0, 1]. */
#define OCTAVE_COST 0.5
/* Refinement passes against the glide (stage 3). */
enum { REFINE_PASSES = 2 };
/* Envelope by synchronous folding (fold_peak): span in analysis windows,
 * phase bins, and the level (fraction of the folded cycle's range) above
 * which the peak is fitted. */
#define FOLD_WINDOWS 3
#define FOLD_BINS 48
#define FOLD_LEVEL 0.8
/* Highest harmonic frequency used, as a fraction of fs (leaves room for
 * the window's main lobe below Nyquist). */
#define NYQ_FRACTION 0.45

struct gls_signal_workspace {
    gls_signal_options p;
    double fs_hz;
    size_t capacity;   /* largest signal (samples) */
    size_t max_frames; /* frames of a capacity-long signal */
    size_t max_cyc;    /* cycles of a capacity-long signal */
    size_t win_n;      /* window length (samples, odd) */
    size_t hop_n;      /* hop (samples) */
    size_t nfft;       /* FFT length (power of two >= 4 win_n) */
    size_t max_lag;    /* longest period looked for (samples) + 2 */
    size_t run_n;      /* running min/max/mean window (samples, odd) */
    /* FFTW buffers and plans (fftw_malloc'd). */
    double *fft_in;
    fftw_complex *spec;
    fftw_complex *pw;
    double *acf;
    fftw_plan fwd, inv;
    /* Everything else lives in one block. */
    void *block;
    double *win;      /* win_n: Hann window */
    double *win_acf;  /* max_lag + 1: normalised window autocorrelation */
    double *mag;      /* nfft/2 + 1: magnitude spectrum */
    size_t ngrid;
    double *grid_f;   /* ngrid: SHS candidate frequencies (Hz) */
    double *grid_s;   /* ngrid: SHS scores of the current frame */
    /* per frame */
    double *fr_rms, *fr_f, *fr_str, *fr_tmp;
    double *fr_env;  /* envelope by synchronous folding */
    double *cand_f, *cand_s, *cand_r; /* max_frames x MAX_CAND */
    unsigned char *ncand, *cand_back, *fr_voiced;
    /* per sample */
    double *trk_f;   /* contour interpolated to samples (Hz) */
    double *ph_re, *ph_im; /* demodulating phasor exp(-i Phi) */
    double *ph_phi;  /* Phi itself (rad) */
    double *lo, *hi; /* running minimum and maximum */
    double *ybuf;    /* detrended signal */
    double *sortbuf; /* percentile work */
    size_t *dq;      /* run_n + 1: monotone deque of indices */
    gls_signal_cycle *cyc; /* max_cyc: the last cycles found */
    size_t ncyc;
};

gls_signal_options gls_signal_default_options(void)
{
    gls_signal_options p;
    memset(&p, 0, sizeof p);
    p.fmin_hz = 80.0;
    p.fmax_hz = 1000.0;
    p.window_s = 0.0;
    p.hop_s = 0.005;
    p.voicing_threshold = 0.45;
    p.silence_ratio = 0.05;
    p.min_amplitude = 0.0;
    p.closed_level = 0.0;
    p.open_level = 0.25;
    p.oq_level = 0.05;
    p.harmonics = 8;
    p.remove_trend = 0;
    p.progress = NULL;
    p.progress_user = NULL;
    return p;
}

/* ---- allocation ------------------------------------------------------ */

/* Reserves count items of size bytes at *offset (aligned to 16), failing
 * on overflow. */
static int reserve(size_t *offset, size_t count, size_t size, size_t *at)
{
    const size_t align = 16;
    size_t o = (*offset + align - 1) / align * align;
    if (o < *offset || (size && count > (SIZE_MAX - o) / size))
        return -1;
    *at = o;
    *offset = o + count * size;
    return 0;
}

static gls_status check_params(const gls_signal_options *p, double fs_hz,
                               gls_diag *diag)
{
    if (!isfinite(fs_hz) || fs_hz <= 0.0 || fs_hz > 1e7) {
        gls_diag_set(diag, "sampling rate %g Hz must be > 0 and <= 1e7",
                     fs_hz);
        return GLS_ERANGE;
    }
    if (!isfinite(p->fmin_hz) || p->fmin_hz <= 0.0) {
        gls_diag_set(diag, "fmin %g Hz must be > 0", p->fmin_hz);
        return GLS_ERANGE;
    }
    const double fmax = fmin(p->fmax_hz, NYQ_FRACTION * fs_hz);
    if (!isfinite(p->fmax_hz) || !(fmax > p->fmin_hz * 1.05)) {
        gls_diag_set(diag, "fmax %g Hz must exceed fmin %g Hz (and f0 up "
                     "to 0.45 fs = %g Hz can be tracked)", p->fmax_hz,
                     p->fmin_hz, NYQ_FRACTION * fs_hz);
        return GLS_ERANGE;
    }
    if (fs_hz / p->fmin_hz > 1e6) {
        gls_diag_set(diag, "fmin %g Hz is too low for %g Hz sampling: "
                     "periods over 1e6 samples", p->fmin_hz, fs_hz);
        return GLS_ERANGE;
    }
    if (!isfinite(p->window_s) || p->window_s < 0.0) {
        gls_diag_set(diag, "window %g s must be >= 0 (0: default)",
                     p->window_s);
        return GLS_ERANGE;
    }
    if (p->window_s > 0.0 && p->window_s * p->fmin_hz < 2.0) {
        gls_diag_set(diag, "window %g s holds less than two periods of "
                     "fmin %g Hz: make it at least %g s or raise fmin",
                     p->window_s, p->fmin_hz, 2.0 / p->fmin_hz);
        return GLS_ERANGE;
    }
    if (p->window_s * fs_hz > 1e7) {
        gls_diag_set(diag, "window %g s is over 1e7 samples", p->window_s);
        return GLS_ERANGE;
    }
    if (!isfinite(p->hop_s) || p->hop_s <= 0.0 || p->hop_s > 10.0) {
        gls_diag_set(diag, "hop %g s must be > 0 and <= 10 s", p->hop_s);
        return GLS_ERANGE;
    }
    if (!isfinite(p->voicing_threshold) || p->voicing_threshold < 0.0 ||
        p->voicing_threshold > 1.0) {
        gls_diag_set(diag, "voicing threshold %g must be in [0, 1]",
                     p->voicing_threshold);
        return GLS_ERANGE;
    }
    if (!isfinite(p->silence_ratio) || p->silence_ratio < 0.0 ||
        p->silence_ratio >= 1.0) {
        gls_diag_set(diag, "silence ratio %g must be in [0, 1)",
                     p->silence_ratio);
        return GLS_ERANGE;
    }
    if (!isfinite(p->min_amplitude) || p->min_amplitude < 0.0) {
        gls_diag_set(diag, "minimum amplitude %g must be >= 0",
                     p->min_amplitude);
        return GLS_ERANGE;
    }
    if (isinf(p->closed_level)) {
        gls_diag_set(diag, "closed level must be finite or NaN");
        return GLS_ERANGE;
    }
    if (!(p->open_level > 0.0 && p->open_level < 0.8)) {
        gls_diag_set(diag, "opening level %g must be in (0, 0.8)",
                     p->open_level);
        return GLS_ERANGE;
    }
    if (!(p->oq_level >= 0.0 && p->oq_level < 1.0)) {
        gls_diag_set(diag, "open-quotient level %g must be in [0, 1)",
                     p->oq_level);
        return GLS_ERANGE;
    }
    if (p->harmonics < 1 || p->harmonics > 64) {
        gls_diag_set(diag, "harmonics %u must be 1 to 64", p->harmonics);
        return GLS_ERANGE;
    }
    return GLS_OK;
}

static size_t frames_of(size_t n, size_t win_n, size_t hop_n)
{
    return n < win_n ? 0 : (n - win_n) / hop_n + 1;
}

static size_t cycles_of(size_t n, double fs_hz, double fmax_hz)
{
    /* Accepted cycles are at least 0.95 / fmax long and do not overlap. */
    return (size_t)((double)n / fs_hz * fmax_hz / 0.95) + 2;
}

/* Hann window of odd length n, zero just outside the ends (so that every
 * sample carries weight). */
static void hann(size_t n, double *w)
{
    const double half = 0.5 * (double)(n - 1);
    for (size_t j = 0; j < n; j++)
        w[j] = 0.5 * (1.0 + cos(2.0 * M_PI * ((double)j - half) /
                                (double)(n + 1)));
}

/* Autocorrelation of the frame in fft_in (zero-padded) into acf, through
 * the power spectrum (Wiener-Khinchin); also fills mag. */
static void spectrum_and_acf(gls_signal_workspace *w)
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

gls_status gls_signal_alloc(gls_signal_workspace **out, double fs_hz,
                            size_t max_samples, const gls_signal_options *pp,
                            gls_diag *diag)
{
    if (!out)
        return GLS_EINVAL;
    *out = NULL;
    gls_signal_options p = pp ? *pp : gls_signal_default_options();
    gls_status st = check_params(&p, fs_hz, diag);
    if (st != GLS_OK)
        return st;
    if (max_samples < 1 || max_samples > ((size_t)1 << 34)) {
        gls_diag_set(diag, "signal length %zu must be 1 to 2^34 samples",
                     max_samples);
        return GLS_ERANGE;
    }
    p.fmax_hz = fmin(p.fmax_hz, NYQ_FRACTION * fs_hz);
    /* Default window: four periods of the lowest f0 (docs/analysis.md). */
    const double window_s = p.window_s > 0.0 ? p.window_s : 4.0 / p.fmin_hz;
    size_t win_n = (size_t)lround(window_s * fs_hz);
    win_n |= 1u; /* odd: the centre is a sample */
    if (win_n < 9)
        win_n = 9;
    size_t hop_n = (size_t)lround(p.hop_s * fs_hz);
    if (hop_n < 1)
        hop_n = 1;
    size_t nfft = 64;
    while (nfft < 4 * win_n)
        nfft *= 2;
    const size_t max_lag = (size_t)ceil(fs_hz / p.fmin_hz) + 2;
    size_t run_n = (size_t)ceil(fs_hz / p.fmin_hz) | 1u;
    p.window_s = (double)win_n / fs_hz;
    p.hop_s = (double)hop_n / fs_hz;

    gls_signal_workspace *w = calloc(1, sizeof *w);
    if (!w) {
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    w->p = p;
    w->fs_hz = fs_hz;
    w->capacity = max_samples;
    w->win_n = win_n;
    w->hop_n = hop_n;
    w->nfft = nfft;
    w->max_lag = max_lag;
    w->run_n = run_n;
    w->max_frames = frames_of(max_samples, win_n, hop_n);
    w->max_cyc = cycles_of(max_samples, fs_hz, p.fmax_hz);
    w->ngrid = (size_t)floor(SHS_PER_OCTAVE * log2(p.fmax_hz / p.fmin_hz)) + 1;

    const size_t nb = nfft / 2 + 1, mf = w->max_frames ? w->max_frames : 1;
    const size_t ns = max_samples;
    size_t off = 0, a_win, a_wacf, a_mag, a_gf, a_gs, a_rms, a_f,
           a_str, a_tmp, a_cf, a_cs, a_cr, a_nc, a_cb, a_fv, a_trk, a_pre,
           a_pim, a_phi, a_env, a_lo, a_hi, a_y, a_sort, a_dq, a_cyc;
    if (reserve(&off, win_n, sizeof(double), &a_win) ||
        reserve(&off, max_lag + 1, sizeof(double), &a_wacf) ||
        reserve(&off, nb, sizeof(double), &a_mag) ||
        reserve(&off, w->ngrid, sizeof(double), &a_gf) ||
        reserve(&off, w->ngrid, sizeof(double), &a_gs) ||
        reserve(&off, mf, sizeof(double), &a_rms) ||
        reserve(&off, mf, sizeof(double), &a_f) ||
        reserve(&off, mf, sizeof(double), &a_str) ||
        reserve(&off, mf, sizeof(double), &a_tmp) ||
        reserve(&off, mf * MAX_CAND, sizeof(double), &a_cf) ||
        reserve(&off, mf * MAX_CAND, sizeof(double), &a_cs) ||
        reserve(&off, mf * MAX_CAND, sizeof(double), &a_cr) ||
        reserve(&off, mf, 1, &a_nc) ||
        reserve(&off, mf * MAX_CAND, 1, &a_cb) ||
        reserve(&off, mf, 1, &a_fv) ||
        reserve(&off, ns, sizeof(double), &a_trk) ||
        reserve(&off, ns, sizeof(double), &a_pre) ||
        reserve(&off, ns, sizeof(double), &a_pim) ||
        reserve(&off, ns, sizeof(double), &a_phi) ||
        reserve(&off, mf, sizeof(double), &a_env) ||
        reserve(&off, ns, sizeof(double), &a_lo) ||
        reserve(&off, ns, sizeof(double), &a_hi) ||
        reserve(&off, ns, sizeof(double), &a_y) ||
        reserve(&off, ns > mf ? ns : mf, sizeof(double), &a_sort) ||
        reserve(&off, run_n + 1, sizeof(size_t), &a_dq) ||
        reserve(&off, w->max_cyc, sizeof(gls_signal_cycle), &a_cyc)) {
        free(w);
        gls_diag_set(diag, "signal of %zu samples is too long", max_samples);
        return GLS_ERANGE;
    }
    w->block = malloc(off ? off : 1);
    w->fft_in = fftw_malloc(nfft * sizeof(double));
    w->acf = fftw_malloc(nfft * sizeof(double));
    w->spec = fftw_malloc(nb * sizeof(fftw_complex));
    w->pw = fftw_malloc(nb * sizeof(fftw_complex));
    if (!w->block || !w->fft_in || !w->acf || !w->spec || !w->pw) {
        gls_signal_free(w);
        gls_diag_set(diag, "out of memory for a %zu-sample workspace",
                     max_samples);
        return GLS_ENOMEM;
    }
    char *b = w->block;
    w->win = (double *)(void *)(b + a_win);
    w->win_acf = (double *)(void *)(b + a_wacf);
    w->mag = (double *)(void *)(b + a_mag);
    w->grid_f = (double *)(void *)(b + a_gf);
    w->grid_s = (double *)(void *)(b + a_gs);
    w->fr_rms = (double *)(void *)(b + a_rms);
    w->fr_f = (double *)(void *)(b + a_f);
    w->fr_str = (double *)(void *)(b + a_str);
    w->fr_tmp = (double *)(void *)(b + a_tmp);
    w->cand_f = (double *)(void *)(b + a_cf);
    w->cand_s = (double *)(void *)(b + a_cs);
    w->cand_r = (double *)(void *)(b + a_cr);
    w->ncand = (unsigned char *)(b + a_nc);
    w->cand_back = (unsigned char *)(b + a_cb);
    w->fr_voiced = (unsigned char *)(b + a_fv);
    w->trk_f = (double *)(void *)(b + a_trk);
    w->ph_re = (double *)(void *)(b + a_pre);
    w->ph_im = (double *)(void *)(b + a_pim);
    w->ph_phi = (double *)(void *)(b + a_phi);
    w->fr_env = (double *)(void *)(b + a_env);
    w->lo = (double *)(void *)(b + a_lo);
    w->hi = (double *)(void *)(b + a_hi);
    w->ybuf = (double *)(void *)(b + a_y);
    w->sortbuf = (double *)(void *)(b + a_sort);
    w->dq = (size_t *)(void *)(b + a_dq);
    w->cyc = (gls_signal_cycle *)(void *)(b + a_cyc);

    /* Plans made once; ESTIMATE keeps creation fast and deterministic. */
    if (nfft > (size_t)INT32_MAX) {
        gls_signal_free(w);
        gls_diag_set(diag, "window too long for the FFT");
        return GLS_ERANGE;
    }
    w->fwd = fftw_plan_dft_r2c_1d((int)nfft, w->fft_in, w->spec,
                                  FFTW_ESTIMATE);
    w->inv = fftw_plan_dft_c2r_1d((int)nfft, w->pw, w->acf,
                                  FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    if (!w->fwd || !w->inv) {
        gls_signal_free(w);
        gls_diag_set(diag, "FFTW could not plan a %zu-point transform", nfft);
        return GLS_ENOMEM;
    }

    hann(win_n, w->win);
    /* The window's own autocorrelation, by the same route as a frame's,
     * divides out the taper (Boersma 1993, Eq. 9). */
    memset(w->fft_in, 0, nfft * sizeof(double));
    memcpy(w->fft_in, w->win, win_n * sizeof(double));
    spectrum_and_acf(w);
    for (size_t l = 0; l <= max_lag; l++)
        w->win_acf[l] = l < win_n ? w->acf[l] / w->acf[0] : 0.0;
    for (size_t g = 0; g < w->ngrid; g++)
        w->grid_f[g] = p.fmin_hz * exp2((double)g / SHS_PER_OCTAVE);
    *out = w;
    return GLS_OK;
}

void gls_signal_free(gls_signal_workspace *w)
{
    if (!w)
        return;
    if (w->fwd)
        fftw_destroy_plan(w->fwd);
    if (w->inv)
        fftw_destroy_plan(w->inv);
    fftw_free(w->fft_in);
    fftw_free(w->acf);
    fftw_free(w->spec);
    fftw_free(w->pw);
    free(w->block);
    free(w);
}

gls_signal_options gls_signal_get_options(const gls_signal_workspace *w)
{
    return w->p;
}

double gls_signal_fs_hz(const gls_signal_workspace *w) { return w->fs_hz; }

size_t gls_signal_capacity(const gls_signal_workspace *w)
{
    return w->capacity;
}

size_t gls_signal_frames(const gls_signal_workspace *w, size_t n)
{
    return frames_of(n, w->win_n, w->hop_n);
}

double gls_signal_frame_time(const gls_signal_workspace *w, size_t k)
{
    return ((double)(k * w->hop_n) + 0.5 * (double)(w->win_n - 1)) /
           w->fs_hz;
}

size_t gls_signal_max_cycles(const gls_signal_workspace *w, size_t n)
{
    return cycles_of(n, w->fs_hz, w->p.fmax_hz);
}

/* Size of a header rounded up so that an array placed after it is
 * aligned for any type. */
static size_t head_size(size_t size)
{
    const size_t a = _Alignof(max_align_t);
    return (size + a - 1) / a * a;
}

gls_status gls_signal_track_alloc(gls_signal_track **out, size_t cap)
{
    if (!out)
        return GLS_EINVAL;
    *out = NULL;
    const size_t per = 5 * sizeof(double) + 1;
    const size_t head = head_size(sizeof(gls_signal_track));
    if (cap > (SIZE_MAX - head - 1) / per)
        return GLS_ERANGE;
    gls_signal_track *t = malloc(head + cap * per + 1);
    if (!t)
        return GLS_ENOMEM;
    double *d = (double *)(void *)((char *)t + head);
    t->n = 0;
    t->cap = cap;
    t->t_s = d;
    t->f0_hz = d + cap;
    t->env = d + 2 * cap;
    t->strength = d + 3 * cap;
    t->rms = d + 4 * cap;
    t->voiced = (unsigned char *)(d + 5 * cap);
    *out = t;
    return GLS_OK;
}

void gls_signal_track_free(gls_signal_track *t) { free(t); }

gls_status gls_signal_cycles_alloc(gls_signal_cycles **out, size_t cap)
{
    if (!out)
        return GLS_EINVAL;
    *out = NULL;
    if (cap > (SIZE_MAX - sizeof(gls_signal_cycles) - 16) /
                  sizeof(gls_signal_cycle))
        return GLS_ERANGE;
    const size_t head = head_size(sizeof(gls_signal_cycles));
    gls_signal_cycles *c = malloc(head + cap * sizeof(gls_signal_cycle));
    if (!c)
        return GLS_ENOMEM;
    c->n = 0;
    c->cap = cap;
    c->c = (gls_signal_cycle *)(void *)((char *)c + head);
    *out = c;
    return GLS_OK;
}

void gls_signal_cycles_free(gls_signal_cycles *c) { free(c); }

/* ---- cycles ---------------------------------------------------------- */

/* Running minimum and maximum of y over a centred window of w->run_n
 * samples (clipped at the ends), by monotone deques: O(n). */
static void running_minmax(gls_signal_workspace *w, const double *y, size_t n)
{
    const size_t half = w->run_n / 2, cap = w->run_n + 1;
    size_t *dq = w->dq;
    for (int pass = 0; pass < 2; pass++) {
        double *out = pass ? w->hi : w->lo;
        const double sign = pass ? -1.0 : 1.0; /* minimum of sign * y */
        size_t head = 0, count = 0, next = 0;
        for (size_t i = 0; i < n; i++) {
            const size_t end = i + half < n ? i + half : n - 1;
            while (next <= end) {
                while (count &&
                       sign * y[dq[(head + count - 1) % cap]] >= sign * y[next])
                    count--;
                dq[(head + count) % cap] = next;
                count++;
                next++;
            }
            const size_t begin = i >= half ? i - half : 0;
            while (dq[head] < begin) {
                head = (head + 1) % cap;
                count--;
            }
            out[i] = y[dq[head]];
        }
    }
}

/* Time (samples) where d (the signal minus a threshold) crosses zero
 * upwards between samples i - 1 (d < 0) and i (d >= 0): the chord
 * between them, except at a corner. Glottal trajectories have corners
 * where the folds part (the flat closed phase meets a steep flank); a
 * chord from the last closed sample cuts the corner and opens the glottis
 * early by up to a sample. A corner shows as a slope before i - 1 much
 * smaller than after i; then the line through the first two samples of
 * the flank, i and i + 1, is extended back to zero instead. */
static double rise_time(const double *d, size_t n, size_t i)
{
    const double chord = (double)(i - 1) + d[i - 1] / (d[i - 1] - d[i]);
    if (i >= 2 && i + 1 < n) {
        const double before = d[i - 1] - d[i - 2], after = d[i + 1] - d[i];
        if (after > 0.0 && before < 0.3 * after) {
            const double t = (double)i - d[i] / after;
            if (t >= (double)(i - 1) && t <= (double)i)
                return t;
        }
    }
    return chord;
}

/* The same for a downward crossing between i (d > 0) and i + 1 (d <= 0):
 * at a corner (the flank ends in a flat closed phase after i + 1), the
 * line through i - 1 and i is extended forwards. */
static double fall_time(const double *d, size_t n, size_t i)
{
    const double chord = (double)i + d[i] / (d[i] - d[i + 1]);
    if (i >= 1 && i + 2 < n) {
        const double before = d[i] - d[i - 1], after = d[i + 2] - d[i + 1];
        if (before < 0.0 && fabs(after) < 0.3 * fabs(before)) {
            const double t = (double)i - d[i] / before;
            if (t >= (double)i && t <= (double)(i + 1))
                return t;
        }
    }
    return chord;
}

/* Measure of {t in [a, b] : y(t) > thr} (times in samples), with the
 * crossings placed by rise_time and fall_time. work holds the signal
 * minus thr over [a, b] and two samples either side. */
static double time_above(double *work, const double *y, size_t n, double a,
                         double b, double thr)
{
    if (b <= a || n < 2)
        return 0.0;
    const size_t i0 = a >= 1.0 ? (size_t)floor(a) - 1 : 0;
    size_t i1 = (size_t)ceil(b) + 1;
    if (i1 > n - 1)
        i1 = n - 1;
    const size_t m = i1 - i0 + 1;
    double *d = work;
    for (size_t j = 0; j < m; j++)
        d[j] = y[i0 + j] - thr;
    double total = 0.0;
    double open_at = d[0] > 0.0 ? (double)i0 - 1.0 : NAN; /* open since */
    for (size_t j = 1; j < m; j++) {
        if (d[j - 1] <= 0.0 && d[j] > 0.0) {
            open_at = (double)i0 + rise_time(d, m, j);
        } else if (d[j - 1] > 0.0 && d[j] <= 0.0 && !isnan(open_at)) {
            const double close_at = (double)i0 + fall_time(d, m, j - 1);
            total += fmax(0.0, fmin(close_at, b) - fmax(open_at, a));
            open_at = NAN;
        }
    }
    if (!isnan(open_at))
        total += fmax(0.0, b - fmax(open_at, a));
    return total;
}

/* Peak of a cycle around its largest sample m: a least-squares parabola
 * over the contiguous samples within the top 20 % of the cycle's range
 * when there are at least five (noise averages out); otherwise a cosine
 * through m - 1, m, m + 1 at the cycle's own frequency, which is exact
 * for a sinusoidal peak however coarse the sampling (6 samples a cycle at
 * 600 Hz and 3.7 kHz). Falls back to the sample itself. */
static void cycle_peak(const double *y, size_t n, size_t m, double trough,
                       double period_samples, double *peak, double *at)
{
    *peak = y[m];
    *at = (double)m;
    const double level = trough + 0.8 * (y[m] - trough);
    size_t a = m, b = m;
    const size_t reach = (size_t)(0.25 * period_samples) + 1;
    while (a > 0 && m - a < reach && y[a - 1] >= level)
        a--;
    while (b + 1 < n && b - m < reach && y[b + 1] >= level)
        b++;
    if (b - a + 1 >= 5) {
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0;
        for (size_t j = a; j <= b; j++) {
            const double u = (double)j - (double)m, u2 = u * u;
            s0 += 1;
            s1 += u;
            s2 += u2;
            s3 += u2 * u;
            s4 += u2 * u2;
            t0 += y[j];
            t1 += y[j] * u;
            t2 += y[j] * u2;
        }
        /* Solve [s0 s1 s2; s1 s2 s3; s2 s3 s4] [c0 c1 c2] = [t0 t1 t2]. */
        const double det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s3 * s2) +
                           s2 * (s1 * s3 - s2 * s2);
        if (fabs(det) > 0.0) {
            const double c0 = (t0 * (s2 * s4 - s3 * s3) -
                               s1 * (t1 * s4 - s3 * t2) +
                               s2 * (t1 * s3 - s2 * t2)) / det;
            const double c1 = (s0 * (t1 * s4 - t2 * s3) -
                               t0 * (s1 * s4 - s3 * s2) +
                               s2 * (s1 * t2 - t1 * s2)) / det;
            const double c2 = (s0 * (s2 * t2 - s3 * t1) -
                               s1 * (s1 * t2 - s2 * t1) +
                               t0 * (s1 * s3 - s2 * s2)) / det;
            if (c2 < 0.0) {
                const double u = -c1 / (2.0 * c2);
                if (u >= (double)a - (double)m && u <= (double)b - (double)m) {
                    *peak = c0 + c1 * u + c2 * u * u;
                    *at = (double)m + u;
                }
            }
        }
        return;
    }
    if (m == 0 || m + 1 >= n)
        return;
    const double ym = y[m - 1], y0 = y[m], yp = y[m + 1];
    const double theta = 2.0 * M_PI / period_samples; /* rad per sample */
    double pk, u;
    if (theta > 0.3 && theta < 2.5) {
        const double alpha = (y0 - 0.5 * (ym + yp)) / (1.0 - cos(theta));
        const double beta = (yp - ym) / (2.0 * sin(theta));
        if (!(alpha > 0.0))
            return;
        pk = y0 - alpha + hypot(alpha, beta);
        u = atan2(beta, alpha) / theta;
    } else {
        const double curv = ym - 2.0 * y0 + yp;
        if (!(curv < 0.0))
            return;
        u = 0.5 * (ym - yp) / curv;
        pk = y0 - 0.25 * (ym - yp) * u;
    }
    if (fabs(u) <= 1.0 && pk >= y0 && pk <= y0 + 0.5 * (y0 - trough)) {
        *peak = pk;
        *at = (double)m + u;
    }
}

/* Percentile of x[0..n) (finite values) using work (n doubles). */
static double percentile_of(const double *x, size_t n, double pct,
                            double *work)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]))
            work[m++] = x[i];
    if (!m)
        return NAN;
    gsl_sort(work, 1, m);
    return gsl_stats_quantile_from_sorted_data(work, 1, m, pct / 100.0);
}

static gls_status check_samples(const double *x, size_t n, gls_diag *diag)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            if (diag) {
                gls_diag_clear(diag);
                diag->line = i + 1;
            }
            gls_diag_set(diag, "sample %zu is not a finite number", i + 1);
            return GLS_ERANGE;
        }
    }
    return GLS_OK;
}

/* Signal the cycles are measured on: x itself, or x minus its running
 * mean over run_n samples (remove_trend). */
static const double *cycle_signal(gls_signal_workspace *w, const double *x,
                                  size_t n)
{
    if (!w->p.remove_trend)
        return x;
    const size_t half = w->run_n / 2;
    /* A running sum, updated incrementally and summed afresh every 4096
     * samples so that rounding cannot drift. */
    double sum = 0.0;
    size_t a = 0, b = 0; /* window [a, b) */
    for (size_t i = 0; i < n; i++) {
        const size_t lo = i >= half ? i - half : 0;
        const size_t hi = i + half + 1 < n ? i + half + 1 : n;
        if ((i & 4095u) == 0) {
            sum = 0.0;
            for (size_t j = lo; j < hi; j++)
                sum += x[j];
            a = lo;
            b = hi;
        }
        while (b < hi)
            sum += x[b++];
        while (a < lo)
            sum -= x[a++];
        w->ybuf[i] = x[i] - sum / (double)(hi - lo);
    }
    return w->ybuf;
}

/* The cycle finder on y (already validated), into w->cyc. */
static void find_cycles(gls_signal_workspace *w, const double *y, size_t n)
{
    const gls_signal_options *p = &w->p;
    const double fs = w->fs_hz;
    w->ncyc = 0;
    if (n < 3)
        return;
    running_minmax(w, y, n);
    /* Reference range: 90th percentile of the running range, sampled a
     * few times a period. */
    const size_t step = w->run_n / 4 + 1;
    size_t m = 0;
    for (size_t i = 0; i < n; i += step)
        w->sortbuf[m++] = w->hi[i] - w->lo[i];
    gsl_sort(w->sortbuf, 1, m);
    const double ref = gsl_stats_quantile_from_sorted_data(w->sortbuf, 1, m,
                                                           0.9);
    const double floor_range = fmax(fmax(p->silence_ratio * ref,
                                         2.0 * p->min_amplitude), 1e-300);
    const double ol = p->open_level;
    const double rise = 0.5 + 0.5 * ol;
    /* Hysteresis: an upward crossing of the opening level counts only if
     * the signal has risen above `rise` of the range since the last one,
     * so noise on the flank cannot open the glottis twice. (A separate,
     * lower re-arming level would miss cycles whose sampled trough stays
     * above it, as at 6 samples a cycle with noise.) */
    int risen = 1;
    double last_open = -1.0; /* sample time of the previous opening */
    for (size_t i = 0; i < n; i++) {
        const double lo = w->lo[i], range = w->hi[i] - lo;
        if (!risen && y[i] >= lo + rise * range)
            risen = 1;
        if (!risen || i == 0 || range < floor_range)
            continue;
        const double d1 = y[i] - (lo + ol * range);
        const double d0 = y[i - 1] - (w->lo[i - 1] +
                                      ol * (w->hi[i - 1] - w->lo[i - 1]));
        if (!(d0 < 0.0 && d1 >= 0.0))
            continue;
        /* The chord between the samples: the opening threshold lies on
         * the flank, where (unlike at the corner of the closed phase, see
         * rise_time) a chord is the better interpolant. */
        const double t_open = (double)(i - 1) + d0 / (d0 - d1);
        risen = 0;
        if (last_open >= 0.0) {
            const double per = t_open - last_open; /* samples */
            const double f0 = fs / per;
            if (f0 >= 0.95 * p->fmin_hz && f0 <= p->fmax_hz / 0.95 &&
                w->ncyc < w->max_cyc) {
                const size_t i0 = (size_t)ceil(last_open);
                size_t i1 = (size_t)floor(t_open);
                if (i1 >= n)
                    i1 = n - 1;
                size_t im = i0;
                double tr = y[i0];
                for (size_t j = i0; j <= i1; j++) {
                    if (y[j] > y[im])
                        im = j;
                    if (y[j] < tr)
                        tr = y[j];
                }
                /* The interpolated ends belong to the cycle too. */
                tr = fmin(tr, fmin(y[i - 1], y[i0 > 0 ? i0 - 1 : 0]));
                if (y[im] - tr >= floor_range) {
                    gls_signal_cycle *c = &w->cyc[w->ncyc++];
                    double pk, at;
                    cycle_peak(y, n, im, tr, per, &pk, &at);
                    c->start_s = last_open / fs;
                    c->end_s = t_open / fs;
                    c->f0_hz = f0;
                    c->peak = pk;
                    c->peak_s = at / fs;
                    c->trough = tr;
                    const double closed =
                        isnan(p->closed_level) ? tr : p->closed_level;
                    if (pk <= closed) {
                        c->open_quotient = 0.0;
                    } else {
                        const double thr = closed + p->oq_level * (pk - closed);
                        c->open_quotient =
                            fmin(1.0, time_above(w->sortbuf, y, n, last_open,
                                                 t_open, thr) / per);
                    }
                    c->voiced = 1;
                }
            }
        }
        last_open = t_open;
    }
}

gls_status gls_signal_cycles_find(gls_signal_workspace *w, const double *x,
                                  size_t n, gls_signal_cycles *out,
                                  gls_diag *diag)
{
    if (!w || !x || !out)
        return GLS_EINVAL;
    out->n = 0;
    if (n > w->capacity) {
        gls_diag_set(diag, "signal of %zu samples exceeds the workspace's "
                     "%zu", n, w->capacity);
        return GLS_ERANGE;
    }
    if (out->cap < gls_signal_max_cycles(w, n)) {
        gls_diag_set(diag, "cycle array holds %zu, needs %zu", out->cap,
                     gls_signal_max_cycles(w, n));
        return GLS_ERANGE;
    }
    gls_status st = check_samples(x, n, diag);
    if (st != GLS_OK)
        return st;
    find_cycles(w, cycle_signal(w, x, n), n);
    memcpy(out->c, w->cyc, w->ncyc * sizeof *w->cyc);
    out->n = w->ncyc;
    return GLS_OK;
}

/* ---- f0: stage 1, one frame ------------------------------------------ */

/* Magnitude spectrum at frequency f (Hz), linearly interpolated. */
static double mag_at(const gls_signal_workspace *w, double f)
{
    const double b = f * (double)w->nfft / w->fs_hz;
    const size_t k = (size_t)b;
    if (k + 1 >= w->nfft / 2 + 1)
        return 0.0;
    const double u = b - (double)k;
    return (1.0 - u) * w->mag[k] + u * w->mag[k + 1];
}

static unsigned harmonics_below(const gls_signal_workspace *w, double f)
{
    const double hmax = floor(NYQ_FRACTION * w->fs_hz / f);
    if (hmax < 1.0)
        return 1;
    return hmax < (double)w->p.harmonics ? (unsigned)hmax : w->p.harmonics;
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
static void analyse_frame(gls_signal_workspace *w, const double *x, size_t k)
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
    spectrum_and_acf(w);

    /* Subharmonic summation (Hermes 1988) on the linear magnitude. */
    double smax = 0.0;
    for (size_t g = 0; g < w->ngrid; g++) {
        const double f = w->grid_f[g];
        const unsigned hm = harmonics_below(w, f);
        double sc = 0.0, wt = 1.0;
        for (unsigned h = 1; h <= hm; h++) {
            sc += wt * mag_at(w, (double)h * f);
            wt *= SHS_DECAY;
        }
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

/* ---- f0: stage 2, continuity ----------------------------------------- */

/* Viterbi path through frames [a, b] (all voiced, with candidates). */
static void viterbi_run(gls_signal_workspace *w, size_t a, size_t b)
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

/* Envelope of frame k by synchronous folding. The samples within
 * +-FOLD_WINDOWS/2 analysis windows of the frame centre (fewer near the
 * ends of a voiced run, keeping the span symmetric so that a linear change
 * of amplitude cancels) are mapped to the phase of the contour (cycles,
 * mod 1): the cycles, sampled at different phases, fill one average cycle
 * densely. Its peak is fitted by least squares with a cubic in phase over
 * the stretch around the best of FOLD_BINS phase bins where the bin means
 * stay within the top 1 - FOLD_LEVEL of the cycle's range (on each side
 * separately: glottal pulses are skewed, and the cubic takes up the skew).
 * The envelope is the cubic's maximum, less the upward bias of maximising
 * a noisy curve, var(c1) / (4 |c2|). Unlike the largest sample of each
 * cycle, which noise biases upwards by about one noise standard deviation
 * at 6 samples per cycle, this is close to unbiased (docs/analysis.md).
 * Returns NaN if the fit is degenerate. */
static double fold_peak(const gls_signal_workspace *w, const double *y,
                        size_t k, size_t s0, size_t s1)
{
    enum { BINS = FOLD_BINS, MAX_OUT = FOLD_BINS / 4 };
    double bs[BINS], bn[BINS];
    const size_t c = k * w->hop_n + (w->win_n - 1) / 2;
    size_t hf = FOLD_WINDOWS * (w->win_n - 1) / 2;
    if (c - s0 < hf)
        hf = c - s0;
    if (s1 - 1 - c < hf)
        hf = s1 - 1 - c;
    const size_t a = c - hf, nspan = 2 * hf + 1;
    const double inv2pi = 1.0 / (2.0 * M_PI);
    for (unsigned b = 0; b < BINS; b++)
        bs[b] = bn[b] = 0.0;
    for (size_t j = 0; j < nspan; j++) {
        double u = w->ph_phi[a + j] * inv2pi;
        u -= floor(u);
        unsigned b = (unsigned)(u * BINS);
        if (b >= BINS)
            b = BINS - 1;
        bs[b] += y[a + j];
        bn[b] += 1.0;
    }
    unsigned best = BINS;
    double lo = INFINITY;
    for (unsigned b = 0; b < BINS; b++) {
        if (!(bn[b] > 0.0))
            continue;
        const double m = bs[b] / bn[b];
        lo = fmin(lo, m);
        if (best == BINS || m > bs[best] / bn[best])
            best = b;
    }
    if (best == BINS)
        return NAN;
    const double level = lo + FOLD_LEVEL * (bs[best] / bn[best] - lo);
    unsigned left = 1, right = 1;
    while (left < MAX_OUT) {
        const unsigned b = (best + BINS - left) % BINS;
        if (bn[b] > 0.0 && bs[b] / bn[b] < level)
            break;
        left++;
    }
    while (right < MAX_OUT) {
        const unsigned b = (best + right) % BINS;
        if (bn[b] > 0.0 && bs[b] / bn[b] < level)
            break;
        right++;
    }
    const double centre = ((double)best + 0.5) / BINS;
    const double rl = ((double)left - 0.5) / BINS;
    const double rr = ((double)right - 0.5) / BINS;
    const double reach = fmax(rl, rr); /* scales the basis */
    double A[4][4] = {{0}}, r[4] = {0}, svv = 0.0, cnt = 0.0;
    for (size_t j = 0; j < nspan; j++) {
        double u = w->ph_phi[a + j] * inv2pi - centre;
        u -= nearbyint(u);
        if (u < -rl || u > rr)
            continue;
        const double x1 = u / reach, v = y[a + j];
        const double f[4] = {1.0, x1, x1 * x1, x1 * x1 * x1};
        for (int p = 0; p < 4; p++) {
            r[p] += f[p] * v;
            for (int q = 0; q < 4; q++)
                A[p][q] += f[p] * f[q];
        }
        svv += v * v;
        cnt += 1.0;
    }
    double Acopy[4][4], rhs[4], e1[4] = {0.0, 1.0, 0.0, 0.0};
    memcpy(Acopy, A, sizeof A);
    memcpy(rhs, r, sizeof r);
    if (cnt < 6.0 || gls_linsolve_small(&A[0][0], r, 4, 1e-13) != 0 ||
        gls_linsolve_small(&Acopy[0][0], e1, 4, 1e-13) != 0)
        return NAN;
    const double c0 = r[0], c1 = r[1] / reach, c2 = r[2] / (reach * reach);
    const double c3 = r[3] / (reach * reach * reach);
    if (!(c2 < 0.0))
        return NAN;
    /* Maximum of the cubic: the root of c1 + 2 c2 u + 3 c3 u^2 nearest 0,
     * in the stable form c1 / (-c2 + sqrt(c2^2 - 3 c1 c3)). */
    const double disc = c2 * c2 - 3.0 * c3 * c1;
    if (disc < 0.0)
        return NAN;
    const double u = c1 / (-c2 + sqrt(disc));
    const double curv = c2 + 3.0 * c3 * u; /* half the second derivative */
    if (u < -rl || u > rr || !(curv < 0.0))
        return NAN;
    /* var(c1) from the residuals: s^2 (A^-1)_11, rescaled to u. */
    double rss = svv;
    for (int p = 0; p < 4; p++)
        rss -= r[p] * rhs[p];
    const double var_c1 =
        rss > 0.0 ? rss / (cnt - 4.0) * e1[1] / (reach * reach) : 0.0;
    return c0 + u * (c1 + u * (c2 + u * c3)) + var_c1 / (4.0 * curv);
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

/* Stage 3 on the voiced run of frames [a, b] of x, then the envelope of
 * those frames from y (x, or x detrended) folded on the final contour. */
static void refine_run(gls_signal_workspace *w, const double *x,
                       const double *y, size_t n, size_t a, size_t b)
{
    const size_t s0 = a * w->hop_n;
    size_t s1 = b * w->hop_n + w->win_n;
    if (s1 > n)
        s1 = n;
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
    for (size_t k = a; k <= b; k++)
        w->fr_env[k] = fold_peak(w, y, k, s0, s1);
}

/* ---- envelope -------------------------------------------------------- */

/* Envelope at time t from the cycle peaks: local linear regression with
 * Hann weights over the cycles whose peaks lie within the analysis window
 * around t; with fewer than three such cycles, linear interpolation
 * between the neighbouring peaks. */
static double envelope_at(const gls_signal_workspace *w, double t,
                          size_t *cursor)
{
    const gls_signal_cycle *c = w->cyc;
    const size_t nc = w->ncyc;
    if (!nc)
        return NAN;
    const double half = 0.5 * (double)(w->win_n + 1) / w->fs_hz;
    size_t i = *cursor;
    while (i < nc && c[i].peak_s < t - half)
        i++;
    *cursor = i;
    double s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
    size_t used = 0;
    for (size_t j = i; j < nc && c[j].peak_s <= t + half; j++) {
        if (!c[j].voiced)
            continue;
        const double u = c[j].peak_s - t;
        const double wt = 0.5 * (1.0 + cos(M_PI * u / half));
        s0 += wt;
        s1 += wt * u;
        s2 += wt * u * u;
        t0 += wt * c[j].peak;
        t1 += wt * c[j].peak * u;
        used++;
    }
    const double det = s0 * s2 - s1 * s1;
    if (used >= 3 && det > 1e-12 * s0 * s2)
        return (t0 * s2 - t1 * s1) / det;
    /* Neighbouring peaks around t. */
    size_t j = 0;
    while (j < nc && c[j].peak_s < t)
        j++;
    if (j == 0)
        return c[0].peak;
    if (j == nc)
        return c[nc - 1].peak;
    const double u = (t - c[j - 1].peak_s) / (c[j].peak_s - c[j - 1].peak_s);
    return (1.0 - u) * c[j - 1].peak + u * c[j].peak;
}

/* ---- the driver ------------------------------------------------------ */

gls_status gls_signal_analyze(gls_signal_workspace *w, const double *x,
                              size_t n, gls_signal_track *track,
                              gls_signal_cycles *cycles, gls_diag *diag)
{
    if (!w || !x || !track)
        return GLS_EINVAL;
    track->n = 0;
    if (cycles)
        cycles->n = 0;
    if (n > w->capacity) {
        gls_diag_set(diag, "signal of %zu samples exceeds the workspace's "
                     "%zu", n, w->capacity);
        return GLS_ERANGE;
    }
    const size_t K = gls_signal_frames(w, n);
    if (track->cap < K) {
        gls_diag_set(diag, "track holds %zu frames, needs %zu", track->cap, K);
        return GLS_ERANGE;
    }
    if (cycles && cycles->cap < gls_signal_max_cycles(w, n)) {
        gls_diag_set(diag, "cycle array holds %zu, needs %zu", cycles->cap,
                     gls_signal_max_cycles(w, n));
        return GLS_ERANGE;
    }
    gls_status st = check_samples(x, n, diag);
    if (st != GLS_OK)
        return st;
    const gls_signal_options *p = &w->p;
    /* Progress: stage 1 is most of the work. */
    const size_t every = 64;

    for (size_t k = 0; k < K; k++) {
        analyse_frame(w, x, k);
        if (p->progress && k % every == 0)
            p->progress(p->progress_user, 0.8 * (double)k / (double)K);
    }
    /* Voicing: loud enough and periodic enough (docs/analysis.md). An rms
     * below 1e-9 of the signal's largest magnitude is rounding noise (a
     * constant signal minus its computed mean), not a vibration. */
    double scale = 0.0;
    for (size_t i = 0; i < n; i++)
        scale = fmax(scale, fabs(x[i]));
    const double ref = K ? percentile_of(w->fr_rms, K, 90.0, w->sortbuf) : 0.0;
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
    /* Continuity and refinement, run by run. */
    const double *y = cycle_signal(w, x, n);
    for (size_t a = 0; a < K;) {
        if (!w->fr_voiced[a]) {
            a++;
            continue;
        }
        size_t b = a;
        while (b + 1 < K && w->fr_voiced[b + 1])
            b++;
        viterbi_run(w, a, b);
        refine_run(w, x, y, n, a, b);
        a = b + 1;
    }
    if (p->progress)
        p->progress(p->progress_user, 0.9);

    /* Cycles and the envelope. */
    find_cycles(w, y, n);
    if (K) {
        const double t0 = gls_signal_frame_time(w, 0);
        const double hop = (double)w->hop_n / w->fs_hz;
        for (size_t i = 0; i < w->ncyc; i++) {
            const double mid = 0.5 * (w->cyc[i].start_s + w->cyc[i].end_s);
            double kk = nearbyint((mid - t0) / hop);
            kk = fmin(fmax(kk, 0.0), (double)(K - 1));
            w->cyc[i].voiced = w->fr_voiced[(size_t)kk];
        }
    }
    size_t cursor = 0;
    for (size_t k = 0; k < K; k++) {
        const double t = gls_signal_frame_time(w, k);
        track->t_s[k] = t;
        track->voiced[k] = w->fr_voiced[k];
        track->rms[k] = w->fr_rms[k];
        track->strength[k] = w->fr_str[k];
        track->f0_hz[k] = w->fr_voiced[k] ? w->fr_f[k] : NAN;
        double env = NAN;
        if (w->fr_voiced[k]) {
            env = w->fr_env[k];
            if (!isfinite(env))
                env = envelope_at(w, t, &cursor);
        }
        track->env[k] = env;
    }
    track->n = K;
    if (cycles) {
        memcpy(cycles->c, w->cyc, w->ncyc * sizeof *w->cyc);
        cycles->n = w->ncyc;
    }
    if (p->progress)
        p->progress(p->progress_user, 1.0);
    return GLS_OK;
}

/* ---- cycle summaries ------------------------------------------------- */

gls_status gls_signal_cycles_f0(const gls_signal_cycles *c, double *f0_hz)
{
    if (!c || !f0_hz)
        return GLS_EINVAL;
    double span = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < c->n; i++) {
        if (!c->c[i].voiced)
            continue;
        span += c->c[i].end_s - c->c[i].start_s;
        count++;
    }
    if (!count || !(span > 0.0))
        return GLS_ENODATA;
    *f0_hz = (double)count / span;
    return GLS_OK;
}

gls_status gls_signal_phase_difference(const gls_signal_cycles *left,
                                       const gls_signal_cycles *right,
                                       double *mean_cycles,
                                       double *spread_cycles, size_t *pairs)
{
    if (!left || !right || !mean_cycles)
        return GLS_EINVAL;
    double sc = 0.0, ss = 0.0;
    size_t count = 0, j = 0;
    for (size_t i = 0; i < left->n; i++) {
        const gls_signal_cycle *l = &left->c[i];
        if (!l->voiced)
            continue;
        const double per = l->end_s - l->start_s;
        while (j < right->n && right->c[j].start_s < l->start_s - 0.5 * per)
            j++;
        /* Nearest right opening among the right cycles' starts and ends
         * (the last cycle's end is an opening too). */
        double best = INFINITY;
        for (size_t q = j; q < right->n; q++) {
            const gls_signal_cycle *r = &right->c[q];
            if (r->start_s > l->start_s + 0.5 * per)
                break;
            if (!r->voiced)
                continue;
            const double d = r->start_s - l->start_s;
            if (fabs(d) < fabs(best))
                best = d;
        }
        if (!(fabs(best) <= 0.5 * per))
            continue;
        const double ang = 2.0 * M_PI * best / per;
        sc += cos(ang);
        ss += sin(ang);
        count++;
    }
    if (pairs)
        *pairs = count;
    if (!count)
        return GLS_ENODATA;
    *mean_cycles = atan2(ss, sc) / (2.0 * M_PI);
    if (*mean_cycles <= -0.5)
        *mean_cycles += 1.0;
    if (spread_cycles) {
        const double R = fmin(1.0, hypot(sc, ss) / (double)count);
        spread_cycles[0] =
            R > 0.0 ? sqrt(-2.0 * log(R)) / (2.0 * M_PI) : INFINITY;
    }
    return GLS_OK;
}

/* ---- metrics --------------------------------------------------------- */

gls_status gls_signal_correlation(const double *a, const double *b, size_t n,
                                  double *r)
{
    if (!a || !b || !r)
        return GLS_EINVAL;
    /* Two passes over the finite pairs: the means, then the centred sums
     * (no cancellation for signals far from zero, such as areas). */
    double ma = 0.0, mb = 0.0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(a[i]) && isfinite(b[i])) {
            ma += a[i];
            mb += b[i];
            m++;
        }
    }
    if (m < 2)
        return GLS_ENODATA;
    ma /= (double)m;
    mb /= (double)m;
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(a[i]) && isfinite(b[i])) {
            sab += (a[i] - ma) * (b[i] - mb);
            saa += (a[i] - ma) * (a[i] - ma);
            sbb += (b[i] - mb) * (b[i] - mb);
        }
    }
    if (!(saa > 0.0) || !(sbb > 0.0))
        return GLS_ENODATA;
    *r = sab / sqrt(saa * sbb);
    return isfinite(*r) ? GLS_OK : GLS_ENODATA;
}

gls_status gls_signal_sliding_mean(const double *t_s, const double *x, size_t n,
                                 double window_s, double *out)
{
    if (!t_s || !x || !out || !isfinite(window_s) || window_s < 0.0)
        return GLS_EINVAL;
    for (size_t i = 1; i < n; i++)
        if (!(t_s[i] > t_s[i - 1]))
            return GLS_EINVAL;
    const double half = 0.5 * window_s;
    size_t lo = 0, hi = 0; /* window [lo, hi) */
    double sum = 0.0;
    size_t cnt = 0;
    for (size_t i = 0; i < n; i++) {
        while (hi < n && t_s[hi] <= t_s[i] + half * (1.0 + 1e-12)) {
            if (isfinite(x[hi])) {
                sum += x[hi];
                cnt++;
            }
            hi++;
        }
        while (lo < i && t_s[lo] < t_s[i] - half * (1.0 + 1e-12)) {
            if (isfinite(x[lo])) {
                sum -= x[lo];
                cnt--;
            }
            lo++;
        }
        out[i] = cnt ? sum / (double)cnt : NAN;
    }
    return GLS_OK;
}

gls_status gls_signal_rel_rms(const double *est, const double *ref, size_t n,
                              double *err)
{
    if (!est || !ref || !err)
        return GLS_EINVAL;
    double se = 0.0, sr = 0.0;
    size_t used = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(est[i]) || !isfinite(ref[i]))
            continue;
        const double d = est[i] - ref[i];
        se += d * d;
        sr += ref[i] * ref[i];
        used++;
    }
    if (!used || !(sr > 0.0))
        return GLS_ENODATA;
    *err = sqrt(se / sr);
    return GLS_OK;
}

gls_status gls_signal_percentile(const double *x, size_t n, double pct,
                                 double *work, double *out)
{
    if (!x || !work || !out)
        return GLS_EINVAL;
    if (!(pct >= 0.0 && pct <= 100.0))
        return GLS_ERANGE;
    const double v = percentile_of(x, n, pct, work);
    if (isnan(v))
        return GLS_ENODATA;
    *out = v;
    return GLS_OK;
}

gls_status gls_signal_median(const double *x, size_t n, double *work,
                             double *out)
{
    return gls_signal_percentile(x, n, 50.0, work, out);
}
