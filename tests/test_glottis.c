/* The glottis extraction: edges of known trajectories recovered from
 * rendered videos (clean, noisy, flickering, vignetted, drifting, lossy,
 * tilted; darker tissue beside the folds, flickering highlights, a
 * posterior gap, low contrast), the midline's angle and its stability,
 * closure, clips without a glottis, and the real clips. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "glissando/glottis.h"
#include "glissando/simulate.h"
#include "glissando/synthvideo.h"
#include "glissando/video.h"
#include "testutil.h"

static char tmpdir[256];

#include "synthclip.h"

static void tmp_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", tmpdir, name);
}

/* Edge trajectories (mm) from the model: a pitch raise Q 1 -> 1.4, Ps 8 ->
 * 10 cm H2O, q_asym as given, at fs for duration. */
static int model_traj(double fs, double dur, double q_asym, double **left_mm,
                      double **right_mm, size_t *n)
{
    gls_schedule *s = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    if (gls_schedule_alloc_ramp(&s, dur, 1.0, 1.4, 8 * GLS_PA_PER_CMH2O,
                                10 * GLS_PA_PER_CMH2O, q_asym,
                                GLS_RAMP_LINEAR, &d) != GLS_OK)
        return -1;
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = fs;
    o.duration_s = dur;
    o.warmup_s = 0.1;
    gls_simulate_output *out = NULL;
    if (gls_simulate_output_alloc(&out, gls_simulate_samples(&o)) != GLS_OK)
        return -1;
    gls_simulate_stats st;
    const gls_model_params mp = gls_model_params_standard();
    if (gls_simulate(&mp, s, &o, out, &st, &d) != GLS_OK)
        return -1;
    *n = out->n;
    *left_mm = malloc(out->n * sizeof(double));
    *right_mm = malloc(out->n * sizeof(double));
    for (size_t k = 0; k < out->n; k++) {
        (*left_mm)[k] = out->edge_m[GLS_SIDE_LEFT][k] * 1e3;
        (*right_mm)[k] = out->edge_m[GLS_SIDE_RIGHT][k] * 1e3;
    }
    gls_simulate_output_free(out);
    gls_schedule_free(s);
    return 0;
}

typedef struct {
    double rms_left, rms_right, rms, max_abs, angle_err, closed_max;
    double area_corr, length;
    double area_nrmse;        /* RMS area error / the true peak area */
} accuracy;

static double corr(const double *a, const double *b, size_t n)
{
    double ma = 0, mb = 0;
    for (size_t i = 0; i < n; i++) {
        ma += a[i];
        mb += b[i];
    }
    ma /= (double)n;
    mb /= (double)n;
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < n; i++) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / sqrt(saa * sbb);
}

/* Where the midline lies, across, by the extraction's convention (the
 * principal axis of all frames' gaps, i.e. their width-weighted mean
 * centre), for folds whose edges are at -left p(s) and +right p(s): the
 * centre of the gap is (right - left) p / 2, so the axis lies at
 * sum (right^2 - left^2) / 2 / sum (left + right) times the ratio of the
 * integrals of p^2 and p over the glottis. Zero for symmetric folds. */
static double lens_ratio(const gls_synth_options *o)
{
    double i1 = 0.0, i2 = 0.0;
    for (int i = 0; i < 4000; i++) {
        const double p = gls_synth_profile(o, o->length_px * ((i + 0.5) / 4000.0 - 0.5));
        i1 += p;
        i2 += p * p;
    }
    return i2 / i1;
}

static double axis_offset(double ratio, const double *l, const double *r,
                          size_t n)
{
    double num = 0.0, den = 0.0;
    for (size_t k = 0; k < n; k++) {
        num += 0.5 * (r[k] * r[k] - l[k] * l[k]);
        den += l[k] + r[k];
    }
    return den > 0.0 ? num / den * ratio : 0.0;
}

/* Renders the trajectories with o, encodes with codec (or not, codec < 0),
 * extracts, and compares. Returns 0 on success. */
static int run_case(const char *name, const gls_synth_options *o,
                    const gls_vcodec_type *codec, int quality, const double *lmm, const double *rmm,
                    size_t n, double mm_per_px, accuracy *acc)
{
    double *lp = malloc(n * sizeof *lp), *rp = malloc(n * sizeof *rp);
    for (size_t k = 0; k < n; k++) {
        lp[k] = lmm[k] / mm_per_px;
        rp[k] = rmm[k] / mm_per_px;
    }
    gls_diag d;
    gls_diag_clear(&d);
    gls_clip *clip = NULL;
    gls_status st = gls_synth_render(o, lp, rp, n, &clip, &d);
    if (st != GLS_OK) {
        printf("render %s: %s\n", name, d.message);
        return -1;
    }
    if (codec) {
        char path[512];
        tmp_path(path, sizeof path,
                 codec == gls_vcodec_mpeg4 ? "case.avi" : "case.mkv");
        gls_video_write_options wo = gls_video_write_default_options();
        wo.codec = codec;
        wo.quality = quality;
        st = gls_video_write(path, clip, &wo, NULL, &d);
        gls_clip_free(clip);
        clip = NULL;
        if (st != GLS_OK) {
            printf("write %s: %s\n", name, d.message);
            return -1;
        }
        st = gls_video_read(path, NULL, &clip, &d);
        unlink(path);
        if (st != GLS_OK) {
            printf("read %s: %s\n", name, d.message);
            return -1;
        }
    }
    gls_glottis *g = NULL;
    st = gls_glottis_extract(clip, NULL, &g, &d);
    if (st != GLS_OK) {
        printf("extract %s: %s\n", name, d.message);
        gls_clip_free(clip);
        return -1;
    }
    const gls_glottis_series s = gls_glottis_get_series(g);
    const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
    double el = 0, er = 0, mx = 0, cmax = 0;
    /* The true glottal area: the lens profile integrates to L * I / M,
     * with I, M its mean over the whole length and the medial third. */
    double *area_true = malloc(n * sizeof *area_true);
    double integ = 0.0;
    for (int i = 0; i < 4000; i++) {
        const double sv = o->length_px * ((i + 0.5) / 4000.0 - 0.5);
        integ += gls_synth_profile(o, sv) * o->length_px / 4000.0;
    }
    /* Asymmetric folds: the edges are measured from the principal axis,
     * which lies off the line where the folds meet by delta; in clips of
     * over 4 drift windows (64 frames) the axis is followed through time,
     * so there delta is that of the frames within a window. */
    const double ratio = lens_ratio(o);
    const double delta = axis_offset(ratio, lp, rp, n);
    for (size_t k = 0; k < n; k++) {
        const size_t K = n >= 257 ? 64 : n;
        const size_t k0 = k > K ? k - K : 0, k1 = k + K < n ? k + K + 1 : n;
        const double dk = axis_offset(ratio, lp + k0, rp + k0, k1 - k0);
        const int open = lp[k] + rp[k] > 0.0;
        const double wl = open ? fmax(0.0, lp[k] + dk) : 0.0;
        const double wr = open ? fmax(0.0, rp[k] - dk) : 0.0;
        const double a = s.left_px[k] - wl, b = s.right_px[k] - wr;
        el += a * a;
        er += b * b;
        if (fmax(fabs(a), fabs(b)) > 1.5 && getenv("GLS_DEBUG"))
            printf("  frame %zu: true %.2f %.2f want %.2f %.2f got %.2f %.2f\n", k, lp[k], rp[k], wl, wr, s.left_px[k], s.right_px[k]);
        mx = fmax(mx, fmax(fabs(a), fabs(b)));
        if (lp[k] == 0.0 && rp[k] == 0.0)
            cmax = fmax(cmax, fmax(s.left_px[k], s.right_px[k]));
        area_true[k] = (lp[k] + rp[k]) * integ;
    }
    acc->rms_left = sqrt(el / (double)n);
    acc->rms_right = sqrt(er / (double)n);
    acc->rms = sqrt(0.5 * (el + er) / (double)n);
    acc->max_abs = mx;
    double da = geo->angle_deg - o->tilt_deg;
    acc->angle_err = fabs(da);
    acc->closed_max = cmax;
    acc->area_corr = corr(s.area_px2, area_true, n);
    double ae = 0.0, apeak = 0.0;
    for (size_t k = 0; k < n; k++) {
        ae += (s.area_px2[k] - area_true[k]) * (s.area_px2[k] - area_true[k]);
        apeak = fmax(apeak, area_true[k]);
    }
    acc->area_nrmse = apeak > 0.0 ? sqrt(ae / (double)n) / apeak : 0.0;
    acc->length = geo->length_px;
    printf("case %-26s rms L %.3f R %.3f px (axis %+.3f px), max %.2f px, "
           "angle %+.3f deg (err %.3f), length %.1f px, closed max %.3f px, "
           "area r %.5f (RMS %.3f of peak), drift %.2f px, gap ratio %.3f\n",
           name, acc->rms_left, acc->rms_right, delta, mx, geo->angle_deg,
           acc->angle_err, geo->length_px, cmax, acc->area_corr,
           acc->area_nrmse,
           geo->drift_px, geo->gap_ratio);
    free(area_true);
    gls_glottis_free(g);
    gls_clip_free(clip);
    free(lp);
    free(rp);
    return 0;
}

static void test_accuracy(void)
{
    double *lmm = NULL, *rmm = NULL, *lmm2 = NULL, *rmm2 = NULL;
    size_t n = 0, n2 = 0;
    CHECK(model_traj(4000.0, 0.1, 1.0, &lmm, &rmm, &n) == 0,
          "model trajectory (symmetric): %zu samples", n);
    CHECK(model_traj(4000.0, 0.1, 0.8, &lmm2, &rmm2, &n2) == 0,
          "model trajectory (q_asym 0.8): %zu samples", n2);
    const double mmpx = 0.04; /* 0.72 mm peak -> 18 px */
    struct {
        const char *name;
        double tilt, blur, noise, flicker, vignette, drift_x, drift_y;
        const gls_vcodec_type *codec;
        int quality, asym;
        double tol;   /* px: 0.3 clean and lossless, 1 otherwise; 0.4 for
                         the clean asymmetric clip, whose one-sided openings
                         narrower than about twice the blur never reach the
                         half level and read closed */
    } cases[] = {
        {"clean ffv1", 0, 1.0, 0, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 0, 0.3},
        {"clean ffv1 tilt 23", 23, 1.0, 0, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 0, 0.3},
        {"clean x264-lossless -61", -61, 1.5, 0, 0, 0, 0, 0,
         gls_vcodec_x264_lossless, 0, 0, 0.3},
        {"clean asym tilt 8", 8, 1.0, 0, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 1, 0.4},
        {"noise 6", 5, 1.0, 6, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 0, 1.0},
        {"flicker+vignette", -12, 1.0, 2, 0.15, 0.5, 0, 0, gls_vcodec_ffv1, 0, 0,
         1.0},
        {"drift 10,6 px", 15, 1.0, 2, 0, 0, 10, 6, gls_vcodec_ffv1, 0, 1, 1.0},
        {"drift 3,25 px (along)", 5, 1.0, 2, 0, 0, 3, 25, gls_vcodec_ffv1, 0, 0,
         1.0},
        {"mpeg4 q4", 10, 1.0, 2, 0, 0, 0, 0, gls_vcodec_mpeg4, 4, 0, 1.0},
        {"x264 crf23", -30, 1.0, 2, 0, 0, 0, 0, gls_vcodec_x264, 23, 1, 1.0},
        {"all at once, tilt 40", 40, 1.2, 5, 0.1, 0.4, -8, 5, gls_vcodec_x264,
         23, 1, 1.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gls_synth_options o = gls_synth_default_options();
        o.tilt_deg = cases[i].tilt;
        o.blur_px = cases[i].blur;
        o.noise = cases[i].noise;
        o.flicker = cases[i].flicker;
        o.vignette = cases[i].vignette;
        o.drift_x_px = cases[i].drift_x;
        o.drift_y_px = cases[i].drift_y;
        o.seed = 7 + i;
        if (!gls_vcodec_available(cases[i].codec)) {
            printf("skip %s: no encoder\n", cases[i].name);
            continue;
        }
        accuracy a;
        const int rc = run_case(cases[i].name, &o, cases[i].codec,
                                cases[i].quality, cases[i].asym ? lmm2 : lmm,
                                cases[i].asym ? rmm2 : rmm, n, mmpx, &a);
        CHECK(rc == 0, "%s: extraction ran", cases[i].name);
        if (rc != 0)
            continue;
        CHECK(a.rms_left <= cases[i].tol && a.rms_right <= cases[i].tol,
              "%s: edge RMS error L %.3f R %.3f px <= %.2f px", cases[i].name,
              a.rms_left, a.rms_right, cases[i].tol);
        CHECK(a.angle_err <= 1.0, "%s: midline angle error %.3f deg <= 1",
              cases[i].name, a.angle_err);
        CHECK(a.closed_max <= cases[i].tol + 0.2,
              "%s: closed glottis reads %.3f px (zero within %.1f)",
              cases[i].name, a.closed_max, cases[i].tol + 0.2);
        CHECK(a.area_corr >= 0.995, "%s: glottal area tracks the truth (r = "
              "%.5f >= 0.995)", cases[i].name, a.area_corr);
        /* The measured extent: the lens's tips, narrower than the blur,
         * never reach the half level, about 2 px at each end. */
        CHECK(a.length >= 160.0 * 0.96 && a.length <= 160.0 * 1.01,
              "%s: glottal length %.1f px (160, measured, within -4 %%)",
              cases[i].name, a.length);
    }
    /* What real clips showed: darker tissue beside bright folds,
     * flickering specular highlights, a posterior gap that never closes,
     * low contrast, tilt with drift, lossy H.264, and a static shadow
     * touching the posterior end (beside it, in a fold of tissue: darker
     * than the growth threshold, joined to the gap, but it does not change
     * over the clip, so it is not the glottis), folds lit more at one
     * end than at the other beside a grey gap whose level does not follow
     * them (tissue 110 to 230 along the glottis, gap 70), and tissue lit
     * brightly away from the glottal ends (as beside bagls143's), where
     * the folds' edges beside the gap stay dim: a profile's percentile
     * there is not the folds' level. The thresholds are fractions of one
     * tissue level per frame (glottis_segment.c, tissue_reference), as in
     * the BAGLS-style references, capped per profile at the edge level
     * between the gap and the folds beside it (glottis_locate.c,
     * learn_cap): beside dim folds the threshold is theirs, beside
     * bright ones the frame's, too low for them. Where the folds'
     * lighting changes twofold along the glottis (tissue 110 to 230)
     * that puts the edges 0.35 px off and the area 3.3 % of its peak
     * (0.18 px with a level per profile everywhere, which on the real
     * clips did far worse, docs/results.md, extraction items 7 and 11), so that case
     * allows 0.45 px and 3.5 %; the dim folds beside lit ends measure
     * 0.17 px and 1.2 %, and allow 0.25 px and 2 %. */
    struct {
        const char *name;
        double tilt, shadow, gap, chink, noise, drift_x, drift_y;
        size_t highlights;
        const gls_vcodec_type *codec;
        int quality;
        double tol;
        double end_shadow, ramp, rise;
    } hard[] = {
        {"dark tissue beside folds", 7, 0.6, 25, 0, 2, 0, 0, 0, gls_vcodec_ffv1, 0, 0.5, 0, 0, 0},
        {"flickering highlights", -9, 0, 25, 0, 2, 0, 0, 24, gls_vcodec_ffv1, 0, 0.5, 0, 0, 0},
        {"posterior chink 6 px", 4, 0, 25, 6, 2, 0, 0, 0, gls_vcodec_ffv1, 0, 0.5, 0, 0, 0},
        {"low contrast (gap 110)", 12, 0, 110, 0, 2, 0, 0, 0, gls_vcodec_ffv1, 0, 0.5, 0, 0, 0},
        {"tilt 30 with drift", 30, 0, 25, 0, 2, 8, -5, 0, gls_vcodec_ffv1, 0, 1.0, 0, 0, 0},
        {"all of them, H.264 crf 23", 20, 0.5, 60, 5, 3, 6, 4, 16, gls_vcodec_x264,
         23, 1.0, 0, 0, 0},
        {"static shadow at the end", 6, 0, 25, 0, 2, 0, 0, 0, gls_vcodec_ffv1, 0, 0.5,
         0.65, 0, 0},
        {"static shadow, chink 5 px", -8, 0, 25, 5, 2, 0, 0, 0, gls_vcodec_ffv1, 0,
         0.5, 0.65, 0, 0},
        {"folds lit unevenly, gap 70", 10, 0, 70, 0, 2, 0, 0, 0, gls_vcodec_ffv1, 0,
         0.45, 0, 0.35, 0},
        {"folds dim beside lit ends", -6, 0, 25, 0, 2, 0, 0, 0, gls_vcodec_ffv1, 0,
         0.25, 0, 0, 2.5},
    };
    for (size_t i = 0; i < sizeof hard / sizeof hard[0]; i++) {
        gls_synth_options o = gls_synth_default_options();
        o.tilt_deg = hard[i].tilt;
        o.shadow = hard[i].shadow;
        o.shadow_px = 30.0;
        o.gap = hard[i].gap;
        o.chink_px = hard[i].chink;
        o.noise = hard[i].noise;
        o.drift_x_px = hard[i].drift_x;
        o.drift_y_px = hard[i].drift_y;
        o.highlights = hard[i].highlights;
        o.end_shadow = hard[i].end_shadow;
        o.fold_ramp = hard[i].ramp;
        o.fold_rise = hard[i].rise;
        if (hard[i].rise > 0.0)
            o.tissue = 70.0; /* at the ends 245 from 30 px out */
        o.vignette = 0.3;
        o.flicker = 0.05;
        o.seed = 31 + i;
        if (!gls_vcodec_available(hard[i].codec)) {
            printf("skip %s: no encoder\n", hard[i].name);
            continue;
        }
        accuracy a;
        const int rc = run_case(hard[i].name, &o, hard[i].codec, hard[i].quality,
                                lmm, rmm, n, mmpx, &a);
        CHECK(rc == 0, "%s: extraction ran", hard[i].name);
        if (rc != 0)
            continue;
        CHECK(a.rms_left <= hard[i].tol && a.rms_right <= hard[i].tol,
              "%s: edge RMS error L %.3f R %.3f px <= %.2f px", hard[i].name,
              a.rms_left, a.rms_right, hard[i].tol);
        CHECK(a.angle_err <= 1.0, "%s: midline angle error %.3f deg <= 1",
              hard[i].name, a.angle_err);
        if (hard[i].chink == 0.0)
            CHECK(a.area_corr >= 0.995, "%s: glottal area tracks the truth "
                  "(r = %.5f >= 0.995)", hard[i].name, a.area_corr);
        if (hard[i].end_shadow > 0.0) {
            /* The measured extent: the lens's tips lose about 2 px each
             * (above), the shadow would add 14 px past the posterior end.
             * A chink stays open to the end, where the static glottis
             * keeps a border of 4 px (glottis_static.c's REACH_PX): a
             * shadow touching it may add that much. */
            const double hi = hard[i].chink > 0.0 ? 160.0 + 4.0 + 1.0 : 160.0 * 1.01;
            CHECK(a.length >= 160.0 * 0.96 && a.length <= hi,
                  "%s: glottal length %.1f px (160, measured, within -4 %% "
                  "and %.0f px)", hard[i].name, a.length, hi);
            /* The lost tips cost about 1.5 % of the area; the shadow's
             * static 100 px^2 or so would add as much again. */
            if (hard[i].chink == 0.0)
                CHECK(a.area_nrmse <= 0.025, "%s: glottal area RMS error "
                      "%.3f of the peak <= 0.025", hard[i].name, a.area_nrmse);
        }
        if (hard[i].ramp != 0.0 || hard[i].rise != 0.0) {
            /* Clean and lossless: the area within 3.5 % (a ramp) or 2 %
             * of the peak (1.5 % the tips cost, the rest from the one
             * tissue level per frame beside bright folds, above). */
            const double tol = hard[i].ramp != 0.0 ? 0.035 : 0.02;
            CHECK(a.area_nrmse <= tol, "%s: glottal area RMS error %.3f of "
                  "the peak <= %.3f", hard[i].name, a.area_nrmse, tol);
        }
    }
    free(lmm);
    free(rmm);
    free(lmm2);
    free(rmm2);
}


static void test_small_clip(void)
{
    gls_clip *c = small_clip();
    CHECK(c != NULL, "small synthetic clip rendered");
    if (!c)
        return;
    /* Extraction of the small clip through FFV1 sees the 12-frame cycle. */
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_glottis_extract(c, NULL, &g, &d) == GLS_OK,
          "small clip extracts (%s)", d.message);
    if (g) {
        const gls_glottis_series s = gls_glottis_get_series(g);
        double lt[64], rt[64];
        for (size_t k = 0; k < 64; k++) {
            const double ph = sin(2.0 * M_PI * (double)k / 12.0);
            lt[k] = ph > 0 ? 7.0 * ph : 0.0;
            rt[k] = ph > 0 ? 6.0 * ph : 0.0;
        }
        gls_synth_options so = gls_synth_default_options();
        so.length_px = 80.0;
        const double delta = axis_offset(lens_ratio(&so), lt, rt, 64);
        double e = 0.0;
        for (size_t k = 0; k < s.n; k++) {
            const double want = lt[k] > 0.0 ? lt[k] + delta : 0.0;
            e += (s.left_px[k] - want) * (s.left_px[k] - want);
        }
        e = sqrt(e / (double)s.n);
        CHECK(e < 0.3, "small tilted clip: left edge RMS error %.3f px < 0.3", e);
        /* Calling the steps by hand gives the same as the driver. */
        gls_glottis *h = NULL;
        CHECK(gls_glottis_locate(c, NULL, &h, &d) == GLS_OK, "locate alone");
        CHECK(gls_glottis_finish(h, &d) == GLS_EINVAL,
              "finish before measuring every frame is refused: %s", d.message);
        for (size_t k = 0; k < c->n; k++)
            gls_glottis_measure(h, k);
        CHECK(gls_glottis_finish(h, &d) == GLS_OK, "finish after measuring");
        const gls_glottis_series s2 = gls_glottis_get_series(h);
        CHECK(memcmp(s.left_px, s2.left_px, s.n * sizeof(double)) == 0,
              "plan/measure/finish equals gls_glottis_extract");
        gls_glottis_free(h);
        /* A given midline: the true one (where the folds meet) differs
         * from the fitted principal axis by the asymmetry's offset delta;
         * one moved 2 px to the right (+n) moves 2 px from the right edge
         * to the left; one across the glottis is refused. */
        const double th = 12.0 * M_PI / 180.0;
        const double ux = sin(th), uy = -cos(th), nx = cos(th), ny = sin(th);
        gls_glottis *m0 = NULL;
        for (int shift = 0; shift <= 2; shift += 2) {
            gls_glottis_options mo = gls_glottis_default_options();
            mo.have_midline = 1;
            for (int end = 0; end < 2; end++) {
                const double sv = end ? 40.0 : -40.0;
                mo.midline_x[end] = 47.5 + sv * ux + shift * nx;
                mo.midline_y[end] = 63.5 + sv * uy + shift * ny;
            }
            gls_glottis *m = NULL;
            gls_diag_clear(&d);
            CHECK(gls_glottis_extract(c, &mo, &m, &d) == GLS_OK,
                  "given midline (shift %d px) extracts (%s)", shift, d.message);
            if (!m)
                continue;
            const gls_glottis_series sm = gls_glottis_get_series(m);
            const gls_glottis_series sr =
                shift ? gls_glottis_get_series(m0) : s;
            const double want = shift ? (double)shift : -delta;
            double dl = 0.0, dr = 0.0;
            size_t cnt = 0;
            for (size_t k = 0; k < sm.n; k++) {
                if (sm.right_px[k] < 3.0 || sm.left_px[k] < 3.0)
                    continue; /* the clip at zero would bend the difference */
                dl += sm.left_px[k] - sr.left_px[k];
                dr += sm.right_px[k] - sr.right_px[k];
                cnt++;
            }
            dl /= (double)cnt;
            dr /= (double)cnt;
            CHECK(fabs(dl - want) < 0.1 && fabs(dr + want) < 0.1,
                  "midline %s %d px: left %+.3f px, right %+.3f px (want "
                  "%+.3f)", shift ? "moved" : "given, true, vs fitted", shift,
                  dl, dr, want);
            CHECK(fabs(gls_glottis_get_geometry(m)->angle_deg - 12.0) < 1e-6,
                  "given midline's angle kept: %.6f deg",
                  gls_glottis_get_geometry(m)->angle_deg);
            if (shift)
                gls_glottis_free(m);
            else
                m0 = m;
        }
        gls_glottis_free(m0);
        gls_glottis_options mo = gls_glottis_default_options();
        mo.have_midline = 1;
        mo.midline_x[0] = 47.5 - 30 * nx;
        mo.midline_y[0] = 63.5 - 30 * ny;
        mo.midline_x[1] = 47.5 + 30 * nx;
        mo.midline_y[1] = 63.5 + 30 * ny;
        gls_glottis *m = NULL;
        gls_diag_clear(&d);
        CHECK(gls_glottis_extract(c, &mo, &m, &d) == GLS_ERANGE && !m,
              "a midline across the glottis is refused: %s", d.message);
        mo.midline_x[1] = mo.midline_x[0] + 1.0;
        mo.midline_y[1] = mo.midline_y[0];
        gls_diag_clear(&d);
        CHECK(gls_glottis_extract(c, &mo, &m, &d) == GLS_ERANGE && !m,
              "a midline of two close points is refused: %s", d.message);
    }
    gls_glottis_free(g);
    gls_clip_free(c);
}

static void test_no_glottis(void)
{
    gls_clip *c = small_clip();
    /* No glottis: a still clip, a clip of one frame, flat grey frames. */
    gls_glottis *g = NULL;
    gls_diag d;
    gls_clip *still = NULL;
    gls_clip_alloc(&still, c->width, c->height, 40);
    for (size_t k = 0; k < still->n; k++)
        memcpy(gls_clip_frame(still, k), gls_clip_frame(c, 3),
               c->width * c->height);
    gls_diag_clear(&d);
    gls_status st = gls_glottis_extract(still, NULL, &g, &d);
    CHECK(st == GLS_ENODATA && g == NULL, "still clip: no glottis (%s)",
          d.message);
    gls_synth_options so = gls_synth_default_options();
    so.width = 64;
    so.height = 64;
    so.noise = 4.0;
    so.gap = so.tissue;
    double zl[30] = {0}, zr[30] = {0};
    gls_clip *grey = NULL;
    gls_synth_render(&so, zl, zr, 30, &grey, &d);
    gls_diag_clear(&d);
    st = gls_glottis_extract(grey, NULL, &g, &d);
    CHECK(st == GLS_ENODATA && g == NULL, "noisy grey clip: no glottis (%s)",
          d.message);
    gls_clip *one = NULL;
    gls_clip_alloc(&one, c->width, c->height, 1);
    gls_diag_clear(&d);
    st = gls_glottis_extract(one, NULL, &g, &d);
    CHECK(st == GLS_ENODATA, "one frame: refused (%s)", d.message);
    gls_glottis_options go = gls_glottis_default_options();
    go.have_roi = 1;
    go.roi_x = 90;
    go.roi_y = 0;
    go.roi_w = 20;
    go.roi_h = 20;
    gls_diag_clear(&d);
    st = gls_glottis_extract(c, &go, &g, &d);
    CHECK(st == GLS_ERANGE, "ROI outside the frame: refused (%s)", d.message);
    go.roi_x = 0;
    go.roi_w = 30;
    go.roi_h = 30;
    gls_diag_clear(&d);
    st = gls_glottis_extract(c, &go, &g, &d);
    CHECK(st == GLS_ENODATA, "ROI away from the glottis: none found (%s)",
          d.message);
    gls_clip_free(one);
    gls_clip_free(grey);
    gls_clip_free(still);
    gls_clip_free(c);
}

/* Period (frames) of x by the first autocorrelation peak after the first
 * zero crossing. */
static double acf_period(const double *x, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m += x[i];
    m /= (double)n;
    double best = -1.0, r0 = 0.0;
    size_t lag_best = 0;
    int crossed = 0;
    for (size_t i = 0; i < n; i++)
        r0 += (x[i] - m) * (x[i] - m);
    for (size_t lag = 1; lag < n / 2; lag++) {
        double r = 0.0;
        for (size_t i = 0; i + lag < n; i++)
            r += (x[i] - m) * (x[i + lag] - m);
        r /= r0;
        if (r < 0.0)
            crossed = 1;
        if (crossed && r > best) {
            best = r;
            lag_best = lag;
        }
    }
    return (double)lag_best;
}

/* A real clip without a glottis is refused with one line: its first
 * frame frozen (a dark elongated gap whose size never changes), and a
 * region of the frame that holds no glottis (the upper corners, tissue
 * and vignetted edge; the BAGLS 0 glottis is in the centre). */
static void real_refusals(const gls_clip *c)
{
    gls_clip *still = NULL;
    gls_diag d;
    if (gls_clip_alloc(&still, c->width, c->height, c->n) != GLS_OK)
        return;
    for (size_t k = 0; k < still->n; k++)
        memcpy(gls_clip_frame(still, k), gls_clip_frame(c, 0),
               c->width * c->height);
    gls_glottis *g = NULL;
    gls_diag_clear(&d);
    gls_status st = gls_glottis_extract(still, NULL, &g, &d);
    CHECK(st == GLS_ENODATA && g == NULL && strchr(d.message, '\n') == NULL &&
              strstr(d.message, "no glottis") != NULL,
          "BAGLS 0 frozen at its first frame: refused in one line (%s)",
          d.message);
    gls_glottis_free(g);
    gls_clip_free(still);
    const size_t side = c->width / 4;
    for (int corner = 0; corner < 2; corner++) {
        gls_glottis_options o = gls_glottis_default_options();
        o.have_roi = 1;
        o.roi_x = corner ? c->width - side : 0;
        o.roi_y = 0;
        o.roi_w = side;
        o.roi_h = side;
        g = NULL;
        gls_diag_clear(&d);
        st = gls_glottis_extract(c, &o, &g, &d);
        CHECK(st == GLS_ENODATA && g == NULL && strchr(d.message, '\n') == NULL,
              "BAGLS 0, a corner without the glottis: refused in one line (%s)",
              d.message);
        gls_glottis_free(g);
    }
}

static void test_real_clips(void)
{
    const char *clips[] = {"openhsv_oscillating_vocal_folds.mp4", "bagls_0.mp4",
                           "bagls_42.mp4", "openhsv_segmentation_mask.mp4"};
    for (size_t i = 0; i < sizeof clips / sizeof clips[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/video/%s", GLS_SHARED_DATA, clips[i]);
        if (access(path, R_OK) != 0) {
            printf("skip %s: not found beside the checkout\n", clips[i]);
            continue;
        }
        gls_clip *c = NULL;
        gls_diag d;
        gls_diag_clear(&d);
        gls_status st = gls_video_read(path, NULL, &c, &d);
        CHECK(st == GLS_OK, "real clip %s decodes: %zu frames %zux%zu, %s, "
              "container %.3g fps (%s)", clips[i], c ? c->n : 0,
              c ? c->width : 0, c ? c->height : 0,
              c && c->colour ? "colour" : "grey", c ? c->fps_container : 0.0,
              d.message);
        if (st != GLS_OK)
            continue;
        gls_glottis *g = NULL;
        st = gls_glottis_extract(c, NULL, &g, &d);
        CHECK(st == GLS_OK, "real clip %s: extraction runs (%s)", clips[i],
              d.message);
        if (st == GLS_OK) {
            const gls_glottis_series s = gls_glottis_get_series(g);
            const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
            double amax = 0.0, amin = INFINITY;
            for (size_t k = 0; k < s.n; k++) {
                amax = fmax(amax, s.area_px2[k]);
                amin = fmin(amin, s.area_px2[k]);
            }
            printf("real %s: angle %.2f deg, length %.1f px, area %.0f..%.0f "
                   "px^2, open %zu/%zu frames, bright gap %d, period %.0f "
                   "frames\n", clips[i], geo->angle_deg, geo->length_px, amin,
                   amax, geo->open_frames, s.n, geo->bright_gap,
                   acf_period(s.area_px2, s.n));
            if (i == 0) {
                /* By eye (its kymogram and overlays): 7 cycles in 47
                 * frames, the glottis widest near frames 2, 9, 16, 22, 29,
                 * 36 and 43: a period of 6.8 frames. */
                const double p = acf_period(s.area_px2, s.n);
                CHECK(p >= 6.0 && p <= 7.5, "OpenHSV glottal area is periodic: "
                      "%.0f frames (by eye 6.8)", p);
                size_t peaks = 0;
                for (size_t k = 1; k + 1 < s.n; k++)
                    if (s.area_px2[k] > s.area_px2[k - 1] &&
                        s.area_px2[k] >= s.area_px2[k + 1] &&
                        s.area_px2[k] > 0.5 * (amax + amin))
                        peaks++;
                CHECK(peaks == 7, "OpenHSV: %zu area peaks in 47 frames (by "
                      "eye 7)", peaks);
                CHECK(fabs(geo->angle_deg - 18.0) < 5.0,
                      "OpenHSV: midline tilted %.1f deg (by eye about 18)",
                      geo->angle_deg);
                CHECK(c->colour, "OpenHSV clip seen as colour");
            }
            if (i == 3)
                CHECK(geo->bright_gap, "the segmentation mask is a bright gap");
            if (i == 1)
                real_refusals(c);
            /* By eye in the overlays: BAGLS 0 near vertical, leaning a
             * little clockwise; BAGLS 42 a spindle leaning about 20 deg. */
            if (i == 1)
                CHECK(geo->angle_deg > 0.0 && geo->angle_deg < 12.0,
                      "BAGLS 0: midline %.1f deg (by eye 0-12)", geo->angle_deg);
            if (i == 2)
                CHECK(geo->angle_deg > 12.0 && geo->angle_deg < 28.0,
                      "BAGLS 42: midline %.1f deg (by eye 12-28)",
                      geo->angle_deg);
        }
        gls_glottis_free(g);
        gls_clip_free(c);
    }
}

/* One grey level darker, or 5 % less gain, is not a different glottis:
 * on a real clip the midline turns by less than 0.5 degrees and the edge
 * distances move by less than 0.3 px (RMS over the frames). Returns 77
 * (skip) when the clip is absent. */
static int test_stability(void)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/video/bagls_0.mp4", GLS_SHARED_DATA);
    if (access(path, R_OK) != 0) {
        printf("skip: %s not found beside the checkout\n", path);
        return 77;
    }
    gls_clip *c = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_video_read(path, NULL, &c, &d) == GLS_OK, "bagls_0 decodes (%s)",
          d.message);
    if (!c)
        return tu_finish();
    gls_glottis *g0 = NULL;
    CHECK(gls_glottis_extract(c, NULL, &g0, &d) == GLS_OK,
          "bagls_0 extracts (%s)", d.message);
    const size_t npx = c->n * c->width * c->height;
    gls_clip *p = NULL;
    gls_clip_alloc(&p, c->width, c->height, c->n);
    for (int how = 0; how < 3 && g0 && p; how++) {
        const char *what[3] = {"one grey level darker", "gain -5 %",
                               "gain +5 %"};
        for (size_t i = 0; i < npx; i++) {
            const double v = c->data[i];
            const double q = how == 0 ? v - 1.0 : how == 1 ? 0.95 * v : 1.05 * v;
            p->data[i] = (uint8_t)fmin(255.0, fmax(0.0, nearbyint(q)));
        }
        gls_glottis *g1 = NULL;
        gls_diag_clear(&d);
        CHECK(gls_glottis_extract(p, NULL, &g1, &d) == GLS_OK,
              "bagls_0 %s extracts (%s)", what[how], d.message);
        if (!g1)
            continue;
        const gls_glottis_series a = gls_glottis_get_series(g0);
        const gls_glottis_series b = gls_glottis_get_series(g1);
        double el = 0.0, er = 0.0;
        for (size_t k = 0; k < a.n; k++) {
            el += (a.left_px[k] - b.left_px[k]) * (a.left_px[k] - b.left_px[k]);
            er += (a.right_px[k] - b.right_px[k]) * (a.right_px[k] - b.right_px[k]);
        }
        el = sqrt(el / (double)a.n);
        er = sqrt(er / (double)a.n);
        const double da = fabs(gls_glottis_get_geometry(g0)->angle_deg -
                               gls_glottis_get_geometry(g1)->angle_deg);
        CHECK(da < 0.5, "bagls_0 %s: midline turns %.3f deg (< 0.5)", what[how],
              da);
        CHECK(el < 0.3 && er < 0.3, "bagls_0 %s: edges move %.3f / %.3f px "
              "RMS (< 0.3)", what[how], el, er);
        gls_glottis_free(g1);
    }
    gls_clip_free(p);
    gls_glottis_free(g0);
    gls_clip_free(c);
    return tu_finish();
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "stability") == 0)
        return test_stability();
    snprintf(tmpdir, sizeof tmpdir, "/tmp/gls_test_glottis_XXXXXX");
    if (!mkdtemp(tmpdir)) {
        printf("cannot make a temporary directory\n");
        return 1;
    }
    test_small_clip();
    test_no_glottis();
    test_real_clips();
    test_accuracy();
    rmdir(tmpdir);
    return tu_finish();
}
