/* glissando — audio input (WAV and the other formats libsndfile reads).
 *
 * An audio file here is a recording to analyse (for example an EGG or a
 * microphone signal), read whole into memory as one channel. */
#ifndef GLISSANDO_AUDIO_H
#define GLISSANDO_AUDIO_H

#include <stddef.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads the audio file at path into *samples (n values, normalised to
 * [-1, 1] full scale for integer formats) at *fs_hz. Several channels are
 * mixed down to one by averaging them frame by frame. On success the
 * caller owns *samples and frees it with free(). Returns GLS_OK; GLS_EIO
 * if the file is missing or unreadable; GLS_EFORMAT if it is not audio
 * libsndfile knows, is corrupt, has a bad rate, or holds non-finite
 * samples; GLS_ENODATA if it holds no samples; GLS_ENOMEM. On failure
 * *samples is NULL, *n and *fs_hz are 0, and diag (may be NULL) names the
 * file and says what is wrong. */
gls_status gls_audio_read(const char *path, double **samples, size_t *n,
                          double *fs_hz, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
