/* Private: up to GLS__LANES simulations at one rate advanced together in
 * SIMD lanes (rk4_lanes.h's kernel; AVX2 where the processor has it,
 * chosen at run time, else the portable build of the same source). Each
 * lane's trajectory equals the single integrator's (gls_rk4 with the hard
 * step) bit for bit. Used by gls_simulate_batch and the inversion. */
#ifndef GLS_MODEL_RK4_BATCH_H
#define GLS_MODEL_RK4_BATCH_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/schedule.h"
#include "glissando/status.h"

typedef struct gls__rk4_batch gls__rk4_batch;

/* Allocates a batch of k (1 to GLS__LANES) lanes in *out: lane i is model
 * p[i] under schedule s[i] (borrowed, as in gls_rk4_alloc), hard Theta,
 * with the v dm/dt term if mass_rate is non-zero, step h_s. Every lane
 * starts at t = 0, y = 0: call gls__rk4_batch_reset. Returns GLS_OK,
 * GLS_ENOMEM or GLS_ERANGE (diag names the lane and what). Free with
 * gls__rk4_batch_free. */
gls_status gls__rk4_batch_alloc(gls__rk4_batch **out, size_t k,
                                const gls_model_params *p,
                                const gls_schedule *const *s, int mass_rate,
                                double h_s, gls_diag *diag);
void gls__rk4_batch_free(gls__rk4_batch *b);

/* Number of lanes. */
size_t gls__rk4_batch_lanes(const gls__rk4_batch *b);

/* Replaces lane's model and schedule (checked as in gls_rk4_alloc);
 * takes effect at the next gls__rk4_batch_reset. */
gls_status gls__rk4_batch_set_lane(gls__rk4_batch *b, size_t lane,
                                   const gls_model_params *p, const gls_schedule *s,
                                   gls_diag *diag);

/* Sets the time t_s and every lane's state: lane i from y + i * stride
 * (GLS_STATE_DIM values; stride 0: all lanes from the same y). */
void gls__rk4_batch_reset(gls__rk4_batch *b, double t_s, const double *y,
                          size_t stride);

/* Advances every lane by nsteps steps. */
void gls__rk4_batch_advance(gls__rk4_batch *b, unsigned long nsteps);

/* Lane's state into y (GLS_STATE_DIM values, GLS_IDX layout); returns
 * GLS_OK, or GLS_EDIVERGE if it is not finite or a displacement exceeds
 * 1 m (gls_rk4_advance's test). */
gls_status gls__rk4_batch_state(const gls__rk4_batch *b, size_t lane, double *y);

/* The current time (s). */
double gls__rk4_batch_time(const gls__rk4_batch *b);

/* The kernel's builds, in order of preference. */
enum { GLS__ISA_PORTABLE = 0, GLS__ISA_AVX2 = 1, GLS__ISA_AVX512 = 2 };

/* The best build this processor runs. */
int gls__rk4_batch_isa_best(void);

/* The build b runs (the best, unless set). */
int gls__rk4_batch_isa(const gls__rk4_batch *b);

/* Makes b run build isa, or the best below it that the processor has
 * (for tests and benchmarks: every build gives the same numbers). */
void gls__rk4_batch_set_isa(gls__rk4_batch *b, int isa);

#endif
