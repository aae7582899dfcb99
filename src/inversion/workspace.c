/* The inversion's workspace: everything allocated once (see
 * invert_impl.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/simulate.h"
#include "inversion/invert_impl.h"

/* The amplitude step's system couples each knot with its two neighbours
 * (second differences of ln p). */
#define BAND_P 2

gls_status gls__invert_work_alloc(gls_invert_work *w, const gls_invert_input *in,
                                  const gls_invert_options *o)
{
    memset(w, 0, sizeof *w);
    w->in = in;
    w->o = o;
    w->mp = gls_model_params_standard();
    w->nk = in->nframes;
    const size_t nk = w->nk;
    if (nk > SIZE_MAX / (64 * sizeof(double)) - 1)
        return GLS_ENOMEM;
    /* The tables over u = a0 Q / Ps, at the standard rest opening until
     * gls__rest_start sets the recording's. */
    gls_status st = gls_similarity_alloc_rest2(&w->sim, o->observable, w->mp.a01_m2,
                                               w->mp.a02_m2);
    if (st != GLS_OK)
        return st;
    /* Beyond the recording, room for the lag search (half the longest
     * period the reach allows). */
    w->n_model = in->n + (size_t)ceil(in->fs_hz / 50.0) + 2;
    w->two_sided = in->x_right_m != NULL;
    /* 27 nk for the fit, 5 nk for Ps at the cycles' resolution, nk for
     * the variance of ln Q, 2 nk for the variances of ln q_asym and the
     * right side's ln Q, 6 nk for the window's Ps step and the window
     * envelope's ratios, 3 nk for the right side's window analyses
     * (two-sided). */
    w->q = malloc(44 * nk * sizeof(double));
    w->x_model = malloc((w->two_sided ? 2 : 1) * w->n_model * sizeof(double));
    w->usable = calloc(nk, sizeof *w->usable);
    w->silent = calloc(nk, sizeof *w->silent);
    w->flags = calloc(nk, sizeof *w->flags);
    w->rows = malloc(nk * sizeof *w->rows);
    w->idx = malloc((nk + 6) * sizeof *w->idx);
    w->val = malloc((nk + 6) * sizeof *w->val);
    if (!w->q || !w->x_model || !w->usable || !w->silent || !w->flags || !w->rows ||
        !w->idx || !w->val)
        return GLS_ENOMEM;
    w->ps = w->q + nk;
    w->f0_exp = w->q + 2 * nk;
    w->env_exp = w->q + 3 * nk;
    w->f0_mod = w->q + 4 * nk;
    w->env_mod = w->q + 5 * nk;
    w->lag_s = w->q + 6 * nk;
    w->amp_ratio = w->q + 7 * nk;
    w->amp_se = w->q + 8 * nk;
    w->f0_loc = w->q + 9 * nk;
    w->env_loc = w->q + 10 * nk;
    w->best = w->q + 11 * nk;
    w->scratch = w->q + 14 * nk;
    w->qa = w->q + 22 * nk;
    w->lag_r = w->q + 23 * nk;
    w->amp_r = w->q + 24 * nk;
    w->amp_se_r = w->q + 25 * nk;
    w->ps_work = w->q + 27 * nk;
    w->ps_var = w->q + 31 * nk;
    w->q_var = w->q + 32 * nk;
    w->qa_var = w->q + 33 * nk;
    w->qr_var = w->q + 34 * nk;
    w->ps_work_w = w->q + 35 * nk;
    w->amp_ratio_w = w->q + 40 * nk;
    w->env_exp_r = w->q + 41 * nk;
    w->env_mod_r = w->q + 42 * nk;
    w->f0_win_r = w->q + 43 * nk;
    for (size_t k = 0; k < nk; k++) {
        w->qa[k] = 1.0;
        w->ps_var[k] = w->q_var[k] = w->qa_var[k] = w->qr_var[k] = NAN;
    }
    w->band_z = gsl_matrix_alloc(nk, BAND_P + 1 < nk ? BAND_P + 1 : nk);
    if (!w->band_z)
        return GLS_ENOMEM;
    w->x_model_r = w->two_sided ? w->x_model + w->n_model : NULL;
    return GLS_OK;
}

gls_status gls__invert_work_plan(gls_invert_work *w, gls_diag *diag)
{
    const gls_invert_input *in = w->in;
    const size_t nk = w->nk;
    w->sps = w->o->steps_per_sample ? w->o->steps_per_sample
                                    : gls_simulate_default_steps_per_sample(in->fs_hz);
    w->h = 1.0 / (in->fs_hz * (double)w->sps);
    /* The phase step's bandwidth is the widest gap between measured knots
     * plus the fourth differences' reach: sized here for the usable knots
     * (a pass that measures fewer grows it, once). */
    size_t gap = 1, last = SIZE_MAX;
    for (size_t k = 0; k < nk; k++) {
        if (!w->usable[k])
            continue;
        if (last != SIZE_MAX && k - last > gap)
            gap = k - last;
        last = k;
    }
    gls_status st = gls__band_ls_alloc(&w->band_p, nk, BAND_P);
    if (st == GLS_OK)
        st = gls__band_ls_alloc(&w->band_q, nk, gap + 4);
    if (st == GLS_OK)
        st = gls_schedule_alloc_knots(&w->sched, nk, in->t_s, w->q, w->ps, w->qa,
                                      diag);
    /* The warm-up: one knot, so constant; its value follows the first
     * knot's through gls_schedule_update. */
    const double t0 = 0.0;
    if (st == GLS_OK)
        st = gls_schedule_alloc_knots(&w->warm_sched, 1, &t0, w->q, w->ps, w->qa,
                                      diag);
    if (st == GLS_OK)
        st = gls_rk4_alloc(&w->rk4, &w->mp, w->sched, GLS_THETA_HARD, 1, w->h, diag);
    if (st == GLS_OK)
        st = gls_rk4_alloc(&w->warm_rk4, &w->mp, w->warm_sched, GLS_THETA_HARD,
                           1, w->h, diag);
    return st;
}

void gls__invert_work_free(gls_invert_work *w)
{
    gls_similarity_free(w->sim);
    gls_schedule_free(w->sched);
    gls_schedule_free(w->warm_sched);
    gls_rk4_free(w->rk4);
    gls_rk4_free(w->warm_rk4);
    gls__band_ls_free(&w->band_p);
    gls__band_ls_free(&w->band_q);
    gsl_matrix_free(w->band_z);
    gsl_matrix_free(w->band_zq);
    free(w->q);
    free(w->x_model);
    free(w->usable);
    free(w->silent);
    free(w->flags);
    free(w->rows);
    free(w->idx);
    free(w->val);
}

double gls__invert_knot_f0(const gls_invert_work *w, size_t k)
{
    return w->q[k] * gls_similarity_f0_hz(w->sim, w->ps[k] / w->q[k]);
}

void gls__invert_fill_unusable(gls_invert_work *w)
{
    const double *t = w->in->t_s;
    for (size_t k = 0; k < w->nk; k++) {
        if (w->usable[k])
            continue;
        const double q_own = w->q[k];
        long a = (long)k - 1, b = (long)k + 1;
        while (a >= 0 && !w->usable[a])
            a--;
        while (b < (long)w->nk && !w->usable[b])
            b++;
        if (a < 0 && b >= (long)w->nk)
            break;
        if (a < 0) {
            w->q[k] = w->q[b];
            w->ps[k] = w->ps[b];
            w->qa[k] = w->qa[b];
        } else if (b >= (long)w->nk) {
            w->q[k] = w->q[a];
            w->ps[k] = w->ps[a];
            w->qa[k] = w->qa[a];
        } else {
            const double u = (t[k] - t[a]) / (t[b] - t[a]);
            w->q[k] = w->q[a] + u * (w->q[b] - w->q[a]);
            w->ps[k] = w->ps[a] + u * (w->ps[b] - w->ps[a]);
            w->qa[k] = w->qa[a] + u * (w->qa[b] - w->qa[a]);
        }
        if (w->silent[k] > 1) /* a gap's Q is its own once set (gaps.c) */
            w->q[k] = q_own;
        else if (w->silent[k])
            w->silent[k] = 2;
    }
    gls__invert_silence_fill(w); /* gaps: the model stops there */
}

void gls__invert_progress(const gls_invert_work *w, double f)
{
    if (w->o->progress)
        w->o->progress(w->o->progress_user, f);
}
