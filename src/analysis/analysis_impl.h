/* Private to src/analysis/: the workspace that the f0 tracker (f0.c),
 * the envelope (envelope.c), the cycle finder (cycles.c) and the driver
 * (signal.c) share, and the functions they call across files. The
 * methods and their reasons are in docs/analysis.md; the public API is
 * glissando/signal.h. */
#ifndef GLS_ANALYSIS_IMPL_H
#define GLS_ANALYSIS_IMPL_H

#include <fftw3.h>
#include <stddef.h>

#include "glissando/signal.h"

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
    /* The SHS sum's terms, made once (f0.c, gls_analysis_shs_terms):
     * grid point g sums shs_n[g] harmonics,
     * term h at [g * harmonics + h]: the bin shs_k below the harmonic,
     * the interpolation weights shs_omu = 1 - u and shs_u, and the
     * harmonic's weight SHS_DECAY^h. */
    unsigned *shs_n;
    size_t *shs_k;
    double *shs_u, *shs_omu, *shs_wt;
    /* residual_hz's per-sample work (f0.c): the window's two tapers times
     * the signal and the phasor's powers, res_cap samples each. */
    size_t res_cap;
    double *res_a, *res_d, *res_qr, *res_qi;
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

/* f0.c: the autocorrelation of the frame in fft_in (zero-padded) into
 * acf, through the power spectrum (Wiener-Khinchin); also fills mag. */
void gls_analysis_spectrum_and_acf(gls_signal_workspace *w);

/* f0.c: the SHS sum's terms over w->grid_f (once, after the grid). */
void gls_analysis_shs_terms(gls_signal_workspace *w);

/* f0.c, stage 1 for frame k of x: rms, spectrum, candidates with scores
 * and periodicities. */
void gls_analysis_f0_frame(gls_signal_workspace *w, const double *x,
                           size_t k);

/* f0.c: voicing of the K frames of x (n samples) after stage 1: loud
 * enough and periodic enough (docs/analysis.md); clears fr_f and sets
 * fr_str. */
void gls_analysis_f0_voicing(gls_signal_workspace *w, const double *x,
                             size_t n, size_t K);

/* f0.c, stage 2: the Viterbi path through the voiced frames [a, b]. */
void gls_analysis_f0_viterbi(gls_signal_workspace *w, size_t a, size_t b);

/* f0.c, stage 3: refines the contour of the voiced run [a, b] of x
 * (n samples) against the glide, and leaves the final contour's phase in
 * trk_f, ph_phi, ph_re, ph_im over the run's samples (run_span). */
void gls_analysis_f0_refine(gls_signal_workspace *w, const double *x,
                            size_t n, size_t a, size_t b);

/* The samples [*s0, *s1) that the frames [a, b] of an n-sample signal
 * cover. */
void gls_analysis_run_span(const gls_signal_workspace *w, size_t n, size_t a,
                           size_t b, size_t *s0, size_t *s1);

/* envelope.c: the envelope of the frames [a, b] of y (x, or x detrended)
 * by synchronous folding on the contour's phase that
 * gls_analysis_f0_refine left, into fr_env (NaN where the fit fails). */
void gls_analysis_env_fold(gls_signal_workspace *w, const double *y,
                           size_t n, size_t a, size_t b);

/* envelope.c: the envelope at time t from the cycle peaks in w->cyc (the
 * fallback where folding fails); *cursor (start at 0) makes a sweep over
 * increasing t linear. */
double gls_analysis_env_from_cycles(const gls_signal_workspace *w, double t,
                                    size_t *cursor);

/* cycles.c: the signal the cycles are measured on: x itself, or x minus
 * its running mean over run_n samples (remove_trend, into ybuf). */
const double *gls_analysis_cycle_signal(gls_signal_workspace *w,
                                        const double *x, size_t n);

/* cycles.c: the cycle finder on y (already validated), into w->cyc. */
void gls_analysis_find_cycles(gls_signal_workspace *w, const double *y,
                              size_t n);

/* cycles.c: marks each cycle of w->cyc voiced or not as the frame nearest
 * its middle (K frames). */
void gls_analysis_cycles_mark_voiced(gls_signal_workspace *w, size_t K);

/* signal.c: checks an n-sample signal x against the workspace, the track
 * and the cycle array (either may be NULL: not checked). Returns GLS_OK,
 * or GLS_ERANGE with diag saying what does not fit (diag->line is the
 * 1-based index of the first sample that is not finite). */
gls_status gls_analysis_check_input(const gls_signal_workspace *w,
                                    const double *x, size_t n,
                                    const gls_signal_track *track,
                                    const gls_signal_cycles *cycles,
                                    gls_diag *diag);

/* metrics.c: the pct-th percentile of the finite values of x[0..n) using
 * work (n doubles); NaN if none is finite. */
double gls_analysis_percentile(const double *x, size_t n, double pct,
                               double *work);

#endif
