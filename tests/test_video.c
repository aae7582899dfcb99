/* Video decoding and encoding: lossless round trips through every codec
 * and container, image sequences, the stated frame rates, and every bad
 * video input. (The glottis extraction: test_glottis.c.) */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>

#include "glissando/synthvideo.h"
#include "glissando/video.h"
#include "testutil.h"

static char tmpdir[256];

static void tmp_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", tmpdir, name);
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

#include "synthclip.h"

static double mean_abs_diff(const gls_clip *a, const gls_clip *b)
{
    double s = 0.0;
    const size_t n = a->n * a->width * a->height;
    for (size_t i = 0; i < n; i++)
        s += fabs((double)a->data[i] - (double)b->data[i]);
    return s / (double)n;
}

static void test_round_trips(void)
{
    gls_clip *c = small_clip();
    CHECK(c != NULL, "small synthetic clip rendered");
    if (!c)
        return;
    struct {
        const char *file;
        gls_vcodec codec;
        int lossless;
        double fps, want_fps;
    } t[] = {
        {"rt_ffv1.mkv", GLS_VCODEC_FFV1, 1, 4000, 1000},
        {"rt_ffv1.avi", GLS_VCODEC_FFV1, 1, 4000, 600},
        {"rt_png.avi", GLS_VCODEC_PNG, 1, 500, 500},
        {"rt_x264q0.mkv", GLS_VCODEC_X264_LOSSLESS, 1, 4000, 1000},
        {"rt_x264q0.mp4", GLS_VCODEC_X264_LOSSLESS, 1, 4000, 4000},
        {"rt_x264.mp4", GLS_VCODEC_X264, 0, 3704, 3704},
        {"rt_mpeg4.mp4", GLS_VCODEC_MPEG4, 0, 2000, 2000},
        {"rt_ffv1_30.mkv", GLS_VCODEC_FFV1, 1, 30, 30},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        if (!gls_vcodec_available(t[i].codec)) {
            printf("skip %s: no encoder\n", t[i].file);
            continue;
        }
        char path[512];
        tmp_path(path, sizeof path, t[i].file);
        gls_video_write_options wo = gls_video_write_default_options();
        wo.codec = t[i].codec;
        wo.fps = t[i].fps;
        gls_diag d;
        gls_diag_clear(&d);
        double stored = 0.0;
        gls_status st = gls_video_write(path, c, &wo, &stored, &d);
        CHECK(st == GLS_OK, "%s written (%s)", t[i].file, d.message);
        gls_clip *b = NULL;
        st = gls_video_read(path, NULL, &b, &d);
        CHECK(st == GLS_OK && b && b->n == c->n && b->width == c->width &&
                  b->height == c->height,
              "%s read back: %zu frames %zux%zu (%s)", t[i].file,
              b ? b->n : 0, b ? b->width : 0, b ? b->height : 0, d.message);
        if (st == GLS_OK && b->n == c->n) {
            const double mad = mean_abs_diff(b, c);
            if (t[i].lossless)
                CHECK(mad == 0.0, "%s is lossless (mean |diff| %.3g)",
                      t[i].file, mad);
            else
                CHECK(mad < 3.0, "%s is close (mean |diff| %.3f grey levels "
                      "< 3)", t[i].file, mad);
            CHECK(fabs(b->fps_container - t[i].want_fps) < 1e-3 * t[i].want_fps &&
                      fabs(stored - t[i].want_fps) < 1e-3 * t[i].want_fps,
                  "%s: container states %.6g fps, writer said %.6g (want "
                  "%.6g)", t[i].file, b->fps_container, stored, t[i].want_fps);
            CHECK(!b->colour, "%s: greyscale source seen as grey", t[i].file);
        }
        gls_clip_free(b);
        unlink(path);
    }
    /* Image sequences: PNG and TIFF by printf pattern and by glob. */
    const char *pat[2] = {"seq_%04d.png", "seq_%03d.tif"};
    const gls_vcodec pc[2] = {GLS_VCODEC_PNG, GLS_VCODEC_TIFF};
    const char *glob[2] = {"seq_*.png", "seq_*.tif"};
    for (int i = 0; i < 2; i++) {
        char path[512], gpath[512];
        tmp_path(path, sizeof path, pat[i]);
        tmp_path(gpath, sizeof gpath, glob[i]);
        gls_video_write_options wo = gls_video_write_default_options();
        wo.codec = pc[i];
        gls_diag d;
        gls_diag_clear(&d);
        gls_status st = gls_video_write(path, c, &wo, NULL, &d);
        CHECK(st == GLS_OK, "image sequence %s written (%s)", pat[i], d.message);
        for (int how = 0; how < 2; how++) {
            gls_clip *b = NULL;
            st = gls_video_read(how ? gpath : path, NULL, &b, &d);
            CHECK(st == GLS_OK && b && b->n == c->n && mean_abs_diff(b, c) == 0.0,
                  "image sequence %s read %s: %zu frames, lossless (%s)",
                  how ? glob[i] : pat[i], how ? "by glob" : "by pattern",
                  b ? b->n : 0, d.message);
            gls_clip_free(b);
        }
        for (int k = 1; k <= 64; k++) {
            char f[512], name[64];
            snprintf(name, sizeof name, pat[i], k);
            tmp_path(f, sizeof f, name);
            unlink(f);
        }
    }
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
    const gls_vcodec kc[2] = {GLS_VCODEC_FFV1, GLS_VCODEC_X264_LOSSLESS};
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

    gls_clip_free(c);
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/gls_test_video_XXXXXX");
    if (!mkdtemp(tmpdir)) {
        printf("cannot make a temporary directory\n");
        return 1;
    }
    test_round_trips();
    test_bad_input();
    rmdir(tmpdir);
    return tu_finish();
}
