/* Small test harness: checks with tolerances, a failure count, and
 * independent measurements of simulated trajectories. */
#ifndef GLISSANDO_TESTUTIL_H
#define GLISSANDO_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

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

/* Makes a fresh folder /tmp/gls_NAME_XXXXXX, its path in buf; exits if it
 * cannot. Pair with tu_tmpdir_remove. */
static inline void tu_tmpdir_make(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "/tmp/gls_%s_XXXXXX", name);
    if (!mkdtemp(buf)) {
        perror("mkdtemp");
        exit(1);
    }
}

/* Removes folder dir and everything in it (says so if it cannot). */
static inline void tu_tmpdir_remove(const char *dir)
{
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", dir);
}

/* Size of the file at path in bytes, or -1 if there is none. */
static inline long tu_file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Non-zero if no file in dir has a temporary name (gls_output's
 * DEST.tmp-XXXXXX): an output written whole or not at all. */
static inline int tu_no_tmp_files(const char *dir)
{
    char cmd[400];
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -q 'tmp-'", dir);
    return system(cmd) != 0;
}

#endif
