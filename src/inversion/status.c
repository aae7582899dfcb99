/* The fit's verdict, shared by every method (see invert_impl.h and
 * docs/inversion.md, "Converged"): the final model's misfits per frame
 * against the bars of gls_invert_options, the flags that say where, and
 * whether the run converged. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "inversion/invert_impl.h"

/* The bits this verdict sets (the method's own GLS_FRAME_UNFIT counts
 * against convergence as they do). */
#define MISFIT_BITS                                                          \
    (GLS_FRAME_F0_MISFIT | GLS_FRAME_ENV_MISFIT | GLS_FRAME_PHASE_MISFIT |   \
     GLS_FRAME_UNFIT)

/* What the status says first when the method's own test did not hold
 * (the verdict reads it back). */
#define UNSETTLED "own test did not hold"

gls_invert_verdict gls_invert_result_verdict(const gls_invert_result *r)
{
    if (!r || r->converged)
        return GLS_VERDICT_CONVERGED;
    return strstr(r->status, UNSETTLED) ? GLS_VERDICT_UNSETTLED : GLS_VERDICT_BEYOND_REACH;
}

const char *gls_invert_verdict_name(gls_invert_verdict v)
{
    static const char *const names[] = {"converged", "not settled", "beyond reach"};
    return (unsigned)v < sizeof names / sizeof names[0] ? names[v] : NULL;
}

void gls_invert_verdict_text(const gls_invert_result *r, const char *input,
                             const char *method, const char *more_passes, char *buf,
                             size_t cap)
{
    if (!buf || cap == 0)
        return;
    buf[0] = '\0';
    if (!r)
        return;
    /* The same count as the summary's frames_flagged. */
    size_t flagged = 0;
    for (size_t k = 0; k < r->nframes; k++)
        flagged += r->flags[k] != 0;
    const gls_invert_verdict v = gls_invert_result_verdict(r);
    const int cycle = r->limit_cycle != 1;
    /* The reach's text begins with the words themselves. */
    const char *reach = r->reach_text;
    if (strncmp(reach, "beyond the model's reach: ", 26) == 0)
        reach += 26;
    char more[96] = "";
    if (more_passes)
        snprintf(more, sizeof more, "; more passes may settle it (%s)", more_passes);
    if (v == GLS_VERDICT_UNSETTLED) {
        snprintf(buf, cap, "%s did not converge: %s; results written, %zu of %zu frames "
                 "flagged (flags column)%s%s%s%s%s%s", method, r->status, flagged,
                 r->nframes, more, r->reach || cycle ? "; beyond the model's reach: " : "",
                 r->reach ? reach : "", r->reach && cycle ? "; " : "",
                 cycle ? r->limit_text : "",
                 r->reach || cycle ? " (docs/inversion.md, \"The model's reach\")" : "");
        return;
    }
    if (v == GLS_VERDICT_CONVERGED && !r->reach && !cycle)
        return;
    const int has_status = v == GLS_VERDICT_BEYOND_REACH && r->status[0] &&
                           !(cycle && strcmp(r->status, r->limit_text) == 0);
    snprintf(buf, cap, "%s: beyond the model's reach: %s%s%s%s%s%s; results written, %zu "
             "of %zu frames flagged (flags column): Q and Ps%s are the model's nearest, "
             "not measures of these folds (docs/inversion.md, \"The model's reach\")",
             input, has_status ? r->status : "", has_status && (r->reach || cycle) ? "; " : "",
             r->reach ? reach : "", r->reach && cycle ? "; " : "", cycle ? r->limit_text : "",
             cycle ? " (the state may not hold)" : "", flagged, r->nframes,
             flagged == r->nframes || r->reach ? "" : " at those frames");
}

/* Appends to buf (capacity cap) "sep N frame(s) WHAT" if n > 0. */
static void add_count(char *buf, size_t cap, size_t n, const char *what)
{
    if (n == 0)
        return;
    const size_t len = strlen(buf);
    snprintf(buf + len, cap - len, "%s%zu frame%s %s", len ? "; " : "", n,
             n == 1 ? "" : "s", what);
}

void gls__invert_judge(gls_invert_work *w, gls_invert_result *res)
{
    const gls_invert_options *o = w->o;
    gls__invert_measure_lags(w);
    gls__invert_measure_amp_at_lag(w);
    /* The local measures (the scratch is free after the method's run). */
    double *f0_mod_loc = w->scratch, *env_mod_loc = w->scratch + w->nk;
    if (gls__invert_analyze_local(w, w->in->x_m, w->f0_loc, w->env_loc) != GLS_OK ||
        gls__invert_analyze_local(w, w->x_model, f0_mod_loc, env_mod_loc) != GLS_OK)
        for (size_t k = 0; k < w->nk; k++)
            w->env_loc[k] = NAN;
    /* Both sides: the right side's local envelopes too (a misfit of
     * either side is one; f0 into the left's scratch, not used). */
    double *env_r = w->scratch + 2 * w->nk, *env_mod_r = w->scratch + 3 * w->nk;
    for (size_t k = 0; k < w->nk; k++)
        env_r[k] = env_mod_r[k] = NAN;
    if (w->two_sided &&
        (gls__invert_analyze_local(w, w->in->x_right_m, f0_mod_loc, env_r) != GLS_OK ||
         gls__invert_analyze_local(w, w->x_model_r, f0_mod_loc, env_mod_r) != GLS_OK))
        for (size_t k = 0; k < w->nk; k++)
            env_r[k] = NAN;
    double sp = 0.0;
    size_t np = 0, n_f0 = 0, n_env = 0, n_ph = 0, n_unfit = 0;
    for (size_t k = 0; k < w->nk; k++) {
        res->phase_err_cycles[k] = NAN;
        if (!w->usable[k])
            continue;
        if (isfinite(w->lag_s[k])) {
            const double ph = w->lag_s[k] * gls__invert_knot_f0(w, k);
            res->phase_err_cycles[k] = ph;
            sp += ph * ph;
            np++;
            if (fabs(ph) > o->phase_bar_cycles) {
                w->flags[k] |= GLS_FRAME_PHASE_MISFIT;
                n_ph++;
            }
        }
        /* A frame whose model has no f0 or envelope there misses both. */
        const double df = (w->f0_mod[k] - w->f0_exp[k]) / w->f0_exp[k];
        const double de = (w->env_mod[k] - w->env_exp[k]) / w->env_exp[k];
        if (!(fabs(df) <= o->f0_bar)) {
            w->flags[k] |= GLS_FRAME_F0_MISFIT;
            n_f0++;
        }
        /* The envelope, twice: the analyzer's (the frame's window, as
         * env_rel_rms) and the local one, the mean peak of the cycles
         * around the knot, measured alike on model and recording
         * (gls_invert_analyzer_local), which sees what a 50 ms window
         * averages away. Each bar widens to three standard errors of the
         * knot's amplitude (the lag window's regression of recording on
         * model: the camera's noise and the waveform the model does not
         * share), so a coarse camera's noise is no misfit, but a model
         * too small or too large for the cycles it faces is. */
        const double se = isfinite(w->amp_se[k]) ? 3.0 * w->amp_se[k] : 0.0;
        const double bar_env = fmax(o->env_bar, se);
        const double dl = env_mod_loc[k] / w->env_loc[k] - 1.0;
        const double dr = env_mod_r[k] / env_r[k] - 1.0;
        if (!(fabs(de) <= bar_env) ||
            (isfinite(w->env_loc[k]) && !(fabs(dl) <= bar_env)) ||
            (isfinite(env_r[k]) && !(fabs(dr) <= bar_env))) {
            w->flags[k] |= GLS_FRAME_ENV_MISFIT;
            n_env++;
        }
        n_unfit += (w->flags[k] & GLS_FRAME_UNFIT) != 0;
    }
    res->phase_rms_cycles = np ? sqrt(sp / (double)np) : NAN;
    char *s = res->status;
    const size_t cap = sizeof res->status;
    s[0] = '\0';
    if (!res->converged)
        snprintf(s, cap, "the %s method's " UNSETTLED " within %u %s",
                 gls_invert_method_name(o->method), res->iterations,
                 gls_invert_method_iterations_name(o->method));
    char bars[96];
    snprintf(bars, sizeof bars, "beyond the f0 bar (%.3g)", o->f0_bar);
    add_count(s, cap, n_f0, bars);
    snprintf(bars, sizeof bars, "beyond the envelope bar (%.3g)", o->env_bar);
    add_count(s, cap, n_env, bars);
    snprintf(bars, sizeof bars, "beyond the phase bar (%.3g cycles)",
             o->phase_bar_cycles);
    add_count(s, cap, n_ph, bars);
    add_count(s, cap, n_unfit, "outside the method's own thresholds");
    size_t bad = 0;
    for (size_t k = 0; k < w->nk; k++)
        bad += w->usable[k] && (w->flags[k] & MISFIT_BITS);
    res->converged = res->converged && bad == 0;
}
