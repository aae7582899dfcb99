/* Signal analysis (see glissando/signal.h): the driver that runs the
 * stages in order. workspace.c holds the options and the workspace,
 * f0.c tracks the f0 contour, envelope.c measures the envelope on it,
 * cycles.c finds the glottal cycles and metrics.c holds the comparisons;
 * analysis_impl.h is what they share. The methods and their reasons are
 * in docs/analysis.md. */
#include "analysis_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- the driver ------------------------------------------------------ */

gls_status gls_signal_analyze(gls_signal_workspace *w, const double *x,
                              size_t n, gls_signal_track *track,
                              gls_signal_cycles *cycles, gls_diag *diag)
{
    if (!w || !x || !track)
        return GLS_EINVAL;
    track->n = 0;
    if (cycles)
        cycles->n = 0;
    const gls_status st =
        gls_analysis_check_input(w, x, n, track, cycles, diag);
    if (st != GLS_OK)
        return st;
    const size_t K = gls_signal_frames(w, n);
    const gls_signal_options *p = &w->p;
    /* Progress: stage 1 is most of the work. */
    const size_t every = 64;

    for (size_t k = 0; k < K; k++) {
        gls_analysis_f0_frame(w, x, k);
        if (p->progress && k % every == 0)
            p->progress(p->progress_user, 0.8 * (double)k / (double)K);
    }
    gls_analysis_f0_voicing(w, x, n, K);
    /* Continuity and refinement, run by run. */
    const double *y = gls_analysis_cycle_signal(w, x, n);
    for (size_t a = 0; a < K;) {
        if (!w->fr_voiced[a]) {
            a++;
            continue;
        }
        size_t b = a;
        while (b + 1 < K && w->fr_voiced[b + 1])
            b++;
        gls_analysis_f0_viterbi(w, a, b);
        gls_analysis_f0_refine(w, x, n, a, b);
        gls_analysis_env_fold(w, y, n, a, b);
        a = b + 1;
    }
    if (p->progress)
        p->progress(p->progress_user, 0.9);

    /* Cycles and the envelope. */
    gls_analysis_find_cycles(w, y, n);
    gls_analysis_cycles_mark_voiced(w, K);
    size_t cursor = 0;
    for (size_t k = 0; k < K; k++) {
        const double t = gls_signal_frame_time(w, k);
        track->t_s[k] = t;
        track->voiced[k] = w->fr_voiced[k];
        track->rms[k] = w->fr_rms[k];
        track->strength[k] = w->fr_str[k];
        track->f0_hz[k] = w->fr_voiced[k] ? w->fr_f[k] : NAN;
        double env = NAN;
        if (w->fr_voiced[k]) {
            env = w->fr_env[k];
            if (!isfinite(env))
                env = gls_analysis_env_from_cycles(w, t, &cursor);
        }
        track->env[k] = env;
    }
    track->n = K;
    if (cycles) {
        memcpy(cycles->c, w->cyc, w->ncyc * sizeof *w->cyc);
        cycles->n = w->ncyc;
    }
    if (p->progress)
        p->progress(p->progress_user, 1.0);
    return GLS_OK;
}
