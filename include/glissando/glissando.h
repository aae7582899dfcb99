/* glissando — the whole public API in one include.
 *
 * The headers follow the pipeline: the two-mass model and its numerics
 * (model, schedule, rk4, simulate, camera, similarity), trajectories and
 * files (traj, io, audio, wav, contours), extraction from high-speed video
 * (video, glottis, glottis_draw, synthvideo), signal analysis (signal),
 * inversion (invert) and figures (plot). Each can also be included on its
 * own; docs/architecture.md maps them to the folders of src/. */
#ifndef GLISSANDO_GLISSANDO_H
#define GLISSANDO_GLISSANDO_H

#include "glissando/status.h"
#include "glissando/warning.h"

#include "glissando/model.h"
#include "glissando/schedule.h"
#include "glissando/rk4.h"
#include "glissando/simulate.h"
#include "glissando/camera.h"
#include "glissando/similarity.h"

#include "glissando/columns.h"
#include "glissando/traj.h"
#include "glissando/output.h"
#include "glissando/params.h"
#include "glissando/schedule_csv.h"
#include "glissando/simulate_csv.h"
#include "glissando/table.h"
#include "glissando/audio.h"
#include "glissando/wav.h"
#include "glissando/contours.h"

#include "glissando/video.h"
#include "glissando/glottis.h"
#include "glissando/glottis_draw.h"
#include "glissando/glottis_traj.h"
#include "glissando/synthvideo.h"

#include "glissando/signal.h"
#include "glissando/measures.h"
#include "glissando/pvg.h"
#include "glissando/invert.h"
#include "glissando/invert_traj.h"
#include "glissando/plot.h"
#include "glissando/plot_record.h"
#include "glissando/doc.h"
#include "glissando/pipeline.h"

#endif
