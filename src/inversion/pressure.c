/* Ps(t) at the resolution of the glottal cycles (issue 12; see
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
        double sens = gls_similarity_dlnh_dlnp(w->sim, exp(lp[k]));
        if (!(sens > 0.05))
            sens = 0.05;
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
    return GLS_OK;
}
