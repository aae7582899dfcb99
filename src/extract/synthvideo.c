/* Synthetic vocal-fold videos (see glissando/synthvideo.h). */
#include "glissando/synthvideo.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

gls_synth_options gls_synth_default_options(void)
{
    gls_synth_options o;
    memset(&o, 0, sizeof o);
    o.width = 256;
    o.height = 256;
    o.centre_x_px = 128.0;
    o.centre_y_px = 128.0;
    o.length_px = 160.0;
    o.tilt_deg = 0.0;
    o.lens_kappa = 1.0;
    o.blur_px = 1.0;
    o.tissue = 170.0;
    o.gap = 25.0;
    o.texture = 0.05;
    o.shadow_px = 40.0;
    o.end_shadow_px = 8.0;
    o.seed = 1;
    return o;
}

/* Mean of (1 - u^2)^kappa over the medial third |u| <= 1/3 (midpoint rule,
 * converged far below the tests' tolerances). */
static double medial_mean(double kappa)
{
    const int n = 2000;
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        const double u = (-1.0 + (2.0 * i + 1.0) / n) / 3.0;
        sum += pow(1.0 - u * u, kappa);
    }
    return sum / n;
}

static double profile_raw(double kappa, double half_len, double s)
{
    const double u = s / half_len;
    return fabs(u) >= 1.0 ? 0.0 : pow(1.0 - u * u, kappa);
}

double gls_synth_profile(const gls_synth_options *o, double s_px)
{
    return profile_raw(o->lens_kappa, 0.5 * o->length_px, s_px) /
           medial_mean(o->lens_kappa);
}

void gls_synth_drift(const gls_synth_options *o, size_t k, size_t n,
                     double *dx_px, double *dy_px)
{
    const double f = n > 1 ? 0.5 * (1.0 - cos(M_PI * (double)k / (double)(n - 1)))
                           : 0.0;
    *dx_px = o->drift_x_px * f;
    *dy_px = o->drift_y_px * f;
}

/* xorshift64* and Box-Muller: deterministic noise for a seed. */
typedef struct {
    uint64_t s;
    int have;
    double spare;
} rng;

static double rng_uniform(rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    const uint64_t v = r->s * 2685821657736338717ULL;
    return ((double)(v >> 11) + 0.5) / 9007199254740992.0;
}

static double rng_normal(rng *r)
{
    if (r->have) {
        r->have = 0;
        return r->spare;
    }
    const double u1 = rng_uniform(r), u2 = rng_uniform(r);
    const double m = sqrt(-2.0 * log(u1));
    r->spare = m * sin(2.0 * M_PI * u2);
    r->have = 1;
    return m * cos(2.0 * M_PI * u2);
}

/* Normal distribution function. */
static double phi(double z)
{
    return 0.5 * erfc(-z / M_SQRT2);
}

gls_status gls_synth_options_check(const gls_synth_options *o, gls_diag *diag)
{
    /* Beyond +-90 degrees the axis only turns back; a lens exponent past
     * GLS_SYNTH_MAX_LENS leaves a medial third of width 0 (and its
     * normalisation overflows). */
    if (!(o->length_px > 4.0) || !(o->lens_kappa > 0.0) ||
        !(o->lens_kappa <= GLS_SYNTH_MAX_LENS) || !(fabs(o->tilt_deg) <= 90.0) ||
        !(o->blur_px >= 0.0) || !(o->noise >= 0.0) || !(o->flicker >= 0.0) ||
        o->flicker >= 1.0 || !(o->vignette >= 0.0) || o->vignette >= 1.0 ||
        !(o->texture >= 0.0) || o->texture >= 1.0 ||
        !isfinite(o->drift_x_px) || !isfinite(o->drift_y_px) ||
        !isfinite(o->centre_x_px) || !isfinite(o->centre_y_px) ||
        !(o->tissue >= 0.0 && o->tissue <= 255.0) ||
        !(o->gap >= 0.0 && o->gap <= 255.0) || !(o->blur_px <= 1e3) ||
        !(o->noise <= 1e3) || !(fabs(o->drift_x_px) <= 1e5) ||
        !(fabs(o->drift_y_px) <= 1e5) || !(o->length_px <= 1e5) ||
        !(o->shadow >= 0.0) || o->shadow >= 1.0 || !(o->shadow_px >= 0.0) ||
        !(o->shadow_px <= 1e4) || !(o->chink_px >= 0.0) ||
        !(o->chink_px <= 1e4) || o->highlights > 64 ||
        !(o->end_shadow >= 0.0) || o->end_shadow >= 1.0 ||
        !(fabs(o->end_shadow_px) <= 1e4) || !(fabs(o->fold_ramp) < 1.0) ||
        !(o->fold_rise >= 0.0 && o->fold_rise <= 4.0)) {
        gls_diag_set(diag, "synthetic video: option out of range (tilt within "
                     "+-90 deg, lens in (0, %g], length > 4 px, blur and "
                     "noise in [0, 1000], flicker and vignette in [0, 1))",
                     GLS_SYNTH_MAX_LENS);
        return GLS_ERANGE;
    }
    return GLS_OK;
}

/* Every edge distance a finite number >= 0, else GLS_ERANGE naming it. */
static gls_status check_edges(const double *left_px, const double *right_px,
                              size_t n, gls_diag *diag)
{
    for (size_t k = 0; k < n; k++) {
        if (!(left_px[k] >= 0.0) || !(right_px[k] >= 0.0) ||
            !isfinite(left_px[k]) || !isfinite(right_px[k])) {
            gls_diag_set(diag, "synthetic video: edge distance %zu is not a "
                         "finite number >= 0", k + 1);
            return GLS_ERANGE;
        }
    }
    return GLS_OK;
}

gls_status gls_synth_render(const gls_synth_options *o, const double *left_px,
                            const double *right_px, size_t n, gls_clip **out,
                            gls_diag *diag)
{
    *out = NULL;
    gls_status st = gls_synth_options_check(o, diag);
    if (st != GLS_OK)
        return st;
    st = check_edges(left_px, right_px, n, diag);
    if (st != GLS_OK)
        return st;
    gls_clip *c = NULL;
    st = gls_clip_alloc(&c, o->width, o->height, n);
    if (st != GLS_OK) {
        gls_diag_set(diag, "synthetic video: cannot hold %zu frames", n);
        return st;
    }
    const size_t w = o->width, h = o->height;
    double *base = malloc(w * h * sizeof *base);   /* vignetting */
    double *tex_x = malloc(3 * w * sizeof *tex_x); /* texture factors */
    double *tex_y = malloc(3 * h * sizeof *tex_y);
    double *gapmap = malloc(w * h * sizeof *gapmap);
    if (!base || !tex_x || !tex_y || !gapmap) {
        free(base);
        free(tex_x);
        free(tex_y);
        free(gapmap);
        gls_clip_free(c);
        gls_diag_set(diag, "synthetic video: out of memory");
        return GLS_ENOMEM;
    }
    /* Vignetting: a quadratic fall-off about a point a little off centre,
     * as an endoscope's light cone gives. */
    const double vx = 0.46 * (double)w, vy = 0.54 * (double)h;
    const double rmax2 = 0.25 * ((double)w * (double)w + (double)h * (double)h);
    for (size_t y = 0; y < h; y++)
        for (size_t x = 0; x < w; x++) {
            const double dx = (double)x - vx, dy = (double)y - vy;
            base[y * w + x] = 1.0 - o->vignette * (dx * dx + dy * dy) / rmax2;
        }
    const double th = o->tilt_deg * M_PI / 180.0;
    const double ux = sin(th), uy = -cos(th), nx = cos(th), ny = sin(th);
    const double half = 0.5 * o->length_px;
    const double norm = 1.0 / medial_mean(o->lens_kappa);
    /* Pixel area integration adds a variance of 1/12 px^2 to the blur. */
    const double sig = sqrt(o->blur_px * o->blur_px + 1.0 / 12.0);
    rng r = {(uint64_t)o->seed * 0x9E3779B97F4A7C15ULL + 0x1234567ULL, 0, 0.0};
    for (int i = 0; i < 8; i++)
        (void)rng_uniform(&r);
    const double kx[3] = {0.21, 0.077, 0.43}, ky[3] = {0.17, 0.093, 0.39};
    const double px[3] = {0.3, 1.7, 2.9}, py[3] = {1.1, 0.4, 2.2};
    const double amp[3] = {0.5, 0.35, 0.15};
    double flick_slow = 0.0;
    /* Highlights: fixed spots on the folds, beyond the widest opening,
     * each on (at a random strength) in 60 % of the frames. */
    double hl_s[64], hl_r[64], hl_on[64];
    double amax = 0.0;
    for (size_t k = 0; k < n; k++)
        amax = fmax(amax, fmax(left_px[k], right_px[k]) * norm);
    for (size_t hi = 0; hi < o->highlights; hi++) {
        hl_s[hi] = (rng_uniform(&r) - 0.5) * 0.9 * o->length_px;
        const double side = rng_uniform(&r) < 0.5 ? -1.0 : 1.0;
        hl_r[hi] = side * (amax + 4.0 + 8.0 * rng_uniform(&r));
    }

    const size_t every = n > 100 ? n / 100 : 1;
    for (size_t k = 0; k < n; k++) {
        if (o->progress && k % every == 0)
            o->progress(o->progress_user, (double)k / (double)n);
        double dx, dy;
        gls_synth_drift(o, k, n, &dx, &dy);
        const double ox = o->centre_x_px + dx, oy = o->centre_y_px + dy;
        for (int j = 0; j < 3; j++) {
            for (size_t x = 0; x < w; x++)
                tex_x[(size_t)j * w + x] = sin(kx[j] * ((double)x - dx) + px[j]);
            for (size_t y = 0; y < h; y++)
                tex_y[(size_t)j * h + y] = sin(ky[j] * ((double)y - dy) + py[j]);
        }
        /* Flicker: a slow wander plus frame-to-frame jitter, both bounded
         * by o->flicker. */
        flick_slow = 0.9 * flick_slow + 0.1 * (2.0 * rng_uniform(&r) - 1.0);
        const double gain =
            1.0 + o->flicker * (0.4 * sin(2.0 * M_PI * (double)k / 37.0) +
                                0.3 * flick_slow +
                                0.3 * (2.0 * rng_uniform(&r) - 1.0));
        for (size_t hi = 0; hi < o->highlights; hi++)
            hl_on[hi] = rng_uniform(&r) < 0.6 ? 0.5 + 0.5 * rng_uniform(&r) : 0.0;
        const double aL = left_px[k], aR = right_px[k];
        const double reach = fmax(fmax(aL, aR) * norm, 0.5 * o->chink_px) +
                             5.0 * sig + 1.0;
        memset(gapmap, 0, w * h * sizeof *gapmap);
        for (size_t y = 0; y < h; y++) {
            for (size_t x = 0; x < w; x++) {
                const double X = (double)x - ox, Y = (double)y - oy;
                const double s = X * ux + Y * uy;
                if (fabs(s) >= half)
                    continue;
                const double rr = X * nx + Y * ny;
                if (fabs(rr) > reach)
                    continue;
                const double p = profile_raw(o->lens_kappa, half, s) * norm;
                /* The posterior chink: over the posterior third the
                 * edges stay at least chink(s) / 2 from the axis. */
                const double ch = 0.5 * o->chink_px *
                                  fmax(0.0, (s - half / 3.0) / (2.0 * half / 3.0));
                const double eR = fmax(aR * p, ch), eL = -fmax(aL * p, ch);
                if (eR - eL <= 0.0)
                    continue;
                gapmap[y * w + x] = phi((eR - rr) / sig) - phi((eL - rr) / sig);
            }
        }
        uint8_t *f = gls_clip_frame(c, k);
        for (size_t y = 0; y < h; y++) {
            for (size_t x = 0; x < w; x++) {
                double t = 0.0;
                for (int j = 0; j < 3; j++)
                    t += amp[j] * tex_x[(size_t)j * w + x] * tex_y[(size_t)j * h + y];
                double tissue = o->tissue * (1.0 + o->texture * t);
                if (o->fold_ramp != 0.0) {
                    /* Along the axis, held at its ends' values beyond. */
                    const double X = (double)x - ox, Y = (double)y - oy;
                    const double s = fmax(-half, fmin(half, X * ux + Y * uy));
                    tissue *= 1.0 + o->fold_ramp * s / half;
                }
                if (o->fold_rise != 0.0) {
                    const double X = (double)x - ox, Y = (double)y - oy;
                    const double rr = fabs(X * nx + Y * ny);
                    const double s = fmin(fabs(X * ux + Y * uy) / half, 1.0);
                    tissue *= 1.0 + o->fold_rise * fmin(rr / 30.0, 1.0) * s * s;
                }
                if (o->shadow > 0.0) {
                    const double X = (double)x - ox, Y = (double)y - oy;
                    const double s = X * ux + Y * uy, rr = X * nx + Y * ny;
                    const double dd = (fabs(rr) - o->shadow_px) / 4.0;
                    if (fabs(s) < half + 10.0)
                        tissue *= 1.0 - o->shadow * exp(-dd * dd);
                }
                if (o->end_shadow > 0.0) {
                    /* A box past the posterior end, its edges blurred. */
                    const double X = (double)x - ox, Y = (double)y - oy;
                    const double s = X * ux + Y * uy, rr = X * nx + Y * ny;
                    const double sa = half - 8.0, sb = half + 14.0;
                    const double ra = o->end_shadow_px - 5.0, rb = ra + 10.0;
                    const double m = (phi((s - sa) / sig) - phi((s - sb) / sig)) *
                                     (phi((rr - ra) / sig) - phi((rr - rb) / sig));
                    tissue *= 1.0 - o->end_shadow * m;
                }
                const double g = gapmap[y * w + x];
                double v = base[y * w + x] * gain *
                           (tissue * (1.0 - g) + o->gap * g);
                for (size_t hi = 0; hi < o->highlights; hi++) {
                    if (!(hl_on[hi] > 0.0))
                        continue;
                    const double hx = ox + hl_s[hi] * ux + hl_r[hi] * nx;
                    const double hy = oy + hl_s[hi] * uy + hl_r[hi] * ny;
                    const double d2 = ((double)x - hx) * ((double)x - hx) +
                                      ((double)y - hy) * ((double)y - hy);
                    if (d2 < 25.0)
                        v += (255.0 - v) * hl_on[hi] * exp(-d2 / 2.88);
                }
                if (o->noise > 0.0)
                    v += o->noise * rng_normal(&r);
                v = nearbyint(v);
                /* NaN (which the checks above keep out) would be undefined
                 * in the cast: it goes to 0 with the negatives. */
                f[y * w + x] = (uint8_t)(!(v > 0.0) ? 0.0 : v > 255.0 ? 255.0 : v);
            }
        }
    }
    free(base);
    free(tex_x);
    free(tex_y);
    free(gapmap);
    *out = c;
    return GLS_OK;
}
