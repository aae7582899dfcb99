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
 * Writing (for synthetic test videos and segmentation masks) encodes a
 * greyscale clip losslessly (FFV1 in Matroska or AVI, PNG frames, H.264
 * with qp 0) or lossily (MPEG-4 part 2, H.264 at a chosen quality),
 * atomically, with a codec from a table (gls_vcodec_type).
 *
 * The clip's memory is asked of the system in large pages where it has
 * them (Linux transparent huge pages): a clip is written once and read
 * many times, and on virtual machines small pages make both slow. */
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

/* Frames of at most this many pixels are decoded by one thread unless
 * gls_video_read_options.threads says otherwise. */
#define GLS_VIDEO_SMALL_FRAME_PX ((size_t)512 * 512)

/* Options of gls_video_read. */
typedef struct {
    size_t max_frames;  /* stop after this many frames; 0: all */
    size_t max_bytes;   /* refuse clips larger than this in memory */
    /* Decoder threads; 0: the library's choice: one for frames of at
     * most GLS_VIDEO_SMALL_FRAME_PX pixels (a 256 x 256 frame decodes in
     * some 25 us, and FFmpeg's frame threads cost more CPU in hand-offs
     * and per-thread buffers, about 60 % more for a 4000-frame clip,
     * than they save in wall-clock time), as many as FFmpeg likes for
     * larger frames. A caller with idle cores (one input of a batch) can
     * ask for more. */
    int threads;
    /* Optional: frame_text(frame_text_user, k, text) is called for every
     * frame k (0-based) whose metadata has the key frame_text_key (a PNG
     * image's tEXt chunk); text lives only during the call. NULL: not
     * looked for. */
    const char *frame_text_key;
    void (*frame_text)(void *user, size_t k, const char *text);
    void *frame_text_user;
} gls_video_read_options;

/* Returns the defaults: all frames, at most 4 GiB, threads 0, no frame
 * texts. */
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

/* ---- writing ------------------------------------------------------------
 *
 * Encoders are types, as GSL's steppers: one table of gls_vcodec_type,
 * each entry naming its FFmpeg encoder, options and the container it is
 * usually written in. Adding a codec is one entry in that table
 * (src/extract/video_write.c) and one pointer declared here. */

/* A video codec gls_video_write can use. Read-only; the library owns it. */
typedef struct {
    const char *name;      /* what gls_vcodec_parse takes: "ffv1", ... */
    const char *encoder;   /* FFmpeg's encoder: "ffv1", "libx264", ... */
    const char *extension; /* the usual output name's ending: ".mkv",
                              ".mp4", "_%04d.tif" (an image sequence) */
    int lossless;          /* frames read back equal those written */
    int grey;              /* kept as 8-bit full-range grey; else limited-
                              range YUV 4:2:0 with neutral chroma */
    const char *options;   /* FFmpeg encoder options, "key=value:..." */
    const char *quality_option; /* option that quality sets ("crf"); NULL:
                                   the codec takes no quality */
    int quality_scale;     /* the option's value is quality times this */
    int quality_default, quality_min, quality_max;
} gls_vcodec_type;

/* The codecs: lossless FFV1 (.mkv or .avi), lossless PNG frames (.avi,
 * .mkv, or a .png pattern), H.264 at qp 0 (lossless, .mkv or .mp4), H.264
 * at crf quality (lossy, .mkv or .mp4), MPEG-4 part 2 at qscale quality
 * (lossy, .avi, .mkv or .mp4), TIFF frames (a .tif pattern). */
extern const gls_vcodec_type *const gls_vcodec_ffv1;
extern const gls_vcodec_type *const gls_vcodec_png;
extern const gls_vcodec_type *const gls_vcodec_x264_lossless;
extern const gls_vcodec_type *const gls_vcodec_x264;
extern const gls_vcodec_type *const gls_vcodec_mpeg4;
extern const gls_vcodec_type *const gls_vcodec_tiff;

/* Returns the number of codecs in the table; gls_vcodec_type_at(i) for
 * i below it returns each (NULL past the end), in a fixed order. */
size_t gls_vcodec_type_count(void);
const gls_vcodec_type *gls_vcodec_type_at(size_t i);

/* Returns in *codec the codec whose name is name ("ffv1", "png",
 * "x264-lossless", "x264", "mpeg4", "tiff"). Returns GLS_OK, or GLS_EINVAL
 * (and leaves *codec alone) for any other name. */
gls_status gls_vcodec_parse(const char *name, const gls_vcodec_type **codec);

/* Returns non-zero if this FFmpeg build has an encoder for codec. */
int gls_vcodec_available(const gls_vcodec_type *codec);

/* Options of gls_video_write. */
typedef struct {
    const gls_vcodec_type *codec;
    double fps;          /* frame rate stored in the container (> 0) */
    int quality;         /* the codec's quality (x264: crf 0-51, default 23;
                            mpeg4: qscale 1-31, default 4); 0: the codec's
                            default; ignored by codecs without quality */
    /* Optional progress report, fraction of the frames encoded in [0, 1],
     * called about every 1 % of them; may be NULL. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
    /* Optional, PNG frames only (gls_vcodec_png): frame k gets a tEXt
     * chunk with keyword frame_text_key (1-79 Latin-1 letters) and the text
     * frame_text(frame_text_user, k) returns (NULL: none for that frame;
     * it must stay valid until the next call). NULL: no texts. */
    const char *frame_text_key;
    const char *(*frame_text)(void *user, size_t k);
    void *frame_text_user;
} gls_video_write_options;

/* Returns the defaults: FFV1, 4000 fps, quality 0 (codec default), no
 * progress report, no frame texts. */
gls_video_write_options gls_video_write_default_options(void);

/* Encodes clip c to path (container from its extension: .mkv, .avi, .mp4,
 * .mov), atomically: a temporary file beside it is renamed over path only
 * when everything is written. A path ending .png or .tif with a printf
 * pattern ("f_%04d.png", numbered from 1) writes an image sequence, one
 * file per frame: they are written into a temporary folder beside them
 * and moved into place only when all are written. Frames stay greyscale
 * where the codec allows (FFV1, PNG, TIFF, H.264), else (MPEG-4) they
 * become limited-range YUV 4:2:0 with neutral chroma. Containers whose
 * clock cannot hold the rate (Matroska counts milliseconds; AVI stores
 * rates above 1000 fps as 600) get frames one clock tick apart, so they
 * state a wrong rate, as many high-speed cameras' files do; *fps_stored
 * (may be NULL) receives the rate the container states. MP4 and MOV keep
 * it. Returns GLS_OK; GLS_EUNSUPPORTED if the encoder or container is
 * absent; GLS_EIO; GLS_ERANGE for bad options (a frame rate not above 0,
 * a quality outside the codec's range, frames over 16384 px, several
 * frames to one image); GLS_ENOMEM. */
gls_status gls_video_write(const char *path, const gls_clip *c,
                           const gls_video_write_options *o,
                           double *fps_stored, gls_diag *diag);

/* Writes a per-frame segmentation mask m (8-bit grey, as BAGLS: 255 on
 * the glottis, 0 elsewhere; any values are kept as they are) losslessly,
 * in the form its name asks for: a printf pattern ending .png
 * ("mask_%04d.png", numbered from 1) gives a PNG sequence, a name ending
 * .mkv or .avi an FFV1 video at fps. Atomic as gls_video_write, and
 * *fps_stored (may be NULL) is as there. Returns as gls_video_write, and
 * GLS_EINVAL for any other name. */
gls_status gls_video_write_mask(const char *path, const gls_clip *m,
                                double fps, double *fps_stored,
                                gls_diag *diag);

/* The options gls_video_write_mask writes path with (its codec chosen by
 * the name, fps) into *o, for a caller that adds to them (the PNG frames'
 * texts). Returns GLS_OK, or GLS_EINVAL for a name it does not write. */
gls_status gls_video_mask_options(const char *path, double fps,
                                  gls_video_write_options *o, gls_diag *diag);

/* ---- FFmpeg's messages ---------------------------------------------------
 *
 * FFmpeg logs through one process-wide callback (av_log_set_callback),
 * by default to stderr. The library never changes it on its own. A
 * program that wants FFmpeg quiet and its last error quoted in the
 * library's diagnostics calls gls_video_log_capture() once, early in main
 * (before other threads use FFmpeg); a host with its own FFmpeg logging
 * does not, and then diagnostics give FFmpeg's error code text alone. */

/* Installs a log callback that drops FFmpeg's messages and keeps, per
 * thread, the last one of error level or worse, which the next failing
 * gls_video_read or gls_video_write of that thread quotes ("FFmpeg says:
 * ..."). Process-wide; calling it again is harmless. */
void gls_video_log_capture(void);

#ifdef __cplusplus
}
#endif

#endif
