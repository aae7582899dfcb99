/* Ps(t) at the resolution of the glottal cycles (see
 * invert_impl.h and docs/inversion.md, "The amplitude step"): the fast
 * method's amplitude step on the cycles' own envelope, a prior on the
 * second differences of ln Ps whose weight generalised cross-validation
 * chooses from the data of each pass, and the Bayesian (Wahba) variance of
 * the result that the 95 % intervals come from. One side or both alike
 * (fast.c gives both sides' geometric-mean ratio and the q_asym step's
 * share of the amplitude change). */
#include <math.h>

#include "inversion/invert_impl.h"

/* The prior's weights tried (mu: the weight of one second difference of
 * ln Ps against one knot's amplitude of unit standard error), log-spaced
 * over what separates following a cycle-to-cycle change (0.3) from a
 * straight line through a 0.3 s recording (3e4). */
#define GCV_MU_MIN 0.3
#define GCV_MU_MAX 3e4
#define GCV_STEPS 11
/* The modified GCV score N RSS / (N - gamma tr A)^2 with gamma = 1.4 (Kim
 * & Gu 2004; Cummins, Filloon & Nychka 2001): plain GCV (gamma 1)
 * undersmooths when neighbouring knots share cycles, as here (their
 * amplitudes' errors are correlated): on the verify glides Ps's median
 * error was 0.26 % (fig3) and 2.0 % (coarse) with gamma 1, 0.18 % and
 * 1.1 % with 1.4; 2 and 3 lose the 10 Hz tremor's swing. */
#define GCV_GAMMA 1.4

void gls__invert_prior_rows(gls_invert_work *w, gls__band_ls *bl, const double *cur,
                            double mu)
{
    size_t *idx = w->idx;
    double *val = w->val;
    for (size_t k = 0; k < w->nk; k++) {
        idx[0] = k;
        val[0] = w->usable[k] ? 1e-3 : 1e4; /* unfit knots keep their value */
        gls__band_ls_row(bl, idx, val, 1, 0.0);
    }
    for (size_t k = 1; k + 1 < w->nk; k++) {
        /* Not across a phonation gap: Ps falls there on purpose. */
        if (w->silent[k - 1] || w->silent[k] || w->silent[k + 1])
            continue;
        idx[0] = k - 1, idx[1] = k, idx[2] = k + 1;
        val[0] = mu, val[1] = -2.0 * mu, val[2] = mu;
        gls__band_ls_row(bl, idx, val, 3, -mu * (cur[k - 1] - 2.0 * cur[k] + cur[k + 1]));
    }
}

double gls__invert_smooth_solve(gls_invert_work *w, size_t nrows, const double *y,
                                const double *sig, const double *cur, double mu,
                                double *diag, gls__smooth_fit *fit)
{
    gls__band_ls *bl = &w->band_p;
    if (gls__band_ls_begin(bl, 2) != GLS_OK)
        return NAN;
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        if (!isfinite(sig[k]))
            continue;
        w->idx[0] = k;
        w->val[0] = 1.0 / sig[k];
        gls__band_ls_row(bl, w->idx, w->val, 1, y[k] / sig[k]);
    }
    gls__invert_prior_rows(w, bl, cur, mu);
    if (gls__band_ls_solve(bl) != 0)
        return NAN;
    gls__band_ls_inv_diag(bl, w->band_z, diag);
    double s = 0.0, tr = 0.0;
    size_t used = 0;
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        if (!isfinite(sig[k]))
            continue;
        const double e = (gsl_vector_get(bl->sol, k) - y[k]) / sig[k];
        s += e * e;
        tr += diag[k] / (sig[k] * sig[k]);
        used++;
    }
    fit->rss = s;
    fit->trace = tr;
    fit->rows = used;
    /* Wahba's Bayesian variance is this times the inverse's diagonal: the
     * residual noise, rss over the residual degrees of freedom. */
    fit->s2 = (double)used - tr > 0.5 ? s / ((double)used - tr) : 1.0;
    const double dof = (double)used - GCV_GAMMA * tr;
    return dof > 0.5 ? (double)used * s / (dof * dof) : INFINITY;
}

/* gls__invert_smooth_solve at the prior weight that the modified GCV
 * score picks from the grid, solved once more there (*mu_out). Returns
 * GLS_OK or GLS_ENOCONV (singular). */
static gls_status gcv_solve(gls_invert_work *w, size_t nrows, const double *y,
                            const double *sig, const double *cur, double *diag,
                            gls__smooth_fit *fit, double *mu_out)
{
    /* GCV over the grid, then the best weight solved once more. */
    double best = INFINITY, best_mu = GCV_MU_MAX;
    for (int i = 0; i < GCV_STEPS; i++) {
        const double mu =
            GCV_MU_MIN * pow(GCV_MU_MAX / GCV_MU_MIN, (double)i / (GCV_STEPS - 1));
        const double g = gls__invert_smooth_solve(w, nrows, y, sig, cur, mu, diag, fit);
        if (g < best) {
            best = g;
            best_mu = mu;
        }
    }
    /* Too few knots for any weight to leave residual degrees of freedom
     * (a clip of a few cycles): the smoothest. NaN: singular. */
    if (isnan(gls__invert_smooth_solve(w, nrows, y, sig, cur, best_mu, diag, fit)))
        return GLS_ENOCONV;
    *mu_out = best_mu;
    return GLS_OK;
}

/* d ln H / d ln p at ln p = lp (at least 0.05: the amplitude step's
 * sensitivity). */
static double amp_sens(const gls_invert_work *w, double lp)
{
    const double sens = gls_similarity_dlnh_dlnp(w->sim, exp(lp));
    return sens > 0.05 ? sens : 0.05;
}

/* How many knots share the camera's noise at knot k: a knot's lag window
 * spans L = 2 max(1.25 periods, half the knot spacing h) (measure.c), so
 * its amplitude's error correlates with the knots within L; L / h. */
static double shared_knots(const gls_invert_work *w, size_t k)
{
    const double *t = w->in->t_s;
    if (w->nk < 2)
        return 1.0;
    const double h = k + 1 < w->nk ? t[k + 1] - t[k] : t[k] - t[k - 1];
    return fmax(1.0, 2.0 * fmax(1.25 / gls__invert_knot_f0(w, k), 0.5 * h) / h);
}

/* The window's step (the fast method's earlier step): Newton on
 * ln p from the window envelope's ratios w->amp_ratio_w (the cycles'
 * where it has none), the target damped by gain, with the fixed prior
 * WINDOW_MU on the second differences of the new ln p = lp + step. Its
 * step into ws->sol and the inverse's diagonal into ws->diag; *fit. */
#define WINDOW_MU 1000.0
typedef struct {
    double *y, *cur, *sol, *diag, *sig;
} window_work;

static gls_status window_solve(gls_invert_work *w, size_t nrows, const double *lp,
                               const double *ashift, const double *y_cyc,
                               const double *sig, double gain, const window_work *ws,
                               gls__smooth_fit *fit)
{
    for (size_t k = 0; k < w->nk; k++) {
        ws->cur[k] = lp[k];
        ws->y[k] = 0.0;
    }
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        const double a = w->amp_ratio_w[k];
        const double other = ashift ? ashift[k] : 0.0; /* two sides: q_asym's */
        ws->y[k] = isfinite(a) && a > 0.0
                       ? fmax(-0.3, fmin(0.3, (gain * log(a) - other) / amp_sens(w, lp[k])))
                       : gain * y_cyc[k];
    }
    if (isnan(gls__invert_smooth_solve(w, nrows, ws->y, sig, ws->cur, WINDOW_MU,
                                       ws->diag, fit)))
        return GLS_ENOCONV;
    for (size_t k = 0; k < w->nk; k++)
        ws->sol[k] = gsl_vector_get(w->band_p.sol, k);
    return GLS_OK;
}

/* Leave-one-block-out cross-validation of the cycles' smoothing at weight
 * mu on the cycles' data (y, sig) against the window's step (sol_w, its
 * target scaled by gain), on the same held-out knots. Blocks are longer
 * than the knots that share noise (shared_knots), so a smoothing that
 * follows the noise cannot predict the block from its neighbours. Into
 * *cv and *cv_w the summed squared standardised prediction errors, into
 * *se the standard error of their difference (from the blocks' spread).
 * sig_work and diag_work: nk each; overwrites w->band_p. */
static gls_status block_cv(gls_invert_work *w, size_t nrows, const double *y,
                           const double *sig, const double *cur, double mu,
                           const double *sol_w, double gain, double *sig_work,
                           double *diag_work, double *cv, double *cv_w, double *se)
{
    const size_t nk = w->nk;
    size_t blk = 1;
    for (size_t r = 0; r < nrows; r++)
        blk = (size_t)fmax((double)blk, ceil(shared_knots(w, w->rows[r])) + 1.0);
    double s = 0.0, s2 = 0.0;
    size_t nb = 0;
    *cv = *cv_w = 0.0;
    for (size_t b0 = 0; b0 < nrows; b0 += blk) {
        const size_t b1 = b0 + blk < nrows ? b0 + blk : nrows;
        for (size_t k = 0; k < nk; k++)
            sig_work[k] = sig[k];
        for (size_t r = b0; r < b1; r++)
            sig_work[w->rows[r]] = INFINITY; /* held out */
        gls__smooth_fit f;
        if (isnan(gls__invert_smooth_solve(w, nrows, y, sig_work, cur, mu, diag_work, &f)))
            return GLS_ENOCONV;
        double d = 0.0;
        for (size_t r = b0; r < b1; r++) {
            const size_t k = w->rows[r];
            const double e = (gsl_vector_get(w->band_p.sol, k) - y[k]) / sig[k];
            const double ew = (sol_w[k] / gain - y[k]) / sig[k];
            *cv += e * e;
            *cv_w += ew * ew;
            d += e * e - ew * ew;
        }
        s += d;
        s2 += d * d;
        nb++;
    }
    const double mean = nb ? s / (double)nb : 0.0;
    *se = nb > 1 ? sqrt(fmax(0.0, s2 - (double)nb * mean * mean) / (double)(nb - 1) *
                        (double)nb)
                 : INFINITY;
    return GLS_OK;
}

/* Window or cycles (docs/inversion.md, "Window or cycles"). The window's
 * step is the null hypothesis: Ps / Q changes no faster than the 150 ms
 * window envelope and the strong prior on ln p let it (verify's glides:
 * three to four times less camera noise per knot than a knot's own
 * cycles). It is taken for the first PS_DECIDE_STEPS - 1 steps; at the
 * PS_DECIDE_STEPS-th, from a state the cycles' noise has not shaped, the
 * cycles' smoothing replaces it for the rest of the fit if it predicts
 * the cycles' amplitudes of held-out blocks better by more than one
 * standard error (the one-standard-error rule of cross-validation:
 * Hastie, Tibshirani & Friedman 2009, section 7.10). */
#define PS_DECIDE_STEPS 3

/* The window's step and its variance replace the cycles' in dlp and
 * w->ps_var, or (its test) the cycles' stay for the rest of the fit. */
static gls_status window_or_cycles(gls_invert_work *w, size_t nrows, const double *lp,
                                   const double *ashift, const double *y,
                                   const double *sig, const double *cur, double mu,
                                   double gain, double *diag_work, double *dlp)
{
    const size_t nk = w->nk;
    double *b = w->ps_work_w;
    const window_work ws = {b, b + nk, b + 2 * nk, b + 3 * nk, b + 4 * nk};
    gls__smooth_fit fw;
    gls_status st = window_solve(w, nrows, lp, ashift, y, sig, gain, &ws, &fw);
    if (st != GLS_OK)
        return st;
    double rss = 0.0; /* the window's misfit of the cycles' amplitudes */
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        const double e = (ws.sol[k] / gain - y[k]) / sig[k];
        rss += e * e;
    }
    if (++w->ps_steps >= PS_DECIDE_STEPS && w->o->ps_resolution == GLS_PS_RESOLUTION_AUTO) {
        double cv = 0.0, cv_w = 0.0, se = 0.0;
        st = block_cv(w, nrows, y, sig, cur, mu, ws.sol, gain, ws.sig, diag_work, &cv,
                      &cv_w, &se);
        if (st != GLS_OK)
            return st;
        w->ps_resolution =
            cv + se < cv_w ? GLS_PS_RESOLUTION_CYCLES : GLS_PS_RESOLUTION_WINDOW;
        if (w->ps_resolution == GLS_PS_RESOLUTION_CYCLES) {
            w->ps_switched = 1;
            return GLS_OK; /* dlp and ps_var stay the cycles' */
        }
    }
    /* Its variance: Wahba's, with the residual noise of the cycles'
     * amplitudes about it and their errors shared by shared_knots
     * neighbours (the window's own residuals cannot show its noise: the
     * window's errors are shared over 150 ms, which the smoothing
     * follows). Over 50 noisy Fig. 3 glides the 95 % intervals held the
     * truth at 92 % of the frames; without the sharing 77 %. */
    const double s2 = (double)fw.rows - fw.trace > 0.5 ? rss / ((double)fw.rows - fw.trace)
                                                       : 1.0;
    for (size_t k = 0; k < nk; k++) {
        w->ps_var[k] = shared_knots(w, k) * s2 * ws.diag[k];
        dlp[k] = fmax(-0.3, fmin(0.3, ws.sol[k]));
    }
    return GLS_OK;
}

gls_status gls__invert_ps_step(gls_invert_work *w, size_t nrows, const double *lq,
                               const double *lp, const double *ashift, double gain,
                               double *dlp)
{
    const size_t nk = w->nk;
    double *y = w->ps_work, *sig = w->ps_work + nk, *cur = w->ps_work + 2 * nk;
    double *diag = w->ps_work + 3 * nk;
    for (size_t k = 0; k < nk; k++) {
        cur[k] = lq[k] + lp[k]; /* ln Ps: its prior, not ln p's (vibrato) */
        y[k] = 0.0;
        sig[k] = 1.0;
    }
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        const double sens = amp_sens(w, lp[k]);
        sig[k] = fmax(isfinite(w->amp_se[k]) ? w->amp_se[k] / sens : 1.0, 1e-3);
        const double other = ashift ? ashift[k] / gain : 0.0;
        y[k] = fmax(-0.5, fmin(0.5, (log(w->amp_ratio[k]) - other) / sens));
    }
    gls__smooth_fit fit;
    double mu = 0.0;
    if (gcv_solve(w, nrows, y, sig, cur, diag, &fit, &mu) != GLS_OK)
        return GLS_ENOCONV;
    w->ps_mu = mu;
    /* Wahba's Bayesian variance of the smoothed ln Ps. */
    for (size_t k = 0; k < nk; k++) {
        w->ps_var[k] = fit.s2 * diag[k];
        dlp[k] = fmax(-0.3, fmin(0.3, gain * gsl_vector_get(w->band_p.sol, k)));
    }
    if (w->ps_resolution == GLS_PS_RESOLUTION_CYCLES)
        return GLS_OK;
    /* (diag is free: ps_var has it.) */
    return window_or_cycles(w, nrows, lp, ashift, y, sig, cur, mu, gain, diag, dlp);
}
