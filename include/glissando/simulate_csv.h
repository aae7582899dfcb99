/* glissando — a simulation as a trajectory CSV (what `glissando simulate`
 * writes, SPEC §4): the model's settings and tissue as metadata, the
 * camera's view of the observable as left_mm and right_mm, then the
 * lower and upper masses' edges, the glottal areas, the flow, Q and Ps.
 * The columns after the sides are spelled once, in src/io/simulate_csv.c,
 * for the file and the Python package alike. */
#ifndef GLISSANDO_SIMULATE_CSV_H
#define GLISSANDO_SIMULATE_CSV_H

#include <stddef.h>

#include "glissando/model.h"
#include "glissando/simulate.h"
#include "glissando/output.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How the recording was made, for its metadata. */
typedef struct {
    const char *schedule;      /* the schedule file's path, or NULL: a ramp
                                  of q and ps_cmh2o */
    const char *schedule_kind; /* with a ramp: its kind (gls_schedule_kind) */
    double q[2];               /* with a ramp: Q from q[0] to q[1] */
    double ps_cmh2o[2];        /* with a ramp: Ps (cm H2O) from, to */
    const char *ramp;          /* with a ramp: its shape's name */
    double q_asym;             /* with a ramp: right/left tension ratio */
    double duration_s, warmup_s;
    const char *theta;         /* the unit step's name (hard, smooth) */
    double noise_mm, quant_mm; /* the camera's noise and pixel size (mm) */
    unsigned long seed;        /* the noise seed */
    int observable;            /* GLS_OBSERVABLE_*: what left_mm and
                                  right_mm are */
} gls_simulate_csv_info;

/* Returns the number of columns after time_s and the sides. */
size_t gls_simulate_csv_columns(void);

/* Returns the name of column i (< gls_simulate_csv_columns()) after the
 * sides ("left_lower_mm", ...), or NULL. */
const char *gls_simulate_csv_column_name(size_t i);

/* Fills values (out->n) with column i of out in the file's unit (mm,
 * mm^2, ml/s, cm H2O; glottal_area_mm2 is max(0, a_min)): the numbers
 * gls_simulate_csv_write prints. Returns GLS_OK, or GLS_EINVAL for a bad
 * i or NULL arguments. */
gls_status gls_simulate_csv_column_values(const gls_simulate_output *out,
                                          size_t i, double *values);

/* Writes the recording out to path through gls_traj_write_columns
 * (atomically; it checks that the file reads back): side_mm[0] and
 * side_mm[1] (out->n each, mm) as left_mm and right_mm (the camera's view
 * of info->observable, gls_camera_apply), the columns above, and as
 * metadata the rate and the integrator's work (stats), info's settings
 * and the tissue p. Returns GLS_OK, GLS_EINVAL (NULL arguments, or what
 * gls_traj_write_columns refuses), GLS_ENOMEM or GLS_EIO, with diag set.
 * The file joins batch (glissando/output.h; NULL: renamed at once). */
gls_status gls_simulate_csv_write(const char *path,
                                  const gls_simulate_output *out,
                                  const double *const side_mm[2],
                                  const gls_simulate_stats *stats,
                                  const gls_model_params *p,
                                  const gls_simulate_csv_info *info,
                                  gls_output_batch *batch, gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
