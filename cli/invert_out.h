/* Writing what an inversion found: the parameter table, the fit, the
 * summary JSON, figures and sound, through the library's writers
 * (gls_pipeline_invert_write_*), their errors printed with the options
 * that name them. Shared by invert and verify. */
#ifndef GLISSANDO_INVERT_OUT_H
#define GLISSANDO_INVERT_OUT_H

#include "glissando/invert.h"
#include "glissando/pipeline.h"
#include "glissando/params.h"
#include "glissando/traj.h"
#include "glissando/warning.h"

/* What to write, and what the outputs say of the recording: the
 * library's (glissando/pipeline.h). */
typedef gls_pipeline_invert_outputs invert_outputs;

/* Sets *m to the inversion method named name (as --method gives it).
 * Returns a CLI exit code; for an unknown name the error line lists the
 * library's methods. */
int invert_parse_method(const char *name, const gls_invert_method_type **m);

/* Extra fields for the summary (verify's truth comparison); may be NULL. */
typedef gls_params_extra invert_extra;

/* Writes every output o names from r; all files are written to temporary
 * names first and renamed only when all succeeded. Returns a CLI exit code
 * (an error line is printed on failure). */
int invert_write_outputs(const invert_outputs *o, const gls_invert_result *r,
                         const invert_extra *extra);

/* Checks, before any work, that the figures o asks for can be made (and makes
 * the folder, recorded for o->batch). Returns a CLI exit code, with the error
 * printed. */
int invert_check_extras(const invert_outputs *o);

/* Writes the figures and the voice o asks for. Returns a CLI exit code. */
int invert_write_extras(const invert_outputs *o, const gls_invert_result *r);

#endif
