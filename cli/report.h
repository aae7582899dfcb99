/* The report of one recording: a multi-page A4 PDF from the files of its
 * folder (pipeline.h), with two figures of its own drawn first. */
#ifndef GLISSANDO_REPORT_H
#define GLISSANDO_REPORT_H

#include <cjson/cJSON.h>

#include "pipeline.h"

/* Writes pdf (and figures/area.*, figures/tension.*) from the files in the
 * current folder (gls_pipeline_report_write), its error printed: the trajectory at traj, params.csv, fit.csv,
 * invert.json, measures.csv, measures.json, figures/, and for a video
 * kymogram.png and pvg.png; abs is the input's absolute path (its time
 * of change is the PDF's date: the report carries no time of its own,
 * so that it depends on the recording only); warnings are the run's warnings and notes
 * (pipeline_run_warnings; NULL: none). Returns a CLI exit code, an error line printed on failure. */
int report_write(const pipeline_input *in, const char *abs, const char *traj,
                 const gls_warning_list *warnings, const char *pdf);

/* Returns the JSON file at path parsed (free with cJSON_Delete), or
 * NULL if it cannot be read or parsed. */
cJSON *report_read_json(const char *path);

#endif
