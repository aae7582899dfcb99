/* Schedules: the knot spline is GSL's Steffen spline, monotone, constant
 * outside the knots; ramps have the right ends and slopes; bad knots are
 * refused with the knot named. */
#include <gsl/gsl_interp.h>
#include <string.h>

#include "glissando/schedule.h"
#include "testutil.h"

/* Allocation counter: tests/CMakeLists.txt links this program with
 * -Wl,--wrap=malloc,calloc,realloc, so every allocation of the library's
 * (static) code goes through these. */
static unsigned long allocations;
void *__real_malloc(size_t size);
void *__real_calloc(size_t nmemb, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t nmemb, size_t size);
void *__wrap_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size)
{
    allocations++;
    return __real_malloc(size);
}
void *__wrap_calloc(size_t nmemb, size_t size)
{
    allocations++;
    return __real_calloc(nmemb, size);
}
void *__wrap_realloc(void *p, size_t size)
{
    allocations++;
    return __real_realloc(p, size);
}

int main(void)
{
    /* A non-uniform, non-monotone set of knots. */
    const double t[] = {0.0, 0.02, 0.05, 0.06, 0.1, 0.17, 0.2};
    const double q[] = {1.0, 1.2, 1.25, 1.9, 2.0, 1.5, 2.2};
    const double ps[] = {800, 820, 900, 1100, 1050, 1200, 1500};
    const size_t n = sizeof t / sizeof t[0];
    gls_schedule *s = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_schedule_alloc_knots(&s, n, t, q, ps, NULL, &d) == GLS_OK,
          "knot schedule allocates");
    gsl_interp *ref = gsl_interp_alloc(gsl_interp_steffen, n);
    gsl_interp_init(ref, t, q, n);
    double max_err = 0.0, max_derr = 0.0;
    int monotone = 1;
    size_t cursor = 0;
    for (int k = 0; k <= 2000; k++) {
        const double tk = 0.2 * k / 2000.0;
        gls_schedule_value v;
        gls_schedule_eval(s, tk, &cursor, &v);
        const double want = gsl_interp_eval(ref, t, q, tk, NULL);
        const double dwant = gsl_interp_eval_deriv(ref, t, q, tk, NULL);
        max_err = fmax(max_err, fabs(v.q - want));
        if (tk > 0.0 && tk < 0.2)
            max_derr = fmax(max_derr, fabs(v.dq_dt - dwant) / (1.0 + fabs(dwant)));
        for (size_t i = 0; i + 1 < n; i++)
            if (tk >= t[i] && tk <= t[i + 1])
                monotone &= v.q >= fmin(q[i], q[i + 1]) - 1e-12 &&
                            v.q <= fmax(q[i], q[i + 1]) + 1e-12;
    }
    CHECK(max_err < 1e-12, "Q(t) equals gsl_interp_eval (steffen): max error %.3g",
          max_err);
    CHECK(max_derr < 1e-9, "dQ/dt equals gsl_interp_eval_deriv: max error %.3g",
          max_derr);
    CHECK(monotone, "no overshoot between knots (Steffen is monotone)");
    /* Evaluating backwards with the cursor gives the same values. */
    gls_schedule_value fwd, back;
    size_t c2 = n - 2;
    gls_schedule_eval(s, 0.03, NULL, &fwd);
    gls_schedule_eval(s, 0.03, &c2, &back);
    CHECK(fwd.q == back.q && fwd.ps_pa == back.ps_pa,
          "a cursor ahead of the time still finds the right segment");
    gls_schedule_value before, after;
    gls_schedule_eval(s, -1.0, NULL, &before);
    gls_schedule_eval(s, 5.0, NULL, &after);
    CHECK(before.q == q[0] && before.dq_dt == 0.0 && after.q == q[n - 1] &&
              after.ps_pa == ps[n - 1] && after.dq_dt == 0.0,
          "constant outside the knots");
    CHECK(before.q_asym == 1.0, "q_asym defaults to 1");
    CHECK(gls_schedule_end_s(s) == 0.2, "end of the schedule is the last knot");

    /* Updating values keeps times, re-fits the spline. */
    double q2[7];
    for (size_t i = 0; i < n; i++)
        q2[i] = 2.0 * q[i];
    const unsigned long before_update = allocations;
    CHECK(gls_schedule_update(s, q2, ps, NULL, &d) == GLS_OK, "update");
    CHECK(allocations == before_update,
          "update does not allocate (%lu allocations)", allocations - before_update);
    gls_schedule_value up;
    gls_schedule_eval(s, 0.123, NULL, &up);
    CHECK_REL(up.q, 2.0 * gsl_interp_eval(ref, t, q, 0.123, NULL), 1e-12,
              "updated spline is the spline of the new values");
    gsl_interp_free(ref);
    gls_schedule_free(s);

    /* Two knots: a straight line. */
    const double t2[] = {0.0, 1.0}, qq[] = {1.0, 3.0}, pp[] = {0, 100};
    CHECK(gls_schedule_alloc_knots(&s, 2, t2, qq, pp, NULL, &d) == GLS_OK,
          "two knots");
    gls_schedule_value lin;
    gls_schedule_eval(s, 0.25, NULL, &lin);
    CHECK(fabs(lin.q - 1.5) < 1e-14 && fabs(lin.dq_dt - 2.0) < 1e-12,
          "two knots interpolate linearly");
    const double qq2[] = {2.0, 1.0};
    const unsigned long before_update2 = allocations;
    CHECK(gls_schedule_update(s, qq2, pp, NULL, &d) == GLS_OK &&
              allocations == before_update2,
          "two knots: update does not allocate (%lu allocations)",
          allocations - before_update2);
    gls_schedule_free(s);

    /* Ramps: ends, midpoint, and slope against a central difference. */
    const gls_ramp shapes[] = {GLS_RAMP_LINEAR, GLS_RAMP_COSINE};
    for (int k = 0; k < 2; k++) {
        CHECK(gls_schedule_alloc_ramp(&s, 0.5, 1.0, 2.2, 800, 1500, 0.9,
                                      shapes[k], &d) == GLS_OK, "ramp %d", k);
        gls_schedule_value a, b, m, lo, hi;
        gls_schedule_eval(s, 0.0, NULL, &a);
        gls_schedule_eval(s, 0.5, NULL, &b);
        gls_schedule_eval(s, 0.25, NULL, &m);
        CHECK(a.q == 1.0 && b.q == 2.2 && fabs(m.q - 1.6) < 1e-12 &&
                  fabs(m.ps_pa - 1150) < 1e-9 && m.q_asym == 0.9,
              "ramp %d: ends and midpoint", k);
        const double h = 1e-6, tk = 0.13;
        gls_schedule_eval(s, tk, NULL, &m);
        gls_schedule_eval(s, tk - h, NULL, &lo);
        gls_schedule_eval(s, tk + h, NULL, &hi);
        CHECK_REL(m.dq_dt, (hi.q - lo.q) / (2 * h), 1e-6, "ramp slope dQ/dt");
        gls_drive dr;
        gls_schedule_drive(s, tk, NULL, &dr);
        CHECK_REL(dr.q[1], m.q * 0.9, 1e-15, "right side Q_R = Q q_asym");
        gls_schedule_free(s);
    }

    /* Bad knots are refused, naming the knot. */
    const double tb[] = {0.0, 0.1, 0.1};
    const double qb[] = {1.0, 1.0, 1.0}, pb[] = {0, 0, 0};
    gls_diag_clear(&d);
    CHECK(gls_schedule_alloc_knots(&s, 3, tb, qb, pb, NULL, &d) == GLS_ERANGE &&
              d.line == 3 && s == NULL,
          "non-increasing time refused at knot %zu: %s", d.line, d.message);
    const double qz[] = {1.0, 0.0, 1.0}, tg[] = {0.0, 0.1, 0.2};
    gls_diag_clear(&d);
    CHECK(gls_schedule_alloc_knots(&s, 3, tg, qz, pb, NULL, &d) == GLS_ERANGE &&
              d.line == 2, "Q = 0 refused: %s", d.message);
    const double pn[] = {0, NAN, 0};
    gls_diag_clear(&d);
    CHECK(gls_schedule_alloc_knots(&s, 3, tg, qb, pn, NULL, &d) == GLS_ERANGE &&
              d.line == 2, "Ps = NaN refused: %s", d.message);
    CHECK(gls_schedule_alloc_knots(&s, 0, tg, qb, pb, NULL, &d) == GLS_ENODATA,
          "no knots refused");
    CHECK(gls_schedule_alloc_ramp(&s, 0.0, 1, 1, 0, 0, 1, GLS_RAMP_LINEAR, &d) ==
              GLS_ERANGE, "zero ramp duration refused");
    CHECK(gls_schedule_alloc_ramp(&s, 1.0, 1, 1, -1, 0, 1, GLS_RAMP_LINEAR, &d) ==
              GLS_ERANGE, "negative pressure refused");
    gls_ramp shape;
    CHECK(gls_schedule_ramp_parse("cosine", &shape) == GLS_OK && shape == GLS_RAMP_COSINE &&
              gls_schedule_ramp_parse("sine", &shape) == GLS_EINVAL, "ramp names");
    return tu_finish();
}
