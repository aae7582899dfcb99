/* Voice files: the WAV file of a simulated voice has the stated rate,
 * length, peak and the model's f0 (measured independently of the
 * library), its second channel is the derivative of the first, and bad
 * input is refused without leaving a file. */
#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/model.h"
#include "glissando/schedule.h"
#include "glissando/simulate.h"
#include "glissando/wav.h"
#include "testutil.h"

static char tmpdir[256];

/* Simulates (Q, Ps) at steady state, writes the voice WAV, reads it back
 * and checks rate, length, peak, and f0 against the model's. */
static void check_voice(double q, double ps_cmh2o, double f0_want)
{
    char path[400];
    snprintf(path, sizeof path, "%s/voice_q%.1f.wav", tmpdir, q);
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_schedule *s = NULL;
    gls_schedule_alloc_ramp(&s, 1.0, q, q, ps_cmh2o * GLS_PA_PER_CMH2O,
                            ps_cmh2o * GLS_PA_PER_CMH2O, 1.0, GLS_RAMP_LINEAR,
                            &diag);
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = 4000.0;  /* ignored: the voice is simulated at 44.1 kHz */
    o.duration_s = 0.6;
    o.warmup_s = 0.4;
    const gls_model_params p = gls_model_params_standard();
    const gls_status st = gls_wav_simulate_voice(path, &p, s, &o, NULL, &diag);
    CHECK(st == GLS_OK, "voice Q=%g Ps=%g written (%s)", q, ps_cmh2o,
          st == GLS_OK ? "ok" : diag.message);
    gls_schedule_free(s);
    SF_INFO info;
    memset(&info, 0, sizeof info);
    SNDFILE *sf = sf_open(path, SFM_READ, &info);
    CHECK(sf != NULL, "voice WAV decodes with libsndfile");
    if (!sf)
        return;
    const sf_count_t want_frames = (sf_count_t)llround(0.6 * GLS_WAV_RATE_HZ);
    CHECK(info.samplerate == 44100 && info.channels == 2 &&
              info.frames == want_frames &&
              (info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_WAV &&
              (info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_PCM_16,
          "voice WAV: %d Hz, %d channels, %lld frames (want 44100, 2, %lld), "
          "16-bit PCM", info.samplerate, info.channels,
          (long long)info.frames, (long long)want_frames);
    const size_t n = (size_t)info.frames;
    double *buf = malloc(2 * n * sizeof *buf);
    double *ch[2] = {malloc(n * sizeof(double)), malloc(n * sizeof(double))};
    const sf_count_t got = sf_readf_double(sf, buf, info.frames);
    sf_close(sf);
    CHECK(got == info.frames, "read all %lld frames", (long long)got);
    double peak[2] = {0.0, 0.0};
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) {
            ch[c][i] = buf[2 * i + (size_t)c];
            peak[c] = fmax(peak[c], fabs(ch[c][i]));
        }
    /* Peak GLS_WAV_PEAK to within one 16-bit step, never beyond. */
    for (int c = 0; c < 2; c++)
        CHECK(peak[c] <= GLS_WAV_PEAK + 1.0 / 32768.0 &&
                  peak[c] >= GLS_WAV_PEAK - 2.0 / 32768.0,
              "channel %d peaks at %.5f (normalised to %.2f, no clipping)",
              c + 1, peak[c], GLS_WAV_PEAK);
    /* f0 of the flow channel, independent of the library's analysis. */
    const double f0 = tu_crossing_f0(ch[0], 0, n, 44100.0);
    CHECK_REL(f0, f0_want, 0.005, "voice f0 (flow channel) vs the model's");
    /* Channel 2 is the derivative of channel 1. */
    double *d = calloc(n, sizeof(double));
    for (size_t i = 1; i + 1 < n; i++)
        d[i] = ch[0][i + 1] - ch[0][i - 1];
    d[0] = d[1];
    d[n - 1] = d[n - 2];
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < n; i++) {
        sab += d[i] * ch[1][i];
        saa += d[i] * d[i];
        sbb += ch[1][i] * ch[1][i];
    }
    const double r = sab / sqrt(saa * sbb);
    CHECK(r > 0.99, "channel 2 is d(flow)/dt: correlation %.4f > 0.99", r);
    free(d);
    free(buf);
    free(ch[0]);
    free(ch[1]);
}

static void test_wav(void)
{
    /* SPEC §1: 135.8 Hz at Q = 1, Ps = 8; similarity f0 = Q F(Ps/Q). */
    check_voice(1.0, 8.0, 135.8);
    check_voice(2.0, 16.0, 2.0 * 135.8);

    gls_diag diag;
    char path[400];
    snprintf(path, sizeof path, "%s/bad.wav", tmpdir);
    double x[4] = {0.0, 1.0, NAN, 0.0};
    const double *ch[1] = {x};
    CHECK(gls_wav_write(path, 44100.0, ch, 1, 4, 0.9, NULL, &diag) == GLS_ERANGE &&
              tu_file_size(path) < 0,
          "a NaN sample is refused and nothing written (%s)", diag.message);
    x[2] = 0.0;
    CHECK(gls_wav_write(path, 44100.5, ch, 1, 4, 0.9, NULL, &diag) == GLS_ERANGE,
          "a fractional rate is refused");
    CHECK(gls_wav_write(path, 44100.0, ch, 1, 4, 1.5, NULL, &diag) == GLS_ERANGE,
          "a peak above full scale is refused");
    CHECK(gls_wav_write_voice(path, x, 2, 44100.0, NULL, &diag) == GLS_ENODATA,
          "a voice of two samples is refused");
    snprintf(path, sizeof path, "%s/no/dir/v.wav", tmpdir);
    CHECK(gls_wav_write(path, 44100.0, ch, 1, 4, 0.9, NULL, &diag) == GLS_EIO,
          "a WAV in a missing folder: GLS_EIO (%s)", diag.message);
    /* A silent channel stays silent (no division by zero). */
    double z[8] = {0};
    const double *zc[1] = {z};
    snprintf(path, sizeof path, "%s/silent.wav", tmpdir);
    CHECK(gls_wav_write(path, 8000.0, zc, 1, 8, 0.9, NULL, &diag) == GLS_OK,
          "a silent channel is written");
    CHECK(tu_no_tmp_files(tmpdir), "no temporary WAV files left");
}

int main(void)
{
    tu_tmpdir_make(tmpdir, sizeof tmpdir, "test_wav");
    test_wav();
    tu_tmpdir_remove(tmpdir);
    return tu_finish();
}
