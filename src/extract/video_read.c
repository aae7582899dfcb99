/* Video decoding to greyscale, through FFmpeg (see glissando/video.h):
 * probe (open the file, find its video stream), open the decoder, decode
 * packet by packet, convert each frame to luma, store it. */
#include "glissando/video.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/imgutils.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>

#include "common/block.h"
#include "common/grow.h"
#include "extract/video_ff.h"

gls_video_read_options gls_video_read_default_options(void)
{
    gls_video_read_options o;
    o.max_frames = 0;
    o.max_bytes = (size_t)4 << 30;
    o.threads = 0;
    o.frame_text_key = NULL;
    o.frame_text = NULL;
    o.frame_text_user = NULL;
    return o;
}

/* Pixel formats whose first plane is 8-bit luma, full or limited range. */
static int luma_plane_format(enum AVPixelFormat f, int *full_range)
{
    switch (f) {
    case AV_PIX_FMT_GRAY8:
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

/* The frames decoded so far, one block (gls_block_alloc) that grows
 * (gls_grow) and is backed by large pages (gls_block_advise). */
typedef struct {
    uint8_t *data;
    size_t cap_frames, n, frame_bytes, max_bytes;
} frame_store;

/* Makes room for at least frames frames (at most max_bytes in all). */
static gls_status store_reserve(frame_store *s, size_t frames)
{
    const size_t max_frames = s->max_bytes / s->frame_bytes;
    if (frames > max_frames)
        frames = max_frames;
    if (frames <= s->cap_frames)
        return frames > s->n ? GLS_OK : GLS_ERANGE;
    size_t cap = s->cap_frames * s->frame_bytes;
    const size_t old = cap;
    uint8_t *d;
    if (!s->data) {
        cap = frames * s->frame_bytes;
        d = gls_block_alloc(cap);
    } else {
        d = gls_grow(s->data, &cap, frames * s->frame_bytes, 1);
    }
    if (!d)
        return GLS_ENOMEM;
    if (cap > max_frames * s->frame_bytes)
        cap = max_frames * s->frame_bytes;
    if (old)
        gls_block_advise(d + old, cap - old);
    s->data = d;
    s->cap_frames = cap / s->frame_bytes;
    return GLS_OK;
}

/* The next free frame of the store in *dst. */
static gls_status store_next(frame_store *s, uint8_t **dst)
{
    if (s->n == s->cap_frames) {
        const gls_status st = store_reserve(s, s->n + 1);
        if (st != GLS_OK)
            return st;
    }
    *dst = s->data + s->n * s->frame_bytes;
    s->n++;
    return GLS_OK;
}

typedef struct {
    const char *path;
    gls_diag *diag;
    AVFormatContext *fmt;
    AVStream *vs;
    const AVCodec *codec;
    AVCodecContext *dec;
    AVPacket *pkt;
    AVFrame *frame;
    struct SwsContext *sws;
    enum AVPixelFormat sws_fmt;
    int colour;
    int width, height;
    uint8_t lut_limited[256];
    frame_store store;
    size_t max_frames;
    const gls_video_read_options *o; /* the frame texts' callback */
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

/* Sets r's diagnostic (the file, then the message); returns st. */
#define FAIL(r, st, ...)                                                     \
    (gls_diag_at((r)->diag, (r)->path, 0, 0, NULL),                          \
     gls_diag_set((r)->diag, __VA_ARGS__), (st))

/* ---- convert: a decoded frame as luma ----------------------------------- */

/* Non-zero if chroma far from neutral marks f (a YUV frame) as colour. */
static int chroma_has_colour(const reader *r, const AVFrame *f,
                             const AVPixFmtDescriptor *desc)
{
    if (!desc || desc->nb_components < 3 || !f->data[1])
        return 0;
    const int cw = AV_CEIL_RSHIFT(r->width, desc->log2_chroma_w);
    const int ch = AV_CEIL_RSHIFT(r->height, desc->log2_chroma_h);
    for (int y = 0; y < ch; y += 4)
        for (int x = 0; x < cw; x += 4) {
            const int u = f->data[1][y * f->linesize[1] + x];
            if (u < 118 || u > 138)
                return 1;
        }
    return 0;
}

/* Writes the decoded frame's luma to dst (width x height, stride width). */
static gls_status convert_frame(reader *r, uint8_t *dst)
{
    const AVFrame *f = r->frame;
    const size_t w = (size_t)r->width, h = (size_t)r->height;
    const enum AVPixelFormat pf = (enum AVPixelFormat)f->format;
    const AVPixFmtDescriptor *desc = av_pix_fmt_desc_get(pf);
    if (desc && (desc->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL)))
        r->colour = 1;
    int full = 0;
    if (luma_plane_format(pf, &full)) {
        if (f->color_range == AVCOL_RANGE_JPEG)
            full = 1;
        if (full) {
            av_image_copy_plane(dst, (int)w, f->data[0], f->linesize[0],
                                (int)w, (int)h);
        } else {
            for (size_t y = 0; y < h; y++) {
                const uint8_t *src =
                    f->data[0] + (ptrdiff_t)y * f->linesize[0];
                uint8_t *d = dst + y * w;
                for (size_t x = 0; x < w; x++)
                    d[x] = r->lut_limited[src[x]];
            }
        }
        if (!r->colour)
            r->colour = chroma_has_colour(r, f, desc);
        return GLS_OK;
    }
    if (!r->sws || r->sws_fmt != pf) {
        sws_freeContext(r->sws);
        r->sws = sws_getContext(r->width, r->height, pf, r->width, r->height,
                                AV_PIX_FMT_GRAY8, SWS_BICUBIC, NULL, NULL,
                                NULL);
        r->sws_fmt = pf;
        if (!r->sws)
            return FAIL(r, GLS_EUNSUPPORTED,
                        "cannot convert pixel format %s to greyscale",
                        av_get_pix_fmt_name(pf) ? av_get_pix_fmt_name(pf)
                                                : "?");
    }
    uint8_t *planes[4] = {dst, NULL, NULL, NULL};
    int strides[4] = {r->width, 0, 0, 0};
    sws_scale(r->sws, (const uint8_t *const *)f->data, f->linesize, 0,
              r->height, planes, strides);
    return GLS_OK;
}

/* ---- store: the decoded frame into the clip ------------------------------ */

static gls_status take_frame(reader *r)
{
    const AVFrame *f = r->frame;
    if (f->width != r->width || f->height != r->height)
        return FAIL(r, GLS_EFORMAT, "frame %zu is %dx%d, the first was "
                    "%dx%d: a clip must keep one size", r->store.n + 1,
                    f->width, f->height, r->width, r->height);
    if (r->max_frames && r->store.n >= r->max_frames)
        return GLS_OK;
    if (r->o->frame_text && r->o->frame_text_key) {
        const AVDictionaryEntry *e =
            av_dict_get(f->metadata, r->o->frame_text_key, NULL, 0);
        if (e)
            r->o->frame_text(r->o->frame_text_user, r->store.n, e->value);
    }
    uint8_t *dst = NULL;
    const gls_status st = store_next(&r->store, &dst);
    if (st == GLS_ERANGE)
        return FAIL(r, st, "clip larger than %zu bytes in memory after %zu "
                    "frames: cut it or raise the limit", r->store.max_bytes,
                    r->store.n);
    if (st != GLS_OK)
        return st;
    return convert_frame(r, dst);
}

/* ---- decode: packets in, frames out -------------------------------------- */

/* Takes every frame the decoder has ready. */
static gls_status drain(reader *r)
{
    char eb[256];
    for (;;) {
        const int ret = avcodec_receive_frame(r->dec, r->frame);
        if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF)
            return GLS_OK;
        if (ret < 0)
            return FAIL(r, GLS_EFORMAT, "corrupt video: frame %zu does not "
                        "decode (%s)", r->store.n + 1,
                        gls_ff_err(ret, eb, sizeof eb));
        if (r->frame->decode_error_flags ||
            (r->frame->flags & AV_FRAME_FLAG_CORRUPT)) {
            av_frame_unref(r->frame);
            return FAIL(r, GLS_EFORMAT, "corrupt video: frame %zu is "
                        "damaged", r->store.n + 1);
        }
        const gls_status st = take_frame(r);
        av_frame_unref(r->frame);
        if (st != GLS_OK)
            return st;
    }
}

static gls_status decode_all(reader *r)
{
    char eb[256];
    for (;;) {
        int ret = av_read_frame(r->fmt, r->pkt);
        if (ret == AVERROR_EOF)
            break;
        if (ret < 0)
            return FAIL(r, GLS_EFORMAT, "corrupt or truncated video after "
                        "%zu frames (%s)", r->store.n,
                        gls_ff_err(ret, eb, sizeof eb));
        if (r->pkt->stream_index != r->vs->index) {
            av_packet_unref(r->pkt);
            continue;
        }
        if (r->pkt->flags & AV_PKT_FLAG_CORRUPT) {
            av_packet_unref(r->pkt);
            return FAIL(r, GLS_EFORMAT, "corrupt or truncated video: packet "
                        "%zu is damaged", r->store.n + 1);
        }
        ret = avcodec_send_packet(r->dec, r->pkt);
        av_packet_unref(r->pkt);
        if (ret < 0 && ret != AVERROR(EAGAIN))
            return FAIL(r, GLS_EFORMAT, "corrupt video: frame %zu does not "
                        "decode (%s)", r->store.n + 1,
                        gls_ff_err(ret, eb, sizeof eb));
        const gls_status st = drain(r);
        if (st != GLS_OK)
            return st;
        if (r->max_frames && r->store.n >= r->max_frames)
            break;
    }
    /* Flush the decoder's delayed frames. */
    if (avcodec_send_packet(r->dec, NULL) >= 0)
        return drain(r);
    return GLS_OK;
}

/* ---- probe: the file, its video stream, the decoder ----------------------- */

static int is_pattern(const char *path)
{
    return strchr(path, '%') != NULL || strchr(path, '*') != NULL ||
           strchr(path, '?') != NULL;
}

/* A single file must exist, be readable and hold something. */
static gls_status check_file(reader *r)
{
    struct stat sb;
    if (stat(r->path, &sb) != 0)
        return FAIL(r, GLS_EIO, "cannot open video: %s", strerror(errno));
    if (S_ISDIR(sb.st_mode))
        return FAIL(r, GLS_EIO, "is a directory; give a video file or an "
                    "image pattern such as DIR/frame_%%04d.png");
    if (sb.st_size == 0)
        return FAIL(r, GLS_ENODATA, "empty file: no video in it");
    if (access(r->path, R_OK) != 0)
        return FAIL(r, GLS_EIO, "cannot open video: %s", strerror(errno));
    return GLS_OK;
}

/* Opens the container and finds its first video stream (r->vs). */
static gls_status probe(reader *r)
{
    char eb[256];
    const int pattern = is_pattern(r->path);
    if (!pattern) {
        const gls_status st = check_file(r);
        if (st != GLS_OK)
            return st;
    }
    AVDictionary *fopts = NULL;
    const AVInputFormat *ifmt = NULL;
    if (pattern) {
        ifmt = av_find_input_format("image2");
        av_dict_set(&fopts, "pattern_type",
                    strchr(r->path, '%') ? "sequence" : "glob", 0);
    }
    char local[4200];
    const int glob = pattern && !strchr(r->path, '%');
    int ret = avformat_open_input(
        &r->fmt, glob ? r->path : gls_ff_local(r->path, local, sizeof local),
        ifmt, &fopts);
    av_dict_free(&fopts);
    if (ret < 0) {
        const int bad = ret == AVERROR_INVALIDDATA || ret == AVERROR_EOF;
        if (pattern && (ret == AVERROR(ENOENT) || ret == AVERROR(EIO)))
            return FAIL(r, GLS_EIO, "no image matches this pattern (%s)",
                        gls_ff_err(ret, eb, sizeof eb));
        if (bad)
            return FAIL(r, GLS_EFORMAT, "not a video FFmpeg can read "
                        "(unknown, corrupt or truncated container)");
        return FAIL(r, GLS_EIO, "cannot open video: %s",
                    gls_ff_err(ret, eb, sizeof eb));
    }
    ret = avformat_find_stream_info(r->fmt, NULL);
    if (ret < 0)
        return FAIL(r, GLS_EFORMAT, "cannot read the video's streams: %s",
                    gls_ff_err(ret, eb, sizeof eb));
    for (unsigned i = 0; i < r->fmt->nb_streams && !r->vs; i++)
        if (r->fmt->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_VIDEO)
            r->vs = r->fmt->streams[i];
    if (!r->vs)
        return FAIL(r, GLS_ENODATA, "no video stream in this file");
    return GLS_OK;
}

/* Finds and opens the decoder of r->vs, strict about damage. */
static gls_status open_decoder(reader *r, int threads)
{
    char eb[256];
    const AVCodecParameters *par = r->vs->codecpar;
    r->codec = avcodec_find_decoder(par->codec_id);
    if (!r->codec) {
        const char *name = avcodec_get_name(par->codec_id);
        char tag[AV_FOURCC_MAX_STRING_SIZE];
        av_fourcc_make_string(tag, par->codec_tag);
        if (par->codec_id == AV_CODEC_ID_NONE)
            return FAIL(r, GLS_EUNSUPPORTED, "unsupported codec: FFmpeg "
                        "knows no codec with the tag %s; convert the video "
                        "to FFV1, H.264 or PNG frames", tag);
        return FAIL(r, GLS_EUNSUPPORTED, "unsupported codec '%s' (tag %s): "
                    "this FFmpeg cannot decode it; convert the video to "
                    "FFV1, H.264 or PNG frames", name ? name : "?", tag);
    }
    r->dec = avcodec_alloc_context3(r->codec);
    r->pkt = av_packet_alloc();
    r->frame = av_frame_alloc();
    if (!r->dec || !r->pkt || !r->frame ||
        avcodec_parameters_to_context(r->dec, par) < 0)
        return GLS_ENOMEM;
    if (threads <= 0 && par->width > 0 && par->height > 0 &&
        (size_t)par->width * (size_t)par->height <= GLS_VIDEO_SMALL_FRAME_PX)
        threads = 1;
    r->dec->thread_count = threads > 0 ? threads : 0;
    /* Strict: a damaged frame is an error, not concealed. The TIFF decoder
     * calls unknown tags errors, so it is spared the explode flag. */
    r->dec->err_recognition = AV_EF_CRCCHECK;
    if (par->codec_id != AV_CODEC_ID_TIFF)
        r->dec->err_recognition |= AV_EF_EXPLODE;
    const int ret = avcodec_open2(r->dec, r->codec, NULL);
    if (ret < 0)
        return FAIL(r, GLS_EUNSUPPORTED, "cannot open the %s decoder: %s",
                    r->codec->name, gls_ff_err(ret, eb, sizeof eb));
    r->width = par->width;
    r->height = par->height;
    if (r->width <= 0 || r->height <= 0)
        return FAIL(r, GLS_EFORMAT, "video stream has no frame size (%dx%d)",
                    r->width, r->height);
    return GLS_OK;
}

/* The number of frames the container promises (its count, else its
 * duration times its rate), or 0 if it says neither. */
static size_t expected_frames(const reader *r)
{
    const AVStream *vs = r->vs;
    if (vs->nb_frames > 0)
        return (size_t)vs->nb_frames;
    AVRational rate = vs->avg_frame_rate;
    if (rate.num <= 0 || rate.den <= 0)
        return 0;
    double dur_s = 0.0;
    if (vs->duration > 0 && vs->time_base.num > 0)
        dur_s = (double)vs->duration * av_q2d(vs->time_base);
    else if (r->fmt->duration > 0)
        dur_s = (double)r->fmt->duration / AV_TIME_BASE;
    const double n = dur_s * av_q2d(rate) + 1.0;
    return n > 0.0 && n < 1e9 ? (size_t)n : 0;
}

/* Sizes the store: the promised frame count (at most max_frames) at once,
 * so that the block is not copied as it grows. */
static gls_status prepare_store(reader *r, size_t max_bytes)
{
    for (int v = 0; v < 256; v++) {
        const int y = (v - 16) * 255 + 109;
        const int e = y < 0 ? 0 : y / 219;
        r->lut_limited[v] = (uint8_t)(e > 255 ? 255 : e);
    }
    r->store.frame_bytes = (size_t)r->width * (size_t)r->height;
    r->store.max_bytes = max_bytes;
    size_t want = expected_frames(r);
    if (r->max_frames && (want == 0 || want > r->max_frames))
        want = r->max_frames;
    if (want == 0)
        want = 64;
    const gls_status st = store_reserve(&r->store, want);
    /* A store too small for even one frame reports at the first frame. */
    return st == GLS_ERANGE ? GLS_OK : st;
}

/* ---- the clip ------------------------------------------------------------- */

static gls_status finish_clip(reader *r, gls_clip **out)
{
    const AVStream *vs = r->vs;
    if (r->store.n == 0)
        return FAIL(r, GLS_ENODATA, "the video has no frames");
    if (!r->max_frames && vs->nb_frames > 0 &&
        (int64_t)r->store.n < vs->nb_frames)
        return FAIL(r, GLS_EFORMAT, "truncated video: its header promises "
                    "%lld frames, only %zu decode", (long long)vs->nb_frames,
                    r->store.n);
    gls_clip *c = calloc(1, sizeof *c);
    if (!c)
        return GLS_ENOMEM;
    /* Give back the unused tail of the store. */
    uint8_t *shrunk = r->store.n < r->store.cap_frames
                          ? realloc(r->store.data,
                                    r->store.n * r->store.frame_bytes)
                          : NULL;
    c->data = shrunk ? shrunk : r->store.data;
    r->store.data = NULL;
    c->width = (size_t)r->width;
    c->height = (size_t)r->height;
    c->n = r->store.n;
    c->colour = r->colour;
    AVRational rate = vs->avg_frame_rate;
    if (rate.num <= 0 || rate.den <= 0)
        rate = vs->r_frame_rate;
    c->fps_container = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
    snprintf(c->codec, sizeof c->codec, "%s", r->codec->name);
    snprintf(c->format, sizeof c->format, "%s", r->fmt->iformat->name);
    *out = c;
    return GLS_OK;
}

gls_status gls_video_read(const char *path, const gls_video_read_options *o,
                          gls_clip **out, gls_diag *diag)
{
    const gls_video_read_options opt =
        o ? *o : gls_video_read_default_options();
    reader r;
    memset(&r, 0, sizeof r);
    r.path = path;
    r.diag = diag;
    r.max_frames = opt.max_frames;
    r.o = &opt;
    *out = NULL;
    gls_ff_forget();
    gls_status st = probe(&r);
    if (st == GLS_OK)
        st = open_decoder(&r, opt.threads);
    if (st == GLS_OK)
        st = prepare_store(&r, opt.max_bytes);
    if (st == GLS_OK)
        st = decode_all(&r);
    if (st == GLS_OK)
        st = finish_clip(&r, out);
    if (st == GLS_ENOMEM)
        (void)FAIL(&r, st, "out of memory while decoding");
    reader_close(&r);
    return st;
}
