/* The inversion's driver gls_invert (see glissando/invert.h and
 * docs/inversion.md): checks, the closed-form start and the frame flags
 * shared by every method, the method's run, and the results. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "inversion/invert_impl.h"

/* Frames whose f0 differs from a neighbour by more than this ratio are
 * flagged as jumps (an octave jump is a ratio of 2; a glide of an octave
 * in 100 ms changes f0 by 3.5 % between 5 ms frames). */
#define JUMP_RATIO 1.25

double gls__invert_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Appends the time spans of frames with flag bit to note. */
static void note_spans(char *note, size_t cap, const gls_invert_input *in,
                       const unsigned *flags, unsigned bit, const char *what)
{
    size_t k = 0;
    int first = 1;
    while (k < in->nframes) {
        if (!(flags[k] & bit)) {
            k++;
            continue;
        }
        size_t e = k;
        while (e + 1 < in->nframes && (flags[e + 1] & bit))
            e++;
        const size_t len = strlen(note);
        if (len + 64 < cap)
            snprintf(note + len, cap - len, "%s%s %.3f-%.3f s", first ? (len ? "; " : "") : ",",
                     first ? what : "", in->t_s[k], in->t_s[e]);
        first = 0;
        k = e + 1;
    }
}

static gls_status check_input(const gls_invert_input *in,
                              const gls_invert_options *o, gls_diag *diag)
{
    const gls_status own = gls__invert_options_own(o, diag);
    if (own != GLS_OK)
        return own;
    if (!in || !o || !in->x_m || !in->t_s || !in->analyze || in->n < 8 ||
        in->nframes == 0 || !(in->fs_hz > 0.0) || !isfinite(in->fs_hz)) {
        gls_diag_set(diag, "inversion input is incomplete (need samples, "
                     "frames and an analyzer)");
        return GLS_EINVAL;
    }
    for (size_t k = 1; k < in->nframes; k++) {
        if (!(in->t_s[k] > in->t_s[k - 1])) {
            gls_diag_set(diag, "frame times must increase");
            return GLS_EINVAL;
        }
    }
    if (!o->method || !(o->q_min > 0.0) || !(o->q_max > o->q_min) ||
        !(o->f0_bar > 0.0) || !(o->env_bar > 0.0) || !(o->phase_bar_cycles > 0.0) ||
        (o->observable != GLS_OBSERVABLE_EDGE && o->observable != GLS_OBSERVABLE_GAP) ||
        !gls_invert_ps_resolution_name(o->ps_resolution) ||
        !o->method->options_ok(o)) {
        gls_diag_set(diag, "bad inversion options");
        return GLS_EINVAL;
    }
    if (in->x_right_m && o->method != gls_invert_method_fast) {
        gls_diag_set(diag, "the %s method fits one side only",
                     gls_invert_method_name(o->method));
        return GLS_EINVAL;
    }
    return GLS_OK;
}

/* The closed-form start from the similarity law at every voiced frame,
 * and the reach: frames outside it are flagged. */
static void closed_form_start(gls_invert_work *w)
{
    const gls_invert_options *o = w->o;
    for (size_t k = 0; k < w->nk; k++) {
        w->q[k] = 1.0;
        w->ps[k] = 8.0 * GLS_PA_PER_CMH2O;
        if (!isfinite(w->f0_exp[k]) || !(w->f0_exp[k] > 0.0) ||
            !isfinite(w->env_exp[k])) {
            w->flags[k] |= GLS_FRAME_UNVOICED;
            continue;
        }
        double q, ps;
        const gls_status rs =
            gls_similarity_invert(w->sim, w->f0_exp[k], w->env_exp[k], &q, &ps);
        if (rs != GLS_OK)
            w->flags[k] |= w->env_exp[k] < gls_similarity_peak_m(w->sim, 0.0)
                               ? GLS_FRAME_AMP_LOW
                               : GLS_FRAME_AMP_HIGH;
        if (q < o->q_min || q > o->q_max)
            w->flags[k] |= GLS_FRAME_Q_RANGE;
        w->q[k] = fmin(fmax(q, o->q_min), o->q_max);
        w->ps[k] = w->q[k] * (ps / q);
    }
}

/* Flags f0 jumps and decides which knots enter the fit. Either side of a
 * jump: an octave error flags itself and its two neighbours, a step (a
 * register break) the two frames around it; none of them is fitted, and
 * the note names the span. Returns the number of usable knots. */
static size_t flag_jumps(gls_invert_work *w)
{
    const size_t nk = w->nk;
    for (size_t k = 0; k < nk; k++) {
        if (w->flags[k] & GLS_FRAME_UNVOICED)
            continue;
        const double f = w->f0_exp[k];
        int jump = 0;
        if (k > 0 && !(w->flags[k - 1] & GLS_FRAME_UNVOICED)) {
            const double r = f / w->f0_exp[k - 1];
            jump |= r > JUMP_RATIO || r < 1.0 / JUMP_RATIO;
        }
        if (k + 1 < nk && !(w->flags[k + 1] & GLS_FRAME_UNVOICED)) {
            const double r = f / w->f0_exp[k + 1];
            jump |= r > JUMP_RATIO || r < 1.0 / JUMP_RATIO;
        }
        if (jump)
            w->flags[k] |= GLS_FRAME_JUMP;
    }
    size_t usable = 0;
    for (size_t k = 0; k < nk; k++) {
        w->usable[k] = !(w->flags[k] & (GLS_FRAME_UNVOICED | GLS_FRAME_JUMP |
                                        GLS_FRAME_AMP_LOW | GLS_FRAME_AMP_HIGH));
        usable += (size_t)w->usable[k];
    }
    return usable;
}

/* The analysis of the recording, the start, the flags, and the schedules
 * and integrators planned at the start's values. */
static gls_status prepare(gls_invert_work *w, gls_diag *diag)
{
    const gls_invert_input *in = w->in;
    gls_status st = in->analyze(in->analyze_user, in->x_m, in->n, in->fs_hz,
                                w->nk, in->t_s, w->f0_exp, w->env_exp);
    if (st != GLS_OK) {
        gls_diag_set(diag, "analysis of the recording failed");
        return st;
    }
    st = gls__rest_start(w);
    if (st != GLS_OK)
        return st;
    closed_form_start(w);
    if (flag_jumps(w) == 0 || gls__invert_find_silence(w) == 0) {
        gls_diag_set(diag, "no frame can be fitted: %s",
                     w->flags[0] & GLS_FRAME_UNVOICED
                         ? "no phonation found in the recording"
                         : "the amplitude is outside the model's reach");
        return GLS_ENODATA;
    }
    gls__invert_fill_unusable(w);
    return gls__invert_work_plan(w, diag);
}

/* The fitted parameters per frame: Q, Ps and q_asym where usable, NaN
 * elsewhere. */
static void frame_params(const gls_invert_work *w, gls_invert_result *res)
{
    for (size_t k = 0; k < w->nk; k++) {
        res->q[k] = w->usable[k] ? w->q[k] : NAN;
        res->ps_pa[k] = w->usable[k] ? w->ps[k] : NAN;
        res->q_asym[k] = w->usable[k] ? w->qa[k] : NAN;
    }
}

/* The per-frame results and their RMS errors; frames the method does not
 * count as fitted are flagged. */
static void fill_frames(gls_invert_work *w, gls_invert_result *res)
{
    const gls_invert_options *o = w->o;
    double sf = 0.0, se = 0.0;
    size_t nf = 0;
    frame_params(w, res);
    for (size_t k = 0; k < w->nk; k++) {
        res->f0_exp_hz[k] = w->f0_exp[k];
        res->env_exp_m[k] = w->env_exp[k];
        res->f0_model_hz[k] = w->f0_mod[k];
        res->env_model_m[k] = w->env_mod[k];
        if (w->usable[k] && isfinite(w->f0_mod[k]) && isfinite(w->env_mod[k])) {
            const double df = (w->f0_mod[k] - w->f0_exp[k]) / w->f0_exp[k];
            const double de = (w->env_mod[k] - w->env_exp[k]) / w->env_exp[k];
            sf += df * df;
            se += de * de;
            nf++;
            if (o->method->frame_fitted && !o->method->frame_fitted(o, df, de))
                w->flags[k] |= GLS_FRAME_UNFIT;
        } else if (w->usable[k]) {
            w->flags[k] |= GLS_FRAME_UNFIT;
        }
    }
    res->f0_rel_rms = nf ? sqrt(sf / (double)nf) : NAN;
    res->env_rel_rms = nf ? sqrt(se / (double)nf) : NAN;
}

/* Everything of the result but the method's own statistics. */
static void finish(gls_invert_work *w, gls_invert_result *res)
{
    const gls_invert_input *in = w->in;
    const size_t nk = w->nk;
    res->fs_hz = in->fs_hz;
    res->steps_per_sample = w->sps;
    memcpy(res->exp_m, in->x_m, in->n * sizeof(double));
    memcpy(res->fit_m, w->x_model, in->n * sizeof(double));
    memcpy(res->t_s, in->t_s, nk * sizeof(double));
    fill_frames(w, res);
    gls__invert_judge(w, res); /* after the method's flags: status.c */
    gls__invert_intervals(w, res);
    /* Sliding mean of Ps over the fitted frames (seed Fig. 5c): frames not
     * fitted are NaN in ps_pa, so the mean skips them. */
    if (gls_signal_sliding_mean(in->t_s, res->ps_pa, nk, w->o->ps_mean_window_s,
                                res->ps_mean_pa) != GLS_OK)
        for (size_t k = 0; k < nk; k++)
            res->ps_mean_pa[k] = NAN;
    for (size_t k = 0; k < nk; k++)
        if (!w->usable[k])
            res->ps_mean_pa[k] = NAN;
    memcpy(res->flags, w->flags, nk * sizeof(unsigned));
    if (gls_signal_correlation(res->exp_m, res->fit_m, in->n, &res->correlation) != GLS_OK)
        res->correlation = NAN;
    res->correlation_left = res->correlation_right = NAN;
    res->phase_lr_exp_deg = res->phase_lr_model_deg = NAN;
    if (w->two_sided) {
        memcpy(res->exp_right_m, in->x_right_m, in->n * sizeof(double));
        memcpy(res->fit_right_m, w->x_model_r, in->n * sizeof(double));
        res->correlation_left = res->correlation;
        res->correlation_right = gls__invert_correlation_right(w);
        res->correlation = 0.5 * (res->correlation_left + res->correlation_right);
        res->phase_lr_exp_deg = gls__invert_lr_phase_deg(w, in->x_m, in->x_right_m, in->n);
        res->phase_lr_model_deg =
            gls__invert_lr_phase_deg(w, w->x_model, w->x_model_r, w->n_model);
    }
    gls__rest_report(w, res);
    res->rest_opening_a02_m2 = w->mp.a02_m2;
    /* The intervals of the rest openings from the stationary fit that
     * estimated a02 (rest.c), a01's about where the passes took it. */
    const gls__rest *rr = &w->rest;
    const double shift = w->mp.a01_m2 - 0.5 * (rr->a01_lo_m2 + rr->a01_hi_m2);
    res->rest_a01_lo_m2 = rr->a01_lo_m2 + shift;
    res->rest_a01_hi_m2 = rr->a01_hi_m2 + shift;
    res->rest_a02_lo_m2 = rr->a02_lo_m2;
    res->rest_a02_hi_m2 = rr->a02_hi_m2;
    res->rest_a01_a02_corr = rr->a12_corr;
    if (!isfinite(res->rest_a01_lo_m2) && isfinite(rr->a01_sigma_m2) && isnan(w->o->rest_opening_m2)) {
        /* No stationary fit estimated it: the passes' own closure errors. */
        res->rest_a01_lo_m2 = w->mp.a01_m2 - 1.959964 * rr->a01_sigma_m2;
        res->rest_a01_hi_m2 = w->mp.a01_m2 + 1.959964 * rr->a01_sigma_m2;
    }
    res->fit_kind = GLS_FIT_KIND_TIME_DEPENDENT;
    res->cycles_per_frame = NAN;
    gls__invert_limit_check(w, res);
    res->simulations = w->simulations;
    res->rk4_steps = gls_rk4_get_stats(w->rk4).steps + gls_rk4_get_stats(w->warm_rk4).steps;
    static const struct {
        unsigned bit;
        const char *what;
    } notes[] = {
        {GLS_FRAME_UNVOICED, "no phonation"},
        {GLS_FRAME_AMP_LOW, "amplitude below the model's reach"},
        {GLS_FRAME_AMP_HIGH, "amplitude above the model's reach"},
        {GLS_FRAME_Q_RANGE, "f0 beyond the model's reach (Q clipped)"},
        {GLS_FRAME_JUMP, "f0 jump"},
        {GLS_FRAME_UNFIT, "not fitted to the thresholds"},
        {GLS_FRAME_F0_MISFIT, "f0 beyond the bar"},
        {GLS_FRAME_ENV_MISFIT, "envelope beyond the bar"},
        {GLS_FRAME_PHASE_MISFIT, "phase beyond the bar"},
    };
    for (size_t i = 0; i < sizeof notes / sizeof notes[0]; i++)
        note_spans(res->note, sizeof res->note, in, w->flags, notes[i].bit,
                   notes[i].what);
    if (!res->q_lo) {
        const size_t len = strlen(res->note);
        snprintf(res->note + len, sizeof res->note - len,
                 "%sno 95 %% intervals: the %s method does not compute them",
                 len ? "; " : "", gls_invert_method_name(w->o->method));
    }
}

/* The parameters alone (gls__invert_params): the frames' times, Q, Ps
 * and q_asym (frame_params), the flags and the simulations;
 * nothing of the model's reach or the rest shape's report. */
static void finish_params(gls_invert_work *w, gls_invert_result *res)
{
    res->fs_hz = w->in->fs_hz;
    memcpy(res->t_s, w->in->t_s, w->nk * sizeof(double));
    frame_params(w, res);
    memcpy(res->flags, w->flags, w->nk * sizeof(unsigned));
    res->simulations = w->simulations;
}

/* gls_invert; with params_only, the final model is not simulated again
 * and the result holds the parameters alone (gls__invert_params). */
static gls_status invert_run(const gls_invert_input *in, const gls_invert_options *o,
                             int params_only, gls_invert_result **out, gls_diag *diag)
{
    *out = NULL;
    const double t_start = gls__invert_now_s();
    gls_status st = check_input(in, o, diag);
    if (st != GLS_OK)
        return st;
    gls_invert_work w;
    gls_invert_result *res = gls__invert_result_alloc(in->nframes, in->n, in->x_right_m != NULL);
    st = res ? gls__invert_work_alloc(&w, in, o) : GLS_ENOMEM;
    /* The rest opening is searched by the fast method (given, it stays). */
    if (st == GLS_OK)
        st = gls__rest_alloc(&w, o->method == gls_invert_method_fast);
    if (st == GLS_OK)
        st = prepare(&w, diag);
    if (st == GLS_OK)
        st = o->method->run(&w, res, diag);
    /* The final model: simulate the parameters reported. */
    if (st == GLS_OK && !params_only)
        st = gls__invert_simulate(&w, diag);
    if (st == GLS_OK && !params_only)
        st = gls__invert_analyze_model(&w);
    if (st == GLS_OK && !params_only)
        finish(&w, res);
    if (st == GLS_OK && params_only)
        finish_params(&w, res);
    if (res) {
        gls__rest_free(&w);
        gls__invert_work_free(&w);
    }
    if (st != GLS_OK) {
        gls_invert_result_free(res);
        return st;
    }
    res->elapsed_s = gls__invert_now_s() - t_start;
    *out = res;
    return GLS_OK;
}

gls_status gls_invert(const gls_invert_input *in, const gls_invert_options *o,
                      gls_invert_result **out, gls_diag *diag)
{
    return invert_run(in, o, 0, out, diag);
}

gls_status gls__invert_params(const gls_invert_input *in, const gls_invert_options *o,
                              gls_invert_result **out, gls_diag *diag)
{
    return invert_run(in, o, 1, out, diag);
}
