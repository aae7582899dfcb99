/* Ps in two parts (SPEC section 1, "Scale"; docs/inversion.md, "What the
 * trajectories determine"): the relative pressure Ps(t) / mean, which the
 * trajectories fix, and the absolute scale, which needs a measured
 * pressure, a stated tissue, or the fold's measured length with the
 * published depths and density. The intervals combine the fit's noise
 * with the rest shape (refits, invert_traj.c), the mass rule, the
 * calibration and the scale, in the logarithm (all factors are
 * multiplicative). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/signal.h"
#include "inversion/invert_impl.h"

/* The two-sided 95 % point of the normal distribution. */
#define Z95 1.959964

/* Tissue density (kg/m^3) and the vocal fold's depths (m) at resting
 * length L0 (Titze & Story 2002, Table I; Titze 2006): male L0 16 mm,
 * mucosa 2 mm, ligament 2 mm, thyroarytenoid 4 mm; female L0 10 mm,
 * 1.5, 1.5, 3 mm. The cover (mucosa and half the ligament) always
 * vibrates; of the body (half the ligament and the activated muscle) as
 * much as moves with it: the vibrating depth lies between the cover's and
 * the cover and the whole body's. */
#define RHO_TISSUE 1040.0
#define MALE_L0_M 0.016
#define MALE_D_LO_M 0.003   /* 2 + 2/2 mm */
#define MALE_D_HI_M 0.008   /* 3 + (4 + 2/2) mm */
#define FEMALE_L0_M 0.010
#define FEMALE_D_LO_M 0.00225 /* 1.5 + 1.5/2 mm */
#define FEMALE_D_HI_M 0.006   /* 2.25 + (3 + 1.5/2) mm */
/* A person's depth at a given length beyond the sexes' table (one sigma
 * in the logarithm), the density's spread (1020-1070 kg/m^3) and the
 * two-mass model's own error of the scale against folds with measured
 * pressure (a mean absolute error of 17.7 % on 288 ex vivo recordings,
 * Gomez et al. 2019: a sigma of about 0.22 in the logarithm). */
#define SD_PERSON 0.15
#define SD_DENSITY 0.02
/* Beyond GLS_REACH_OQ_TOL of the recording's open quotient the model's
 * dynamics are not the fold's (pressed and breathy voices): each further
 * tolerance of the miss adds another SD_STRUCTURE to the scale's sigma
 * (structure_sd). */
#define SD_STRUCTURE 0.22
/* The Titze & Story depth rule, D ~ 1 / (1 + 0.2 strain): d ln D / d ln L
 * = -0.2 (1 + e) / (1 + 0.2 e), -0.2 at rest, -0.19 to -0.23 over strains
 * of -0.2 to 0.5 (RULE_EXP_SD covers that and the rule's own doubt). */
#define RULE_EXP (-0.2)
#define RULE_EXP_SD 0.1
/* How the vibrating mass per area follows the tension beyond the depth
 * rule is not known: the seed's rule (none of it: the model's 1 / Q is
 * the fold's) and the length rule (all of it) bracket it, so the length
 * rule's factor Q carries an exponent of 1 +- RULE_Q_SD, the seed's rule
 * two sigmas away. */
#define RULE_Q_SD 0.5
/* Frames with a length measured for the rule to follow it. */
#define LENGTH_FRAMES_MIN 0.5
/* The length rule where the recording's length follows its tension:
 * d ln L / d ln Q at least this (a cricothyroid glide lengthens the fold
 * by about half the rise of its tension factor; the noise of a length
 * that stays is a few hundredths). A change of Q under this spread cannot
 * tell (NaN slope): the length rule, the measured state. */
#define LENGTHENING_MIN 0.15
#define Q_SPREAD_MIN 0.1
/* What a fold's recording holds that the model's own does not (no
 * stated tissue), one sigma in the logarithm of Ps: its amplitude wanders
 * at a constant pressure (the cover's wave, the folds' asymmetry) by about
 * the fast method's resolution on its own glides (a median error of
 * 0.55-1.0 %, verify), and it grows with Ps by a power that is the
 * model's, a fold's differing by about a tenth (SD_GAIN, on ln ps_rel).
 * Priors, not fitted: docs/inversion.md gives what the body-cover
 * recordings show. */
#define SD_FOLD 0.01
#define SD_GAIN 0.1

const char *gls_ps_scale_name(int scale)
{
    static const char *const names[] = {"auto", "reference", "stated", "length", "prior"};
    return scale >= 0 && scale <= GLS_PS_SCALE_PRIOR ? names[scale] : NULL;
}

const char *gls_mass_rule_name(int rule)
{
    static const char *const names[] = {"auto", "seed", "length"};
    return rule >= 0 && rule <= GLS_MASS_RULE_LENGTH ? names[rule] : NULL;
}

/* The index in 0..last whose name(i) is name into *out: GLS_OK, or
 * GLS_EINVAL for none. */
static gls_status parse_named(const char *name, int last, const char *(*named)(int), int *out)
{
    for (int i = 0; name && i <= last; i++)
        if (strcmp(name, named(i)) == 0) {
            *out = i;
            return GLS_OK;
        }
    return GLS_EINVAL;
}

gls_status gls_mass_rule_parse(const char *name, int *rule)
{
    return parse_named(name, GLS_MASS_RULE_LENGTH, gls_mass_rule_name, rule);
}

const char *gls_calibration_name(int source)
{
    static const char *const names[] = {"auto", "unknown", "assumed",
                                        "estimated", "measured", "exact"};
    return source >= 0 && source <= GLS_CALIBRATION_EXACT ? names[source] : NULL;
}

gls_status gls_calibration_parse(const char *name, int *source)
{
    return parse_named(name, GLS_CALIBRATION_EXACT, gls_calibration_name, source);
}

double gls_calibration_default_rel_sd(int source)
{
    switch (source) {
    case GLS_CALIBRATION_EXACT:
        return 0.0;
    case GLS_CALIBRATION_MEASURED:
        return 0.03;
    case GLS_CALIBRATION_ESTIMATED:
        return 0.15;
    default:
        return 0.35;
    }
}

void gls_invert_calibration_words(const gls_invert_result *r, const char *mm_per_px,
                                  char *buf, size_t cap)
{
    if (!buf || cap == 0)
        return;
    buf[0] = '\0';
    const double lever = r ? r->d_ln_ps_d_ln_mm_per_px : NAN;
    if (!r || r->calibration == GLS_CALIBRATION_EXACT ||
        r->ps_scale_source == GLS_PS_SCALE_REFERENCE || !isfinite(lever))
        return;
    char *end = NULL;
    const double mm = mm_per_px ? strtod(mm_per_px, &end) : NAN;
    char at[64] = "";
    if (mm_per_px && end != mm_per_px && mm > 0.0)
        snprintf(at, sizeof at, "%.4g mm/px, ", mm);
    snprintf(buf, cap, "Ps scales about %.2g:1 with the calibration (%s%s, +-%.0f %%)", lever,
             at, gls_calibration_name(r->calibration), 100.0 * r->calibration_rel_sd);
}

/* The median of the finite values among the n of x (work: n doubles);
 * NaN for none. */
static double median_finite(const double *x, size_t n, double *work)
{
    double m;
    return gls_signal_median(x, n, work, &m) == GLS_OK ? m : NAN;
}

/* The vibrating length at each frame of res: the 90th percentile of the
 * measured lengths within half the frame spacing (the gap's extent is
 * shorter while it closes). NaN where none is measured. Returns the
 * number of frames with a length. */
static size_t frame_lengths(gls_invert_result *res, const double *length_m, size_t n,
                            double fs_hz, double *work)
{
    const size_t nk = res->nframes;
    size_t with = 0;
    for (size_t k = 0; k < nk; k++) {
        res->length_m[k] = NAN;
        if (!length_m)
            continue;
        double half = 0.5 * (double)n / fs_hz;
        if (nk > 1)
            half = 0.5 * (k + 1 < nk ? res->t_s[k + 1] - res->t_s[k]
                                     : res->t_s[k] - res->t_s[k - 1]);
        const double t = res->t_s[k];
        long a = (long)floor((t - half) * fs_hz), b = (long)ceil((t + half) * fs_hz);
        if (nk == 1) {
            a = 0;
            b = (long)n - 1;
        }
        if (a < 0)
            a = 0;
        if (b > (long)n - 1)
            b = (long)n - 1;
        double L;
        if (gls_signal_percentile(length_m + a, (size_t)(b - a + 1), 90.0, work, &L) != GLS_OK)
            continue;
        res->length_m[k] = L;
        with++;
    }
    return with;
}

/* The least-squares slope of ln L on ln Q over the frames with both;
 * NaN where ln Q spreads less than Q_SPREAD_MIN (nothing to tell). */
static double length_slope(const gls_invert_result *res)
{
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, lo = INFINITY, hi = -INFINITY;
    size_t m = 0;
    for (size_t k = 0; k < res->nframes; k++) {
        if (!(res->q[k] > 0.0 && res->length_m[k] > 0.0 && isfinite(res->ps_pa[k])))
            continue;
        const double x = log(res->q[k]), y = log(res->length_m[k]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        lo = fmin(lo, x);
        hi = fmax(hi, x);
        m++;
    }
    if (m < 3 || !(hi - lo >= Q_SPREAD_MIN))
        return NAN;
    const double d = (double)m * sxx - sx * sx;
    return d > 0.0 ? ((double)m * sxy - sx * sy) / d : NAN;
}

/* The variance of ln x from its 95 % interval [lo, hi] (0 without one). */
static double log_var(const double *lo, const double *hi, size_t k)
{
    if (!lo || !hi || !(lo[k] > 0.0) || !(hi[k] > lo[k]))
        return 0.0;
    const double h = log(hi[k] / lo[k]) / (2.0 * Z95);
    return h * h;
}

/* The vibrating depth's prior at vibrating length L (m): its geometric
 * centre (m) into *d and the sigma of its logarithm into *sd; the sexes'
 * ranges interpolated in ln L (and L clamped to 6-24 mm). Without a
 * length (L NaN): the population's, both sexes' ranges together. */
static void depth_prior(double L, double *d, double *sd)
{
    const double cm = sqrt(MALE_D_LO_M * MALE_D_HI_M);
    const double cf = sqrt(FEMALE_D_LO_M * FEMALE_D_HI_M);
    const double range_sd = log(MALE_D_HI_M / MALE_D_LO_M) / sqrt(12.0);
    if (!isfinite(L)) {
        *d = sqrt(FEMALE_D_LO_M * MALE_D_HI_M);
        const double pop = log(MALE_D_HI_M / FEMALE_D_LO_M) / sqrt(12.0);
        *sd = sqrt(pop * pop + SD_PERSON * SD_PERSON + SD_DENSITY * SD_DENSITY);
        return;
    }
    L = fmin(fmax(L, 0.006), 0.024);
    const double beta = log(cm / cf) / log(MALE_L0_M / FEMALE_L0_M);
    *d = cm * pow(L / MALE_L0_M, beta);
    *sd = sqrt(range_sd * range_sd + SD_PERSON * SD_PERSON + SD_DENSITY * SD_DENSITY);
}

/* The sigma of the model's own error of the scale: SD_STRUCTURE, and
 * more where its open quotient misses the recording's beyond the
 * tolerance on either side. */
static double structure_sd(const gls_invert_result *res)
{
    double miss = 0.0;
    for (int a = 0; a < 2; a++) {
        const double d = fabs(res->open_quotient_model[a] - res->open_quotient_exp[a]);
        if (isfinite(d))
            miss = fmax(miss, d);
    }
    const double extra = fmax(0.0, miss - GLS_REACH_OQ_TOL) / GLS_REACH_OQ_TOL;
    return SD_STRUCTURE * sqrt(1.0 + extra * extra);
}

/* The warning where the measured length is not a human fold's: the
 * calibration (or the length's measurement) is off, and by about what
 * factor. */
static void check_length(gls_invert_result *res)
{
    res->length_warning[0] = '\0';
    const double L = res->length_median_m;
    if (!isfinite(L) || (L >= GLS_LENGTH_MIN_M && L <= GLS_LENGTH_MAX_M))
        return;
    const double bound = L < GLS_LENGTH_MIN_M ? GLS_LENGTH_MIN_M : GLS_LENGTH_MAX_M;
    snprintf(res->length_warning, sizeof res->length_warning,
             "the vibrating length %.1f mm is outside human folds' %.0f-%.0f mm: the "
             "calibration (%s) looks %s by at least x%.2f, and Ps with it",
             1e3 * L, 1e3 * GLS_LENGTH_MIN_M, 1e3 * GLS_LENGTH_MAX_M,
             gls_calibration_name(res->calibration), L < bound ? "too small" : "too large",
             L < bound ? bound / L : L / bound);
}

/* The calibration's source and sigma of res from the options. */
static void calibration_of(const gls_ps_scale_options *so, gls_invert_result *res)
{
    res->calibration = so->calibration == GLS_CALIBRATION_AUTO ? GLS_CALIBRATION_UNKNOWN
                                                                : so->calibration;
    res->calibration_rel_sd = isfinite(so->calibration_rel_sd) && so->calibration_rel_sd >= 0.0
                                  ? so->calibration_rel_sd
                                  : gls_calibration_default_rel_sd(res->calibration);
}

/* One splitting of Ps: what the steps below share. */
typedef struct {
    gls_invert_result *res;
    const gls_ps_scale_options *so;
    size_t nk;
    double *work;             /* max(n, nk) doubles */
    double *vn, *vrel, *vrule; /* per frame: ln Ps's variances (absolute
                                  but for the scale, relative, the rule's) */
    int rule;
    double lengthening;       /* d ln L / d ln Q where it chose (NaN) */
    double lever;             /* d ln Ps / d ln(amplitude), 1 if unknown */
    double em_mean;           /* the envelope's mean miss, ln(model / exp) */
    double lnq_mean;          /* the mean of ln Q over the fitted frames */
} split;

/* The absolute scale: what turns g Ps_model into Ps, its factor at the
 * mean state, the variance of its logarithm and the prior's one-sided
 * reach (SH95's scale), with what it rests on in words. */
typedef struct {
    double rel_to_abs, factor, var, extra_lo, extra_hi;
    char what[400];
} absolute;

/* The mean of ln Q and of the envelope's ln miss over the fitted frames. */
static void frame_means(split *sp)
{
    const gls_invert_result *res = sp->res;
    double sq = 0.0, se = 0.0;
    size_t nq = 0, ne = 0;
    for (size_t k = 0; k < sp->nk; k++) {
        if (!isfinite(res->ps_pa[k]))
            continue;
        if (res->q[k] > 0.0) {
            sq += log(res->q[k]);
            nq++;
        }
        const double em = res->env_model_m[k] / res->env_exp_m[k];
        if (em > 0.0 && isfinite(em)) {
            se += log(em);
            ne++;
        }
    }
    sp->lnq_mean = nq ? sq / (double)nq : 0.0;
    sp->em_mean = ne ? se / (double)ne : 0.0;
}

/* The rule: the length's where the recording measures the fold
 * lengthening as it tenses, the seed's where it measures no length or a
 * length that stays while the tension changes (a fold held at its length,
 * or a model's video). */
static gls_status choose_rule(split *sp, size_t with_length, gls_diag *diag)
{
    sp->rule = sp->so->mass_rule;
    sp->lengthening = NAN;
    if (sp->rule == GLS_MASS_RULE_AUTO) {
        sp->rule = GLS_MASS_RULE_SEED;
        if ((double)with_length >= LENGTH_FRAMES_MIN * (double)sp->nk && sp->nk > 0) {
            sp->lengthening = length_slope(sp->res);
            if (!isfinite(sp->lengthening) || sp->lengthening >= LENGTHENING_MIN)
                sp->rule = GLS_MASS_RULE_LENGTH;
        }
    }
    if (sp->rule == GLS_MASS_RULE_LENGTH && !isfinite(sp->res->length_median_m)) {
        gls_diag_set(diag, "the length mass rule needs the vibrating length "
                     "(a glottal_length_mm column), and the recording has none");
        return GLS_EINVAL;
    }
    sp->res->mass_rule = sp->rule;
    return GLS_OK;
}

/* Per frame: the model's Ps kept, the rule's relative factor g into
 * ps_scale, and the variances of ln Ps that are not the scale's: the
 * fit's noise, the envelope the model misses (its change from frame to
 * frame, times its leverage on Ps, the calibration's: an amplitude scaled
 * is a calibration; the noise alone leaves such a miss too, so the larger
 * counts), the rest shape's and the rule's. Returns the mean of g Ps
 * over the fitted frames. */
static double frame_variances(split *sp, const gls__invert_rest_spread *rest)
{
    gls_invert_result *res = sp->res;
    double sum = 0.0;
    size_t used = 0;
    for (size_t k = 0; k < sp->nk; k++) {
        res->ps_model_pa[k] = res->ps_pa[k];
        double g = 1.0;
        sp->vrule[k] = 0.0;
        if (sp->rule == GLS_MASS_RULE_LENGTH) {
            /* The physical mass per area follows the depth, the model's
             * falls as 1 / Q: the tissue's scale is Q times the depth. */
            const double L = isfinite(res->length_m[k]) ? res->length_m[k] : res->length_median_m;
            const double lr = log(L / res->length_median_m);
            const double lq = res->q[k] > 0.0 ? log(res->q[k]) - sp->lnq_mean : 0.0;
            g = res->q[k] * exp(RULE_EXP * lr);
            sp->vrule[k] = RULE_EXP_SD * RULE_EXP_SD * lr * lr + RULE_Q_SD * RULE_Q_SD * lq * lq;
        }
        res->ps_scale[k] = g;
        double v = log_var(res->ps_lo_pa, res->ps_hi_pa, k);
        const double em = res->env_model_m[k] / res->env_exp_m[k];
        if (em > 0.0 && isfinite(em)) {
            const double d = sp->lever * (log(em) - sp->em_mean);
            v = fmax(v, d * d);
        }
        const double rs = rest ? rest->ln_ps_sd[k] : NAN;
        const double rr = rest ? rest->ln_ps_rel_sd[k] : NAN;
        /* The noise refits' spread is the method's whole error at the
         * fit's parameters (the noise's share and its bias): the larger
         * of it and the noise's analytic variance counts. */
        const double ns = rest ? rest->noise_ln_ps_sd[k] : NAN;
        const double nr = rest ? rest->noise_ln_ps_rel_sd[k] : NAN;
        sp->vrel[k] = fmax(v, isfinite(nr) ? nr * nr : 0.0) + (isfinite(rr) ? rr * rr : 0.0) +
                      sp->vrule[k];
        sp->vn[k] = fmax(v, isfinite(ns) ? ns * ns : 0.0) + (isfinite(rs) ? rs * rs : 0.0) +
                    sp->vrule[k];
        if (isfinite(res->ps_pa[k]) && res->ps_pa[k] > 0.0) {
            sum += g * res->ps_pa[k];
            used++;
        }
    }
    return used ? sum / (double)used : NAN;
}

/* ps_rel and its interval from g Ps over its mean; a fold's recording (no
 * stated tissue: not the model's own) adds SD_GAIN's share to both
 * variances, and SD_FOLD where the noise refits did not measure the
 * method's own error at the frame (SD_FOLD is its size on the model's own
 * glides, standing in for it). */
static void fill_ps_rel(split *sp, double mean_rel, const gls__invert_rest_spread *rest)
{
    gls_invert_result *res = sp->res;
    const int fold = !(sp->so->tissue_scale > 0.0);
    for (size_t k = 0; k < sp->nk; k++) {
        const double x = res->ps_scale[k] * res->ps_pa[k] / mean_rel;
        res->ps_rel[k] = x;
        if (fold && isfinite(x) && x > 0.0) {
            const double g = SD_GAIN * log(x);
            /* The refits' share counted in the variances already, up to
             * SD_FOLD's (a floor: the refits know the model's errors,
             * not the fold's wander). */
            const double nr = rest ? rest->noise_ln_ps_rel_sd[k] : NAN;
            const double ns = rest ? rest->noise_ln_ps_sd[k] : NAN;
            const double wr = SD_FOLD * SD_FOLD - (isfinite(nr) ? nr * nr : 0.0);
            const double wn = SD_FOLD * SD_FOLD - (isfinite(ns) ? ns * ns : 0.0);
            sp->vrel[k] += fmax(0.0, wr) + g * g;
            sp->vn[k] += fmax(0.0, wn) + g * g;
        }
        res->ps_rel_lo[k] = res->ps_rel_hi[k] = NAN;
        if (isfinite(x) && x > 0.0 && res->ps_lo_pa) {
            const double h = Z95 * sqrt(sp->vrel[k]);
            res->ps_rel_lo[k] = x * exp(-h);
            res->ps_rel_hi[k] = x * exp(h);
        }
    }
}

/* The scale the options ask for, or the first that applies (auto). */
static int choose_source(const split *sp)
{
    const gls_ps_scale_options *so = sp->so;
    if (so->scale != GLS_PS_SCALE_AUTO)
        return so->scale;
    if (isfinite(so->reference_pa) && so->reference_pa > 0.0)
        return GLS_PS_SCALE_REFERENCE;
    if (isfinite(so->tissue_scale) && so->tissue_scale > 0.0)
        return GLS_PS_SCALE_STATED;
    return isfinite(sp->res->length_median_m) ? GLS_PS_SCALE_LENGTH : GLS_PS_SCALE_PRIOR;
}

/* A measured pressure: the mean of g Ps_model over its span is it. */
static gls_status scale_reference(const split *sp, double q_geo, absolute *ab, gls_diag *diag)
{
    const gls_ps_scale_options *so = sp->so;
    const gls_invert_result *res = sp->res;
    const double t0 = isfinite(so->reference_t0_s) ? so->reference_t0_s : -INFINITY;
    const double t1 = isfinite(so->reference_t1_s) ? so->reference_t1_s : INFINITY;
    double sum = 0.0;
    size_t n = 0;
    for (size_t k = 0; k < sp->nk; k++)
        if (res->t_s[k] >= t0 && res->t_s[k] <= t1 && isfinite(res->ps_rel[k])) {
            sum += res->ps_scale[k] * res->ps_pa[k];
            n++;
        }
    if (n == 0) {
        gls_diag_set(diag, "the reference pressure's span %g-%g s holds no fitted frame",
                     so->reference_t0_s, so->reference_t1_s);
        return GLS_EINVAL;
    }
    ab->rel_to_abs = so->reference_pa / (sum / (double)n);
    const double rsd = isfinite(so->reference_rel_sd) ? so->reference_rel_sd : 0.05;
    ab->var = rsd * rsd;
    ab->factor = ab->rel_to_abs * (sp->rule == GLS_MASS_RULE_LENGTH ? q_geo : 1.0);
    snprintf(ab->what, sizeof ab->what, "a measured pressure: %.3g cm H2O (+-%.0f %%) over %s",
             so->reference_pa / GLS_PA_PER_CMH2O, 100.0 * rsd,
             isfinite(so->reference_t0_s) ? "the span given" : "the recording");
    return GLS_OK;
}

/* The fold's measured length: Ps = rho D Q / (m1 / (l d1)) Ps_model, the
 * physical mass per area against the model's (SH95's divided by Q). The
 * length needs the calibration too: D ~ L^beta. */
static void scale_length(const split *sp, double q_geo, double mu_sh95, absolute *ab)
{
    const gls_invert_result *res = sp->res;
    double d, sd;
    depth_prior(res->length_median_m, &d, &sd);
    const double beta = log(sqrt(MALE_D_LO_M * MALE_D_HI_M) / sqrt(FEMALE_D_LO_M * FEMALE_D_HI_M)) /
                        log(MALE_L0_M / FEMALE_L0_M);
    const double per_q = RHO_TISSUE * d / mu_sh95;
    ab->rel_to_abs = per_q * (sp->rule == GLS_MASS_RULE_LENGTH ? 1.0 : q_geo);
    ab->factor = per_q * q_geo;
    const double cal = (sp->lever + beta) * res->calibration_rel_sd;
    const double st = structure_sd(res);
    ab->var = sd * sd + st * st + cal * cal;
    snprintf(ab->what, sizeof ab->what, "the fold's measured length (%.1f mm) with the "
             "published depths and density (Titze & Story 2002): a vibrating depth of "
             "%.1f mm (x/ %.2f), the two-mass model's own error (Gomez et al. 2019) and "
             "the calibration (%s, +-%.0f %%)", 1e3 * res->length_median_m, 1e3 * d,
             exp(Z95 * sd), gls_calibration_name(res->calibration),
             100.0 * res->calibration_rel_sd);
}

/* SH95's tissue as fitted; the interval reaches over the prior range of
 * human folds, the point included. */
static void scale_prior(const split *sp, double q_geo, double mu_sh95, absolute *ab)
{
    double d, sd;
    depth_prior(NAN, &d, &sd);
    const double s_mid = RHO_TISSUE * d * q_geo / mu_sh95;
    const double st = structure_sd(sp->res);
    const double tot = sqrt(sd * sd + st * st);
    const double cal = sp->lever * sp->res->calibration_rel_sd;
    ab->extra_lo = fmin(1.0, s_mid * exp(-Z95 * tot));
    ab->extra_hi = fmax(1.0, s_mid * exp(Z95 * tot));
    ab->rel_to_abs = sp->rule == GLS_MASS_RULE_LENGTH ? 1.0 / q_geo : 1.0;
    ab->var = cal * cal;
    snprintf(ab->what, sizeof ab->what, "SH95's tissue (the model's standard masses): no "
             "measured pressure or fold length, so the absolute value is not known; a "
             "human fold of unknown size puts it anywhere from %.2g to %.2g times the "
             "value given", ab->extra_lo, ab->extra_hi);
}

/* The absolute scale of source into *ab. */
static gls_status absolute_scale(const split *sp, int source, absolute *ab, gls_diag *diag)
{
    const gls_invert_result *res = sp->res;
    const gls_model_params p = gls_model_params_standard();
    const double mu_sh95 = p.m1_kg / (p.l_m * p.d1_m);
    const double q_geo = exp(sp->lnq_mean); /* the seed rule's state */
    *ab = (absolute){1.0, 1.0, 0.0, 1.0, 1.0, ""};
    const int have_ref = isfinite(sp->so->reference_pa) && sp->so->reference_pa > 0.0;
    if ((source == GLS_PS_SCALE_REFERENCE && !have_ref) ||
        (source == GLS_PS_SCALE_STATED && !(sp->so->tissue_scale > 0.0)) ||
        (source == GLS_PS_SCALE_LENGTH && !isfinite(res->length_median_m))) {
        gls_diag_set(diag, "Ps's %s scale needs %s", gls_ps_scale_name(source),
                     source == GLS_PS_SCALE_REFERENCE ? "a reference pressure"
                     : source == GLS_PS_SCALE_STATED  ? "the recording's stated tissue"
                                                      : "the vibrating length (glottal_length_mm)");
        return GLS_EINVAL;
    }
    switch (source) {
    case GLS_PS_SCALE_REFERENCE:
        return scale_reference(sp, q_geo, ab, diag);
    case GLS_PS_SCALE_STATED: {
        /* A simulation: its tissue is as stated, exactly. */
        const double cal = sp->lever * res->calibration_rel_sd;
        ab->rel_to_abs = sp->so->tissue_scale / (sp->rule == GLS_MASS_RULE_LENGTH ? q_geo : 1.0);
        ab->factor = sp->so->tissue_scale;
        ab->var = cal * cal;
        snprintf(ab->what, sizeof ab->what, "the recording's stated tissue (%.4g times "
                 "SH95's masses and stiffnesses)", sp->so->tissue_scale);
        return GLS_OK;
    }
    case GLS_PS_SCALE_LENGTH:
        scale_length(sp, q_geo, mu_sh95, ab);
        return GLS_OK;
    default:
        scale_prior(sp, q_geo, mu_sh95, ab);
        return GLS_OK;
    }
}

/* The mass rule in words. */
static void rule_text(const split *sp)
{
    gls_invert_result *res = sp->res;
    if (sp->rule == GLS_MASS_RULE_LENGTH) {
        double lmin = INFINITY, lmax = -INFINITY;
        for (size_t k = 0; k < sp->nk; k++)
            if (isfinite(res->length_m[k])) {
                lmin = fmin(lmin, res->length_m[k]);
                lmax = fmax(lmax, res->length_m[k]);
            }
        snprintf(res->mass_rule_text, sizeof res->mass_rule_text,
                 "length: the fold thins as it lengthens (Titze & Story 2002, mass per "
                 "area ~ 1 / (1 + 0.2 strain)), from the measured vibrating length "
                 "%.1f-%.1f mm", 1e3 * lmin, 1e3 * lmax);
    } else if (isfinite(sp->lengthening)) {
        snprintf(res->mass_rule_text, sizeof res->mass_rule_text,
                 "seed: m = m0 / Q, k = k0 Q (the measured vibrating length stays while "
                 "the tension changes, d ln L / d ln Q = %.2f: the fold is not lengthened; "
                 "a glide's Ps trend rests on this rule)", sp->lengthening);
    } else {
        snprintf(res->mass_rule_text, sizeof res->mass_rule_text,
                 "seed: m = m0 / Q, k = k0 Q (%s; a glide's Ps trend rests on this rule)",
                 isfinite(res->length_median_m) ? "as asked" : "no measured vibrating length");
    }
}

/* Ps and its interval in absolute terms; the envelope's mean miss is a
 * scale of its own, except against a reference. */
static void apply_absolute(split *sp, int source, const absolute *ab)
{
    gls_invert_result *res = sp->res;
    const double dm = source == GLS_PS_SCALE_REFERENCE ? 0.0 : sp->lever * sp->em_mean;
    res->ps_scale_source = source;
    res->ps_scale_factor = ab->factor;
    res->ps_scale_lo = ab->factor * exp(-Z95 * sqrt(ab->var)) * ab->extra_lo;
    res->ps_scale_hi = ab->factor * exp(Z95 * sqrt(ab->var)) * ab->extra_hi;
    snprintf(res->ps_scale_text, sizeof res->ps_scale_text, "%s", ab->what);
    for (size_t k = 0; k < sp->nk; k++) {
        res->ps_scale[k] *= ab->rel_to_abs;
        const double x = res->ps_scale[k] * res->ps_model_pa[k];
        res->ps_pa[k] = x;
        if (!res->ps_lo_pa)
            continue;
        res->ps_lo_pa[k] = res->ps_hi_pa[k] = NAN;
        if (!(isfinite(x) && x > 0.0))
            continue;
        const double h = Z95 * sqrt(sp->vn[k] + ab->var + dm * dm);
        res->ps_lo_pa[k] = x * exp(-h) * ab->extra_lo;
        res->ps_hi_pa[k] = x * exp(h) * ab->extra_hi;
    }
}

/* Q's interval with the rest shape's share; the rest's median share of
 * ln Ps; the sliding mean and the median of the absolute Ps. */
static void finish(split *sp, const gls__invert_rest_spread *rest, double window_s)
{
    gls_invert_result *res = sp->res;
    const size_t nk = sp->nk;
    for (size_t k = 0; rest && res->q_lo && k < nk; k++) {
        const double rq = rest->ln_q_sd[k];
        if (!(isfinite(res->q_lo[k]) && isfinite(rq) && rq > 0.0))
            continue;
        const double h = Z95 * sqrt(log_var(res->q_lo, res->q_hi, k) + rq * rq);
        res->q_lo[k] = res->q[k] * exp(-h);
        res->q_hi[k] = res->q[k] * exp(h);
    }
    res->ps_rest_rel_sd = rest ? median_finite(rest->ln_ps_sd, nk, sp->work) : NAN;
    res->ps_noise_rel_sd = rest ? median_finite(rest->noise_ln_ps_sd, nk, sp->work) : NAN;
    if (nk > 1 && gls_signal_sliding_mean(res->t_s, res->ps_pa, nk, window_s,
                                          res->ps_mean_pa) != GLS_OK)
        for (size_t k = 0; k < nk; k++)
            res->ps_mean_pa[k] = NAN;
    if (nk == 1)
        res->ps_mean_pa[0] = res->ps_pa[0];
    for (size_t k = 0; k < nk; k++)
        if (!isfinite(res->ps_pa[k]))
            res->ps_mean_pa[k] = NAN;
    const double med = median_finite(res->ps_pa, nk, sp->work);
    if (isfinite(med))
        res->ps_median_pa = med;
}

gls_status gls__invert_scale(gls_invert_result *res, const double *length_m, size_t n,
                             double fs_hz, const gls_invert_options *o,
                             const gls__invert_rest_spread *rest, gls_diag *diag)
{
    const size_t nk = res->nframes;
    split sp = {res, &o->ps_scale, nk, NULL, NULL, NULL, NULL, 0, NAN, 1.0, 0.0, 0.0};
    sp.work = malloc((n > nk ? n : nk) * sizeof *sp.work);
    sp.vn = malloc(3 * nk * sizeof *sp.vn);
    if (!sp.work || !sp.vn) {
        free(sp.work);
        free(sp.vn);
        gls_diag_set(diag, "out of memory for Ps's scale");
        return GLS_ENOMEM;
    }
    sp.vrel = sp.vn + nk;
    sp.vrule = sp.vn + 2 * nk;
    if (isfinite(res->d_ln_ps_d_ln_mm_per_px))
        sp.lever = res->d_ln_ps_d_ln_mm_per_px;
    calibration_of(sp.so, res);
    const size_t with_length = frame_lengths(res, length_m, n, fs_hz, sp.work);
    res->length_median_m = median_finite(res->length_m, nk, sp.work);
    check_length(res);
    frame_means(&sp);
    gls_status st = choose_rule(&sp, with_length, diag);
    absolute ab;
    const int source = choose_source(&sp);
    if (st == GLS_OK) {
        fill_ps_rel(&sp, frame_variances(&sp, rest), rest);
        st = absolute_scale(&sp, source, &ab, diag);
    }
    if (st == GLS_OK) {
        rule_text(&sp);
        apply_absolute(&sp, source, &ab);
        finish(&sp, rest, o->ps_mean_window_s);
    }
    free(sp.work);
    free(sp.vn);
    return st;
}
