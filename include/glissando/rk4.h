/* glissando — the fixed-step classical Runge-Kutta integrator (RK4).
 *
 * Plan once, advance many times: a gls_rk4 holds the model constants, a
 * (borrowed) schedule, the step size and the state; it never allocates
 * after gls_rk4_alloc, so the hot loop is allocation-free. */
#ifndef GLISSANDO_RK4_H
#define GLISSANDO_RK4_H

#include "glissando/model.h"
#include "glissando/schedule.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gls_rk4 gls_rk4;

/* Counters of work done since gls_rk4_alloc (not reset by gls_rk4_reset). */
typedef struct {
    unsigned long long steps;     /* RK4 steps taken */
    unsigned long long rhs_evals; /* right-hand-side evaluations (4 a step) */
} gls_rk4_stats;

/* Allocates an integrator in *out with step h_s (s, > 0) for the model p
 * driven by schedule s (borrowed: it must outlive the integrator and not
 * change during gls_rk4_advance). mass_rate_term non-zero keeps the v dm/dt
 * term of seed Eq. 1 (the physics); zero drops it (for comparisons only).
 * The state starts at t = 0, y = 0; call gls_rk4_reset. Returns GLS_OK,
 * GLS_ENOMEM or GLS_ERANGE (diag says which argument). Free with
 * gls_rk4_free. */
gls_status gls_rk4_alloc(gls_rk4 **out, const gls_model_params *p,
                         const gls_schedule *s, gls_theta theta,
                         int mass_rate_term, double h_s, gls_diag *diag);

/* Frees r; NULL is allowed. */
void gls_rk4_free(gls_rk4 *r);

/* Sets time t_s and state y (copied). */
void gls_rk4_reset(gls_rk4 *r, double t_s, const double y[GLS_STATE_DIM]);

/* Replaces the schedule (borrowed, as in gls_rk4_alloc); call it between
 * runs when the schedule's values were updated with gls_schedule_update. */
void gls_rk4_set_schedule(gls_rk4 *r, const gls_schedule *s);

/* Replaces the model constants with p (checked as in gls_rk4_alloc; the
 * theta and mass-rate choices are kept), for example a new rest opening,
 * and folds the drive again at the current time. Returns GLS_OK or
 * GLS_ERANGE (r unchanged). */
gls_status gls_rk4_set_params(gls_rk4 *r, const gls_model_params *p,
                              gls_diag *diag);

/* Advances nsteps steps. Returns GLS_OK, or GLS_EDIVERGE if the state is
 * no longer finite (or a displacement exceeds 1 m) at the end; the time of
 * the failure is then gls_rk4_time(). */
gls_status gls_rk4_advance(gls_rk4 *r, unsigned long nsteps);

/* Returns the current state (8 values, see GLS_IDX); owned by r. */
const double *gls_rk4_state(const gls_rk4 *r);

/* Returns the current model time (s). */
double gls_rk4_time(const gls_rk4 *r);

/* Returns the step size (s). */
double gls_rk4_step(const gls_rk4 *r);

/* Returns the work counters. */
gls_rk4_stats gls_rk4_get_stats(const gls_rk4 *r);

#ifdef __cplusplus
}
#endif

#endif
