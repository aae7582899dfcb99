/* Small test harness: checks with tolerances, a failure count, and
 * independent measurements of simulated trajectories. */
#ifndef GLISSANDO_TESTUTIL_H
#define GLISSANDO_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int tu_failures;
static int tu_checks;

#define CHECK(cond, ...)                                                     \
    do {                                                                     \
        tu_checks++;                                                         \
        if (!(cond)) {                                                       \
            tu_failures++;                                                   \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                      \
            printf(__VA_ARGS__);                                             \
            printf("\n");                                                    \
        } else {                                                             \
            printf("ok   ");                                                 \
            printf(__VA_ARGS__);                                             \
            printf("\n");                                                    \
        }                                                                    \
    } while (0)

/* |got - want| <= rel |want|, reported with both values. */
#define CHECK_REL(got, want, rel, what)                                      \
    do {                                                                     \
        const double g_ = (got), w_ = (want);                                \
        CHECK(fabs(g_ - w_) <= (rel) * fabs(w_),                             \
              "%s: %.6g vs %.6g (rel. diff %.3g, tol %.3g)", what, g_, w_,   \
              fabs(g_ - w_) / fabs(w_), (double)(rel));                      \
    } while (0)

static inline int tu_finish(void)
{
    printf("%d checks, %d failed\n", tu_checks, tu_failures);
    return tu_failures ? 1 : 0;
}

/* Mean-crossing frequency of x[from..n) at fs: upward crossings of the
 * mean, located by linear interpolation; (crossings - 1) / span. Returns 0
 * if fewer than two crossings. An estimate independent of the library's
 * signal module. */
static inline double tu_crossing_f0(const double *x, size_t from, size_t n,
                                    double fs)
{
    double mean = 0.0;
    for (size_t i = from; i < n; i++)
        mean += x[i];
    mean /= (double)(n - from);
    double first = -1.0, last = -1.0;
    int count = 0;
    for (size_t i = from + 1; i < n; i++) {
        if (x[i - 1] < mean && x[i] >= mean) {
            const double t =
                ((double)(i - 1) + (mean - x[i - 1]) / (x[i] - x[i - 1])) / fs;
            if (first < 0.0)
                first = t;
            last = t;
            count++;
        }
    }
    return count >= 2 ? (count - 1) / (last - first) : 0.0;
}

static inline double tu_max(const double *x, size_t from, size_t n)
{
    double m = -INFINITY;
    for (size_t i = from; i < n; i++)
        m = x[i] > m ? x[i] : m;
    return m;
}

static inline double tu_min(const double *x, size_t from, size_t n)
{
    double m = INFINITY;
    for (size_t i = from; i < n; i++)
        m = x[i] < m ? x[i] : m;
    return m;
}

#endif
