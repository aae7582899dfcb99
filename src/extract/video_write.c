/* Encoding of greyscale clips through FFmpeg (see glissando/video.h): the
 * codec table; then, per call, the target (a temporary file or folder),
 * the encoder and muxer, the frames, and the commit. */
#include "glissando/video.h"
#include "glissando/output.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/crc.h>
#include <libavutil/dict.h>
#include <libavutil/intreadwrite.h>

#include "extract/video_ff.h"

/* ---- the codecs ------------------------------------------------------------
 * Every encoder starts from a key frame each 12 frames and no B-frames;
 * options override that ("g" is the key-frame interval). FFV1 level 3
 * with slice CRCs lets the reader detect damage; MPEG-4's qscale is a
 * lambda (FF_QP2LAMBDA = 118 per quantiser step). */
static const gls_vcodec_type vcodec_table[] = {
    {"ffv1", "ffv1", ".mkv", 1, 1, "level=3:slicecrc=1:g=1", NULL, 0, 0, 0,
     0},
    {"png", "png", ".avi", 1, 1, "", NULL, 0, 0, 0, 0},
    {"x264-lossless", "libx264", ".mp4", 1, 1, "qp=0:preset=ultrafast",
     NULL, 0, 0, 0, 0},
    {"x264", "libx264", ".mp4", 0, 1, "preset=fast", "crf", 1, 23, 0, 51},
    {"mpeg4", "mpeg4", ".avi", 0, 0, "flags=+qscale", "global_quality", 118,
     4, 1, 31},
    {"tiff", "tiff", "_%04d.tif", 1, 1, "", NULL, 0, 0, 0, 0},
};
#define VCODEC_COUNT (sizeof vcodec_table / sizeof vcodec_table[0])

const gls_vcodec_type *const gls_vcodec_ffv1 = &vcodec_table[0];
const gls_vcodec_type *const gls_vcodec_png = &vcodec_table[1];
const gls_vcodec_type *const gls_vcodec_x264_lossless = &vcodec_table[2];
const gls_vcodec_type *const gls_vcodec_x264 = &vcodec_table[3];
const gls_vcodec_type *const gls_vcodec_mpeg4 = &vcodec_table[4];
const gls_vcodec_type *const gls_vcodec_tiff = &vcodec_table[5];

size_t gls_vcodec_type_count(void)
{
    return VCODEC_COUNT;
}

const gls_vcodec_type *gls_vcodec_type_at(size_t i)
{
    return i < VCODEC_COUNT ? &vcodec_table[i] : NULL;
}

gls_status gls_vcodec_parse(const char *name, const gls_vcodec_type **codec)
{
    for (size_t i = 0; name && i < VCODEC_COUNT; i++)
        if (strcmp(name, vcodec_table[i].name) == 0) {
            *codec = &vcodec_table[i];
            return GLS_OK;
        }
    return GLS_EINVAL;
}

int gls_vcodec_available(const gls_vcodec_type *codec)
{
    return codec && avcodec_find_encoder_by_name(codec->encoder) != NULL;
}

gls_video_write_options gls_video_write_default_options(void)
{
    gls_video_write_options o;
    o.codec = gls_vcodec_ffv1;
    o.fps = 4000.0;
    o.quality = 0;
    o.progress = NULL;
    o.progress_user = NULL;
    o.frame_text_key = NULL;
    o.frame_text = NULL;
    o.frame_text_user = NULL;
    return o;
}

/* ---- one write -------------------------------------------------------------- */

typedef struct {
    const char *path;
    gls_diag *diag;
    const gls_clip *clip;
    const gls_vcodec_type *type;
    const AVOutputFormat *ofmt;
    const AVCodec *enc;
    int quality;
    int nofile;     /* the muxer opens its files itself (images) */
    int sequence;   /* an image sequence (a % pattern) */
    char *tmp;      /* what the muxer writes: a temporary file, or the
                       pattern inside the temporary folder tmp_dir */
    char *tmp_dir;
    int tmp_made;   /* tmp (a file) or tmp_dir exists and is ours */
    AVFormatContext *oc;
    AVStream *vs;
    AVCodecContext *ec;
    AVFrame *frame;
    AVPacket *pkt;
    AVRational rate;
    int coarse;     /* one container tick per frame (see open_muxer) */
    const gls_video_write_options *o; /* the frame texts */
    int header_written;
} writer;

#define FAIL(w, st, ...)                                                     \
    (gls_diag_at((w)->diag, (w)->path, 0, 0, NULL),                          \
     gls_diag_set((w)->diag, __VA_ARGS__), (st))

/* The checks before anything is made: sizes, rate, quality, container,
 * encoder, and a pattern for several images. */
static gls_status check_request(writer *w, const gls_video_write_options *o)
{
    const gls_clip *c = w->clip;
    if (!c || c->n == 0 || c->width == 0 || c->height == 0 ||
        c->width > 16384 || c->height > 16384 || !(o->fps > 0.0) ||
        o->fps > 1e7)
        return FAIL(w, GLS_ERANGE, "nothing to write or bad frame rate");
    w->type = o->codec ? o->codec : gls_vcodec_ffv1;
    w->quality = w->type->quality_default;
    if (w->type->quality_option && o->quality > 0) {
        if (o->quality < w->type->quality_min ||
            o->quality > w->type->quality_max)
            return FAIL(w, GLS_ERANGE, "quality %d is outside %s's %d-%d",
                        o->quality, w->type->name, w->type->quality_min,
                        w->type->quality_max);
        w->quality = o->quality;
    }
    w->ofmt = av_guess_format(NULL, w->path, NULL);
    if (!w->ofmt)
        return FAIL(w, GLS_EUNSUPPORTED, "no container for this file name; "
                    "use .mkv, .avi or .mp4");
    w->enc = avcodec_find_encoder_by_name(w->type->encoder);
    if (!w->enc)
        return FAIL(w, GLS_EUNSUPPORTED, "this FFmpeg has no %s encoder",
                    w->type->encoder);
    w->nofile = (w->ofmt->flags & AVFMT_NOFILE) != 0;
    w->sequence = w->nofile && strchr(w->path, '%') != NULL;
    if (w->nofile && !w->sequence && c->n > 1)
        return FAIL(w, GLS_ERANGE, "an image sequence needs a %%d pattern in "
                    "its name, such as frame_%%04d.png");
    return GLS_OK;
}

/* The name of image k (from 1) of pattern in buf; non-zero if the pattern
 * does not hold exactly one frame number. */
static int image_name(char *buf, size_t n, const char *pattern, size_t k)
{
    return av_get_frame_filename2(buf, (int)n, pattern, (int)k, 0) < 0;
}

/* What the muxer writes to: a temporary file beside path, or for an image
 * sequence the same pattern in a temporary folder beside its images. */
static gls_status make_target(writer *w)
{
    const size_t n = strlen(w->path);
    if (!w->sequence) {
        w->tmp = malloc(n + 48);
        if (!w->tmp)
            return GLS_ENOMEM;
        if (gls_output_temporary_name(w->tmp, n + 48, w->path) != 0)
            return FAIL(w, GLS_ERANGE, "the output's name is too long");
        const int fd = gls_output_temporary_make(w->tmp);
        if (fd < 0) {
            free(w->tmp);
            w->tmp = NULL;
            return FAIL(w, GLS_EIO, "cannot create output: %s",
                        strerror(errno));
        }
        /* Mode 0666 less the umask, as every other output (mkstemp makes
         * 0600). */
        const mode_t mask = umask(0);
        umask(mask);
        (void)fchmod(fd, 0666 & ~mask);
        close(fd);
        w->tmp_made = 1; /* removed on SIGINT/SIGTERM */
        return GLS_OK;
    }
    w->tmp = malloc(n + 64);
    if (!w->tmp)
        return GLS_ENOMEM;
    if (image_name(w->tmp, n + 64, w->path, 1))
        return FAIL(w, GLS_ERANGE, "an image sequence's name needs one "
                    "frame number, such as frame_%%04d.png");
    const char *slash = strrchr(w->path, '/');
    const size_t dlen = slash ? (size_t)(slash - w->path) + 1 : 0;
    w->tmp_dir = malloc(dlen + 48);
    if (!w->tmp_dir)
        return GLS_ENOMEM;
    snprintf(w->tmp_dir, dlen + 48, "%.*s.gls-tmp-%ld-XXXXXX", (int)dlen,
             w->path, (long)getpid());
    if (!gls_output_temporary_dir_make(w->tmp_dir)) {
        free(w->tmp_dir);
        w->tmp_dir = NULL;
        return FAIL(w, GLS_EIO, "cannot create output: %s", strerror(errno));
    }
    w->tmp_made = 1; /* removed on SIGINT/SIGTERM */
    snprintf(w->tmp, n + 64, "%s/%s", w->tmp_dir, w->path + dlen);
    return GLS_OK;
}

/* Removes what make_target made and what was written into it. */
static void drop_target(writer *w)
{
    if (!w->tmp_made)
        return;
    if (!w->tmp_dir)
        gls_output_temporary_drop(w->tmp);
    else {
        char name[4200];
        for (size_t k = 1; k <= w->clip->n; k++)
            if (!image_name(name, sizeof name, w->tmp, k))
                unlink(name);
        rmdir(w->tmp_dir);
        gls_output_temporary_dir_remove(w->tmp_dir);
    }
}

/* Moves the written file (or every image) over its final name. */
static gls_status commit_target(writer *w)
{
    if (!w->tmp_dir) {
        if (rename(w->tmp, w->path) != 0)
            return FAIL(w, GLS_EIO, "cannot write output: %s",
                        strerror(errno));
        gls_output_temporary_remove(w->tmp);
        return GLS_OK;
    }
    char from[4200], to[4200];
    for (size_t k = 1; k <= w->clip->n; k++) {
        if (image_name(from, sizeof from, w->tmp, k) ||
            image_name(to, sizeof to, w->path, k) || rename(from, to) != 0)
            return FAIL(w, GLS_EIO, "cannot move image %zu into place: %s", k,
                        strerror(errno));
    }
    rmdir(w->tmp_dir);
    gls_output_temporary_dir_remove(w->tmp_dir);
    return GLS_OK;
}

/* Opens the encoder with the codec's options and quality. */
static gls_status open_encoder(writer *w, double fps)
{
    char eb[256];
    w->ec = avcodec_alloc_context3(w->enc);
    w->frame = av_frame_alloc();
    w->pkt = av_packet_alloc();
    if (!w->ec || !w->frame || !w->pkt)
        return GLS_ENOMEM;
    AVCodecContext *ec = w->ec;
    ec->width = (int)w->clip->width;
    ec->height = (int)w->clip->height;
    ec->pix_fmt = w->type->grey ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_YUV420P;
    ec->color_range = w->type->grey ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
    /* Time base: the frame rate as a rational (1/1000 Hz precision). */
    w->rate = av_d2q(fps, 1000000);
    ec->time_base = av_inv_q(w->rate);
    ec->framerate = w->rate;
    ec->thread_count = 1;
    /* The same frames give the same bytes: no encoder version strings. */
    ec->flags |= AV_CODEC_FLAG_BITEXACT;
    ec->gop_size = 12;
    ec->max_b_frames = 0;
    if (w->oc->oformat->flags & AVFMT_GLOBALHEADER)
        ec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary *eopts = NULL;
    int ret = av_dict_parse_string(&eopts, w->type->options, "=", ":", 0);
    if (ret >= 0 && w->type->quality_option) {
        char q[32];
        snprintf(q, sizeof q, "%d", w->quality * w->type->quality_scale);
        ret = av_dict_set(&eopts, w->type->quality_option, q, 0);
    }
    if (ret >= 0)
        ret = avcodec_open2(ec, w->enc, &eopts);
    av_dict_free(&eopts);
    if (ret < 0)
        return FAIL(w, GLS_EUNSUPPORTED, "cannot open the %s encoder: %s",
                    w->enc->name, gls_ff_err(ret, eb, sizeof eb));
    return GLS_OK;
}

/* Makes the muxer and its stream, opens the encoder, writes the header. */
static gls_status open_muxer(writer *w, double fps, double *fps_stored)
{
    char eb[256];
    char local[4200];
    int ret = avformat_alloc_output_context2(
        &w->oc, w->ofmt, NULL, gls_ff_local(w->tmp, local, sizeof local));
    if (ret < 0 || !w->oc)
        return GLS_ENOMEM;
    w->vs = avformat_new_stream(w->oc, NULL);
    if (!w->vs)
        return GLS_ENOMEM;
    const gls_status st = open_encoder(w, fps);
    if (st != GLS_OK)
        return st;
    if (avcodec_parameters_from_context(w->vs->codecpar, w->ec) < 0)
        return GLS_ENOMEM;
    w->vs->time_base = w->ec->time_base;
    w->vs->avg_frame_rate = w->rate;
    w->vs->r_frame_rate = w->rate;
    ret = w->nofile ? 0
                    : avio_open(&w->oc->pb, gls_ff_local(w->tmp, local, sizeof local),
                                AVIO_FLAG_WRITE);
    if (ret < 0)
        return FAIL(w, GLS_EIO, "cannot write output: %s",
                    gls_ff_err(ret, eb, sizeof eb));
    /* FFmpeg's -fflags +bitexact: no muxer version, no random segment
     * UID, no date of writing (Matroska's DateUTC, MP4's creation time),
     * so that the same trajectory and options give the same file. */
    w->oc->flags |= AVFMT_FLAG_BITEXACT;
    AVDictionary *mopts = NULL;
    if (w->nofile && !w->sequence)
        av_dict_set(&mopts, "update", "1", 0);
    ret = avformat_write_header(w->oc, &mopts);
    av_dict_free(&mopts);
    if (ret < 0)
        return FAIL(w, GLS_EUNSUPPORTED, "the %s container refuses this "
                    "stream: %s", w->ofmt->name,
                    gls_ff_err(ret, eb, sizeof eb));
    w->header_written = 1;
    /* Containers with a coarse clock (Matroska counts milliseconds, AVI
     * caps video above 1000 fps at 1/600 s) cannot hold a high-speed rate:
     * frames then go one tick apart, and the container states that tick's
     * rate, as high-speed cameras' files often state a wrong one. */
    const AVRational etb = w->ec->time_base, stb = w->vs->time_base;
    w->coarse = av_rescale_q(1, etb, stb) < 1 ||
                av_cmp_q(av_mul_q(etb, av_inv_q(stb)), av_make_q(1, 1)) < 0;
    if (fps_stored)
        *fps_stored = w->coarse ? av_q2d(av_inv_q(stb)) : av_q2d(w->rate);
    w->frame->format = w->ec->pix_fmt;
    w->frame->width = w->ec->width;
    w->frame->height = w->ec->height;
    w->frame->color_range = w->ec->color_range;
    return av_frame_get_buffer(w->frame, 0) < 0 ? GLS_ENOMEM : GLS_OK;
}

/* Frame k of the clip into the encoder's frame: grey as it is, or limited-
 * range luma with neutral chroma. */
static gls_status fill_frame(writer *w, size_t k)
{
    if (av_frame_make_writable(w->frame) < 0)
        return GLS_ENOMEM;
    const gls_clip *c = w->clip;
    AVFrame *f = w->frame;
    const uint8_t *src = gls_clip_frame(c, k);
    for (size_t y = 0; y < c->height; y++) {
        uint8_t *d = f->data[0] + (ptrdiff_t)y * f->linesize[0];
        const uint8_t *s = src + y * c->width;
        if (w->type->grey)
            memcpy(d, s, c->width);
        else
            for (size_t x = 0; x < c->width; x++)
                d[x] = (uint8_t)(16 + (s[x] * 219 + 127) / 255);
    }
    if (!w->type->grey) {
        const int ch = AV_CEIL_RSHIFT(f->height, 1);
        const int cw = AV_CEIL_RSHIFT(f->width, 1);
        for (int p = 1; p < 3; p++)
            for (int y = 0; y < ch; y++)
                memset(f->data[p] + y * f->linesize[p], 128, (size_t)cw);
    }
    f->pts = (int64_t)k;
    return GLS_OK;
}

/* Appends one PNG chunk (type, data of len bytes) at out, with its
 * length and CRC (ISO 3309, as zlib's crc32); returns the bytes written. */
static size_t png_chunk(uint8_t *out, const char *type, const uint8_t *data,
                        size_t len)
{
    AV_WB32(out, (uint32_t)len);
    memcpy(out + 4, type, 4);
    if (len)
        memcpy(out + 8, data, len);
    const uint32_t crc = av_crc(av_crc_get_table(AV_CRC_32_IEEE_LE),
                                UINT32_MAX, out + 4, len + 4) ^ UINT32_MAX;
    AV_WB32(out + 8 + len, crc);
    return len + 12;
}

/* The frame text of the PNG image in pkt (pts: the frame), as a tEXt
 * chunk before its IEND chunk (the image's last 12 bytes). */
static gls_status add_text_chunk(writer *w, AVPacket *pkt)
{
    const gls_video_write_options *o = w->o;
    if (!o->frame_text || !o->frame_text_key || w->type != gls_vcodec_png ||
        pkt->pts < 0 || pkt->size < 12 + 8)
        return GLS_OK;
    const char *text = o->frame_text(o->frame_text_user, (size_t)pkt->pts);
    if (!text)
        return GLS_OK;
    const size_t klen = strlen(o->frame_text_key), tlen = strlen(text);
    if (klen == 0 || klen > 79 || tlen > (size_t)INT32_MAX / 2)
        return FAIL(w, GLS_EINVAL, "a PNG text needs a keyword of 1-79 "
                    "letters and at most 1 GB of text");
    const size_t body = klen + 1 + tlen, old = (size_t)pkt->size;
    if (body + 12 > (size_t)INT32_MAX - old)
        return GLS_ENOMEM;
    uint8_t *chunk = malloc(body + 12 + 12);
    if (!chunk)
        return GLS_ENOMEM;
    memcpy(chunk, o->frame_text_key, klen);
    chunk[klen] = 0;
    memcpy(chunk + klen + 1, text, tlen);
    uint8_t iend[12];
    memcpy(iend, pkt->data + old - 12, 12);
    if (av_grow_packet(pkt, (int)(body + 12)) < 0) {
        free(chunk);
        return GLS_ENOMEM;
    }
    uint8_t *at = pkt->data + old - 12;
    const size_t put = png_chunk(at, "tEXt", chunk, body);
    memcpy(at + put, iend, 12);
    free(chunk);
    return GLS_OK;
}

/* Sends frame k (the clip's length: the flush) and muxes every packet. */
static gls_status encode_frame(writer *w, size_t k)
{
    char eb[256];
    if (k < w->clip->n) {
        const gls_status st = fill_frame(w, k);
        if (st != GLS_OK)
            return st;
    }
    int ret = avcodec_send_frame(w->ec, k < w->clip->n ? w->frame : NULL);
    if (ret < 0)
        return FAIL(w, GLS_EIO, "encoding frame %zu failed: %s", k + 1,
                    gls_ff_err(ret, eb, sizeof eb));
    for (;;) {
        ret = avcodec_receive_packet(w->ec, w->pkt);
        if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF)
            return GLS_OK;
        if (ret < 0)
            return FAIL(w, GLS_EIO, "encoding frame %zu failed: %s", k + 1,
                        gls_ff_err(ret, eb, sizeof eb));
        const gls_status tst = add_text_chunk(w, w->pkt); /* pts: k */
        if (tst != GLS_OK)
            return tst;
        if (w->coarse)
            w->pkt->duration = 1; /* one container tick per frame */
        else
            av_packet_rescale_ts(w->pkt, w->ec->time_base, w->vs->time_base);
        w->pkt->stream_index = w->vs->index;
        ret = av_interleaved_write_frame(w->oc, w->pkt);
        if (ret < 0)
            return FAIL(w, GLS_EIO, "cannot write output: %s",
                        gls_ff_err(ret, eb, sizeof eb));
    }
}

/* The trailer, the file closed, then the output moved into place. */
static gls_status flush_output(writer *w)
{
    const int ret = av_write_trailer(w->oc);
    w->header_written = 0;
    if (ret < 0 || (!w->nofile && avio_closep(&w->oc->pb) < 0))
        return FAIL(w, GLS_EIO, "cannot finish output");
    return commit_target(w);
}

static void writer_close(writer *w, gls_status st)
{
    if (w->oc && w->header_written)
        av_write_trailer(w->oc);
    if (w->oc && w->oc->pb)
        avio_closep(&w->oc->pb);
    if (st != GLS_OK)
        drop_target(w);
    av_packet_free(&w->pkt);
    av_frame_free(&w->frame);
    avcodec_free_context(&w->ec);
    avformat_free_context(w->oc);
    free(w->tmp);
    free(w->tmp_dir);
}

gls_status gls_video_write(const char *path, const gls_clip *c,
                           const gls_video_write_options *o,
                           double *fps_stored, gls_diag *diag)
{
    const gls_video_write_options opt =
        o ? *o : gls_video_write_default_options();
    writer w;
    memset(&w, 0, sizeof w);
    w.path = path;
    w.diag = diag;
    w.clip = c;
    w.o = &opt;
    gls_ff_forget();
    gls_status st = check_request(&w, &opt);
    if (st != GLS_OK)
        return st;
    st = make_target(&w);
    if (st == GLS_OK)
        st = open_muxer(&w, opt.fps, fps_stored);
    const size_t every = c->n > 100 ? c->n / 100 : 1;
    for (size_t k = 0; st == GLS_OK && k <= c->n; k++) {
        if (opt.progress && k % every == 0)
            opt.progress(opt.progress_user, (double)k / (double)c->n);
        st = encode_frame(&w, k);
    }
    if (st == GLS_OK)
        st = flush_output(&w);
    if (st == GLS_ENOMEM)
        (void)FAIL(&w, st, "out of memory while encoding");
    writer_close(&w, st);
    return st;
}

/* ---- masks ------------------------------------------------------------------ */

static int ends_with(const char *s, const char *tail)
{
    const size_t n = strlen(s), m = strlen(tail);
    return n >= m && strcmp(s + n - m, tail) == 0;
}

gls_status gls_video_mask_options(const char *path, double fps,
                                  gls_video_write_options *o, gls_diag *diag)
{
    *o = gls_video_write_default_options();
    o->fps = fps;
    if (strchr(path, '%') && ends_with(path, ".png")) {
        o->codec = gls_vcodec_png;
    } else if (ends_with(path, ".mkv") || ends_with(path, ".avi")) {
        o->codec = gls_vcodec_ffv1;
    } else {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "a mask is written as PNG images (a name such as "
                     "mask_%%04d.png) or as a lossless video (.mkv or .avi)");
        return GLS_EINVAL;
    }
    return GLS_OK;
}

gls_status gls_video_write_mask(const char *path, const gls_clip *m,
                                double fps, double *fps_stored,
                                gls_diag *diag)
{
    gls_video_write_options o;
    const gls_status st = gls_video_mask_options(path, fps, &o, diag);
    return st != GLS_OK ? st : gls_video_write(path, m, &o, fps_stored, diag);
}
