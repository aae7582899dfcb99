/* Private: small dense linear systems (n up to a handful), solved in place
 * without allocating, for the local fits of the analysis and extraction
 * stages (per-cycle harmonic fits, sub-pixel quadratic fits). Larger or
 * banded systems go to GSL (see src/inversion). */
#ifndef GLS_COMMON_LINSOLVE_H
#define GLS_COMMON_LINSOLVE_H

#include <math.h>
#include <stddef.h>

/* Solves the n x n system A x = b by Gaussian elimination with partial
 * pivoting. A is row-major (A[i * n + j]) and is overwritten; b is
 * overwritten by x. Returns 0, or -1 (A and b then undefined) if a pivot
 * is at most rel_tol times the largest |A_ij|, i.e. A is singular at that
 * relative precision, or if A is all zero. Inline: its callers solve
 * 3 x 3 and 4 x 4 systems per frame or per pixel, and a call the compiler
 * cannot unroll for a known n cost the envelope's fit 8 % of its time. */
static inline int gls_linsolve_small(double *A, double *b, size_t n, double rel_tol)
{
    double scale = 0.0;
    for (size_t i = 0; i < n * n; i++)
        scale = fmax(scale, fabs(A[i]));
    if (!(scale > 0.0))
        return -1;
    for (size_t c = 0; c < n; c++) {
        size_t p = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(A[r * n + c]) > fabs(A[p * n + c]))
                p = r;
        if (!(fabs(A[p * n + c]) > rel_tol * scale))
            return -1;
        if (p != c) {
            for (size_t j = 0; j < n; j++) {
                const double t = A[c * n + j];
                A[c * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
            const double t = b[c];
            b[c] = b[p];
            b[p] = t;
        }
        for (size_t r = c + 1; r < n; r++) {
            const double f = A[r * n + c] / A[c * n + c];
            for (size_t j = c; j < n; j++)
                A[r * n + j] -= f * A[c * n + j];
            b[r] -= f * b[c];
        }
    }
    for (size_t r = n; r-- > 0;) {
        double s = b[r];
        for (size_t j = r + 1; j < n; j++)
            s -= A[r * n + j] * b[j];
        b[r] = s / A[r * n + r];
    }
    return 0;
}

#endif
