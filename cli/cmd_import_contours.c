/* glissando import-contours: segmented glottal contours to a trajectory. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/contours.h"
#include "glissando/output.h"
#include "glissando/traj.h"

/* Pixel size assumed when none is given: the clips carry no calibration
 * (see the data README); 0.1 mm is a plausible figure for a 256-px frame of
 * the larynx, and the assumption is written into the output. */
#define DEFAULT_MM_PER_PX 0.1

static const char import_contours_usage[] =
    "usage: glissando import-contours CONTOURS.txt [--fps HZ] [--mm-per-px X]\n"
    "                                 -o TRAJ.csv\n";

static const char import_contours_description[] =
    "Turns glottal contours segmented from a high-speed video into vocal-fold\n"
    "edge trajectories (the GIE_segdata text format: '#' comment lines, then\n"
    "per frame a left and a right line of 256 edge columns, one per image\n"
    "row, 0 where the glottis is not open on that row).\n"
    "\n"
    "As the seed paper defines a trajectory: the distance of each fold's edge\n"
    "from the glottal midline, perpendicular to it, averaged over the medial\n"
    "third of the glottal length; closed rows count as 0. The midline is a\n"
    "straight line (robust fit, so a tilted glottis is followed) through the\n"
    "per-row centres over the whole clip; the glottal length is the span of\n"
    "rows open in at least 5 % of the frames of the most often open row.\n"
    "left_mm is the fold at the image's left (smaller x); whether that is the\n"
    "patient's left depends on the endoscope's view.\n";

/* The frame rate the GIE_segdata naming implies for path, or 0 if path is
 * not named that way. */
static double fps_from_name(const char *path)
{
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

int cmd_import_contours(int argc, char **argv)
{
    const char *input = NULL, *output = NULL;
    double fps = 0.0, mm_per_px = DEFAULT_MM_PER_PX;
    int have_fps = 0, have_mm = 0;
    const cli_option options[] = {
        {CLI_OPTION("--fps", CLI_OPT_DOUBLE, &fps, "HZ",
         "video frame rate. If omitted and the file name ends in "
         "_segdata.txt, it is assumed from the GIE_segdata convention: 8000 "
         "for names with _pre, _lombard or _adapt, else 10000 (a note on "
         "stderr and fps_source in the metadata say so); otherwise required"),
         .seen = &have_fps},
        {CLI_OPTION("--mm-per-px", CLI_OPT_DOUBLE, &mm_per_px, "X",
         "pixel size in mm (default 0.1, an assumption: the files carry no "
         "calibration; mm_per_px_source in the metadata says which)"),
         .seen = &have_mm},
        {CLI_OPTION("--output", CLI_OPT_STRING, &output, "F", "trajectory CSV to write"),
         .alias = "-o"},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {
        "import-contours", import_contours_usage, import_contours_description,
        options, NULL, 1, "input file"};
    const int parsed = cli_parse(&spec, argc, argv, &input, NULL);
    if (parsed != CLI_CONTINUE)
        return parsed;
    if (!input) {
        cli_error("import-contours: no input; give CONTOURS.txt");
        return CLI_USAGE;
    }
    if (!output) {
        cli_error("import-contours: no output file; give -o TRAJ.csv");
        return CLI_USAGE;
    }
    if (have_fps && !(fps > 0.0 && fps <= 1e7)) {
        cli_error("--fps %g must be > 0 and at most 1e7 Hz", fps);
        return CLI_USAGE;
    }
    if (!(mm_per_px > 0.0 && mm_per_px <= 1e3)) {
        cli_error("--mm-per-px %g must be > 0 and at most 1000 mm", mm_per_px);
        return CLI_USAGE;
    }
    if (!have_fps) {
        fps = fps_from_name(input);
        if (fps == 0.0) {
            cli_error("import-contours: give --fps HZ: contour files do not "
                      "record the frame rate");
            return CLI_USAGE;
        }
    }
    const cli_path paths[] = {CLI_IN("CONTOURS.txt", input),
                              CLI_OUT("-o", output)};
    if (cli_check_paths("import-contours", paths, 2) != CLI_CONTINUE)
        return CLI_USAGE;

    gls_diag diag;
    gls_diag_clear(&diag);
    gls_contours *c = NULL;
    gls_status st = gls_contours_read(input, &c, &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    gls_traj *t = NULL;
    gls_contour_geometry g;
    gls_diag_clear(&diag);
    st = gls_contours_to_traj(c, fps, mm_per_px, &t, &g, &diag);
    if (st != GLS_OK) {
        snprintf(diag.file, sizeof diag.file, "%s", input);
        cli_diag_error(st, &diag, NULL);
        gls_contours_free(c);
        return CLI_DATA;
    }
    char buf[600];
    st = gls_traj_meta_set(t, "source", cli_meta_text(input, buf, sizeof buf));
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "fps_source",
                               have_fps ? "given"
                                        : "assumed_from_file_name_GIE_segdata"
                                          "_convention");
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "mm_per_px_source",
                               have_mm ? "given" : "assumed_default");
    char seg[640];
    snprintf(seg, sizeof seg, "external:%s", buf); /* the contours' file */
    if (st == GLS_OK)
        st = gls_traj_meta_set(t, "segmentation", seg);
    if (st != GLS_OK) {
        cli_error("import-contours: %s", gls_strerror(st));
        gls_traj_free(t);
        gls_contours_free(c);
        return CLI_DATA;
    }
    char source_comment[sizeof buf + 32];
    snprintf(source_comment, sizeof source_comment, "source comment: %s",
             cli_meta_text(c->comment, buf, sizeof buf));
    const char *comments[] = {
        "glissando import-contours: per frame, each fold edge's distance from "
        "the glottal midline (perpendicular to it), averaged over the medial "
        "third of the glottal length; rows with the glottis closed count as 0",
        "midline x_px = midline_a_px + midline_b_px_per_row * row; rows are "
        "0-based image rows; left_mm is the fold at smaller image x",
        source_comment,
    };
    st = gls_traj_write(output, t, comments,
                        sizeof comments / sizeof comments[0], &diag);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
    } else {
        if (!have_fps)
            cli_warn(GLS_WARNING_FPS_ASSUMED, "--fps", fps);
        if (!have_mm)
            cli_warn(GLS_WARNING_CALIBRATION_ASSUMED, "--mm-per-px", mm_per_px);
    }
    gls_traj_free(t);
    gls_contours_free(c);
    return st == GLS_OK ? CLI_OK : CLI_DATA;
}
