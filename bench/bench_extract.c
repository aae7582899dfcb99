/* Extraction speed, one core, on synthetic clips with noise (a 150-250 Hz
 * glide at 4000 fps, 15 degrees of tilt) of 256 x 256 and 512 x 256:
 * the stages of the extraction on frames in memory (locate, measure per
 * frame, finish), then, per codec, decoding alone and decoding plus the
 * whole extraction, with one decoder thread and with FFmpeg's choice of
 * threads. Aim: 4000 frames/s at 256 x 256 and 2000 at
 * 512 x 256 on one core, decoding included.
 *
 * One-thread figures are the process's CPU time (user and system, so
 * page faults count), which a busy shared machine inflates less than the
 * wall clock; the threaded figures are wall-clock time.
 *
 * The synthetic clips compress far better than real recordings (x264 at
 * its default quality keeps about 0.05 bits a pixel of them; the BAGLS
 * clips carry 1.5-3.2), which makes their decoding cheap: videos named
 * after FRAMES are timed too, as they are (one decoder thread, CPU
 * time), decoding alone and with the extraction.
 *
 * usage: bench_extract [FRAMES [VIDEO...]]   (default 4000 frames; 0:
 * the videos alone) */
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

/* CPU time of the whole process (every thread, user and system). */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The synthetic clip: n frames of w x h. */
static gls_clip *render(size_t n, size_t w, size_t h)
{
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
    o.width = w;
    o.height = h;
    o.centre_x_px = 0.5 * (double)(w - 1);
    o.centre_y_px = 0.5 * (double)(h - 1);
    gls_clip *c = NULL;
    gls_diag d;
    if (gls_synth_render(&o, l, r, n, &c, &d) != GLS_OK)
        printf("render failed: %s\n", d.message);
    free(l);
    free(r);
    return c;
}

/* The extraction's stages on c in memory, best of three. */
static int bench_stages(const gls_clip *c)
{
    gls_glottis *g = NULL;
    gls_diag d;
    const size_t n = c->n;
    double best_measure = INFINITY, best_total = INFINITY, t_loc = 0, t_fin = 0;
    for (int rep = 0; rep < 3; rep++) {
        const double t0 = cpu_s();
        if (gls_glottis_locate(c, NULL, &g, &d) != GLS_OK) {
            printf("locate failed: %s\n", d.message);
            return 1;
        }
        const double t1 = cpu_s();
        for (size_t k = 0; k < n; k++)
            gls_glottis_measure(g, k);
        const double t2 = cpu_s();
        if (gls_glottis_finish(g, &d) != GLS_OK) {
            printf("finish failed: %s\n", d.message);
            gls_glottis_free(g);
            return 1;
        }
        const double t3 = cpu_s();
        if (t2 - t1 < best_measure)
            best_measure = t2 - t1;
        if (t3 - t0 < best_total) {
            best_total = t3 - t0;
            t_loc = t1 - t0;
            t_fin = t3 - t2;
        }
        gls_glottis_free(g);
    }
    printf("%-40s %10s %10s\n", "stage (frames in memory, CPU time)",
           "time (s)", "frames/s");
    printf("%-40s %10.4f %10s\n", "locate (clip-wide, once)", t_loc, "");
    printf("%-40s %10.4f %10.0f\n", "measure (per frame)", best_measure,
           (double)n / best_measure);
    printf("%-40s %10.4f %10s\n", "finish (clip-wide, once)", t_fin, "");
    printf("%-40s %10.4f %10.0f\n", "extraction (all three)", best_total,
           (double)n / best_total);
    return 0;
}

/* Seconds to read path with threads decoder threads, then (extract) to
 * extract the edges too; best of reps (one if it takes over 2 s); CPU
 * time for one thread, else wall-clock time. Negative on failure. */
static double timed_read(const char *path, int threads, int extract, int reps)
{
    double best = INFINITY;
    for (int rep = 0; rep < reps; rep++) {
        gls_video_read_options ro = gls_video_read_default_options();
        ro.threads = threads;
        gls_clip *b = NULL;
        gls_glottis *g = NULL;
        gls_diag d;
        const double t0 = threads == 1 ? cpu_s() : now_s();
        gls_status st = gls_video_read(path, &ro, &b, &d);
        if (st == GLS_OK && extract)
            st = gls_glottis_extract(b, NULL, &g, &d);
        const double t = (threads == 1 ? cpu_s() : now_s()) - t0;
        gls_glottis_free(g);
        gls_clip_free(b);
        if (st != GLS_OK) {
            printf("%s: %s\n", path, d.message);
            return -1.0;
        }
        if (t < best)
            best = t;
        if (best > 2.0)
            break; /* slow codecs (FFV1 on noise) are timed once */
    }
    return best;
}

static void bench_codecs(const gls_clip *c)
{
    static const char *const names[] = {"x264", "x264-lossless", "ffv1",
                                        "mpeg4"};
    static const char *const ext[] = {".mp4", ".mp4", ".mkv", ".avi"};
    const double n = (double)c->n;
    printf("%-24s %11s %11s %11s %11s   (frames/s; 1t: one decoder "
           "thread, CPU time; mt: FFmpeg's threads, wall clock)\n", "codec",
           "decode 1t", "+extract 1t", "decode mt", "+extract mt");
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        gls_video_write_options wo = gls_video_write_default_options();
        if (gls_vcodec_parse(names[i], &wo.codec) != GLS_OK ||
            !gls_vcodec_available(wo.codec))
            continue;
        char path[128];
        snprintf(path, sizeof path, "/tmp/gls_bench_extract_%ld%s",
                 (long)getpid(), ext[i]);
        gls_diag d;
        if (gls_video_write(path, c, &wo, NULL, &d) != GLS_OK) {
            printf("write %s failed: %s\n", names[i], d.message);
            continue;
        }
        const double t1 = timed_read(path, 1, 0, 3);
        const double e1 = timed_read(path, 1, 1, 2);
        const double tm = timed_read(path, 0, 0, 3);
        const double em = timed_read(path, 0, 1, 2);
        unlink(path);
        if (t1 < 0 || e1 < 0 || tm < 0 || em < 0)
            continue;
        char label[64];
        snprintf(label, sizeof label, "%s (%s)", names[i], ext[i] + 1);
        printf("%-24s %11.0f %11.0f %11.0f %11.0f\n", label, n / t1, n / e1,
               n / tm, n / em);
    }
}

/* Decoding, then decoding and extraction, of the video at path, one
 * decoder thread, in frames/s of CPU time. */
static void bench_file(const char *path)
{
    gls_video_read_options ro = gls_video_read_default_options();
    ro.threads = 1;
    gls_clip *c = NULL;
    gls_diag d;
    if (gls_video_read(path, &ro, &c, &d) != GLS_OK) {
        printf("%s: %s\n", path, d.message);
        return;
    }
    const double n = (double)c->n;
    printf("%-40s %zu frames %zux%zu", path, c->n, c->width, c->height);
    gls_clip_free(c);
    const double t1 = timed_read(path, 1, 0, 5);
    const double e1 = timed_read(path, 1, 1, 5);
    if (t1 > 0 && e1 > 0)
        printf(": decode %.0f, +extract %.0f frames/s (1t, CPU time)\n",
               n / t1, n / e1);
    else
        printf("\n");
}

int main(int argc, char **argv)
{
    const size_t n = argc > 1 ? (size_t)atol(argv[1]) : 4000;
    setvbuf(stdout, NULL, _IOLBF, 0); /* figures as they come */
    gls_video_log_capture();
    if (argc > 2) {
        printf("\n== videos as they are (the whole call: opening, "
               "decoding, locating on up to 64 frames, measuring)\n");
        for (int a = 2; a < argc; a++)
            bench_file(argv[a]);
    }
    if (n == 0)
        return 0; /* FRAMES 0: the videos alone */
    const size_t sizes[2][2] = {{256, 256}, {512, 256}};
    for (int s = 0; s < 2; s++) {
        const size_t w = sizes[s][0], h = sizes[s][1];
        const double t0 = now_s();
        gls_clip *c = render(n, w, h);
        if (!c)
            return 1;
        printf("\n== %zu frames %zux%zu (rendered in %.2f s)\n", n, w, h,
               now_s() - t0);
        if (bench_stages(c) != 0) {
            gls_clip_free(c);
            return 1;
        }
        bench_codecs(c);
        gls_clip_free(c);
    }
    return 0;
}
