/* Writing what an inversion found: the parameter table, the fit, the
 * summary JSON, figures and sound. Shared by invert and verify. */
#ifndef GLISSANDO_INVERT_OUT_H
#define GLISSANDO_INVERT_OUT_H

#include "glissando/invert.h"
#include "glissando/params.h"
#include "glissando/traj.h"
#include "glissando/warning.h"

typedef struct {
    const char *params;   /* PARAMS.csv, or NULL */
    const char *fit;      /* FIT.csv, or NULL */
    const char *summary;  /* SUM.json, or NULL */
    const char *plot_dir; /* figures, or NULL */
    const char *wav;      /* the fitted model's voice, or NULL */
    const char *source;   /* input file, for metadata */
    const char *side;     /* left, right, mean */
    const char *method;   /* fast, paper */
    /* The recording read, whose assumptions (calibration, frame rate, side
     * convention and their sources) every output repeats; NULL: none. */
    const gls_traj *recording;
    /* The summary's "warnings": the list's from warnings_from on (NULL:
     * no such array, as verify writes). */
    const gls_warning_list *warnings;
    size_t warnings_from;
} invert_outputs;

/* The value of carried key in o's recording, or "unknown" with why. */
const char *invert_carried(const invert_outputs *o, const char *key);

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

/* Checks, before any work, that the figures o asks for can be made (and
 * makes the folder). Returns a CLI exit code, with the error printed. */
int invert_check_extras(const invert_outputs *o);

/* Writes the figures and the voice o asks for. Returns a CLI exit code. */
int invert_write_extras(const invert_outputs *o, const gls_invert_result *r);

#endif
