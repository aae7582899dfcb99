/* Schedules of Q(t), Ps(t), q_asym(t) (see glissando/schedule.h).
 *
 * Knot schedules use GSL's Steffen spline for the slopes at the knots; each
 * segment is then the cubic Hermite polynomial with those values and slopes
 * (which is exactly the spline GSL evaluates), stored as polynomial
 * coefficients so the integrator's hot loop evaluates it with Horner's rule
 * and a forward-moving cursor instead of a search. */
#include "glissando/schedule.h"
#include "model/schedule_impl.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { CH_Q = 0, CH_PS = 1, CH_QA = 2, N_CH = 3 };

struct gls_schedule {
    int is_ramp;
    /* ramp */
    gls_ramp shape;
    double duration_s;
    double start[N_CH], end[N_CH];
    /* knots */
    size_t n;
    double *t;     /* n knot times */
    double *val;   /* n x N_CH knot values */
    double *coef;  /* (n-1) x N_CH x 4 polynomial coefficients in (t - t_i) */
    /* Scratch of build_coefficients, allocated with the schedule so that
     * gls_schedule_update does not allocate: one channel's values and
     * slopes, and GSL's spline (n >= 3; its init does not allocate). */
    double *y, *slope;
    gsl_interp *interp;
    int constant;
    char kind[48];
};

gls_status gls_schedule_ramp_parse(const char *name, gls_ramp *shape)
{
    if (strcmp(name, "linear") == 0) {
        *shape = GLS_RAMP_LINEAR;
        return GLS_OK;
    }
    if (strcmp(name, "cosine") == 0) {
        *shape = GLS_RAMP_COSINE;
        return GLS_OK;
    }
    return GLS_EINVAL;
}

static gls_status check_value(int ch, double v, size_t knot, gls_diag *diag)
{
    static const char *const names[N_CH] = {"Q", "Ps", "q_asym"};
    const int ok = isfinite(v) && (ch == CH_PS ? v >= 0.0 : v > 0.0);
    if (ok)
        return GLS_OK;
    if (diag)
        diag->line = knot;
    gls_diag_set(diag, "%s = %g %s", names[ch], v,
                 ch == CH_PS ? "must be finite and >= 0"
                             : "must be finite and > 0");
    return GLS_ERANGE;
}

/* Checks knot i (0-based) of the three channels; q_asym may be NULL. */
static gls_status check_knot(const double *q, const double *ps_pa,
                             const double *q_asym, size_t i, gls_diag *diag)
{
    gls_status st = check_value(CH_Q, q[i], i + 1, diag);
    if (st == GLS_OK)
        st = check_value(CH_PS, ps_pa[i], i + 1, diag);
    if (st == GLS_OK && q_asym)
        st = check_value(CH_QA, q_asym[i], i + 1, diag);
    return st;
}

/* Recomputes the per-segment cubic coefficients from s->val, in the
 * scratch allocated with s (no allocation). */
static gls_status build_coefficients(gls_schedule *s)
{
    const size_t n = s->n;
    s->constant = 1;
    for (size_t i = 1; i < n; i++)
        for (int c = 0; c < N_CH; c++)
            if (s->val[i * N_CH + (size_t)c] != s->val[c])
                s->constant = 0;
    if (n < 2)
        return GLS_OK;

    double *slope = s->slope, *y = s->y;
    for (int c = 0; c < N_CH; c++) {
        for (size_t i = 0; i < n; i++)
            y[i] = s->val[i * N_CH + (size_t)c];
        if (n >= 3) {
            if (gsl_interp_init(s->interp, s->t, y, n) != GSL_SUCCESS)
                return GLS_EINVAL;
            for (size_t i = 0; i < n; i++)
                slope[i] = gsl_interp_eval_deriv(s->interp, s->t, y, s->t[i], NULL);
        } else {
            slope[0] = slope[1] = (y[1] - y[0]) / (s->t[1] - s->t[0]);
        }
        for (size_t i = 0; i + 1 < n; i++) {
            const double h = s->t[i + 1] - s->t[i];
            const double delta = (y[i + 1] - y[i]) / h;
            double *k = &s->coef[(i * N_CH + (size_t)c) * 4];
            k[0] = y[i];
            k[1] = slope[i];
            k[2] = (3.0 * delta - 2.0 * slope[i] - slope[i + 1]) / h;
            k[3] = (slope[i] + slope[i + 1] - 2.0 * delta) / (h * h);
        }
    }
    return GLS_OK;
}

gls_status gls_schedule_alloc_knots(gls_schedule **out, size_t n,
                                    const double *t_s, const double *q,
                                    const double *ps_pa, const double *q_asym,
                                    gls_diag *diag)
{
    *out = NULL;
    if (n == 0) {
        gls_diag_set(diag, "a schedule needs at least one knot");
        return GLS_ENODATA;
    }
    if (n > SIZE_MAX / (sizeof(double) * N_CH * 4)) {
        gls_diag_set(diag, "too many schedule knots (%zu)", n);
        return GLS_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t_s[i])) {
            if (diag)
                diag->line = i + 1;
            gls_diag_set(diag, "time %g is not finite", t_s[i]);
            return GLS_ERANGE;
        }
        if (i > 0 && !(t_s[i] > t_s[i - 1])) {
            if (diag)
                diag->line = i + 1;
            gls_diag_set(diag, "time %g s does not increase (previous %g s)",
                         t_s[i], t_s[i - 1]);
            return GLS_ERANGE;
        }
        const gls_status st = check_knot(q, ps_pa, q_asym, i, diag);
        if (st != GLS_OK)
            return st;
    }
    gls_schedule *s = calloc(1, sizeof *s);
    if (!s)
        return GLS_ENOMEM;
    s->n = n;
    s->t = malloc(n * sizeof *s->t);
    s->val = malloc(n * N_CH * sizeof *s->val);
    s->coef = malloc((n > 1 ? n - 1 : 1) * N_CH * 4 * sizeof *s->coef);
    s->y = malloc(n * sizeof *s->y);
    s->slope = malloc(n * sizeof *s->slope);
    if (n >= 3)
        s->interp = gsl_interp_alloc(gsl_interp_steffen, n);
    if (!s->t || !s->val || !s->coef || !s->y || !s->slope ||
        (n >= 3 && !s->interp)) {
        gls_schedule_free(s);
        return GLS_ENOMEM;
    }
    memcpy(s->t, t_s, n * sizeof *s->t);
    for (size_t i = 0; i < n; i++) {
        s->val[i * N_CH + CH_Q] = q[i];
        s->val[i * N_CH + CH_PS] = ps_pa[i];
        s->val[i * N_CH + CH_QA] = q_asym ? q_asym[i] : 1.0;
    }
    const gls_status st = build_coefficients(s);
    if (st != GLS_OK) {
        gls_diag_set(diag, "cannot build the schedule spline");
        gls_schedule_free(s);
        return st;
    }
    snprintf(s->kind, sizeof s->kind, "steffen spline, %zu knots", n);
    *out = s;
    return GLS_OK;
}

gls_status gls_schedule_alloc_ramp(gls_schedule **out, double duration_s,
                                   double q0, double q1, double ps0_pa,
                                   double ps1_pa, double q_asym,
                                   gls_ramp shape, gls_diag *diag)
{
    *out = NULL;
    if (!isfinite(duration_s) || duration_s <= 0.0) {
        gls_diag_set(diag, "ramp duration %g s must be > 0", duration_s);
        return GLS_ERANGE;
    }
    gls_status st = check_value(CH_Q, q0, 0, diag);
    if (st == GLS_OK)
        st = check_value(CH_Q, q1, 0, diag);
    if (st == GLS_OK)
        st = check_value(CH_PS, ps0_pa, 0, diag);
    if (st == GLS_OK)
        st = check_value(CH_PS, ps1_pa, 0, diag);
    if (st == GLS_OK)
        st = check_value(CH_QA, q_asym, 0, diag);
    if (st != GLS_OK)
        return st;
    if (shape != GLS_RAMP_LINEAR && shape != GLS_RAMP_COSINE) {
        gls_diag_set(diag, "unknown ramp shape");
        return GLS_EINVAL;
    }
    gls_schedule *s = calloc(1, sizeof *s);
    if (!s)
        return GLS_ENOMEM;
    s->is_ramp = 1;
    s->shape = shape;
    s->duration_s = duration_s;
    s->start[CH_Q] = q0;
    s->end[CH_Q] = q1;
    s->start[CH_PS] = ps0_pa;
    s->end[CH_PS] = ps1_pa;
    s->start[CH_QA] = s->end[CH_QA] = q_asym;
    s->constant = q0 == q1 && ps0_pa == ps1_pa;
    snprintf(s->kind, sizeof s->kind, "%s ramp over %g s",
             shape == GLS_RAMP_LINEAR ? "linear" : "cosine", duration_s);
    *out = s;
    return GLS_OK;
}

gls_status gls_schedule_update(gls_schedule *s, const double *q,
                               const double *ps_pa, const double *q_asym,
                               gls_diag *diag)
{
    if (s->is_ramp)
        return GLS_EINVAL;
    for (size_t i = 0; i < s->n; i++) {
        const gls_status st = check_knot(q, ps_pa, q_asym, i, diag);
        if (st != GLS_OK)
            return st;
    }
    for (size_t i = 0; i < s->n; i++) {
        s->val[i * N_CH + CH_Q] = q[i];
        s->val[i * N_CH + CH_PS] = ps_pa[i];
        if (q_asym)
            s->val[i * N_CH + CH_QA] = q_asym[i];
    }
    return build_coefficients(s);
}

void gls_schedule_free(gls_schedule *s)
{
    if (!s)
        return;
    free(s->t);
    free(s->val);
    free(s->coef);
    free(s->y);
    free(s->slope);
    gsl_interp_free(s->interp);
    free(s);
}

static void eval_ramp(const gls_schedule *s, double t, double out[N_CH],
                      double der[N_CH])
{
    double u, du; /* progress in [0, 1] and its rate (1/s) */
    if (t <= 0.0 || t >= s->duration_s) {
        u = t <= 0.0 ? 0.0 : 1.0;
        du = 0.0;
    } else if (s->shape == GLS_RAMP_LINEAR) {
        u = t / s->duration_s;
        du = 1.0 / s->duration_s;
    } else {
        const double w = M_PI / s->duration_s;
        u = 0.5 * (1.0 - cos(w * t));
        du = 0.5 * w * sin(w * t);
    }
    for (int c = 0; c < N_CH; c++) {
        const double span = s->end[c] - s->start[c];
        out[c] = s->start[c] + span * u;
        der[c] = span * du;
    }
}

static void eval_knots(const gls_schedule *s, double t, size_t *cursor,
                       double out[N_CH], double der[N_CH])
{
    const size_t n = s->n;
    if (n == 1 || t <= s->t[0] || t >= s->t[n - 1]) {
        const size_t i = (n == 1 || t <= s->t[0]) ? 0 : n - 1;
        for (int c = 0; c < N_CH; c++) {
            out[c] = s->val[i * N_CH + (size_t)c];
            der[c] = 0.0;
        }
        return;
    }
    size_t i = cursor ? *cursor : 0;
    if (i > n - 2)
        i = n - 2;
    while (t >= s->t[i + 1])
        i++;
    while (t < s->t[i])
        i--;
    if (cursor)
        *cursor = i;
    const double x = t - s->t[i];
    for (int c = 0; c < N_CH; c++) {
        const double *k = &s->coef[(i * N_CH + (size_t)c) * 4];
        out[c] = k[0] + x * (k[1] + x * (k[2] + x * k[3]));
        der[c] = k[1] + x * (2.0 * k[2] + x * 3.0 * k[3]);
    }
}

void gls_schedule_eval(const gls_schedule *s, double t_s, size_t *cursor,
                       gls_schedule_value *v)
{
    double out[N_CH], der[N_CH];
    if (s->is_ramp)
        eval_ramp(s, t_s, out, der);
    else
        eval_knots(s, t_s, cursor, out, der);
    v->q = out[CH_Q];
    v->dq_dt = der[CH_Q];
    v->ps_pa = out[CH_PS];
    v->q_asym = out[CH_QA];
    v->dq_asym_dt = der[CH_QA];
}

void gls_schedule_drive(const gls_schedule *s, double t_s, size_t *cursor,
                        gls_drive *d)
{
    gls_schedule_value v;
    gls_schedule_eval(s, t_s, cursor, &v);
    d->q[GLS_SIDE_LEFT] = v.q;
    d->dq_dt[GLS_SIDE_LEFT] = v.dq_dt;
    d->q[GLS_SIDE_RIGHT] = v.q * v.q_asym;
    d->dq_dt[GLS_SIDE_RIGHT] = v.dq_dt * v.q_asym + v.q * v.dq_asym_dt;
    d->ps_pa = v.ps_pa;
}

/* A constant piece: the values of knot i (or of the ramp's end). */
static void piece_constant(gls__schedule_piece *p, const double *val)
{
    memset(p, 0, sizeof *p);
    for (int c = 0; c < N_CH; c++)
        p->k[c][0] = val[c];
}

int gls__schedule_piece_get(const gls_schedule *s, double t_lo, double t_hi,
                            size_t *cursor, gls__schedule_piece *piece)
{
    if (s->is_ramp) {
        /* Constant outside [0, duration] (t <= 0 and t >= duration
         * included, as eval_ramp); a straight line inside. */
        if (t_hi <= 0.0 || t_lo >= s->duration_s) {
            piece_constant(piece, t_hi <= 0.0 ? s->start : s->end);
            return 1;
        }
        if (s->shape != GLS_RAMP_LINEAR || !(t_lo > 0.0 && t_hi < s->duration_s))
            return 0;
        memset(piece, 0, sizeof *piece);
        for (int c = 0; c < N_CH; c++) {
            piece->k[c][0] = s->start[c];
            piece->k[c][1] = (s->end[c] - s->start[c]) / s->duration_s;
        }
        return 1;
    }
    const size_t n = s->n;
    if (n == 1 || t_hi <= s->t[0]) {
        piece_constant(piece, s->val);
        return 1;
    }
    if (t_lo >= s->t[n - 1]) {
        piece_constant(piece, s->val + (n - 1) * N_CH);
        return 1;
    }
    /* Inside: one segment's cubic. The spline is C1 at the inner knots,
     * so the segment may end on one (its cubic there equals the next's to
     * rounding); at the first and the last knot the slope jumps to zero. */
    if (!(t_lo > s->t[0]))
        return 0;
    size_t i = cursor ? *cursor : 0;
    if (i > n - 2)
        i = n - 2;
    while (t_lo >= s->t[i + 1])
        i++;
    while (t_lo < s->t[i])
        i--;
    if (cursor)
        *cursor = i;
    if (i + 2 < n ? !(t_hi <= s->t[i + 1]) : !(t_hi < s->t[i + 1]))
        return 0;
    piece->t_ref = s->t[i];
    for (int c = 0; c < N_CH; c++)
        memcpy(piece->k[c], &s->coef[(i * N_CH + (size_t)c) * 4], 4 * sizeof(double));
    return 1;
}

int gls_schedule_is_constant(const gls_schedule *s) { return s->constant; }

double gls_schedule_end_s(const gls_schedule *s)
{
    return s->is_ramp ? s->duration_s : s->t[s->n - 1];
}

size_t gls_schedule_knots(const gls_schedule *s) { return s->is_ramp ? 0 : s->n; }

const char *gls_schedule_kind(const gls_schedule *s) { return s->kind; }
