/* The fast method (see glissando/invert.h, docs/inversion.md): from the
 * similarity law's closed-form start, a few passes of the full simulation,
 * each followed by a least-squares step on ln Q (phase) and ln p = ln(Ps /
 * Q) (amplitude). GSL-style: fast_errors (test), fast_iterate (one step),
 * fast_run (the driver). */
#include <math.h>
#include <string.h>

#include "inversion/invert_impl.h"

/* The fast step's regularisation and damping (docs/inversion.md).
 * Phases measured at the knots cannot see a knot-to-knot zigzag of Q (its
 * phase increments cancel between knots), so the fourth differences of the
 * new ln Q are penalised with weight SMOOTH_Q (relative to a knot's phase
 * sensitivity): zero on cubics, 16 on a zigzag, so smooth glides are not
 * bent. D4 holds those weights. */
#define SMOOTH_Q 0.3
static const double D4[5] = {1.0, -4.0, 6.0, -4.0, 1.0};
/* Fraction of the Newton step on ln p taken per pass: the amplitude of the
 * limit cycle answers a change of pressure only over several cycles. */
#define AMP_GAIN 0.4
/* Small Tikhonov damping of the Q step, and convergence: RMS relative
 * change of Q in the last step. */
#define TIKHONOV 0.02
#define STEP_TOL_Q 3e-4
/* The passes have settled when the last step moved Q and Ps by less than
 * this (relative RMS over the fitted frames) and the rest opening by less
 * than its own tolerance: on a real recording the steps stop shrinking
 * at the noise's level, which a pass limit does not change, and half a
 * percent is far inside any interval a recording gives Q or Ps (a few
 * percent at least: docs/inversion.md, "Uncertainty"). */
#define SETTLED_STEP 0.005
/* Two sides (docs/inversion.md, measured by simulating the standard model
 * at Q = 1, Ps = 8 cm H2O): the sides lock to one frequency, the right
 * leading the left by about ASYM_PHASE_SENS cycles per unit of ln q_asym
 * (12.1 and -12.5 degrees at q_asym = 1.05 and 0.95, 43.8 and -51.5 at
 * 1.2 and 0.8); the locked frequency moves by d ln f / d ln q_asym of
 * about ASYM_F_SLOPE0 + ASYM_F_CURV ln q_asym (0.51 below 1, 0.40 above,
 * 0.89 near 0.8, 0.15 near 1.2). The q_asym step is a Newton step on the
 * relative phase, with a prior on the second differences of ln q_asym
 * (weight ASYM_SMOOTH) and at most ASYM_MAX_STEP per pass. */
#define ASYM_PHASE_SENS 0.66
/* The same for the gap observable (simulate --q-asym 0.8, 0.95, 1.05,
 * 1.2 at Q = 1, Ps = 8 cm H2O: 64, 16, 15 and 53 degrees, 0.80-0.87
 * cycles per unit of ln q_asym: the gap's waveform shifts more than the
 * lower edge's). */
#define ASYM_PHASE_SENS_GAP 0.85
#define ASYM_F_SLOPE0 0.46
#define ASYM_F_CURV (-2.2)
#define ASYM_SMOOTH 2.0
#define ASYM_MAX_STEP 0.15

static void fast_default_options(gls_invert_options *o)
{
    o->fast.max_passes = 12;
    o->fast.phase_tol_cycles = 0.01;
    o->fast.amp_tol = 0.003;
}

static int fast_options_ok(const gls_invert_options *o)
{
    return o->fast.max_passes > 0;
}

/* A pass's per-knot work, in w->scratch. */
typedef struct {
    double *lq, *lp;   /* ln Q, ln p at the knots before the step */
    double *dlp;       /* the step of ln p */
    double *dlnf;      /* d ln F / d ln p at the knots */
    double *span;      /* each knot's phase sensitivity (cycles) */
    double *phi;       /* measured phase error (cycles) */
    double *dlqa;      /* the step of ln q_asym (two-sided; else 0) */
    double *fshift;    /* the other steps' change of ln f0 */
} step_work;

static step_work step_work_of(gls_invert_work *w)
{
    const size_t nk = w->nk;
    double *b = w->scratch;
    step_work s = {b,          b + nk,     b + 2 * nk, b + 3 * nk,
                   b + 4 * nk, b + 5 * nk, b + 6 * nk, b + 7 * nk};
    return s;
}

/* Phase integrals of one knot interval: with f and the hats linear between
 * knots, the integral of f b_s over [t_s, t_s+1] is h (2 f_s + f_s+1) / 6
 * and of f b_s+1 is h (f_s + 2 f_s+1) / 6 (exact). Before the first knot
 * Q is constant, b_0 = 1 and the integral is f_0 t_0. */
static void segment_weights(const gls_invert_work *w, size_t s, double *w0,
                            double *w1)
{
    const double h = w->in->t_s[s + 1] - w->in->t_s[s];
    const double f0 = gls__invert_knot_f0(w, s), f1 = gls__invert_knot_f0(w, s + 1);
    *w0 = h * (2.0 * f0 + f1) / 6.0;
    *w1 = h * (f0 + 2.0 * f1) / 6.0;
}

/* The test: the knots measured (into w->rows, *nrows), the widest gap
 * between them, and the RMS phase error (cycles) and amplitude error
 * (ln ratio). Returns GLS_ENODATA if no knot was measured. */
static gls_status fast_errors(gls_invert_work *w, double *phase_rms,
                              double *amp_rms, size_t *nrows_out,
                              size_t *max_gap_out)
{
    size_t nrows = 0, max_gap = 1;
    double sp = 0.0, sa = 0.0;
    size_t *rows = w->rows;
    for (size_t k = 0; k < w->nk; k++) {
        if (!w->usable[k] || !isfinite(w->lag_s[k]) || !isfinite(w->amp_ratio[k]) ||
            !(w->amp_ratio[k] > 0.0))
            continue;
        if (nrows > 0 && k - rows[nrows - 1] > max_gap)
            max_gap = k - rows[nrows - 1];
        rows[nrows++] = k;
        const double ph = w->lag_s[k] * gls__invert_knot_f0(w, k);
        sp += ph * ph;
        sa += log(w->amp_ratio[k]) * log(w->amp_ratio[k]);
    }
    *nrows_out = nrows;
    *max_gap_out = max_gap;
    if (nrows == 0) {
        *phase_rms = *amp_rms = NAN;
        return GLS_ENODATA;
    }
    *phase_rms = sqrt(sp / (double)nrows);
    *amp_rms = sqrt(sa / (double)nrows);
    return GLS_OK;
}

/* d ln A / d ln q_asym, A the geometric mean of the sides' amplitudes
 * (what the amplitude step matches on two sides), at ln q_asym x:
 * measured by simulating the standard model at Q = 1, Ps 8 and 14 cm H2O
 * (mean peak of the cycles, q_asym 0.8-1.2 in steps of 0.05): -0.17 to
 * -0.23 below 0.94, -0.30 and -0.35 at 1, -0.45 to -0.6 at 1.1-1.2. The
 * q_asym step moves the amplitude by this much (a step of 0.15 by 6 %);
 * the Ps step, not told, took that for a change of Ps and the passes
 * drifted (the q_asym 1.2 glide's 0.08 cycles). */
static double asym_amp_slope(double x)
{
    return x < -0.06 ? -0.21 : fmax(-0.6, -0.3 - 1.5 * x);
}

/* Amplitude: Newton on ln p through the table's d ln H / d ln p, damped
 * (AMP_GAIN), each knot weighted by its own precision, with a prior on
 * the second differences of the new ln Ps (pressure.c); on two sides
 * after the q_asym step, whose change of the amplitude it leaves out.
 * Sets s->dlp. */
static gls_status amplitude_step(gls_invert_work *w, size_t nrows,
                                 const step_work *s)
{
    double *ashift = NULL;
    if (w->two_sided) {
        ashift = s->fshift; /* free until the phase step fills it */
        for (size_t k = 0; k < w->nk; k++) {
            const double mid = log(w->qa[k]) + 0.5 * s->dlqa[k];
            ashift[k] = asym_amp_slope(mid) * s->dlqa[k];
        }
    }
    return gls__invert_ps_step(w, nrows, s->lq, s->lp, ashift, AMP_GAIN, s->dlp);
}

/* The change of ln f0 that knot k's q_asym step makes (0 on one side):
 * the slope at the middle of the step. */
static double asym_fshift(const gls_invert_work *w, const step_work *s, size_t k)
{
    if (!w->two_sided)
        return 0.0;
    const double mid = log(w->qa[k]) + 0.5 * s->dlqa[k];
    return fmax(0.1, ASYM_F_SLOPE0 + ASYM_F_CURV * mid) * s->dlqa[k];
}

/* The phase row between measured knots rows[r - 1] and rows[r]: its
 * knots into idx and coefficients (the phase integrals) into val; returns
 * how many. */
static size_t phase_row(const gls_invert_work *w, size_t r, size_t *idx, double *val)
{
    const size_t j0 = w->rows[r - 1], j1 = w->rows[r];
    size_t m = 0;
    for (size_t i = j0; i <= j1; i++) {
        idx[m] = i;
        val[m++] = 0.0;
    }
    for (size_t s2 = j0; s2 < j1; s2++) {
        double w0, w1;
        segment_weights(w, s2, &w0, &w1);
        val[s2 - j0] += w0;
        val[s2 - j0 + 1] += w1;
    }
    return m;
}

/* The Bayesian (Wahba) variance of the phase step's solution delta, into
 * w->q_var: the residual noise of the phase rows (their residual sum of
 * squares over the residual degrees of freedom, N - tr A) times the
 * diagonal of the inverse normal matrix (band_q's factor, after the
 * solve), plus what the amplitude step's variance adds through
 * d ln F / d ln p (and on two sides the q_asym step's through
 * d ln f / d ln q_asym). */
static void phase_variance(gls_invert_work *w, size_t nrows, const step_work *s)
{
    gls__band_ls *bq = &w->band_q;
    const size_t nk = w->nk;
    if (!w->band_zq || w->band_zq->size2 < bq->p + 1) {
        gsl_matrix_free(w->band_zq); /* a wider band than before: once */
        w->band_zq = gsl_matrix_alloc(nk, bq->p + 1);
        if (!w->band_zq)
            return;
    }
    gsl_matrix_view z = gsl_matrix_view_array(w->band_zq->data, nk, bq->p + 1);
    gls__band_ls_inv_diag(bq, &z.matrix, w->q_var);
    double rss = 0.0, tr = 0.0;
    for (size_t r = 1; r < nrows; r++) {
        const size_t m = phase_row(w, r, w->idx, w->val);
        double fit = 0.0;
        for (size_t a = 0; a < m; a++) {
            fit += w->val[a] * gsl_vector_get(bq->sol, w->idx[a]);
            for (size_t b = 0; b < m; b++) {
                const size_t i = w->idx[a], j = w->idx[b];
                const double zij = i >= j ? gsl_matrix_get(&z.matrix, j, i - j)
                                          : gsl_matrix_get(&z.matrix, i, j - i);
                tr += w->val[a] * w->val[b] * zij;
            }
        }
        const double e = fit - (s->phi[w->rows[r]] - s->phi[w->rows[r - 1]]);
        rss += e * e;
    }
    const double dof = (double)(nrows - 1) - tr;
    const double s2 = dof > 0.5 ? rss / dof : NAN;
    for (size_t k = 0; k < nk; k++) {
        const double vp = isfinite(w->ps_var[k]) ? w->ps_var[k] : 0.0;
        w->q_var[k] = s2 * w->q_var[k] + s->dlnf[k] * s->dlnf[k] * vp;
        if (w->two_sided && isfinite(w->qa_var[k])) {
            /* and the q_asym step's, through d ln f / d ln q_asym = fa:
             * ln Q = ln f - ln F(p) - fa ln q_asym, so the right side's
             * ln Q_R = ln Q + ln q_asym has (1 - fa) of that error, not
             * ln Q's and ln q_asym's added. */
            const double fa = fmax(0.1, ASYM_F_SLOPE0 + ASYM_F_CURV * log(w->qa[k]));
            const double common = w->q_var[k];
            w->q_var[k] = common + fa * fa * w->qa_var[k];
            w->qr_var[k] = common + (1.0 - fa) * (1.0 - fa) * w->qa_var[k];
        }
    }
}

/* Phase: the relative changes delta_i of f0 at the knots must add, by
 * the knot time t_j, the measured phase error (lag x f, cycles); the Q
 * step is delta minus what the amplitude and q_asym steps change f0 by
 * (fshift: d ln F / d ln p and d ln f / d ln q_asym). Fitted on the
 * increments between consecutive measured knots
 * (rows touch only the knots between them); the solution delta is left
 * in w->band_q.sol. */
static gls_status phase_step(gls_invert_work *w, size_t nrows, size_t max_gap,
                             const step_work *s)
{
    const size_t nk = w->nk;
    const double *t = w->in->t_s;
    gls__band_ls *bq = &w->band_q;
    size_t *idx = w->idx;
    double *val = w->val;
    gls_status st = gls__band_ls_begin(bq, max_gap + 4);
    if (st != GLS_OK)
        return st;
    for (size_t k = 0; k < nk; k++) {
        s->span[k] = 0.0;
        s->phi[k] = w->lag_s[k] * gls__invert_knot_f0(w, k);
    }
    s->span[0] += gls__invert_knot_f0(w, 0) * t[0];
    for (size_t s2 = 0; s2 + 1 < nk; s2++) {
        double w0, w1;
        segment_weights(w, s2, &w0, &w1);
        s->span[s2] += w0;
        s->span[s2 + 1] += w1;
    }
    for (size_t r = 1; r < nrows; r++) {
        const size_t m = phase_row(w, r, idx, val);
        gls__band_ls_row(bq, idx, val, m, s->phi[w->rows[r]] - s->phi[w->rows[r - 1]]);
    }
    /* A gap's knots are free (gaps.c): their Q carries the phase of the
     * model's dying and restarting oscillation across the gap. */
    for (size_t k = 0; k < nk; k++) {
        const int free_k = w->usable[k] || w->silent[k];
        idx[0] = k;
        val[0] = (free_k ? TIKHONOV : 1e3) * (s->span[k] > 0 ? s->span[k] : 1.0);
        gls__band_ls_row(bq, idx, val, 1, free_k ? 0.0 : val[0] * s->fshift[k]);
    }
    double span_max = 0.0;
    for (size_t k = 0; k < nk; k++)
        span_max = fmax(span_max, s->span[k]);
    const double mu_q = SMOOTH_Q * (span_max > 0.0 ? span_max : 1.0);
    for (size_t k = 2; k + 2 < nk; k++) {
        if (gls__invert_gap_between(w, k - 3, k + 3))
            continue; /* Q in a gap serves the phase only */
        double y = 0.0;
        for (int d = -2; d <= 2; d++) {
            const size_t i = (size_t)((long)k + d);
            idx[d + 2] = i;
            val[d + 2] = mu_q * D4[d + 2];
            /* Penalise the fourth difference of the new ln Q = lq + dq,
             * where dq = delta - fshift. */
            y -= mu_q * D4[d + 2] * (s->lq[i] - s->fshift[i]);
        }
        gls__band_ls_row(bq, idx, val, 5, y);
    }
    return gls__band_ls_solve(bq) != 0 ? GLS_ENOCONV : GLS_OK;
}

/* The common start phase: the mean of the measured phase minus the knots'
 * part of the phase step. */
static void start_phase_step(gls_invert_work *w, size_t nrows, const step_work *s)
{
    const double *t = w->in->t_s;
    const gsl_vector *sol = w->band_q.sol;
    double cum = 0.0, sum_c = 0.0;
    size_t r = 0;
    for (size_t j = 0; j < w->nk && r < nrows; j++) {
        if (j == 0)
            cum = gls__invert_knot_f0(w, 0) * t[0] * gsl_vector_get(sol, 0);
        else {
            double w0, w1;
            segment_weights(w, j - 1, &w0, &w1);
            cum += w0 * gsl_vector_get(sol, j - 1) + w1 * gsl_vector_get(sol, j);
        }
        if (w->rows[r] == j) {
            sum_c += s->phi[j] - cum;
            r++;
        }
    }
    w->start_shift_s += w->gain * sum_c / (double)nrows / gls__invert_knot_f0(w, 0);
}

/* How much correlated errors of neighbouring knots widen the variance of
 * a smoothed per-knot value at knot k. A knot's lag window spans L =
 * 2 max(1.25 periods, half the knot spacing h) (measure.c), so knots j
 * apart share a fraction max(0, 1 - j h / L) of their samples and white
 * camera noise correlates their errors by about that much; a local
 * average over many knots then has 1 + 2 sum_j (1 - j h / L) = L / h
 * times the variance that independent errors give. The residuals cannot
 * show it (the smoother follows the shared part). The sides' relative
 * phase is shared further, over at least ASYM_CORR_S: the model's sides
 * settle into their phase relation over several cycles (with the window
 * alone the 95 % intervals of q_asym held the truth over 50 noisy glides
 * at 96 % of the frames at 136 Hz but 80 % at 270 Hz, 90 % in all; with
 * 15 ms 93 %). */
#define ASYM_CORR_S 0.015
static double overlap_factor(const gls_invert_work *w, size_t k)
{
    const double *t = w->in->t_s;
    if (w->nk < 2)
        return 1.0;
    const double h = k + 1 < w->nk ? t[k + 1] - t[k] : t[k] - t[k - 1];
    const double len =
        fmax(2.0 * fmax(1.25 / gls__invert_knot_f0(w, k), 0.5 * h), ASYM_CORR_S);
    return fmax(1.0, len / h);
}

/* Two sides: Newton on ln q_asym from the right side's phase error
 * relative to the left's (cycles; positive: the model's right side must
 * lead more), with a prior on the second differences of the new
 * ln q_asym (pressure.c's smoothing solve at weight ASYM_SMOOTH, unit
 * weights). Sets s->dlqa (zero on one side) and the Bayesian variance of
 * ln q_asym, w->qa_var (times overlap_factor: with the weak prior the
 * smoother follows the knots' shared noise, and the residuals alone gave
 * 95 % intervals that held the truth at 70 % of the frames of 50 noisy
 * glides). */
static gls_status asym_step(gls_invert_work *w, size_t nrows, const step_work *s)
{
    const size_t nk = w->nk;
    for (size_t k = 0; k < nk; k++)
        s->dlqa[k] = 0.0;
    if (!w->two_sided)
        return GLS_OK;
    /* The amplitude step's work, free until it runs. */
    double *y = w->ps_work, *sig = w->ps_work + nk, *cur = w->ps_work + 2 * nk;
    double *diag = w->ps_work + 3 * nk;
    for (size_t k = 0; k < nk; k++) {
        cur[k] = log(w->qa[k]);
        y[k] = 0.0;
        sig[k] = INFINITY;
        if (!isfinite(w->lag_r[k]) || !isfinite(w->lag_s[k]))
            continue;
        const double dphi = (w->lag_r[k] - w->lag_s[k]) * gls__invert_knot_f0(w, k);
        const double sens = w->o->observable == GLS_OBSERVABLE_GAP ? ASYM_PHASE_SENS_GAP
                                                                    : ASYM_PHASE_SENS;
        y[k] = fmax(-ASYM_MAX_STEP, fmin(ASYM_MAX_STEP, dphi / sens));
        sig[k] = 1.0;
    }
    gls__smooth_fit fit;
    if (isnan(gls__invert_smooth_solve(w, nrows, y, sig, cur, ASYM_SMOOTH, diag, &fit)))
        return GLS_ENOCONV;
    for (size_t k = 0; k < nk; k++) {
        s->dlqa[k] =
            fmax(-ASYM_MAX_STEP, fmin(ASYM_MAX_STEP, gsl_vector_get(w->band_p.sol, k)));
        w->qa_var[k] = overlap_factor(w, k) * fit.s2 * diag[k];
    }
    return GLS_OK;
}

/* Applies the steps (times the gain) to Q and Ps within the reach;
 * returns the RMS relative steps of Q and p. */
static void apply_step(gls_invert_work *w, const step_work *s, double *step_q,
                       double *step_p)
{
    const gsl_vector *sol = w->band_q.sol;
    double sq = 0.0, spp = 0.0;
    size_t nu = 0;
    for (size_t k = 0; k < w->nk; k++) {
        if (w->silent[k]) /* Q only (gaps.c) */
            w->q[k] = fmin(fmax(w->q[k] * exp(fmax(-0.2, fmin(0.2, w->gain *
                                    gsl_vector_get(sol, k)))), w->o->q_min), w->o->q_max);
        if (!w->usable[k])
            continue;
        double dq = w->gain * (gsl_vector_get(sol, k) - s->fshift[k]);
        dq = fmax(-0.2, fmin(0.2, dq));
        s->dlp[k] *= w->gain;
        sq += dq * dq;
        spp += s->dlp[k] * s->dlp[k];
        nu++;
        if (w->two_sided) {
            const double da = w->gain * s->dlqa[k];
            sq += da * da;
            w->qa[k] = fmin(fmax(w->qa[k] * exp(da), 0.5), 2.0);
        }
        const double q_new = w->q[k] * exp(dq);
        const double p_new = exp(s->lp[k] + s->dlp[k]);
        w->q[k] = fmin(fmax(q_new, w->o->q_min), w->o->q_max);
        w->ps[k] = w->q[k] * fmin(fmax(p_new, gls_similarity_p_min_pa(w->sim)),
                                  gls_similarity_p_max_pa(w->sim));
    }
    gls__invert_fill_unusable(w);
    *step_q = nu ? sqrt(sq / (double)nu) : 0.0;
    *step_p = nu ? sqrt(spp / (double)nu) : 0.0;
}

/* One refinement step from the lags and amplitude ratios: returns the RMS
 * phase and amplitude errors measured before it, changes Q, Ps and the
 * start phase, and returns the RMS relative steps. */
static gls_status fast_iterate(gls_invert_work *w, double *phase_rms,
                               double *amp_rms, double *step_q, double *step_p)
{
    size_t nrows = 0, max_gap = 1;
    gls_status st = fast_errors(w, phase_rms, amp_rms, &nrows, &max_gap);
    if (st != GLS_OK)
        return st;
    const step_work s = step_work_of(w);
    for (size_t k = 0; k < w->nk; k++) {
        s.lq[k] = log(w->q[k]);
        s.lp[k] = log(w->ps[k] / w->q[k]);
        const double p = exp(s.lp[k]);
        const double f1 = gls_similarity_f0_hz(w->sim, p * 1.01);
        const double f2 = gls_similarity_f0_hz(w->sim, p / 1.01);
        s.dlnf[k] = (log(f1) - log(f2)) / (2.0 * log(1.01));
    }
    st = asym_step(w, nrows, &s);
    if (st == GLS_OK)
        st = amplitude_step(w, nrows, &s);
    if (st != GLS_OK)
        return st;
    for (size_t k = 0; k < w->nk; k++) {
        s.fshift[k] = s.dlnf[k] * s.dlp[k];
        s.fshift[k] += asym_fshift(w, &s, k);
    }
    st = phase_step(w, nrows, max_gap, &s);
    if (st != GLS_OK)
        return st;
    phase_variance(w, nrows, &s);
    start_phase_step(w, nrows, &s);
    apply_step(w, &s, step_q, step_p);
    return GLS_OK;
}

/* Simulates the current parameters and measures them: the model's
 * analysis, the lags, and the amplitude ratios the fit matches. Keeps the
 * best parameters seen in w->best (by correlation, in *best_r). */
static gls_status fast_measure(gls_invert_work *w, double *best_r,
                               double *best_shift, gls_diag *diag)
{
    const size_t nk = w->nk;
    /* (The analyzer's f0 and envelope of the model, w->f0_mod, w->env_mod,
     * are not needed by the passes: gls_invert measures the final model.) */
    gls_status st = gls__invert_simulate(w, diag);
    if (st != GLS_OK)
        return st;
    /* Keep the best parameters seen: a recording the model cannot
     * fit closely (a real waveform) may leave the passes circling. */
    double r = gls__invert_correlation(w);
    if (w->two_sided)
        r = 0.5 * (r + gls__invert_correlation_right(w));
    if (r > *best_r) {
        *best_r = r;
        memcpy(w->best, w->q, nk * sizeof *w->best);
        memcpy(w->best + nk, w->ps, nk * sizeof *w->best);
        memcpy(w->best + 2 * nk, w->qa, nk * sizeof *w->best);
        *best_shift = w->start_shift_s;
        w->rest.best_a0_m2 = w->rest.a0_m2;
    }
    gls__invert_measure_lags(w);
    if (w->two_sided)
        gls__invert_measure_lags_right(w);
    /* The amplitudes the fit matches: the window envelope's ratio, which
     * pressure.c tries first (until it has chosen the cycles), and at the
     * cycles' resolution the recording over the model where the model is
     * open (gls__invert_open_ratio). Both sides: Ps answers both
     * amplitudes, so each ratio is the geometric mean of the sides'
     * (q_asym moves them apart, Ps together). The lag window's regression
     * keeps giving each knot's precision (its standard error). */
    if (w->ps_resolution != GLS_PS_RESOLUTION_CYCLES) {
        st = gls__invert_analyze_model(w);
        if (st == GLS_OK && w->two_sided)
            st = gls__invert_analyze(w, w->x_model_r, w->f0_win_r, w->env_mod_r);
        for (size_t k = 0; k < nk; k++) {
            w->amp_ratio_w[k] = w->env_exp[k] / w->env_mod[k];
            if (w->two_sided)
                w->amp_ratio_w[k] =
                    sqrt(w->amp_ratio_w[k] * (w->env_exp_r[k] / w->env_mod_r[k]));
        }
    }
    if (st != GLS_OK)
        return st;
    for (size_t k = 0; k < nk; k++) {
        double ratio = gls__invert_open_ratio(w, k, 0);
        if (w->two_sided) {
            ratio = sqrt(ratio * gls__invert_open_ratio(w, k, 1));
            if (!isfinite(w->amp_r[k]))
                ratio = NAN;
            else if (isfinite(w->amp_se[k]) && isfinite(w->amp_se_r[k]))
                w->amp_se[k] = 0.5 * hypot(w->amp_se[k], w->amp_se_r[k]);
        }
        w->amp_ratio[k] = isfinite(w->amp_ratio[k]) && isfinite(ratio) && ratio > 0.0
                              ? ratio
                              : NAN;
    }
    return GLS_OK;
}

static gls_status fast_run(gls_invert_work *w, gls_invert_result *res,
                           gls_diag *diag)
{
    const gls_invert_fast_options *fo = &w->o->fast;
    double phase_rms = NAN, amp_rms = NAN, step_q = 0.0, step_p = 0.0;
    double prev_phase = INFINITY, best_r = -INFINITY, best_shift = 0.0;
    gls_status st = GLS_OK;
    const size_t nk = w->nk;
    res->converged = 0;
    w->gain = 1.0;
    /* Ps's resolution: chosen in the passes (pressure.c) unless forced. */
    w->ps_resolution =
        w->o->ps_resolution == GLS_PS_RESOLUTION_CYCLES ? GLS_PS_RESOLUTION_CYCLES : 0;
    w->ps_steps = 0;
    unsigned simulated = 0;
    double step_a0 = 0.0;
    int at_limit = 0;
    /* Both sides: the right recording's window envelope (the left's is
     * the start's analysis). */
    if (w->two_sided && w->ps_resolution != GLS_PS_RESOLUTION_CYCLES) {
        st = gls__invert_analyze(w, w->in->x_right_m, w->f0_win_r, w->env_exp_r);
        if (st != GLS_OK)
            return st;
    }
    for (unsigned pass = 0; pass < fo->max_passes; pass++) {
        st = fast_measure(w, &best_r, &best_shift, diag);
        simulated++;
        size_t nrows = 0, max_gap = 1;
        if (st == GLS_OK)
            st = fast_errors(w, &phase_rms, &amp_rms, &nrows, &max_gap);
        /* The rest opening's start (out of the standard's reach) may leave
         * a model that does not align at all: start again without it. */
        if ((st == GLS_ENODATA || st == GLS_EDIVERGE) && simulated == 1 &&
            gls__rest_abandon(w) == GLS_OK) {
            simulated = 0;
            continue;
        }
        at_limit = st == GLS_OK && pass + 1 == fo->max_passes;
        if (st != GLS_OK || at_limit)
            break;
        /* Halve the step when the phase error grew: damping for fits that
         * overshoot. Once the cycles' Ps step has replaced the window's
         * (or was forced), only beyond the phase tolerance: there the phase
         * error's growth within it is the cycles' noise, and halving on it
         * left a 5 Hz tremor at an eighth of the step, 3 % off. */
        if (pass > 0 && phase_rms > 1.05 * prev_phase && w->gain > 0.13 &&
            (w->ps_resolution != GLS_PS_RESOLUTION_CYCLES ||
             phase_rms > fo->phase_tol_cycles))
            w->gain *= 0.5;
        prev_phase = phase_rms;
        st = fast_iterate(w, &phase_rms, &amp_rms, &step_q, &step_p);
        /* The cycles' step took over: a new iteration, damped afresh. */
        if (w->ps_switched) {
            w->ps_switched = 0;
            w->gain = 1.0;
            prev_phase = INFINITY;
        }
        step_a0 = 0.0;
        if (st == GLS_OK)
            st = gls__rest_step(w, w->gain, &step_a0);
        if (st != GLS_OK)
            break;
        gls__invert_progress(w, (double)(pass + 1) / (double)fo->max_passes);
        /* Converged when the step no longer moves the parameters (after
         * the first two passes; at once if the phase is already matched):
         * the residuals themselves cannot reach zero on a noisy recording,
         * nor on a real one whose waveform the model does not share. The
         * residual is reported as the fit's quality (correlation, RMS
         * phase error). */
        if (step_q < STEP_TOL_Q && step_p < fo->amp_tol &&
            gls__rest_converged(w, step_a0) &&
            (phase_rms < fo->phase_tol_cycles || pass >= 2)) {
            res->converged = 1;
            break;
        }
    }
    /* A pass that lost the recording (no knot aligned, or the model blew
     * up: a step too far, the rest opening near its pressed limit) ends
     * the passes; the best parameters before it are reported. */
    if ((st == GLS_ENODATA || st == GLS_EDIVERGE) && best_r > -INFINITY && simulated > 1)
        st = GLS_OK;
    /* The pass limit reached with the parameters no longer moving: the
     * method's test holds as far as the recording lets it (the best
     * parameters are still the ones reported, as below). */
    const int settled = at_limit && !res->converged && simulated >= 3 &&
                        step_q < SETTLED_STEP && step_p < SETTLED_STEP &&
                        gls__rest_converged(w, step_a0);
    if (st == GLS_OK && !res->converged && best_r > -INFINITY) {
        memcpy(w->q, w->best, nk * sizeof *w->best);
        memcpy(w->ps, w->best + nk, nk * sizeof *w->best);
        memcpy(w->qa, w->best + 2 * nk, nk * sizeof *w->best);
        w->start_shift_s = best_shift;
        st = gls__rest_restore(w, w->rest.best_a0_m2);
    }
    if (settled && st == GLS_OK)
        res->converged = 1;
    /* Stopped before the PS_DECIDE_STEPS-th step, or the window forced:
     * the window's. */
    res->ps_resolution = w->ps_resolution ? w->ps_resolution : GLS_PS_RESOLUTION_WINDOW;
    res->iterations = simulated; /* refinement passes, one simulation each */
    res->phase_rms_cycles = phase_rms;
    if (st == GLS_ENODATA)
        gls_diag_set(diag, "the model and the recording could not be aligned "
                     "at any frame");
    return st;
}

static const gls_invert_method_type fast_type = {
    "fast",
    "similarity-law start, then a few least-squares passes on phase and "
    "amplitude (the default)",
    "passes",
    NULL, /* the analysis hop as given */
    fast_default_options,
    fast_options_ok,
    fast_run,
    NULL, /* every measured frame counts as fitted */
};

const gls_invert_method_type *const gls_invert_method_fast = &fast_type;
