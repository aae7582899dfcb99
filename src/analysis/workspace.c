/* Signal analysis (see glissando/signal.h): its options, the workspace
 * (one block, planned once per rate and capacity) and the result arrays,
 * and the input check every stage starts with. The driver that runs the
 * stages is signal.c; analysis_impl.h is what the stages share. */
#include "analysis_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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

gls_status gls_signal_options_check(const gls_signal_options *p, gls_diag *diag)
{
    if (!isfinite(p->fmin_hz) || p->fmin_hz <= 0.0) {
        gls_diag_set(diag, "fmin %g Hz must be > 0", p->fmin_hz);
        return GLS_ERANGE;
    }
    /* No voice (nor EGG) has f0 below 10 Hz; at the largest rate taken,
     * 1e7 Hz, a period of 10 Hz spans the 1e6 samples that bound the
     * analysis, so no rate fails an fmin that passed here. */
    if (p->fmin_hz < GLS_SIGNAL_FMIN_LOWEST_HZ) {
        gls_diag_set(diag, "fmin %g Hz is below %g Hz, lower than any voice's "
                     "f0", p->fmin_hz, GLS_SIGNAL_FMIN_LOWEST_HZ);
        return GLS_ERANGE;
    }
    if (!isfinite(p->fmax_hz) || !(p->fmax_hz > p->fmin_hz * 1.05)) {
        gls_diag_set(diag, "fmax %g Hz must exceed fmin %g Hz by 5 %%",
                     p->fmax_hz, p->fmin_hz);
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

/* The checks that depend on the sampling rate: the data's, once the
 * options are right. */
static gls_status check_params(const gls_signal_options *p, double fs_hz,
                               gls_diag *diag)
{
    gls_status st = gls_signal_options_check(p, diag);
    if (st != GLS_OK)
        return st;
    if (!isfinite(fs_hz) || fs_hz <= 0.0 || fs_hz > 1e7) {
        gls_diag_set(diag, "sampled at %g Hz, outside 0 to 1e7 Hz (is time "
                     "in seconds?)", fs_hz);
        return GLS_ERANGE;
    }
    if (!(fmin(p->fmax_hz, NYQ_FRACTION * fs_hz) > p->fmin_hz * 1.05)) {
        gls_diag_set(diag, "sampled at %g Hz, too slow for f0 from %g Hz "
                     "(fmin): f0 up to 0.45 x the rate = %g Hz can be "
                     "tracked (is time in seconds?)", fs_hz, p->fmin_hz,
                     NYQ_FRACTION * fs_hz);
        return GLS_ERANGE;
    }
    if (fs_hz / p->fmin_hz > 1e6) {
        gls_diag_set(diag, "sampled at %g Hz, periods of fmin %g Hz would "
                     "span over 1e6 samples", fs_hz, p->fmin_hz);
        return GLS_ERANGE;
    }
    if (p->window_s * fs_hz > 1e7) {
        gls_diag_set(diag, "window %g s is over 1e7 samples", p->window_s);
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

/* The sizes of everything from the options p (already checked), with
 * window, hop and fmax as applied. */
static void workspace_geometry(gls_signal_workspace *w, gls_signal_options p,
                               double fs_hz, size_t max_samples)
{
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
    p.window_s = (double)win_n / fs_hz;
    p.hop_s = (double)hop_n / fs_hz;
    w->p = p;
    w->fs_hz = fs_hz;
    w->capacity = max_samples;
    w->win_n = win_n;
    w->hop_n = hop_n;
    w->nfft = nfft;
    w->max_lag = (size_t)ceil(fs_hz / p.fmin_hz) + 2;
    w->run_n = (size_t)ceil(fs_hz / p.fmin_hz) | 1u;
    w->max_frames = frames_of(max_samples, win_n, hop_n);
    w->max_cyc = cycles_of(max_samples, fs_hz, p.fmax_hz);
    w->ngrid = (size_t)floor(SHS_PER_OCTAVE * log2(p.fmax_hz / p.fmin_hz)) + 1;
}

/* Lays out every array but FFTW's in one block and allocates it. Returns
 * GLS_OK, GLS_ERANGE if the size overflows, or GLS_ENOMEM. */
static gls_status workspace_block(gls_signal_workspace *w)
{
    const size_t nb = w->nfft / 2 + 1, mf = w->max_frames ? w->max_frames : 1;
    const size_t ns = w->capacity;
    size_t off = 0, a_win, a_wacf, a_mag, a_gf, a_gs, a_rms, a_f,
           a_str, a_tmp, a_cf, a_cs, a_cr, a_nc, a_cb, a_fv, a_trk, a_pre,
           a_pim, a_phi, a_env, a_lo, a_hi, a_y, a_sort, a_dq, a_cyc, a_sn, a_sk,
           a_su, a_somu, a_swt, a_ra, a_rd, a_rqr, a_rqi;
    const size_t nshs = w->ngrid * w->p.harmonics;
    if (w->ngrid > SIZE_MAX / 64)
        return GLS_ERANGE;
    /* A refinement window spans at most the analysis window and one
     * longest period more (f0.c, residual_hz); longer ones take the
     * general loop. */
    w->res_cap = w->win_n + w->max_lag + 4;
    if (reserve(&off, w->win_n, sizeof(double), &a_win) ||
        reserve(&off, w->ngrid, sizeof(unsigned), &a_sn) ||
        reserve(&off, nshs, sizeof(size_t), &a_sk) ||
        reserve(&off, nshs, sizeof(double), &a_su) ||
        reserve(&off, nshs, sizeof(double), &a_somu) ||
        reserve(&off, nshs, sizeof(double), &a_swt) ||
        reserve(&off, w->res_cap, sizeof(double), &a_ra) ||
        reserve(&off, w->res_cap, sizeof(double), &a_rd) ||
        reserve(&off, w->res_cap, sizeof(double), &a_rqr) ||
        reserve(&off, w->res_cap, sizeof(double), &a_rqi) ||
        reserve(&off, w->max_lag + 1, sizeof(double), &a_wacf) ||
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
        reserve(&off, w->run_n + 1, sizeof(size_t), &a_dq) ||
        reserve(&off, w->max_cyc, sizeof(gls_signal_cycle), &a_cyc))
        return GLS_ERANGE;
    w->block = malloc(off ? off : 1);
    if (!w->block)
        return GLS_ENOMEM;
    char *b = w->block;
    w->win = (double *)(void *)(b + a_win);
    w->win_acf = (double *)(void *)(b + a_wacf);
    w->mag = (double *)(void *)(b + a_mag);
    w->grid_f = (double *)(void *)(b + a_gf);
    w->grid_s = (double *)(void *)(b + a_gs);
    w->shs_n = (unsigned *)(void *)(b + a_sn);
    w->shs_k = (size_t *)(void *)(b + a_sk);
    w->shs_u = (double *)(void *)(b + a_su);
    w->shs_omu = (double *)(void *)(b + a_somu);
    w->shs_wt = (double *)(void *)(b + a_swt);
    w->res_a = (double *)(void *)(b + a_ra);
    w->res_d = (double *)(void *)(b + a_rd);
    w->res_qr = (double *)(void *)(b + a_rqr);
    w->res_qi = (double *)(void *)(b + a_rqi);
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
    return GLS_OK;
}

/* FFTW's buffers and plans (made once; ESTIMATE keeps creation fast and
 * deterministic), the window and its autocorrelation, the SHS grid. */
static gls_status workspace_plans(gls_signal_workspace *w, gls_diag *diag)
{
    const size_t nfft = w->nfft, nb = nfft / 2 + 1;
    w->fft_in = fftw_malloc(nfft * sizeof(double));
    w->acf = fftw_malloc(nfft * sizeof(double));
    w->spec = fftw_malloc(nb * sizeof(fftw_complex));
    w->pw = fftw_malloc(nb * sizeof(fftw_complex));
    if (!w->fft_in || !w->acf || !w->spec || !w->pw) {
        gls_diag_set(diag, "out of memory for a %zu-sample workspace",
                     w->capacity);
        return GLS_ENOMEM;
    }
    if (nfft > (size_t)INT32_MAX) {
        gls_diag_set(diag, "window too long for the FFT");
        return GLS_ERANGE;
    }
    w->fwd = fftw_plan_dft_r2c_1d((int)nfft, w->fft_in, w->spec,
                                  FFTW_ESTIMATE);
    w->inv = fftw_plan_dft_c2r_1d((int)nfft, w->pw, w->acf,
                                  FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    if (!w->fwd || !w->inv) {
        gls_diag_set(diag, "FFTW could not plan a %zu-point transform", nfft);
        return GLS_ENOMEM;
    }
    hann(w->win_n, w->win);
    /* The window's own autocorrelation, by the same route as a frame's,
     * divides out the taper (Boersma 1993, Eq. 9). */
    memset(w->fft_in, 0, nfft * sizeof(double));
    memcpy(w->fft_in, w->win, w->win_n * sizeof(double));
    gls_analysis_spectrum_and_acf(w);
    for (size_t l = 0; l <= w->max_lag; l++)
        w->win_acf[l] = l < w->win_n ? w->acf[l] / w->acf[0] : 0.0;
    for (size_t g = 0; g < w->ngrid; g++)
        w->grid_f[g] = w->p.fmin_hz * exp2((double)g / SHS_PER_OCTAVE);
    gls_analysis_shs_terms(w);
    return GLS_OK;
}

gls_status gls_signal_alloc(gls_signal_workspace **out, double fs_hz,
                            size_t max_samples, const gls_signal_options *pp,
                            gls_diag *diag)
{
    if (!out)
        return GLS_EINVAL;
    *out = NULL;
    const gls_signal_options p = pp ? *pp : gls_signal_default_options();
    gls_status st = check_params(&p, fs_hz, diag);
    if (st != GLS_OK)
        return st;
    if (max_samples < 1 || max_samples > ((size_t)1 << 34)) {
        gls_diag_set(diag, "signal length %zu must be 1 to 2^34 samples",
                     max_samples);
        return GLS_ERANGE;
    }
    gls_signal_workspace *w = calloc(1, sizeof *w);
    if (!w) {
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    workspace_geometry(w, p, fs_hz, max_samples);
    st = workspace_block(w);
    if (st == GLS_ERANGE)
        gls_diag_set(diag, "signal of %zu samples is too long", max_samples);
    else if (st == GLS_ENOMEM)
        gls_diag_set(diag, "out of memory for a %zu-sample workspace",
                     max_samples);
    if (st == GLS_OK)
        st = workspace_plans(w, diag);
    if (st != GLS_OK) {
        gls_signal_free(w);
        return st;
    }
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

gls_status gls_analysis_check_input(const gls_signal_workspace *w,
                                    const double *x, size_t n,
                                    const gls_signal_track *track,
                                    const gls_signal_cycles *cycles,
                                    gls_diag *diag)
{
    if (n > w->capacity) {
        gls_diag_set(diag, "signal of %zu samples exceeds the workspace's "
                     "%zu", n, w->capacity);
        return GLS_ERANGE;
    }
    const size_t K = gls_signal_frames(w, n);
    if (track && track->cap < K) {
        gls_diag_set(diag, "track holds %zu frames, needs %zu", track->cap, K);
        return GLS_ERANGE;
    }
    if (cycles && cycles->cap < gls_signal_max_cycles(w, n)) {
        gls_diag_set(diag, "cycle array holds %zu, needs %zu", cycles->cap,
                     gls_signal_max_cycles(w, n));
        return GLS_ERANGE;
    }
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

