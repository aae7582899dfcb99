/* The paper method (see glissando/invert.h, docs/inversion.md): the seed's
 * Fig. 2 scheme. Q from seed Eq. 4 and Ps = 16 cm H2O, then fixed relative
 * increments of Q where the model's f0 is off and of Ps where its envelope
 * is off, pitch re-matched after every envelope phase. GSL-style:
 * paper_init, paper_iterate (one sweep over the knots), paper_run. */
#include <math.h>

#include "inversion/invert_impl.h"

static void paper_default_options(gls_invert_options *o)
{
    o->paper.max_iterations = 4000;
    o->paper.step = 1e-3;
    o->paper.f0_tol = 0.002;
    o->paper.env_tol = 0.01;
}

static int paper_options_ok(const gls_invert_options *o)
{
    const gls_invert_paper_options *po = &o->paper;
    return po->max_iterations > 0 && po->step > 0.0 && po->step < 0.5;
}

/* The frames: windows overlapping by half (seed §2.4, "overlapping
 * windows"), so that a knot spans several cycles. */
static double paper_hop_s(const gls_signal_options *sp)
{
    return 0.5 * (sp->window_s > 0.0 ? sp->window_s : 4.0 / sp->fmin_hz);
}

/* Flags the usable knots whose last local measurement (w->f0_mod,
 * w->env_mod against w->f0_loc, w->env_loc: what the rules compare) misses
 * a threshold, so that the flags say what the method's own test says. */
static void paper_flag_unfit(gls_invert_work *w)
{
    const gls_invert_paper_options *po = &w->o->paper;
    for (size_t k = 0; k < w->nk; k++) {
        if (!w->usable[k] || !isfinite(w->f0_loc[k]) || !isfinite(w->env_loc[k]))
            continue;
        const double fm = w->f0_mod[k], em = w->env_mod[k];
        if (!(fabs(fm - w->f0_loc[k]) <= po->f0_tol * w->f0_loc[k]) ||
            !(fabs(em - w->env_loc[k]) <= po->env_tol * w->env_loc[k]))
            w->flags[k] |= GLS_FRAME_UNFIT;
    }
}

/* The start: seed Eq. 4, Q = 2 pi f0 sqrt(m0 / k0) with the lower mass's
 * m1, k1, and Ps = 16 cm H2O; the start put once into the recording's
 * phase, as the fast method does; the recording's local measurements. */
static gls_status paper_init(gls_invert_work *w, gls_diag *diag)
{
    const gls_invert_options *o = w->o;
    const double f_ref = sqrt(w->mp.k1_n_per_m / w->mp.m1_kg) / (2.0 * M_PI);
    for (size_t k = 0; k < w->nk; k++) {
        if (w->usable[k])
            w->q[k] = fmin(fmax(w->f0_exp[k] / f_ref, o->q_min), o->q_max);
        w->ps[k] = 16.0 * GLS_PA_PER_CMH2O;
    }
    gls__invert_fill_unusable(w);
    gls_status st = gls__invert_simulate(w, diag);
    if (st != GLS_OK)
        return st;
    gls__invert_measure_lags(w);
    gls__invert_align_start(w, 0);
    /* The matching compares local (per-knot, cycle-based) measurements of
     * model and recording, made the same way on both. */
    return gls__invert_analyze_local(w, w->in->x_m, w->f0_loc, w->env_loc);
}

typedef enum { MATCH_F0, MATCH_ENV } paper_phase;

/* One sweep: a fixed step of Q (MATCH_F0) or Ps (MATCH_ENV) at every knot
 * outside its threshold. Returns non-zero if every knot was within. */
static int paper_iterate(gls_invert_work *w, paper_phase phase)
{
    const gls_invert_paper_options *po = &w->o->paper;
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
                w->ps[k] *= 1.0 + po->step;
                all_ok = 0;
            } else if (fabs(fm - fe) > po->f0_tol * fe) {
                w->q[k] *= fm < fe ? 1.0 + po->step : 1.0 - po->step;
                w->q[k] = fmin(fmax(w->q[k], w->o->q_min), w->o->q_max);
                all_ok = 0;
            }
        } else {
            const double em = w->env_mod[k], ee = w->env_loc[k];
            if (!isfinite(em) || fabs(em - ee) > po->env_tol * ee) {
                w->ps[k] *= (!isfinite(em) || em < ee) ? 1.0 + po->step
                                                       : 1.0 - po->step;
                all_ok = 0;
            }
        }
    }
    return all_ok;
}

static gls_status paper_run(gls_invert_work *w, gls_invert_result *res,
                            gls_diag *diag)
{
    const gls_invert_paper_options *po = &w->o->paper;
    gls_status st = paper_init(w, diag);
    if (st != GLS_OK)
        return st;
    paper_phase phase = MATCH_F0;
    int f0_ok = 0, env_ok = 0;
    unsigned it = 0;
    res->converged = 0;
    for (it = 0; it < po->max_iterations; it++) {
        st = gls__invert_simulate(w, diag);
        if (st == GLS_OK)
            st = gls__invert_analyze_local(w, w->x_model, w->f0_mod, w->env_mod);
        if (st != GLS_OK)
            return st;
        /* Keep the start in the phase of the recording's first cycle: the
         * start is the simulation's initial condition, not a parameter,
         * and without it the raw-sample correlation is meaningless. */
        gls__invert_measure_lags(w);
        gls__invert_align_start(w, 1);
        if ((it & 15u) == 0)
            gls__invert_progress(w, (double)it / (double)po->max_iterations);
        const int all_ok = paper_iterate(w, phase);
        /* Both thresholds must hold at once: after the envelope phase the
         * pitch is matched again. */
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
        gls__invert_fill_unusable(w);
    }
    res->converged = f0_ok && env_ok;
    paper_flag_unfit(w);
    res->iterations = it < po->max_iterations ? it + 1 : po->max_iterations;
    return GLS_OK;
}

static const gls_invert_method_type paper_type = {
    "paper",
    "the seed's Fig. 2 scheme: fixed relative increments of Q and Ps until "
    "f0 and envelope meet their thresholds",
    "iterations",
    paper_hop_s,
    paper_default_options,
    paper_options_ok,
    paper_run,
    NULL, /* its own test flags the knots (paper_flag_unfit) */
};

const gls_invert_method_type *const gls_invert_method_paper = &paper_type;
