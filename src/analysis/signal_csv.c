/* analyze's frames and cycles tables (glissando/signal.h): their columns
 * and metadata in one place. */
#include "glissando/signal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/traj.h"

/* The frames' columns, for a trajectory [0] and an audio signal [1]. */
static const gls_column_id frames_columns[][2] = {
    {GLS_COLUMN_TIME_S, GLS_COLUMN_TIME_S},
    {GLS_COLUMN_F0_LEFT_HZ, GLS_COLUMN_F0_LEFT_HZ},
    {GLS_COLUMN_F0_RIGHT_HZ, GLS_COLUMN_F0_RIGHT_HZ},
    {GLS_COLUMN_ENV_LEFT_MM, GLS_COLUMN_ENV_LEFT_FS},
    {GLS_COLUMN_ENV_RIGHT_MM, GLS_COLUMN_ENV_RIGHT_FS},
    {GLS_COLUMN_VOICED, GLS_COLUMN_VOICED},
};

/* The cycles' columns, the same way. */
enum { CYC_QUOTIENT = 5 };
static const gls_column_id cycles_columns[][2] = {
    {GLS_COLUMN_START_S, GLS_COLUMN_START_S},
    {GLS_COLUMN_END_S, GLS_COLUMN_END_S},
    {GLS_COLUMN_SIDE, GLS_COLUMN_SIDE},
    {GLS_COLUMN_F0_HZ, GLS_COLUMN_F0_HZ},
    {GLS_COLUMN_PEAK_MM, GLS_COLUMN_PEAK_FS},
    [CYC_QUOTIENT] = {GLS_COLUMN_OPEN_QUOTIENT, GLS_COLUMN_CONTACT_QUOTIENT},
};

#define NFRAMES_COLS (sizeof frames_columns / sizeof frames_columns[0])
#define NCYCLES_COLS (sizeof cycles_columns / sizeof cycles_columns[0])

const char *gls_signal_frames_column_name(size_t i, int audio)
{
    return i < NFRAMES_COLS ? gls_column_name(frames_columns[i][audio != 0])
                            : NULL;
}

const char *gls_signal_cycles_column_name(size_t i, int audio)
{
    return i < NCYCLES_COLS ? gls_column_name(cycles_columns[i][audio != 0])
                            : NULL;
}

static void put_value(FILE *fp, const char *fmt, double v)
{
    if (isfinite(v))
        fprintf(fp, fmt, v);
    else
        fputs("nan", fp);
}

static void header(FILE *fp, const char *(*name)(size_t, int), int audio)
{
    for (size_t i = 0; name(i, audio); i++)
        fprintf(fp, "%s%s", i ? "," : "", name(i, audio));
    fputc('\n', fp);
}

/* The metadata both tables start with. */
static gls_status write_meta(FILE *fp, const gls_signal_csv_info *in)
{
    const gls_signal_options *p = &in->options;
    const size_t cap = 2 * strlen(in->source) + 4;
    char *source = malloc(cap);
    if (!source)
        return GLS_ENOMEM;
    fprintf(fp, "# fs_hz=%.10g\n# window_s=%.10g\n# hop_s=%.10g\n"
                "# fmin_hz=%.10g\n# fmax_hz=%.10g\n# source=%s\n",
            in->fs_hz, p->window_s, p->hop_s, p->fmin_hz, p->fmax_hz,
            gls_traj_meta_text(in->source, source, cap));
    free(source);
    fprintf(fp, "# unit=%s\n", in->audio ? "full_scale" : "mm");
    fprintf(fp, "# sides=%s%s%s\n", in->has_side[0] ? "left" : "",
            in->has_side[0] && in->has_side[1] ? "," : "",
            in->has_side[1] ? "right" : "");
    if (in->have_phase) {
        fprintf(fp, "# phase_difference_cycles=%.6f\n"
                    "# phase_difference_deg=%.3f\n# phase_pairs=%zu\n",
                in->phase_cycles, 360.0 * in->phase_cycles, in->phase_pairs);
        fprintf(fp, "# phase difference: mean of (opening time right - "
                    "opening time left) / period; positive: the right fold "
                    "opens later (lags)\n");
    }
    return GLS_OK;
}

gls_status gls_signal_frames_write(FILE *fp, const gls_signal_frames_table *v,
                                   const gls_signal_csv_info *info)
{
    if (!fp || !v || !info || !info->source || (v->n && (!v->t_s || !v->voiced)))
        return GLS_EINVAL;
    fprintf(fp, "# glissando analyze: f0 by short-term Fourier analysis "
                "refined against the glide, envelope by synchronous folding "
                "(docs/analysis.md)\n");
    if (write_meta(fp, info) != GLS_OK)
        return GLS_ENOMEM;
    if (v->from_cycles)
        fprintf(fp, "# frames_from=cycles (the clip is shorter than one "
                    "analysis window: one frame per glottal cycle, at its "
                    "centre, with its f0 and peak%s)\n",
                v->n ? "" : "; it holds no whole cycle, so no frame");
    /* Named by what they are for the input: mm of a trajectory, full
     * scale of an audio (EGG) signal. */
    header(fp, gls_signal_frames_column_name, info->audio);
    for (size_t k = 0; k < v->n && !ferror(fp); k++) {
        fprintf(fp, "%.7f", v->t_s[k]);
        for (int s = 0; s < 2; s++) {
            fputc(',', fp);
            put_value(fp, "%.4f", v->f0_hz[s] ? v->f0_hz[s][k] : NAN);
        }
        for (int s = 0; s < 2; s++) {
            fputc(',', fp);
            put_value(fp, "%.6f", v->env[s] ? v->env[s][k] : NAN);
        }
        fprintf(fp, ",%d\n", v->voiced[k] ? 1 : 0);
    }
    return ferror(fp) ? GLS_EIO : GLS_OK;
}

gls_status gls_signal_cycles_write(FILE *fp,
                                   const gls_signal_cycles *const cycles[2],
                                   double t0_s, const gls_signal_csv_info *info)
{
    if (!fp || !cycles || !info || !info->source)
        return GLS_EINVAL;
    const gls_signal_options *p = &info->options;
    fprintf(fp, "# glissando analyze: glottal cycles from one opening instant "
                "to the next (docs/analysis.md); voiced cycles only\n");
    if (write_meta(fp, info) != GLS_OK)
        return GLS_ENOMEM;
    /* A trajectory's cycle is open above the closed level; an EGG's (contact
     * upwards) is in contact above its level: the same measure, named by
     * what it means for the input. */
    fprintf(fp, "# %s: fraction of the cycle above %s + %.2f "
                "(peak - closed)%s\n",
            gls_signal_cycles_column_name(CYC_QUOTIENT, info->audio),
            isnan(p->closed_level) ? "the cycle's minimum" : "0 (closed)",
            p->oq_level, info->audio ? "; for an EGG with contact upwards, the "
                                       "contact quotient" : "");
    header(fp, gls_signal_cycles_column_name, info->audio);
    for (int s = 0; s < 2; s++) {
        for (size_t i = 0; cycles[s] && i < cycles[s]->n; i++) {
            const gls_signal_cycle *c = &cycles[s]->c[i];
            if (!c->voiced)
                continue;
            fprintf(fp, "%.7f,%.7f,%s,%.4f,%.6f,%.4f\n", t0_s + c->start_s,
                    t0_s + c->end_s, s ? "right" : "left", c->f0_hz,
                    c->peak, c->open_quotient);
        }
    }
    return ferror(fp) ? GLS_EIO : GLS_OK;
}
