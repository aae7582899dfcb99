/* The similarity law's tables: measuring steady states, and interpolating
 * F(p), H(p) and H^-1 (see glissando/similarity.h). */
#include "glissando/similarity.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>

#include "glissando/rk4.h"
#include "glissando/schedule.h"

/* One window of a steady-state measurement. */
typedef struct {
    double first, last; /* first and last upward crossing times (s) */
    int crossings;
    double max_x1, min_x1; /* interpolated extremes of x1 (m) */
} window_stats;

gls_status gls_similarity_measure(const gls_model_params *p, double p_pa,
                                  double h_s, double max_s, double *y,
                                  double *f0_hz, double *peak_m,
                                  double *min_m)
{
    gls_schedule *s = NULL;
    gls_rk4 *r = NULL;
    gls_status st = gls_schedule_alloc_ramp(&s, 1.0, 1.0, 1.0, p_pa, p_pa, 1.0,
                                            GLS_RAMP_LINEAR, NULL);
    if (st == GLS_OK)
        st = gls_rk4_alloc(&r, p, s, GLS_THETA_HARD, 1, h_s, NULL);
    if (st != GLS_OK) {
        gls_schedule_free(s);
        return st;
    }
    gls_rk4_reset(r, 0.0, y);
    /* Windows of 20 cycles of the standard model's ~130 Hz. */
    const unsigned long steps_per_window = (unsigned long)(0.15 / h_s);
    const unsigned long max_windows = (unsigned long)(max_s / 0.15) + 1;
    double level = 0.0;
    window_stats prev = {0, 0, 0, 0, 0}, cur;
    double f_prev = 0.0;
    st = GLS_ENOCONV;
    for (unsigned long w = 0; w < max_windows; w++) {
        cur.first = cur.last = -1.0;
        cur.crossings = 0;
        cur.max_x1 = -INFINITY;
        cur.min_x1 = INFINITY;
        const double *yy = gls_rk4_state(r);
        double x_m2 = yy[0], x_m1 = yy[0];
        gls_status rc = GLS_OK;
        for (unsigned long k = 0; k < steps_per_window && rc == GLS_OK; k++) {
            rc = gls_rk4_advance(r, 1);
            const double x = gls_rk4_state(r)[0];
            const double t = gls_rk4_time(r);
            if (k >= 2) {
                const double curv = 2.0 * x_m1 - x_m2 - x;
                if (x_m1 >= x_m2 && x_m1 > x && curv > 0.0) {
                    const double d = x - x_m2;
                    cur.max_x1 = fmax(cur.max_x1, x_m1 + d * d / (8.0 * curv));
                }
                if (x_m1 <= x_m2 && x_m1 < x && curv < 0.0) {
                    const double d = x - x_m2;
                    cur.min_x1 = fmin(cur.min_x1, x_m1 + d * d / (8.0 * curv));
                }
            }
            if (w > 0 && x_m1 < level && x >= level) {
                const double tc = t - h_s + h_s * (level - x_m1) / (x - x_m1);
                if (cur.first < 0.0)
                    cur.first = tc;
                cur.last = tc;
                cur.crossings++;
            }
            x_m2 = x_m1;
            x_m1 = x;
        }
        if (rc != GLS_OK) {
            st = rc;
            break;
        }
        const double swing = cur.max_x1 - cur.min_x1;
        if (!(swing > 1e-9) || (w > 2 && cur.crossings < 2)) {
            if (w > 6) {
                st = GLS_ENODATA; /* decayed to rest: below threshold */
                break;
            }
            level = 0.5 * (cur.max_x1 + cur.min_x1);
            continue;
        }
        level = 0.5 * (cur.max_x1 + cur.min_x1);
        const double f = cur.crossings >= 2
                             ? (cur.crossings - 1) / (cur.last - cur.first)
                             : 0.0;
        if (w > 2 && prev.crossings >= 2 && cur.crossings >= 2 &&
            fabs(cur.max_x1 - prev.max_x1) < 1e-5 * fabs(prev.max_x1 + 0.5 * p->a01_m2 / p->l_m) &&
            fabs(f - f_prev) < 1e-5 * f) {
            *f0_hz = f;
            *peak_m = gls_model_edge_m(p, cur.max_x1);
            *min_m = gls_model_edge_m(p, cur.min_x1);
            st = GLS_OK;
            break;
        }
        prev = cur;
        f_prev = f;
    }
    const double *yf = gls_rk4_state(r);
    for (int i = 0; i < GLS_STATE_DIM; i++)
        y[i] = yf[i];
    gls_rk4_free(r);
    gls_schedule_free(s);
    return st;
}

struct gls_similarity {
    const gls_similarity_table *t;
    gsl_interp *f_of_p;  /* F(p) */
    gsl_interp *h_of_p;  /* H(p) */
    gsl_interp *p_of_h;  /* H^-1 */
};

gls_status gls_similarity_alloc(gls_similarity **out,
                                const gls_similarity_table *t)
{
    *out = NULL;
    if (t->n < 3)
        return GLS_EINVAL;
    for (size_t i = 1; i < t->n; i++)
        if (!(t->p_pa[i] > t->p_pa[i - 1]) || !(t->peak_m[i] > t->peak_m[i - 1]))
            return GLS_EINVAL;
    gls_similarity *s = calloc(1, sizeof *s);
    if (!s)
        return GLS_ENOMEM;
    s->t = t;
    s->f_of_p = gsl_interp_alloc(gsl_interp_steffen, t->n);
    s->h_of_p = gsl_interp_alloc(gsl_interp_steffen, t->n);
    s->p_of_h = gsl_interp_alloc(gsl_interp_steffen, t->n);
    if (!s->f_of_p || !s->h_of_p || !s->p_of_h ||
        gsl_interp_init(s->f_of_p, t->p_pa, t->f0_hz, t->n) != GSL_SUCCESS ||
        gsl_interp_init(s->h_of_p, t->p_pa, t->peak_m, t->n) != GSL_SUCCESS ||
        gsl_interp_init(s->p_of_h, t->peak_m, t->p_pa, t->n) != GSL_SUCCESS) {
        gls_similarity_free(s);
        return GLS_ENOMEM;
    }
    *out = s;
    return GLS_OK;
}

void gls_similarity_free(gls_similarity *s)
{
    if (!s)
        return;
    gsl_interp_free(s->f_of_p);
    gsl_interp_free(s->h_of_p);
    gsl_interp_free(s->p_of_h);
    free(s);
}

double gls_similarity_p_min_pa(const gls_similarity *s) { return s->t->p_pa[0]; }

double gls_similarity_p_max_pa(const gls_similarity *s)
{
    return s->t->p_pa[s->t->n - 1];
}

static double clamp_p(const gls_similarity *s, double p_pa)
{
    return fmin(fmax(p_pa, s->t->p_pa[0]), s->t->p_pa[s->t->n - 1]);
}

double gls_similarity_f0_hz(const gls_similarity *s, double p_pa)
{
    return gsl_interp_eval(s->f_of_p, s->t->p_pa, s->t->f0_hz, clamp_p(s, p_pa),
                           NULL);
}

double gls_similarity_peak_m(const gls_similarity *s, double p_pa)
{
    return gsl_interp_eval(s->h_of_p, s->t->p_pa, s->t->peak_m,
                           clamp_p(s, p_pa), NULL);
}

double gls_similarity_dlnh_dlnp(const gls_similarity *s, double p_pa)
{
    const double p = clamp_p(s, p_pa);
    const double h = gsl_interp_eval(s->h_of_p, s->t->p_pa, s->t->peak_m, p, NULL);
    const double dh = gsl_interp_eval_deriv(s->h_of_p, s->t->p_pa, s->t->peak_m,
                                            p, NULL);
    return dh * p / h;
}

gls_status gls_similarity_pressure_for_peak(const gls_similarity *s,
                                            double peak_m, double *p_pa)
{
    const gls_similarity_table *t = s->t;
    if (!(peak_m >= t->peak_m[0])) {
        *p_pa = t->p_pa[0];
        return GLS_ERANGE;
    }
    if (!(peak_m <= t->peak_m[t->n - 1])) {
        *p_pa = t->p_pa[t->n - 1];
        return GLS_ERANGE;
    }
    *p_pa = gsl_interp_eval(s->p_of_h, t->peak_m, t->p_pa, peak_m, NULL);
    return GLS_OK;
}

gls_status gls_similarity_invert(const gls_similarity *s, double f0_hz,
                                 double peak_m, double *q, double *ps_pa)
{
    double p = 0.0;
    const gls_status st = gls_similarity_pressure_for_peak(s, peak_m, &p);
    *q = f0_hz / gls_similarity_f0_hz(s, p);
    *ps_pa = *q * p;
    return st;
}
