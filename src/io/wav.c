/* The model's voice as a WAV file (see glissando/wav.h). */
#include "glissando/wav.h"

#include <math.h>
#include <sndfile.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/output.h"

#define MAX_CHANNELS 8
#define CHUNK_FRAMES 4096

gls_status gls_wav_write(const char *path, double rate_hz,
                         const double *const *channels, size_t nch, size_t n,
                         double peak, gls_output_batch *batch,
                         gls_diag *diag)
{
    if (!path || !channels || nch < 1 || nch > MAX_CHANNELS || n == 0)
        return GLS_EINVAL;
    if (!isfinite(rate_hz) || rate_hz < 1.0 || rate_hz > 768000.0 ||
        fabs(rate_hz - nearbyint(rate_hz)) > 1e-9) {
        gls_diag_set(diag, "WAV rate %g Hz must be a whole number of Hz "
                     "from 1 to 768000", rate_hz);
        return GLS_ERANGE;
    }
    if (!(peak > 0.0 && peak <= 1.0)) {
        gls_diag_set(diag, "WAV peak %g must be in (0, 1]", peak);
        return GLS_ERANGE;
    }
    if (n > (size_t)INT64_MAX / nch) {
        gls_diag_set(diag, "too many samples for a WAV file");
        return GLS_ERANGE;
    }
    double gain[MAX_CHANNELS];
    for (size_t c = 0; c < nch; c++) {
        if (!channels[c])
            return GLS_EINVAL;
        double m = 0.0;
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(channels[c][i])) {
                gls_diag_set(diag, "channel %zu sample %zu is not finite",
                             c + 1, i);
                return GLS_ERANGE;
            }
            m = fmax(m, fabs(channels[c][i]));
        }
        gain[c] = m > 0.0 ? peak / m : 0.0;
    }
    /* A canonical RIFF WAV (16-bit PCM) stays within 4 GiB. */
    if ((double)n * (double)nch * 2.0 > 4.0e9) {
        gls_diag_set(diag, "%zu frames of %zu channels exceed a WAV file's "
                     "4 GiB", n, nch);
        return GLS_ERANGE;
    }
    double *buf = malloc(CHUNK_FRAMES * nch * sizeof *buf);
    if (!buf)
        return GLS_ENOMEM;

    gls_output o;
    gls_status st = gls_output_open_in(&o, batch, path, diag);
    if (st != GLS_OK) {
        free(buf);
        return st;
    }
    SF_INFO info;
    memset(&info, 0, sizeof info);
    info.samplerate = (int)nearbyint(rate_hz);
    info.channels = (int)nch;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    /* libsndfile writes through the temporary file's descriptor; the FILE
     * above it stays empty and only closes and renames. */
    SNDFILE *sf = sf_open_fd(fileno(o.fp), SFM_WRITE, &info, 0);
    if (!sf) {
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", path);
        gls_diag_set(diag, "cannot write WAV %s: %s", path, sf_strerror(NULL));
        gls_output_abort(&o);
        free(buf);
        return GLS_EIO;
    }
    int bad = 0;
    for (size_t i0 = 0; i0 < n && !bad; i0 += CHUNK_FRAMES) {
        const size_t m = n - i0 < CHUNK_FRAMES ? n - i0 : CHUNK_FRAMES;
        for (size_t i = 0; i < m; i++)
            for (size_t c = 0; c < nch; c++)
                buf[i * nch + c] = channels[c][i0 + i] * gain[c];
        bad = sf_writef_double(sf, buf, (sf_count_t)m) != (sf_count_t)m;
    }
    char why[256] = "";
    if (bad)
        snprintf(why, sizeof why, "%s", sf_strerror(sf));
    if (sf_close(sf) != 0 && !bad) {
        bad = 1;
        snprintf(why, sizeof why, "closing failed");
    }
    free(buf);
    if (bad) {
        gls_output_abort(&o);
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", path);
        gls_diag_set(diag, "cannot write WAV %s: %s", path, why);
        return GLS_EIO;
    }
    return gls_output_commit(&o, diag);
}

gls_status gls_wav_voice_channels(const double *flow, size_t n, double fs_hz,
                                  double *ac, double *dudt)
{
    if (!flow || !ac || !dudt || n < 3 || !(fs_hz > 0.0) || !isfinite(fs_hz))
        return GLS_EINVAL;
    double mean = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += flow[i];
    mean /= (double)n;
    for (size_t i = 0; i < n; i++)
        ac[i] = flow[i] - mean;
    dudt[0] = (flow[1] - flow[0]) * fs_hz;
    for (size_t i = 1; i + 1 < n; i++)
        dudt[i] = 0.5 * (flow[i + 1] - flow[i - 1]) * fs_hz;
    dudt[n - 1] = (flow[n - 1] - flow[n - 2]) * fs_hz;
    return GLS_OK;
}

gls_status gls_wav_write_voice(const char *path, const double *flow, size_t n,
                               double fs_hz, gls_output_batch *batch,
                               gls_diag *diag)
{
    if (!path || !flow)
        return GLS_EINVAL;
    if (n < 3) {
        gls_diag_set(diag, "a voice file needs at least 3 samples");
        return GLS_ENODATA;
    }
    if (n > SIZE_MAX / (2 * sizeof(double)))
        return GLS_ERANGE;
    double *ch = malloc(2 * n * sizeof *ch);
    if (!ch)
        return GLS_ENOMEM;
    gls_status st = gls_wav_voice_channels(flow, n, fs_hz, ch, ch + n);
    if (st == GLS_OK) {
        const double *chans[2] = {ch, ch + n};
        st = gls_wav_write(path, fs_hz, chans, 2, n, GLS_WAV_PEAK, batch, diag);
    }
    free(ch);
    return st;
}

gls_status gls_wav_simulate_voice(const char *path, const gls_model_params *p,
                                  const gls_schedule *s,
                                  const gls_simulate_options *o,
                                  gls_output_batch *batch, gls_diag *diag)
{
    if (!path || !p || !s || !o)
        return GLS_EINVAL;
    gls_simulate_options a = *o;
    a.fs_hz = GLS_WAV_RATE_HZ;
    a.steps_per_sample = 0;
    gls_status st = gls_simulate_options_check(&a, diag);
    if (st != GLS_OK)
        return st;
    gls_simulate_output *out = NULL;
    st = gls_simulate_output_alloc(&out, gls_simulate_samples(&a));
    if (st != GLS_OK) {
        gls_diag_set(diag, "cannot hold %zu samples at %g Hz",
                     gls_simulate_samples(&a), a.fs_hz);
        return st;
    }
    st = gls_simulate(p, s, &a, out, NULL, diag);
    if (st == GLS_OK)
        st = gls_wav_write_voice(path, out->flow_m3_per_s, out->n, out->fs_hz,
                                 batch, diag);
    gls_simulate_output_free(out);
    return st;
}
