/* The inversion (see glissando/invert.h and docs/inversion.md). */
#include "glissando/invert.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "glissando/rk4.h"
#include "glissando/schedule.h"
#include "glissando/similarity.h"
#include "glissando/simulate.h"

/* Frames whose f0 differs from a neighbour by more than this ratio are
 * flagged as jumps (an octave jump is a ratio of 2; a glide of an octave
 * in 100 ms changes f0 by 3.5 % between 5 ms frames). */
#define JUMP_RATIO 1.25
/* Warm-up before t = 0, in periods of the first knot's oscillation. */
#define WARMUP_PERIODS_FIRST 30
#define WARMUP_PERIODS 6
/* The fast step's regularisation and damping (docs/inversion.md).
 * Phases measured at the knots cannot see a knot-to-knot zigzag of Q (its
 * phase increments cancel between knots), so the fourth differences of the
 * new ln Q are penalised with weight SMOOTH_Q (relative to a knot's phase
 * sensitivity): zero on cubics, 16 on a zigzag, so smooth glides are not
 * bent. D4 holds those weights. */
#define SMOOTH_Q 0.3
static const double D4[5] = {1.0, -4.0, 6.0, -4.0, 1.0};
/* Prior on ln p = ln(Ps / Q): second differences of about this per knot;
 * each knot's amplitude is weighted by its own standard error, so a noisy
 * recording leans on the prior. */
#define SMOOTH_P_TAU 0.001
/* Fraction of the Newton step on ln p taken per pass: the amplitude of the
 * limit cycle answers a change of pressure only over several cycles. */
#define AMP_GAIN 0.4
/* Small Tikhonov damping of the Q step, and convergence: RMS relative
 * change of Q in the last step. */
#define TIKHONOV 0.02
#define STEP_TOL_Q 3e-4

gls_invert_options gls_invert_default_options(void)
{
    gls_invert_options o;
    memset(&o, 0, sizeof o);
    o.method = GLS_INVERT_FAST;
    o.max_passes = 12;
    o.phase_tol_cycles = 0.01;
    o.amp_tol = 0.003;
    o.max_iterations = 4000;
    o.paper_step = 1e-3;
    o.paper_f0_tol = 0.002;
    o.paper_env_tol = 0.01;
    o.q_min = 0.3;
    o.q_max = 8.0;
    o.steps_per_sample = 0;
    o.ps_mean_window_s = GLS_PS_MEAN_WINDOW_S;
    return o;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

struct gls_invert_analyzer {
    gls_signal_workspace *ws;
    gls_signal_track *track;
    gls_signal_cycles *cycles;
    size_t n;           /* samples */
    double fs_hz;
    size_t nframes;     /* STFT frames */
    size_t first;       /* knots before the first frame */
    size_t nk;          /* knots */
    double *knots;      /* nk knot times (s) */
};

gls_status gls_invert_analyzer_alloc(gls_invert_analyzer **out, double fs_hz,
                                     size_t n, const gls_signal_options *p,
                                     gls_diag *diag)
{
    *out = NULL;
    gls_invert_analyzer *a = calloc(1, sizeof *a);
    if (!a)
        return GLS_ENOMEM;
    a->n = n;
    a->fs_hz = fs_hz;
    /* A recording's voicing needs some motion: at least a micrometre of AC
     * rms, far below the smallest swing the model can make (about 10 um
     * at threshold) and what a camera resolves, so an exactly flat or
     * rounding-noise signal is not taken for phonation. */
    gls_signal_options sp = p ? *p : gls_signal_default_options();
    if (!(sp.min_amplitude > 0.0))
        sp.min_amplitude = 1e-6;
    /* A clip shorter than the automatic window (4 periods of fmin, 50 ms
     * at 80 Hz) is analysed with a window of 90 % of its length, and fmin
     * raised to what that window resolves (two periods), so the few
     * cycles of a short high-speed clip still give frames. */
    const double dur_s = (double)n / fs_hz;
    gls_status st = GLS_OK;
    if (!(sp.window_s > 0.0) && 4.0 / sp.fmin_hz > 0.9 * dur_s) {
        sp.window_s = 0.9 * dur_s;
        sp.fmin_hz = fmax(sp.fmin_hz, 2.05 / sp.window_s);
        if (sp.hop_s > 0.25 * sp.window_s)
            sp.hop_s = 0.25 * sp.window_s;
        if (sp.fmin_hz >= 0.9 * fmin(sp.fmax_hz, 0.45 * fs_hz)) {
            gls_diag_set(diag, "the recording (%.4f s) is too short to "
                         "analyse: a window needs two periods of the lowest "
                         "f0, and %.0f Hz is beyond the highest (--fmax)",
                         dur_s, sp.fmin_hz);
            st = GLS_ENODATA;
        }
    }
    if (st == GLS_OK)
        st = gls_signal_alloc(&a->ws, fs_hz, n, &sp, diag);
    if (st == GLS_OK) {
        a->nframes = gls_signal_frames(a->ws, n);
        if (a->nframes == 0) {
            gls_diag_set(diag, "the recording (%.4f s) is shorter than one "
                         "analysis window (%.4f s); give a shorter --window "
                         "or a longer recording", (double)n / fs_hz,
                         gls_signal_get_options(a->ws).window_s);
            st = GLS_ENODATA;
        }
    }
    if (st == GLS_OK)
        st = gls_signal_track_alloc(&a->track, a->nframes);
    if (st == GLS_OK)
        st = gls_signal_cycles_alloc(&a->cycles, gls_signal_max_cycles(a->ws, n));
    if (st == GLS_OK) {
        /* Knots at the frame spacing beyond the frames, down to half a
         * spacing from either end of the recording. */
        const double t0 = gls_signal_frame_time(a->ws, 0);
        const double t1 = gls_signal_frame_time(a->ws, a->nframes - 1);
        const double hop = a->nframes > 1
                               ? gls_signal_frame_time(a->ws, 1) - t0
                               : gls_signal_get_options(a->ws).hop_s;
        const double t_end = (double)(n - 1) / fs_hz;
        const size_t before = (size_t)floor(t0 / hop + 0.5);
        const size_t after = (size_t)floor((t_end - t1) / hop + 0.5);
        a->first = before;
        a->nk = before + a->nframes + after;
        a->knots = malloc(a->nk * sizeof *a->knots);
        if (!a->knots) {
            st = GLS_ENOMEM;
        } else {
            for (size_t k = 0; k < before; k++)
                a->knots[k] = t0 - (double)(before - k) * hop;
            for (size_t k = 0; k < a->nframes; k++)
                a->knots[before + k] = gls_signal_frame_time(a->ws, k);
            for (size_t k = 0; k < after; k++)
                a->knots[before + a->nframes + k] = t1 + (double)(k + 1) * hop;
            /* The outermost knots sit at least a few samples inside. */
            const double margin = 2.0 / fs_hz;
            for (size_t k = 0; k < a->nk; k++)
                a->knots[k] = fmin(fmax(a->knots[k], margin), t_end - margin);
            for (size_t k = 1; k < a->nk; k++)
                if (!(a->knots[k] > a->knots[k - 1]))
                    a->knots[k] = a->knots[k - 1] + 1e-6;
        }
    }
    if (st != GLS_OK) {
        gls_invert_analyzer_free(a);
        return st;
    }
    *out = a;
    return GLS_OK;
}

void gls_invert_analyzer_free(gls_invert_analyzer *a)
{
    if (!a)
        return;
    gls_signal_free(a->ws);
    gls_signal_track_free(a->track);
    gls_signal_cycles_free(a->cycles);
    free(a->knots);
    free(a);
}

const double *gls_invert_analyzer_knots(const gls_invert_analyzer *a,
                                        size_t *nk)
{
    *nk = a->nk;
    return a->knots;
}

gls_status gls_invert_analyzer_run(void *user, const double *x, size_t n,
                                   double fs_hz, size_t nframes,
                                   const double *t_s, double *f0_hz,
                                   double *env_m)
{
    gls_invert_analyzer *a = user;
    if (n > a->n || fs_hz != a->fs_hz)
        return GLS_EINVAL;
    gls_status st = gls_signal_analyze(a->ws, x, n, a->track, a->cycles, NULL);
    if (st != GLS_OK)
        return st;
    const gls_signal_cycles *cy = a->cycles;
    for (size_t k = 0; k < nframes; k++) {
        const double t = t_s[k];
        f0_hz[k] = env_m[k] = NAN;
        /* A knot on a frame takes the frame's values. */
        if (nframes == a->nk && k >= a->first && k < a->first + a->nframes) {
            const size_t f = k - a->first;
            if (a->track->voiced[f]) {
                f0_hz[k] = a->track->f0_hz[f];
                env_m[k] = a->track->env[f];
            }
            continue;
        }
        /* Beyond the frames: the cycle around t (or, before the first
         * opening and after the last, the nearest cycle within 1.5 of its
         * periods), and the mean peak of the cycles whose peaks lie within
         * a period of t. */
        double best = INFINITY;
        for (size_t c = 0; c < cy->n; c++) {
            if (!cy->c[c].voiced)
                continue;
            const double d = t < cy->c[c].start_s ? cy->c[c].start_s - t
                             : t >= cy->c[c].end_s ? t - cy->c[c].end_s
                                                   : 0.0;
            if (d < best && d <= 1.5 / cy->c[c].f0_hz) {
                best = d;
                f0_hz[k] = cy->c[c].f0_hz;
            }
        }
        if (!isfinite(f0_hz[k]))
            continue;
        double s = 0.0;
        size_t m = 0;
        for (size_t c = 0; c < cy->n; c++) {
            if (cy->c[c].voiced && fabs(cy->c[c].peak_s - t) <= 1.0 / f0_hz[k]) {
                s += cy->c[c].peak;
                m++;
            }
        }
        if (m > 0)
            env_m[k] = s / (double)m;
        else
            f0_hz[k] = NAN;
    }
    return GLS_OK;
}

gls_status gls_invert_analyzer_local(void *user, const double *x, size_t n,
                                     double fs_hz, size_t nframes,
                                     const double *t_s, double *f0_hz,
                                     double *env_m)
{
    gls_invert_analyzer *a = user;
    if (n > a->n || fs_hz != a->fs_hz)
        return GLS_EINVAL;
    gls_status st = gls_signal_cycles_find(a->ws, x, n, a->cycles, NULL);
    if (st != GLS_OK)
        return st;
    const gls_signal_cycles *cy = a->cycles;
    size_t c0 = 0;
    for (size_t k = 0; k < nframes; k++) {
        const double t = t_s[k];
        const double lo = k > 0 ? 0.5 * (t_s[k - 1] + t) : t - 0.5 * (t_s[1 < nframes ? 1 : 0] - t_s[0]);
        const double hi = k + 1 < nframes ? 0.5 * (t + t_s[k + 1]) : t + (t - lo);
        double len = 0.0, peak = 0.0;
        size_t m = 0;
        while (c0 < cy->n && cy->c[c0].end_s < lo - 0.05)
            c0++;
        for (size_t c = c0; c < cy->n && cy->c[c].start_s <= hi + 0.05; c++) {
            const double mid = 0.5 * (cy->c[c].start_s + cy->c[c].end_s);
            const int inside = mid >= lo && mid < hi;
            const int around = cy->c[c].start_s <= t && t < cy->c[c].end_s;
            if (inside || (m == 0 && around && !(mid >= lo && mid < hi))) {
                if (!inside && m > 0)
                    continue;
                len += cy->c[c].end_s - cy->c[c].start_s;
                peak += cy->c[c].peak;
                m++;
            }
        }
        f0_hz[k] = m ? (double)m / len : NAN;
        env_m[k] = m ? peak / (double)m : NAN;
    }
    return GLS_OK;
}

/* Everything one inversion needs, allocated once. */
typedef struct {
    const gls_invert_input *in;
    const gls_invert_options *o;
    gls_model_params mp;
    gls_similarity *sim;
    gls_schedule *sched;       /* knots at the frame times */
    gls_schedule *warm_sched;  /* constant at the first knot's values */
    gls_rk4 *rk4, *warm_rk4;
    unsigned sps;
    double h;
    size_t nk;                 /* knots = frames */
    size_t n_model;            /* samples simulated (n plus a margin) */
    double *q, *ps;            /* knot values */
    double *x_model;           /* n_model samples (m) */
    double *f0_exp, *env_exp;  /* analysis of the recording */
    double *f0_mod, *env_mod;  /* analysis of the model */
    double *lag_s, *amp_ratio; /* per knot */
    double *amp_se;            /* standard error of ln amp_ratio */
    double *f0_loc, *env_loc;  /* paper: local measures of the recording */
    int *usable;               /* knot enters the fit */
    unsigned *flags;
    double y_limit[GLS_STATE_DIM]; /* state on the first knot's limit cycle */
    int have_limit;
    double start_shift_s;      /* extra warm-up: the start phase */
    double gain;               /* fast: fraction of the step applied */
    unsigned long simulations;
} inv_ws;

static void ws_free(inv_ws *w)
{
    gls_similarity_free(w->sim);
    gls_schedule_free(w->sched);
    gls_schedule_free(w->warm_sched);
    gls_rk4_free(w->rk4);
    gls_rk4_free(w->warm_rk4);
    free(w->q);
    free(w->x_model);
    free(w->usable);
    free(w->flags);
}

/* Model f0 expected at knot k by the similarity law. */
static double knot_f0(const inv_ws *w, size_t k)
{
    return w->q[k] * gls_similarity_f0_hz(w->sim, w->ps[k] / w->q[k]);
}

/* Runs the symmetric model through the knots into w->x_model, starting on
 * the first knot's limit cycle at the phase set by w->start_shift_s. */
static gls_status simulate(inv_ws *w, gls_diag *diag)
{
    gls_status st = gls_schedule_update(w->sched, w->q, w->ps, NULL, diag);
    if (st != GLS_OK)
        return st;
    const double q0 = w->q[0], ps0 = w->ps[0];
    gls_schedule_free(w->warm_sched);
    w->warm_sched = NULL;
    st = gls_schedule_alloc_ramp(&w->warm_sched, 1.0, q0, q0, ps0, ps0, 1.0,
                                 GLS_RAMP_LINEAR, diag);
    if (st != GLS_OK)
        return st;
    gls_rk4_set_schedule(w->warm_rk4, w->warm_sched);
    const double period = 1.0 / knot_f0(w, 0);
    double y0[GLS_STATE_DIM] = {0};
    unsigned periods = WARMUP_PERIODS;
    if (w->have_limit) {
        memcpy(y0, w->y_limit, sizeof y0);
    } else {
        y0[GLS_IDX(0, GLS_STATE_X1)] = y0[GLS_IDX(1, GLS_STATE_X1)] = 1e-4;
        periods = WARMUP_PERIODS_FIRST;
    }
    /* The limit cycle is periodic, so warming up longer by the shift
     * (modulo a period) advances the start phase by that much. */
    double shift = fmod(w->start_shift_s, period);
    if (shift < 0.0)
        shift += period;
    gls_rk4_reset(w->warm_rk4, 0.0, y0);
    const unsigned long base_steps = (unsigned long)lround(periods * period / w->h);
    st = gls_rk4_advance(w->warm_rk4, base_steps);
    if (st == GLS_OK && !w->have_limit) {
        memcpy(w->y_limit, gls_rk4_state(w->warm_rk4), sizeof w->y_limit);
        w->have_limit = 1;
    }
    if (st == GLS_OK)
        st = gls_rk4_advance(w->warm_rk4, (unsigned long)lround(shift / w->h));
    if (st != GLS_OK) {
        gls_diag_set(diag, "the model blew up during the warm-up (Q = %g, "
                     "Ps = %g cm H2O)", q0, ps0 / GLS_PA_PER_CMH2O);
        return st;
    }
    gls_rk4_reset(w->rk4, 0.0, gls_rk4_state(w->warm_rk4));
    w->simulations++;
    for (size_t k = 0; k < w->n_model; k++) {
        if (k > 0) {
            st = gls_rk4_advance(w->rk4, w->sps);
            if (st != GLS_OK) {
                gls_diag_set(diag, "the model blew up at model time %.6f s",
                             gls_rk4_time(w->rk4));
                return st;
            }
        }
        w->x_model[k] = gls_model_edge_m(&w->mp, gls_rk4_state(w->rk4)[0]);
    }
    return GLS_OK;
}

/* Lag (s; positive: the model is late) and amplitude ratio (recording /
 * model) of the model against the recording in a window around each knot,
 * from the maximum of the normalised cross-correlation, searched within
 * half a period of the previous knot's lag (which unwraps the phase). */
static void measure_lags(inv_ws *w)
{
    const gls_invert_input *in = w->in;
    const double fs = in->fs_hz;
    double prev_lag = 0.0;
    for (size_t k = 0; k < w->nk; k++) {
        w->lag_s[k] = NAN;
        w->amp_ratio[k] = NAN;
        if (!w->usable[k])
            continue;
        const double period = 1.0 / knot_f0(w, k);
        double half = 1.25 * period;
        if (w->nk > 1) {
            const double spacing = k + 1 < w->nk ? in->t_s[k + 1] - in->t_s[k]
                                                 : in->t_s[k] - in->t_s[k - 1];
            half = fmax(half, 0.5 * spacing);
        }
        const long c = lround(in->t_s[k] * fs);
        const long hw = lround(half * fs);
        const long lo = c - hw < 0 ? 0 : c - hw;
        const long hi = c + hw >= (long)in->n ? (long)in->n - 1 : c + hw;
        const long span = lround(0.5 * period * fs) + 1;
        const long l0 = lround(prev_lag * fs) - span, l1 = lround(prev_lag * fs) + span;
        double best = -2.0, bm1 = NAN, bp1 = NAN;
        long best_l = 0;
        double corr_prev = NAN;
        for (long l = l0; l <= l1; l++) {
            double se = 0, sm = 0, see = 0, smm = 0, sem = 0;
            long cnt = 0;
            for (long i = lo; i <= hi; i++) {
                const long j = i + l;
                if (j < 0 || j >= (long)w->n_model)
                    continue;
                const double e = in->x_m[i], m = w->x_model[j];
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
            continue;
        double frac = 0.0;
        if (isfinite(bm1) && isfinite(bp1) && bm1 > -1.5 && bp1 > -1.5) {
            const double den = bm1 - 2.0 * best + bp1;
            if (den < 0.0)
                frac = 0.5 * (bm1 - bp1) / den;
        }
        w->lag_s[k] = ((double)best_l + frac) / fs;
        prev_lag = w->lag_s[k];
        /* Amplitude: regression slope of recording on model at that lag,
         * over the samples where the model is well open: near closure the
         * camera clips its noise at zero, which would bias the slope. */
        double mmax = 0.0;
        for (long i = lo; i <= hi; i++) {
            const long j = i + best_l;
            if (j >= 0 && j < (long)w->n_model)
                mmax = fmax(mmax, w->x_model[j]);
        }
        double se = 0, sm = 0, smm = 0, sem = 0, see = 0;
        long cnt = 0;
        for (long i = lo; i <= hi; i++) {
            const long j = i + best_l;
            if (j < 0 || j >= (long)w->n_model || w->x_model[j] < 0.3 * mmax)
                continue;
            see += in->x_m[i] * in->x_m[i];
            se += in->x_m[i];
            sm += w->x_model[j];
            smm += w->x_model[j] * w->x_model[j];
            sem += in->x_m[i] * w->x_model[j];
            cnt++;
        }
        const double vm = cnt > 4 ? smm - sm * sm / (double)cnt : 0.0;
        if (vm > 0.0) {
            const double a = (sem - se * sm / (double)cnt) / vm;
            const double ve = see - se * se / (double)cnt;
            const double ssr = fmax(0.0, ve - a * a * vm);
            w->amp_ratio[k] = a;
            w->amp_se[k] = sqrt(ssr / (double)(cnt - 2) / vm) / fabs(a);
        }
    }
}

/* Knots that are not usable take values interpolated (linearly in time)
 * from usable neighbours, or the nearest usable value at the ends. */
static void fill_unusable(inv_ws *w)
{
    const double *t = w->in->t_s;
    for (size_t k = 0; k < w->nk; k++) {
        if (w->usable[k])
            continue;
        long a = (long)k - 1, b = (long)k + 1;
        while (a >= 0 && !w->usable[a])
            a--;
        while (b < (long)w->nk && !w->usable[b])
            b++;
        if (a < 0 && b >= (long)w->nk)
            return;
        if (a < 0) {
            w->q[k] = w->q[b];
            w->ps[k] = w->ps[b];
        } else if (b >= (long)w->nk) {
            w->q[k] = w->q[a];
            w->ps[k] = w->ps[a];
        } else {
            const double u = (t[k] - t[a]) / (t[b] - t[a]);
            w->q[k] = w->q[a] + u * (w->q[b] - w->q[a]);
            w->ps[k] = w->ps[a] + u * (w->ps[b] - w->ps[a]);
        }
    }
}

/* Least squares through banded normal equations: the rows of the fast
 * step touch only a few neighbouring knots, so X'X is a band matrix and a
 * recording of any length costs O(knots) (GSL's band Cholesky). */
typedef struct {
    size_t n, p;       /* unknowns, lower bandwidth */
    gsl_matrix *ab;    /* n x (p+1): ab(i, j) = (X'X)(i + j, i) */
    gsl_vector *rhs;   /* X'y */
    gsl_vector *sol;
} band_ls;

static gls_status band_ls_alloc(band_ls *b, size_t n, size_t p)
{
    b->n = n;
    b->p = p < n ? p : n - 1;
    b->ab = gsl_matrix_calloc(n, b->p + 1);
    b->rhs = gsl_vector_calloc(n);
    b->sol = gsl_vector_alloc(n);
    return b->ab && b->rhs && b->sol ? GLS_OK : GLS_ENOMEM;
}

static void band_ls_free(band_ls *b)
{
    gsl_matrix_free(b->ab);
    gsl_vector_free(b->rhs);
    gsl_vector_free(b->sol);
}

/* Adds the row sum_a val[a] u[idx[a]] = y (indices increasing). */
static void band_ls_row(band_ls *b, const size_t *idx, const double *val,
                        size_t m, double y)
{
    for (size_t i = 0; i < m; i++) {
        for (size_t j = 0; j <= i; j++) {
            const size_t d = idx[i] - idx[j];
            if (d <= b->p) {
                double *e = gsl_matrix_ptr(b->ab, idx[j], d);
                *e += val[i] * val[j] * (i == j || d != 0 ? 1.0 : 2.0);
            }
        }
        *gsl_vector_ptr(b->rhs, idx[i]) += val[i] * y;
    }
}

static int band_ls_solve(band_ls *b)
{
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int rc = gsl_linalg_cholesky_band_decomp(b->ab);
    if (rc == 0)
        rc = gsl_linalg_cholesky_band_solve(b->ab, b->rhs, b->sol);
    gsl_set_error_handler(old);
    return rc;
}

/* Phase integrals of one knot interval: with f and the hats linear between
 * knots, the integral of f b_s over [t_s, t_s+1] is h (2 f_s + f_s+1) / 6
 * and of f b_s+1 is h (f_s + 2 f_s+1) / 6 (exact). Before the first knot
 * Q is constant, b_0 = 1 and the integral is f_0 t_0. */
static void segment_weights(const inv_ws *w, size_t s, double *w0, double *w1)
{
    const double h = w->in->t_s[s + 1] - w->in->t_s[s];
    const double f0 = knot_f0(w, s), f1 = knot_f0(w, s + 1);
    *w0 = h * (2.0 * f0 + f1) / 6.0;
    *w1 = h * (f0 + 2.0 * f1) / 6.0;
}

/* One fast refinement step from the lags and amplitude ratios. Returns the
 * RMS phase error (cycles) and amplitude error measured before the step;
 * with apply, changes Q and Ps and returns the RMS relative steps. */
static gls_status fast_step(inv_ws *w, double *phase_rms, double *amp_rms,
                            int apply, double *step_q, double *step_p)
{
    const size_t nk = w->nk;
    const double *t = w->in->t_s;
    size_t nrows = 0, max_gap = 1;
    double sp = 0.0, sa = 0.0;
    size_t *rows = malloc(nk * sizeof *rows);
    if (!rows)
        return GLS_ENOMEM;
    for (size_t k = 0; k < nk; k++) {
        if (!w->usable[k] || !isfinite(w->lag_s[k]) || !isfinite(w->amp_ratio[k]) ||
            !(w->amp_ratio[k] > 0.0))
            continue;
        if (nrows > 0 && k - rows[nrows - 1] > max_gap)
            max_gap = k - rows[nrows - 1];
        rows[nrows++] = k;
        const double ph = w->lag_s[k] * knot_f0(w, k);
        sp += ph * ph;
        sa += log(w->amp_ratio[k]) * log(w->amp_ratio[k]);
    }
    if (nrows == 0) {
        free(rows);
        *phase_rms = *amp_rms = NAN;
        return GLS_ENODATA;
    }
    *phase_rms = sqrt(sp / (double)nrows);
    *amp_rms = sqrt(sa / (double)nrows);
    if (!apply) {
        free(rows);
        return GLS_OK;
    }

    gls_status st = GLS_OK;
    band_ls bl, bq;
    memset(&bl, 0, sizeof bl);
    memset(&bq, 0, sizeof bq);
    double *buf = malloc(6 * nk * sizeof *buf);
    size_t *idx = malloc((max_gap + 6) * sizeof *idx);
    double *val = malloc((max_gap + 6) * sizeof *val);
    if (!buf || !idx || !val || band_ls_alloc(&bl, nk, 2) != GLS_OK ||
        band_ls_alloc(&bq, nk, max_gap + 4) != GLS_OK) {
        st = GLS_ENOMEM;
        goto done;
    }
    double *lq = buf, *lp = buf + nk, *dlp = buf + 2 * nk, *dlnf = buf + 3 * nk;
    double *span = buf + 4 * nk, *phi = buf + 5 * nk;
    for (size_t k = 0; k < nk; k++) {
        lq[k] = log(w->q[k]);
        lp[k] = log(w->ps[k] / w->q[k]);
        const double p = exp(lp[k]);
        const double f1 = gls_similarity_f0_hz(w->sim, p * 1.01);
        const double f2 = gls_similarity_f0_hz(w->sim, p / 1.01);
        dlnf[k] = (log(f1) - log(f2)) / (2.0 * log(1.01));
    }

    /* Amplitude: Newton on ln p through the table's d ln H / d ln p, damped
     * (AMP_GAIN), each knot weighted by its own precision, with a prior
     * on the second differences of the new ln p. */
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = rows[r];
        double sens = gls_similarity_dlnh_dlnp(w->sim, exp(lp[k]));
        if (!(sens > 0.05))
            sens = 0.05;
        const double sigma = fmax(isfinite(w->amp_se[k]) ? w->amp_se[k] / sens : 1.0,
                                  1e-3);
        const double target = fmax(-0.3, fmin(0.3, AMP_GAIN * log(w->amp_ratio[k]) / sens));
        idx[0] = k;
        val[0] = 1.0 / sigma;
        band_ls_row(&bl, idx, val, 1, target / sigma);
    }
    for (size_t k = 0; k < nk; k++) {
        idx[0] = k;
        val[0] = w->usable[k] ? 1e-3 : 1e4; /* unfit knots keep their value */
        band_ls_row(&bl, idx, val, 1, 0.0);
    }
    for (size_t k = 1; k + 1 < nk; k++) {
        const double mu = 1.0 / SMOOTH_P_TAU;
        idx[0] = k - 1, idx[1] = k, idx[2] = k + 1;
        val[0] = mu, val[1] = -2.0 * mu, val[2] = mu;
        band_ls_row(&bl, idx, val, 3, -mu * (lp[k - 1] - 2.0 * lp[k] + lp[k + 1]));
    }
    if (band_ls_solve(&bl) != 0) {
        st = GLS_ENOCONV;
        goto done;
    }
    for (size_t k = 0; k < nk; k++)
        dlp[k] = fmax(-0.3, fmin(0.3, gsl_vector_get(bl.sol, k)));

    /* Phase: the relative changes delta_i of Q at the knots must add, by
     * the knot time t_j, the measured phase error (lag x f, cycles) minus
     * what the amplitude step's own frequency change (d ln F / d ln p)
     * adds. Fitted on the increments between consecutive measured knots
     * (rows touch only the knots between them); the common start phase is
     * then the mean of what remains. */
    for (size_t k = 0; k < nk; k++) {
        span[k] = 0.0;
        phi[k] = w->lag_s[k] * knot_f0(w, k);
    }
    span[0] += knot_f0(w, 0) * t[0];
    for (size_t s2 = 0; s2 + 1 < nk; s2++) {
        double w0, w1;
        segment_weights(w, s2, &w0, &w1);
        span[s2] += w0;
        span[s2 + 1] += w1;
    }
    for (size_t r = 1; r < nrows; r++) {
        const size_t j0 = rows[r - 1], j1 = rows[r];
        size_t m = 0;
        for (size_t i = j0; i <= j1; i++) {
            idx[m] = i;
            val[m++] = 0.0;
        }
        double y = phi[j1] - phi[j0];
        for (size_t s2 = j0; s2 < j1; s2++) {
            double w0, w1;
            segment_weights(w, s2, &w0, &w1);
            val[s2 - j0] += w0;
            val[s2 - j0 + 1] += w1;
        }
        /* The amplitude step's frequency change is part of the target. */
        for (size_t i = 0; i < m; i++)
            y += val[i] * dlnf[idx[i]] * dlp[idx[i]];
        band_ls_row(&bq, idx, val, m, y);
    }
    for (size_t k = 0; k < nk; k++) {
        idx[0] = k;
        val[0] = (w->usable[k] ? TIKHONOV : 1e3) * (span[k] > 0 ? span[k] : 1.0);
        band_ls_row(&bq, idx, val, 1,
                    w->usable[k] ? 0.0 : val[0] * dlnf[k] * dlp[k]);
    }
    double span_max = 0.0;
    for (size_t k = 0; k < nk; k++)
        span_max = fmax(span_max, span[k]);
    const double mu_q = SMOOTH_Q * (span_max > 0.0 ? span_max : 1.0);
    for (size_t k = 2; k + 2 < nk; k++) {
        double y = 0.0;
        for (int d = -2; d <= 2; d++) {
            const size_t i = (size_t)((long)k + d);
            idx[d + 2] = i;
            val[d + 2] = mu_q * D4[d + 2];
            /* Penalise the fourth difference of the new ln Q = lq + dq,
             * where dq = delta - dlnf dlp. */
            y -= mu_q * D4[d + 2] * (lq[i] - dlnf[i] * dlp[i]);
        }
        band_ls_row(&bq, idx, val, 5, y);
    }
    if (band_ls_solve(&bq) != 0) {
        st = GLS_ENOCONV;
        goto done;
    }
    /* Start phase: the mean of the measured phase minus the knots' part. */
    {
        double cum = 0.0, sum_c = 0.0;
        size_t r = 0;
        for (size_t j = 0; j < nk && r < nrows; j++) {
            if (j == 0)
                cum = knot_f0(w, 0) * t[0] * gsl_vector_get(bq.sol, 0);
            else {
                double w0, w1;
                segment_weights(w, j - 1, &w0, &w1);
                cum += w0 * gsl_vector_get(bq.sol, j - 1) + w1 * gsl_vector_get(bq.sol, j);
            }
            if (rows[r] == j) {
                sum_c += phi[j] - cum;
                r++;
            }
        }
        w->start_shift_s += w->gain * sum_c / (double)nrows / knot_f0(w, 0);
    }
    double sq = 0.0, spp = 0.0;
    size_t nu = 0;
    for (size_t k = 0; k < nk; k++) {
        if (!w->usable[k])
            continue;
        double dq = w->gain * (gsl_vector_get(bq.sol, k) - dlnf[k] * dlp[k]);
        dq = fmax(-0.2, fmin(0.2, dq));
        dlp[k] *= w->gain;
        sq += dq * dq;
        spp += dlp[k] * dlp[k];
        nu++;
        const double q_new = w->q[k] * exp(dq);
        const double p_new = exp(lp[k] + dlp[k]);
        w->q[k] = fmin(fmax(q_new, w->o->q_min), w->o->q_max);
        w->ps[k] = w->q[k] * fmin(fmax(p_new, gls_similarity_p_min_pa(w->sim)),
                                  gls_similarity_p_max_pa(w->sim));
    }
    fill_unusable(w);
    *step_q = nu ? sqrt(sq / (double)nu) : 0.0;
    *step_p = nu ? sqrt(spp / (double)nu) : 0.0;
done:
    band_ls_free(&bl);
    band_ls_free(&bq);
    free(idx);
    free(val);
    free(buf);
    free(rows);
    return st;
}

static void progress(const inv_ws *w, double f)
{
    if (w->o->progress)
        w->o->progress(w->o->progress_user, f);
}

static gls_status analyze_model(inv_ws *w)
{
    const gls_invert_input *in = w->in;
    return in->analyze(in->analyze_user, w->x_model, in->n, in->fs_hz, w->nk,
                       in->t_s, w->f0_mod, w->env_mod);
}

/* The paper loop's local measurements of the model and, once, of the
 * recording (into f0_loc, env_loc). */
static gls_status analyze_local(inv_ws *w, const double *x, double *f0,
                                double *env)
{
    const gls_invert_input *in = w->in;
    gls_frame_analyzer f = in->local ? in->local : in->analyze;
    return f(in->analyze_user, x, in->n, in->fs_hz, w->nk, in->t_s, f0, env);
}

static gls_status analyze_model(inv_ws *w);

/* Pearson r of the model against the recording, raw samples. */
static double model_correlation(const inv_ws *w)
{
    double r = NAN;
    if (gls_signal_correlation(w->in->x_m, w->x_model, w->in->n, &r) != GLS_OK)
        return NAN;
    return r;
}

static gls_status run_fast(inv_ws *w, gls_invert_result *res, gls_diag *diag)
{
    double phase_rms = NAN, amp_rms = NAN, step_q = 0.0, step_p = 0.0;
    double prev_phase = INFINITY, best_r = -INFINITY, best_shift = 0.0;
    unsigned pass = 0;
    gls_status st = GLS_OK;
    const size_t nk = w->nk;
    double *best = malloc(2 * nk * sizeof *best);
    if (!best)
        return GLS_ENOMEM;
    res->converged = 0;
    w->gain = 1.0;
    unsigned simulated = 0;
    for (pass = 0; pass < w->o->max_passes; pass++) {
        st = simulate(w, diag);
        simulated++;
        if (st == GLS_OK)
            st = analyze_model(w);
        if (st != GLS_OK)
            break;
        /* Keep the best parameters seen: a recording the model cannot
         * fit closely (a real waveform) may leave the passes circling. */
        const double r = model_correlation(w);
        if (r > best_r) {
            best_r = r;
            memcpy(best, w->q, nk * sizeof *best);
            memcpy(best + nk, w->ps, nk * sizeof *best);
            best_shift = w->start_shift_s;
        }
        measure_lags(w);
        /* The amplitude the fit matches is the envelope, measured alike on
         * model and recording; the lag window's regression keeps giving
         * each knot's precision (its standard error). */
        for (size_t k = 0; k < nk; k++)
            w->amp_ratio[k] = isfinite(w->amp_ratio[k]) && isfinite(w->env_mod[k]) &&
                                      isfinite(w->env_exp[k]) && w->env_mod[k] > 0.0
                                  ? w->env_exp[k] / w->env_mod[k]
                                  : NAN;
        st = fast_step(w, &phase_rms, &amp_rms, 0, &step_q, &step_p);
        if (st != GLS_OK || pass + 1 == w->o->max_passes)
            break;
        /* Halve the step when the phase error grew: damping for fits that
         * overshoot. */
        if (pass > 0 && phase_rms > 1.05 * prev_phase && w->gain > 0.13)
            w->gain *= 0.5;
        prev_phase = phase_rms;
        st = fast_step(w, &phase_rms, &amp_rms, 1, &step_q, &step_p);
        if (st != GLS_OK)
            break;
        progress(w, (double)(pass + 1) / (double)w->o->max_passes);
        /* Converged when the step no longer moves the parameters (after
         * the first two passes; at once if the phase is already matched):
         * the residuals themselves cannot reach zero on a noisy recording,
         * nor on a real one whose waveform the model does not share. The
         * residual is reported as the fit's quality (correlation, RMS
         * phase error). */
        if (step_q < STEP_TOL_Q && step_p < w->o->amp_tol &&
            (phase_rms < w->o->phase_tol_cycles || pass >= 2)) {
            res->converged = 1;
            break;
        }
    }
    if (st == GLS_OK && !res->converged && best_r > -INFINITY) {
        memcpy(w->q, best, nk * sizeof *best);
        memcpy(w->ps, best + nk, nk * sizeof *best);
        w->start_shift_s = best_shift;
    }
    free(best);
    res->iterations = simulated; /* refinement passes, one simulation each */
    res->phase_rms_cycles = phase_rms;
    if (st == GLS_ENODATA)
        gls_diag_set(diag, "the model and the recording could not be aligned "
                     "at any frame");
    return st;
}

static gls_status run_paper(inv_ws *w, gls_invert_result *res, gls_diag *diag)
{
    const gls_invert_options *o = w->o;
    /* Seed Eq. 4: Q = 2 pi f0 sqrt(m0 / k0) with the lower mass's m1, k1;
     * Ps = 16 cm H2O. */
    const double f_ref = sqrt(w->mp.k1_n_per_m / w->mp.m1_kg) / (2.0 * M_PI);
    for (size_t k = 0; k < w->nk; k++) {
        if (w->usable[k])
            w->q[k] = fmin(fmax(w->f0_exp[k] / f_ref, o->q_min), o->q_max);
        w->ps[k] = 16.0 * GLS_PA_PER_CMH2O;
    }
    fill_unusable(w);
    /* Start in the recording's phase once, as the fast method does. */
    gls_status st = simulate(w, diag);
    if (st != GLS_OK)
        return st;
    measure_lags(w);
    for (size_t k = 0; k < w->nk; k++) {
        if (isfinite(w->lag_s[k])) {
            w->start_shift_s += w->lag_s[k];
            break;
        }
    }
    /* The matching compares local (per-knot, cycle-based) measurements of
     * model and recording, made the same way on both. */
    st = analyze_local(w, w->in->x_m, w->f0_loc, w->env_loc);
    if (st != GLS_OK)
        return st;
    enum { MATCH_F0, MATCH_ENV } phase = MATCH_F0;
    int f0_ok = 0, env_ok = 0;
    unsigned it = 0;
    res->converged = 0;
    for (it = 0; it < o->max_iterations; it++) {
        st = simulate(w, diag);
        if (st == GLS_OK)
            st = analyze_local(w, w->x_model, w->f0_mod, w->env_mod);
        if (st != GLS_OK)
            return st;
        /* Keep the start in the phase of the recording's first cycle: the
         * start is the simulation's initial condition, not a parameter,
         * and without it the raw-sample correlation is meaningless. */
        measure_lags(w);
        for (size_t k = 0; k < w->nk; k++) {
            if (isfinite(w->lag_s[k])) {
                w->start_shift_s += w->lag_s[k] * knot_f0(w, k) / knot_f0(w, 0);
                break;
            }
        }
        if ((it & 15u) == 0)
            progress(w, (double)it / (double)o->max_iterations);
        int all_ok = 1;
        for (size_t k = 0; k < w->nk; k++) {
            if (!w->usable[k])
                continue;
            if (!isfinite(w->f0_loc[k]) || !isfinite(w->env_loc[k]))
                continue; /* no cycle measured here in the recording */
            if (phase == MATCH_F0) {
                const double fm = w->f0_mod[k], fe = w->f0_loc[k];
                if (!isfinite(fm)) {
                    /* The model is silent here: more pressure. */
                    w->ps[k] *= 1.0 + o->paper_step;
                    all_ok = 0;
                } else if (fabs(fm - fe) > o->paper_f0_tol * fe) {
                    w->q[k] *= fm < fe ? 1.0 + o->paper_step : 1.0 - o->paper_step;
                    w->q[k] = fmin(fmax(w->q[k], o->q_min), o->q_max);
                    all_ok = 0;
                }
            } else {
                const double em = w->env_mod[k], ee = w->env_loc[k];
                if (!isfinite(em) || fabs(em - ee) > o->paper_env_tol * ee) {
                    w->ps[k] *= (!isfinite(em) || em < ee) ? 1.0 + o->paper_step
                                                           : 1.0 - o->paper_step;
                    all_ok = 0;
                }
            }
        }
        if (phase == MATCH_F0) {
            f0_ok = all_ok;
            if (all_ok) {
                if (env_ok)
                    break;
                phase = MATCH_ENV;
            } else {
                env_ok = 0;
            }
        } else {
            env_ok = all_ok;
            if (all_ok && f0_ok)
                break;
            if (all_ok)
                phase = MATCH_F0; /* re-match the pitch */
            else
                f0_ok = 0;
        }
        fill_unusable(w);
    }
    res->converged = f0_ok && env_ok;
    res->iterations = it < o->max_iterations ? it + 1 : o->max_iterations;
    return GLS_OK;
}

void gls_invert_result_free(gls_invert_result *r) { free(r); }

static gls_invert_result *result_alloc(size_t nframes, size_t n)
{
    const size_t nd = 8 * nframes + 2 * n;
    if (nframes > SIZE_MAX / 16 || n > SIZE_MAX / 16)
        return NULL;
    gls_invert_result *r = calloc(1, sizeof *r + nd * sizeof(double) +
                                          nframes * sizeof(unsigned));
    if (!r)
        return NULL;
    double *d = (double *)(r + 1);
    r->nframes = nframes;
    r->t_s = d;
    r->f0_exp_hz = d + nframes;
    r->f0_model_hz = d + 2 * nframes;
    r->env_exp_m = d + 3 * nframes;
    r->env_model_m = d + 4 * nframes;
    r->q = d + 5 * nframes;
    r->ps_pa = d + 6 * nframes;
    r->ps_mean_pa = d + 7 * nframes;
    r->exp_m = d + 8 * nframes;
    r->fit_m = d + 8 * nframes + n;
    r->flags = (unsigned *)(d + nd);
    r->n = n;
    return r;
}

/* Appends the time spans of frames with flag bit to note. */
static void note_spans(char *note, size_t cap, const gls_invert_input *in,
                       const unsigned *flags, unsigned bit, const char *what)
{
    size_t k = 0;
    int first = 1;
    while (k < in->nframes) {
        if (!(flags[k] & bit)) {
            k++;
            continue;
        }
        size_t e = k;
        while (e + 1 < in->nframes && (flags[e + 1] & bit))
            e++;
        const size_t len = strlen(note);
        if (len + 64 < cap)
            snprintf(note + len, cap - len, "%s%s %.3f-%.3f s", first ? (len ? "; " : "") : ",",
                     first ? what : "", in->t_s[k], in->t_s[e]);
        first = 0;
        k = e + 1;
    }
}

gls_status gls_invert(const gls_invert_input *in, const gls_invert_options *o,
                      gls_invert_result **out, gls_diag *diag)
{
    *out = NULL;
    const double t_start = now_s();
    if (!in || !o || !in->x_m || !in->t_s || !in->analyze || in->n < 8 ||
        in->nframes == 0 || !(in->fs_hz > 0.0) || !isfinite(in->fs_hz)) {
        gls_diag_set(diag, "inversion input is incomplete (need samples, "
                     "frames and an analyzer)");
        return GLS_EINVAL;
    }
    for (size_t k = 1; k < in->nframes; k++) {
        if (!(in->t_s[k] > in->t_s[k - 1])) {
            gls_diag_set(diag, "frame times must increase");
            return GLS_EINVAL;
        }
    }
    if (!(o->q_min > 0.0) || !(o->q_max > o->q_min) ||
        (o->method == GLS_INVERT_FAST && o->max_passes == 0) ||
        (o->method == GLS_INVERT_PAPER &&
         (o->max_iterations == 0 || !(o->paper_step > 0.0) || !(o->paper_step < 0.5)))) {
        gls_diag_set(diag, "bad inversion options");
        return GLS_EINVAL;
    }
    inv_ws w;
    memset(&w, 0, sizeof w);
    w.in = in;
    w.o = o;
    w.mp = gls_model_params_standard();
    w.nk = in->nframes;
    const size_t nk = w.nk;
    gls_invert_result *res = result_alloc(nk, in->n);
    gls_status st = res ? GLS_OK : GLS_ENOMEM;
    if (st == GLS_OK)
        st = gls_similarity_alloc(&w.sim, gls_similarity_builtin());
    /* Beyond the recording, room for the lag search (half the longest
     * period the reach allows). */
    w.n_model = in->n + (size_t)ceil(in->fs_hz / 50.0) + 2;
    if (st == GLS_OK) {
        w.q = malloc(11 * nk * sizeof(double));
        w.x_model = malloc(w.n_model * sizeof(double));
        w.usable = calloc(nk, sizeof *w.usable);
        w.flags = calloc(nk, sizeof *w.flags);
        if (!w.q || !w.x_model || !w.usable || !w.flags)
            st = GLS_ENOMEM;
    }
    if (st == GLS_OK) {
        w.ps = w.q + nk;
        w.f0_exp = w.q + 2 * nk;
        w.env_exp = w.q + 3 * nk;
        w.f0_mod = w.q + 4 * nk;
        w.env_mod = w.q + 5 * nk;
        w.lag_s = w.q + 6 * nk;
        w.amp_ratio = w.q + 7 * nk;
        w.amp_se = w.q + 8 * nk;
        w.f0_loc = w.q + 9 * nk;
        w.env_loc = w.q + 10 * nk;
        st = in->analyze(in->analyze_user, in->x_m, in->n, in->fs_hz, nk,
                         in->t_s, w.f0_exp, w.env_exp);
        if (st != GLS_OK)
            gls_diag_set(diag, "analysis of the recording failed");
    }
    size_t voiced = 0;
    if (st == GLS_OK) {
        /* Closed-form start from the similarity law, and the reach. */
        for (size_t k = 0; k < nk; k++) {
            w.q[k] = 1.0;
            w.ps[k] = 8.0 * GLS_PA_PER_CMH2O;
            if (!isfinite(w.f0_exp[k]) || !(w.f0_exp[k] > 0.0) ||
                !isfinite(w.env_exp[k])) {
                w.flags[k] |= GLS_FRAME_UNVOICED;
                continue;
            }
            double q, ps;
            const gls_status rs =
                gls_similarity_invert(w.sim, w.f0_exp[k], w.env_exp[k], &q, &ps);
            if (rs != GLS_OK)
                w.flags[k] |= w.env_exp[k] < gls_similarity_peak_m(w.sim, 0.0)
                                  ? GLS_FRAME_AMP_LOW
                                  : GLS_FRAME_AMP_HIGH;
            if (q < o->q_min || q > o->q_max)
                w.flags[k] |= GLS_FRAME_Q_RANGE;
            w.q[k] = fmin(fmax(q, o->q_min), o->q_max);
            w.ps[k] = w.q[k] * (ps / q);
        }
        for (size_t k = 0; k < nk; k++) {
            if (w.flags[k] & GLS_FRAME_UNVOICED)
                continue;
            const double f = w.f0_exp[k];
            int jump_prev = 0, jump_next = 0, has_prev = 0, has_next = 0;
            if (k > 0 && !(w.flags[k - 1] & GLS_FRAME_UNVOICED)) {
                has_prev = 1;
                const double r = f / w.f0_exp[k - 1];
                jump_prev = r > JUMP_RATIO || r < 1.0 / JUMP_RATIO;
            }
            if (k + 1 < nk && !(w.flags[k + 1] & GLS_FRAME_UNVOICED)) {
                has_next = 1;
                const double r = f / w.f0_exp[k + 1];
                jump_next = r > JUMP_RATIO || r < 1.0 / JUMP_RATIO;
            }
            /* Either side: an octave error flags itself and its two
             * neighbours, a step (a register break) the two frames
             * around it; none of them is fitted, and the note names the
             * span. */
            (void)has_prev;
            (void)has_next;
            if (jump_prev || jump_next)
                w.flags[k] |= GLS_FRAME_JUMP;
        }
        for (size_t k = 0; k < nk; k++) {
            w.usable[k] = !(w.flags[k] & (GLS_FRAME_UNVOICED | GLS_FRAME_JUMP |
                                          GLS_FRAME_AMP_LOW | GLS_FRAME_AMP_HIGH));
            voiced += (size_t)w.usable[k];
        }
        if (voiced == 0) {
            gls_diag_set(diag, "no frame can be fitted: %s",
                         w.flags[0] & GLS_FRAME_UNVOICED
                             ? "no phonation found in the recording"
                             : "the amplitude is outside the model's reach");
            st = GLS_ENODATA;
        }
    }
    if (st == GLS_OK) {
        fill_unusable(&w);
        w.sps = o->steps_per_sample ? o->steps_per_sample
                                    : gls_simulate_default_steps_per_sample(in->fs_hz);
        w.h = 1.0 / (in->fs_hz * (double)w.sps);
        st = gls_schedule_alloc_knots(&w.sched, nk, in->t_s, w.q, w.ps, NULL, diag);
        if (st == GLS_OK)
            st = gls_schedule_alloc_ramp(&w.warm_sched, 1.0, w.q[0], w.q[0],
                                         w.ps[0], w.ps[0], 1.0, GLS_RAMP_LINEAR,
                                         diag);
        if (st == GLS_OK)
            st = gls_rk4_alloc(&w.rk4, &w.mp, w.sched, GLS_THETA_HARD, 1, w.h, diag);
        if (st == GLS_OK)
            st = gls_rk4_alloc(&w.warm_rk4, &w.mp, w.warm_sched, GLS_THETA_HARD,
                               1, w.h, diag);
    }
    if (st == GLS_OK)
        st = o->method == GLS_INVERT_PAPER ? run_paper(&w, res, diag)
                                           : run_fast(&w, res, diag);
    /* The final model: simulate the parameters reported. */
    if (st == GLS_OK)
        st = simulate(&w, diag);
    if (st == GLS_OK)
        st = analyze_model(&w);
    if (st != GLS_OK) {
        ws_free(&w);
        gls_invert_result_free(res);
        return st;
    }

    res->fs_hz = in->fs_hz;
    res->steps_per_sample = w.sps;
    memcpy(res->exp_m, in->x_m, in->n * sizeof(double));
    memcpy(res->fit_m, w.x_model, in->n * sizeof(double));
    memcpy(res->t_s, in->t_s, nk * sizeof(double));
    double sf = 0.0, se = 0.0;
    size_t nf = 0;
    for (size_t k = 0; k < nk; k++) {
        res->f0_exp_hz[k] = w.f0_exp[k];
        res->env_exp_m[k] = w.env_exp[k];
        res->f0_model_hz[k] = w.f0_mod[k];
        res->env_model_m[k] = w.env_mod[k];
        res->q[k] = w.usable[k] ? w.q[k] : NAN;
        res->ps_pa[k] = w.usable[k] ? w.ps[k] : NAN;
        if (w.usable[k] && isfinite(w.f0_mod[k]) && isfinite(w.env_mod[k])) {
            const double df = (w.f0_mod[k] - w.f0_exp[k]) / w.f0_exp[k];
            const double de = (w.env_mod[k] - w.env_exp[k]) / w.env_exp[k];
            sf += df * df;
            se += de * de;
            nf++;
            if (o->method == GLS_INVERT_PAPER &&
                (fabs(df) > o->paper_f0_tol || fabs(de) > o->paper_env_tol))
                w.flags[k] |= GLS_FRAME_UNFIT;
        } else if (w.usable[k]) {
            w.flags[k] |= GLS_FRAME_UNFIT;
        }
    }
    res->f0_rel_rms = nf ? sqrt(sf / (double)nf) : NAN;
    res->env_rel_rms = nf ? sqrt(se / (double)nf) : NAN;
    /* Sliding mean of Ps over the fitted frames (seed Fig. 5c): frames not
     * fitted are NaN in ps_pa, so the mean skips them. */
    if (gls_signal_sliding_mean(in->t_s, res->ps_pa, nk, o->ps_mean_window_s,
                                res->ps_mean_pa) != GLS_OK)
        for (size_t k = 0; k < nk; k++)
            res->ps_mean_pa[k] = NAN;
    for (size_t k = 0; k < nk; k++)
        if (!w.usable[k])
            res->ps_mean_pa[k] = NAN;
    memcpy(res->flags, w.flags, nk * sizeof(unsigned));
    if (gls_signal_correlation(res->exp_m, res->fit_m, in->n, &res->correlation) != GLS_OK)
        res->correlation = NAN;
    res->simulations = w.simulations;
    res->rk4_steps = gls_rk4_get_stats(w.rk4).steps + gls_rk4_get_stats(w.warm_rk4).steps;
    note_spans(res->note, sizeof res->note, in, w.flags, GLS_FRAME_UNVOICED,
               "no phonation");
    note_spans(res->note, sizeof res->note, in, w.flags, GLS_FRAME_AMP_LOW,
               "amplitude below the model's reach");
    note_spans(res->note, sizeof res->note, in, w.flags, GLS_FRAME_AMP_HIGH,
               "amplitude above the model's reach");
    note_spans(res->note, sizeof res->note, in, w.flags, GLS_FRAME_Q_RANGE,
               "f0 beyond the model's reach (Q clipped)");
    note_spans(res->note, sizeof res->note, in, w.flags, GLS_FRAME_JUMP,
               "f0 jump");
    note_spans(res->note, sizeof res->note, in, w.flags, GLS_FRAME_UNFIT,
               "not fitted to the thresholds");
    res->elapsed_s = now_s() - t_start;
    ws_free(&w);
    *out = res;
    return GLS_OK;
}
