/* Forward simulation driver (see glissando/simulate.h). */
#include "glissando/simulate.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model/rk4_batch.h"
#include "model/rk4_lanes.h"

enum { N_COLUMNS = 12 };

gls_simulate_options gls_simulate_default_options(void)
{
    gls_simulate_options o;
    memset(&o, 0, sizeof o);
    o.fs_hz = 4000.0;
    o.steps_per_sample = 0;
    o.duration_s = 0.5;
    o.warmup_s = 0.0;
    o.theta = GLS_THETA_HARD;
    o.mass_rate_term = 1;
    /* Rest is an exact equilibrium for a01 = a02 (SPEC §1): start open. */
    o.y0[GLS_IDX(GLS_SIDE_LEFT, GLS_STATE_X1)] = 1e-4;
    o.y0[GLS_IDX(GLS_SIDE_RIGHT, GLS_STATE_X1)] = 1e-4;
    return o;
}

unsigned gls_simulate_default_steps_per_sample(double fs_hz)
{
    const double n = ceil(1.0 / (fs_hz * GLS_SIMULATE_MAX_DEFAULT_STEP_S) - 1e-9);
    /* Past UINT_MAX (fs below 1e-4 Hz) the cast would be undefined; such a
     * rate is refused by gls_simulate_options_check's work bound. */
    return !(n >= 1.0) ? 1u : n >= (double)UINT_MAX ? UINT_MAX : (unsigned)n;
}

unsigned gls_simulate_steps_per_sample(const gls_simulate_options *o)
{
    return o->steps_per_sample ? o->steps_per_sample
                               : gls_simulate_default_steps_per_sample(o->fs_hz);
}

gls_status gls_simulate_options_check(const gls_simulate_options *o, gls_diag *diag)
{
    if (!isfinite(o->fs_hz) || o->fs_hz <= 0.0 || o->fs_hz > 1e7) {
        gls_diag_set(diag, "sampling rate %g Hz must be > 0 and <= 1e7", o->fs_hz);
        return GLS_ERANGE;
    }
    if (!isfinite(o->duration_s) || o->duration_s <= 0.0) {
        gls_diag_set(diag, "duration %g s must be > 0", o->duration_s);
        return GLS_ERANGE;
    }
    if (!isfinite(o->warmup_s) || o->warmup_s < 0.0) {
        gls_diag_set(diag, "warm-up %g s must be >= 0", o->warmup_s);
        return GLS_ERANGE;
    }
    const double samples = o->duration_s * o->fs_hz;
    const double steps = (samples + o->warmup_s * o->fs_hz) *
                         (double)gls_simulate_steps_per_sample(o);
    if (samples < 0.5 || samples > GLS_SIMULATE_MAX_SAMPLES) {
        gls_diag_set(diag, "duration %g s at %g Hz gives %.0f samples: "
                     "need 1 to %.0e", o->duration_s, o->fs_hz, samples,
                     GLS_SIMULATE_MAX_SAMPLES);
        return GLS_ERANGE;
    }
    if (!(steps <= GLS_SIMULATE_MAX_STEPS)) {
        gls_diag_set(diag, "%g s (warm-up %g s included) at %g RK4 steps per "
                     "second is %.3g steps, beyond the limit of %.0e (about "
                     "3 minutes)", o->duration_s + o->warmup_s, o->warmup_s,
                     o->fs_hz * (double)gls_simulate_steps_per_sample(o), steps,
                     GLS_SIMULATE_MAX_STEPS);
        return GLS_ERANGE;
    }
    for (int i = 0; i < GLS_STATE_DIM; i++) {
        if (!isfinite(o->y0[i])) {
            gls_diag_set(diag, "initial state is not finite");
            return GLS_ERANGE;
        }
    }
    return GLS_OK;
}

size_t gls_simulate_samples(const gls_simulate_options *o)
{
    return (size_t)llround(o->duration_s * o->fs_hz);
}

gls_status gls_simulate_output_alloc(gls_simulate_output **out, size_t n)
{
    *out = NULL;
    if (n == 0 || n > SIZE_MAX / (sizeof(double) * N_COLUMNS) - 1)
        return GLS_ERANGE;
    gls_simulate_output *o = malloc(sizeof *o + n * N_COLUMNS * sizeof(double));
    if (!o)
        return GLS_ENOMEM;
    double *base = (double *)(o + 1);
    double **cols[N_COLUMNS] = {
        &o->t_s,     &o->edge_m[0], &o->edge_m[1], &o->edge2_m[0],
        &o->edge2_m[1], &o->a1_m2,  &o->a2_m2,     &o->amin_m2,
        &o->flow_m3_per_s, &o->q,   &o->ps_pa,     NULL,
    };
    for (size_t c = 0; c < N_COLUMNS && cols[c]; c++)
        *cols[c] = base + c * n;
    o->n = n;
    o->fs_hz = 0.0;
    *out = o;
    return GLS_OK;
}

void gls_simulate_output_free(gls_simulate_output *o) { free(o); }

/* Sample k (time t) of out from state y at model time t_model. */
static void record(const gls_model_params *p, const gls_schedule *s,
                   gls_theta theta, const double *y, double t_model, size_t *cursor,
                   gls_simulate_output *out, size_t k, double t)
{
    gls_schedule_value v;
    gls_schedule_eval(s, t_model, cursor, &v);
    out->t_s[k] = t;
    for (int a = 0; a < 2; a++) {
        out->edge_m[a][k] = gls_model_edge_m(p, y[GLS_IDX(a, GLS_STATE_X1)]);
        out->edge2_m[a][k] = gls_model_edge2_m(p, y[GLS_IDX(a, GLS_STATE_X2)]);
    }
    const gls_areas ar = gls_model_areas(p, y);
    out->a1_m2[k] = ar.a1_m2;
    out->a2_m2[k] = ar.a2_m2;
    out->amin_m2[k] = ar.amin_m2;
    out->flow_m3_per_s[k] = gls_model_flow(p, theta, v.ps_pa, y);
    out->q[k] = v.q;
    out->ps_pa[k] = v.ps_pa;
}

gls_status gls_simulate(const gls_model_params *p, const gls_schedule *s,
                        const gls_simulate_options *o, gls_simulate_output *out,
                        gls_simulate_stats *stats, gls_diag *diag)
{
    gls_status st = gls_simulate_options_check(o, diag);
    if (st != GLS_OK)
        return st;
    const size_t n = gls_simulate_samples(o);
    if (out->n < n) {
        gls_diag_set(diag, "output holds %zu samples, need %zu", out->n, n);
        return GLS_ERANGE;
    }
    const unsigned sps = gls_simulate_steps_per_sample(o);
    const double h = 1.0 / (o->fs_hz * (double)sps);
    gls_rk4 *r = NULL;
    st = gls_rk4_alloc(&r, p, s, o->theta, o->mass_rate_term, h, diag);
    if (st != GLS_OK)
        return st;

    const unsigned long long warm_steps =
        (unsigned long long)llround(o->warmup_s * o->fs_hz) * sps;
    gls_rk4_reset(r, -(double)warm_steps * h, o->y0);
    /* Warm-up in chunks of one sample, so a blow-up is caught near where
     * it happens. */
    for (unsigned long long i = 0; i < warm_steps && st == GLS_OK; i += sps)
        st = gls_rk4_advance(r, sps);
    size_t cursor = 0;
    const size_t every = n / 100 + 1;
    for (size_t k = 0; k < n && st == GLS_OK; k++) {
        if (o->progress && k % every == 0)
            o->progress(o->progress_user, (double)k / (double)n);
        if (k > 0)
            st = gls_rk4_advance(r, sps);
        if (st == GLS_OK)
            record(p, s, o->theta, gls_rk4_state(r), gls_rk4_time(r), &cursor, out, k,
                   (double)k / o->fs_hz);
    }
    if (st == GLS_EDIVERGE)
        gls_diag_set(diag, "the model blew up (non-finite or absurd state) at "
                     "model time %.6f s; check Q and Ps", gls_rk4_time(r));
    out->n = n;
    out->fs_hz = o->fs_hz;
    if (stats) {
        stats->steps_per_sample = sps;
        stats->rate_hz = o->fs_hz * (double)sps;
        stats->step_s = h;
        stats->work = gls_rk4_get_stats(r);
    }
    gls_rk4_free(r);
    return st;
}

/* One batch of k <= GLS__LANES lanes of gls_simulate_batch. */
static gls_status simulate_lanes(size_t k, const gls_model_params *p,
                                 const gls_schedule *const *s,
                                 const gls_simulate_options *o,
                                 gls_simulate_output *const *out, gls_status *status,
                                 double done, double share, gls_diag *diag)
{
    const size_t n = gls_simulate_samples(o);
    const unsigned sps = gls_simulate_steps_per_sample(o);
    const double h = 1.0 / (o->fs_hz * (double)sps);
    gls__rk4_batch *b = NULL;
    gls_status st = gls__rk4_batch_alloc(&b, k, p, s, o->mass_rate_term, h, diag);
    if (st != GLS_OK)
        return st;
    const unsigned long long warm_steps =
        (unsigned long long)llround(o->warmup_s * o->fs_hz) * sps;
    gls__rk4_batch_reset(b, -(double)warm_steps * h, o->y0, 0);
    size_t cursor[GLS__LANES] = {0};
    int running[GLS__LANES];
    double y[GLS_STATE_DIM];
    for (size_t i = 0; i < k; i++) {
        running[i] = 1;
        status[i] = GLS_OK;
    }
    /* A lane that blows up stops being recorded (and reports the model
     * time), as gls_simulate stops; the others go on. */
    const size_t every = n / 100 + 1;
    for (unsigned long long i = 0; i < warm_steps + (unsigned long long)n * sps; i += sps) {
        const int warm = i < warm_steps;
        const size_t kk = warm ? 0 : (size_t)((i - warm_steps) / sps);
        if (!warm && o->progress && kk % every == 0)
            o->progress(o->progress_user, done + share * (double)kk / (double)n);
        if (warm || kk > 0)
            gls__rk4_batch_advance(b, sps);
        for (size_t j = 0; j < k; j++) {
            if (!running[j])
                continue;
            if (gls__rk4_batch_state(b, j, y) != GLS_OK) {
                running[j] = 0;
                status[j] = GLS_EDIVERGE;
                if (st == GLS_OK) {
                    st = GLS_EDIVERGE;
                    gls_diag_set(diag, "lane %zu: the model blew up (non-finite or "
                                 "absurd state) at model time %.6f s; check Q and Ps",
                                 j, gls__rk4_batch_time(b));
                }
                continue;
            }
            if (!warm)
                record(&p[j], s[j], GLS_THETA_HARD, y, gls__rk4_batch_time(b),
                       &cursor[j], out[j], kk, (double)kk / o->fs_hz);
        }
    }
    gls__rk4_batch_free(b);
    return st;
}

gls_status gls_simulate_batch(size_t k, const gls_model_params *p,
                              const gls_schedule *const *s,
                              const gls_simulate_options *o,
                              gls_simulate_output *const *out, gls_status *status,
                              gls_simulate_stats *stats, gls_diag *diag)
{
    if (k == 0) {
        gls_diag_set(diag, "a batch needs at least one simulation");
        return GLS_ERANGE;
    }
    gls_status st = gls_simulate_options_check(o, diag);
    if (st != GLS_OK)
        return st;
    const size_t n = gls_simulate_samples(o);
    for (size_t i = 0; i < k; i++) {
        if (out[i]->n < n) {
            gls_diag_set(diag, "output %zu holds %zu samples, need %zu", i, out[i]->n, n);
            return GLS_ERANGE;
        }
        if (!s[i]) {
            gls_diag_set(diag, "simulation %zu has no schedule", i);
            return GLS_EINVAL;
        }
        st = gls_model_params_check(&p[i], diag);
        if (st != GLS_OK)
            return st;
    }
    const unsigned sps = gls_simulate_steps_per_sample(o);
    gls_status lane_st[GLS__LANES];
    gls_status first = GLS_OK;
    unsigned long long steps = 0;
    for (size_t i0 = 0; i0 < k; i0 += GLS__LANES) {
        const size_t m = k - i0 < GLS__LANES ? k - i0 : GLS__LANES;
        gls_diag d_lanes;
        if (o->theta == GLS_THETA_SMOOTH) {
            /* The lane kernel is the hard step's: the smoothed one runs
             * each simulation on its own. */
            for (size_t j = 0; j < m; j++) {
                gls_simulate_stats one;
                lane_st[j] = gls_simulate(&p[i0 + j], s[i0 + j], o, out[i0 + j],
                                          &one, &d_lanes);
                steps += one.work.steps;
                if (lane_st[j] != GLS_OK && first == GLS_OK && diag)
                    *diag = d_lanes;
            }
        } else {
            st = simulate_lanes(m, p + i0, s + i0, o, out + i0, lane_st,
                                (double)i0 / (double)k, (double)m / (double)k, &d_lanes);
            if (st != GLS_OK && st != GLS_EDIVERGE)
                return st;
            const unsigned long long warm =
                (unsigned long long)llround(o->warmup_s * o->fs_hz) * sps;
            steps += (unsigned long long)m * (warm + (unsigned long long)(n - 1) * sps);
            if (st != GLS_OK && first == GLS_OK && diag)
                *diag = d_lanes;
        }
        for (size_t j = 0; j < m; j++) {
            out[i0 + j]->n = n;
            out[i0 + j]->fs_hz = o->fs_hz;
            if (status)
                status[i0 + j] = lane_st[j];
            if (first == GLS_OK)
                first = lane_st[j];
        }
    }
    if (stats) {
        stats->steps_per_sample = sps;
        stats->rate_hz = o->fs_hz * (double)sps;
        stats->step_s = 1.0 / (o->fs_hz * (double)sps);
        stats->work.steps = steps;
        stats->work.rhs_evals = 4ull * steps;
    }
    return first;
}

void gls_simulate_observed(const gls_simulate_output *out, int observable, int side,
                           double *x)
{
    const double *e1 = out->edge_m[side], *e2 = out->edge2_m[side];
    for (size_t k = 0; k < out->n; k++)
        x[k] = observable == GLS_OBSERVABLE_GAP ? fmin(e1[k], e2[k]) : e1[k];
}
