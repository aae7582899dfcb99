/* Private to the video module (video.c, video_read.c, video_write.c):
 * FFmpeg's error text. */
#ifndef GLS_EXTRACT_VIDEO_FF_H
#define GLS_EXTRACT_VIDEO_FF_H

#include <stddef.h>
#include <stdint.h>

/* Forgets this thread's last FFmpeg message (at the start of each call
 * into the module, so that a diagnostic quotes only its own). */
void gls_ff_forget(void);

/* FFmpeg's description of err in buf (n bytes), with its last logged
 * error if gls_video_log_capture is installed and one was logged. */
const char *gls_ff_err(int err, char *buf, size_t n);

/* path as FFmpeg must be given a local file: "file:" before a name with a
 * colon (else "a:b.mkv" is protocol "a"), into buf of n bytes; path
 * itself otherwise. Not for globs (glob(3) would look for "file:"). */
const char *gls_ff_local(const char *path, char *buf, size_t n);

#endif
