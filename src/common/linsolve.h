/* Private: small dense linear systems (n up to a handful), solved in place
 * without allocating, for the local fits of the analysis and extraction
 * stages (per-cycle harmonic fits, sub-pixel quadratic fits). Larger or
 * banded systems go to GSL (see src/inversion). */
#ifndef GLS_COMMON_LINSOLVE_H
#define GLS_COMMON_LINSOLVE_H

#include <stddef.h>

/* Solves the n x n system A x = b by Gaussian elimination with partial
 * pivoting. A is row-major (A[i * n + j]) and is overwritten; b is
 * overwritten by x. Returns 0, or -1 (A and b then undefined) if a pivot
 * is at most rel_tol times the largest |A_ij|, i.e. A is singular at that
 * relative precision, or if A is all zero. */
int gls_linsolve_small(double *A, double *b, size_t n, double rel_tol);

#endif
