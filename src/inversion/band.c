/* Banded least squares (see invert_impl.h). */
#include <gsl/gsl_linalg.h>

#include "inversion/invert_impl.h"

gls_status gls__band_ls_alloc(gls__band_ls *b, size_t n, size_t cap)
{
    b->n = n;
    b->cap = cap < n ? cap : n - 1;
    b->p = 0;
    b->store = gsl_matrix_calloc(n, b->cap + 1);
    b->rhs = gsl_vector_calloc(n);
    b->sol = gsl_vector_alloc(n);
    return b->store && b->rhs && b->sol ? GLS_OK : GLS_ENOMEM;
}

void gls__band_ls_free(gls__band_ls *b)
{
    gsl_matrix_free(b->store);
    gsl_vector_free(b->rhs);
    gsl_vector_free(b->sol);
    b->store = NULL;
    b->rhs = b->sol = NULL;
}

gls_status gls__band_ls_begin(gls__band_ls *b, size_t p)
{
    if (p > b->n - 1)
        p = b->n - 1;
    if (p > b->cap) {
        /* A wider gap between measured knots than any before: the one
         * place a pass may allocate. */
        gsl_matrix *m = gsl_matrix_alloc(b->n, p + 1);
        if (!m)
            return GLS_ENOMEM;
        gsl_matrix_free(b->store);
        b->store = m;
        b->cap = p;
    }
    b->p = p;
    b->ab = gsl_matrix_submatrix(b->store, 0, 0, b->n, p + 1);
    gsl_matrix_set_zero(&b->ab.matrix);
    gsl_vector_set_zero(b->rhs);
    return GLS_OK;
}

void gls__band_ls_row(gls__band_ls *b, const size_t *idx, const double *val,
                      size_t m, double y)
{
    for (size_t i = 0; i < m; i++) {
        for (size_t j = 0; j <= i; j++) {
            const size_t d = idx[i] - idx[j];
            if (d <= b->p) {
                double *e = gsl_matrix_ptr(&b->ab.matrix, idx[j], d);
                *e += val[i] * val[j] * (i == j || d != 0 ? 1.0 : 2.0);
            }
        }
        *gsl_vector_ptr(b->rhs, idx[i]) += val[i] * y;
    }
}

/* GSL's own return codes are checked; its error handler is the host's
 * (glissando/invert.h). */
int gls__band_ls_solve(gls__band_ls *b)
{
    int rc = gsl_linalg_cholesky_band_decomp(&b->ab.matrix);
    if (rc == 0)
        rc = gsl_linalg_cholesky_band_solve(&b->ab.matrix, b->rhs, b->sol);
    return rc;
}
