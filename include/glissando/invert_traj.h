/* glissando — inverting a trajectory as read from a file: which side (or
 * both) is fitted, the standard analyzer at the method's frames, then
 * gls_invert. What `glissando invert` does between reading the recording
 * and writing its outputs, for every caller (the program, the Python
 * package). */
#ifndef GLISSANDO_INVERT_TRAJ_H
#define GLISSANDO_INVERT_TRAJ_H

#include "glissando/invert.h"
#include "glissando/signal.h"
#include "glissando/status.h"
#include "glissando/traj.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What is fitted. */
typedef enum {
    GLS_INVERT_SIDE_AUTO = -1, /* both sides jointly when the trajectory has
                                  both and the method fits both (fast);
                                  else the left side when there, else the
                                  right */
    GLS_INVERT_SIDE_LEFT = 0,  /* the left side, symmetric model */
    GLS_INVERT_SIDE_RIGHT = 1, /* the right side, symmetric model */
    GLS_INVERT_SIDE_MEAN = 2,  /* the mean of both sides, symmetric model */
    GLS_INVERT_SIDE_BOTH = 3   /* both sides jointly (Q, q_asym, Ps) */
} gls_invert_side;

/* Returns "left", "right", "mean" or "both" (the parameter table's side=),
 * or NULL for GLS_INVERT_SIDE_AUTO and values out of range. */
const char *gls_invert_side_name(gls_invert_side side);

/* Sets *side to the side named name ("left", "right", "mean", "both").
 * Returns GLS_OK or GLS_EINVAL. */
gls_status gls_invert_side_parse(const char *name, gls_invert_side *side);

/* Where gls_invert_traj stopped, for a caller's hint. */
typedef enum {
    GLS_INVERT_STAGE_NONE = 0,  /* no failure */
    GLS_INVERT_STAGE_INPUT,     /* t fails gls_traj_check */
    GLS_INVERT_STAGE_SIDE,      /* the trajectory lacks the side asked for */
    GLS_INVERT_STAGE_ANALYSIS,  /* the analysis settings cannot work with
                                   the recording (its rate or length) */
    GLS_INVERT_STAGE_FIT        /* gls_invert failed */
} gls_invert_stage;

/* Inverts t with method options o (NULL: defaults) and analysis settings
 * analysis (NULL: defaults; hop_s = 0 means the method's frame hop,
 * gls_invert_method_hop_s), fitting side. *out is the result (free with
 * gls_invert_result_free; NULL on failure); *fitted (may be NULL) the side
 * fitted, never AUTO; *stage (may be NULL) where a failure happened.
 * Returns GLS_OK, or: gls_traj_check's errors for a t made in memory,
 * GLS_EINVAL (no such side in t, diag says which),
 * the analyzer's errors (GLS_ERANGE, GLS_ENODATA: the recording is shorter
 * than one window), gls_invert's, GLS_ENOMEM. o->progress is called as
 * gls_invert calls it. */
gls_status gls_invert_traj(const gls_traj *t, gls_invert_side side,
                           const gls_invert_options *o,
                           const gls_signal_options *analysis,
                           gls_invert_result **out, gls_invert_side *fitted,
                           gls_invert_stage *stage, gls_diag *diag);

/* Inverts raw edge signals, n samples at fs_hz in m: left (the side
 * fitted by the symmetric model), and right for a two-sided fit (NULL:
 * one side). Settings as for gls_invert_traj: o (NULL: defaults), analysis
 * (NULL: defaults; hop_s = 0 means the method's frame hop). What
 * gls_invert_traj does after choosing the side; for callers that hold
 * arrays rather than a gls_traj (simulations, tests, benchmarks).
 * *stage (may be NULL) is INPUT for fs_hz, n or left unusable, ANALYSIS
 * or FIT as for gls_invert_traj. */
gls_status gls_invert_signal(double fs_hz, size_t n, const double *left,
                             const double *right, const gls_invert_options *o,
                             const gls_signal_options *analysis,
                             gls_invert_result **out, gls_invert_stage *stage,
                             gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
