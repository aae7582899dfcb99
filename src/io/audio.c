/* Audio input through libsndfile (see glissando/audio.h). */
#include "glissando/audio.h"

#include "common/grow.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <sndfile.h>

/* Frames read per call: bounded so that the interleaved buffer stays small
 * whatever the channel count. */
#define CHUNK_FRAMES 16384
/* libsndfile allows up to 1024 channels; a sane recording has far fewer. */
#define MAX_CHANNELS 1024

gls_status gls_audio_read(const char *path, double **samples, size_t *n,
                          double *fs_hz, gls_diag *diag)
{
    *samples = NULL;
    *n = 0;
    *fs_hz = 0.0;
    gls_diag_at(diag, path, 0, 0, NULL);
    /* libsndfile says "System error" for a missing file; the OS says it
     * better, and a directory is not a recording. */
    struct stat sb;
    if (stat(path, &sb) != 0) {
        gls_diag_set(diag, "cannot open: %s", strerror(errno));
        return GLS_EIO;
    }
    if (!S_ISREG(sb.st_mode)) {
        gls_diag_set(diag, "cannot open: not a regular file");
        return GLS_EIO;
    }
    if (sb.st_size == 0) {
        gls_diag_set(diag, "empty file (0 bytes): no audio");
        return GLS_ENODATA;
    }
    SF_INFO info;
    memset(&info, 0, sizeof info);
    SNDFILE *sf = sf_open(path, SFM_READ, &info);
    if (!sf) {
        gls_diag_set(diag, "not a readable audio file: %s",
                     sf_strerror(NULL));
        return GLS_EFORMAT;
    }
    gls_status st = GLS_OK;
    double *out = NULL, *chunk = NULL;
    size_t have = 0, cap = 0;
    const int ch = info.channels;
    if (ch < 1 || ch > MAX_CHANNELS) {
        gls_diag_set(diag, "corrupt audio header: %d channels", ch);
        st = GLS_EFORMAT;
        goto done;
    }
    if (info.samplerate <= 0) {
        gls_diag_set(diag, "corrupt audio header: sampling rate %d Hz",
                     info.samplerate);
        st = GLS_EFORMAT;
        goto done;
    }
    chunk = malloc((size_t)CHUNK_FRAMES * (size_t)ch * sizeof *chunk);
    if (!chunk) {
        st = GLS_ENOMEM;
        goto done;
    }
    /* Read in chunks rather than trusting info.frames: a truncated file
     * may claim more frames than it has. */
    for (;;) {
        const sf_count_t got = sf_readf_double(sf, chunk, CHUNK_FRAMES);
        if (got <= 0)
            break;
        const size_t g = (size_t)got;
        double *no = gls_grow(out, &cap, have + g, sizeof *out);
        if (!no) {
            st = GLS_ENOMEM;
            goto done;
        }
        out = no;
        for (size_t f = 0; f < g; f++) {
            double sum = 0.0;
            for (int c = 0; c < ch; c++)
                sum += chunk[f * (size_t)ch + (size_t)c];
            const double v = sum / ch;
            if (!isfinite(v)) {
                gls_diag_set(diag, "sample %zu is not a finite number "
                             "(corrupt floating-point audio)", have + f);
                st = GLS_EFORMAT;
                goto done;
            }
            out[have + f] = v;
        }
        have += g;
    }
    if (sf_error(sf) != SF_ERR_NO_ERROR) {
        gls_diag_set(diag, "corrupt audio data after %zu frames: %s", have,
                     sf_strerror(sf));
        st = GLS_EFORMAT;
        goto done;
    }
    if (have == 0) {
        gls_diag_set(diag, "no audio samples in the file");
        st = GLS_ENODATA;
        goto done;
    }
done:
    if (st == GLS_ENOMEM)
        gls_diag_set(diag, "out of memory");
    sf_close(sf);
    free(chunk);
    if (st != GLS_OK) {
        free(out);
        return st;
    }
    *samples = out;
    *n = have;
    *fs_hz = (double)info.samplerate;
    return GLS_OK;
}
