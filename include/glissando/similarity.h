/* glissando — the similarity law (SPEC §1) and the tables behind it.
 *
 * With constant parameters and tau = Q t, the model under (Q, Ps) is the
 * standard model under pressure Ps / Q. So in steady state
 *     f0(Q, Ps) = Q F(Ps / Q),    peak(Q, Ps) = H(Ps / Q),
 * where F and H are the standard model's frequency and peak edge distance
 * as functions of pressure alone. A stationary segment inverts in closed
 * form: p = H^-1(peak), Q = f0 / F(p), Ps = Q p. The tables of F and H are
 * measured by simulation once, at build time (tools/gen_similarity.c), and
 * compiled into the library. */
#ifndef GLISSANDO_SIMILARITY_H
#define GLISSANDO_SIMILARITY_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A table of the standard model's steady states: strictly increasing
 * pressures (Pa) with the frequency (Hz), the peak and the minimum of the
 * lower-mass edge distance xi (m). */
typedef struct {
    size_t n;
    const double *p_pa;
    const double *f0_hz;
    const double *peak_m;
    const double *min_m;
} gls_similarity_table;

/* Returns the built-in table for gls_model_params_standard() (static,
 * read-only, thread-safe). */
const gls_similarity_table *gls_similarity_builtin(void);

/* The rest opening. The model's equations are homogeneous of degree one in
 * (x, a0, Ps) (hard and smooth step alike: SH95 Eq. 9 scales with a0), so
 * at Q = 1 the steady state at rest opening a0 and pressure p depends on
 * u = a0 / p alone: f0 = F(u), and every distance is p times a function of
 * u. With the tension factor (tau = Q t), u = a0 Q / Ps. A table over u,
 * increasing (negative: pressed folds), of f0 (Hz), peak / p and min / p
 * of xi (m/Pa) and the open quotient (see GLS_SIMILARITY_OQ_LEVEL). Its
 * ends are the model's reach: below u[0] pressed folds do not oscillate;
 * above u[n-1] (the phonation threshold of the pressure table) neither. */
typedef struct {
    size_t n;
    const double *u_m2_per_pa;
    const double *f0_hz;
    const double *peak_m_per_pa;
    const double *min_m_per_pa;
    const double *open_quotient;
} gls_similarity_rest_table;

/* Returns the built-in rest table for gls_model_params_standard() with
 * a01 = a02 varied (static, read-only, thread-safe). */
const gls_similarity_rest_table *gls_similarity_rest_builtin(void);

/* Measures one steady state of model p at Q = 1 and pressure p_pa: from
 * state y (8 values; updated to the final state, so a sweep can continue
 * from it) integrates with step h_s until the peak of xi changes by less
 * than 1e-5 relative between windows of 20 cycles (at most max_s model
 * seconds). Writes f0 (Hz, from interpolated mean crossings of x1), the
 * peak and minimum of xi (m). Returns GLS_OK, GLS_ENODATA if the model
 * does not oscillate at p_pa, GLS_ENOCONV if it did not settle, or an
 * integrator error. */
gls_status gls_similarity_measure(const gls_model_params *p, double p_pa,
                                  double h_s, double max_s, double *y,
                                  double *f0_hz, double *peak_m,
                                  double *min_m);

/* The open quotient's level: the glottis counts as open while xi exceeds
 * this fraction of the cycle's peak (as `measure` counts the area above 5 %
 * of its range; on a recording whose closed phase reads zero the two
 * agree). */
#define GLS_SIMILARITY_OQ_LEVEL 0.05

/* One steady state: frequency (Hz), peak and minimum of xi (m), and the
 * open quotient (fraction of the cycle with xi above
 * GLS_SIMILARITY_OQ_LEVEL of the peak; 1 if the folds never close). */
typedef struct {
    double f0_hz, peak_m, min_m, open_quotient;
} gls_similarity_point;

/* As gls_similarity_measure, into *out, with the open quotient. */
gls_status gls_similarity_measure_point(const gls_model_params *p, double p_pa,
                                        double h_s, double max_s, double *y,
                                        gls_similarity_point *out);

/* An interpolator over a table (GSL Steffen splines). */
typedef struct gls_similarity gls_similarity;

/* Allocates an interpolator for table t (borrowed: must outlive it) in
 * *out. t needs at least 3 points and a strictly increasing peak. Returns
 * GLS_OK, GLS_EINVAL or GLS_ENOMEM. Free with gls_similarity_free. */
gls_status gls_similarity_alloc(gls_similarity **out,
                                const gls_similarity_table *t);

/* Allocates an interpolator over the rest table t (borrowed) in *out, set
 * to rest opening a0_m2: every function below then evaluates the model at
 * that rest opening (F(p) = F(a0 / p), H(p) = p K(a0 / p), its inverse by
 * bisection), and the pressure reach follows a0 (gls_similarity_p_min_pa:
 * the phonation threshold). pt (may be NULL; borrowed) is a pressure
 * table of the same model at rest opening pt_a0_m2: at exactly that rest
 * opening F, H, H^-1 and the reach come from it, so that the numbers are
 * those of gls_similarity_alloc(pt). Returns GLS_OK, GLS_EINVAL (t not
 * increasing in u, or not spanning u = 0; pt not usable) or GLS_ENOMEM. */
gls_status gls_similarity_alloc_rest(gls_similarity **out,
                                     const gls_similarity_rest_table *t,
                                     const gls_similarity_table *pt,
                                     double pt_a0_m2, double a0_m2);

/* Sets the rest opening (m^2, both sides together; <= 0: closed or
 * pressed) an interpolator from gls_similarity_alloc_rest evaluates at;
 * nothing for one over a pressure table. Not thread-safe on a shared s. */
void gls_similarity_set_rest(gls_similarity *s, double a0_m2);

/* The rest opening s evaluates at (NaN over a pressure table). */
double gls_similarity_rest_m2(const gls_similarity *s);

/* The rest openings (m^2) the rest table reaches at pressure p_pa: from
 * the pressed limit (the oscillation dies) to the phonation threshold.
 * NaN over a pressure table. */
void gls_similarity_rest_reach(const gls_similarity *s, double p_pa,
                               double *a0_lo_m2, double *a0_hi_m2);

/* The steady minimum of xi (m) at p_pa (0 while the folds close); NaN
 * over a pressure table. */
double gls_similarity_min_m(const gls_similarity *s, double p_pa);

/* The steady open quotient at p_pa (GLS_SIMILARITY_OQ_LEVEL; 1 if the folds
 * never close); NaN over a pressure table, which does not hold it. */
double gls_similarity_open_quotient(const gls_similarity *s, double p_pa);

/* Frees s; NULL is allowed. */
void gls_similarity_free(gls_similarity *s);

/* The pressure range (Pa) covered by the table. */
double gls_similarity_p_min_pa(const gls_similarity *s);
double gls_similarity_p_max_pa(const gls_similarity *s);

/* F(p): steady frequency (Hz) of the standard model at p_pa (clamped to
 * the table's range). */
double gls_similarity_f0_hz(const gls_similarity *s, double p_pa);

/* H(p): steady peak of xi (m) at p_pa (clamped to the table's range). */
double gls_similarity_peak_m(const gls_similarity *s, double p_pa);

/* d ln H / d ln p at p_pa: the sensitivity of the amplitude to pressure. */
double gls_similarity_dlnh_dlnp(const gls_similarity *s, double p_pa);

/* H^-1: the pressure (Pa) at which the steady peak of xi is peak_m.
 * Returns GLS_OK, or GLS_ERANGE if peak_m is outside the table (then *p_pa
 * is the nearest end). */
gls_status gls_similarity_pressure_for_peak(const gls_similarity *s,
                                            double peak_m, double *p_pa);

/* Closed-form inversion of a stationary segment: from f0 (Hz) and peak of
 * xi (m) to Q and Ps (Pa). Returns GLS_OK or GLS_ERANGE (peak outside the
 * model's reach; the nearest reachable values are written). */
gls_status gls_similarity_invert(const gls_similarity *s, double f0_hz,
                                 double peak_m, double *q, double *ps_pa);

#ifdef __cplusplus
}
#endif

#endif
