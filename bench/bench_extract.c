/* Extraction speed on 256 x 256 video, one core: frames per second of the
 * per-frame measurement, of the whole extraction (locate + measure +
 * finish), and of decoding (FFV1, lossless and lossy H.264), on a
 * synthetic clip with noise (a model pitch raise, 4000 fps). Aim: at
 * least 4000 frames/s for the extraction. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "glissando/glottis.h"
#include "glissando/synthvideo.h"
#include "glissando/video.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    const size_t n = argc > 1 ? (size_t)atol(argv[1]) : 4000;
    /* Edges: a 150-250 Hz glide at 4000 fps, 18 px peak, closed 40 %. */
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    double ph = 0.0;
    for (size_t k = 0; k < n; k++) {
        const double f = 150.0 + 100.0 * (double)k / (double)n;
        ph += 2.0 * M_PI * f / 4000.0;
        const double v = sin(ph) + 0.3;
        l[k] = v > 0 ? 14.0 * v : 0.0;
        r[k] = v > 0 ? 13.0 * v : 0.0;
    }
    gls_synth_options o = gls_synth_default_options();
    o.noise = 4.0;
    o.tilt_deg = 15.0;
    gls_clip *c = NULL;
    gls_diag d;
    double t0 = now_s();
    if (gls_synth_render(&o, l, r, n, &c, &d) != GLS_OK) {
        printf("render failed: %s\n", d.message);
        return 1;
    }
    const double t_render = now_s() - t0;
    printf("clip: %zu frames 256x256, rendered in %.2f s (%.0f frames/s)\n", n,
           t_render, (double)n / t_render);

    gls_glottis *g = NULL;
    double best_measure = INFINITY, best_total = INFINITY, t_loc = 0, t_fin = 0;
    for (int rep = 0; rep < 3; rep++) {
        t0 = now_s();
        if (gls_glottis_locate(c, NULL, &g, &d) != GLS_OK) {
            printf("locate failed: %s\n", d.message);
            return 1;
        }
        const double t1 = now_s();
        for (size_t k = 0; k < n; k++)
            gls_glottis_measure(g, k);
        const double t2 = now_s();
        if (gls_glottis_finish(g, &d) != GLS_OK) {
            printf("finish failed: %s\n", d.message);
            return 1;
        }
        const double t3 = now_s();
        if (t2 - t1 < best_measure)
            best_measure = t2 - t1;
        if (t3 - t0 < best_total) {
            best_total = t3 - t0;
            t_loc = t1 - t0;
            t_fin = t3 - t2;
        }
        if (rep < 2)
            gls_glottis_free(g);
    }
    const gls_glottis_geometry *geo = gls_glottis_get_geometry(g);
    printf("profiles: %zu x %.0f samples\n", geo->profiles,
           2.0 * geo->profile_half_px + 1.0);
    printf("%-34s %12s %12s\n", "stage", "time (s)", "frames/s");
    printf("%-34s %12.4f %12s\n", "locate (clip-wide, once)", t_loc, "");
    printf("%-34s %12.4f %12.0f\n", "measure (per frame)", best_measure,
           (double)n / best_measure);
    printf("%-34s %12.4f %12s\n", "finish (clip-wide, once)", t_fin, "");
    printf("%-34s %12.4f %12.0f\n", "extraction (all three)", best_total,
           (double)n / best_total);
    gls_glottis_free(g);

    const gls_vcodec codecs[] = {GLS_VCODEC_FFV1, GLS_VCODEC_X264_LOSSLESS,
                                 GLS_VCODEC_X264};
    const char *names[] = {"decode ffv1 (.mkv)", "decode x264 qp 0 (.mp4)",
                           "decode x264 crf 23 (.mp4)"};
    const char *files[] = {"/tmp/gls_bench_extract.mkv",
                           "/tmp/gls_bench_extract_q0.mp4",
                           "/tmp/gls_bench_extract.mp4"};
    for (int i = 0; i < 3; i++) {
        if (!gls_vcodec_available(codecs[i]))
            continue;
        gls_video_write_options wo = gls_video_write_default_options();
        wo.codec = codecs[i];
        if (gls_video_write(files[i], c, &wo, NULL, &d) != GLS_OK) {
            printf("write failed: %s\n", d.message);
            continue;
        }
        gls_clip *b = NULL;
        gls_video_read_options ro = gls_video_read_default_options();
        ro.threads = 1; /* one core */
        t0 = now_s();
        if (gls_video_read(files[i], &ro, &b, &d) != GLS_OK) {
            printf("read failed: %s\n", d.message);
            unlink(files[i]);
            continue;
        }
        const double t = now_s() - t0;
        printf("%-34s %12.4f %12.0f\n", names[i], t, (double)n / t);
        gls_clip_free(b);
        unlink(files[i]);
    }
    gls_clip_free(c);
    free(l);
    free(r);
    return 0;
}
