/* The reference loop's interface (ref_loop.h): its model constants, SI. */
#ifndef GLS_BENCH_REF_LOOP_API_H
#define GLS_BENCH_REF_LOOP_API_H

#include <stddef.h>

typedef struct {
    double m1, m2, k1, k2, kc, c1, c2, r1, r2, d1, l, a01, a02;
    double q[2];  /* Q_L, Q_R */
    double dq[2]; /* their rates (1/s); 0 for constants */
    double ps;    /* Pa */
} ref_model;

/* Integrates state y (8 values: per side x1, x2, v1, v2) for n samples of
 * sps RK4 steps of h s each, writing each side's gap (m) per sample;
 * returns the sum of the left gaps (so the work cannot be dropped). */
double gls_bench_ref_plain(const ref_model *m, double h, unsigned sps, size_t n,
                           double *y, double *gap_left, double *gap_right);
double gls_bench_ref_fast(const ref_model *m, double h, unsigned sps, size_t n,
                          double *y, double *gap_left, double *gap_right);

#endif
