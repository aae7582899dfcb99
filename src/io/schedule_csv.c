/* Schedule files (see glissando/schedule_csv.h). */
#include "glissando/schedule_csv.h"

#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/model.h"
#include "glissando/table.h"

gls_status gls_schedule_csv_read(const char *path, gls_schedule **out,
                                 gls_diag *diag)
{
    const char *const names[] = {
        gls_column_name(GLS_COLUMN_TIME_S), gls_column_name(GLS_COLUMN_Q),
        gls_column_name(GLS_COLUMN_PS_CMH2O), gls_column_name(GLS_COLUMN_Q_ASYM)};
    static const int required[] = {1, 1, 1, 0};
    gls_table *t = NULL;
    *out = NULL;
    gls_status st = gls_table_read(path, names, required, 4, &t, diag);
    if (st != GLS_OK)
        return st;
    const size_t n = t->rows;
    double *cols = malloc(4 * n * sizeof *cols);
    if (!cols) {
        gls_table_free(t);
        return GLS_ENOMEM;
    }
    double *ts = cols, *q = cols + n, *ps = cols + 2 * n, *qa = cols + 3 * n;
    for (size_t i = 0; i < n; i++) {
        ts[i] = t->data[i * 4 + 0];
        q[i] = t->data[i * 4 + 1];
        ps[i] = t->data[i * 4 + 2] * GLS_PA_PER_CMH2O;
        qa[i] = t->present[3] ? t->data[i * 4 + 3] : 1.0;
    }
    gls_diag local;
    gls_diag_clear(&local);
    st = gls_schedule_alloc_knots(out, n, ts, q, ps, qa, &local);
    if (st != GLS_OK && diag) {
        const size_t knot = local.line;
        const size_t line = knot >= 1 && knot <= n ? t->line[knot - 1] : 0;
        gls_diag_at(diag, path, line, 0, NULL);
        /* Ps was converted to Pa for the check; say it in the file's unit. */
        if (strncmp(local.message, "Ps = ", 5) == 0)
            gls_diag_set(diag, "ps_cmH2O = %g must be finite and >= 0",
                         ps[knot - 1] / GLS_PA_PER_CMH2O);
        else
            gls_diag_set(diag, "%s", local.message);
    }
    free(cols);
    gls_table_free(t);
    return st;
}
