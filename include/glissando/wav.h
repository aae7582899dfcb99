/* glissando — the model's voice as a WAV file (libsndfile).
 *
 * A voice file has two channels at GLS_WAV_RATE_HZ, 16-bit PCM:
 *   1. the glottal volume flow U(t) minus its mean (the mean is a steady
 *      stream of air, not sound), and
 *   2. dU/dt, a crude radiated sound pressure (lip radiation is roughly a
 *      time derivative; there is no vocal tract): this is the channel to
 *      listen to.
 * Each channel is scaled on its own so that its largest magnitude is
 * GLS_WAV_PEAK of full scale: loud, and never clipped. Files are written
 * whole or not at all (temporary file, then rename). */
#ifndef GLISSANDO_WAV_H
#define GLISSANDO_WAV_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/schedule.h"
#include "glissando/simulate.h"
#include "glissando/output.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sampling rate of voice files (Hz). */
#define GLS_WAV_RATE_HZ 44100.0
/* Peak magnitude of each channel, as a fraction of full scale. */
#define GLS_WAV_PEAK 0.9

/* Writes nch channels (1 to 8) of n frames each, channels[c][i], as a
 * 16-bit PCM WAV file at rate_hz, each channel scaled by peak / max|x|
 * (0 < peak <= 1; an all-zero channel stays zero). Non-finite samples are
 * an error. Returns GLS_OK, GLS_EINVAL, GLS_ERANGE (bad rate, peak or a
 * non-finite sample), GLS_ENOMEM, or GLS_EIO with diag naming the file.
 * The file joins batch (glissando/output.h: renamed into place when the
 * batch ends; NULL: at once). */
gls_status gls_wav_write(const char *path, double rate_hz,
                         const double *const *channels, size_t nch, size_t n,
                         double peak, gls_output_batch *batch,
                         gls_diag *diag);

/* Computes the two voice channels from n >= 3 flow samples (m^3/s) at
 * fs_hz into ac (flow minus its mean) and dudt (central differences,
 * m^3/s^2; one-sided at the ends), each of n values, caller-owned.
 * Returns GLS_OK or GLS_EINVAL. */
gls_status gls_wav_voice_channels(const double *flow_m3_per_s, size_t n,
                                  double fs_hz, double *ac, double *dudt);

/* Writes the voice file (see above) of n flow samples at fs_hz, which
 * should be GLS_WAV_RATE_HZ for a file that plays at the right pitch.
 * Returns as gls_wav_write. */
gls_status gls_wav_write_voice(const char *path, const double *flow_m3_per_s,
                               size_t n, double fs_hz, gls_output_batch *batch,
                               gls_diag *diag);

/* Simulates model p under schedule s with options o, but at the output rate
 * GLS_WAV_RATE_HZ and its default RK4 step (o->fs_hz and
 * o->steps_per_sample are ignored; duration, warm-up, Theta, dm/dt term and
 * initial state are kept), and writes the voice file to path. So the sound
 * is the model itself at 44.1 kHz, not a resampled recording. The file
 * joins batch, as for gls_wav_write. Returns as gls_simulate or
 * gls_wav_write. */
gls_status gls_wav_simulate_voice(const char *path, const gls_model_params *p,
                                  const gls_schedule *s,
                                  const gls_simulate_options *o,
                                  gls_output_batch *batch, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
