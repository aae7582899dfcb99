/* The extraction against real reference masks (the extraction's bars): every
 * clip of ../shared/data/real/video-ref (BAGLS clips with per-frame
 * glottis masks not made by glissando, and the area and medial-third
 * edge distances derived from them, NAME.gt.csv) is extracted as it is,
 * with sensor noise added (Gaussian, 9 grey levels RMS, on top of the
 * clip's own) and 40 % darker; each must give a glottal-area correlation
 * of at least 0.98 with the reference, an area RMS error of at most 12 %
 * of the reference's peak (15 % with the noise: on bagls5's slit, 2-4 px
 * wide, it moves the area by 2 % of the peak), and the medial-third width
 * (left + right, free of the midline's and the sides' conventions) and
 * each edge distance (in the convention, plain or swapped, that fits)
 * within 1.5 px RMS.
 * The noise and the darkening test that the glottis is found and
 * segmented as what it is, not through the clips' particular levels:
 * noise once merged a shadow past bagls522's posterior end, and a round
 * dark patch beside bagls132, into the glottis. Skips (77) when the
 * folder is absent. */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "glissando/glottis.h"
#include "glissando/signal.h"
#include "glissando/video.h"
#include "testutil.h"

#define MAX_FRAMES 64

typedef struct {
    size_t n;
    double area[MAX_FRAMES], left[MAX_FRAMES], right[MAX_FRAMES];
} reference;

/* NAME.gt.csv: frame,area_px,left_px,right_px after a header line. */
static int read_reference(const char *path, reference *r)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[256];
    r->n = 0;
    int ok = fgets(line, sizeof line, f) != NULL;
    while (ok && r->n < MAX_FRAMES && fgets(line, sizeof line, f)) {
        int k;
        if (sscanf(line, "%d,%lf,%lf,%lf", &k, &r->area[r->n], &r->left[r->n],
                   &r->right[r->n]) != 4 || k != (int)r->n) {
            ok = 0;
            break;
        }
        r->n++;
    }
    fclose(f);
    return ok && r->n > 0 ? 0 : -1;
}

static double rms_diff(const double *a, const double *b, size_t n)
{
    double s = 0.0;
    for (size_t k = 0; k < n; k++)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return sqrt(s / (double)n);
}

/* A uniform deviate in (0, 1) from a 64-bit LCG (reproducible). */
static double uniform(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
}

/* p := c changed: 0 as it is, 1 noise of 9 grey levels RMS, 2 0.6 times
 * as bright. */
static void perturb(const gls_clip *c, gls_clip *p, int how)
{
    const size_t npx = c->n * c->width * c->height;
    uint64_t s = 12345;
    for (size_t i = 0; i < npx; i++) {
        double v = c->data[i];
        if (how == 1)
            v += 9.0 * sqrt(-2.0 * log(uniform(&s))) * cos(2.0 * M_PI * uniform(&s));
        else if (how == 2)
            v *= 0.6;
        p->data[i] = (uint8_t)fmin(255.0, fmax(0.0, nearbyint(v)));
    }
}

static void check_clip(const char *dir, const char *name)
{
    char path[1200];
    reference ref;
    snprintf(path, sizeof path, "%s/%s.gt.csv", dir, name);
    CHECK(read_reference(path, &ref) == 0, "%s: reference read", name);
    snprintf(path, sizeof path, "%s/%s.mp4", dir, name);
    gls_clip *c = NULL, *p = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_video_read(path, NULL, &c, &d) == GLS_OK, "%s decodes (%s)", name,
          d.message);
    if (!c || c->n != ref.n || gls_clip_alloc(&p, c->width, c->height, c->n) != GLS_OK) {
        CHECK(0, "%s: %zu frames, the reference has %zu", name, c ? c->n : 0,
              ref.n);
        gls_clip_free(c);
        return;
    }
    double peak = 0.0, width[MAX_FRAMES];
    for (size_t k = 0; k < ref.n; k++) {
        peak = fmax(peak, ref.area[k]);
        width[k] = ref.left[k] + ref.right[k];
    }
    const char *what[3] = {"as it is", "noise 9", "darker 0.6"};
    for (int how = 0; how < 3; how++) {
        perturb(c, p, how);
        gls_glottis *g = NULL;
        gls_diag_clear(&d);
        CHECK(gls_glottis_extract(p, NULL, &g, &d) == GLS_OK, "%s %s extracts (%s)",
              name, what[how], d.message);
        if (!g)
            continue;
        const gls_glottis_series s = gls_glottis_get_series(g);
        double w[MAX_FRAMES];
        for (size_t k = 0; k < s.n; k++)
            w[k] = s.left_px[k] + s.right_px[k];
        double r = 0.0;
        if (gls_signal_correlation(s.area_px2, ref.area, s.n, &r) != GLS_OK)
            r = 0.0; /* a constant area tracks nothing */
        const double nrmse = rms_diff(s.area_px2, ref.area, s.n) / peak;
        const double ew = rms_diff(w, width, s.n);
        const double el = rms_diff(s.left_px, ref.left, s.n);
        const double er = rms_diff(s.right_px, ref.right, s.n);
        const double sl = rms_diff(s.right_px, ref.left, s.n);
        const double sr = rms_diff(s.left_px, ref.right, s.n);
        const double side = fmin(fmax(el, er), fmax(sl, sr));
        const double area_tol = how == 1 ? 0.15 : 0.12;
        CHECK(r >= 0.98 && nrmse <= area_tol && ew <= 1.5 && side <= 1.5,
              "%s %s: area r %.3f (>= 0.98), RMS %.3f of the peak (<= %.2f); "
              "width %.2f px, edges %.2f/%.2f px (swapped %.2f/%.2f) RMS "
              "(<= 1.5)", name, what[how], r, nrmse, area_tol, ew, el, er, sl,
              sr);
        gls_glottis_free(g);
    }
    gls_clip_free(p);
    gls_clip_free(c);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

int main(void)
{
    const char *dir = GLS_SHARED_DATA "/video-ref";
    DIR *dp = opendir(dir);
    if (!dp) {
        printf("skip: %s not found beside the checkout\n", dir);
        return 77;
    }
    char *names[64];
    size_t n = 0;
    const struct dirent *e;
    while ((e = readdir(dp)) && n < 64) {
        const size_t len = strlen(e->d_name);
        if (len > 7 && strcmp(e->d_name + len - 7, ".gt.csv") == 0) {
            names[n] = malloc(len - 6);
            if (!names[n])
                break;
            memcpy(names[n], e->d_name, len - 7);
            names[n][len - 7] = '\0';
            n++;
        }
    }
    closedir(dp);
    qsort(names, n, sizeof names[0], by_name);
    CHECK(n > 0, "%zu reference clips in %s", n, dir);
    for (size_t i = 0; i < n; i++) {
        check_clip(dir, names[i]);
        free(names[i]);
    }
    return tu_finish();
}
