/* The fit CSV of an inversion (glissando/params.h): the fitted model's
 * trajectory beside the recording's, its columns in one table. */
#include "glissando/params.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/traj.h"

/* The columns after time_s: one side's fit, and both sides'. */
static const gls_column_id one_side[] = {GLS_COLUMN_EXP_MM, GLS_COLUMN_MODEL_MM};
static const gls_column_id two_sides[] = {
    GLS_COLUMN_EXP_LEFT_MM, GLS_COLUMN_MODEL_LEFT_MM, GLS_COLUMN_EXP_RIGHT_MM,
    GLS_COLUMN_MODEL_RIGHT_MM};

size_t gls_params_fit_columns(const gls_invert_result *r)
{
    if (!r)
        return 0;
    return 1 + (r->two_sided ? sizeof two_sides / sizeof two_sides[0]
                             : sizeof one_side / sizeof one_side[0]);
}

const char *gls_params_fit_column_name(const gls_invert_result *r, size_t i)
{
    if (i >= gls_params_fit_columns(r))
        return NULL;
    if (i == 0)
        return gls_column_name(GLS_COLUMN_TIME_S);
    return gls_column_name(r->two_sided ? two_sides[i - 1] : one_side[i - 1]);
}

/* The samples (m) of fit column i >= 1. */
static const double *fit_series(const gls_invert_result *r, size_t i)
{
    const double *const series[4] = {r->exp_m, r->fit_m, r->exp_right_m,
                                     r->fit_right_m};
    return series[i - 1];
}

gls_status gls_params_fit_column_values(const gls_invert_result *r, size_t i,
                                        double *out)
{
    if (!out || i >= gls_params_fit_columns(r))
        return GLS_EINVAL;
    const double *x = i ? fit_series(r, i) : NULL;
    for (size_t k = 0; k < r->n; k++)
        out[k] = i ? x[k] * 1e3 : (double)k / r->fs_hz;
    return GLS_OK;
}

gls_status gls_params_fit_write(FILE *fp, const gls_invert_result *r,
                                const gls_params_info *info)
{
    if (!fp || !r || !info || !info->source || !info->side)
        return GLS_EINVAL;
    const size_t cap = 2 * strlen(info->source) + 4;
    char *source = malloc(cap);
    if (!source)
        return GLS_ENOMEM;
    fprintf(fp, "# glissando invert: fitted model trajectory beside the "
                "recording (%s, %s side%s)\n# fs_hz=%.10g\n# correlation=%.6f\n"
                "# side=%s\n",
            gls_traj_meta_text(info->source, source, cap), info->side,
            r->two_sided ? "s" : "", r->fs_hz, r->correlation, info->side);
    free(source);
    for (size_t i = 0; i < info->nmeta; i++)
        fprintf(fp, "# %s=%s\n", info->meta_keys[i], info->meta_values[i]);
    if (r->two_sided)
        fprintf(fp, "# correlation_left=%.6f\n# correlation_right=%.6f\n",
                r->correlation_left, r->correlation_right);
    const size_t nc = gls_params_fit_columns(r);
    for (size_t i = 0; i < nc; i++)
        fprintf(fp, "%s%s", i ? "," : "", gls_params_fit_column_name(r, i));
    fputc('\n', fp);
    for (size_t k = 0; k < r->n && !ferror(fp); k++) {
        fprintf(fp, "%.9f", (double)k / r->fs_hz);
        for (size_t i = 1; i < nc; i++)
            fprintf(fp, ",%.6f", fit_series(r, i)[k] * 1e3);
        fputc('\n', fp);
    }
    return ferror(fp) ? GLS_EIO : GLS_OK;
}
