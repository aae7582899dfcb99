/* glissando — time-dependent model inputs Q(t), Ps(t), q_asym(t).
 *
 * A schedule is either a set of knots, interpolated by GSL's monotone
 * (Steffen) cubic spline and held constant outside the knots (SPEC §2), or
 * an analytic ramp from a start to an end value over a duration. Its
 * derivative dQ/dt feeds the dm/dt term of the model. */
#ifndef GLISSANDO_SCHEDULE_H
#define GLISSANDO_SCHEDULE_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gls_schedule gls_schedule;

typedef enum {
    GLS_RAMP_LINEAR = 0, /* straight line from start to end value */
    GLS_RAMP_COSINE = 1  /* raised cosine: zero slope at both ends */
} gls_ramp;

/* Values of a schedule at one instant. */
typedef struct {
    double q, dq_dt;             /* tension factor Q and dQ/dt (1/s) */
    double ps_pa;                /* subglottal pressure (Pa) */
    double q_asym, dq_asym_dt;   /* right/left ratio and its rate (1/s) */
} gls_schedule_value;

/* Allocates a knot schedule in *out from n >= 1 knots: times t_s (strictly
 * increasing), Q (> 0), ps_pa (>= 0) and q_asym (> 0; NULL means 1). The
 * arrays are copied. Returns GLS_OK, GLS_ENOMEM, or GLS_ERANGE/GLS_EINVAL
 * with the knot named in diag (1-based index in diag->line). Free with
 * gls_schedule_free. One knot gives constants, two a straight line, three
 * or more the Steffen spline. */
gls_status gls_schedule_alloc_knots(gls_schedule **out, size_t n,
                                    const double *t_s, const double *q,
                                    const double *ps_pa, const double *q_asym,
                                    gls_diag *diag);

/* Allocates an analytic ramp in *out: Q from q0 to q1 and Ps from ps0_pa to
 * ps1_pa over [0, duration_s] (constant outside), with a constant q_asym.
 * Returns GLS_OK, GLS_ENOMEM, or GLS_ERANGE with diag set. */
gls_status gls_schedule_alloc_ramp(gls_schedule **out, double duration_s,
                                   double q0, double q1, double ps0_pa,
                                   double ps1_pa, double q_asym,
                                   gls_ramp shape, gls_diag *diag);

/* Replaces the knot values of a knot schedule (same times, same count)
 * without allocating; q_asym may be NULL to keep the current values.
 * Returns GLS_EINVAL for a ramp schedule, GLS_ERANGE for a bad value. */
gls_status gls_schedule_update(gls_schedule *s, const double *q,
                               const double *ps_pa, const double *q_asym,
                               gls_diag *diag);

/* Frees s; NULL is allowed. */
void gls_schedule_free(gls_schedule *s);

/* Evaluates s at t_s. *cursor is the caller's search hint (start it at 0;
 * forward sweeps in time then cost O(1)); it may be NULL. */
void gls_schedule_eval(const gls_schedule *s, double t_s, size_t *cursor,
                       gls_schedule_value *v);

/* Evaluates s at t_s and returns the model drive: Q_L = Q, Q_R = Q q_asym,
 * with their derivatives. */
void gls_schedule_drive(const gls_schedule *s, double t_s, size_t *cursor,
                        gls_drive *d);

/* Returns non-zero if s has the same values at every time. */
int gls_schedule_is_constant(const gls_schedule *s);

/* Returns the time (s) after which s is constant: the last knot's time, or
 * the ramp's duration. */
double gls_schedule_end_s(const gls_schedule *s);

/* Returns the number of knots (0 for a ramp). */
size_t gls_schedule_knots(const gls_schedule *s);

/* Returns a short description ("ramp linear", "knots 42") for metadata. */
const char *gls_schedule_kind(const gls_schedule *s);

/* Returns the parsed ramp name in *shape: "linear" or "cosine". Returns
 * GLS_EINVAL for anything else. */
gls_status gls_schedule_ramp_parse(const char *name, gls_ramp *shape);

#ifdef __cplusplus
}
#endif

#endif
