/* The import-contours stage: segmented glottal contours (GIE_segdata) to
 * a trajectory file (see glissando/pipeline.h). What `glissando
 * import-contours` and the report's pipeline run. */
#include "glissando/pipeline.h"

#include "pipeline/pipeline_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "glissando/contours.h"

/* Pixel size assumed when none is given: the clips carry no calibration
 * (see the data README); 0.1 mm is a plausible figure for a 256-px frame of
 * the larynx, and the assumption is written into the output. */
#define DEFAULT_MM_PER_PX 0.1

gls_pipeline_contours_options gls_pipeline_contours_default_options(void)
{
    gls_pipeline_contours_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    return o;
}

double gls_pipeline_contours_fps_from_name(const char *path)
{
    if (!path)
        return 0.0;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *suffix = "_segdata.txt";
    const size_t n = strlen(base), ns = strlen(suffix);
    if (n <= ns || strcmp(base + n - ns, suffix) != 0)
        return 0.0;
    if (strstr(base, "_pre") || strstr(base, "_lombard") ||
        strstr(base, "_adapt"))
        return 8000.0;
    return 10000.0;
}

/* The trajectory's metadata: where it came from and what was assumed. */
static gls_status set_meta(gls_traj *t, const char *input, int have_fps, int have_mm,
                           char *buf, size_t cap)
{
    gls_status st = gls_traj_meta_set(t, "source", gls_traj_meta_text(input, buf, cap));
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "fps_source",
                               have_fps ? "given"
                                        : "assumed_from_file_name_GIE_segdata"
                                          "_convention");
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "mm_per_px_source", have_mm ? "given" : "assumed_default");
    char seg[640];
    snprintf(seg, sizeof seg, "external:%s", buf); /* the contours' file */
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "segmentation", seg);
    return st;
}

gls_status gls_pipeline_import_contours(const char *input,
                                        const gls_pipeline_contours_options *o,
                                        const char *output, gls_warning_list *warnings,
                                        gls_diag *diag)
{
    if (!input || !o || !output)
        return GLS_EINVAL;
    const gls_status own = gls__pipeline_options_own(o->struct_size, sizeof *o, "contour options",
                                                     "gls_pipeline_contours_default_options", diag);
    if (own != GLS_OK)
        return own;
    const int have_fps = o->fps_hz > 0.0, have_mm = o->mm_per_px > 0.0;
    const double fps = have_fps ? o->fps_hz : gls_pipeline_contours_fps_from_name(input);
    const double mm_per_px = have_mm ? o->mm_per_px : DEFAULT_MM_PER_PX;
    if (!(fps > 0.0 && fps <= 1e7) || !(mm_per_px <= 1e3) || !isfinite(o->fps_hz) ||
        !isfinite(o->mm_per_px)) {
        gls_diag_at(diag, input, 0, 0, NULL);
        if (fps > 0.0)
            gls_diag_set(diag, "a frame rate of %g Hz or a pixel size of %g mm out of "
                         "range (at most 1e7 Hz, 1000 mm)", fps, mm_per_px);
        else
            gls_diag_set(diag, "contour files do not record the frame rate, and the "
                         "file name states none (NAME_segdata.txt: 10000 Hz, or 8000 "
                         "with _pre, _lombard or _adapt)");
        return GLS_ERANGE;
    }
    gls_contours *c = NULL;
    gls_status st = gls_contours_read(input, &c, diag);
    if (st != GLS_OK)
        return st;
    gls_traj *t = NULL;
    gls_contour_geometry g;
    gls_diag_clear(diag);
    st = gls_contours_to_traj(c, fps, mm_per_px, &t, &g, diag);
    if (st != GLS_OK) {
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", input);
        gls_contours_free(c);
        return st;
    }
    char buf[600];
    st = set_meta(t, input, have_fps, have_mm, buf, sizeof buf);
    if (st != GLS_OK) {
        gls_diag_at(diag, input, 0, 0, NULL);
        gls_diag_set(diag, "%s", gls_strerror(st));
        gls_traj_free(t);
        gls_contours_free(c);
        return st;
    }
    char source_comment[sizeof buf + 32];
    snprintf(source_comment, sizeof source_comment, "source comment: %s",
             gls_traj_meta_text(c->comment, buf, sizeof buf));
    const char *comments[] = {
        "glissando import-contours: per frame, each fold edge's distance from "
        "the glottal midline (perpendicular to it), averaged over the medial "
        "third of the glottal length; rows with the glottis closed count as 0",
        "midline x_px = midline_a_px + midline_b_px_per_row * row; rows are "
        "0-based image rows; left_mm is the fold at smaller image x",
        source_comment,
    };
    st = gls_traj_write(output, t, comments, sizeof comments / sizeof comments[0], o->batch,
                        diag);
    /* What was assumed, once the trajectory holds it. */
    if (st == GLS_OK && !have_fps && warnings)
        st = gls_warning_list_add(warnings, GLS_WARNING_FPS_ASSUMED, NAN, NAN,
                                  o->fps_name ? o->fps_name : "the frame rate", fps);
    if (st == GLS_OK && !have_mm && warnings)
        st = gls_warning_list_add(warnings, GLS_WARNING_CALIBRATION_ASSUMED, NAN, NAN,
                                  o->mm_per_px_name ? o->mm_per_px_name : "the pixel size",
                                  mm_per_px);
    gls_traj_free(t);
    gls_contours_free(c);
    return st;
}
