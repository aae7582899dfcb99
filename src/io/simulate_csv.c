/* A simulation as a trajectory CSV (glissando/simulate_csv.h): its
 * columns and metadata in one place. */
#include "glissando/simulate_csv.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/traj.h"

/* What a column holds, in the file's unit. */
typedef enum { LOWER_L, LOWER_R, UPPER_L, UPPER_R, AREA1, AREA2, AREA_MIN,
               FLOW, Q, PS, NEXTRA } extra_kind;

/* The columns after the sides, in file order. */
static const struct {
    gls_column_id id;
    const char *format;
} extra[NEXTRA] = {
    [LOWER_L] = {GLS_COLUMN_LEFT_LOWER_MM, "%.6f"},
    [LOWER_R] = {GLS_COLUMN_RIGHT_LOWER_MM, "%.6f"},
    [UPPER_L] = {GLS_COLUMN_LEFT_UPPER_MM, "%.6f"},
    [UPPER_R] = {GLS_COLUMN_RIGHT_UPPER_MM, "%.6f"},
    [AREA1] = {GLS_COLUMN_AREA1_MM2, "%.6f"},
    [AREA2] = {GLS_COLUMN_AREA2_MM2, "%.6f"},
    [AREA_MIN] = {GLS_COLUMN_GLOTTAL_AREA_MM2, "%.6f"},
    [FLOW] = {GLS_COLUMN_FLOW_ML_PER_S, "%.4f"},
    [Q] = {GLS_COLUMN_Q, "%.6f"},
    [PS] = {GLS_COLUMN_PS_CMH2O, "%.5f"},
};

size_t gls_simulate_csv_columns(void)
{
    return NEXTRA;
}

const char *gls_simulate_csv_column_name(size_t i)
{
    return i < NEXTRA ? gls_column_name(extra[i].id) : NULL;
}

gls_status gls_simulate_csv_column_values(const gls_simulate_output *out,
                                          size_t i, double *v)
{
    if (!out || !v || i >= NEXTRA)
        return GLS_EINVAL;
    for (size_t k = 0; k < out->n; k++) {
        double x = 0.0;
        switch ((extra_kind)i) {
        case LOWER_L: x = out->edge_m[0][k] * 1e3; break;
        case LOWER_R: x = out->edge_m[1][k] * 1e3; break;
        case UPPER_L: x = out->edge2_m[0][k] * 1e3; break;
        case UPPER_R: x = out->edge2_m[1][k] * 1e3; break;
        case AREA1: x = out->a1_m2[k] * 1e6; break;
        case AREA2: x = out->a2_m2[k] * 1e6; break;
        case AREA_MIN: x = fmax(0.0, out->amin_m2[k]) * 1e6; break;
        case FLOW: x = out->flow_m3_per_s[k] * 1e6; break;
        case Q: x = out->q[k]; break;
        case PS: x = out->ps_pa[k] / GLS_PA_PER_CMH2O; break;
        case NEXTRA: break;
        }
        v[k] = x;
    }
    return GLS_OK;
}

/* The comment lines: description, fs_hz, settings, tissue, column notes. */
enum { NLINES = 40, LINE_CAP = 1100 };

static size_t settings_lines(char (*lines)[LINE_CAP],
                             const gls_simulate_output *out,
                             const gls_simulate_stats *st,
                             const gls_model_params *p,
                             const gls_simulate_csv_info *a)
{
    size_t nl = 0;
#define LINE(...) snprintf(lines[nl++], LINE_CAP, __VA_ARGS__)
#define NAME(id) gls_column_name(GLS_COLUMN_##id)
    LINE("glissando simulate: two-mass model (Steinecke & Herzel 1995), "
         "time-dependent Q(t), Ps(t)");
    LINE("fs_hz=%.10g", out->fs_hz);
    LINE("rate_hz=%.10g", st->rate_hz);
    LINE("step_s=%.6g", st->step_s);
    LINE("steps_per_sample=%u", st->steps_per_sample);
    LINE("duration_s=%.10g", a->duration_s);
    LINE("warmup_s=%.10g", a->warmup_s);
    if (a->schedule) {
        char name[LINE_CAP - 16];
        LINE("schedule=%s", gls_traj_meta_text(a->schedule, name, sizeof name));
    } else {
        LINE("schedule=%s", a->schedule_kind);
        LINE("q=%.10g:%.10g", a->q[0], a->q[1]);
        LINE("%s=%.10g:%.10g", NAME(PS_CMH2O), a->ps_cmh2o[0], a->ps_cmh2o[1]);
        LINE("ramp=%s", a->ramp);
        LINE("%s=%.10g", NAME(Q_ASYM), a->q_asym);
    }
    LINE("mm_per_px_source=simulation (the model's distances in mm%s)",
         a->quant_mm > 0.0 ? ", rounded to --quant" : "");
    LINE("fps_source=simulation (--fs)");
    LINE("left_side=the model's left fold");
    LINE("segmentation=none (a simulation: no video)");
    LINE("theta=%s", a->theta);
    LINE("noise_mm=%.6g", a->noise_mm);
    LINE("quant_mm=%.6g", a->quant_mm);
    LINE("seed=%lu", a->seed);
    LINE("rk4_steps=%llu", st->work.steps);
    LINE("rhs_evals=%llu", st->work.rhs_evals);
    /* The tissue, under the parameter table's names. */
    LINE("%s=%.6g", NAME(M1_G), p->m1_kg * 1e3);
    LINE("%s=%.6g", NAME(M2_G), p->m2_kg * 1e3);
    LINE("%s=%.6g", NAME(K1_N_PER_M), p->k1_n_per_m);
    LINE("%s=%.6g", NAME(K2_N_PER_M), p->k2_n_per_m);
    LINE("%s=%.6g", NAME(KC_N_PER_M), p->kc_n_per_m);
    LINE("r_kg_per_s=%.6g", p->r1_kg_per_s);
    LINE("d1_mm=%.6g", p->d1_m * 1e3);
    LINE("d2_mm=%.6g", p->d2_m * 1e3);
    LINE("l_mm=%.6g", p->l_m * 1e3);
    LINE("%s=%.6g", NAME(A0_MM2), p->a01_m2 * 1e6);
    LINE("%s=%.6g", NAME(A02_MM2), p->a02_m2 * 1e6);
    LINE("observable=%s", gls_observable_name(a->observable));
    LINE("columns: left_mm/right_mm the observable (%s), with camera noise if "
         "asked; *_lower_mm and *_upper_mm the lower and upper masses' edge "
         "distances from the midline; area1/area2 lower/upper glottal areas, "
         "negative while the folds overlap; glottal_area = max(0, a_min); "
         "flow = glottal volume flow",
         a->observable == GLS_OBSERVABLE_GAP
             ? "gap: per side the narrower of the two masses' openings"
             : "lower: the lower mass's edge distance from the midline");
#undef NAME
#undef LINE
    return nl;
}

gls_status gls_simulate_csv_write(const char *path,
                                  const gls_simulate_output *out,
                                  const double *const side_mm[2],
                                  const gls_simulate_stats *stats,
                                  const gls_model_params *p,
                                  const gls_simulate_csv_info *info,
                                  gls_output_batch *batch,
                                  gls_diag *diag)
{
    if (!out || !side_mm || !side_mm[0] || !side_mm[1] || !stats || !p ||
        !info || !info->theta || (!info->schedule && (!info->schedule_kind ||
                                                      !info->ramp))) {
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "cannot write the simulation: missing arguments");
        return GLS_EINVAL;
    }
    const size_t n = out->n;
    char(*lines)[LINE_CAP] = malloc(NLINES * sizeof *lines);
    const size_t arrays = 2 + NEXTRA;
    double *block = n <= SIZE_MAX / sizeof(double) / arrays
                        ? malloc(arrays * n * sizeof *block)
                        : NULL;
    if (!lines || !block) {
        free(lines);
        free(block);
        gls_diag_at(diag, path, 0, 0, NULL);
        gls_diag_set(diag, "out of memory");
        return GLS_ENOMEM;
    }
    const size_t nl = settings_lines(lines, out, stats, p, info);
    const char *comments[NLINES];
    for (size_t i = 0; i < nl; i++)
        comments[i] = lines[i];
    /* The camera's edges (mm) back in m for the trajectory, and the other
     * observables in the file's units. */
    gls_traj_column cols[NEXTRA];
    for (size_t j = 0; j < NEXTRA; j++) {
        double *v = block + (2 + j) * n;
        gls_simulate_csv_column_values(out, j, v);
        cols[j] = (gls_traj_column){gls_column_name(extra[j].id), v,
                                    extra[j].format};
    }
    gls_traj t;
    memset(&t, 0, sizeof t);
    t.n = n;
    t.fs_hz = out->fs_hz;
    t.t_s = out->t_s;
    for (int s = 0; s < 2; s++) {
        t.side_m[s] = block + (size_t)s * n;
        for (size_t k = 0; k < n; k++)
            t.side_m[s][k] = side_mm[s][k] * 1e-3;
    }
    const gls_status rc =
        gls_traj_write_columns(path, &t, comments, nl, cols, NEXTRA, batch, diag);
    free(block);
    free(lines);
    return rc;
}
