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
    /* The band as a contiguous n x (p+1) block of the storage, not a
     * submatrix view: GSL's band Cholesky steps along the diagonals with a
     * row stride of p + 1 (it sets tda itself), so a view whose rows are
     * cap + 1 apart, as after a wider system, was factored wrongly
     * (GSL_EDOM on a positive definite system; a phonation gap
     * made a pass's bandwidth shrink). */
    b->ab = gsl_matrix_view_array(b->store->data, b->n, p + 1);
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

/* Takahashi's recursion for the band of Z = (L L')^-1 from the band
 * Cholesky factor L that gls__band_ls_solve leaves in b->ab (GSL's
 * lower band storage: ab(j, d) = L(j + d, j)). Every Z(i, j) with
 * |i - j| <= p needs only entries of Z within the band below-right of it,
 * so the band of Z costs O(n p^2) and holds the diagonal. */
void gls__band_ls_inv_diag(gls__band_ls *b, gsl_matrix *z, double *diag)
{
    const size_t n = b->n, p = b->p;
    const gsl_matrix *ab = &b->ab.matrix;
    /* z(j, d) = Z(j + d, j), as the factor. */
    for (size_t ii = n; ii-- > 0;) {
        const double lii = gsl_matrix_get(ab, ii, 0);
        const size_t last = ii + p < n - 1 ? ii + p : n - 1;
        for (size_t j = last; j > ii; j--) {
            double s = 0.0;
            for (size_t k = ii + 1; k <= last; k++) {
                const double lki = gsl_matrix_get(ab, ii, k - ii);
                const double zkj = k >= j ? gsl_matrix_get(z, j, k - j)
                                          : gsl_matrix_get(z, k, j - k);
                s += lki * zkj;
            }
            gsl_matrix_set(z, ii, j - ii, -s / lii);
        }
        double s = 0.0;
        for (size_t k = ii + 1; k <= last; k++)
            s += gsl_matrix_get(ab, ii, k - ii) * gsl_matrix_get(z, ii, k - ii);
        gsl_matrix_set(z, ii, 0, 1.0 / (lii * lii) - s / lii);
        diag[ii] = gsl_matrix_get(z, ii, 0);
    }
}
