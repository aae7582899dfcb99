/* Private: the RK4 step of the two-mass model (hard Theta) on W lanes at
 * once, each lane an independent simulation. One source for the single
 * run (rk4.c, W = 1) and the batch (rk4_batch.c, W = 4 or 8, compiled for
 * AVX2 where the processor has it and portably): a lane's arithmetic is
 * the same sequence of IEEE operations whatever W is and whether the
 * compiler vectorises it, so a lane of a batch equals its single run bit
 * for bit (no FMA contraction: the library is built as ISO C, where GCC
 * does not contract, and no target here enables FMA).
 *
 * Layout: every quantity is an array over lanes, [side][lane], so a loop
 * over the lanes is a vector operation. The right-hand side has no branch:
 * contact and the Bernoulli force are selections (SH95 Eq. 10 and the
 * pressure of SPEC §1), and the drive's coefficients are folded once per
 * stage time with every division by a constant hoisted (gls__lane_fixed).
 * The hard step is exact here; the smoothed step (SH95 Eq. 9) keeps the
 * general path of model_impl.h. */
#ifndef GLS_MODEL_RK4_LANES_H
#define GLS_MODEL_RK4_LANES_H

#include <string.h>

#include "glissando/model.h"
#include "glissando/schedule.h"
#include "model/schedule_impl.h"

/* A lane's arithmetic must not depend on the build: no contraction into
 * FMA (clang contracts by default, and AVX-512 implies FMA for it). */
#if defined(__clang__)
#pragma clang fp contract(off)
#endif

/* The most lanes a kernel runs. */
#define GLS__LANES 8

/* What a lane's parameters make constant (from gls_model_params): the
 * coefficients over the tension factor's powers, the rest areas and l. */
typedef struct {
    double k1_m1[GLS__LANES], kc_m1[GLS__LANES], c1_m1[GLS__LANES]; /* 1/s^2 */
    double k2_m2[GLS__LANES], kc_m2[GLS__LANES], c2_m2[GLS__LANES];
    double r1_m1[GLS__LANES], r2_m2[GLS__LANES]; /* 1/s */
    double ld1_m1[GLS__LANES];  /* l d1 / m1 (m^2/kg): Ps to acceleration */
    double half_a01[GLS__LANES], half_a02[GLS__LANES]; /* one side's (m^2) */
    double l[GLS__LANES];       /* glottal length (m) */
    int mass_rate;              /* the v dm/dt term (all lanes alike) */
} gls__lane_fixed;

/* The drive folded in at one stage time: per side a and lane, the
 * accelerations per unit of displacement (K, KC, C with 1/(2l) in it:
 * per unit of area), the damping rate D = r Q/m - Q'/Q (which carries
 * the v dm/dt term of seed Eq. 1) and FP, Ps's acceleration of mass 1. */
typedef struct {
    double fp1[2][GLS__LANES];
    double d1[2][GLS__LANES], k1[2][GLS__LANES], kc1[2][GLS__LANES], c1[2][GLS__LANES];
    double d2[2][GLS__LANES], k2[2][GLS__LANES], kc2[2][GLS__LANES], c2[2][GLS__LANES];
} gls__lane_coef;

/* The state of W lanes: displacements (m) and velocities (m/s). */
typedef struct {
    double x1[2][GLS__LANES], x2[2][GLS__LANES];
    double v1[2][GLS__LANES], v2[2][GLS__LANES];
} gls__lane_state;

/* Sets lane's constants from p (checked by the caller). */
static inline void gls__lane_fixed_set(gls__lane_fixed *f, int lane,
                                       const gls_model_params *p, int mass_rate)
{
    const double inv_m1 = 1.0 / p->m1_kg, inv_m2 = 1.0 / p->m2_kg;
    const double inv_2l = 0.5 / p->l_m;
    f->k1_m1[lane] = p->k1_n_per_m * inv_m1;
    f->kc_m1[lane] = p->kc_n_per_m * inv_m1;
    f->c1_m1[lane] = p->c1_n_per_m * inv_m1 * inv_2l;
    f->k2_m2[lane] = p->k2_n_per_m * inv_m2;
    f->kc_m2[lane] = p->kc_n_per_m * inv_m2;
    f->c2_m2[lane] = p->c2_n_per_m * inv_m2 * inv_2l;
    f->r1_m1[lane] = p->r1_kg_per_s * inv_m1;
    f->r2_m2[lane] = p->r2_kg_per_s * inv_m2;
    f->ld1_m1[lane] = p->l_m * p->d1_m * inv_m1;
    f->half_a01[lane] = 0.5 * p->a01_m2;
    f->half_a02[lane] = 0.5 * p->a02_m2;
    f->l[lane] = p->l_m;
    f->mass_rate = mass_rate;
}

/* The drive of W lanes at one stage time: per side Q_a and dQ_a/dt,
 * and Ps (Pa). */
typedef struct {
    double q[2][GLS__LANES], dq_dt[2][GLS__LANES], ps_pa[GLS__LANES];
} gls__lane_drive;

/* Folds the drive d of lanes [o, o + W) into c (SPEC §1: for side a, m_i /
 * Q_a and k_i, kc, c_i times Q_a; so the accelerations go with Q_a^2 and
 * the damping's with Q_a). */
__attribute__((always_inline)) static inline void
gls__lanes_fold(const int o, const int W, const gls__lane_fixed *f, const gls__lane_drive *d,
                gls__lane_coef *c)
{
    for (int a = 0; a < 2; a++) {
        for (int i = o; i < o + W; i++) {
            const double qa = d->q[a][i], q2 = qa * qa;
            const double qdq = f->mass_rate ? d->dq_dt[a][i] / qa : 0.0;
            c->fp1[a][i] = qa * f->ld1_m1[i] * d->ps_pa[i];
            c->d1[a][i] = qa * f->r1_m1[i] - qdq;
            c->k1[a][i] = q2 * f->k1_m1[i];
            c->kc1[a][i] = q2 * f->kc_m1[i];
            c->c1[a][i] = q2 * f->c1_m1[i];
            c->d2[a][i] = qa * f->r2_m2[i] - qdq;
            c->k2[a][i] = q2 * f->k2_m2[i];
            c->kc2[a][i] = q2 * f->kc_m2[i];
            c->c2[a][i] = q2 * f->c2_m2[i];
        }
    }
}

/* Sets lane's entry of d from a gls_drive. */
static inline void gls__lane_drive_set(gls__lane_drive *d, int lane, const gls_drive *g)
{
    for (int a = 0; a < 2; a++) {
        d->q[a][lane] = g->q[a];
        d->dq_dt[a][lane] = g->dq_dt[a];
    }
    d->ps_pa[lane] = g->ps_pa;
}

/* The schedules of W lanes as polynomials over a stretch (one
 * gls__schedule_piece per lane, transposed): channel c (Q, Ps, q_asym)
 * of lane i is k[c][0][i] + x (k[c][1][i] + ...), x = t - t_ref[i]. */
typedef struct {
    double t_ref[GLS__LANES];
    double k[3][4][GLS__LANES];
} gls__lane_piece;

/* The drive of lanes [o, o + W) at t from their pieces, with
 * gls__schedule_piece_drive's arithmetic (schedule_impl.h). */
__attribute__((always_inline)) static inline void
gls__lanes_piece_drive(const int o, const int W, const gls__lane_piece *p, double t,
                       gls__lane_drive *d)
{
    for (int i = o; i < o + W; i++) {
        const double x = t - p->t_ref[i];
        double v[3], dv[3];
        for (int c = 0; c < 3; c++) {
            const double k0 = p->k[c][0][i], k1 = p->k[c][1][i];
            const double k2 = p->k[c][2][i], k3 = p->k[c][3][i];
            v[c] = k0 + x * (k1 + x * (k2 + x * k3));
            dv[c] = k1 + x * (2.0 * k2 + x * 3.0 * k3);
        }
        d->q[0][i] = v[0];
        d->dq_dt[0][i] = dv[0];
        d->q[1][i] = v[0] * v[2];
        d->dq_dt[1][i] = dv[0] * v[2] + v[0] * dv[2];
        d->ps_pa[i] = v[1];
    }
}

/* Side a's accelerations in gls__lanes_accel (lane i; g, i1, i2 its
 * pressure factor and overlaps). */
#define GLS__LANES_SIDE(a)                                                   \
    do {                                                                     \
        const double x1 = y->x1[a][i], x2 = y->x2[a][i];                     \
        const double v1 = y->v1[a][i], v2 = y->v2[a][i];                     \
        const double cpl = x1 - x2;                                          \
        d->v1[a][i] = c->fp1[a][i] * g - ((c->d1[a][i] * v1 + c->k1[a][i] * x1) + \
                                          (c->kc1[a][i] * cpl + c->c1[a][i] * i1)); \
        d->v2[a][i] = c->kc2[a][i] * cpl - ((c->d2[a][i] * v2 + c->k2[a][i] * x2) + \
                                            c->c2[a][i] * i2);               \
    } while (0)

/* The accelerations of state y (dv into d->v1, d->v2; d's x are not
 * touched) under c, for lanes [o, o + W). */
__attribute__((always_inline)) static inline void
gls__lanes_accel(const int o, const int W, const gls__lane_fixed *f, const gls__lane_coef *c,
                 const gls__lane_state *y, gls__lane_state *d)
{
    for (int i = o; i < o + W; i++) {
        const double l = f->l[i];
        const double a1l = f->half_a01[i] + l * y->x1[0][i];
        const double a1r = f->half_a01[i] + l * y->x1[1][i];
        const double a2l = f->half_a02[i] + l * y->x2[0][i];
        const double a2r = f->half_a02[i] + l * y->x2[1][i];
        const double a1 = a1l + a1r, a2 = a2l + a2r;
        /* SH95 Eq. 10: the narrowest passage, side by side. */
        const double amin = (a1l < a2l ? a1l : a2l) + (a1r < a2r ? a1r : a2r);
        /* P1 / Ps = [1 - Theta(amin) (amin/a1)^2] Theta(a1): the quotient
         * over a1 where it is open, over 1 where not (then unused). Every
         * operation is done and the results selected, so that the loop
         * over the lanes is straight-line code. */
        const double open = a1 > 0.0 ? a1 : 1.0;
        const double ratio = amin / open;
        const double r2 = ratio * ratio;
        const double bern = amin > 0.0 ? r2 : 0.0;
        const double rest = 1.0 - bern;
        const double g = a1 > 0.0 ? rest : 0.0;
        /* Impact: Theta(-a_i) a_i, the overlap (<= 0). */
        const double i1 = a1 < 0.0 ? a1 : 0.0;
        const double i2 = a2 < 0.0 ? a2 : 0.0;
        GLS__LANES_SIDE(0);
        GLS__LANES_SIDE(1);
    }
}

/* t = y + s k for lanes [o, o + W), the displacements' rates being the
 * velocities of kv (the stage's state). */
__attribute__((always_inline)) static inline void
gls__lanes_axpy(const int o, const int W, const gls__lane_state *y, double s,
                const gls__lane_state *kv, const gls__lane_state *kd,
                gls__lane_state *t)
{
    for (int a = 0; a < 2; a++) {
        for (int i = o; i < o + W; i++) {
            t->x1[a][i] = y->x1[a][i] + s * kv->v1[a][i];
            t->x2[a][i] = y->x2[a][i] + s * kv->v2[a][i];
            t->v1[a][i] = y->v1[a][i] + s * kd->v1[a][i];
            t->v2[a][i] = y->v2[a][i] + s * kd->v2[a][i];
        }
    }
}

/* One classical RK4 step of h for lanes [o, o + W) of y, with the drive at
 * the step's start (c0), midpoint (cm) and end (c1). */
__attribute__((always_inline)) static inline void
gls__lanes_step(const int o, const int W, const gls__lane_fixed *f, const gls__lane_coef *c0,
                const gls__lane_coef *cm, const gls__lane_coef *c1, double h,
                gls__lane_state *y)
{
    const double h2 = 0.5 * h, h6 = h / 6.0;
    gls__lane_state k1, k2, k3, k4, t2, t3, t4;
    gls__lanes_accel(o, W, f, c0, y, &k1);
    gls__lanes_axpy(o, W, y, h2, y, &k1, &t2);
    gls__lanes_accel(o, W, f, cm, &t2, &k2);
    gls__lanes_axpy(o, W, y, h2, &t2, &k2, &t3);
    gls__lanes_accel(o, W, f, cm, &t3, &k3);
    gls__lanes_axpy(o, W, y, h, &t3, &k3, &t4);
    gls__lanes_accel(o, W, f, c1, &t4, &k4);
    for (int a = 0; a < 2; a++) {
        for (int i = o; i < o + W; i++) {
            /* The displacements' rates at the stages are the stages'
             * velocities: y, t2, t3, t4. */
            y->x1[a][i] += h6 * (y->v1[a][i] + 2.0 * (t2.v1[a][i] + t3.v1[a][i]) +
                                 t4.v1[a][i]);
            y->x2[a][i] += h6 * (y->v2[a][i] + 2.0 * (t2.v2[a][i] + t3.v2[a][i]) +
                                 t4.v2[a][i]);
            y->v1[a][i] += h6 * (k1.v1[a][i] + 2.0 * (k2.v1[a][i] + k3.v1[a][i]) +
                                 k4.v1[a][i]);
            y->v2[a][i] += h6 * (k1.v2[a][i] + 2.0 * (k2.v2[a][i] + k3.v2[a][i]) +
                                 k4.v2[a][i]);
        }
    }
}

/* Steps an advance covers with one schedule polynomial at most: a piece
 * that fails (a knot inside) then costs exact evaluations over no more. */
#define GLS__PIECE_STEPS 256

/* W simulations at one rate: their constants, schedules (borrowed) and
 * state, and the drive folded in at the current time. */
typedef struct {
    gls__lane_fixed fixed;
    gls__lane_coef c0;
    gls__lane_state y;
    const gls_schedule *sched[GLS__LANES];
    size_t cursor[GLS__LANES];
    int constant;                   /* every lane's schedule constant */
    double h, t_start;              /* step, time of the last reset (s) */
    unsigned long long since_reset; /* steps since then */
} gls__lanes;

/* The current time: from the step count, not by accumulation, so that
 * long runs keep the schedules in register with the samples. */
static inline double gls__lanes_time(const gls__lanes *L)
{
    return L->t_start + (double)L->since_reset * L->h;
}

/* Folds lanes [o, o + W)'s drive at the current time into L->c0 (after a
 * reset or a change of schedules or constants). */
static inline void gls__lanes_fold_now(const int o, const int W, gls__lanes *L)
{
    gls__lane_drive d;
    memset(&d, 0, sizeof d);
    const double t = gls__lanes_time(L);
    for (int i = o; i < o + W; i++) {
        gls_drive g;
        gls_schedule_drive(L->sched[i], t, &L->cursor[i], &g);
        gls__lane_drive_set(&d, i, &g);
    }
    gls__lanes_fold(o, W, &L->fixed, &d, &L->c0);
}

/* The drive of lanes [o, o + W) at t: from their pieces, and exactly for the
 * lanes without one (poly[i] zero). */
__attribute__((always_inline)) static inline void
gls__lanes_drive_at(const int o, const int W, gls__lanes *L, const gls__lane_piece *piece,
                    const int *poly, int all_poly, double t, gls__lane_drive *d)
{
    gls__lanes_piece_drive(o, W, piece, t, d);
    if (all_poly)
        return;
    for (int i = o; i < o + W; i++) {
        if (!poly[i]) {
            gls_drive g;
            gls_schedule_drive(L->sched[i], t, &L->cursor[i], &g);
            gls__lane_drive_set(d, i, &g);
        }
    }
}

/* Lanes [o, o + W) of src into dst (the others are not touched: an
 * advance of one lane copies one lane's numbers, not eight). */
__attribute__((always_inline)) static inline void
gls__lane_state_copy(const int o, const int W, gls__lane_state *dst,
                     const gls__lane_state *src)
{
    for (int a = 0; a < 2; a++) {
        for (int i = o; i < o + W; i++) {
            dst->x1[a][i] = src->x1[a][i];
            dst->x2[a][i] = src->x2[a][i];
            dst->v1[a][i] = src->v1[a][i];
            dst->v2[a][i] = src->v2[a][i];
        }
    }
}

__attribute__((always_inline)) static inline void
gls__lane_coef_copy(const int o, const int W, gls__lane_coef *dst,
                    const gls__lane_coef *src)
{
    for (int a = 0; a < 2; a++) {
        for (int i = o; i < o + W; i++) {
            dst->fp1[a][i] = src->fp1[a][i];
            dst->d1[a][i] = src->d1[a][i];
            dst->k1[a][i] = src->k1[a][i];
            dst->kc1[a][i] = src->kc1[a][i];
            dst->c1[a][i] = src->c1[a][i];
            dst->d2[a][i] = src->d2[a][i];
            dst->k2[a][i] = src->k2[a][i];
            dst->kc2[a][i] = src->kc2[a][i];
            dst->c2[a][i] = src->c2[a][i];
        }
    }
}

/* Advances lanes [o, o + W) of L by nsteps RK4 steps. */
__attribute__((always_inline)) static inline void
gls__lanes_advance(const int o, const int W, gls__lanes *L, unsigned long nsteps)
{
    const double h = L->h, h2 = 0.5 * h;
    const gls__lane_fixed *f = &L->fixed;
    /* The state in a local, which no store through L can alias. */
    gls__lane_state y;
    gls__lane_state_copy(o, W, &y, &L->y);
    if (L->constant) {
        for (unsigned long s = 0; s < nsteps; s++)
            gls__lanes_step(o, W, f, &L->c0, &L->c0, &L->c0, h, &y);
        L->since_reset += nsteps;
        gls__lane_state_copy(o, W, &L->y, &y);
        return;
    }
    /* The drive at a step's start is its predecessor's at the end: two
     * buffers, taking turns. */
    gls__lane_coef buf[2], cm;
    gls__lane_coef *c0 = &buf[0], *c1 = &buf[1];
    gls__lane_coef_copy(o, W, c0, &L->c0);
    gls__lane_drive d;
    gls__lane_piece piece;
    int poly[GLS__LANES];
    while (nsteps > 0) {
        const unsigned long n = nsteps < GLS__PIECE_STEPS ? nsteps : GLS__PIECE_STEPS;
        const double t_lo = gls__lanes_time(L);
        const double t_hi = L->t_start + (double)(L->since_reset + n - 1) * h + h;
        int all_poly = 1;
        for (int i = o; i < o + W; i++) {
            gls__schedule_piece p;
            poly[i] = gls__schedule_piece_get(L->sched[i], t_lo, t_hi, &L->cursor[i], &p);
            if (!poly[i]) {
                all_poly = 0;
                memset(&p, 0, sizeof p);
            }
            piece.t_ref[i] = p.t_ref;
            for (int c = 0; c < 3; c++)
                for (int j = 0; j < 4; j++)
                    piece.k[c][j][i] = p.k[c][j];
        }
        for (unsigned long s = 0; s < n; s++) {
            const double t0 = gls__lanes_time(L);
            gls__lanes_drive_at(o, W, L, &piece, poly, all_poly, t0 + h2, &d);
            gls__lanes_fold(o, W, f, &d, &cm);
            gls__lanes_drive_at(o, W, L, &piece, poly, all_poly, t0 + h, &d);
            gls__lanes_fold(o, W, f, &d, c1);
            gls__lanes_step(o, W, f, c0, &cm, c1, h, &y);
            gls__lane_coef *t = c0;
            c0 = c1;
            c1 = t;
            L->since_reset++;
        }
        nsteps -= n;
    }
    gls__lane_coef_copy(o, W, &L->c0, c0);
    gls__lane_state_copy(o, W, &L->y, &y);
}

#endif
