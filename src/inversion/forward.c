/* The inversion's forward simulation (see invert_impl.h): the model
 * through the knots, started on the first knot's limit cycle. */
#include <math.h>
#include <string.h>

#include "inversion/invert_impl.h"

/* Warm-up before t = 0, in periods of the first knot's oscillation. */
#define WARMUP_PERIODS_FIRST 30
#define WARMUP_PERIODS 6

/* Brings w->warm_rk4 onto the first knot's limit cycle, at the start
 * phase w->start_shift_s: from rest the first time (and keeps that state),
 * from the kept state afterwards. */
static gls_status warm_up(gls_invert_work *w, gls_diag *diag)
{
    const double q0 = w->q[0], ps0 = w->ps[0], qa0 = w->qa[0];
    gls_status st = gls_schedule_update(w->warm_sched, &q0, &ps0, &qa0, diag);
    if (st != GLS_OK)
        return st;
    gls_rk4_set_schedule(w->warm_rk4, w->warm_sched);
    const double period = 1.0 / gls__invert_knot_f0(w, 0);
    double y0[GLS_STATE_DIM] = {0};
    unsigned periods = WARMUP_PERIODS;
    if (w->have_limit) {
        memcpy(y0, w->y_limit, sizeof y0);
    } else {
        /* 0.1 mm open, pressed folds (a01 or a02 < 0) too, both masses,
         * so the air can start them (as simulate does; near the pressed
         * limit the rest state coexists with the oscillation, and the
         * lower mass alone open does not start it). */
        y0[GLS_IDX(0, GLS_STATE_X1)] = y0[GLS_IDX(1, GLS_STATE_X1)] =
            1e-4 + fmax(0.0, -0.5 * w->mp.a01_m2 / w->mp.l_m);
        if (w->mp.a02_m2 != w->mp.a01_m2 && fmin(w->mp.a01_m2, w->mp.a02_m2) < 0.0) {
            for (int a = 0; a < 2; a++) {
                y0[GLS_IDX(a, GLS_STATE_X1)] += 2e-4;
                y0[GLS_IDX(a, GLS_STATE_X2)] =
                    3e-4 + fmax(0.0, -0.5 * w->mp.a02_m2 / w->mp.l_m);
            }
        }
        periods = WARMUP_PERIODS_FIRST;
    }
    /* The limit cycle is periodic, so warming up longer by the shift
     * (modulo a period) advances the start phase by that much. */
    double shift = fmod(w->start_shift_s, period);
    if (shift < 0.0)
        shift += period;
    gls_rk4_reset(w->warm_rk4, 0.0, y0);
    const unsigned long base_steps = (unsigned long)lround(periods * period / w->h);
    st = gls_rk4_advance(w->warm_rk4, base_steps);
    if (st == GLS_OK && !w->have_limit) {
        memcpy(w->y_limit, gls_rk4_state(w->warm_rk4), sizeof w->y_limit);
        w->have_limit = 1;
    }
    if (st == GLS_OK)
        st = gls_rk4_advance(w->warm_rk4, (unsigned long)lround(shift / w->h));
    if (st != GLS_OK)
        gls_diag_set(diag, "the model blew up during the warm-up (Q = %g, "
                     "Ps = %g cm H2O)", q0, ps0 / GLS_PA_PER_CMH2O);
    return st;
}

/* What the recording is compared with on side a of state y: the lower
 * edge (SPEC §1), or the gap seen from above (the narrower mass). */
static double observe(const gls_invert_work *w, const double *y, int a)
{
    const double e1 = gls_model_edge_m(&w->mp, y[GLS_IDX(a, GLS_STATE_X1)]);
    if (w->o->observable != GLS_OBSERVABLE_GAP)
        return e1;
    return fmin(e1, gls_model_edge2_m(&w->mp, y[GLS_IDX(a, GLS_STATE_X2)]));
}

gls_status gls__invert_simulate(gls_invert_work *w, gls_diag *diag)
{
    gls_status st = gls_schedule_update(w->sched, w->q, w->ps, w->qa, diag);
    if (st != GLS_OK)
        return st;
    gls_rk4_set_schedule(w->rk4, w->sched);
    st = warm_up(w, diag);
    if (st != GLS_OK)
        return st;
    gls_rk4_reset(w->rk4, 0.0, gls_rk4_state(w->warm_rk4));
    w->simulations++;
    for (size_t k = 0; k < w->n_model; k++) {
        if (k > 0) {
            st = gls_rk4_advance(w->rk4, w->sps);
            if (st != GLS_OK) {
                gls_diag_set(diag, "the model blew up at model time %.6f s",
                             gls_rk4_time(w->rk4));
                return st;
            }
        }
        const double *y = gls_rk4_state(w->rk4);
        w->x_model[k] = observe(w, y, GLS_SIDE_LEFT);
        if (w->x_model_r)
            w->x_model_r[k] = observe(w, y, GLS_SIDE_RIGHT);
    }
    return GLS_OK;
}
