/* Analysis speed: samples per second of gls_signal_analyze (f0 contour,
 * envelope and cycles) and of gls_signal_cycles_find alone, on a 10 s
 * synthetic recording (a clipped pulse train gliding 100 -> 600 Hz with
 * noise), at 20 kHz and at an HGG camera's 4 kHz. The workspace is made
 * once and reused, as the inversion does. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "glissando/signal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Clipped pulses with harmonics, exponential glide f0 -> f1 over dur_s,
 * plus deterministic pseudo-random noise (a linear congruential
 * generator, so the benchmark needs nothing else). */
static void make_signal(double *x, size_t n, double fs, double dur_s)
{
    const double f0 = 100.0, f1 = 600.0, r = log(f1 / f0) / dur_s;
    unsigned long long s = 12345;
    for (size_t i = 0; i < n; i++) {
        const double t = (double)i / fs;
        const double ph = 2.0 * M_PI * f0 * (exp(r * t) - 1.0) / r;
        const double v = sin(ph) + 0.35 * sin(2.0 * ph + 0.7) +
                         0.12 * sin(3.0 * ph + 1.9) - 0.3;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        const double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
        x[i] = fmax(0.0, 0.5 * v + 0.02 * u);
    }
}

static int run(double fs, double dur_s, int repeats)
{
    const size_t n = (size_t)(fs * dur_s);
    double *x = malloc(n * sizeof(double));
    if (!x)
        return 1;
    make_signal(x, n, fs, dur_s);
    gls_diag d;
    gls_signal_workspace *w = NULL;
    double t0 = now_s();
    if (gls_signal_alloc(&w, fs, n, NULL, &d) != GLS_OK) {
        printf("alloc failed: %s\n", d.message);
        free(x);
        return 1;
    }
    const double t_alloc = now_s() - t0;
    gls_signal_track *tr = NULL;
    gls_signal_cycles *cy = NULL;
    gls_signal_track_alloc(&tr, gls_signal_frames(w, n));
    gls_signal_cycles_alloc(&cy, gls_signal_max_cycles(w, n));
    double best_a = INFINITY, best_c = INFINITY;
    for (int r = 0; r < repeats; r++) {
        t0 = now_s();
        gls_signal_analyze(w, x, n, tr, cy, &d);
        best_a = fmin(best_a, now_s() - t0);
        t0 = now_s();
        gls_signal_cycles_find(w, x, n, cy, &d);
        best_c = fmin(best_c, now_s() - t0);
    }
    size_t voiced = 0;
    for (size_t k = 0; k < tr->n; k++)
        voiced += tr->voiced[k];
    const gls_signal_options p = gls_signal_get_options(w);
    printf("%7.0f Hz %5.1f s %8zu samples  window %4.1f ms hop %.1f ms  "
           "%5zu frames (%zu voiced) %5zu cycles\n", fs, dur_s, n,
           1e3 * p.window_s, 1e3 * p.hop_s, tr->n, voiced, cy->n);
    printf("          workspace %.1f ms; analyze %.1f ms = %.2f Msamples/s "
           "(%.0f x real time); cycles only %.1f ms = %.1f Msamples/s\n",
           1e3 * t_alloc, 1e3 * best_a, (double)n / best_a / 1e6,
           dur_s / best_a, 1e3 * best_c, (double)n / best_c / 1e6);
    gls_signal_track_free(tr);
    gls_signal_cycles_free(cy);
    gls_signal_free(w);
    free(x);
    return 0;
}

int main(void)
{
    printf("gls_signal_analyze on a 100 -> 600 Hz glide (best of 3 runs)\n");
    int rc = run(20000.0, 10.0, 3);
    rc |= run(4000.0, 10.0, 3);
    rc |= run(3704.0, 0.27, 3); /* the seed paper's 1000 frames */
    return rc;
}
