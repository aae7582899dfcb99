/* Parameter tables (see glissando/params.h): the one list of columns,
 * with their names, units and printed precision. */
#include "glissando/params.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/model.h"
#include "glissando/output.h"

/* Units at the file boundary: what a column's SI value is multiplied by,
 * or divided by, to give the file's number. */
typedef enum { UNIT_SI, UNIT_MILLI, UNIT_CMH2O, UNIT_MM2 } unit;

static const struct {
    gls_column_id id;   /* its name: gls_column_name */
    const char *format; /* printf of the file's number */
    unit u;
} columns[GLS_PARAMS_COLUMNS] = {
    [GLS_PARAMS_TIME] = {GLS_COLUMN_TIME_S, "%.6f", UNIT_SI},
    [GLS_PARAMS_F0_EXP] = {GLS_COLUMN_F0_EXP_HZ, "%.4f", UNIT_SI},
    [GLS_PARAMS_F0_MODEL] = {GLS_COLUMN_F0_MODEL_HZ, "%.4f", UNIT_SI},
    [GLS_PARAMS_ENV_EXP] = {GLS_COLUMN_ENV_EXP_MM, "%.5f", UNIT_MILLI},
    [GLS_PARAMS_ENV_MODEL] = {GLS_COLUMN_ENV_MODEL_MM, "%.5f", UNIT_MILLI},
    [GLS_PARAMS_Q] = {GLS_COLUMN_Q, "%.6f", UNIT_SI},
    [GLS_PARAMS_PS] = {GLS_COLUMN_PS_CMH2O, "%.5f", UNIT_CMH2O},
    [GLS_PARAMS_PS_MEAN] = {GLS_COLUMN_PS_MEAN_CMH2O, "%.5f", UNIT_CMH2O},
    [GLS_PARAMS_M1] = {GLS_COLUMN_M1_G, "%.6f", UNIT_MILLI},
    [GLS_PARAMS_M2] = {GLS_COLUMN_M2_G, "%.6f", UNIT_MILLI},
    [GLS_PARAMS_K1] = {GLS_COLUMN_K1_N_PER_M, "%.4f", UNIT_SI},
    [GLS_PARAMS_K2] = {GLS_COLUMN_K2_N_PER_M, "%.4f", UNIT_SI},
    [GLS_PARAMS_KC] = {GLS_COLUMN_KC_N_PER_M, "%.4f", UNIT_SI},
    [GLS_PARAMS_Q_RIGHT] = {GLS_COLUMN_Q_RIGHT, "%.6f", UNIT_SI},
    [GLS_PARAMS_Q_ASYM] = {GLS_COLUMN_Q_ASYM, "%.6f", UNIT_SI},
    [GLS_PARAMS_M1_RIGHT] = {GLS_COLUMN_M1_RIGHT_G, "%.6f", UNIT_MILLI},
    [GLS_PARAMS_M2_RIGHT] = {GLS_COLUMN_M2_RIGHT_G, "%.6f", UNIT_MILLI},
    [GLS_PARAMS_K1_RIGHT] = {GLS_COLUMN_K1_RIGHT_N_PER_M, "%.4f", UNIT_SI},
    [GLS_PARAMS_K2_RIGHT] = {GLS_COLUMN_K2_RIGHT_N_PER_M, "%.4f", UNIT_SI},
    [GLS_PARAMS_KC_RIGHT] = {GLS_COLUMN_KC_RIGHT_N_PER_M, "%.4f", UNIT_SI},
    [GLS_PARAMS_A0] = {GLS_COLUMN_A0_MM2, "%.5f", UNIT_MM2},
    [GLS_PARAMS_XI0] = {GLS_COLUMN_XI0_MM, "%.6f", UNIT_MILLI},
    [GLS_PARAMS_A02] = {GLS_COLUMN_A02_MM2, "%.5f", UNIT_MM2},
    [GLS_PARAMS_XI02] = {GLS_COLUMN_XI02_MM, "%.6f", UNIT_MILLI},
    [GLS_PARAMS_Q_LO] = {GLS_COLUMN_Q_LO, "%.6f", UNIT_SI},
    [GLS_PARAMS_Q_HI] = {GLS_COLUMN_Q_HI, "%.6f", UNIT_SI},
    [GLS_PARAMS_PS_LO] = {GLS_COLUMN_PS_LO_CMH2O, "%.5f", UNIT_CMH2O},
    [GLS_PARAMS_PS_HI] = {GLS_COLUMN_PS_HI_CMH2O, "%.5f", UNIT_CMH2O},
    [GLS_PARAMS_Q_ASYM_LO] = {GLS_COLUMN_Q_ASYM_LO, "%.6f", UNIT_SI},
    [GLS_PARAMS_Q_ASYM_HI] = {GLS_COLUMN_Q_ASYM_HI, "%.6f", UNIT_SI},
    [GLS_PARAMS_Q_RIGHT_LO] = {GLS_COLUMN_Q_RIGHT_LO, "%.6f", UNIT_SI},
    [GLS_PARAMS_Q_RIGHT_HI] = {GLS_COLUMN_Q_RIGHT_HI, "%.6f", UNIT_SI},
    [GLS_PARAMS_PS_REL] = {GLS_COLUMN_PS_REL, "%.5f", UNIT_SI},
    [GLS_PARAMS_PS_REL_LO] = {GLS_COLUMN_PS_REL_LO, "%.5f", UNIT_SI},
    [GLS_PARAMS_PS_REL_HI] = {GLS_COLUMN_PS_REL_HI, "%.5f", UNIT_SI},
    [GLS_PARAMS_PS_MODEL] = {GLS_COLUMN_PS_MODEL_CMH2O, "%.5f", UNIT_CMH2O},
    [GLS_PARAMS_PS_SCALE] = {GLS_COLUMN_PS_SCALE, "%.5f", UNIT_SI},
    [GLS_PARAMS_LENGTH] = {GLS_COLUMN_GLOTTAL_LENGTH_MM, "%.4f", UNIT_MILLI},
};

/* The columns written for a one-sided fit come first; the right side's
 * (only after a two-sided fit) from ONE_SIDED_COLUMNS to REST_COLUMNS;
 * from REST_COLUMNS on (rest opening, intervals) always, but for the
 * right side's intervals from RIGHT_INTERVALS on (two-sided only). */
#define ONE_SIDED_COLUMNS GLS_PARAMS_Q_RIGHT
#define REST_COLUMNS GLS_PARAMS_A0
#define RIGHT_INTERVALS GLS_PARAMS_Q_ASYM_LO
#define SCALE_COLUMNS GLS_PARAMS_PS_REL

/* The flags column's words for the GLS_FRAME_* bits. */
static const struct {
    unsigned bit;
    const char *name;
} flag_names[] = {
    {GLS_FRAME_UNVOICED, "unvoiced"}, {GLS_FRAME_AMP_LOW, "amp_low"},
    {GLS_FRAME_AMP_HIGH, "amp_high"}, {GLS_FRAME_Q_RANGE, "q_range"},
    {GLS_FRAME_JUMP, "f0_jump"},      {GLS_FRAME_UNFIT, "unfit"},
    {GLS_FRAME_F0_MISFIT, "f0_misfit"}, {GLS_FRAME_ENV_MISFIT, "env_misfit"},
    {GLS_FRAME_PHASE_MISFIT, "phase_misfit"},
};

const char *gls_params_column_name(gls_params_column c)
{
    return (unsigned)c < GLS_PARAMS_COLUMNS ? gls_column_name(columns[c].id) : NULL;
}

static double to_file(unit u, double si)
{
    switch (u) {
    case UNIT_MILLI:
        return si * 1e3;
    case UNIT_CMH2O:
        return si / GLS_PA_PER_CMH2O;
    case UNIT_MM2:
        return si * 1e6;
    case UNIT_SI:
        break;
    }
    return si;
}

static double from_file(unit u, double v)
{
    switch (u) {
    case UNIT_MILLI:
        return v * 1e-3;
    case UNIT_CMH2O:
        return v * GLS_PA_PER_CMH2O;
    case UNIT_MM2:
        return v * 1e-6;
    case UNIT_SI:
        break;
    }
    return v;
}

/* The SI value of column c at frame k of r. */
static double value_at(const gls_invert_result *r, const gls_model_params *p,
                       gls_params_column c, size_t k)
{
    /* The tissue's scale: masses and stiffnesses as physical as Ps. */
    const double s = r->ps_scale && isfinite(r->ps_scale[k]) ? r->ps_scale[k] : 1.0;
    const double q = r->q[k];
    const double qr = q * r->q_asym[k];
    switch (c) {
    case GLS_PARAMS_TIME:
        return r->t_s[k];
    case GLS_PARAMS_F0_EXP:
        return r->f0_exp_hz[k];
    case GLS_PARAMS_F0_MODEL:
        return r->f0_model_hz[k];
    case GLS_PARAMS_ENV_EXP:
        return r->env_exp_m[k];
    case GLS_PARAMS_ENV_MODEL:
        return r->env_model_m[k];
    case GLS_PARAMS_Q:
        return q;
    case GLS_PARAMS_PS:
        return r->ps_pa[k];
    case GLS_PARAMS_PS_MEAN:
        return r->ps_mean_pa[k];
    case GLS_PARAMS_M1:
        return s * p->m1_kg / q;
    case GLS_PARAMS_M2:
        return s * p->m2_kg / q;
    case GLS_PARAMS_K1:
        return s * p->k1_n_per_m * q;
    case GLS_PARAMS_K2:
        return s * p->k2_n_per_m * q;
    case GLS_PARAMS_KC:
        return s * p->kc_n_per_m * q;
    case GLS_PARAMS_Q_RIGHT:
        return qr;
    case GLS_PARAMS_Q_ASYM:
        return r->q_asym[k];
    case GLS_PARAMS_M1_RIGHT:
        return s * p->m1_kg / qr;
    case GLS_PARAMS_M2_RIGHT:
        return s * p->m2_kg / qr;
    case GLS_PARAMS_K1_RIGHT:
        return s * p->k1_n_per_m * qr;
    case GLS_PARAMS_K2_RIGHT:
        return s * p->k2_n_per_m * qr;
    case GLS_PARAMS_KC_RIGHT:
        return s * p->kc_n_per_m * qr;
    case GLS_PARAMS_A0:
        return r->rest_opening_m2;
    case GLS_PARAMS_XI0:
        return 0.5 * r->rest_opening_m2 / p->l_m;
    case GLS_PARAMS_A02:
        return r->rest_opening_a02_m2;
    case GLS_PARAMS_XI02:
        return 0.5 * r->rest_opening_a02_m2 / p->l_m;
    case GLS_PARAMS_Q_LO:
        return r->q_lo ? r->q_lo[k] : NAN;
    case GLS_PARAMS_Q_HI:
        return r->q_hi ? r->q_hi[k] : NAN;
    case GLS_PARAMS_PS_LO:
        return r->ps_lo_pa ? r->ps_lo_pa[k] : NAN;
    case GLS_PARAMS_PS_HI:
        return r->ps_hi_pa ? r->ps_hi_pa[k] : NAN;
    case GLS_PARAMS_Q_ASYM_LO:
        return r->q_asym_lo ? r->q_asym_lo[k] : NAN;
    case GLS_PARAMS_Q_ASYM_HI:
        return r->q_asym_hi ? r->q_asym_hi[k] : NAN;
    case GLS_PARAMS_Q_RIGHT_LO:
        return r->q_right_lo ? r->q_right_lo[k] : NAN;
    case GLS_PARAMS_Q_RIGHT_HI:
        return r->q_right_hi ? r->q_right_hi[k] : NAN;
    case GLS_PARAMS_PS_REL:
        return r->ps_rel ? r->ps_rel[k] : NAN;
    case GLS_PARAMS_PS_REL_LO:
        return r->ps_rel_lo ? r->ps_rel_lo[k] : NAN;
    case GLS_PARAMS_PS_REL_HI:
        return r->ps_rel_hi ? r->ps_rel_hi[k] : NAN;
    case GLS_PARAMS_PS_MODEL:
        return r->ps_model_pa ? r->ps_model_pa[k] : NAN;
    case GLS_PARAMS_PS_SCALE:
        return r->ps_scale ? r->ps_scale[k] : NAN;
    case GLS_PARAMS_LENGTH:
        return r->length_m ? r->length_m[k] : NAN;
    case GLS_PARAMS_COLUMNS:
        break;
    }
    return NAN;
}

const char *gls_params_column_format(gls_params_column c)
{
    return (unsigned)c < GLS_PARAMS_COLUMNS ? columns[c].format : NULL;
}

int gls_params_column_present(const gls_invert_result *r, gls_params_column c)
{
    if (!r || (unsigned)c >= GLS_PARAMS_COLUMNS)
        return 0;
    if (c >= SCALE_COLUMNS) {
        if (c == GLS_PARAMS_PS_REL_LO || c == GLS_PARAMS_PS_REL_HI)
            return r->q_lo != NULL;
        if (c == GLS_PARAMS_LENGTH)
            return r->length_m && r->length_median_m == r->length_median_m;
        return 1;
    }
    if (c >= GLS_PARAMS_Q_LO && !r->q_lo)
        return 0; /* a method that computes no intervals */
    if (r->two_sided)
        return 1;
    return (int)c < ONE_SIDED_COLUMNS || ((int)c >= REST_COLUMNS && (int)c < RIGHT_INTERVALS);
}

size_t gls_params_columns_of(const gls_invert_result *r)
{
    size_t n = 0;
    for (int c = 0; c < GLS_PARAMS_COLUMNS; c++)
        n += (size_t)gls_params_column_present(r, (gls_params_column)c);
    return n;
}

gls_status gls_params_column_values(const gls_invert_result *r,
                                    gls_params_column c, double *out)
{
    if (!out || !gls_params_column_present(r, c))
        return GLS_EINVAL;
    const gls_model_params p = gls_model_params_standard();
    for (size_t k = 0; k < r->nframes; k++)
        out[k] = to_file(columns[c].u, value_at(r, &p, c, k));
    return GLS_OK;
}

const char *gls_params_flags_text(unsigned flags, char *buf, size_t cap)
{
    if (!buf || cap == 0)
        return buf;
    size_t len = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < sizeof flag_names / sizeof flag_names[0]; i++) {
        if ((flags & flag_names[i].bit) && len < cap)
            len += (size_t)snprintf(buf + len, cap - len, "%s%s",
                                    len ? "+" : "", flag_names[i].name);
    }
    if (len == 0)
        snprintf(buf, cap, "ok");
    return buf;
}

static void put_flags(FILE *fp, unsigned f)
{
    char text[128];
    fprintf(fp, "%s\n", gls_params_flags_text(f, text, sizeof text));
}

/* The recording's value of key among info's carried metadata (NULL). */
static const char *carried(const gls_params_info *info, const char *key)
{
    for (size_t i = 0; info && i < info->nmeta; i++)
        if (info->meta_keys[i] && strcmp(info->meta_keys[i], key) == 0)
            return info->meta_values[i];
    return NULL;
}

gls_status gls_params_write(FILE *fp, const gls_invert_result *r,
                            const gls_params_info *info)
{
    if (!fp || !r || !info || !info->source || !info->side || !info->method)
        return GLS_EINVAL;
    const gls_model_params p = gls_model_params_standard();
    fprintf(fp, "# glissando invert: %s two-mass model fitted to %s"
                " (%s side%s)\n",
            r->fit_kind == GLS_FIT_KIND_STATIONARY ? "stationary" : "time-dependent",
            info->source, info->side,
            strcmp(info->side, "both") == 0 ? "s" : "");
    fprintf(fp, "# side=%s\n", info->side);
    for (size_t i = 0; i < info->nmeta; i++)
        fprintf(fp, "# %s=%s\n", info->meta_keys[i], info->meta_values[i]);
    fprintf(fp, "# method=%s\n# converged=%s\n# correlation=%.6f\n"
                "# simulations=%lu\n# fs_hz=%.10g\n# steps_per_sample=%u\n",
            info->method, r->converged ? "true" : "false", r->correlation,
            r->simulations, r->fs_hz, r->steps_per_sample);
    fprintf(fp, "# columns: f0 and envelope of the recording (exp) and of the "
                "fitted model; Q tension factor (k = k0 Q, m = m0 / Q); "
                "ps_mean_cmH2O sliding mean of Ps; flags: ok, or why a frame "
                "is not to be trusted; nan where there is no value\n");
    if (r->two_sided)
        fprintf(fp, "# both sides fitted: Q is the left side's, Q_right = Q "
                    "q_asym the right side's (and their masses, stiffnesses)\n");
    fprintf(fp, "# rest openings: a0_mm2 (the lower mass's, a01) and a02_mm2 (the "
                "upper's), both sides together, %s, constant over the recording; "
                "xi0_mm = a01 / (2 l), xi02_mm = a02 / (2 l), the edges' distances "
                "from the midline at rest (negative: pressed)\n",
            r->rest_source == GLS_REST_SOURCE_FITTED     ? "fitted"
            : r->rest_source == GLS_REST_SOURCE_STANDARD ? "the model's standard (the "
                                                           "closed phase matches it)"
                                                         : "as given");
    const char *obs = gls_observable_name(r->observable);
    fprintf(fp, "# observable=%s\n", obs ? obs : "lower");
    const char *kind = gls_invert_fit_kind_name(r->fit_kind);
    if (kind && r->fit_kind != GLS_FIT_KIND_AUTO)
        fprintf(fp, "# fit_kind=%s\n# fit_kind_reason=%s\n", kind, r->fit_kind_text);
    if (r->fit_kind == GLS_FIT_KIND_STATIONARY)
        fprintf(fp, "# stationary fit: one row, the constant parameters over the whole "
                    "recording (its middle's time)\n");
    if (r->ps_resolution == GLS_PS_RESOLUTION_WINDOW)
        fprintf(fp, "# Ps at the window envelope's resolution (three analysis "
                    "windows, 150 ms at fmin 80 Hz): Ps/Q assumed to change slowly "
                    "(cross-validation on the cycles' amplitudes showed no faster "
                    "change; --ps-resolution cycles to follow each cycle)\n");
    else if (r->ps_resolution == GLS_PS_RESOLUTION_CYCLES)
        fprintf(fp, "# Ps at the cycles' resolution (smoothing by generalised "
                    "cross-validation)\n");
    {
        const char *sc = gls_ps_scale_name(r->ps_scale_source);
        const char *rule = gls_mass_rule_name(r->mass_rule);
        fprintf(fp, "# ps_scale=%s\n# ps_scale_rests_on=%s\n", sc ? sc : "prior",
                r->ps_scale_text);
        /* The scale at the recording's mean and its 95 % range (what
         * plot's pressure figure says). */
        fprintf(fp, "# ps_scale_factor=%.6g\n# ps_scale_interval=%.6g,%.6g\n",
                r->ps_scale_factor, r->ps_scale_lo, r->ps_scale_hi);
        fprintf(fp, "# mass_rule=%s\n# mass_rule_is=%s\n", rule ? rule : "seed",
                r->mass_rule_text);
        fprintf(fp, "# calibration=%s\n# calibration_rel_sd=%.4g\n",
                gls_calibration_name(r->calibration), r->calibration_rel_sd);
        char words[200];
        gls_invert_calibration_words(r, carried(info, "mm_per_px"), words, sizeof words);
        if (words[0])
            fprintf(fp, "# calibration_sensitivity=%s\n", words);
        fprintf(fp, "# ps_noise_refits=%u\n", r->noise_refits);
        fprintf(fp, "# Ps in two parts: ps_rel = Ps / its mean over the fitted frames (what "
                    "the trajectories determine, with ps_rel_lo/hi); ps_cmH2O the absolute "
                    "Ps on the scale ps_scale names, ps_lo/hi its 95 %% interval (noise, "
                    "the method's own error from ps_noise_refits fits to its own model, "
                    "rest shape, mass rule, calibration and scale); ps_model_cmH2O the "
                    "fitted model's own Ps (SH95's tissue, the seed's rule); ps_scale = "
                    "ps_cmH2O / ps_model_cmH2O: the masses and stiffnesses are the "
                    "model's times it\n");
    }
    if (!r->q_lo)
        fprintf(fp, "# no 95 %% intervals (Q_lo, Q_hi, ps_lo_cmH2O, ps_hi_cmH2O): "
                    "the %s method does not compute them\n", info->method);
    /* The columns: the one-sided ones, the right side's after a two-sided
     * fit, the rest opening's. */
    int cols[GLS_PARAMS_COLUMNS], ncols = 0;
    for (int c = 0; c < GLS_PARAMS_COLUMNS; c++)
        if (gls_params_column_present(r, (gls_params_column)c))
            cols[ncols++] = c;
    for (int i = 0; i < ncols; i++)
        fprintf(fp, "%s,", gls_column_name(columns[cols[i]].id));
    fprintf(fp, "%s\n", gls_column_name(GLS_COLUMN_FLAGS));
    for (size_t k = 0; k < r->nframes; k++) {
        for (int i = 0; i < ncols; i++) {
            const int c = cols[i];
            const double v =
                to_file(columns[c].u, value_at(r, &p, (gls_params_column)c, k));
            if (isfinite(v))
                fprintf(fp, columns[c].format, v);
            else
                fputs("nan", fp);
            fputc(',', fp);
        }
        put_flags(fp, r->flags[k]);
    }
    return ferror(fp) ? GLS_EIO : GLS_OK;
}

gls_status gls_params_write_file(const char *path, const gls_invert_result *r,
                                 const gls_params_info *info, gls_diag *diag)
{
    if (!path || !r || !info)
        return GLS_EINVAL;
    gls_output o;
    gls_status st = gls_output_open(&o, path, diag);
    if (st != GLS_OK)
        return st;
    st = gls_params_write(o.fp, r, info);
    if (st != GLS_OK) {
        gls_diag_set(diag, "%s", st == GLS_EINVAL
                                     ? "the table needs a source, side and method"
                                     : "cannot write the parameter table");
        gls_output_abort(&o);
        return st;
    }
    return gls_output_commit(&o, diag);
}

void gls_params_free(gls_params *p)
{
    if (!p)
        return;
    for (int c = 0; c < GLS_PARAMS_COLUMNS; c++)
        free(p->col[c]);
    gls_table_free(p->table);
    free(p);
}

gls_status gls_params_read(const char *path, gls_params **out,
                           gls_diag *diag)
{
    if (!path || !out)
        return GLS_EINVAL;
    *out = NULL;
    const char *names[GLS_PARAMS_COLUMNS];
    int required[GLS_PARAMS_COLUMNS];
    for (int c = 0; c < GLS_PARAMS_COLUMNS; c++) {
        names[c] = gls_column_name(columns[c].id);
        /* Files glissando writes say "nan" where a frame has no value. */
        required[c] = c == GLS_PARAMS_TIME ? GLS_COL_REQUIRED
                                           : GLS_COL_OPTIONAL_NAN;
    }
    gls_params *p = calloc(1, sizeof *p);
    if (!p)
        return GLS_ENOMEM;
    /* flags is text; a name near a column's but not one is a slip. */
    const char *const known[] = {gls_column_name(GLS_COLUMN_FLAGS), NULL};
    gls_status st = gls_table_read_known(path, names, required,
                                         GLS_PARAMS_COLUMNS, known,
                                         &p->table, diag);
    if (st != GLS_OK) {
        gls_params_free(p);
        return st;
    }
    const gls_table *t = p->table;
    p->n = t->rows;
    for (int c = 0; c < GLS_PARAMS_COLUMNS; c++) {
        if (!t->present[c])
            continue;
        double *x = malloc(t->rows * sizeof *x);
        if (!x) {
            gls_params_free(p);
            gls_diag_set(diag, "out of memory");
            return GLS_ENOMEM;
        }
        for (size_t i = 0; i < t->rows; i++)
            x[i] = from_file(columns[c].u, t->data[i * t->cols + (size_t)c]);
        p->col[c] = x;
    }
    p->side = gls_table_meta(t, "side");
    *out = p;
    return GLS_OK;
}
