/* Video decoding, the synthetic-video generator and the glottis
 * extraction: edges of known trajectories recovered from rendered videos
 * (clean, noisy, flickering, vignetted, drifting, lossy, tilted), the
 * midline's angle, closure, every bad input, and the real clips. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>

#include "glissando/glottis.h"
#include "glissando/simulate.h"
#include "glissando/synthvideo.h"
#include "glissando/video.h"
#include "testutil.h"

static char tmpdir[256];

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

/* Renders the trajectories with o, encodes with codec (or not, NULL),
 * extracts, and compares. Returns 0 on success. */
static int run_case(const char *name, const gls_synth_options *o,
                    const gls_vcodec_type *codec,
                    int quality, const double *lmm, const double *rmm,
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
    for (size_t k = 0; k < n; k++) {
        const double a = s.left_px[k] - lp[k], b = s.right_px[k] - rp[k];
        el += a * a;
        er += b * b;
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
    acc->length = geo->length_px;
    printf("case %-26s rms L %.3f R %.3f px, max %.2f px, angle %+.3f deg "
           "(err %.3f), length %.1f px, closed max %.3f px, area r %.5f, "
           "drift %.2f px, gap ratio %.3f\n",
           name, acc->rms_left, acc->rms_right, mx, geo->angle_deg,
           acc->angle_err, geo->length_px, cmax, acc->area_corr,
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
        double tol;
    } cases[] = {
        {"clean ffv1", 0, 1.0, 0, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 0, 0.3},
        {"clean ffv1 tilt 23", 23, 1.0, 0, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 0, 0.3},
        {"clean x264-lossless -61", -61, 1.5, 0, 0, 0, 0, 0,
         gls_vcodec_x264_lossless, 0, 0, 0.3},
        {"clean asym tilt 8", 8, 1.0, 0, 0, 0, 0, 0, gls_vcodec_ffv1, 0, 1, 0.3},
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
              "%s: edge RMS error L %.3f R %.3f px <= %.1f px", cases[i].name,
              a.rms_left, a.rms_right, cases[i].tol);
        CHECK(a.angle_err <= 1.0, "%s: midline angle error %.3f deg <= 1",
              cases[i].name, a.angle_err);
        CHECK(a.closed_max <= cases[i].tol + 0.2,
              "%s: closed glottis reads %.3f px (zero within %.1f)",
              cases[i].name, a.closed_max, cases[i].tol + 0.2);
        CHECK(a.area_corr >= 0.995, "%s: glottal area tracks the truth (r = "
              "%.5f >= 0.995)", cases[i].name, a.area_corr);
        CHECK(fabs(a.length - 160.0) <= 3.2, "%s: glottal length %.1f px "
              "(160 within 2 %%)", cases[i].name, a.length);
    }
    free(lmm);
    free(rmm);
    free(lmm2);
    free(rmm2);
}


static int write_bytes(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return -1;
    const size_t w = fwrite(data, 1, n, fp);
    return fclose(fp) == 0 && w == n ? 0 : -1;
}

static void *read_bytes(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    const long sz = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    void *buf = malloc((size_t)sz + 1);
    *n = fread(buf, 1, (size_t)sz, fp);
    fclose(fp);
    return buf;
}

/* A small oscillating clip: 64 frames of 96 x 128, a 12-frame cycle. */
static gls_clip *small_clip(void)
{
    gls_synth_options o = gls_synth_default_options();
    o.width = 96;
    o.height = 128;
    o.centre_x_px = 47.5;
    o.centre_y_px = 63.5;
    o.length_px = 80.0;
    o.tilt_deg = 12.0;
    double l[64], r[64];
    for (int k = 0; k < 64; k++) {
        const double ph = sin(2.0 * M_PI * k / 12.0);
        l[k] = ph > 0 ? 7.0 * ph : 0.0;
        r[k] = ph > 0 ? 6.0 * ph : 0.0;
    }
    gls_clip *c = NULL;
    gls_diag d;
    gls_synth_render(&o, l, r, 64, &c, &d);
    return c;
}

static double mean_abs_diff(const gls_clip *a, const gls_clip *b)
{
    double s = 0.0;
    const size_t n = a->n * a->width * a->height;
    for (size_t i = 0; i < n; i++)
        s += fabs((double)a->data[i] - (double)b->data[i]);
    return s / (double)n;
}

/* Number of entries in folder dir (besides . and ..). */
static size_t count_entries(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "ls -A '%s' | wc -l", dir);
    FILE *fp = popen(cmd, "r");
    unsigned long n = 0;
    if (fp) {
        if (fscanf(fp, "%lu", &n) != 1)
            n = 0;
        pclose(fp);
    }
    return (size_t)n;
}

/* Removes the images 1..n of a printf pattern. */
static void unlink_images(const char *pattern, size_t n)
{
    for (size_t k = 1; k <= n; k++) {
        char f[600];
        snprintf(f, sizeof f, pattern, (int)k);
        unlink(f);
    }
}

/* Writes c with codec to name (in the temporary folder) at fps, reads it
 * back and compares: frames equal for a lossless codec, within 3 grey
 * levels on average for a lossy one; the stated rate is want_fps. */
static void round_trip(const gls_clip *c, const gls_vcodec_type *codec,
                       const char *name, double fps, double want_fps)
{
    char path[512];
    tmp_path(path, sizeof path, name);
    gls_video_write_options wo = gls_video_write_default_options();
    wo.codec = codec;
    wo.fps = fps;
    gls_diag d;
    gls_diag_clear(&d);
    double stored = 0.0;
    gls_status st = gls_video_write(path, c, &wo, &stored, &d);
    CHECK(st == GLS_OK, "%s: %s written (%s)", codec->name, name, d.message);
    gls_clip *b = NULL;
    st = gls_video_read(path, NULL, &b, &d);
    CHECK(st == GLS_OK && b && b->n == c->n && b->width == c->width &&
              b->height == c->height,
          "%s read back: %zu frames %zux%zu (%s)", name, b ? b->n : 0,
          b ? b->width : 0, b ? b->height : 0, d.message);
    if (st == GLS_OK && b->n == c->n) {
        const double mad = mean_abs_diff(b, c);
        if (codec->lossless)
            CHECK(mad == 0.0, "%s is lossless (mean |diff| %.3g)", name, mad);
        else
            CHECK(mad < 3.0, "%s is close (mean |diff| %.3f grey levels < 3)",
                  name, mad);
        if (want_fps > 0.0)
            CHECK(fabs(b->fps_container - want_fps) < 1e-3 * want_fps &&
                      fabs(stored - want_fps) < 1e-3 * want_fps,
                  "%s: container states %.6g fps, writer said %.6g (want "
                  "%.6g)", name, b->fps_container, stored, want_fps);
        CHECK(!b->colour, "%s: greyscale source seen as grey", name);
    }
    gls_clip_free(b);
    if (strchr(path, '%'))
        unlink_images(path, c->n);
    else
        unlink(path);
}

/* Every codec of the table, written in its usual container and read back,
 * as GSL's test runs every stepper. */
static void test_codec_table(const gls_clip *c)
{
    const size_t n = gls_vcodec_type_count();
    CHECK(n >= 6 && gls_vcodec_type_at(n) == NULL, "%zu codecs in the table",
          n);
    for (size_t i = 0; i < n; i++) {
        const gls_vcodec_type *t = gls_vcodec_type_at(i);
        const gls_vcodec_type *p = NULL;
        CHECK(gls_vcodec_parse(t->name, &p) == GLS_OK && p == t,
              "'%s' parses to its entry", t->name);
        if (!gls_vcodec_available(t)) {
            printf("skip %s: this FFmpeg has no %s encoder\n", t->name,
                   t->encoder);
            continue;
        }
        char name[64];
        snprintf(name, sizeof name, "table_%s%s", t->name, t->extension);
        round_trip(c, t, name, 2000.0, 0.0);
        if (t->quality_option) {
            /* The far ends of the quality range are taken, beyond refused. */
            gls_video_write_options wo = gls_video_write_default_options();
            wo.codec = t;
            char path[512];
            snprintf(name, sizeof name, "q_%s%s", t->name, t->extension);
            tmp_path(path, sizeof path, name);
            gls_diag d;
            gls_diag_clear(&d);
            wo.quality = t->quality_max;
            CHECK(gls_video_write(path, c, &wo, NULL, &d) == GLS_OK,
                  "%s at quality %d (%s)", t->name, wo.quality, d.message);
            unlink(path);
            wo.quality = t->quality_max + 1;
            CHECK(gls_video_write(path, c, &wo, NULL, &d) == GLS_ERANGE &&
                      access(path, F_OK) != 0,
                  "%s at quality %d refused, nothing written: %s", t->name,
                  wo.quality, d.message);
        }
    }
    const gls_vcodec_type *p = gls_vcodec_ffv1;
    CHECK(gls_vcodec_parse("h265", &p) == GLS_EINVAL && p == gls_vcodec_ffv1,
          "an unknown codec name is refused, the codec kept");
    CHECK(!gls_vcodec_available(NULL), "no codec, no encoder");
}

/* Containers and their clocks; image sequences by pattern and glob. */
static void test_containers(const gls_clip *c)
{
    struct {
        const char *file;
        const gls_vcodec_type *codec;
        double fps, want_fps;
    } t[] = {
        {"rt_ffv1.mkv", gls_vcodec_ffv1, 4000, 1000},
        {"rt_ffv1.avi", gls_vcodec_ffv1, 4000, 600},
        {"rt_png.avi", gls_vcodec_png, 500, 500},
        {"rt_x264q0.mkv", gls_vcodec_x264_lossless, 4000, 1000},
        {"rt_x264q0.mp4", gls_vcodec_x264_lossless, 4000, 4000},
        {"rt_x264.mp4", gls_vcodec_x264, 3704, 3704},
        {"rt_mpeg4.mp4", gls_vcodec_mpeg4, 2000, 2000},
        {"rt_ffv1_30.mkv", gls_vcodec_ffv1, 30, 30},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        if (!gls_vcodec_available(t[i].codec)) {
            printf("skip %s: no encoder\n", t[i].file);
            continue;
        }
        round_trip(c, t[i].codec, t[i].file, t[i].fps, t[i].want_fps);
    }
    /* Image sequences: PNG and TIFF by printf pattern and by glob. */
    const char *pat[2] = {"seq_%04d.png", "seq_%03d.tif"};
    const gls_vcodec_type *const pc[2] = {gls_vcodec_png, gls_vcodec_tiff};
    const char *glob[2] = {"seq_*.png", "seq_*.tif"};
    for (int i = 0; i < 2; i++) {
        char path[512], gpath[512];
        tmp_path(path, sizeof path, pat[i]);
        tmp_path(gpath, sizeof gpath, glob[i]);
        gls_video_write_options wo = gls_video_write_default_options();
        wo.codec = pc[i];
        gls_diag d;
        gls_diag_clear(&d);
        const size_t before = count_entries(tmpdir);
        gls_status st = gls_video_write(path, c, &wo, NULL, &d);
        CHECK(st == GLS_OK && count_entries(tmpdir) == before + c->n,
              "image sequence %s written, %zu files and no temporary folder "
              "left (%s)", pat[i], count_entries(tmpdir) - before, d.message);
        for (int how = 0; how < 2; how++) {
            gls_clip *b = NULL;
            st = gls_video_read(how ? gpath : path, NULL, &b, &d);
            CHECK(st == GLS_OK && b && b->n == c->n && mean_abs_diff(b, c) == 0.0,
                  "image sequence %s read %s: %zu frames, lossless (%s)",
                  how ? glob[i] : pat[i], how ? "by glob" : "by pattern",
                  b ? b->n : 0, d.message);
            gls_clip_free(b);
        }
        unlink_images(path, c->n);
    }
}

/* Failed writes leave nothing behind; bad requests are refused first. */
static void test_write_failures(const gls_clip *c)
{
    char dir[512], path[600];
    tmp_path(dir, sizeof dir, "fail");
    mkdir(dir, 0755);
    gls_video_write_options wo = gls_video_write_default_options();
    gls_diag d;
    struct {
        const char *name;
        const gls_vcodec_type *codec;
        double fps;
        gls_status want;
    } t[] = {
        {"zero_fps.mkv", gls_vcodec_ffv1, 0.0, GLS_ERANGE},
        {"unknown.xyz", gls_vcodec_ffv1, 100.0, GLS_EUNSUPPORTED},
        {"one.png", gls_vcodec_png, 100.0, GLS_ERANGE}, /* 64 frames */
        {"two_%d_%d.png", gls_vcodec_png, 100.0, GLS_ERANGE},
        {"ffv1.mp4", gls_vcodec_ffv1, 100.0, GLS_EUNSUPPORTED},
        {"no/such/dir/x.mkv", gls_vcodec_ffv1, 100.0, GLS_EIO},
        {"no/such/dir/f_%03d.png", gls_vcodec_png, 100.0, GLS_EIO},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, t[i].name);
        wo.codec = t[i].codec;
        wo.fps = t[i].fps;
        gls_diag_clear(&d);
        const gls_status st = gls_video_write(path, c, &wo, NULL, &d);
        CHECK(st == t[i].want && d.message[0] && count_entries(dir) == 0,
              "%s refused (status %d, want %d), folder left empty: %s",
              t[i].name, (int)st, (int)t[i].want, d.message);
    }
    rmdir(dir);
}

/* Masks: white on black, as a PNG sequence and as FFV1, bit-exact. */
static void test_masks(const gls_clip *c)
{
    gls_clip *m = NULL;
    CHECK(gls_clip_alloc(&m, c->width, c->height, c->n) == GLS_OK,
          "mask clip allocated");
    if (!m)
        return;
    for (size_t i = 0; i < c->n * c->width * c->height; i++)
        m->data[i] = c->data[i] < 60 ? 255 : 0; /* the dark gap */
    const char *names[] = {"mask_%04d.png", "mask.mkv", "mask.avi"};
    for (int i = 0; i < 3; i++) {
        char path[512];
        tmp_path(path, sizeof path, names[i]);
        gls_diag d;
        gls_diag_clear(&d);
        double stored = 0.0;
        gls_status st = gls_video_write_mask(path, m, 4000.0, &stored, &d);
        CHECK(st == GLS_OK, "mask %s written (%s)", names[i], d.message);
        gls_clip *b = NULL;
        st = gls_video_read(path, NULL, &b, &d);
        CHECK(st == GLS_OK && b && b->n == m->n &&
                  memcmp(b->data, m->data, m->n * m->width * m->height) == 0,
              "mask %s read back bit-exactly (%s)", names[i], d.message);
        if (b && strchr(path, '%') == NULL)
            CHECK(fabs(stored - b->fps_container) < 1e-6 * stored,
                  "mask %s: stated rate %.6g as the writer said", names[i],
                  b->fps_container);
        gls_clip_free(b);
        if (strchr(path, '%'))
            unlink_images(path, m->n);
        else
            unlink(path);
    }
    const char *bad[] = {"mask.mp4", "mask.png", "mask_%04d.jpg"};
    for (int i = 0; i < 3; i++) {
        char path[512];
        tmp_path(path, sizeof path, bad[i]);
        gls_diag d;
        gls_diag_clear(&d);
        CHECK(gls_video_write_mask(path, m, 4000.0, NULL, &d) == GLS_EINVAL &&
                  access(path, F_OK) != 0,
              "mask name %s refused: %s", bad[i], d.message);
    }
    gls_clip_free(m);
}

/* FFmpeg's messages: quoted only once the program captures them. */
static void test_log_capture(void)
{
    char path[512];
    tmp_path(path, sizeof path, "garbage.mkv");
    unsigned char junk[2048];
    for (size_t i = 0; i < sizeof junk; i++)
        junk[i] = (unsigned char)(i * 37u + 11u);
    junk[0] = 0x1a; /* an EBML start, so that Matroska tries and fails */
    junk[1] = 0x45;
    junk[2] = 0xdf;
    junk[3] = 0xa3;
    write_bytes(path, junk, sizeof junk);
    gls_clip *c = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_video_read(path, NULL, &c, &d);
    CHECK(st != GLS_OK && c == NULL && d.message[0] &&
              strchr(d.message, '\n') == NULL,
          "garbage Matroska refused in one line: %s", d.message);
    unlink(path);
}

static void test_round_trips(void)
{
    gls_clip *c = small_clip();
    CHECK(c != NULL, "small synthetic clip rendered");
    if (!c)
        return;
    test_codec_table(c);
    test_containers(c);
    test_write_failures(c);
    test_masks(c);
    /* Extraction of the small clip through FFV1 sees the 12-frame cycle. */
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_glottis_extract(c, NULL, &g, &d) == GLS_OK,
          "small clip extracts (%s)", d.message);
    if (g) {
        const gls_glottis_series s = gls_glottis_get_series(g);
        double e = 0.0;
        for (size_t k = 0; k < s.n; k++) {
            const double ph = sin(2.0 * M_PI * (double)k / 12.0);
            const double want = ph > 0 ? 7.0 * ph : 0.0;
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
        /* A given midline: the true one gives the same edges; one moved 2
         * px to the right (+n) moves 2 px from the right edge to the left;
         * one across the glottis is refused. */
        const double th = 12.0 * M_PI / 180.0;
        const double ux = sin(th), uy = -cos(th), nx = cos(th), ny = sin(th);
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
            double dl = 0.0, dr = 0.0;
            size_t cnt = 0;
            for (size_t k = 0; k < sm.n; k++) {
                if (sm.right_px[k] < 3.0 || sm.left_px[k] < 3.0)
                    continue; /* the clip at zero would bend the difference */
                dl += sm.left_px[k] - s.left_px[k];
                dr += sm.right_px[k] - s.right_px[k];
                cnt++;
            }
            dl /= (double)cnt;
            dr /= (double)cnt;
            CHECK(fabs(dl - shift) < 0.1 && fabs(dr + shift) < 0.1,
                  "midline moved %d px: left %+.3f px, right %+.3f px", shift,
                  dl, dr);
            CHECK(fabs(gls_glottis_get_geometry(m)->angle_deg - 12.0) < 1e-6,
                  "given midline's angle kept: %.6f deg",
                  gls_glottis_get_geometry(m)->angle_deg);
            gls_glottis_free(m);
        }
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

/* An AVI file with a raw video stream and no frames. */
static int write_zero_frames(const char *path)
{
    AVFormatContext *oc = NULL;
    if (avformat_alloc_output_context2(&oc, NULL, "avi", path) < 0)
        return -1;
    AVStream *st = avformat_new_stream(oc, NULL);
    st->codecpar->codec_type = AVMEDIA_TYPE_VIDEO;
    st->codecpar->codec_id = AV_CODEC_ID_RAWVIDEO;
    st->codecpar->width = 64;
    st->codecpar->height = 64;
    st->codecpar->format = AV_PIX_FMT_GRAY8;
    st->time_base = (AVRational){1, 100};
    int rc = avio_open(&oc->pb, path, AVIO_FLAG_WRITE);
    if (rc >= 0)
        rc = avformat_write_header(oc, NULL);
    if (rc >= 0)
        rc = av_write_trailer(oc);
    avio_closep(&oc->pb);
    avformat_free_context(oc);
    return rc < 0 ? -1 : 0;
}

static void expect_read_error(const char *what, const char *path,
                              gls_status want)
{
    gls_clip *c = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_video_read(path, NULL, &c, &d);
    CHECK(st == want && c == NULL && d.message[0] != '\0',
          "%s: %s (status %d, want %d): %s", what, gls_strerror(st), (int)st,
          (int)want, d.message);
    gls_clip_free(c);
}

static void test_bad_input(void)
{
    char path[512], good[512];
    tmp_path(path, sizeof path, "missing.avi");
    expect_read_error("missing file", path, GLS_EIO);
    tmp_path(path, sizeof path, "empty.mkv");
    write_bytes(path, "", 0);
    expect_read_error("empty file", path, GLS_ENODATA);
    unlink(path);
    tmp_path(path, sizeof path, "garbage.mp4");
    char junk[4096];
    for (size_t i = 0; i < sizeof junk; i++)
        junk[i] = (char)((i * 7919u + 13u) % 251u);
    write_bytes(path, junk, sizeof junk);
    expect_read_error("garbage bytes", path, GLS_EFORMAT);
    unlink(path);
    tmp_path(path, sizeof path, "nomatch_%04d.png");
    expect_read_error("pattern matching nothing", path, GLS_EIO);
    tmp_path(path, sizeof path, "zero.avi");
    CHECK(write_zero_frames(path) == 0, "zero-frame AVI written");
    expect_read_error("zero frames", path, GLS_ENODATA);
    unlink(path);

    /* Truncated and corrupted copies of a good FFV1 AVI and MP4. */
    gls_clip *c = small_clip();
    const char *kinds[2] = {"good.avi", "good.mp4"};
    const gls_vcodec_type *const kc[2] = {gls_vcodec_ffv1, gls_vcodec_x264_lossless};
    for (int kind = 0; kind < 2; kind++) {
        tmp_path(good, sizeof good, kinds[kind]);
        gls_video_write_options wo = gls_video_write_default_options();
        wo.codec = kc[kind];
        gls_diag d;
        gls_video_write(good, c, &wo, NULL, &d);
        size_t n = 0;
        unsigned char *bytes = read_bytes(good, &n);
        CHECK(bytes && n > 1000, "%s: %zu bytes", kinds[kind], n);
        if (!bytes)
            continue;
        char name[64];
        snprintf(name, sizeof name, "trunc_%s", kinds[kind]);
        tmp_path(path, sizeof path, name);
        write_bytes(path, bytes, n / 2);
        expect_read_error(name, path, GLS_EFORMAT);
        unlink(path);
        /* Overwrite a stretch in the middle of the frame data. */
        unsigned char *bad = malloc(n);
        memcpy(bad, bytes, n);
        for (size_t i = n / 2; i < n / 2 + 600 && i < n; i++)
            bad[i] = (unsigned char)(i * 31u);
        snprintf(name, sizeof name, "corrupt_%s", kinds[kind]);
        tmp_path(path, sizeof path, name);
        write_bytes(path, bad, n);
        expect_read_error(name, path, GLS_EFORMAT);
        unlink(path);
        if (kind == 0) {
            /* An AVI whose codec tag no decoder knows. */
            memcpy(bad, bytes, n);
            size_t hits = 0;
            for (size_t i = 0; i + 4 <= n && i < 4096; i++)
                if (memcmp(bad + i, "FFV1", 4) == 0) {
                    memcpy(bad + i, "QQZ9", 4);
                    hits++;
                }
            tmp_path(path, sizeof path, "unsupported.avi");
            write_bytes(path, bad, n);
            CHECK(hits > 0, "FFV1 tag replaced %zu times", hits);
            expect_read_error("unsupported codec", path, GLS_EUNSUPPORTED);
            unlink(path);
        }
        free(bad);
        free(bytes);
        unlink(good);
    }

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

static void test_real_clips(void)
{
    const char *clips[] = {"openhsv_oscillating_vocal_folds.mp4", "bagls_0.mp4",
                           "bagls_42.mp4", "openhsv_segmentation_mask.mp4"};
    for (size_t i = 0; i < sizeof clips / sizeof clips[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/video/%s", GLS_SHARED_DATA, clips[i]);
        if (!tu_have_real(path, clips[i]))
            continue;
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

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/gls_test_video_XXXXXX");
    if (!mkdtemp(tmpdir)) {
        printf("cannot make a temporary directory\n");
        return 1;
    }
    gls_video_log_capture();
    test_log_capture();
    test_round_trips();
    test_bad_input();
    test_real_clips();
    test_accuracy();
    rmdir(tmpdir);
    return tu_finish();
}
