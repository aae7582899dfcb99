/* Forward-model speed: RK4 steps per second and model seconds per wall
 * second, asymmetric model (q_asym = 0.8) at the default rate (4000 Hz
 * output, 25 steps of 10 us per sample), through gls_simulate with all its
 * output columns. */
#include <stdio.h>
#include <time.h>

#include "glissando/simulate.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
    const gls_model_params p = gls_model_params_standard();
    const double durations[] = {1.0, 10.0, 100.0};
    printf("%-28s %10s %14s %14s\n", "case", "model s", "Msteps/s",
           "model s/wall s");
    for (int ramp = 0; ramp < 2; ramp++) {
        for (size_t i = 0; i < 3; i++) {
            gls_schedule *s = NULL;
            gls_diag d;
            gls_schedule_alloc_ramp(&s, durations[i], 1.2, ramp ? 2.4 : 1.2,
                                    10 * GLS_PA_PER_CMH2O,
                                    (ramp ? 16 : 10) * GLS_PA_PER_CMH2O, 0.8,
                                    GLS_RAMP_LINEAR, &d);
            gls_simulate_options o = gls_simulate_default_options();
            o.duration_s = durations[i];
            gls_simulate_output *out = NULL;
            gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
            gls_simulate_stats st;
            /* Twice into the same output, timing the second run: the first
             * touch of a fresh output's pages (38 MB for 100 s) costs this
             * virtual machine about a fifth of the run in page faults, which
             * is memory, not integration; an inversion reuses its buffers. */
            gls_status rc = gls_simulate(&p, s, &o, out, &st, &d);
            const double t0 = now_s();
            if (rc == GLS_OK)
                rc = gls_simulate(&p, s, &o, out, &st, &d);
            const double wall = now_s() - t0;
            if (rc != GLS_OK) {
                printf("failed: %s\n", d.message);
                return 1;
            }
            printf("%-28s %10.0f %14.2f %14.1f\n",
                   ramp ? "asym, Q/Ps ramp" : "asym, constant", durations[i],
                   (double)st.work.steps / wall / 1e6, durations[i] / wall);
            gls_simulate_output_free(out);
            gls_schedule_free(s);
        }
    }
    return 0;
}
