/* glissando — the two-mass model of the vocal folds.
 *
 * Steinecke & Herzel (1995) form of the Ishizaka & Flanagan (1972) model,
 * with left and right sides and the time-dependent tension factor of the
 * seed paper (Wurzbacher et al., Eq. 2): for side a with factor Q_a every
 * mass is divided by Q_a and every stiffness (k1, k2, kc, c1, c2) is
 * multiplied by Q_a; damping r is unchanged. Newton's law is used in the
 * form F = d(mv)/dt (seed Eq. 1). Everything here is SI: kg, m, s, N, Pa.
 * See docs/model.md for the equations as implemented. */
#ifndef GLISSANDO_MODEL_H
#define GLISSANDO_MODEL_H

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Pressure unit used at the file and command-line boundary. */
#define GLS_PA_PER_CMH2O 98.0665

/* Model constants (SH95 p. 1876, l from IF72), all SI. */
typedef struct {
    double m1_kg, m2_kg;             /* lower and upper mass */
    double k1_n_per_m, k2_n_per_m;   /* spring stiffnesses */
    double kc_n_per_m;               /* coupling stiffness */
    double c1_n_per_m, c2_n_per_m;   /* impact stiffnesses (3 k_i) */
    double r1_kg_per_s, r2_kg_per_s; /* damping */
    double d1_m, d2_m;               /* mass thicknesses */
    double l_m;                      /* glottal length */
    double a01_m2, a02_m2;           /* rest areas (both sides together);
                                        zero or negative: closed or pressed
                                        together at rest (adduction) */
    double rho_kg_per_m3;            /* air density */
} gls_model_params;

/* Returns the standard parameter set of SPEC §1 (m1 = 0.125 g, k1 = 80 N/m,
 * ..., a01 = a02 = 5 mm^2). */
gls_model_params gls_model_params_standard(void);

/* Returns GLS_OK if every parameter is finite and positive (the rest
 * areas finite, of any sign), else
 * GLS_ERANGE with the offending parameter named in diag (may be NULL). */
gls_status gls_model_params_check(const gls_model_params *p, gls_diag *diag);

/* The unit step Theta in the pressure, flow and impact terms. */
typedef enum {
    GLS_THETA_HARD = 0,   /* exact step: 1 for x > 0, else 0 (the default) */
    GLS_THETA_SMOOTH = 1  /* SH95 Eq. 9: tanh(50 x / x0) for x > 0, else 0,
                             with x0 the rest area a0i of that mass (its
                             magnitude if a0i < 0) */
} gls_theta;

/* State vector layout: side-major, per side x1, x2 (m), v1, v2 (m/s). */
enum {
    GLS_SIDE_LEFT = 0,
    GLS_SIDE_RIGHT = 1,
    GLS_STATE_X1 = 0,
    GLS_STATE_X2 = 1,
    GLS_STATE_V1 = 2,
    GLS_STATE_V2 = 3,
    GLS_STATE_PER_SIDE = 4,
    GLS_STATE_DIM = 8
};

/* Index of quantity GLS_STATE_* of side GLS_SIDE_* in the state vector. */
#define GLS_IDX(side, quantity) ((side) * GLS_STATE_PER_SIDE + (quantity))

/* The time-dependent inputs at one instant. */
typedef struct {
    double q[2];       /* tension factor Q_a per side (dimensionless, > 0) */
    double dq_dt[2];   /* its time derivative (1/s) */
    double ps_pa;      /* subglottal pressure (Pa, >= 0) */
} gls_drive;

/* Computes the forces on the four masses (N), without the inertial term:
 * force[GLS_IDX(a, GLS_STATE_X1)] for the lower and [.._X2] for the upper
 * mass of side a (entries V1, V2 are set to zero). These are the right-hand
 * sides d(m v)/dt of the momentum form. */
void gls_model_forces(const gls_model_params *p, gls_theta theta,
                      const gls_drive *drive, const double y[GLS_STATE_DIM],
                      double force[GLS_STATE_DIM]);

/* Computes dy/dt for state y under drive, with Newton's law in the form
 * m dv/dt = F - v dm/dt (seed Eq. 1) if mass_rate_term is non-zero, or
 * m dv/dt = F if it is zero (only for demonstrating the term's effect). */
void gls_model_rhs(const gls_model_params *p, gls_theta theta,
                   const gls_drive *drive, int mass_rate_term,
                   const double y[GLS_STATE_DIM], double dydt[GLS_STATE_DIM]);

/* What of the model a camera's trajectory is compared with (SPEC §1,
 * "Observable"): the per-side gap seen from above, the narrower of the two
 * masses' openings (the default), or the seed's lower-mass edge. */
typedef enum {
    GLS_OBSERVABLE_LOWER = 0, /* max(0, a01/(2l) + x1): the seed's */
    GLS_OBSERVABLE_GAP = 1    /* max(0, min(a01/(2l) + x1, a02/(2l) + x2)) */
} gls_observable;

/* The former name of GLS_OBSERVABLE_LOWER. */
#define GLS_OBSERVABLE_EDGE GLS_OBSERVABLE_LOWER

/* Returns "gap" or "lower" for an observable (NULL for another value). */
const char *gls_observable_name(int observable);

/* Sets *out to the observable named name ("gap", "lower"; "edge" is taken
 * for "lower"). Returns GLS_OK or GLS_EINVAL. */
gls_status gls_observable_parse(const char *name, int *out);

/* Returns the lower mass's edge distance from the glottal midline for one
 * side, max(0, a01/(2l) + x1), in m (the seed's observable). */
double gls_model_edge_m(const gls_model_params *p, double x1_m);

/* Returns the same for the upper mass, max(0, a02/(2l) + x2), in m. */
double gls_model_edge2_m(const gls_model_params *p, double x2_m);

/* Returns the per-side gap of SPEC §1, max(0, min(a01/(2l) + x1,
 * a02/(2l) + x2)), in m: the side's share of SH95 Eq. 10's a_min over l. */
double gls_model_gap_m(const gls_model_params *p, double x1_m, double x2_m);

/* Returns observable (GLS_OBSERVABLE_*) of one side with mass displacements
 * x1_m, x2_m, in m. */
double gls_model_observe_m(const gls_model_params *p, int observable,
                           double x1_m, double x2_m);

/* Glottal areas of state y (m^2): the lower a1, the upper a2 (each can be
 * negative when the folds overlap) and a_min of SH95 Eq. 10. */
typedef struct {
    double a1_m2, a2_m2, amin_m2;
} gls_areas;

/* Returns the areas of state y. */
gls_areas gls_model_areas(const gls_model_params *p,
                          const double y[GLS_STATE_DIM]);

/* Returns the glottal volume flow U = sqrt(2 Ps / rho) a_min Theta(a_min)
 * (m^3/s) of state y at subglottal pressure ps_pa. */
double gls_model_flow(const gls_model_params *p, gls_theta theta,
                      double ps_pa, const double y[GLS_STATE_DIM]);

#ifdef __cplusplus
}
#endif

#endif
