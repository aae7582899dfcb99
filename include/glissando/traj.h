/* glissando — vocal-fold edge trajectories (SPEC §4).
 *
 * A trajectory is the distance of the left and/or right fold edge from the
 * glottal midline (m inside the library; mm in files), sampled uniformly
 * at fs_hz. */
#ifndef GLISSANDO_TRAJ_H
#define GLISSANDO_TRAJ_H

#include <stddef.h>

#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    size_t n;           /* samples */
    double fs_hz;       /* sampling rate (from time_s, or fs_hz metadata) */
    double *t_s;        /* n times (s) */
    double *side_m[2];  /* n distances (m) per side (GLS_SIDE_LEFT/RIGHT);
                           NULL where the file has no such column */
    size_t nmeta;       /* '# key=value' metadata, in file order */
    char **meta_key;
    char **meta_value;
} gls_traj;

#ifdef __cplusplus
}
#endif

#endif
