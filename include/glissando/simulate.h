/* glissando — forward simulation: a schedule in, a recording out.
 *
 * The driver integrates the model with gls_rk4 at an integer number of
 * steps per output sample, discards a warm-up, and samples the observables
 * (edge distances, areas, flow) at the camera rate; gls_camera_apply
 * (glissando/camera.h) then makes the edge trajectories look like a
 * camera's. */
#ifndef GLISSANDO_SIMULATE_H
#define GLISSANDO_SIMULATE_H

#include <stddef.h>

#include "glissando/rk4.h"
#include "glissando/model.h"
#include "glissando/schedule.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The default integration step is at most this (s): SPEC §2. */
#define GLS_SIMULATE_MAX_DEFAULT_STEP_S 1e-5

/* Work bounds of one simulation (gls_simulate_options_check): samples
 * recorded, and RK4 steps including the warm-up (1e9 steps take about
 * three minutes on one core). */
#define GLS_SIMULATE_MAX_SAMPLES 1e9
#define GLS_SIMULATE_MAX_STEPS 1e9

typedef struct {
    double fs_hz;              /* output (camera) rate, Hz */
    unsigned steps_per_sample; /* RK4 steps per output sample; 0: default */
    double duration_s;         /* recorded span after the warm-up, s */
    double warmup_s;           /* simulated and discarded before t = 0, s */
    gls_theta theta;           /* unit step used in the model */
    int mass_rate_term;        /* 1: Newton's law with dm/dt (seed Eq. 1) */
    double y0[GLS_STATE_DIM];  /* state at the start of the warm-up */
    /* Optional progress report, fraction done in [0, 1], called about a
     * hundred times a run; NULL for none. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
} gls_simulate_options;

/* Returns the defaults: fs 4000 Hz, default steps, 0.5 s, no warm-up,
 * hard Theta, dm/dt on, and a start 0.1 mm open on both lower masses. */
gls_simulate_options gls_simulate_default_options(void);

/* Returns the smallest number of steps per sample that keeps the step at or
 * below GLS_SIMULATE_MAX_DEFAULT_STEP_S for output rate fs_hz (> 0). */
unsigned gls_simulate_default_steps_per_sample(double fs_hz);

/* Returns the steps per sample o will use (its own or the default). */
unsigned gls_simulate_steps_per_sample(const gls_simulate_options *o);

/* Returns GLS_OK if o is usable, else GLS_ERANGE with diag set. */
gls_status gls_simulate_options_check(const gls_simulate_options *o, gls_diag *diag);

/* Returns the number of output samples o produces: round(duration fs). */
size_t gls_simulate_samples(const gls_simulate_options *o);

/* A simulated recording: n samples at fs_hz, time 0 after the warm-up. One
 * allocation; the arrays point into it. */
typedef struct {
    size_t n;
    double fs_hz;
    double *t_s;
    double *edge_m[2];   /* lower-mass edge distance from the midline, per
                            side (GLS_SIDE_*): the seed's observable (m) */
    double *edge2_m[2];  /* same for the upper mass (m) */
    double *a1_m2, *a2_m2, *amin_m2; /* glottal areas (m^2), SH95 Eq. 10 */
    double *flow_m3_per_s;           /* glottal volume flow (m^3/s) */
    double *q;           /* Q(t) (left side) */
    double *ps_pa;       /* Ps(t) (Pa) */
} gls_simulate_output;

/* Writes side's observable (GLS_OBSERVABLE_*: the per-side gap, the
 * narrower of edge_m and edge2_m, or the lower edge edge_m) of out into x
 * (out->n samples, m). */
void gls_simulate_observed(const gls_simulate_output *out, int observable, int side,
                           double *x);

/* Allocates an output for n samples in *out. Returns GLS_OK, GLS_ENOMEM or
 * GLS_ERANGE (n = 0 or too large). Free with gls_simulate_output_free. */
gls_status gls_simulate_output_alloc(gls_simulate_output **out, size_t n);

/* Frees o; NULL is allowed. */
void gls_simulate_output_free(gls_simulate_output *o);

/* What a run did. */
typedef struct {
    double rate_hz;            /* integration rate = fs * steps_per_sample */
    double step_s;             /* integration step */
    unsigned steps_per_sample;
    gls_rk4_stats work;        /* RK4 steps and right-hand-side calls */
} gls_simulate_stats;

/* Simulates model p under schedule s with options o into out (which must
 * hold at least gls_simulate_samples(o) samples; out->n is set to that). stats
 * may be NULL. Returns GLS_OK; GLS_ERANGE for bad options; GLS_EDIVERGE if
 * the state blows up, with the model time in diag. */
gls_status gls_simulate(const gls_model_params *p, const gls_schedule *s,
                        const gls_simulate_options *o, gls_simulate_output *out,
                        gls_simulate_stats *stats, gls_diag *diag);

/* Simulates k (>= 1) models at once: simulation i is model p[i] under
 * schedule s[i] into out[i] (each holding at least gls_simulate_samples(o)
 * samples; out[i]->n is set to that), all with the options o (rate,
 * steps, duration, warm-up, start state, Theta: what a batch shares).
 * The parameter sets may differ in anything gls_model_params holds (rest
 * openings, scale factors) and in their schedules (Q, Ps, q_asym). With
 * the hard step (the default) up to eight simulations run in the SIMD
 * lanes of one core (AVX2 where the processor has it, chosen at run time,
 * else a portable build of the same code), each lane equal to its own
 * gls_simulate bit for bit; with GLS_THETA_SMOOTH they run one after the
 * other. status (k entries, may be NULL) gets each simulation's own
 * result; a simulation that blows up stops being recorded, the others go
 * on. stats (may be NULL) counts every simulation's steps. Returns GLS_OK
 * if every simulation ran, GLS_ERANGE or GLS_EINVAL for bad options or
 * parameters (nothing run), or the first simulation's failure
 * (GLS_EDIVERGE, with its index and model time in diag). */
gls_status gls_simulate_batch(size_t k, const gls_model_params *p,
                              const gls_schedule *const *s,
                              const gls_simulate_options *o,
                              gls_simulate_output *const *out, gls_status *status,
                              gls_simulate_stats *stats, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
