/* Video decoding and encoding: round trips through every codec and
 * container, masks, and every bad video input. (The glottis extraction:
 * test_glottis.c.) */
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

    gls_clip_free(c);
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
    rmdir(tmpdir);
    return tu_finish();
}
