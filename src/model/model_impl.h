/* Private: the two-mass model's right-hand side in a form the integrator
 * can inline. Coefficients that depend on the drive (Q, dQ/dt, Ps) are
 * folded into a gls__coef once per stage, so the hot loop does only
 * multiplications and one division per evaluation. */
#ifndef GLISSANDO_MODEL_IMPL_H
#define GLISSANDO_MODEL_IMPL_H

#include <math.h>

#include "glissando/model.h"

typedef struct {
    double k1, k2, kc, c1, c2; /* stiffness times Q_a (N/m) */
    double inv_m1, inv_m2;     /* Q_a / m_i0 (1/kg) */
    double qdot_over_q;        /* (dQ_a/dt) / Q_a (1/s): -(dm/dt)/m */
} gls__side_coef;

typedef struct {
    gls__side_coef side[2];
    double r1, r2;             /* damping (kg/s) */
    double half_a01, half_a02; /* one side's rest area (m^2) */
    double l;                  /* glottal length (m) */
    double inv_2l;             /* 1/(2l) (1/m) */
    double force_p1;           /* l d1 Ps (N): force of full Ps on mass 1 */
    double smooth_k1, smooth_k2; /* 50 / a0i for SH95 Eq. 9 (1/m^2) */
    int smooth;                /* non-zero: smoothed Theta */
    int mass_rate;             /* non-zero: keep the v dm/dt term */
} gls__coef;

/* Unit step of SH95 Eq. 9: tanh(k x) for x > 0, else 0; or the hard step. */
static inline double gls__theta(int smooth, double k, double x)
{
    if (!(x > 0.0))
        return 0.0;
    return smooth ? tanh(k * x) : 1.0;
}

static inline void gls__coef_fixed(gls__coef *c, const gls_model_params *p,
                                   gls_theta theta, int mass_rate)
{
    c->r1 = p->r1_kg_per_s;
    c->r2 = p->r2_kg_per_s;
    c->half_a01 = 0.5 * p->a01_m2;
    c->half_a02 = 0.5 * p->a02_m2;
    c->l = p->l_m;
    c->inv_2l = 0.5 / p->l_m;
    /* x0 of SH95 Eq. 9 is the rest area's size; for a closed or pressed
     * rest (a0 <= 0) its magnitude (a0 = 0: the hard step). */
    c->smooth_k1 = 50.0 / fabs(p->a01_m2);
    c->smooth_k2 = 50.0 / fabs(p->a02_m2);
    c->smooth = theta == GLS_THETA_SMOOTH;
    c->mass_rate = mass_rate;
}

/* Folds the drive (Q_a, dQ_a/dt, Ps) into c; gls__coef_fixed first. */
static inline void gls__coef_drive(gls__coef *c, const gls_model_params *p,
                                   const double q[2], const double dq_dt[2],
                                   double ps_pa)
{
    for (int a = 0; a < 2; a++) {
        gls__side_coef *s = &c->side[a];
        const double qa = q[a];
        s->k1 = p->k1_n_per_m * qa;
        s->k2 = p->k2_n_per_m * qa;
        s->kc = p->kc_n_per_m * qa;
        s->c1 = p->c1_n_per_m * qa;
        s->c2 = p->c2_n_per_m * qa;
        s->inv_m1 = qa / p->m1_kg;
        s->inv_m2 = qa / p->m2_kg;
        s->qdot_over_q = c->mass_rate ? dq_dt[a] / qa : 0.0;
    }
    c->force_p1 = p->l_m * p->d1_m * ps_pa;
}

/* Forces (N) on lower (f[a][0]) and upper (f[a][1]) mass of each side. */
static inline void gls__forces(const gls__coef *c, const double *y,
                               double f[2][2])
{
    const double a1l = c->half_a01 + c->l * y[GLS_IDX(0, GLS_STATE_X1)];
    const double a2l = c->half_a02 + c->l * y[GLS_IDX(0, GLS_STATE_X2)];
    const double a1r = c->half_a01 + c->l * y[GLS_IDX(1, GLS_STATE_X1)];
    const double a2r = c->half_a02 + c->l * y[GLS_IDX(1, GLS_STATE_X2)];
    const double a1 = a1l + a1r;
    const double a2 = a2l + a2r;
    /* SH95 Eq. 10: the narrowest passage, side by side. (A comparison,
     * not fmin: without -ffinite-math-only fmin is a library call, four a
     * step in the hot loop; a NaN state is caught after the step.) */
    const double amin = (a1l < a2l ? a1l : a2l) + (a1r < a2r ? a1r : a2r);

    /* P1 = Ps [1 - Theta(amin) (amin/a1)^2] Theta(a1); P2 = 0. amin <= a1
     * always, so the ratio is at most one where it is used. */
    double p1_force = 0.0;
    const double th_a1 = gls__theta(c->smooth, c->smooth_k1, a1);
    if (th_a1 > 0.0) {
        const double th_amin = gls__theta(c->smooth, c->smooth_k1, amin);
        double bern = 0.0;
        if (th_amin > 0.0) {
            const double ratio = amin / a1;
            bern = th_amin * ratio * ratio;
        }
        p1_force = c->force_p1 * (1.0 - bern) * th_a1;
    }
    /* Impact: Theta(-a_i) c_i a_i / (2 l), a restoring force (a_i < 0). */
    const double imp1 = gls__theta(c->smooth, c->smooth_k1, -a1) * a1 * c->inv_2l;
    const double imp2 = gls__theta(c->smooth, c->smooth_k2, -a2) * a2 * c->inv_2l;

    for (int a = 0; a < 2; a++) {
        const gls__side_coef *s = &c->side[a];
        const double x1 = y[GLS_IDX(a, GLS_STATE_X1)];
        const double x2 = y[GLS_IDX(a, GLS_STATE_X2)];
        const double v1 = y[GLS_IDX(a, GLS_STATE_V1)];
        const double v2 = y[GLS_IDX(a, GLS_STATE_V2)];
        const double coupling = s->kc * (x1 - x2);
        f[a][0] = p1_force - c->r1 * v1 - s->k1 * x1 - coupling - s->c1 * imp1;
        f[a][1] = -c->r2 * v2 - s->k2 * x2 + coupling - s->c2 * imp2;
    }
}

/* dy/dt: dx/dt = v; m dv/dt = F - v dm/dt, i.e. dv/dt = F/m + v Q'/Q. */
static inline void gls__rhs(const gls__coef *c, const double *y, double *dy)
{
    double f[2][2];
    gls__forces(c, y, f);
    for (int a = 0; a < 2; a++) {
        const gls__side_coef *s = &c->side[a];
        const double v1 = y[GLS_IDX(a, GLS_STATE_V1)];
        const double v2 = y[GLS_IDX(a, GLS_STATE_V2)];
        dy[GLS_IDX(a, GLS_STATE_X1)] = v1;
        dy[GLS_IDX(a, GLS_STATE_X2)] = v2;
        dy[GLS_IDX(a, GLS_STATE_V1)] = f[a][0] * s->inv_m1 + v1 * s->qdot_over_q;
        dy[GLS_IDX(a, GLS_STATE_V2)] = f[a][1] * s->inv_m2 + v2 * s->qdot_over_q;
    }
}

#endif
