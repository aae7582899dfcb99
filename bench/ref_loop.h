/* The benchmarks' reference: the two-mass model (SPEC §1, hard step,
 * v dm/dt term, constant Q_L, Q_R and Ps) integrated by classical RK4 in
 * plain C, recording each side's gap every sps steps: what a numerical
 * programmer writes for one trajectory (constants folded once, the
 * equations as written), and the yardstick bench_simulate holds the
 * library against. Included by ref_loop_plain.c and ref_loop_fast.c,
 * which CMake compiles with -O3 -march=native and with -ffast-math added
 * (REF_NAME names the function each defines). It shares no code with the
 * library. */
#include <stddef.h>

#include "ref_loop_api.h"

/* The model's constants with Q_a, Ps folded in. */
typedef struct {
    double k1[2], k2[2], kc[2], c1[2], c2[2]; /* N/m, times Q_a */
    double inv_m1[2], inv_m2[2];              /* Q_a / m_i (1/kg) */
    double qdot_q[2];                         /* Q_a' / Q_a (1/s) */
    double r1, r2, l, half_a01, half_a02, force_ps, inv_2l;
} ref_coef;

/* Theta of SPEC §1, the hard step. */
static double ref_theta(double x) { return x > 0.0 ? 1.0 : 0.0; }

/* dy/dt of state y: per side a (0 left, 1 right) the displacements x1,
 * x2 (m) and velocities v1, v2 (m/s) at y[4 a + 0..3]. The arrays are
 * small enough that the compiler keeps them in registers once inlined. */
static inline void ref_rhs(const ref_coef *c, const double y[8], double dy[8])
{
    const double a1l = c->half_a01 + c->l * y[0], a1r = c->half_a01 + c->l * y[4];
    const double a2l = c->half_a02 + c->l * y[1], a2r = c->half_a02 + c->l * y[5];
    const double a1 = a1l + a1r, a2 = a2l + a2r;
    const double amin = (a1l < a2l ? a1l : a2l) + (a1r < a2r ? a1r : a2r);
    double p1 = 0.0; /* l d1 P1 (N) */
    if (a1 > 0.0) {
        const double r = amin / a1;
        p1 = c->force_ps * (1.0 - ref_theta(amin) * r * r);
    }
    const double imp1 = ref_theta(-a1) * a1 * c->inv_2l;
    const double imp2 = ref_theta(-a2) * a2 * c->inv_2l;
    for (int a = 0; a < 2; a++) {
        const double x1 = y[4 * a], x2 = y[4 * a + 1];
        const double v1 = y[4 * a + 2], v2 = y[4 * a + 3];
        const double f1 = p1 - c->r1 * v1 - c->k1[a] * x1 - c->kc[a] * (x1 - x2) -
                          c->c1[a] * imp1;
        const double f2 = -c->r2 * v2 - c->k2[a] * x2 - c->kc[a] * (x2 - x1) -
                          c->c2[a] * imp2;
        /* m dv/dt = F - v dm/dt with m = m0 / Q: dv/dt = F Q/m0 + v Q'/Q. */
        dy[4 * a] = v1;
        dy[4 * a + 1] = v2;
        dy[4 * a + 2] = f1 * c->inv_m1[a] + v1 * c->qdot_q[a];
        dy[4 * a + 3] = f2 * c->inv_m2[a] + v2 * c->qdot_q[a];
    }
}

double REF_NAME(const ref_model *m, double h, unsigned sps, size_t n,
                double *y_io, double *gap_left, double *gap_right)
{
    ref_coef c;
    for (int a = 0; a < 2; a++) {
        const double q = m->q[a];
        c.k1[a] = m->k1 * q, c.k2[a] = m->k2 * q, c.kc[a] = m->kc * q;
        c.c1[a] = m->c1 * q, c.c2[a] = m->c2 * q;
        c.inv_m1[a] = q / m->m1, c.inv_m2[a] = q / m->m2, c.qdot_q[a] = m->dq[a] / q;
    }
    c.r1 = m->r1, c.r2 = m->r2, c.l = m->l, c.inv_2l = 0.5 / m->l;
    c.half_a01 = 0.5 * m->a01, c.half_a02 = 0.5 * m->a02;
    c.force_ps = m->l * m->d1 * m->ps;
    double y[8], k1[8], k2[8], k3[8], k4[8], yt[8], check = 0.0;
    for (int i = 0; i < 8; i++)
        y[i] = y_io[i];
    for (size_t s = 0; s < n; s++) {
        for (unsigned j = 0; j < sps; j++) {
            ref_rhs(&c, y, k1);
            for (int i = 0; i < 8; i++)
                yt[i] = y[i] + 0.5 * h * k1[i];
            ref_rhs(&c, yt, k2);
            for (int i = 0; i < 8; i++)
                yt[i] = y[i] + 0.5 * h * k2[i];
            ref_rhs(&c, yt, k3);
            for (int i = 0; i < 8; i++)
                yt[i] = y[i] + h * k3[i];
            ref_rhs(&c, yt, k4);
            for (int i = 0; i < 8; i++)
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        /* The gap seen from above, per side (SPEC §1, "Observable"). */
        double g[2];
        for (int a = 0; a < 2; a++) {
            const double e1 = c.half_a01 / c.l + y[4 * a];
            const double e2 = c.half_a02 / c.l + y[4 * a + 1];
            const double e = e1 < e2 ? e1 : e2;
            g[a] = e > 0.0 ? e : 0.0;
        }
        gap_left[s] = g[0];
        gap_right[s] = g[1];
        check += g[0];
    }
    for (int i = 0; i < 8; i++)
        y_io[i] = y[i];
    return check;
}
