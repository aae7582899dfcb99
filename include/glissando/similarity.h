/* glissando — the similarity law (SPEC §1) and the tables behind it.
 *
 * With constant parameters and tau = Q t, the model under (Q, Ps) is the
 * standard model under pressure Ps / Q. So in steady state
 *     f0(Q, Ps) = Q F(Ps / Q),    peak(Q, Ps) = H(Ps / Q),
 * where F and H are the standard model's frequency and peak of the
 * observable (SPEC §1: the gap, or the lower edge) as functions of
 * pressure alone. A stationary segment inverts in closed form: p =
 * H^-1(peak), Q = f0 / F(p), Ps = Q p. The tables of F and H, for each
 * observable, over the rest opening, and for the gap over unequal rest
 * openings, are measured by simulation once, at build time
 * (tools/gen_similarity.c), and compiled into the library. */
#ifndef GLISSANDO_SIMILARITY_H
#define GLISSANDO_SIMILARITY_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A table of the standard model's steady states: strictly increasing
 * pressures (Pa) with the frequency (Hz), the peak and the minimum of an
 * observable xi (m; the lower edge's in the old tables). */
typedef struct {
    size_t n;
    const double *p_pa;
    const double *f0_hz;
    const double *peak_m;
    const double *min_m;
} gls_similarity_table;

/* Returns the built-in table for gls_model_params_standard() (static,
 * read-only, thread-safe): the lower edge's, as
 * gls_similarity_builtin_obs(GLS_OBSERVABLE_LOWER). */
const gls_similarity_table *gls_similarity_builtin(void);

/* Returns the built-in table of observable (GLS_OBSERVABLE_*: peak and
 * minimum are of that observable; pressures and f0 are the model's) for
 * gls_model_params_standard(), or NULL for an unknown observable. */
const gls_similarity_table *gls_similarity_builtin_obs(int observable);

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
 * a01 = a02 varied (static, read-only, thread-safe): the lower edge's, as
 * gls_similarity_rest_builtin_obs(GLS_OBSERVABLE_LOWER). */
const gls_similarity_rest_table *gls_similarity_rest_builtin(void);

/* Returns the built-in rest table of observable (GLS_OBSERVABLE_*), or
 * NULL for an unknown observable. */
const gls_similarity_rest_table *gls_similarity_rest_builtin_obs(int observable);

/* Unequal rest openings. With a01 != a02 the steady state at Q = 1 depends
 * on u1 = a01 / p and u2 = a02 / p (the same homogeneity): f0 = F2(u1, u2),
 * every distance p times a function of (u1, u2). With the tension factor,
 * u_i = a0i Q / Ps. A table on a regular grid: n1 increasing u1 and n2
 * increasing u2 (m^2/Pa), and row-major columns [i1 * n2 + i2] of f0 (Hz),
 * peak / p and min / p of xi (m/Pa) and the open quotient, NaN where the
 * model does not oscillate: the grid holds the steady states reached by
 * continuation from the diagonal u2 = u1 (each column of u1 swept outward
 * from it in u2 until the oscillation dies, then sideways from tabulated
 * neighbours), so the non-NaN points are the self-sustained region as far
 * as the grid sees it. Divergent shapes (a02 > a01) there are not
 * self-excited from near rest: only a large start reaches them. */
typedef struct {
    size_t n1, n2;
    const double *u1_m2_per_pa, *u2_m2_per_pa;
    const double *f0_hz;
    const double *peak_m_per_pa;
    const double *min_m_per_pa;
    const double *open_quotient;
} gls_similarity_rest2_table;

/* Returns the built-in 2D table of the gap (GLS_OBSERVABLE_GAP) for
 * gls_model_params_standard() with a01 and a02 varied (static, read-only,
 * thread-safe; docs/inversion.md gives its grid and reach). */
const gls_similarity_rest2_table *gls_similarity_rest2_builtin(void);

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

/* As gls_similarity_measure, into *out, with the open quotient: the lower
 * edge's (gls_similarity_measure_point_obs with GLS_OBSERVABLE_LOWER). */
gls_status gls_similarity_measure_point(const gls_model_params *p, double p_pa,
                                        double h_s, double max_s, double *y,
                                        gls_similarity_point *out);

/* As gls_similarity_measure_point, for observable (GLS_OBSERVABLE_*) of
 * the left side (the model is symmetric there): its peak, minimum (m) and
 * open quotient, and f0 (Hz, from x1's crossings as before). The state y
 * and the stopping rule are those of gls_similarity_measure, with the
 * observable's peak in place of the edge's. Returns as
 * gls_similarity_measure, or GLS_EINVAL for an unknown observable. */
gls_status gls_similarity_measure_point_obs(const gls_model_params *p,
                                            int observable, double p_pa,
                                            double h_s, double max_s, double *y,
                                            gls_similarity_point *out);

/* As gls_similarity_measure_point, every observable in the same run:
 * out[GLS_OBSERVABLE_LOWER] and out[GLS_OBSERVABLE_GAP] (same f0). The
 * lower edge's peak decides when the state is steady, so its point is bit
 * for bit gls_similarity_measure_point's. Returns as that. */
gls_status gls_similarity_measure_point_all(const gls_model_params *p, double p_pa,
                                            double h_s, double max_s, double *y,
                                            gls_similarity_point out[2]);

/* As gls_similarity_measure_point_obs, with the state counted as steady
 * when its peak and f0 change by less than rel_tol (> 0; the functions
 * above use 1e-5) relative between windows: with the hard step a coarse
 * step h_s makes every cycle differ a little (the contacts fall between
 * steps), by up to about 1e-3 at 10 us with pressed folds, and no state
 * settles to 1e-5. Returns as gls_similarity_measure_point_obs, or
 * GLS_ERANGE for rel_tol <= 0. */
gls_status gls_similarity_measure_point_tol(const gls_model_params *p,
                                            int observable, double p_pa,
                                            double h_s, double max_s,
                                            double rel_tol, double *y,
                                            gls_similarity_point *out);

/* Evaluates table t at (u1, u2) (m^2/Pa) into *out: f0 (Hz), peak_m and
 * min_m per Pa of pressure (m/Pa: K(u1, u2), so the peak at pressure p is
 * p peak_m) and the open quotient, interpolated by a piecewise bicubic
 * Hermite surface (continuous, with continuous slopes; node slopes limited
 * as Steffen's, so no overshoot along the grid lines). The region reached
 * is a cell whose four corners are tabulated, or the half of a cell on one
 * side of its diagonal (from (u1_i, u2_j) to (u1_i+1, u2_j+1), parallel to
 * u2 = u1) whose three corners are: above u1 of about 1.3 mm^2 per cm H2O
 * the divergent side of the region is narrower than a cell, and the
 * halves keep the diagonal and the convergent side in reach. Returns
 * GLS_OK, or GLS_ERANGE (*out untouched) outside: outside the grid, or
 * where neither applies. */
gls_status gls_similarity_rest2_eval(const gls_similarity_rest2_table *t,
                                     double u1, double u2,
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

/* Allocates an interpolator along a ray of fixed rest openings in *out,
 * for observable (GLS_OBSERVABLE_*) and the built-in tables: at rest
 * openings a01_m2, a02_m2 (m^2, both sides together) every function below
 * evaluates F(p) = F2(a01 / p, a02 / p), H(p) = p K2(a01 / p, a02 / p)
 * (gls_similarity_rest2_eval on gls_similarity_rest2_builtin(); H^-1 by
 * bisection), and the pressure reach is where the ray (a01, a02) / p stays
 * in the 2D table's self-sustained region, from the origin (p -> infinity)
 * outward (floored and capped as over the rest table). When a01 == a02 it
 * evaluates exactly as
 * gls_similarity_alloc_rest over gls_similarity_rest_builtin_obs(observable)
 * with gls_similarity_builtin_obs(observable) at the standard rest opening
 * (so fits with equal openings are unchanged; beside the diagonal the 2D
 * table's numbers differ from those by its own error, about 0.1 %, and on
 * the divergent side, a02 > a01, its reach ends near u1 = 1.3 mm^2 per
 * cm H2O where the rest table's goes on to 2.08). The lower edge has no
 * 2D table: for it a01 must equal a02. Returns GLS_OK, GLS_EINVAL (unknown
 * observable, or the lower edge with a01 != a02) or GLS_ENOMEM. Free with
 * gls_similarity_free. */
gls_status gls_similarity_alloc_rest2(gls_similarity **out, int observable,
                                      double a01_m2, double a02_m2);

/* Sets the rest openings (m^2) an interpolator from
 * gls_similarity_alloc_rest2 evaluates at (for the lower edge a01_m2 ==
 * a02_m2 is required: otherwise s is unchanged); nothing for any other.
 * Not thread-safe on a shared s. */
void gls_similarity_set_rest2(gls_similarity *s, double a01_m2, double a02_m2);

/* The rest openings (m^2) s evaluates at: both the rest opening of one from
 * gls_similarity_alloc_rest, NaN over a pressure table. */
void gls_similarity_rest2_get(const gls_similarity *s, double *a01_m2,
                              double *a02_m2);

/* The rest openings a01 (m^2) at pressure p_pa with a02 = a02_m2 fixed that
 * the 2D table reaches along u2 = a02 / p: the interval of u1 in the
 * self-sustained region that holds s's a01 / p_pa (the nearest one if that
 * is outside), times p_pa; its low end is the most pressed lower mass that
 * still oscillates. NaN if the line misses the region, or for an
 * interpolator without a 2D table (over a pressure table, from
 * gls_similarity_alloc_rest, or the lower edge's ray). */
void gls_similarity_rest2_a01_reach(const gls_similarity *s, double p_pa,
                                    double a02_m2, double *a01_lo_m2,
                                    double *a01_hi_m2);

/* Sets the rest opening (m^2, both sides together; <= 0: closed or
 * pressed) an interpolator from gls_similarity_alloc_rest evaluates at;
 * one from gls_similarity_alloc_rest2 it sets to a01 = a02 = a0_m2;
 * nothing for one over a pressure table. Not thread-safe on a shared s. */
void gls_similarity_set_rest(gls_similarity *s, double a0_m2);

/* The rest opening s evaluates at (NaN over a pressure table); along a ray
 * of unequal openings their mean (a01 + a02) / 2. */
double gls_similarity_rest_m2(const gls_similarity *s);

/* The rest openings (m^2) the rest table reaches at pressure p_pa: from
 * the pressed limit (the oscillation dies) to the phonation threshold.
 * Along a ray of unequal openings (a01 != a02): the range of the mean
 * opening (a01 + a02) / 2 when both are shifted together (the difference
 * a02 - a01, the prephonatory shape, kept), in the interval of the 2D
 * table's self-sustained region that holds s's openings (the nearest one
 * if they are outside); NaN if that line misses the region. NaN over a
 * pressure table. */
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
