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

/* An interpolator over a table (GSL Steffen splines). */
typedef struct gls_similarity gls_similarity;

/* Allocates an interpolator for table t (borrowed: must outlive it) in
 * *out. t needs at least 3 points and a strictly increasing peak. Returns
 * GLS_OK, GLS_EINVAL or GLS_ENOMEM. Free with gls_similarity_free. */
gls_status gls_similarity_alloc(gls_similarity **out,
                                const gls_similarity_table *t);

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
