/* Inverting a trajectory as read (see glissando/invert_traj.h): the side,
 * the analyzer, gls_invert. */
#include "glissando/columns.h"
#include "glissando/invert_traj.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/camera.h"
#include "glissando/model.h"
#include "inversion/invert_impl.h"

static const char *const side_names[] = {"left", "right", "mean", "both"};

const char *gls_invert_side_name(gls_invert_side side)
{
    return side >= GLS_INVERT_SIDE_LEFT && side <= GLS_INVERT_SIDE_BOTH
               ? side_names[side]
               : NULL;
}

gls_status gls_invert_side_parse(const char *name, gls_invert_side *side)
{
    for (int i = GLS_INVERT_SIDE_LEFT; name && i <= GLS_INVERT_SIDE_BOTH; i++) {
        if (strcmp(name, side_names[i]) == 0) {
            *side = (gls_invert_side)i;
            return GLS_OK;
        }
    }
    return GLS_EINVAL;
}

/* The side to fit: side itself, or for AUTO both when there are both and
 * the method fits both, else the one there is (left first). */
static gls_invert_side choose_side(const gls_traj *t, gls_invert_side side,
                                   const gls_invert_method_type *m)
{
    const int left = t->side_m[GLS_SIDE_LEFT] != NULL;
    const int right = t->side_m[GLS_SIDE_RIGHT] != NULL;
    if (side != GLS_INVERT_SIDE_AUTO)
        return side;
    if (left && right)
        return m == gls_invert_method_fast ? GLS_INVERT_SIDE_BOTH
                                           : GLS_INVERT_SIDE_LEFT;
    return left ? GLS_INVERT_SIDE_LEFT : GLS_INVERT_SIDE_RIGHT;
}

/* The signal fitted (m), freshly allocated: a side, or the mean of both;
 * for BOTH the left side (the right goes in as x_right_m). NULL with diag
 * set when t lacks it or memory runs out (*st says which). */
static double *side_signal(const gls_traj *t, gls_invert_side side,
                           gls_status *st, gls_diag *diag)
{
    const double *left = t->side_m[GLS_SIDE_LEFT];
    const double *right = t->side_m[GLS_SIDE_RIGHT];
    if ((side == GLS_INVERT_SIDE_LEFT && !left) ||
        (side == GLS_INVERT_SIDE_RIGHT && !right) ||
        ((side == GLS_INVERT_SIDE_MEAN || side == GLS_INVERT_SIDE_BOTH) &&
         (!left || !right)) ||
        side < GLS_INVERT_SIDE_LEFT || side > GLS_INVERT_SIDE_BOTH) {
        gls_diag_set(diag, "no %s trajectory to fit",
                     side == GLS_INVERT_SIDE_LEFT || side == GLS_INVERT_SIDE_RIGHT
                         ? side_names[side]
                         : "left and right");
        *st = GLS_EINVAL;
        return NULL;
    }
    double *x = t->n > 0 ? malloc(t->n * sizeof *x) : NULL;
    if (!x) {
        gls_diag_set(diag, "out of memory");
        *st = GLS_ENOMEM;
        return NULL;
    }
    for (size_t k = 0; k < t->n; k++)
        x[k] = side == GLS_INVERT_SIDE_MEAN ? 0.5 * (left[k] + right[k])
               : side == GLS_INVERT_SIDE_RIGHT ? right[k]
                                               : left[k];
    return x;
}

/* The larger of the sides' open-quotient misses |model - recording| of r
 * (0 where not measured). */
#define OQ_WORSE 0.02
#define R_SAME 0.01
static double oq_miss(const gls_invert_result *r)
{
    double m = 0.0;
    for (int a = 0; a < (r->two_sided ? 2 : 1); a++) {
        const double d = fabs(r->open_quotient_model[a] - r->open_quotient_exp[a]);
        if (isfinite(d))
            m = fmax(m, d);
    }
    return m;
}

/* The share of the recording's variance that its camera's noise alone
 * leaves unexplained by any model, sigma^2 / var(x) (the noise as the rest
 * opening's search estimates it), the sides' mean: the floor of 1 - r^2. */
static double noise_floor(const gls_invert_input *in)
{
    double *scratch = malloc(in->n * sizeof *scratch);
    if (!scratch)
        return 0.0;
    const double *side[2] = {in->x_m, in->x_right_m};
    double sum = 0.0;
    int m = 0;
    for (int a = 0; a < 2; a++) {
        if (!side[a] || in->n < 8)
            continue;
        double mean = 0.0, var = 0.0;
        for (size_t j = 0; j < in->n; j++)
            mean += side[a][j];
        mean /= (double)in->n;
        for (size_t j = 0; j < in->n; j++)
            var += (side[a][j] - mean) * (side[a][j] - mean);
        var /= (double)in->n;
        const double sigma = gls__camera_noise(side[a], in->n, scratch);
        if (var > 0.0 && isfinite(sigma)) {
            sum += fmin(1.0, sigma * sigma / var);
            m++;
        }
    }
    free(scratch);
    return m ? sum / m : 0.0;
}

/* Where a02 is fitted beside a01 (the gap), the time-dependent fit: first
 * with a02 = a01 (the symmetric rest shape); where that moved the rest
 * opening from the standard, again with a02 apart (from the stationary
 * fits of a few cycles, held), kept where it leaves at most APART_GAIN of
 * the tied fit's unexplained variance, or of what the tied fit leaves
 * unexplained beyond the camera's noise (one parameter more must earn its
 * place, and a02 is weakly identified; but no rest shape explains the
 * noise, and on a noisy camera a true a02 != a01 reduces 1 - r^2 by a
 * few per cent only), and where it misses the recording's open quotients
 * by at most OQ_WORSE more than the first (the closed phase is what the
 * rest openings rest on). */
#define APART_GAIN 0.9
static gls_status invert_rest_shape(const gls_invert_input *in, const gls_invert_options *o,
                                    gls_invert_result **out, gls_diag *diag)
{
    const int apart = o->observable == GLS_OBSERVABLE_GAP && !o->rest_a02_tied &&
                      isnan(o->rest_opening_m2) && isnan(o->rest_opening_a02_m2);
    if (!apart)
        return gls_invert(in, o, out, diag);
    gls_invert_options ot = *o;
    ot.rest_a02_tied = 1;
    gls_status st = gls_invert(in, &ot, out, diag);
    if (st != GLS_OK || (*out)->rest_opening_m2 == gls_model_params_standard().a01_m2)
        return st;
    gls_invert_result *ra = NULL;
    gls_diag da;
    gls_diag_clear(&da);
    if (gls_invert(in, o, &ra, &da) != GLS_OK) {
        return GLS_OK;
    }
    const double floor = noise_floor(in);
    const double ut = 1.0 - (*out)->correlation * (*out)->correlation;
    const double ua = 1.0 - ra->correlation * ra->correlation;
    const int better = ua < APART_GAIN * ut ||
                       (ua < ut && ut > floor && ua - floor < APART_GAIN * (ut - floor));
    if (better && !(oq_miss(ra) > oq_miss(*out) + OQ_WORSE)) {
        /* The openings' intervals also reach over the tied fit's: the
         * two hypotheses differ by that much (half-widths in quadrature). */
        const double t01 = (*out)->rest_opening_m2, d1 = ra->rest_opening_m2 - t01,
                     d2 = ra->rest_opening_a02_m2 - t01;
        if (isfinite(ra->rest_a01_lo_m2)) {
            const double h1 = 0.5 * (ra->rest_a01_hi_m2 - ra->rest_a01_lo_m2);
            const double h2 = 0.5 * (ra->rest_a02_hi_m2 - ra->rest_a02_lo_m2);
            const double w1 = sqrt(h1 * h1 + d1 * d1), w2 = sqrt(h2 * h2 + d2 * d2);
            ra->rest_a01_lo_m2 = ra->rest_opening_m2 - w1;
            ra->rest_a01_hi_m2 = ra->rest_opening_m2 + w1;
            ra->rest_a02_lo_m2 = ra->rest_opening_a02_m2 - w2;
            ra->rest_a02_hi_m2 = ra->rest_opening_a02_m2 + w2;
        }
        ra->simulations += (*out)->simulations;
        gls_invert_result_free(*out);
        *out = ra;
    } else {
        /* Tied kept: a01's interval is the apart fit's width about the
         * tied value, a02's reaches from it over the apart fit's a02 (both
         * hypotheses the data could not tell apart). */
        gls_invert_result *rt = *out;
        if (isfinite(ra->rest_a02_lo_m2) && isfinite(ra->rest_a01_lo_m2)) {
            const double h = 0.5 * (ra->rest_a01_hi_m2 - ra->rest_a01_lo_m2);
            rt->rest_a01_lo_m2 = rt->rest_opening_m2 - h;
            rt->rest_a01_hi_m2 = rt->rest_opening_m2 + h;
            rt->rest_a02_lo_m2 = fmin(ra->rest_a02_lo_m2, rt->rest_a01_lo_m2);
            rt->rest_a02_hi_m2 = fmax(ra->rest_a02_hi_m2, rt->rest_a01_hi_m2);
            rt->rest_a01_a02_corr = ra->rest_a01_a02_corr;
        }
        rt->simulations += ra->simulations;
        gls_invert_result_free(ra);
    }
    return GLS_OK;
}

/* The stationary fit of in into *out, with the reason why into its text;
 * a recording without a whole cycle is refused with their count. */
static gls_status fit_stationary(const gls_invert_input *in, const gls_invert_options *o,
                                 size_t cycles, int vibrates, const char *why, gls_invert_result **out,
                                 gls_invert_stage *stage, gls_diag *diag)
{
    if (stage)
        *stage = GLS_INVERT_STAGE_FIT;
    if (cycles < 1) {
        if (!vibrates)
            gls_diag_set(diag, "no phonation found: the trajectory does not move beyond "
                         "its camera's noise in %.3g ms", 1e3 * (double)in->n / in->fs_hz);
        else
            gls_diag_set(diag, "the recording holds %zu whole cycles in %.3g ms: at "
                         "least one is needed (a cycle: from one opening to the next)",
                         cycles, 1e3 * (double)in->n / in->fs_hz);
        return GLS_ENODATA;
    }
    const gls_status st = gls_invert_stationary(in, o, out, diag);
    if (st == GLS_OK) {
        snprintf((*out)->fit_kind_text, sizeof (*out)->fit_kind_text, "%s", why);
        if (stage)
            *stage = GLS_INVERT_STAGE_NONE;
    }
    return st;
}

/* The spread of the recording's f0 over the fitted frames of r
 * ((max - min) / median); INFINITY without two. */
static double f0_spread(const gls_invert_result *r)
{
    double lo = INFINITY, hi = -INFINITY;
    size_t m = 0;
    for (size_t k = 0; k < r->nframes; k++) {
        if (!isfinite(r->q[k]) || !isfinite(r->f0_exp_hz[k]))
            continue;
        lo = fmin(lo, r->f0_exp_hz[k]);
        hi = fmax(hi, r->f0_exp_hz[k]);
        m++;
    }
    return m >= 2 ? (hi - lo) / (0.5 * (hi + lo)) : INFINITY;
}


/* A time-dependent fit never ends worse than the stationary fit of the
 * same recording: where the recording's f0 is steady (within
 * STEADY_F0_SPREAD, so that constant parameters could match it) or the
 * clip short, the stationary fit too, and the better correlation is
 * kept. */
#define STEADY_F0_SPREAD 0.04
/* A clip of this few cycles is always fitted both ways (it is cheap). */
#define FEW_CYCLES 16
static gls_status keep_better(const gls_invert_input *in, const gls_invert_options *o,
                              gls_invert_result **td)
{
    if (!(f0_spread(*td) < STEADY_F0_SPREAD) && (*td)->whole_cycles > FEW_CYCLES)
        return GLS_OK;
    gls_invert_result *sr = NULL;
    gls_diag sd;
    gls_diag_clear(&sd);
    if (gls_invert_stationary(in, o, &sr, &sd) != GLS_OK)
        return GLS_OK;
    const double rt = (*td)->correlation, rs = sr->correlation;
    const unsigned beyond = GLS_FRAME_Q_RANGE | GLS_FRAME_AMP_HIGH | GLS_FRAME_AMP_LOW;
    /* Better: the higher correlation, unless it misses the recording's
     * open quotients by OQ_WORSE more while the other's correlation is
     * within R_SAME (the closed phase is what the rest openings rest on). */
    const double ot = oq_miss(*td), os = oq_miss(sr);
    const int stationary_better = (rs > rt && !(ot < os - OQ_WORSE && rs - rt < R_SAME)) ||
                                  (os < ot - OQ_WORSE && rt - rs < R_SAME);
    if (stationary_better && !(sr->flags[0] & beyond) && sr->limit_cycle == 1) {
        snprintf(sr->fit_kind_text, sizeof sr->fit_kind_text,
                 "stationary: it matches the recording better than the time-dependent "
                 "fit (r %.3f against %.3f, open quotients off by %.3f against %.3f)",
                 rs, rt, os, ot);
        sr->whole_cycles = (*td)->whole_cycles;
        sr->cycles_per_frame = (*td)->cycles_per_frame;
        sr->simulations += (*td)->simulations;
        gls_invert_result_free(*td);
        *td = sr;
    } else {
        const size_t len = strlen((*td)->fit_kind_text);
        snprintf((*td)->fit_kind_text + len, sizeof (*td)->fit_kind_text - len,
                 "; better than the stationary fit (r %.3f against %.3f, open quotients "
                 "off by %.3f against %.3f)", rt, rs, ot, os);
        (*td)->simulations += sr->simulations;
        gls_invert_result_free(sr);
    }
    return GLS_OK;
}

/* The fit itself (the model's own scale): gls_invert_signal without the
 * rest-shape refits and the scale. */
static gls_status fit_signal(double fs_hz, size_t n, const double *left,
                             const double *right, const gls_invert_options *o,
                             const gls_signal_options *analysis, int params_only,
                             gls_invert_result **out, gls_invert_stage *stage,
                             gls_diag *diag)
{
    if (out)
        *out = NULL;
    if (!out || !left || n == 0 || !(fs_hz > 0.0)) {
        gls_diag_set(diag, "no signal to fit (%zu samples at %g Hz)", n, fs_hz);
        if (stage)
            *stage = GLS_INVERT_STAGE_INPUT;
        return GLS_EINVAL;
    }
    const gls_invert_options opt = o ? *o : gls_invert_default_options();
    gls_signal_options sp = analysis ? *analysis : gls_signal_default_options();
    const gls_invert_method_type *m =
        opt.method ? opt.method : gls_invert_method_fast;
    if (sp.hop_s == 0.0) { /* the method's frames (glissando/invert.h) */
        sp.hop_s = gls_signal_default_options().hop_s;
        sp.hop_s = gls_invert_method_hop_s(m, &sp);
    }
    const gls_invert_input whole = {n, fs_hz, left, 0, NULL, NULL, NULL, NULL, right};
    size_t cycles = 0;
    double f0_cycles = NAN;
    int vibrates = gls_invert_count_cycles(left, n, fs_hz, &cycles, &f0_cycles);
    if (right) {
        /* The side with more whole cycles (a clip may open one fold a
         * cycle before the other). */
        size_t cr = 0;
        double fr = NAN;
        vibrates |= gls_invert_count_cycles(right, n, fs_hz, &cr, &fr);
        if (cr > cycles) {
            cycles = cr;
            f0_cycles = fr;
        }
    }
    if (opt.fit_kind == GLS_FIT_KIND_STATIONARY)
        return fit_stationary(&whole, &opt, cycles, vibrates, "stationary: asked for", out, stage,
                              diag);
    gls_invert_analyzer *analyzer = NULL;
    gls_invert_stage at = GLS_INVERT_STAGE_ANALYSIS;
    gls_diag ad;
    gls_diag_clear(&ad);
    gls_status st = gls_invert_analyzer_alloc(&analyzer, fs_hz, n, &sp, &ad);
    double per_frame = NAN;
    if (st == GLS_OK)
        per_frame = f0_cycles * gls_invert_analyzer_window_s(analyzer);
    const int automatic = opt.fit_kind == GLS_FIT_KIND_AUTO;
    if (automatic && (st == GLS_ENODATA || (st == GLS_OK && !(per_frame >= GLS_FIT_STATIONARY_CYCLES)))) {
        /* Too short to resolve a change: constant parameters. */
        char why[160];
        if (st == GLS_OK)
            snprintf(why, sizeof why, "stationary: %.1f whole cycles per analysis frame "
                     "(fewer than %.0f cannot resolve a change)", per_frame,
                     GLS_FIT_STATIONARY_CYCLES);
        else
            snprintf(why, sizeof why, "stationary: the recording is shorter than an "
                     "analysis window");
        gls_invert_analyzer_free(analyzer);
        return fit_stationary(&whole, &opt, cycles, vibrates, why, out, stage, diag);
    }
    if (st != GLS_OK && diag)
        *diag = ad;
    if (st == GLS_OK) {
        at = GLS_INVERT_STAGE_FIT;
        size_t nk = 0;
        const double *knots = gls_invert_analyzer_knots(analyzer, &nk);
        const gls_invert_input in = {n, fs_hz, left, nk, knots,
                                     gls_invert_analyzer_run, analyzer,
                                     gls_invert_analyzer_local, right};
        /* Parameters alone (the noise refits: rest shape held, so one
         * fit), or the fit with its rest shape. */
        st = params_only ? gls__invert_params(&in, &opt, out, diag)
                         : invert_rest_shape(&in, &opt, out, diag);
    }
    gls_invert_analyzer_free(analyzer);
    if (st == GLS_ENODATA && automatic && cycles >= 1 && diag &&
        strstr(diag->message, "no phonation")) {
        /* The analysis found no voiced frame, the cycles' count a whole
         * cycle (a clip of one or two cycles): the stationary fit. */
        gls_diag keep = *diag;
        const gls_status ss = fit_stationary(&whole, &opt, cycles, vibrates,
                                             "stationary: no analysis frame could be "
                                             "fitted time-dependently", out, stage, diag);
        if (ss == GLS_OK)
            return ss;
        *diag = keep;
    }
    if (st == GLS_OK) {
        (*out)->whole_cycles = cycles;
        (*out)->cycles_per_frame = per_frame;
        snprintf((*out)->fit_kind_text, sizeof (*out)->fit_kind_text,
                 "time-dependent: %.1f whole cycles per analysis frame", per_frame);
        if (automatic)
            st = keep_better(&whole, &opt, out);
    }
    if (stage)
        *stage = st == GLS_OK ? GLS_INVERT_STAGE_NONE : at;
    return st;
}

/* The sigma of a fitted rest opening from its 95 % interval (NaN
 * without one). */
static double rest_sigma(double lo, double hi)
{
    return isfinite(lo) && isfinite(hi) && hi > lo ? (hi - lo) / (2.0 * 1.959964) : NAN;
}

/* The number of independent samples in res's residual (recording minus
 * fit, the left or only side): n over the residual's integrated
 * autocorrelation time (1 + 2 sum of the autocorrelation up to its first
 * zero), so that a systematic misfit counts as few looks. */
#define MAX_LAG 2000
static double residual_samples(const gls_invert_result *res)
{
    const size_t n = res->n;
    if (n < 16)
        return 1.0;
    double mean = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += res->exp_m[i] - res->fit_m[i];
    mean /= (double)n;
    double c0 = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double e = res->exp_m[i] - res->fit_m[i] - mean;
        c0 += e * e;
    }
    if (!(c0 > 0.0))
        return 1.0;
    /* The lags end at the first non-positive autocorrelation, and at most
     * at MAX_LAG (a residual correlated for longer than half a second of
     * a 4 kHz camera counts as that): no O(n^2) on a long recording. */
    double tau = 1.0;
    const size_t lags = n / 4 < MAX_LAG ? n / 4 : MAX_LAG;
    for (size_t j = 1; j < lags; j++) {
        double c = 0.0;
        for (size_t i = j; i < n; i++)
            c += (res->exp_m[i] - res->fit_m[i] - mean) * (res->exp_m[i - j] - res->fit_m[i - j] - mean);
        const double rho = c / c0;
        if (!(rho > 0.0))
            break;
        tau += 2.0 * rho;
    }
    return (double)n / tau;
}

/* One sigma of the rest openings along the main axis of their estimates'
 * covariance into *d1, *d2 (m^2; a02 moves with a01 where it is tied).
 * Returns 0 without a01's interval. */
static int rest_axis(const gls_invert_result *res, double *d1, double *d2)
{
    const double s1 = rest_sigma(res->rest_a01_lo_m2, res->rest_a01_hi_m2);
    const double s2 = rest_sigma(res->rest_a02_lo_m2, res->rest_a02_hi_m2);
    const int tied = !isfinite(s2) && res->rest_opening_a02_m2 == res->rest_opening_m2;
    if (!isfinite(s1))
        return 0;
    *d1 = s1;
    *d2 = tied ? s1 : 0.0;
    if (!isfinite(s2))
        return 1;
    /* The main axis of [[s1^2, r s1 s2], [r s1 s2, s2^2]]. */
    const double r = isfinite(res->rest_a01_a02_corr) ? res->rest_a01_a02_corr : 0.0;
    const double a = s1 * s1, c = s2 * s2, b = r * s1 * s2;
    const double lam = 0.5 * (a + c) + sqrt(0.25 * (a - c) * (a - c) + b * b);
    double v1 = b, v2 = lam - a;
    if (fabs(b) < 1e-30 * (a + c)) {
        v1 = a >= c ? 1.0 : 0.0;
        v2 = a >= c ? 0.0 : 1.0;
    }
    const double nv = hypot(v1, v2);
    *d1 = sqrt(lam) * v1 / nv;
    *d2 = sqrt(lam) * v2 / nv;
    return 1;
}

/* The whole inversion's progress over its fits: the fit and each refit
 * one part of `parts` (the caller's progress callback, fraction of the
 * whole). */
typedef struct {
    void (*report)(void *user, double fraction);
    void *user;
    double base; /* the fraction before the first part */
    double unit; /* a part's share */
    double done; /* parts finished since base */
} progress_parts;

static void part_progress(void *user, double f)
{
    const progress_parts *pp = user;
    const double g = isfinite(f) ? fmin(fmax(f, 0.0), 1.0) : 0.0;
    pp->report(pp->user, fmin(1.0, pp->base + (pp->done + g) * pp->unit));
}

/* Options o with their progress reported as the next part of pp (none
 * where pp has no callback). */
static void progress_part_of(gls_invert_options *o, progress_parts *pp)
{
    o->progress = pp && pp->report ? part_progress : NULL;
    o->progress_user = pp && pp->report ? pp : NULL;
}

/* Whether the rest shape's refits run for fit res under o: the openings
 * fitted (not given, not kept at the standard by rest.c's gate) and the
 * ensemble asked for. */
static int rest_refits_run(const gls_invert_result *res, const gls_invert_options *o)
{
    return res->rest_fitted && isnan(o->rest_opening_m2) && o->ps_scale.rest_ensemble;
}

/* Whether the noise refits run for fit res under o: asked for, and a
 * time-dependent fit with intervals (stationary fits keep their grid's;
 * the paper method has none). */
static int noise_refits_run(const gls_invert_result *res, const gls_invert_options *o)
{
    return o->ps_scale.noise_refits > 0 && res->fit_kind == GLS_FIT_KIND_TIME_DEPENDENT &&
           res->q_lo != NULL;
}

/* The rest shape's spread of res (fitted from left, right): two refits
 * with the openings one sigma either way along the main axis of their
 * estimates' covariance, held, the same fit kind. Leaves the spread NaN
 * where the openings were given or a refit fails. */
static void rest_spread(double fs_hz, size_t n, const double *left, const double *right,
                        const gls_invert_options *o, const gls_signal_options *analysis,
                        gls_invert_result *res, gls__invert_rest_spread *sp,
                        progress_parts *pp)
{
    const size_t nk = res->nframes;
    for (size_t k = 0; k < nk; k++)
        sp->ln_ps_sd[k] = sp->ln_ps_rel_sd[k] = sp->ln_q_sd[k] = NAN;
    /* Given, or kept at the standard because the recording's closure
     * matches it (rest.c, the gate): the rest shape is taken as known. */
    if (!rest_refits_run(res, o))
        return;
    double d1, d2;
    if (!rest_axis(res, &d1, &d2))
        return;
    gls_invert_options oo = *o;
    oo.fit_kind = res->fit_kind;
    progress_part_of(&oo, pp);
    gls_invert_result *r[2] = {NULL, NULL};
    for (int j = 0; j < 2; j++, pp->done += 1.0) {
        const double sg = j ? -1.0 : 1.0;
        oo.rest_opening_m2 = res->rest_opening_m2 + sg * d1;
        oo.rest_opening_a02_m2 = res->rest_opening_a02_m2 + sg * d2;
        gls_diag dd;
        gls_diag_clear(&dd);
        if (fit_signal(fs_hz, n, left, right, &oo, analysis, 0, &r[j], NULL, &dd) != GLS_OK ||
            r[j]->nframes != nk) {
            gls_invert_result_free(r[0]);
            gls_invert_result_free(r[1]);
            return;
        }
        res->simulations += r[j]->simulations;
    }
    /* The profile: the refits leave more of the recording unexplained;
     * one sigma along the axis should cost about one in chi-square. Where
     * it costs more (the recording tells the openings better than the
     * closure alone), the spread shrinks to what a chi-square of one
     * allows. */
    double shrink = 1.0;
    {
        const double u0 = 1.0 - res->correlation * res->correlation;
        const double du = 0.5 * ((1.0 - r[0]->correlation * r[0]->correlation) +
                                 (1.0 - r[1]->correlation * r[1]->correlation)) - u0;
        const double chi2 = residual_samples(res) * du / fmax(u0, 1e-12);
        if (isfinite(chi2) && chi2 > 1.0)
            shrink = 1.0 / sqrt(chi2);
    }
    double mean[2] = {0.0, 0.0};
    size_t cnt[2] = {0, 0};
    for (int j = 0; j < 2; j++)
        for (size_t k = 0; k < nk; k++)
            if (isfinite(r[j]->ps_pa[k]) && isfinite(res->ps_pa[k])) {
                mean[j] += r[j]->ps_pa[k];
                cnt[j]++;
            }
    for (size_t k = 0; k < nk; k++) {
        const double p1 = r[0]->ps_pa[k], p2 = r[1]->ps_pa[k];
        if (!(p1 > 0.0 && p2 > 0.0 && isfinite(res->ps_pa[k])))
            continue;
        sp->ln_ps_sd[k] = shrink * 0.5 * fabs(log(p1 / p2));
        if (cnt[0] && cnt[1])
            sp->ln_ps_rel_sd[k] = shrink * 0.5 * fabs(log((p1 / mean[0] * (double)cnt[0]) /
                                                 (p2 / mean[1] * (double)cnt[1])));
        if (r[0]->q[k] > 0.0 && r[1]->q[k] > 0.0)
            sp->ln_q_sd[k] = shrink * 0.5 * fabs(log(r[0]->q[k] / r[1]->q[k]));
    }
    gls_invert_result_free(r[0]);
    gls_invert_result_free(r[1]);
}

/* The camera noise of a recording x against its fit y (n samples): the
 * residual's first differences, where either is open, over sqrt(2) (a
 * smooth miss of the model's waveform changes little from sample to
 * sample, the noise fully). NaN with too few samples. */
static double residual_noise(const double *x, const double *y, size_t n)
{
    double s = 0.0;
    size_t m = 0;
    for (size_t i = 1; i < n; i++) {
        if (!(x[i] > 0.0 || y[i] > 0.0 || x[i - 1] > 0.0 || y[i - 1] > 0.0))
            continue;
        const double d = (x[i] - y[i]) - (x[i - 1] - y[i - 1]);
        if (isfinite(d)) {
            s += d * d;
            m++;
        }
    }
    return m >= 16 ? sqrt(0.5 * s / (double)m) : NAN;
}

/* What the method makes of the recording's noise, into sp's noise
 * arrays: o->ps_scale.noise_refits fits (time-dependent, the rest shape
 * held at the fit's) to the fit's own model, res->fit_m (and its right
 * side), with Gaussian noise of the recording's level (residual_noise),
 * as the camera gives it (clipped at the midline); per frame the root
 * mean square of their ln Ps and ln ps_rel about the fit's. The
 * model the fit found is the truth of these recordings, so their spread
 * holds the method's own errors at that truth (its bias over a glide and
 * its smoothing of the noise) where the analytic variances hold the
 * noise alone. Seeds 1, 2, ...: the same recording gives the same
 * intervals. Leaves NaN for stationary fits (their intervals are their
 * grid's), the paper method (no intervals) and where a refit fails. */
static void noise_spread(double fs_hz, size_t n, const gls_invert_options *o,
                         const gls_signal_options *analysis, gls_invert_result *res,
                         gls__invert_rest_spread *sp, progress_parts *pp)
{
    const size_t nk = res->nframes;
    for (size_t k = 0; k < nk; k++)
        sp->noise_ln_ps_sd[k] = sp->noise_ln_ps_rel_sd[k] = NAN;
    const unsigned refits = o->ps_scale.noise_refits;
    const int two = res->fit_right_m != NULL && res->exp_right_m != NULL;
    if (!noise_refits_run(res, o) || res->n != n)
        return;
    const double sl = residual_noise(res->exp_m, res->fit_m, n);
    const double sr = two ? residual_noise(res->exp_right_m, res->fit_right_m, n) : 0.0;
    if (!(sl > 0.0) || !(sr >= 0.0))
        return;
    double *x = malloc((two ? 2 : 1) * n * sizeof *x);
    double *acc = calloc(2 * nk, sizeof *acc);
    unsigned *cnt = calloc(nk, sizeof *cnt);
    if (!x || !acc || !cnt) {
        free(x);
        free(acc);
        free(cnt);
        return;
    }
    double *xr = two ? x + n : NULL;
    gls_invert_options oo = *o;
    oo.fit_kind = GLS_FIT_KIND_TIME_DEPENDENT;
    oo.rest_opening_m2 = res->rest_opening_m2;
    oo.rest_opening_a02_m2 = res->rest_opening_a02_m2;
    progress_part_of(&oo, pp);
    unsigned done = 0;
    for (unsigned j = 0; j < refits; j++, pp->done += 1.0) {
        memcpy(x, res->fit_m, n * sizeof *x);
        if (two)
            memcpy(xr, res->fit_right_m, n * sizeof *xr);
        gls_invert_result *r = NULL;
        gls_diag dd;
        gls_diag_clear(&dd);
        if (gls_camera_apply(x, n, sl, 0.0, 2 * j + 1) != GLS_OK ||
            (two && gls_camera_apply(xr, n, sr, 0.0, 2 * j + 2) != GLS_OK) ||
            fit_signal(fs_hz, n, x, xr, &oo, analysis, 1, &r, NULL, &dd) != GLS_OK ||
            r->nframes != nk) {
            gls_invert_result_free(r);
            continue;
        }
        res->simulations += r->simulations;
        /* ln ps_rel's deviation: ln Ps's less its mean over the frames
         * both fitted. */
        double mean = 0.0;
        size_t m = 0;
        for (size_t k = 0; k < nk; k++)
            if (r->ps_pa[k] > 0.0 && res->ps_pa[k] > 0.0) {
                mean += log(r->ps_pa[k] / res->ps_pa[k]);
                m++;
            }
        mean = m ? mean / (double)m : 0.0;
        for (size_t k = 0; k < nk; k++) {
            if (!(r->ps_pa[k] > 0.0 && res->ps_pa[k] > 0.0))
                continue;
            const double dp = log(r->ps_pa[k] / res->ps_pa[k]);
            acc[k] += dp * dp;
            acc[nk + k] += (dp - mean) * (dp - mean);
            cnt[k]++;
        }
        gls_invert_result_free(r);
        done++;
    }
    /* Half the refits or more: a spread; fewer would say little. */
    if (2 * done >= refits)
        res->noise_refits = done;
    for (size_t k = 0; 2 * done >= refits && k < nk; k++) {
        if (2 * cnt[k] < done || cnt[k] == 0)
            continue;
        sp->noise_ln_ps_sd[k] = sqrt(acc[k] / cnt[k]);
        sp->noise_ln_ps_rel_sd[k] = sqrt(acc[nk + k] / cnt[k]);
    }
    free(x);
    free(acc);
    free(cnt);
}

/* The fit, the rest shape's refits and Ps's scale (length_m: the
 * recording's vibrating length per sample, or NULL). */
static gls_status invert_scaled(double fs_hz, size_t n, const double *left,
                                const double *right, const double *length_m,
                                const gls_invert_options *o,
                                const gls_signal_options *analysis,
                                gls_invert_result **out, gls_invert_stage *stage,
                                gls_diag *diag)
{
    const double t0 = gls__invert_now_s();
    const gls_invert_options opt = o ? *o : gls_invert_default_options();
    if (opt.ps_scale.noise_refits > GLS_NOISE_REFITS_MAX) {
        *out = NULL;
        gls_diag_set(diag, "%u noise refits asked for; at most %d", opt.ps_scale.noise_refits,
                     GLS_NOISE_REFITS_MAX);
        if (stage)
            *stage = GLS_INVERT_STAGE_INPUT;
        return GLS_EINVAL;
    }
    /* The fit, the rest shape's two refits (where they run) and the
     * noise refits: one part of the progress each. */
    double rest_parts = 0.0;
    const double parts = 1.0 + (opt.ps_scale.rest_ensemble ? 2.0 : 0.0) +
                         (double)opt.ps_scale.noise_refits;
    progress_parts pp = {opt.progress, opt.progress_user, 0.0, 1.0 / parts, 0.0};
    gls_invert_options fo = opt;
    progress_part_of(&fo, &pp);
    gls_status st = fit_signal(fs_hz, n, left, right, &fo, analysis, 0, out, stage, diag);
    if (st != GLS_OK)
        return st;
    gls_invert_result *res = *out;
    /* The refits that will run share the rest. */
    {
        const int rest = rest_refits_run(res, &opt);
        const int noise = noise_refits_run(res, &opt);
        const double left_parts = (rest ? 2.0 : 0.0) + (noise ? opt.ps_scale.noise_refits : 0.0);
        pp.base = pp.unit;
        pp.unit = left_parts > 0.0 ? (1.0 - pp.base) / left_parts : 0.0;
        rest_parts = rest ? 2.0 : 0.0;
    }
    const size_t nk = res->nframes;
    double *buf = malloc(5 * nk * sizeof *buf);
    if (!buf) {
        gls_invert_result_free(res);
        *out = NULL;
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    gls__invert_rest_spread sp = {buf, buf + nk, buf + 2 * nk, buf + 3 * nk, buf + 4 * nk};
    rest_spread(fs_hz, n, left, right, &opt, analysis, res, &sp, &pp);
    pp.done = rest_parts; /* also where the rest refits stopped short */
    noise_spread(fs_hz, n, &opt, analysis, res, &sp, &pp);
    if (pp.report)
        pp.report(pp.user, 1.0);
    st = gls__invert_scale(res, length_m, n, fs_hz, &opt, &sp, diag);
    free(buf);
    res->elapsed_s = gls__invert_now_s() - t0; /* the fit with its refits */
    if (st != GLS_OK) {
        gls_invert_result_free(res);
        *out = NULL;
        if (stage)
            *stage = GLS_INVERT_STAGE_FIT;
    }
    return st;
}

gls_status gls_invert_signal(double fs_hz, size_t n, const double *left,
                             const double *right, const gls_invert_options *o,
                             const gls_signal_options *analysis,
                             gls_invert_result **out, gls_invert_stage *stage,
                             gls_diag *diag)
{
    if (out)
        *out = NULL;
    const gls_status st = gls__invert_options_own(o, diag);
    if (st != GLS_OK)
        return st;
    return invert_scaled(fs_hz, n, left, right, NULL, o, analysis, out, stage, diag);
}

/* The recording's stated tissue relative to SH95's: a simulation's
 * metadata (m1_g, m2_g, k1_N_per_m, k2_N_per_m, kc_N_per_m, r_kg_per_s)
 * when all are one factor of the standard's; NaN otherwise. */
static double stated_tissue(const gls_traj *t)
{
    const gls_model_params p = gls_model_params_standard();
    const struct {
        const char *key;
        double standard;
    } keys[] = {{gls_column_name(GLS_COLUMN_M1_G), 1e3 * p.m1_kg},
                {gls_column_name(GLS_COLUMN_M2_G), 1e3 * p.m2_kg},
                {gls_column_name(GLS_COLUMN_K1_N_PER_M), p.k1_n_per_m},
                {gls_column_name(GLS_COLUMN_K2_N_PER_M), p.k2_n_per_m},
                {gls_column_name(GLS_COLUMN_KC_N_PER_M), p.kc_n_per_m},
                {"r_kg_per_s", p.r1_kg_per_s}};
    double f = NAN;
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        const char *v = gls_traj_meta(t, keys[i].key);
        char *end = NULL;
        const double x = v ? strtod(v, &end) : NAN;
        if (!v || end == v || !(x > 0.0))
            return NAN;
        const double r = x / keys[i].standard;
        if (i == 0)
            f = r;
        else if (fabs(r / f - 1.0) > 1e-3)
            return NAN;
    }
    return f;
}

/* The calibration's source from the recording's mm_per_px_source (and
 * its sigma from mm_per_px_rel_sd) where the options leave them open. */
static void calibration_from(const gls_traj *t, gls_ps_scale_options *so)
{
    const char *src = gls_traj_meta(t, "mm_per_px_source");
    if (so->calibration == GLS_CALIBRATION_AUTO) {
        int c = GLS_CALIBRATION_UNKNOWN;
        if (src && strncmp(src, "simulation", 10) == 0)
            c = GLS_CALIBRATION_EXACT;
        else if (src && (strcmp(src, "given") == 0 || strncmp(src, "assumed", 7) == 0))
            c = GLS_CALIBRATION_ASSUMED; /* a number without its source */
        else if (src) {
            char word[16];
            size_t i = 0;
            while (src[i] && src[i] != ' ' && i + 1 < sizeof word) {
                word[i] = src[i];
                i++;
            }
            word[i] = '\0';
            int parsed;
            if (gls_calibration_parse(word, &parsed) == GLS_OK && parsed != GLS_CALIBRATION_AUTO)
                c = parsed;
        }
        so->calibration = c;
    }
    const char *sd = gls_traj_meta(t, "mm_per_px_rel_sd");
    if (!isfinite(so->calibration_rel_sd) && sd) {
        char *end = NULL;
        const double x = strtod(sd, &end);
        if (end != sd && x >= 0.0 && isfinite(x))
            so->calibration_rel_sd = x;
    }
}

gls_status gls_invert_traj(const gls_traj *t, gls_invert_side side,
                           const gls_invert_options *o,
                           const gls_signal_options *analysis,
                           gls_invert_result **out, gls_invert_side *fitted,
                           gls_invert_stage *stage, gls_diag *diag)
{
    gls_status st = GLS_EINVAL;
    if (out)
        *out = NULL;
    if (!t || !out) {
        if (stage)
            *stage = GLS_INVERT_STAGE_SIDE;
        return GLS_EINVAL;
    }
    st = gls__invert_options_own(o, diag);
    if (st == GLS_OK)
        st = gls_traj_check(t, diag);
    if (st != GLS_OK) {
        if (stage)
            *stage = GLS_INVERT_STAGE_INPUT;
        return st;
    }
    const gls_invert_method_type *m =
        o && o->method ? o->method : gls_invert_method_fast;
    side = choose_side(t, side, m);
    if (fitted)
        *fitted = side;
    double *x = side_signal(t, side, &st, diag);
    if (!x) {
        if (stage)
            *stage = GLS_INVERT_STAGE_SIDE;
        return st;
    }
    gls_invert_options opt = o ? *o : gls_invert_default_options();
    if (!isfinite(opt.ps_scale.tissue_scale))
        opt.ps_scale.tissue_scale = stated_tissue(t);
    calibration_from(t, &opt.ps_scale);
    st = invert_scaled(t->fs_hz, t->n, x,
                       side == GLS_INVERT_SIDE_BOTH ? t->side_m[GLS_SIDE_RIGHT] : NULL,
                       t->length_m, &opt, analysis, out, stage, diag);
    free(x);
    return st;
}
