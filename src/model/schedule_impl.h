/* Private: a schedule as one polynomial over a stretch of time, so that
 * the integrator evaluates the drive at its stage times without a search
 * (rk4.c, rk4_batch.c). */
#ifndef GLS_MODEL_SCHEDULE_IMPL_H
#define GLS_MODEL_SCHEDULE_IMPL_H

#include <stddef.h>

#include "glissando/schedule.h"

/* Q, Ps and q_asym over a stretch: channel c at time t is
 * k[c][0] + x (k[c][1] + x (k[c][2] + x k[c][3])), x = t - t_ref, its
 * derivative the polynomial's (evaluated as gls_schedule_eval does:
 * rk4_lanes.h, gls__lanes_piece_drive). */
typedef struct {
    double t_ref;
    double k[3][4];
} gls__schedule_piece;

/* Sets *piece to the polynomial that gives s over [t_lo, t_hi] and
 * returns 1, or returns 0 where no single polynomial does (a knot with a
 * jump of the derivative inside, a cosine ramp): then evaluate each time
 * with gls_schedule_drive. cursor as in gls_schedule_eval. */
int gls__schedule_piece_get(const gls_schedule *s, double t_lo, double t_hi,
                            size_t *cursor, gls__schedule_piece *piece);

#endif
