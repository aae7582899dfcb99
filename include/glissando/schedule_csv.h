/* glissando — schedule files: Q(t), Ps(t) knots as a CSV table. */
#ifndef GLISSANDO_SCHEDULE_CSV_H
#define GLISSANDO_SCHEDULE_CSV_H

#include "glissando/schedule.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads a schedule CSV (SPEC §4: time_s,Q,ps_cmH2O[,q_asym]) into *out.
 * Returns as gls_table_read (table.h), or GLS_ERANGE for bad values (diag
 * names the line and column). Free with gls_schedule_free. */
gls_status gls_schedule_csv_read(const char *path, gls_schedule **out,
                                 gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
