/* The two-mass model: standard parameters, forces, observables (see
 * glissando/model.h and docs/model.md). */
#include "glissando/model.h"

#include <math.h>
#include <string.h>

#include "model/model_impl.h"

gls_model_params gls_model_params_standard(void)
{
    /* SH95 p. 1876, converted to SI; l from IF72. */
    gls_model_params p;
    p.m1_kg = 1.25e-4;
    p.m2_kg = 2.5e-5;
    p.k1_n_per_m = 80.0;
    p.k2_n_per_m = 8.0;
    p.kc_n_per_m = 25.0;
    p.c1_n_per_m = 3.0 * p.k1_n_per_m;
    p.c2_n_per_m = 3.0 * p.k2_n_per_m;
    p.r1_kg_per_s = 0.02;
    p.r2_kg_per_s = 0.02;
    p.d1_m = 2.5e-3;
    p.d2_m = 0.5e-3;
    p.l_m = 14e-3;
    p.a01_m2 = 5e-6;
    p.a02_m2 = 5e-6;
    p.rho_kg_per_m3 = 1.13;
    return p;
}

gls_status gls_model_params_check(const gls_model_params *p, gls_diag *diag)
{
    const struct {
        const char *name;
        double value;
    } v[] = {
        {"m1", p->m1_kg},          {"m2", p->m2_kg},
        {"k1", p->k1_n_per_m},     {"k2", p->k2_n_per_m},
        {"kc", p->kc_n_per_m},     {"c1", p->c1_n_per_m},
        {"c2", p->c2_n_per_m},     {"r1", p->r1_kg_per_s},
        {"r2", p->r2_kg_per_s},    {"d1", p->d1_m},
        {"d2", p->d2_m},           {"l", p->l_m},
        {"rho", p->rho_kg_per_m3},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        if (!isfinite(v[i].value) || v[i].value <= 0.0) {
            gls_diag_set(diag, "model parameter %s = %g must be finite and > 0",
                         v[i].name, v[i].value);
            return GLS_ERANGE;
        }
    }
    /* The rest areas may be zero or negative: folds closed or pressed
     * together at rest (adduction). */
    if (!isfinite(p->a01_m2) || !isfinite(p->a02_m2)) {
        gls_diag_set(diag, "model rest areas a01 = %g, a02 = %g must be finite",
                     p->a01_m2, p->a02_m2);
        return GLS_ERANGE;
    }
    return GLS_OK;
}

static void coef_from_drive(gls__coef *c, const gls_model_params *p,
                            gls_theta theta, const gls_drive *d, int mass_rate)
{
    gls__coef_fixed(c, p, theta, mass_rate);
    gls__coef_drive(c, p, d->q, d->dq_dt, d->ps_pa);
}

void gls_model_forces(const gls_model_params *p, gls_theta theta,
                      const gls_drive *drive, const double y[GLS_STATE_DIM],
                      double force[GLS_STATE_DIM])
{
    gls__coef c;
    double f[2][2];
    coef_from_drive(&c, p, theta, drive, 1);
    gls__forces(&c, y, f);
    for (int a = 0; a < 2; a++) {
        force[GLS_IDX(a, GLS_STATE_X1)] = f[a][0];
        force[GLS_IDX(a, GLS_STATE_X2)] = f[a][1];
        force[GLS_IDX(a, GLS_STATE_V1)] = 0.0;
        force[GLS_IDX(a, GLS_STATE_V2)] = 0.0;
    }
}

void gls_model_rhs(const gls_model_params *p, gls_theta theta,
                   const gls_drive *drive, int mass_rate_term,
                   const double y[GLS_STATE_DIM], double dydt[GLS_STATE_DIM])
{
    gls__coef c;
    coef_from_drive(&c, p, theta, drive, mass_rate_term);
    gls__rhs(&c, y, dydt);
}

double gls_model_edge_m(const gls_model_params *p, double x1_m)
{
    return fmax(0.0, 0.5 * p->a01_m2 / p->l_m + x1_m);
}

double gls_model_edge2_m(const gls_model_params *p, double x2_m)
{
    return fmax(0.0, 0.5 * p->a02_m2 / p->l_m + x2_m);
}

double gls_model_gap_m(const gls_model_params *p, double x1_m, double x2_m)
{
    return fmin(gls_model_edge_m(p, x1_m), gls_model_edge2_m(p, x2_m));
}

double gls_model_observe_m(const gls_model_params *p, int observable,
                           double x1_m, double x2_m)
{
    return observable == GLS_OBSERVABLE_GAP ? gls_model_gap_m(p, x1_m, x2_m)
                                            : gls_model_edge_m(p, x1_m);
}

const char *gls_observable_name(int observable)
{
    return observable == GLS_OBSERVABLE_GAP     ? "gap"
           : observable == GLS_OBSERVABLE_LOWER ? "lower"
                                                : NULL;
}

gls_status gls_observable_parse(const char *name, int *out)
{
    if (name && strcmp(name, "gap") == 0)
        *out = GLS_OBSERVABLE_GAP;
    else if (name && (strcmp(name, "lower") == 0 || strcmp(name, "edge") == 0))
        *out = GLS_OBSERVABLE_LOWER;
    else
        return GLS_EINVAL;
    return GLS_OK;
}

gls_areas gls_model_areas(const gls_model_params *p,
                          const double y[GLS_STATE_DIM])
{
    const double a1l = 0.5 * p->a01_m2 + p->l_m * y[GLS_IDX(0, GLS_STATE_X1)];
    const double a2l = 0.5 * p->a02_m2 + p->l_m * y[GLS_IDX(0, GLS_STATE_X2)];
    const double a1r = 0.5 * p->a01_m2 + p->l_m * y[GLS_IDX(1, GLS_STATE_X1)];
    const double a2r = 0.5 * p->a02_m2 + p->l_m * y[GLS_IDX(1, GLS_STATE_X2)];
    gls_areas a;
    a.a1_m2 = a1l + a1r;
    a.a2_m2 = a2l + a2r;
    a.amin_m2 = fmin(a1l, a2l) + fmin(a1r, a2r);
    return a;
}

double gls_model_flow(const gls_model_params *p, gls_theta theta,
                      double ps_pa, const double y[GLS_STATE_DIM])
{
    const gls_areas a = gls_model_areas(p, y);
    const double th = gls__theta(theta == GLS_THETA_SMOOTH, 50.0 / fabs(p->a01_m2),
                                 a.amin_m2);
    if (ps_pa <= 0.0 || th == 0.0)
        return 0.0;
    return sqrt(2.0 * ps_pa / p->rho_kg_per_m3) * a.amin_m2 * th;
}
