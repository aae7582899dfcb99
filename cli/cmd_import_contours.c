/* glissando import-contours: segmented glottal contours to a trajectory. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/pipeline.h"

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

static int contours_stage(const char *input, const gls_pipeline_contours_options *o,
                   const char *output)
{
    gls_diag diag;
    gls_diag_clear(&diag);
    const size_t said = gls_warning_list_count(cli_warnings());
    const gls_status st =
        gls_pipeline_import_contours(input, o, output, cli_warnings(), &diag);
    if (st != GLS_OK)
        cli_diag_error(st, &diag, NULL);
    cli_warnings_print(said);
    return st == GLS_OK ? CLI_OK : CLI_DATA;
}

int cmd_import_contours(int argc, char **argv, gls_output_batch *batch)
{
    const char *input = NULL, *output = NULL;
    double fps = 0.0, mm_per_px = 0.1; /* the library's assumption */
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
        if (gls_pipeline_contours_fps_from_name(input) == 0.0) {
            cli_error("import-contours: give --fps HZ: contour files do not "
                      "record the frame rate");
            return CLI_USAGE;
        }
    }
    const cli_path paths[] = {CLI_IN("CONTOURS.txt", input),
                              CLI_OUT("-o", output)};
    if (cli_check_paths("import-contours", paths, 2) != CLI_CONTINUE)
        return CLI_USAGE;

    gls_pipeline_contours_options o = gls_pipeline_contours_default_options();
    o.fps_hz = have_fps ? fps : 0.0;
    o.mm_per_px = have_mm ? mm_per_px : 0.0;
    o.fps_name = "--fps";
    o.mm_per_px_name = "--mm-per-px";
    o.batch = batch;
    return contours_stage(input, &o, output);
}
