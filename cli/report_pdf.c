/* The report of one recording (see report.h): the library's, its error
 * printed. */
#include "report.h"

#include <stdlib.h>

#include "cli.h"

cJSON *report_read_json(const char *path)
{
    char *text = cli_read_text(path);
    if (!text)
        return NULL;
    cJSON *j = cJSON_Parse(text);
    free(text);
    return j;
}

int report_write(const pipeline_input *in, const char *abs, const char *traj,
                 const gls_warning_list *warnings, const char *pdf)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st = gls_pipeline_report_write(NULL, in, abs, traj, warnings, pdf, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "report");
        return CLI_DATA;
    }
    return CLI_OK;
}
