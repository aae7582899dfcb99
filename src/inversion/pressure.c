/* Ps(t) at the resolution of the glottal cycles (issue 12; see
 * invert_impl.h and docs/inversion.md, "The amplitude step"): the fast
 * method's amplitude step on the cycles' own envelope, a prior on the
 * second differences of ln Ps whose weight generalised cross-validation
 * chooses from the data of each pass, and the Bayesian (Wahba) variance of
 * the result that the 95 % intervals come from. */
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

/* One solve at prior weight mu: the rows y (targets), sig (their standard
 * errors) at the knots w->rows, the prior on the second differences of
 * cur + step. Leaves the step in bl->sol; returns the GCV score and sets
 * *rss (weighted residual sum of squares) and *trace (of the influence
 * matrix); NaN if the system is singular. */
static double solve_at(gls_invert_work *w, gls__band_ls *bl, size_t nrows,
                       const double *y, const double *sig, const double *cur,
                       double mu, double *diag, double *rss, double *trace)
{
    if (gls__band_ls_begin(bl, 2) != GLS_OK)
        return NAN;
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        w->idx[0] = k;
        w->val[0] = 1.0 / sig[k];
        gls__band_ls_row(bl, w->idx, w->val, 1, y[k] / sig[k]);
    }
    gls__invert_prior_rows(w, bl, cur, mu);
    if (gls__band_ls_solve(bl) != 0)
        return NAN;
    gls__band_ls_inv_diag(bl, w->band_z, diag);
    double s = 0.0, tr = 0.0;
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        const double e = (gsl_vector_get(bl->sol, k) - y[k]) / sig[k];
        s += e * e;
        tr += diag[k] / (sig[k] * sig[k]);
    }
    *rss = s;
    *trace = tr;
    const double dof = (double)nrows - GCV_GAMMA * tr;
    return dof > 0.5 ? (double)nrows * s / (dof * dof) : INFINITY;
}

/* Both sides (docs/inversion.md, "Both sides"): the step as it was before
 * issue 12, on the analyzers' 50 ms envelopes with a fixed prior on the
 * second differences of ln p (about 0.001 per knot): with the cycles'
 * envelope and GCV the q_asym 1.2 glide kept a phase drift of 0.08
 * cycles (correlation 0.91), so the two-sided fit keeps this until that
 * is understood. */
#define TWO_SIDED_P_TAU 0.001

static gls_status ps_step_fixed(gls_invert_work *w, size_t nrows, const double *lp,
                                double gain, double *dlp)
{
    gls__band_ls *bl = &w->band_p;
    if (gls__band_ls_begin(bl, 2) != GLS_OK)
        return GLS_ENOMEM;
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        double sens = gls_similarity_dlnh_dlnp(w->sim, exp(lp[k]));
        if (!(sens > 0.05))
            sens = 0.05;
        const double sigma = fmax(isfinite(w->amp_se[k]) ? w->amp_se[k] / sens : 1.0,
                                  1e-3);
        const double target = fmax(-0.3, fmin(0.3, gain * log(w->amp_ratio[k]) / sens));
        w->idx[0] = k;
        w->val[0] = 1.0 / sigma;
        gls__band_ls_row(bl, w->idx, w->val, 1, target / sigma);
    }
    gls__invert_prior_rows(w, bl, lp, 1.0 / TWO_SIDED_P_TAU);
    if (gls__band_ls_solve(bl) != 0)
        return GLS_ENOCONV;
    for (size_t k = 0; k < w->nk; k++)
        dlp[k] = fmax(-0.3, fmin(0.3, gsl_vector_get(bl->sol, k)));
    return GLS_OK;
}

gls_status gls__invert_ps_step(gls_invert_work *w, size_t nrows, const double *lq,
                               const double *lp, double gain, double *dlp)
{

    const size_t nk = w->nk;
    gls__band_ls *bl = &w->band_p;
    double *y = w->ps_work, *sig = w->ps_work + nk, *cur = w->ps_work + 2 * nk;
    double *diag = w->ps_work + 3 * nk;
    double rss_f = 0.0, tr_f = 0.0;
    for (size_t k = 0; k < nk; k++) {
        cur[k] = lq[k] + lp[k]; /* ln Ps: its prior, not ln p's (vibrato) */
        y[k] = 0.0;
        sig[k] = 1.0;
    }
    for (size_t r = 0; r < nrows; r++) {
        const size_t k = w->rows[r];
        double sens = gls_similarity_dlnh_dlnp(w->sim, exp(lp[k]));
        if (!(sens > 0.05))
            sens = 0.05;
        sig[k] = fmax(isfinite(w->amp_se[k]) ? w->amp_se[k] / sens : 1.0, 1e-3);
        y[k] = fmax(-0.5, fmin(0.5, log(w->amp_ratio[k]) / sens));
    }
    if (w->two_sided) {
        /* The step as before; its variance from the same system at its
         * fixed weight, on ln Ps. */
        const gls_status st = ps_step_fixed(w, nrows, lp, gain, dlp);
        if (st != GLS_OK)
            return st;
        const double mu = 1.0 / TWO_SIDED_P_TAU;
        if (isfinite(solve_at(w, bl, nrows, y, sig, cur, mu, diag, &rss_f, &tr_f))) {
            const double dof = (double)nrows - tr_f;
            for (size_t k = 0; k < nk; k++)
                w->ps_var[k] = (dof > 0.5 ? rss_f / dof : 1.0) * diag[k];
        }
        return GLS_OK;
    }
    /* GCV over the grid, then the best weight solved once more. */
    double best = INFINITY, best_mu = GCV_MU_MAX, rss = 0.0, tr = 0.0;
    for (int i = 0; i < GCV_STEPS; i++) {
        const double mu =
            GCV_MU_MIN * pow(GCV_MU_MAX / GCV_MU_MIN, (double)i / (GCV_STEPS - 1));
        const double g = solve_at(w, bl, nrows, y, sig, cur, mu, diag, &rss, &tr);
        if (g < best) {
            best = g;
            best_mu = mu;
        }
    }
    /* Too few knots for any weight to leave residual degrees of freedom
     * (a clip of a few cycles): the smoothest. NaN: singular. */
    if (isnan(solve_at(w, bl, nrows, y, sig, cur, best_mu, diag, &rss, &tr)))
        return GLS_ENOCONV;
    w->ps_mu = best_mu;
    /* Wahba's Bayesian variance of the smoothed ln Ps: the residual noise
     * (rss over the residual degrees of freedom) times the inverse's
     * diagonal. */
    const double dof = (double)nrows - tr;
    const double s2 = dof > 0.5 ? rss / dof : 1.0;
    for (size_t k = 0; k < nk; k++) {
        w->ps_var[k] = s2 * diag[k];
        dlp[k] = fmax(-0.3, fmin(0.3, gain * gsl_vector_get(bl->sol, k)));
    }
    return GLS_OK;
}
