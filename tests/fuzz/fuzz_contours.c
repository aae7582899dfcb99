/* libFuzzer target: the contour reader and the trajectory it gives, on
 * arbitrary bytes (written to a temporary file, since contour files are
 * read by path). Any crash, sanitizer report, leak, negative or non-finite
 * distance (abort) is a finding. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "glissando/contours.h"

static char in_path[64];

static void remove_in(void)
{
    if (in_path[0])
        unlink(in_path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!in_path[0]) {
        snprintf(in_path, sizeof in_path, "/tmp/fuzz_contours_%ld.txt",
                 (long)getpid());
        atexit(remove_in);
    }
    FILE *fp = fopen(in_path, "wb");
    if (!fp)
        return 0;
    const size_t put = fwrite(data, 1, size, fp);
    fclose(fp);
    if (put != size)
        return 0;
    gls_contours *c = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    if (gls_contours_read(in_path, &c, &d) != GLS_OK) {
        if (c || !d.message[0])
            abort();
        return 0;
    }
    gls_traj *t = NULL;
    gls_contour_geometry g;
    if (gls_contours_to_traj(c, 4000.0, 0.1, &t, &g, &d) == GLS_OK) {
        if (!(g.first_row <= g.medial_first_row &&
              g.medial_first_row <= g.medial_last_row &&
              g.medial_last_row <= g.last_row && g.last_row < c->rows))
            abort();
        for (size_t k = 0; k < t->n; k++)
            for (int s = 0; s < 2; s++)
                if (!(t->side_m[s][k] >= 0.0) || !isfinite(t->side_m[s][k]))
                    abort();
    }
    gls_traj_free(t);
    gls_contours_free(c);
    return 0;
}
