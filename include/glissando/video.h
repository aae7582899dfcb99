/* glissando — high-speed videos as greyscale frames, in and out.
 *
 * Reading goes through FFmpeg (libavformat, libavcodec, libswscale): AVI,
 * MP4, MKV and any other container FFmpeg knows, and image sequences (PNG,
 * TIFF, ...) named by a printf pattern ("frame_%04d.png") or a glob
 * ("frames/\*.png"). Every frame, colour or not, is converted to 8-bit
 * luma, the one plane the glottis segmentation needs. The whole clip is
 * held in memory as one contiguous block (a 4000 fps second of 256 x 256
 * video is 262 MB); gls_video_read_options.max_bytes caps it.
 *
 * Writing (for synthetic test videos) encodes a greyscale clip losslessly
 * (FFV1 in Matroska or AVI, PNG frames in AVI, H.264 with qp 0) or lossily
 * (MPEG-4 part 2, H.264 at a chosen quality), atomically. */
#ifndef GLISSANDO_VIDEO_H
#define GLISSANDO_VIDEO_H

#include <stddef.h>
#include <stdint.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A greyscale clip: n frames of width x height pixels, row-major, frame k
 * at data + k * width * height. One allocation besides the struct. */
typedef struct {
    size_t width, height;  /* pixels */
    size_t n;              /* frames */
    uint8_t *data;         /* n * width * height luma values */
    double fps_container;  /* frame rate the container states; 0 unknown */
    int colour;            /* non-zero if the source frames had colour */
    char codec[32];        /* decoder name ("ffv1", "h264", ...) */
    char format[32];       /* container or demuxer name */
} gls_clip;

/* Allocates a clip of n frames of width x height, zero-filled, in *out.
 * Returns GLS_OK, GLS_ERANGE (a zero size or one whose byte count
 * overflows) or GLS_ENOMEM. Free with gls_clip_free. */
gls_status gls_clip_alloc(gls_clip **out, size_t width, size_t height,
                          size_t n);

/* Frees c; NULL is allowed. */
void gls_clip_free(gls_clip *c);

/* Returns frame k of c (k < c->n). */
static inline uint8_t *gls_clip_frame(const gls_clip *c, size_t k)
{
    return c->data + k * c->width * c->height;
}

/* Options of gls_video_read. */
typedef struct {
    size_t max_frames;  /* stop after this many frames; 0: all */
    size_t max_bytes;   /* refuse clips larger than this in memory */
    int threads;        /* decoder threads; 0: as many as FFmpeg likes */
} gls_video_read_options;

/* Returns the defaults: all frames, at most 4 GiB, threads 0. */
gls_video_read_options gls_video_read_default_options(void);

/* Decodes the video at path into a new greyscale clip in *out. A path with
 * '%' is an image-sequence pattern (printf style, "f_%04d.png"), one with
 * '*' or '?' a glob. Decoding is strict: a packet that fails to decode,
 * a stream that ends before the frame count its header states, or an
 * unreadable packet is an error, not concealed. Returns GLS_OK; GLS_EIO
 * if the file cannot be opened or read; GLS_EFORMAT for data FFmpeg
 * cannot parse or that is corrupt or truncated; GLS_EUNSUPPORTED for a
 * codec this FFmpeg cannot decode; GLS_ENODATA for no video stream or zero
 * frames; GLS_ERANGE if the clip exceeds o->max_bytes; GLS_ENOMEM. diag
 * names the file and says what is wrong. o may be NULL (defaults). *out is
 * NULL on failure. Free with gls_clip_free. */
gls_status gls_video_read(const char *path, const gls_video_read_options *o,
                          gls_clip **out, gls_diag *diag);

/* Encoders for gls_video_write. */
typedef enum {
    GLS_VCODEC_FFV1 = 0,     /* lossless FFV1 (.mkv or .avi) */
    GLS_VCODEC_PNG = 1,      /* lossless PNG frames (.avi, .mkv) */
    GLS_VCODEC_X264_LOSSLESS = 2, /* H.264, qp 0 (.mkv, .mp4) */
    GLS_VCODEC_X264 = 3,     /* H.264 lossy at quality crf (.mkv, .mp4) */
    GLS_VCODEC_MPEG4 = 4,    /* MPEG-4 part 2 lossy at quantiser q (.avi,
                                .mkv, .mp4) */
    GLS_VCODEC_TIFF = 5      /* TIFF frames (an image sequence, see below) */
} gls_vcodec;

/* Returns the codec named "ffv1", "png", "x264-lossless", "x264",
 * "mpeg4" or "tiff" in *codec. Returns GLS_EINVAL for anything else. */
gls_status gls_vcodec_parse(const char *name, gls_vcodec *codec);

/* Returns non-zero if this FFmpeg build has an encoder for codec. */
int gls_vcodec_available(gls_vcodec codec);

/* Options of gls_video_write. */
typedef struct {
    gls_vcodec codec;
    double fps;          /* frame rate stored in the container (> 0) */
    int quality;         /* x264: crf (0-51, default 23); mpeg4: qscale
                            (1-31, default 4); ignored by lossless codecs */
} gls_video_write_options;

/* Returns the defaults: FFV1, 4000 fps, quality 0 (codec default). */
gls_video_write_options gls_video_write_default_options(void);

/* Encodes clip c to path (container from its extension: .mkv, .avi, .mp4,
 * .mov), atomically: a temporary file beside it is renamed over path only
 * when everything is written. A path ending .png or .tif with a printf
 * pattern ("f_%04d.png", numbered from 1) writes an image sequence, one
 * file per frame, in place (not atomically). Frames stay greyscale where the codec
 * allows (FFV1, PNG, TIFF, H.264), else (MPEG-4) they become limited-
 * range YUV 4:2:0 with neutral chroma. Containers whose clock cannot
 * hold the rate (Matroska counts milliseconds; AVI stores rates above
 * 1000 fps as 600) get frames one clock tick apart, so they state a
 * wrong rate, as many high-speed cameras' files do; *fps_stored (may be
 * NULL) receives the rate the container states. MP4 and MOV keep it.
 * Returns GLS_OK; GLS_EUNSUPPORTED if the encoder or container is absent;
 * GLS_EIO; GLS_ERANGE for bad options; GLS_ENOMEM. */
gls_status gls_video_write(const char *path, const gls_clip *c,
                           const gls_video_write_options *o,
                           double *fps_stored, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
