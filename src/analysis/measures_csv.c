/* measure's files (glissando/measures.h): the columns it looks for in
 * its input and those it writes, in one place. */
#include "glissando/measures.h"

#include <math.h>

#include "glissando/columns.h"

/* The area columns, in the order looked for. */
static const gls_column_id area_columns[] = {
    GLS_COLUMN_GLOTTAL_AREA_MM2, GLS_COLUMN_GLOTTAL_AREA_PX2,
    GLS_COLUMN_MODEL_MM};

/* The side pairs, in order: partial areas first, then edge distances
 * (the last EDGE_PAIRS). */
static const gls_column_id side_columns[][2] = {
    {GLS_COLUMN_LEFT_AREA_MM2, GLS_COLUMN_RIGHT_AREA_MM2},
    {GLS_COLUMN_LEFT_AREA_PX2, GLS_COLUMN_RIGHT_AREA_PX2},
    {GLS_COLUMN_GLOTTAL_AREA_LEFT_MM2, GLS_COLUMN_GLOTTAL_AREA_RIGHT_MM2},
    {GLS_COLUMN_GLOTTAL_AREA_LEFT_PX2, GLS_COLUMN_GLOTTAL_AREA_RIGHT_PX2},
    {GLS_COLUMN_LEFT_MM, GLS_COLUMN_RIGHT_MM},
    {GLS_COLUMN_LEFT_PX, GLS_COLUMN_RIGHT_PX},
};
#define NAREA (sizeof area_columns / sizeof area_columns[0])
#define NSIDE (sizeof side_columns / sizeof side_columns[0])
#define EDGE_PAIRS 2

/* The output's columns before the measures. */
static const gls_column_id lead_columns[] = {
    GLS_COLUMN_CYCLE, GLS_COLUMN_T_START_S, GLS_COLUMN_T_END_S};
#define NLEAD (sizeof lead_columns / sizeof lead_columns[0])

const char *gls_measures_area_column(size_t i)
{
    return i < NAREA ? gls_column_name(area_columns[i]) : NULL;
}

const char *gls_measures_side_column(size_t i, int side)
{
    return i < NSIDE && (side == 0 || side == 1)
               ? gls_column_name(side_columns[i][side])
               : NULL;
}

int gls_measures_side_pair_is_edges(size_t i)
{
    return i < NSIDE && i >= NSIDE - EDGE_PAIRS;
}

const char *gls_measures_csv_column_name(size_t i)
{
    if (i < NLEAD)
        return gls_column_name(lead_columns[i]);
    return gls_measures_name((gls_measure)(i - NLEAD));
}

static void put_value(FILE *fp, double v)
{
    if (isfinite(v))
        fprintf(fp, ",%.6g", v);
    else
        fputs(",nan", fp);
}

gls_status gls_measures_write(FILE *fp, const gls_measures_result *r,
                              const gls_measures_csv_info *info)
{
    if (!fp || !r || !info || !info->source || !info->area_column)
        return GLS_EINVAL;
    fprintf(fp, "# glissando measure: glottal-area-waveform measures per "
                "cycle (docs/measures.md)\n# source=%s\n# area_column=%s\n"
                "# sides=%s%s%s\n# fs_hz=%.10g\n# level=%.6g\n",
            info->source, info->area_column,
            info->left_column ? info->left_column : "none",
            info->left_column ? "," : "",
            info->right_column ? info->right_column : "", info->fs_hz,
            info->level);
    for (size_t i = 0; gls_measures_csv_column_name(i); i++)
        fprintf(fp, "%s%s", i ? "," : "", gls_measures_csv_column_name(i));
    fputc('\n', fp);
    for (size_t i = 0; i < r->n && !ferror(fp); i++) {
        const gls_measures_cycle *c = &r->cycle[i];
        fprintf(fp, "%zu,%.9f,%.9f", i + 1, c->t_start_s + info->t0_s,
                c->t_end_s + info->t0_s);
        for (size_t m = 0; m < GLS_MEASURE_COUNT; m++)
            put_value(fp, c->value[m]);
        fputc('\n', fp);
    }
    return ferror(fp) ? GLS_EIO : GLS_OK;
}
