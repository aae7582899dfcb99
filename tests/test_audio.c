/* Audio input: channels mixed down by averaging, integer formats at full
 * scale 1, and every bad file (missing, empty, not audio, no frames,
 * truncated, non-finite floats) refused with a message naming it. The real
 * EGG glide reads at its 50 kHz. */
#include <sndfile.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "glissando/audio.h"
#include "testutil.h"

/* Writes frames x channels interleaved doubles as a WAV of format. */
static int write_wav(const char *path, int format, int channels, int rate,
                     const double *x, sf_count_t frames)
{
    SF_INFO info;
    memset(&info, 0, sizeof info);
    info.samplerate = rate;
    info.channels = channels;
    info.format = format;
    SNDFILE *sf = sf_open(path, SFM_WRITE, &info);
    if (!sf)
        return -1;
    /* Float samples are kept as given (no normalisation), so that a NaN
     * can be stored on purpose; integer formats take [-1, 1] full scale. */
    if ((format & SF_FORMAT_SUBMASK) == SF_FORMAT_FLOAT)
        sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    const sf_count_t got = frames ? sf_writef_double(sf, x, frames) : 0;
    sf_close(sf);
    return got == frames ? 0 : -1;
}

static void expect_fail(const char *path, gls_status want, const char *words,
                        const char *what)
{
    double *x = (double *)1;
    size_t n = 7;
    double fs = 7.0;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_audio_read(path, &x, &n, &fs, &d);
    CHECK(st == want && x == NULL && n == 0 && fs == 0.0 &&
              strcmp(d.file, path) == 0 && strstr(d.message, words),
          "%s: %s, '%s'", what, gls_strerror(st), d.message);
}

/* The real pitch glide (EGG, 50 kHz, 16-bit mono). */
static void real_egg(void)
{
    const char *egg = GLS_SHARED_DATA "/egg/svd_1022-a_lhl-egg.wav";
    if (!tu_have_real(egg, "real EGG glide"))
        return;
    double *x = NULL, fs = 0.0;
    size_t n = 0;
    gls_diag d;
    const gls_status st = gls_audio_read(egg, &x, &n, &fs, &d);
    double peak = 0.0;
    for (size_t i = 0; st == GLS_OK && i < n; i++)
        peak = fmax(peak, fabs(x[i]));
    CHECK(st == GLS_OK && fs == 50000.0 && n > 50000 && peak > 0.01 &&
              peak <= 1.0,
          "real EGG glide: %zu samples (%.2f s) at %g Hz, peak %.3f full scale",
          n, (double)n / fs, fs, peak);
    free(x);
}

int main(int argc, char **argv)
{
    if (tu_real_part(argc, argv)) {
        real_egg();
        return tu_finish();
    }
    char tmp[] = "/tmp/test_audio_XXXXXX";
    if (!mkdtemp(tmp)) {
        perror("mkdtemp");
        return 1;
    }
    char path[1024];

    /* Stereo 16-bit: the mono mix is the mean of the channels. Values are
     * multiples of 2^-15, exact in 16-bit PCM. */
    snprintf(path, sizeof path, "%s/stereo.wav", tmp);
    enum { N = 1000 };
    static double st_in[2 * N];
    for (int i = 0; i < N; i++) {
        st_in[2 * i] = (double)((i % 64) - 32) / 64.0;
        st_in[2 * i + 1] = (double)(i % 16) / 32.0;
    }
    CHECK(write_wav(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 2, 8000, st_in,
                    N) == 0,
          "stereo WAV written");
    double *x = NULL, fs = 0.0;
    size_t n = 0;
    gls_diag d;
    gls_diag_clear(&d);
    gls_status st = gls_audio_read(path, &x, &n, &fs, &d);
    CHECK(st == GLS_OK && n == N && fs == 8000.0, "stereo reads: %zu at %g Hz "
          "(%s)", n, fs, d.message);
    if (st == GLS_OK) {
        double worst = 0.0;
        for (size_t i = 0; i < n; i++)
            worst = fmax(worst,
                         fabs(x[i] - 0.5 * (st_in[2 * i] + st_in[2 * i + 1])));
        CHECK(worst == 0.0, "mono = mean of the two channels, exactly (%g)",
              worst);
    }
    free(x);
    x = NULL;

    /* Float mono, several chunks long, samples kept as written. */
    snprintf(path, sizeof path, "%s/float.wav", tmp);
    enum { M = 50000 };
    static double f_in[M];
    for (int i = 0; i < M; i++)
        f_in[i] = 0.25 * sin(0.001 * i);
    CHECK(write_wav(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1, 44100, f_in, M) ==
              0,
          "float WAV written");
    st = gls_audio_read(path, &x, &n, &fs, &d);
    double worst = 0.0;
    for (size_t i = 0; st == GLS_OK && i < n; i++)
        worst = fmax(worst, fabs(x[i] - f_in[i]));
    CHECK(st == GLS_OK && n == M && fs == 44100.0 && worst < 1e-7,
          "float mono over several chunks: %zu samples, max error %.2g", n,
          worst);
    free(x);
    x = NULL;

    /* Bad files. */
    snprintf(path, sizeof path, "%s/missing.wav", tmp);
    expect_fail(path, GLS_EIO, "No such file", "missing file");
    expect_fail(tmp, GLS_EIO, "not a regular file", "a directory");
    snprintf(path, sizeof path, "%s/empty.wav", tmp);
    FILE *fp = fopen(path, "w");
    if (fp)
        fclose(fp);
    expect_fail(path, GLS_ENODATA, "empty file", "empty file");
    snprintf(path, sizeof path, "%s/text.wav", tmp);
    fp = fopen(path, "w");
    if (fp) {
        fputs("time_s,left_mm\n0,0.1\n0.001,0.2\n", fp);
        fclose(fp);
    }
    expect_fail(path, GLS_EFORMAT, "not a readable audio file", "text file");
    snprintf(path, sizeof path, "%s/noframes.wav", tmp);
    CHECK(write_wav(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 1, 8000, NULL, 0) ==
              0,
          "header-only WAV written");
    expect_fail(path, GLS_ENODATA, "no audio samples", "WAV without frames");
    snprintf(path, sizeof path, "%s/nan.wav", tmp);
    f_in[1234] = NAN;
    CHECK(write_wav(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1, 8000, f_in, M) ==
              0,
          "float WAV with a NaN written");
    expect_fail(path, GLS_EFORMAT, "sample 1234 is not a finite", "NaN sample");
    /* A RIFF header cut short after 20 bytes. */
    snprintf(path, sizeof path, "%s/cut.wav", tmp);
    char src[1024];
    snprintf(src, sizeof src, "%s/stereo.wav", tmp);
    FILE *in = fopen(src, "rb");
    fp = fopen(path, "wb");
    char head[20];
    if (in && fp && fread(head, 1, sizeof head, in) == sizeof head)
        fwrite(head, 1, sizeof head, fp);
    if (in)
        fclose(in);
    if (fp)
        fclose(fp);
    expect_fail(path, GLS_EFORMAT, "not a readable audio file",
                "WAV cut inside its header");

    const char *names[] = {"stereo.wav", "float.wav", "empty.wav", "text.wav",
                           "noframes.wav", "nan.wav", "cut.wav"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", tmp, names[i]);
        unlink(path);
    }
    rmdir(tmp);
    return tu_finish();
}
