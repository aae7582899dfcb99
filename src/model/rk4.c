/* Classical fourth-order Runge-Kutta with a fixed step (SPEC §2).
 *
 * With the hard step (the default) a step is rk4_lanes.h's on one lane:
 * branch-free, the drive folded once per stage time from the schedule's
 * polynomial over the advance (no search, no call per stage), constants'
 * divisions hoisted. The smoothed step keeps model_impl.h's general
 * right-hand side. */
#include "glissando/rk4.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_impl.h"
#include "model/rk4_lanes.h"
#include "model/schedule_impl.h"

struct gls_rk4 {
    gls__coef coef_t0;   /* drive folded in at the step's start */
    gls__coef coef_mid;  /* ... at the midpoint */
    gls__coef coef_t1;   /* ... at the end */
    /* The hard step's: one lane of rk4_lanes.h (its schedule, cursor,
     * step and clock mirror the fields below). */
    gls__lanes lanes;
    int hard;
    gls_model_params params;
    const gls_schedule *schedule;
    size_t cursor;       /* schedule search hint */
    int constant;        /* schedule constant: one coefficient set */
    double h;            /* step (s) */
    double t_start;      /* time of the last reset (s) */
    unsigned long long since_reset; /* steps since the last reset */
    double y[GLS_STATE_DIM];
    gls_rk4_stats stats;
};

static void fold_drive(gls_rk4 *r, double t, gls__coef *c)
{
    if (r->hard) {
        gls__lanes *L = &r->lanes;
        L->sched[0] = r->schedule;
        L->cursor[0] = r->cursor;
        L->constant = r->constant;
        L->t_start = t;
        L->since_reset = 0;
        gls__lanes_fold_now(0, 1, L);
        return;
    }
    gls_drive d;
    gls_schedule_drive(r->schedule, t, &r->cursor, &d);
    gls__coef_drive(c, &r->params, d.q, d.dq_dt, d.ps_pa);
}

gls_status gls_rk4_alloc(gls_rk4 **out, const gls_model_params *p,
                         const gls_schedule *s, gls_theta theta,
                         int mass_rate_term, double h_s, gls_diag *diag)
{
    *out = NULL;
    if (!isfinite(h_s) || h_s <= 0.0) {
        gls_diag_set(diag, "integration step %g s must be > 0", h_s);
        return GLS_ERANGE;
    }
    const gls_status st = gls_model_params_check(p, diag);
    if (st != GLS_OK)
        return st;
    gls_rk4 *r = calloc(1, sizeof *r);
    if (!r)
        return GLS_ENOMEM;
    r->params = *p;
    r->h = h_s;
    r->hard = theta != GLS_THETA_SMOOTH;
    r->lanes.h = h_s;
    gls__lane_fixed_set(&r->lanes.fixed, 0, p, mass_rate_term != 0);
    gls__coef_fixed(&r->coef_t0, p, theta, mass_rate_term != 0);
    r->coef_mid = r->coef_t0;
    r->coef_t1 = r->coef_t0;
    gls_rk4_set_schedule(r, s);
    *out = r;
    return GLS_OK;
}

void gls_rk4_free(gls_rk4 *r) { free(r); }

void gls_rk4_set_schedule(gls_rk4 *r, const gls_schedule *s)
{
    r->schedule = s;
    r->cursor = 0;
    r->constant = gls_schedule_is_constant(s);
    fold_drive(r, r->t_start + (double)r->since_reset * r->h, &r->coef_t0);
}

gls_status gls_rk4_set_params(gls_rk4 *r, const gls_model_params *p,
                              gls_diag *diag)
{
    const gls_status st = gls_model_params_check(p, diag);
    if (st != GLS_OK)
        return st;
    const gls_theta theta = r->coef_t0.smooth ? GLS_THETA_SMOOTH : GLS_THETA_HARD;
    r->params = *p;
    gls__lane_fixed_set(&r->lanes.fixed, 0, p, r->coef_t0.mass_rate);
    gls__coef_fixed(&r->coef_t0, p, theta, r->coef_t0.mass_rate);
    r->coef_mid = r->coef_t0;
    r->coef_t1 = r->coef_t0;
    fold_drive(r, r->t_start + (double)r->since_reset * r->h, &r->coef_t0);
    return GLS_OK;
}

void gls_rk4_reset(gls_rk4 *r, double t_s, const double y[GLS_STATE_DIM])
{
    r->t_start = t_s;
    r->since_reset = 0;
    memcpy(r->y, y, sizeof r->y);
    r->cursor = 0;
    fold_drive(r, t_s, &r->coef_t0);
}

/* The hard step's advance: one lane of rk4_lanes.h. */
static void advance_hard(gls_rk4 *r, unsigned long nsteps)
{
    gls__lanes *L = &r->lanes;
    for (int a = 0; a < 2; a++) {
        L->y.x1[a][0] = r->y[GLS_IDX(a, GLS_STATE_X1)];
        L->y.x2[a][0] = r->y[GLS_IDX(a, GLS_STATE_X2)];
        L->y.v1[a][0] = r->y[GLS_IDX(a, GLS_STATE_V1)];
        L->y.v2[a][0] = r->y[GLS_IDX(a, GLS_STATE_V2)];
    }
    L->t_start = r->t_start;
    L->since_reset = r->since_reset;
    gls__lanes_advance(0, 1, L, nsteps);
    r->since_reset = L->since_reset;
    for (int a = 0; a < 2; a++) {
        r->y[GLS_IDX(a, GLS_STATE_X1)] = L->y.x1[a][0];
        r->y[GLS_IDX(a, GLS_STATE_X2)] = L->y.x2[a][0];
        r->y[GLS_IDX(a, GLS_STATE_V1)] = L->y.v1[a][0];
        r->y[GLS_IDX(a, GLS_STATE_V2)] = L->y.v2[a][0];
    }
}

/* The general advance (the smoothed step): model_impl.h's right-hand
 * side. */
static void advance_general(gls_rk4 *r, unsigned long nsteps)
{
    const double h = r->h;
    const double h2 = 0.5 * h;
    const double h6 = h / 6.0;
    double *y = r->y;
    double k1[GLS_STATE_DIM], k2[GLS_STATE_DIM], k3[GLS_STATE_DIM],
        k4[GLS_STATE_DIM], yt[GLS_STATE_DIM];

    for (unsigned long s = 0; s < nsteps; s++) {
        const gls__coef *c0 = &r->coef_t0, *cm = c0, *c1 = c0;
        if (!r->constant) {
            /* Times from the step count, not by accumulation, so that long
             * runs keep the schedule in register with the samples. */
            const double t0 = r->t_start + (double)r->since_reset * h;
            fold_drive(r, t0 + h2, &r->coef_mid);
            fold_drive(r, t0 + h, &r->coef_t1);
            cm = &r->coef_mid;
            c1 = &r->coef_t1;
        }
        gls__rhs(c0, y, k1);
        for (int i = 0; i < GLS_STATE_DIM; i++)
            yt[i] = y[i] + h2 * k1[i];
        gls__rhs(cm, yt, k2);
        for (int i = 0; i < GLS_STATE_DIM; i++)
            yt[i] = y[i] + h2 * k2[i];
        gls__rhs(cm, yt, k3);
        for (int i = 0; i < GLS_STATE_DIM; i++)
            yt[i] = y[i] + h * k3[i];
        gls__rhs(c1, yt, k4);
        for (int i = 0; i < GLS_STATE_DIM; i++)
            y[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        if (!r->constant)
            r->coef_t0 = r->coef_t1;
        r->since_reset++;
    }
}

gls_status gls_rk4_advance(gls_rk4 *r, unsigned long nsteps)
{
    if (r->hard)
        advance_hard(r, nsteps);
    else
        advance_general(r, nsteps);
    const double *y = r->y;
    r->stats.steps += nsteps;
    r->stats.rhs_evals += 4ull * nsteps;

    for (int i = 0; i < GLS_STATE_DIM; i++) {
        if (!isfinite(y[i]))
            return GLS_EDIVERGE;
    }
    for (int a = 0; a < 2; a++) {
        if (fabs(y[GLS_IDX(a, GLS_STATE_X1)]) > 1.0 ||
            fabs(y[GLS_IDX(a, GLS_STATE_X2)]) > 1.0)
            return GLS_EDIVERGE;
    }
    return GLS_OK;
}

const double *gls_rk4_state(const gls_rk4 *r) { return r->y; }

double gls_rk4_time(const gls_rk4 *r)
{
    return r->t_start + (double)r->since_reset * r->h;
}

double gls_rk4_step(const gls_rk4 *r) { return r->h; }

gls_rk4_stats gls_rk4_get_stats(const gls_rk4 *r) { return r->stats; }
