/* Ps in words (see pipeline/ps_words.h). */
#include "pipeline/ps_words.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/invert.h"
#include "glissando/model.h"

#define EN_DASH "\xE2\x80\x93"
#define TIMES "\xC3\x97"

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of the finite values of x (n of them) times scale; NaN for
 * none (x NULL, or out of memory). */
static double median_of(const double *x, size_t n, double scale)
{
    double *v = x ? malloc((n ? n : 1) * sizeof *v) : NULL;
    size_t m = 0;
    for (size_t k = 0; v && k < n; k++)
        if (isfinite(x[k]))
            v[m++] = x[k] * scale;
    double med = NAN;
    if (m) {
        qsort(v, m, sizeof *v, by_value);
        med = m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
    }
    free(v);
    return med;
}

static void min_max(const double *x, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t k = 0; x && k < n; k++)
        if (isfinite(x[k])) {
            *lo = fmin(*lo, x[k]);
            *hi = fmax(*hi, x[k]);
        }
    if (!(*hi >= *lo))
        *lo = *hi = NAN;
}

/* The scale's 95 % range from '# ps_scale_factor=' and
 * '# ps_scale_interval='. */
static void scale_range(const gls_table *t, double range[2])
{
    const char *f = gls_table_meta(t, "ps_scale_factor");
    const char *iv = gls_table_meta(t, "ps_scale_interval");
    double factor = NAN, lo = NAN, hi = NAN;
    range[0] = range[1] = NAN;
    if (f && iv && sscanf(f, "%lf", &factor) == 1 &&
        sscanf(iv, "%lf,%lf", &lo, &hi) == 2 && factor > 0.0) {
        range[0] = lo / factor;
        range[1] = hi / factor;
    }
}

void gls__ps_words_of(const gls_params *p, gls__ps_words *w)
{
    memset(w, 0, sizeof *w);
    const double k = 1.0 / GLS_PA_PER_CMH2O;
    w->median_cmh2o = median_of(p->col[GLS_PARAMS_PS], p->n, k);
    w->lo_cmh2o = median_of(p->col[GLS_PARAMS_PS_LO], p->n, k);
    w->hi_cmh2o = median_of(p->col[GLS_PARAMS_PS_HI], p->n, k);
    min_max(p->col[GLS_PARAMS_PS_REL], p->n, &w->rel_min, &w->rel_max);
    w->rel_lo = median_of(p->col[GLS_PARAMS_PS_REL_LO], p->n, 1.0);
    w->rel_hi = median_of(p->col[GLS_PARAMS_PS_REL_HI], p->n, 1.0);
    const char *name = gls_table_meta(p->table, "ps_scale");
    for (int s = GLS_PS_SCALE_REFERENCE; name && s <= GLS_PS_SCALE_PRIOR; s++)
        if (strcmp(name, gls_ps_scale_name(s)) == 0)
            w->source = s;
    scale_range(p->table, w->range);
    const char *on = gls_table_meta(p->table, "ps_scale_rests_on");
    snprintf(w->rests_on, sizeof w->rests_on, "%s", on ? on : "");
    const char *cal = gls_table_meta(p->table, "calibration_sensitivity");
    snprintf(w->calibration, sizeof w->calibration, "%s", cal ? cal : "");
    const char *nr = gls_table_meta(p->table, "ps_noise_refits");
    char *end = NULL;
    const long v = nr ? strtol(nr, &end, 10) : -1;
    w->noise_refits = nr && end != nr && *end == '\0' && v >= 0 && v <= 1000 ? (int)v : -1;
}

int gls__ps_words_known(const gls__ps_words *w)
{
    return w->source != GLS_PS_SCALE_LENGTH && w->source != GLS_PS_SCALE_PRIOR;
}

/* Decimals that a 95 % interval of half-width h allows: the place of its
 * first digit (h = 0.6: one; h = 2.3: none), at most three. */
static int decimals_for(double h)
{
    if (!(h > 0.0) || !isfinite(h))
        return 2;
    const int d = (int)-floor(log10(h));
    return d < 0 ? 0 : d > 3 ? 3 : d;
}

void gls__ps_words_value(const gls__ps_words *w, char *buf, size_t cap)
{
    if (!isfinite(w->median_cmh2o))
        snprintf(buf, cap, "%s", "");
    else if (!isfinite(w->lo_cmh2o) || !isfinite(w->hi_cmh2o))
        snprintf(buf, cap, "%.3g", w->median_cmh2o);
    else {
        const int d = decimals_for(0.5 * (w->hi_cmh2o - w->lo_cmh2o));
        snprintf(buf, cap, "%.*f (%.*f" EN_DASH "%.*f)", d, w->median_cmh2o, d,
                 w->lo_cmh2o, d, w->hi_cmh2o);
    }
}

void gls__ps_words_scale(const gls__ps_words *w, char *buf, size_t cap)
{
    const char *name = w->source ? gls_ps_scale_name(w->source) : "not said";
    char cal[220] = "";
    if (w->calibration[0])
        snprintf(cal, sizeof cal, "; %s", w->calibration);
    if (gls__ps_words_known(w)) {
        snprintf(buf, cap, "scale: %s%s", name, cal);
        return;
    }
    char range[64] = "", rel[96] = "";
    if (isfinite(w->range[0]) && isfinite(w->range[1]))
        snprintf(range, sizeof range, ", " TIMES "%.2g" EN_DASH "%.2g", w->range[0],
                 w->range[1]);
    if (isfinite(w->rel_min))
        snprintf(rel, sizeof rel, "; Ps / mean %.2f" EN_DASH "%.2f over the recording",
                 w->rel_min, w->rel_max);
    snprintf(buf, cap, "absolute Ps not known (scale: %s%s)%s%s", name, range, rel, cal);
}
