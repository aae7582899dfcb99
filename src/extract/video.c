/* Video decoding to greyscale and encoding of test clips, through FFmpeg
 * (see glissando/video.h). */
#include "glissando/video.h"

#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>

/* FFmpeg logs to stderr by default; the library never prints. Its last
 * error-level message is kept (per thread) to explain a failure. */
static _Thread_local char ff_last_message[256];

static void ff_log_quiet(void *avcl, int level, const char *fmt, va_list ap)
{
    (void)avcl;
    if (level > AV_LOG_ERROR)
        return;
    vsnprintf(ff_last_message, sizeof ff_last_message, fmt, ap);
    for (char *c = ff_last_message; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
}

static void ff_quiet(void)
{
    av_log_set_callback(ff_log_quiet);
    ff_last_message[0] = '\0';
}

/* FFmpeg's description of err, with its last logged error if any. */
static const char *ff_err(int err, char *buf, size_t n)
{
    char e[64];
    if (av_strerror(err, e, sizeof e) < 0)
        snprintf(e, sizeof e, "FFmpeg error %d", err);
    if (ff_last_message[0])
        snprintf(buf, n, "%s; FFmpeg says: %.120s", e, ff_last_message);
    else
        snprintf(buf, n, "%s", e);
    return buf;
}

gls_status gls_clip_alloc(gls_clip **out, size_t width, size_t height,
                          size_t n)
{
    *out = NULL;
    if (width == 0 || height == 0 || n == 0 || width > SIZE_MAX / height ||
        width * height > SIZE_MAX / n)
        return GLS_ERANGE;
    gls_clip *c = calloc(1, sizeof *c);
    if (!c)
        return GLS_ENOMEM;
    c->data = calloc(n, width * height);
    if (!c->data) {
        free(c);
        return GLS_ENOMEM;
    }
    c->width = width;
    c->height = height;
    c->n = n;
    *out = c;
    return GLS_OK;
}

void gls_clip_free(gls_clip *c)
{
    if (!c)
        return;
    free(c->data);
    free(c);
}

gls_video_read_options gls_video_read_default_options(void)
{
    gls_video_read_options o;
    o.max_frames = 0;
    o.max_bytes = (size_t)4 << 30;
    o.threads = 0;
    return o;
}

/* Pixel formats whose first plane is 8-bit luma, full or limited range. */
static int luma_plane_format(enum AVPixelFormat f, int *full_range)
{
    switch (f) {
    case AV_PIX_FMT_GRAY8:
        *full_range = 1;
        return 1;
    case AV_PIX_FMT_YUVJ420P:
    case AV_PIX_FMT_YUVJ422P:
    case AV_PIX_FMT_YUVJ444P:
    case AV_PIX_FMT_YUVJ440P:
        *full_range = 1;
        return 1;
    case AV_PIX_FMT_YUV420P:
    case AV_PIX_FMT_YUV422P:
    case AV_PIX_FMT_YUV444P:
    case AV_PIX_FMT_YUV440P:
    case AV_PIX_FMT_YUV411P:
    case AV_PIX_FMT_YUV410P:
    case AV_PIX_FMT_YUVA420P:
    case AV_PIX_FMT_YUVA422P:
    case AV_PIX_FMT_YUVA444P:
    case AV_PIX_FMT_NV12:
    case AV_PIX_FMT_NV21:
        *full_range = 0;
        return 1;
    default:
        return 0;
    }
}

/* A growing frame store: frames are appended, and the block doubles. */
typedef struct {
    uint8_t *data;
    size_t cap_frames, n, frame_bytes, max_bytes;
} frame_store;

static gls_status store_next(frame_store *s, uint8_t **dst)
{
    if (s->n == s->cap_frames) {
        size_t nc = s->cap_frames ? 2 * s->cap_frames : 64;
        const size_t max_frames = s->max_bytes / s->frame_bytes;
        if (s->n >= max_frames)
            return GLS_ERANGE;
        if (nc > max_frames)
            nc = max_frames;
        uint8_t *nd = realloc(s->data, nc * s->frame_bytes);
        if (!nd)
            return GLS_ENOMEM;
        s->data = nd;
        s->cap_frames = nc;
    }
    *dst = s->data + s->n * s->frame_bytes;
    s->n++;
    return GLS_OK;
}

typedef struct {
    AVFormatContext *fmt;
    AVCodecContext *dec;
    AVPacket *pkt;
    AVFrame *frame;
    struct SwsContext *sws;
    enum AVPixelFormat sws_fmt;
    int sws_w, sws_h;
    int stream;
    int colour;
    int width, height;
    uint8_t lut_limited[256];
    frame_store store;
    size_t max_frames;
} reader;

static void reader_close(reader *r)
{
    sws_freeContext(r->sws);
    av_frame_free(&r->frame);
    av_packet_free(&r->pkt);
    avcodec_free_context(&r->dec);
    avformat_close_input(&r->fmt);
    free(r->store.data);
    r->store.data = NULL;
}

/* Copies the decoded frame as luma into the store. */
static gls_status take_frame(reader *r, const char *path, gls_diag *diag)
{
    AVFrame *f = r->frame;
    if (f->width != r->width || f->height != r->height) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "frame %zu is %dx%d, the first was %dx%d: a clip "
                     "must keep one size", r->store.n + 1, f->width,
                     f->height, r->width, r->height);
        return GLS_EFORMAT;
    }
    if (r->max_frames && r->store.n >= r->max_frames)
        return GLS_OK;
    uint8_t *dst = NULL;
    gls_status st = store_next(&r->store, &dst);
    if (st == GLS_ERANGE) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "clip larger than %zu bytes in memory after %zu "
                     "frames: cut it or raise the limit", r->store.max_bytes,
                     r->store.n);
        return st;
    }
    if (st != GLS_OK)
        return st;
    const size_t w = (size_t)r->width, h = (size_t)r->height;
    const enum AVPixelFormat pf = (enum AVPixelFormat)f->format;
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(pf);
    if (desc && (desc->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL)))
        r->colour = 1;
    int full = 0;
    if (luma_plane_format(pf, &full)) {
        if (f->color_range == AVCOL_RANGE_JPEG)
            full = 1;
        for (size_t y = 0; y < h; y++) {
            const uint8_t *src = f->data[0] + (ptrdiff_t)y * f->linesize[0];
            uint8_t *d = dst + y * w;
            if (full)
                memcpy(d, src, w);
            else
                for (size_t x = 0; x < w; x++)
                    d[x] = r->lut_limited[src[x]];
        }
        /* Chroma far from neutral marks a colour source. */
        if (!r->colour && desc && desc->nb_components >= 3 && f->data[1]) {
            const int cw = AV_CEIL_RSHIFT(r->width, desc->log2_chroma_w);
            const int ch = AV_CEIL_RSHIFT(r->height, desc->log2_chroma_h);
            for (int y = 0; y < ch && !r->colour; y += 4)
                for (int x = 0; x < cw; x += 4) {
                    const int u = f->data[1][y * f->linesize[1] + x];
                    if (u < 118 || u > 138) {
                        r->colour = 1;
                        break;
                    }
                }
        }
        return GLS_OK;
    }
    if (!r->sws || r->sws_fmt != pf) {
        sws_freeContext(r->sws);
        r->sws = sws_getContext(r->width, r->height, pf, r->width, r->height,
                                AV_PIX_FMT_GRAY8, SWS_BICUBIC, NULL, NULL,
                                NULL);
        r->sws_fmt = pf;
        if (!r->sws) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "cannot convert pixel format %s to greyscale",
                         av_get_pix_fmt_name(pf) ? av_get_pix_fmt_name(pf)
                                                 : "?");
            return GLS_EUNSUPPORTED;
        }
    }
    uint8_t *planes[4] = {dst, NULL, NULL, NULL};
    int strides[4] = {r->width, 0, 0, 0};
    sws_scale(r->sws, (const uint8_t *const *)f->data, f->linesize, 0,
              r->height, planes, strides);
    return GLS_OK;
}

static gls_status drain(reader *r, const char *path, gls_diag *diag)
{
    char eb[256];
    for (;;) {
        const int ret = avcodec_receive_frame(r->dec, r->frame);
        if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF)
            return GLS_OK;
        if (ret < 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "corrupt video: frame %zu does not decode (%s)",
                         r->store.n + 1, ff_err(ret, eb, sizeof eb));
            return GLS_EFORMAT;
        }
        if (r->frame->decode_error_flags ||
            (r->frame->flags & AV_FRAME_FLAG_CORRUPT)) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "corrupt video: frame %zu is damaged",
                         r->store.n + 1);
            av_frame_unref(r->frame);
            return GLS_EFORMAT;
        }
        const gls_status st = take_frame(r, path, diag);
        av_frame_unref(r->frame);
        if (st != GLS_OK)
            return st;
    }
}

static int is_pattern(const char *path)
{
    return strchr(path, '%') != NULL || strchr(path, '*') != NULL ||
           strchr(path, '?') != NULL;
}

gls_status gls_video_read(const char *path, const gls_video_read_options *o,
                          gls_clip **out, gls_diag *diag)
{
    gls_video_read_options opt =
        o ? *o : gls_video_read_default_options();
    reader r;
    memset(&r, 0, sizeof r);
    r.stream = -1;
    r.max_frames = opt.max_frames;
    *out = NULL;
    ff_quiet();
    char eb[256];
    gls_status st = GLS_OK;

    const int pattern = is_pattern(path);
    if (!pattern) {
        struct stat sb;
        if (stat(path, &sb) != 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "cannot open video: %s", strerror(errno));
            return GLS_EIO;
        }
        if (S_ISDIR(sb.st_mode)) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "is a directory; give a video file or an image "
                         "pattern such as DIR/frame_%%04d.png");
            return GLS_EIO;
        }
        if (sb.st_size == 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "empty file: no video in it");
            return GLS_ENODATA;
        }
        if (access(path, R_OK) != 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "cannot open video: %s", strerror(errno));
            return GLS_EIO;
        }
    }
    AVDictionary *fopts = NULL;
    const AVInputFormat *ifmt = NULL;
    if (pattern) {
        ifmt = av_find_input_format("image2");
        if (strchr(path, '%') == NULL)
            av_dict_set(&fopts, "pattern_type", "glob", 0);
        else
            av_dict_set(&fopts, "pattern_type", "sequence", 0);
    }
    int ret = avformat_open_input(&r.fmt, path, ifmt, &fopts);
    av_dict_free(&fopts);
    if (ret < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        if (pattern && (ret == AVERROR(ENOENT) || ret == AVERROR(EIO)))
            gls_diag_set(diag, "no image matches this pattern (%s)",
                         ff_err(ret, eb, sizeof eb));
        else if (ret == AVERROR_INVALIDDATA || ret == AVERROR_EOF)
            gls_diag_set(diag, "not a video FFmpeg can read (unknown, corrupt "
                         "or truncated container)");
        else
            gls_diag_set(diag, "cannot open video: %s",
                         ff_err(ret, eb, sizeof eb));
        return ret == AVERROR_INVALIDDATA || ret == AVERROR_EOF ? GLS_EFORMAT
                                                                : GLS_EIO;
    }
    ret = avformat_find_stream_info(r.fmt, NULL);
    if (ret < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot read the video's streams: %s",
                     ff_err(ret, eb, sizeof eb));
        st = GLS_EFORMAT;
        goto done;
    }
    int vstream = -1;
    for (unsigned i = 0; i < r.fmt->nb_streams; i++)
        if (r.fmt->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_VIDEO) {
            vstream = (int)i;
            break;
        }
    if (vstream < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "no video stream in this file");
        st = GLS_ENODATA;
        goto done;
    }
    r.stream = vstream;
    AVStream *vs = r.fmt->streams[vstream];
    const AVCodec *codec = avcodec_find_decoder(vs->codecpar->codec_id);
    if (!codec) {
        gls_diag_at(diag, path, 0, 0, NULL);
        const char *name = avcodec_get_name(vs->codecpar->codec_id);
        char tag[AV_FOURCC_MAX_STRING_SIZE];
        av_fourcc_make_string(tag, vs->codecpar->codec_tag);
        if (vs->codecpar->codec_id == AV_CODEC_ID_NONE)
            gls_diag_set(diag, "unsupported codec: FFmpeg knows no codec with "
                         "the tag %s; convert the video to FFV1, H.264 or PNG "
                         "frames", tag);
        else
            gls_diag_set(diag, "unsupported codec '%s' (tag %s): this FFmpeg "
                         "cannot decode it; convert the video to FFV1, H.264 "
                         "or PNG frames", name ? name : "?", tag);
        st = GLS_EUNSUPPORTED;
        goto done;
    }
    r.dec = avcodec_alloc_context3(codec);
    r.pkt = av_packet_alloc();
    r.frame = av_frame_alloc();
    if (!r.dec || !r.pkt || !r.frame) {
        st = GLS_ENOMEM;
        goto done;
    }
    if (avcodec_parameters_to_context(r.dec, vs->codecpar) < 0) {
        st = GLS_ENOMEM;
        goto done;
    }
    r.dec->thread_count = opt.threads > 0 ? opt.threads : 0;
    /* Strict: a damaged frame is an error, not concealed. The TIFF decoder
     * calls unknown tags errors, so it is spared the explode flag. */
    r.dec->err_recognition = AV_EF_CRCCHECK;
    if (vs->codecpar->codec_id != AV_CODEC_ID_TIFF)
        r.dec->err_recognition |= AV_EF_EXPLODE;
    ret = avcodec_open2(r.dec, codec, NULL);
    if (ret < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot open the %s decoder: %s", codec->name,
                     ff_err(ret, eb, sizeof eb));
        st = GLS_EUNSUPPORTED;
        goto done;
    }
    r.width = vs->codecpar->width;
    r.height = vs->codecpar->height;
    if (r.width <= 0 || r.height <= 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "video stream has no frame size (%dx%d)", r.width,
                     r.height);
        st = GLS_EFORMAT;
        goto done;
    }
    for (int v = 0; v < 256; v++) {
        const int y = (v - 16) * 255 + 109;
        const int e = y < 0 ? 0 : y / 219;
        r.lut_limited[v] = (uint8_t)(e > 255 ? 255 : e);
    }
    r.store.frame_bytes = (size_t)r.width * (size_t)r.height;
    r.store.max_bytes = opt.max_bytes;
    r.colour = 0;

    for (;;) {
        ret = av_read_frame(r.fmt, r.pkt);
        if (ret == AVERROR_EOF)
            break;
        if (ret < 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "corrupt or truncated video after %zu frames "
                         "(%s)", r.store.n, ff_err(ret, eb, sizeof eb));
            st = GLS_EFORMAT;
            goto done;
        }
        if (r.pkt->stream_index != vstream) {
            av_packet_unref(r.pkt);
            continue;
        }
        if (r.pkt->flags & AV_PKT_FLAG_CORRUPT) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "corrupt or truncated video: packet %zu is "
                         "damaged", r.store.n + 1);
            st = GLS_EFORMAT;
            goto done;
        }
        ret = avcodec_send_packet(r.dec, r.pkt);
        av_packet_unref(r.pkt);
        if (ret < 0 && ret != AVERROR(EAGAIN)) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "corrupt video: frame %zu does not decode (%s)",
                         r.store.n + 1, ff_err(ret, eb, sizeof eb));
            st = GLS_EFORMAT;
            goto done;
        }
        st = drain(&r, path, diag);
        if (st != GLS_OK)
            goto done;
        if (r.max_frames && r.store.n >= r.max_frames)
            break;
    }
    /* Flush the decoder's delayed frames. */
    ret = avcodec_send_packet(r.dec, NULL);
    if (ret >= 0) {
        st = drain(&r, path, diag);
        if (st != GLS_OK)
            goto done;
    }
    if (r.store.n == 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "the video has no frames");
        st = GLS_ENODATA;
        goto done;
    }
    if (!r.max_frames && vs->nb_frames > 0 &&
        (int64_t)r.store.n < vs->nb_frames) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "truncated video: its header promises %lld frames, "
                     "only %zu decode", (long long)vs->nb_frames, r.store.n);
        st = GLS_EFORMAT;
        goto done;
    }
    gls_clip *c = calloc(1, sizeof *c);
    if (!c) {
        st = GLS_ENOMEM;
        goto done;
    }
    /* Give back the unused tail of the store. */
    uint8_t *shrunk = realloc(r.store.data, r.store.n * r.store.frame_bytes);
    c->data = shrunk ? shrunk : r.store.data;
    r.store.data = NULL;
    c->width = (size_t)r.width;
    c->height = (size_t)r.height;
    c->n = r.store.n;
    c->colour = r.colour;
    AVRational rate = vs->avg_frame_rate;
    if (rate.num <= 0 || rate.den <= 0)
        rate = vs->r_frame_rate;
    c->fps_container = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
    snprintf(c->codec, sizeof c->codec, "%s", codec->name);
    snprintf(c->format, sizeof c->format, "%s", r.fmt->iformat->name);
    *out = c;
done:
    if (st == GLS_ENOMEM) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory while decoding");
    }
    reader_close(&r);
    return st;
}

/* ---- writing ---------------------------------------------------------- */

gls_status gls_vcodec_parse(const char *name, gls_vcodec *codec)
{
    static const struct {
        const char *name;
        gls_vcodec c;
    } t[] = {{"ffv1", GLS_VCODEC_FFV1},
             {"png", GLS_VCODEC_PNG},
             {"x264-lossless", GLS_VCODEC_X264_LOSSLESS},
             {"x264", GLS_VCODEC_X264},
             {"mpeg4", GLS_VCODEC_MPEG4},
             {"tiff", GLS_VCODEC_TIFF}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strcmp(name, t[i].name) == 0) {
            *codec = t[i].c;
            return GLS_OK;
        }
    return GLS_EINVAL;
}

static const char *encoder_name(gls_vcodec c)
{
    switch (c) {
    case GLS_VCODEC_FFV1:
        return "ffv1";
    case GLS_VCODEC_PNG:
        return "png";
    case GLS_VCODEC_X264_LOSSLESS:
    case GLS_VCODEC_X264:
        return "libx264";
    case GLS_VCODEC_MPEG4:
        return "mpeg4";
    case GLS_VCODEC_TIFF:
        return "tiff";
    }
    return "";
}

int gls_vcodec_available(gls_vcodec codec)
{
    return avcodec_find_encoder_by_name(encoder_name(codec)) != NULL;
}

gls_video_write_options gls_video_write_default_options(void)
{
    gls_video_write_options o;
    o.codec = GLS_VCODEC_FFV1;
    o.fps = 4000.0;
    o.quality = 0;
    return o;
}

gls_status gls_video_write(const char *path, const gls_clip *c,
                           const gls_video_write_options *o,
                           double *fps_stored, gls_diag *diag)
{
    ff_quiet();
    char eb[256];
    if (!c || c->n == 0 || c->width == 0 || c->height == 0 ||
        c->width > 16384 || c->height > 16384 || !(o->fps > 0.0) ||
        o->fps > 1e7) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "nothing to write or bad frame rate");
        return GLS_ERANGE;
    }
    const AVOutputFormat *ofmt = av_guess_format(NULL, path, NULL);
    if (!ofmt) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "no container for this file name; use .mkv, .avi "
                     "or .mp4");
        return GLS_EUNSUPPORTED;
    }
    const AVCodec *enc = avcodec_find_encoder_by_name(encoder_name(o->codec));
    if (!enc) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "this FFmpeg has no %s encoder",
                     encoder_name(o->codec));
        return GLS_EUNSUPPORTED;
    }
    /* Image sequences (the image2 muxer opens one file per frame itself)
     * are written in place; a single file goes through a temporary. */
    const int nofile = (ofmt->flags & AVFMT_NOFILE) != 0;
    if (nofile && !strchr(path, '%') && c->n > 1) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "an image sequence needs a %%d pattern in its "
                     "name, such as frame_%%04d.png");
        return GLS_ERANGE;
    }
    const size_t n = strlen(path);
    char *tmp = malloc(n + 16);
    if (!tmp)
        return GLS_ENOMEM;
    if (nofile) {
        snprintf(tmp, n + 16, "%s", path);
    } else {
        snprintf(tmp, n + 16, "%s.tmp-XXXXXX", path);
        const int fd = mkstemp(tmp);
        if (fd < 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "cannot create output: %s", strerror(errno));
            free(tmp);
            return GLS_EIO;
        }
        close(fd);
    }

    gls_status st = GLS_OK;
    AVFormatContext *oc = NULL;
    AVCodecContext *ec = NULL;
    AVFrame *frame = NULL;
    AVPacket *pkt = NULL;
    int header_written = 0;
    int ret = avformat_alloc_output_context2(&oc, ofmt, NULL, tmp);
    if (ret < 0 || !oc) {
        st = GLS_ENOMEM;
        goto fail;
    }
    AVStream *vs = avformat_new_stream(oc, NULL);
    ec = avcodec_alloc_context3(enc);
    frame = av_frame_alloc();
    pkt = av_packet_alloc();
    if (!vs || !ec || !frame || !pkt) {
        st = GLS_ENOMEM;
        goto fail;
    }
    const int gray = o->codec != GLS_VCODEC_MPEG4;
    ec->width = (int)c->width;
    ec->height = (int)c->height;
    ec->pix_fmt = gray ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_YUV420P;
    ec->color_range = gray ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
    /* Time base: the frame rate as a rational (1/1000 Hz precision). */
    AVRational rate = av_d2q(o->fps, 1000000);
    ec->time_base = av_inv_q(rate);
    ec->framerate = rate;
    ec->thread_count = 1;
    ec->gop_size = 12;
    ec->max_b_frames = 0;
    if (oc->oformat->flags & AVFMT_GLOBALHEADER)
        ec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary *eopts = NULL;
    char qbuf[32];
    switch (o->codec) {
    case GLS_VCODEC_FFV1:
        av_dict_set(&eopts, "level", "3", 0);
        av_dict_set(&eopts, "slicecrc", "1", 0);
        ec->gop_size = 1;
        break;
    case GLS_VCODEC_PNG:
    case GLS_VCODEC_TIFF:
        break;
    case GLS_VCODEC_X264_LOSSLESS:
        av_dict_set(&eopts, "qp", "0", 0);
        av_dict_set(&eopts, "preset", "ultrafast", 0);
        break;
    case GLS_VCODEC_X264:
        snprintf(qbuf, sizeof qbuf, "%d", o->quality > 0 ? o->quality : 23);
        av_dict_set(&eopts, "crf", qbuf, 0);
        av_dict_set(&eopts, "preset", "fast", 0);
        break;
    case GLS_VCODEC_MPEG4: {
        const int q = o->quality > 0 ? o->quality : 4;
        ec->flags |= AV_CODEC_FLAG_QSCALE;
        ec->global_quality = FF_QP2LAMBDA * q;
        break;
    }
    }
    ret = avcodec_open2(ec, enc, &eopts);
    av_dict_free(&eopts);
    if (ret < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot open the %s encoder: %s", enc->name,
                     ff_err(ret, eb, sizeof eb));
        st = GLS_EUNSUPPORTED;
        goto fail;
    }
    ret = avcodec_parameters_from_context(vs->codecpar, ec);
    if (ret < 0) {
        st = GLS_ENOMEM;
        goto fail;
    }
    vs->time_base = ec->time_base;
    vs->avg_frame_rate = rate;
    vs->r_frame_rate = rate;
    ret = nofile ? 0 : avio_open(&oc->pb, tmp, AVIO_FLAG_WRITE);
    if (ret < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write output: %s",
                     ff_err(ret, eb, sizeof eb));
        st = GLS_EIO;
        goto fail;
    }
    AVDictionary *mopts = NULL;
    if (nofile && !strchr(path, '%'))
        av_dict_set(&mopts, "update", "1", 0);
    ret = avformat_write_header(oc, &mopts);
    av_dict_free(&mopts);
    if (ret < 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "the %s container refuses this stream: %s",
                     ofmt->name, ff_err(ret, eb, sizeof eb));
        st = GLS_EUNSUPPORTED;
        goto fail;
    }
    header_written = 1;
    /* Containers with a coarse clock (Matroska counts milliseconds, AVI
     * caps video above 1000 fps at 1/600 s) cannot hold a high-speed rate:
     * frames then go one tick apart, and the container states that tick's
     * rate, as high-speed cameras' files often state a wrong one. */
    const int coarse =
        av_rescale_q(1, ec->time_base, vs->time_base) < 1 ||
        av_cmp_q(av_mul_q(ec->time_base, av_inv_q(vs->time_base)),
                 av_make_q(1, 1)) < 0;
    if (fps_stored)
        *fps_stored = coarse ? av_q2d(av_inv_q(vs->time_base)) : av_q2d(rate);
    frame->format = ec->pix_fmt;
    frame->width = ec->width;
    frame->height = ec->height;
    frame->color_range = ec->color_range;
    ret = av_frame_get_buffer(frame, 0);
    if (ret < 0) {
        st = GLS_ENOMEM;
        goto fail;
    }
    for (size_t k = 0; k <= c->n; k++) {
        AVFrame *send = NULL;
        if (k < c->n) {
            ret = av_frame_make_writable(frame);
            if (ret < 0) {
                st = GLS_ENOMEM;
                goto fail;
            }
            const uint8_t *src = gls_clip_frame(c, k);
            for (size_t y = 0; y < c->height; y++) {
                uint8_t *d = frame->data[0] + (ptrdiff_t)y * frame->linesize[0];
                const uint8_t *s = src + y * c->width;
                if (gray)
                    memcpy(d, s, c->width);
                else
                    for (size_t x = 0; x < c->width; x++)
                        d[x] = (uint8_t)(16 + (s[x] * 219 + 127) / 255);
            }
            if (!gray) {
                for (int p = 1; p < 3; p++) {
                    const int ch = AV_CEIL_RSHIFT(ec->height, 1);
                    const int cw = AV_CEIL_RSHIFT(ec->width, 1);
                    for (int y = 0; y < ch; y++)
                        memset(frame->data[p] + y * frame->linesize[p], 128,
                               (size_t)cw);
                }
            }
            frame->pts = (int64_t)k;
            send = frame;
        }
        ret = avcodec_send_frame(ec, send);
        if (ret < 0) {
            gls_diag_at(diag, path, 0, 0, NULL);
            gls_diag_set(diag, "encoding frame %zu failed: %s", k + 1,
                         ff_err(ret, eb, sizeof eb));
            st = GLS_EIO;
            goto fail;
        }
        for (;;) {
            ret = avcodec_receive_packet(ec, pkt);
            if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF)
                break;
            if (ret < 0) {
                st = GLS_EIO;
                goto fail;
            }
            if (coarse) {
                /* One container tick per frame (see above). */
                pkt->duration = 1;
            } else {
                av_packet_rescale_ts(pkt, ec->time_base, vs->time_base);
            }
            pkt->stream_index = vs->index;
            ret = av_interleaved_write_frame(oc, pkt);
            if (ret < 0) {
                gls_diag_at(diag, path, 0, 0, NULL);
                gls_diag_set(diag, "cannot write output: %s",
                             ff_err(ret, eb, sizeof eb));
                st = GLS_EIO;
                goto fail;
            }
        }
    }
    ret = av_write_trailer(oc);
    header_written = 0;
    if (ret < 0 || (!nofile && avio_closep(&oc->pb) < 0)) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot finish output");
        st = GLS_EIO;
        goto fail;
    }
    if (!nofile && rename(tmp, path) != 0) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write output: %s", strerror(errno));
        st = GLS_EIO;
        goto fail;
    }
    av_packet_free(&pkt);
    av_frame_free(&frame);
    avcodec_free_context(&ec);
    avformat_free_context(oc);
    free(tmp);
    return GLS_OK;
fail:
    if (st == GLS_ENOMEM) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory while encoding");
    }
    if (oc && header_written)
        av_write_trailer(oc);
    if (oc && oc->pb)
        avio_closep(&oc->pb);
    av_packet_free(&pkt);
    av_frame_free(&frame);
    avcodec_free_context(&ec);
    avformat_free_context(oc);
    if (!nofile)
        unlink(tmp);
    free(tmp);
    return st;
}
