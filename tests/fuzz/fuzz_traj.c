/* libFuzzer target: the trajectory reader on arbitrary bytes (through
 * gls_traj_read_fp on an in-memory stream, so no file per input), and for
 * every input it accepts, the writer's promise: what gls_traj_write writes,
 * gls_traj_read reads back with the same samples. Any crash, sanitizer
 * report, leak or broken promise (abort) is a finding. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "glissando/traj.h"

static char out_path[64];

static void remove_out(void)
{
    if (out_path[0])
        unlink(out_path);
}

/* Written and re-read samples must agree: times to the printed precision
 * (at least 1e-9 s), distances to the printed 1e-6 mm. */
static void check_round_trip(const gls_traj *a)
{
    if (!out_path[0]) {
        snprintf(out_path, sizeof out_path, "/tmp/fuzz_traj_%ld.csv",
                 (long)getpid());
        atexit(remove_out);
    }
    gls_diag d;
    gls_diag_clear(&d);
    if (gls_traj_write(out_path, a, NULL, 0, NULL, &d) != GLS_OK) {
        fprintf(stderr, "round trip: write refused a read trajectory: %s\n",
                d.message);
        abort();
    }
    gls_traj *b = NULL;
    if (gls_traj_read(out_path, &b, &d) != GLS_OK) {
        fprintf(stderr, "round trip: re-read failed: %s:%zu:%zu %s\n", d.file,
                d.line, d.column, d.message);
        abort();
    }
    if (b->n != a->n || fabs(b->fs_hz - a->fs_hz) > 1e-9 * a->fs_hz)
        abort();
    for (size_t k = 0; k < a->n; k++) {
        if (fabs(b->t_s[k] - a->t_s[k]) > 1e-9 + 1e-15 * fabs(a->t_s[k]))
            abort();
        for (int s = 0; s < 2; s++) {
            if ((a->side_m[s] == NULL) != (b->side_m[s] == NULL))
                abort();
            if (a->side_m[s] &&
                fabs(b->side_m[s][k] - a->side_m[s][k]) >
                    0.51e-9 + 1e-15 * a->side_m[s][k])
                abort();
        }
    }
    gls_traj_free(b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* fmemopen refuses a zero-length buffer; an empty file is /dev/null. */
    FILE *fp = size ? fmemopen((void *)(uintptr_t)data, size, "r")
                    : fopen("/dev/null", "r");
    if (!fp)
        return 0;
    gls_traj *t = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_traj_read_fp(fp, "<fuzz>", &t, &d);
    fclose(fp);
    if (st == GLS_OK) {
        if (!t || t->n < 2 || !(t->fs_hz > 0.0))
            abort();
        check_round_trip(t);
    } else if (t != NULL || !d.message[0]) {
        abort(); /* a failure must say why and hand nothing back */
    }
    gls_traj_free(t);
    return 0;
}
