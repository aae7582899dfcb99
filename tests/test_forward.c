/* The forward run against an independent, straightforward integration of
 * SPEC §1's equations (written here from the SPEC, with the masses and
 * stiffnesses scaled by Q as stated, Newton's law as F = d(mv)/dt, the
 * schedule from its own formula or GSL's Steffen spline, and textbook
 * RK4): the library's trajectories must agree to 1e-12 of their size
 * (rounding, which the equations' rearrangement for speed changes, and
 * nothing else). Then gls_simulate_batch: every lane equal to its own
 * gls_simulate within 1e-12 (by construction bit for bit), for batches
 * of 3, 8 and 11 parameter sets that differ in Q, Ps, q_asym, rest
 * openings and tissue scale; every build of the lane kernel (portable,
 * AVX2, AVX-512: as many as the processor runs) against gls_rk4; a lane
 * that blows up alone; bad calls. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <string.h>

#include "glissando/simulate.h"
#include "model/rk4_batch.h"
#include "testutil.h"

/* The drive of the independent integration: Q, Ps, q_asym and their
 * rates at t. */
typedef struct {
    int knots; /* 0: linear ramp over [0, dur]; 1: Steffen spline */
    double dur, q0, q1, ps0, ps1, qa;
    size_t n;
    const double *t, *q, *ps, *qav;
    gsl_interp *iq, *ips, *iqa;
} drive_fn;

static void drive_at(const drive_fn *d, double t, double *q, double *dq, double *ps,
                     double *qa, double *dqa)
{
    if (!d->knots) {
        const double u = t <= 0.0 ? 0.0 : t >= d->dur ? 1.0 : t / d->dur;
        const double du = t <= 0.0 || t >= d->dur ? 0.0 : 1.0 / d->dur;
        *q = d->q0 + (d->q1 - d->q0) * u;
        *dq = (d->q1 - d->q0) * du;
        *ps = d->ps0 + (d->ps1 - d->ps0) * u;
        *qa = d->qa;
        *dqa = 0.0;
        return;
    }
    if (t <= d->t[0] || t >= d->t[d->n - 1]) {
        const size_t i = t <= d->t[0] ? 0 : d->n - 1;
        *q = d->q[i], *ps = d->ps[i], *qa = d->qav[i];
        *dq = *dqa = 0.0;
        return;
    }
    *q = gsl_interp_eval(d->iq, d->t, d->q, t, NULL);
    *dq = gsl_interp_eval_deriv(d->iq, d->t, d->q, t, NULL);
    *ps = gsl_interp_eval(d->ips, d->t, d->ps, t, NULL);
    *qa = gsl_interp_eval(d->iqa, d->t, d->qav, t, NULL);
    *dqa = gsl_interp_eval_deriv(d->iqa, d->t, d->qav, t, NULL);
}

/* SPEC §1 as written, state per side a: x1, x2, v1, v2 at 4 a + 0..3. */
static void spec_rhs(const gls_model_params *p, const drive_fn *dr, double t,
                     const double *y, double *dy)
{
    double q, dq, ps, qa, dqa;
    drive_at(dr, t, &q, &dq, &ps, &qa, &dqa);
    const double Q[2] = {q, q * qa}, dQ[2] = {dq, dq * qa + q * dqa};
    double a1s[2], a2s[2];
    for (int a = 0; a < 2; a++) {
        a1s[a] = p->a01_m2 / 2 + p->l_m * y[4 * a];
        a2s[a] = p->a02_m2 / 2 + p->l_m * y[4 * a + 1];
    }
    const double a1 = a1s[0] + a1s[1], a2 = a2s[0] + a2s[1];
    const double amin = fmin(a1s[0], a2s[0]) + fmin(a1s[1], a2s[1]);
    double p1 = 0.0;
    if (a1 > 0.0)
        p1 = ps * (1.0 - (amin > 0.0 ? (amin / a1) * (amin / a1) : 0.0));
    for (int a = 0; a < 2; a++) {
        const double m1 = p->m1_kg / Q[a], m2 = p->m2_kg / Q[a];
        const double k1 = p->k1_n_per_m * Q[a], k2 = p->k2_n_per_m * Q[a];
        const double kc = p->kc_n_per_m * Q[a];
        const double c1 = p->c1_n_per_m * Q[a], c2 = p->c2_n_per_m * Q[a];
        const double dm1 = -p->m1_kg * dQ[a] / (Q[a] * Q[a]);
        const double dm2 = -p->m2_kg * dQ[a] / (Q[a] * Q[a]);
        const double x1 = y[4 * a], x2 = y[4 * a + 1], v1 = y[4 * a + 2], v2 = y[4 * a + 3];
        const double f1 = p->l_m * p->d1_m * p1 - p->r1_kg_per_s * v1 - k1 * x1 -
                          kc * (x1 - x2) - (a1 < 0.0 ? c1 * a1 / (2 * p->l_m) : 0.0);
        const double f2 = -p->r2_kg_per_s * v2 - k2 * x2 - kc * (x2 - x1) -
                          (a2 < 0.0 ? c2 * a2 / (2 * p->l_m) : 0.0);
        dy[4 * a] = v1;
        dy[4 * a + 1] = v2;
        dy[4 * a + 2] = (f1 - v1 * dm1) / m1;
        dy[4 * a + 3] = (f2 - v2 * dm2) / m2;
    }
}

/* Integrates as gls_simulate is specified (SPEC §2: warm-up from y0,
 * sps steps a sample, time 0 after the warm-up), the lower and upper
 * edges per side into e (4 n: left lower, left upper, right ...). */
static void spec_simulate(const gls_model_params *p, const drive_fn *dr,
                          const gls_simulate_options *o, double *e, size_t n)
{
    const unsigned sps = gls_simulate_steps_per_sample(o);
    const double h = 1.0 / (o->fs_hz * sps);
    const long warm = lround(o->warmup_s * o->fs_hz) * (long)sps;
    double y[8], k1[8], k2[8], k3[8], k4[8], yt[8];
    memcpy(y, o->y0, sizeof y);
    long step = -warm;
    for (size_t k = 0; k < n; k++) {
        const long until = (long)k * (long)sps;
        for (; step < until; step++) {
            const double t = (double)step * h;
            spec_rhs(p, dr, t, y, k1);
            for (int i = 0; i < 8; i++) yt[i] = y[i] + h / 2 * k1[i];
            spec_rhs(p, dr, t + h / 2, yt, k2);
            for (int i = 0; i < 8; i++) yt[i] = y[i] + h / 2 * k2[i];
            spec_rhs(p, dr, t + h / 2, yt, k3);
            for (int i = 0; i < 8; i++) yt[i] = y[i] + h * k3[i];
            spec_rhs(p, dr, t + h, yt, k4);
            for (int i = 0; i < 8; i++)
                y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        }
        for (int a = 0; a < 2; a++) {
            e[(size_t)(2 * a) * n + k] = fmax(0.0, p->a01_m2 / (2 * p->l_m) + y[4 * a]);
            e[(size_t)(2 * a + 1) * n + k] = fmax(0.0, p->a02_m2 / (2 * p->l_m) + y[4 * a + 1]);
        }
    }
}

/* The largest difference of out's edges from e over their largest value. */
static double edge_dev(const gls_simulate_output *out, const double *e, size_t n)
{
    double dev = 0.0, big = 0.0;
    for (int a = 0; a < 2; a++) {
        for (size_t k = 0; k < n; k++) {
            dev = fmax(dev, fabs(out->edge_m[a][k] - e[(size_t)(2 * a) * n + k]));
            dev = fmax(dev, fabs(out->edge2_m[a][k] - e[(size_t)(2 * a + 1) * n + k]));
            big = fmax(big, fmax(e[(size_t)(2 * a) * n + k], e[(size_t)(2 * a + 1) * n + k]));
        }
    }
    return big > 0.0 ? dev / big : INFINITY;
}

/* The largest difference between two outputs' every column, over their
 * largest value. */
static double output_dev(const gls_simulate_output *a, const gls_simulate_output *b)
{
    const double *ca[] = {a->edge_m[0], a->edge_m[1], a->edge2_m[0], a->edge2_m[1],
                          a->a1_m2, a->a2_m2, a->amin_m2, a->flow_m3_per_s, a->q, a->ps_pa};
    const double *cb[] = {b->edge_m[0], b->edge_m[1], b->edge2_m[0], b->edge2_m[1],
                          b->a1_m2, b->a2_m2, b->amin_m2, b->flow_m3_per_s, b->q, b->ps_pa};
    if (a->n != b->n)
        return INFINITY;
    double worst = 0.0;
    for (size_t c = 0; c < sizeof ca / sizeof ca[0]; c++) {
        double dev = 0.0, big = 0.0;
        for (size_t k = 0; k < a->n; k++) {
            dev = fmax(dev, fabs(ca[c][k] - cb[c][k]));
            big = fmax(big, fabs(ca[c][k]));
        }
        if (big > 0.0)
            worst = fmax(worst, dev / big);
        else if (dev > 0.0)
            worst = INFINITY;
    }
    return worst;
}

/* Every tissue parameter and Ps divided by s (SPEC §1, "Scale"). */
static gls_model_params scaled(gls_model_params p, double s)
{
    p.m1_kg /= s, p.m2_kg /= s, p.k1_n_per_m /= s, p.k2_n_per_m /= s;
    p.kc_n_per_m /= s, p.c1_n_per_m /= s, p.c2_n_per_m /= s;
    p.r1_kg_per_s /= s, p.r2_kg_per_s /= s;
    return p;
}

int main(void)
{
    gsl_set_error_handler_off();
    gls_diag d;
    const gls_model_params std = gls_model_params_standard();
    gls_simulate_options o = gls_simulate_default_options();
    o.duration_s = 0.3;
    o.warmup_s = 0.05;
    const size_t n = gls_simulate_samples(&o);
    double *e = malloc(4 * n * sizeof *e);

    /* A glide through knots (a Steffen spline of Q, Ps and a moving
     * q_asym), as the inversion simulates. dQ/dt jumps at the first and
     * the last knot and at a ramp's ends: a stage time a rounding either
     * side of such a kink sees another rate, and the two integrations
     * count their times differently; so no kink is on a step's time. */
    enum { NK = 14 };
    double kt[NK], kq[NK], kps[NK], kqa[NK];
    for (int k = 0; k < NK; k++) {
        kt[k] = 0.0123457 + 0.025 * k;
        const double u = 0.5 - 0.5 * cos(M_PI * kt[k] / 0.325);
        kq[k] = 1.0 + u;
        kps[k] = (8.0 + 7.0 * u) * GLS_PA_PER_CMH2O;
        kqa[k] = 0.85 + 0.02 * k;
    }
    drive_fn knots = {1, 0, 0, 0, 0, 0, 0, NK, kt, kq, kps, kqa, NULL, NULL, NULL};
    knots.iq = gsl_interp_alloc(gsl_interp_steffen, NK);
    knots.ips = gsl_interp_alloc(gsl_interp_steffen, NK);
    knots.iqa = gsl_interp_alloc(gsl_interp_steffen, NK);
    gsl_interp_init(knots.iq, kt, kq, NK);
    gsl_interp_init(knots.ips, kt, kps, NK);
    gsl_interp_init(knots.iqa, kt, kqa, NK);
    gls_schedule *sk = NULL;
    gls_schedule_alloc_knots(&sk, NK, kt, kq, kps, kqa, &d);

    /* 1. The single run against the SPEC's equations. */
    {
        struct {
            const char *what;
            gls_model_params p;
            drive_fn dr;
        } cases[] = {
            {"asymmetric (q_asym 0.8), constant", std,
             {0, 0.3, 1.2, 1.2, 10 * GLS_PA_PER_CMH2O, 10 * GLS_PA_PER_CMH2O, 0.8,
              0, NULL, NULL, NULL, NULL, NULL, NULL, NULL}},
            {"asymmetric, Q and Ps ramps", std,
             {0, 0.2123457, 1.2, 2.4, 10 * GLS_PA_PER_CMH2O, 16 * GLS_PA_PER_CMH2O, 0.8,
              0, NULL, NULL, NULL, NULL, NULL, NULL, NULL}},
            {"glide through knots, q_asym moving", std, knots},
        };
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            gls_schedule *s = sk;
            if (!cases[c].dr.knots)
                gls_schedule_alloc_ramp(&s, cases[c].dr.dur, cases[c].dr.q0,
                                        cases[c].dr.q1, cases[c].dr.ps0,
                                        cases[c].dr.ps1, cases[c].dr.qa,
                                        GLS_RAMP_LINEAR, &d);
            /* A ramp starts at t = 0: no warm-up then (its kink). */
            gls_simulate_options oc = o;
            if (!cases[c].dr.knots)
                oc.warmup_s = 0.0;
            gls_simulate_output *out = NULL;
            gls_simulate_output_alloc(&out, n);
            const gls_status st = gls_simulate(&cases[c].p, s, &oc, out, NULL, &d);
            spec_simulate(&cases[c].p, &cases[c].dr, &oc, e, n);
            const double dev = edge_dev(out, e, n);
            CHECK(st == GLS_OK && dev <= 1e-12,
                  "%s: the SPEC's equations, integrated here, agree to %.2g of "
                  "the largest edge (bar 1e-12)", cases[c].what, dev);
            gls_simulate_output_free(out);
            if (s != sk)
                gls_schedule_free(s);
        }
        /* Unequal and pressed rest openings, tissue scaled by 2 (and Ps
         * with it: the trajectory is the same, SPEC §1). */
        gls_model_params pr = scaled(std, 2.0);
        pr.a01_m2 = -1e-6;
        pr.a02_m2 = -0.5e-6;
        drive_fn half = knots;
        double kps2[NK];
        for (int k = 0; k < NK; k++)
            kps2[k] = kps[k] / 2.0;
        half.ps = kps2;
        gsl_interp *ips2 = gsl_interp_alloc(gsl_interp_steffen, NK);
        gsl_interp_init(ips2, kt, kps2, NK);
        half.ips = ips2;
        gls_schedule *s2 = NULL;
        gls_schedule_alloc_knots(&s2, NK, kt, kq, kps2, kqa, &d);
        gls_simulate_options op = o;
        op.y0[GLS_IDX(0, GLS_STATE_X1)] = op.y0[GLS_IDX(1, GLS_STATE_X1)] = 2e-4;
        gls_simulate_output *out = NULL;
        gls_simulate_output_alloc(&out, n);
        const gls_status st = gls_simulate(&pr, s2, &op, out, NULL, &d);
        spec_simulate(&pr, &half, &op, e, n);
        const double dev = edge_dev(out, e, n);
        CHECK(st == GLS_OK && dev <= 1e-12,
              "pressed rest (a01 -1, a02 -0.5 mm^2), tissue and Ps halved: "
              "agrees to %.2g (bar 1e-12)", dev);
        gls_simulate_output_free(out);
        gls_schedule_free(s2);
        gsl_interp_free(ips2);
    }

    /* 2. Batches: every lane equal to its own run. Lane i differs in Q,
     * Ps, q_asym (ramps or the glide), rest openings and scale. */
    {
        enum { K = 11 };
        gls_model_params p[K];
        gls_schedule *s[K];
        gls_simulate_output *out[K], *one = NULL;
        for (int i = 0; i < K; i++) {
            p[i] = scaled(std, 1.0 + 0.25 * (i % 4));
            p[i].a01_m2 = (1.0 + 0.5 * i) * 1e-6;
            p[i].a02_m2 = p[i].a01_m2 * (i % 3 == 0 ? 1.0 : 0.7);
            const double sc = 1.0 + 0.25 * (i % 4);
            if (i % 2 == 0) {
                s[i] = NULL;
                gls_schedule_alloc_ramp(&s[i], 0.3, 1.0 + 0.1 * i, 1.5 + 0.1 * i,
                                        (8 + i) * GLS_PA_PER_CMH2O / sc,
                                        (12 + i) * GLS_PA_PER_CMH2O / sc,
                                        0.8 + 0.04 * i, GLS_RAMP_LINEAR, &d);
            } else if (i % 4 == 1) {
                s[i] = NULL;
                gls_schedule_alloc_ramp(&s[i], 0.3, 1.1, 1.1, 9 * GLS_PA_PER_CMH2O / sc,
                                        9 * GLS_PA_PER_CMH2O / sc, 1.0 + 0.02 * i,
                                        GLS_RAMP_LINEAR, &d);
            } else {
                s[i] = NULL;
                double ps_i[NK];
                for (int k = 0; k < NK; k++)
                    ps_i[k] = kps[k] / sc;
                gls_schedule_alloc_knots(&s[i], NK, kt, kq, ps_i, kqa, &d);
            }
            out[i] = NULL;
            gls_simulate_output_alloc(&out[i], n);
        }
        gls_simulate_output_alloc(&one, n);
        const size_t sizes[] = {3, 8, K};
        for (size_t b = 0; b < 3; b++) {
            const size_t k = sizes[b];
            gls_status lane[K];
            gls_simulate_stats st_b;
            const gls_status st = gls_simulate_batch(k, p, (const gls_schedule *const *)s,
                                                     &o, out, lane, &st_b, &d);
            double worst = 0.0;
            size_t exact = 0, ok = 0;
            unsigned long long steps = 0;
            for (size_t i = 0; i < k; i++) {
                gls_simulate_stats st1;
                const gls_status s1 = gls_simulate(&p[i], s[i], &o, one, &st1, &d);
                steps += st1.work.steps;
                ok += s1 == GLS_OK && lane[i] == GLS_OK;
                const double dev = output_dev(one, out[i]);
                worst = fmax(worst, dev);
                exact += dev == 0.0;
            }
            CHECK(st == GLS_OK && ok == k && worst <= 1e-12,
                  "batch of %zu: every lane equals its own run to %.2g (bar "
                  "1e-12; %zu of %zu bit for bit)", k, worst, exact, k);
            CHECK(st_b.work.steps == steps, "batch of %zu counts %llu steps, the "
                  "single runs %llu", k, st_b.work.steps, steps);
        }

        /* The smoothed step runs the lanes one by one: the same numbers. */
        gls_simulate_options os = o;
        os.theta = GLS_THETA_SMOOTH;
        gls_status st = gls_simulate_batch(3, p, (const gls_schedule *const *)s, &os,
                                           out, NULL, NULL, &d);
        gls_simulate(&p[2], s[2], &os, one, NULL, &d);
        CHECK(st == GLS_OK && output_dev(one, out[2]) == 0.0,
              "smoothed step: a batch's lane is its own run");

        /* Bad calls. */
        CHECK(gls_simulate_batch(0, p, (const gls_schedule *const *)s, &o, out, NULL,
                                 NULL, &d) == GLS_ERANGE,
              "a batch of none is refused: %s", d.message);
        gls_model_params bad[2] = {p[0], p[1]};
        bad[1].m1_kg = -1.0;
        CHECK(gls_simulate_batch(2, bad, (const gls_schedule *const *)s, &o, out, NULL,
                                 NULL, &d) == GLS_ERANGE,
              "a negative mass in one set is refused: %s", d.message);
        gls_simulate_options ob = o;
        ob.fs_hz = -1.0;
        CHECK(gls_simulate_batch(2, p, (const gls_schedule *const *)s, &ob, out, NULL,
                                 NULL, &d) == GLS_ERANGE,
              "bad shared options are refused: %s", d.message);
        gls_simulate_output *small = NULL;
        gls_simulate_output_alloc(&small, 10);
        gls_simulate_output *outs_small[2] = {out[0], small};
        CHECK(gls_simulate_batch(2, p, (const gls_schedule *const *)s, &o, outs_small,
                                 NULL, NULL, &d) == GLS_ERANGE,
              "an output too short is refused: %s", d.message);
        gls_simulate_output_free(small);
        for (int i = 0; i < K; i++) {
            gls_schedule_free(s[i]);
            gls_simulate_output_free(out[i]);
        }
        gls_simulate_output_free(one);
    }

    /* 2b. Every build of the lane kernel this processor runs, on the
     * batch integrator itself: each lane's state after every sample equal
     * to gls_rk4's. */
    {
        enum { K = 8 };
        gls_model_params p[K];
        gls_schedule *s[K];
        double y0[K][GLS_STATE_DIM];
        for (int i = 0; i < K; i++) {
            p[i] = scaled(std, 1.0 + 0.3 * (i % 3));
            p[i].a01_m2 = (2.0 + 0.5 * i) * 1e-6;
            p[i].a02_m2 = (i % 2 ? 0.6 : 1.0) * p[i].a01_m2;
            s[i] = NULL;
            double ps_i[NK];
            for (int k = 0; k < NK; k++)
                ps_i[k] = kps[k] / (1.0 + 0.3 * (i % 3)) * (1.0 + 0.02 * i);
            if (i % 3 == 2)
                gls_schedule_alloc_ramp(&s[i], 0.2, 1.1, 1.1, ps_i[0], ps_i[0], 0.9,
                                        GLS_RAMP_LINEAR, &d);
            else
                gls_schedule_alloc_knots(&s[i], NK, kt, kq, ps_i, kqa, &d);
            memset(y0[i], 0, sizeof y0[i]);
            y0[i][GLS_IDX(0, GLS_STATE_X1)] = y0[i][GLS_IDX(1, GLS_STATE_X1)] = 1e-4 * (1 + i);
        }
        const double h = 1.0 / (4000.0 * 25);
        for (int isa = GLS__ISA_PORTABLE; isa <= gls__rk4_batch_isa_best(); isa++) {
            for (size_t k = 3; k <= K; k += K - 3) {
                gls__rk4_batch *b = NULL;
                gls_rk4 *one[K];
                gls__rk4_batch_alloc(&b, k, p, (const gls_schedule *const *)s, 1, h, &d);
                gls__rk4_batch_set_isa(b, isa);
                gls__rk4_batch_reset(b, -0.01, y0[0], GLS_STATE_DIM);
                for (size_t i = 0; i < k; i++) {
                    one[i] = NULL;
                    gls_rk4_alloc(&one[i], &p[i], s[i], GLS_THETA_HARD, 1, h, &d);
                    gls_rk4_reset(one[i], -0.01, y0[i]);
                }
                double worst = 0.0;
                int bad = 0;
                for (int sample = 0; sample < 1300; sample++) {
                    gls__rk4_batch_advance(b, 25);
                    for (size_t i = 0; i < k; i++) {
                        double yb[GLS_STATE_DIM];
                        bad += gls__rk4_batch_state(b, i, yb) != GLS_OK;
                        bad += gls_rk4_advance(one[i], 25) != GLS_OK;
                        const double *ys = gls_rk4_state(one[i]);
                        for (int j = 0; j < GLS_STATE_DIM; j++)
                            worst = fmax(worst, fabs(yb[j] - ys[j]) /
                                                    (j % 4 < 2 ? 1e-3 : 1.0));
                    }
                }
                CHECK(!bad && worst == 0.0 && gls__rk4_batch_isa(b) == isa &&
                          fabs(gls__rk4_batch_time(b) - gls_rk4_time(one[0])) < 1e-15,
                      "kernel build %d, %zu lanes: every lane's state equals "
                      "gls_rk4's at every sample (largest difference %.2g)", isa, k,
                      worst);
                for (size_t i = 0; i < k; i++)
                    gls_rk4_free(one[i]);
                gls__rk4_batch_free(b);
            }
        }
        for (int i = 0; i < K; i++)
            gls_schedule_free(s[i]);
    }

    /* 3. One lane blows up (Q = 40 at a 250 us step, beyond RK4's
     * stability), the others run on and equal their own runs. */
    {
        gls_schedule *s[3] = {NULL, NULL, NULL};
        gls_schedule_alloc_ramp(&s[0], 1, 1.0, 1.0, 800, 800, 1, GLS_RAMP_LINEAR, &d);
        gls_schedule_alloc_ramp(&s[1], 1, 40, 40, 800, 800, 1, GLS_RAMP_LINEAR, &d);
        gls_schedule_alloc_ramp(&s[2], 1, 1.2, 1.2, 900, 900, 0.9, GLS_RAMP_LINEAR, &d);
        gls_model_params p[3] = {std, std, std};
        gls_simulate_options ob = gls_simulate_default_options();
        ob.fs_hz = 4000;
        ob.steps_per_sample = 1;
        ob.duration_s = 0.2;
        const size_t nb = gls_simulate_samples(&ob);
        gls_simulate_output *out[3], *one = NULL;
        for (int i = 0; i < 3; i++) {
            out[i] = NULL;
            gls_simulate_output_alloc(&out[i], nb);
        }
        gls_simulate_output_alloc(&one, nb);
        gls_status lane[3];
        gls_diag_clear(&d);
        const gls_status st = gls_simulate_batch(3, p, (const gls_schedule *const *)s,
                                                 &ob, out, lane, NULL, &d);
        CHECK(st == GLS_EDIVERGE && lane[1] == GLS_EDIVERGE && lane[0] == GLS_OK &&
                  lane[2] == GLS_OK && strstr(d.message, "lane 1") != NULL,
              "the blown-up lane alone fails: %s", d.message);
        gls_simulate(&p[2], s[2], &ob, one, NULL, &d);
        CHECK(output_dev(one, out[2]) == 0.0, "the others run on, unchanged");
        for (int i = 0; i < 3; i++) {
            gls_schedule_free(s[i]);
            gls_simulate_output_free(out[i]);
        }
        gls_simulate_output_free(one);
    }

    gls_schedule_free(sk);
    gsl_interp_free(knots.iq);
    gsl_interp_free(knots.ips);
    gsl_interp_free(knots.iqa);
    free(e);
    return tu_finish();
}
