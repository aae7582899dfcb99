/* Outputs of an inversion (see invert_out.h). */
#include "invert_out.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "glissando/plot.h"

int invert_write_outputs(const invert_outputs *o, const gls_invert_result *r,
                         const invert_extra *extra)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st = gls_pipeline_invert_write_tables(r, o, extra, &diag);
    if (st == GLS_OK)
        return CLI_OK;
    if (diag.file[0]) /* an output's */
        cli_diag_error(GLS_EIO, &diag, NULL);
    else
        cli_error("invert: %s", diag.message);
    return CLI_DATA;
}

int invert_write_extras(const invert_outputs *o, const gls_invert_result *r)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st = GLS_OK;
    if (o->plot_dir && (st = gls_pipeline_invert_write_figures(r, o, &diag)) != GLS_OK) {
        cli_diag_error(st, &diag, "--plot");
        return CLI_DATA;
    }
    if (o->wav && (st = gls_pipeline_invert_write_voice(r, o, &diag)) != GLS_OK) {
        cli_diag_error(st, &diag, "--wav");
        return CLI_DATA;
    }
    return CLI_OK;
}

int invert_check_extras(const invert_outputs *o)
{
    if (!o->plot_dir)
        return CLI_OK;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (!gls_plot_available()) {
        cli_error("--plot: figures need cairo, and this glissando was built "
                  "without it: install libcairo2-dev (bash "
                  "scripts/install-deps.sh) and rebuild");
        return CLI_USAGE;
    }
    const gls_status st = gls_plot_prepare_dir(o->plot_dir, o->batch, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--plot");
        return CLI_DATA;
    }
    return CLI_OK;
}

int invert_parse_method(const char *name, const gls_invert_method_type **m)
{
    if (gls_invert_method_parse(name, m) == GLS_OK)
        return CLI_OK;
    char names[256] = "";
    const gls_invert_method_type *t;
    for (size_t i = 0; (t = gls_invert_method_at(i)) != NULL; i++) {
        const size_t len = strlen(names);
        snprintf(names + len, sizeof names - len, "%s%s",
                 i == 0 ? "" : gls_invert_method_at(i + 1) ? ", " : " or ",
                 gls_invert_method_name(t));
    }
    cli_error("--method '%s': use %s", name, names);
    return CLI_USAGE;
}
