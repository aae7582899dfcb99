/* glissando — figures: the seed paper's Figs. 1 and 3-6 as PNG, SVG and
 * PDF, drawn with cairo.
 *
 * Two levels. A gls_figure is one or more panels stacked vertically, each
 * with an x axis, a y axis and optionally a second y axis on the right,
 * line and marker series, horizontal reference lines, shaded x spans, a
 * panel title and a legend; it is drawn by one routine onto a PNG, SVG or
 * PDF surface, so the three files show the same thing. Values given to
 * the figure level are in the units the axes show. The gls_plot_* builders
 * above it take plain arrays in SI units (s, m, m^3/s, Hz, kg, N/m, Pa) and
 * show them in the units voice scientists read: ms, mm, ml/s, Hz, g, N/m
 * and cm H2O.
 *
 * Geometry (every figure; PNG and SVG in px, PDF in the same numbers of
 * points): GLS_PLOT_WIDTH_PX x GLS_PLOT_HEIGHT_PX, white background, text
 * in DejaVu Sans at 15-20 px. A panel's data frame spans the columns
 * [GLS_PLOT_FRAME_LEFT_PX, width - right) where right is
 * GLS_PLOT_FRAME_RIGHT_PX, or GLS_PLOT_FRAME_RIGHT_Y2_PX when any panel of
 * the figure has a second y axis (panels of one figure share their x
 * geometry). Unless set with gls_figure_xrange, the x axis spans exactly
 * the smallest to the largest x of the panel's series (of all panels'
 * series with gls_figure_share_x, as the builders' stacked time panels
 * have), so a value x lands at pixel column
 * floor(left + (x - xmin) / (xmax - xmin) * frame_width).
 * y axes get 3 % of air around the data and end on a tick where that
 * adds less than 8 % to the range and does not cross zero.
 * gls_figure_map returns the exact mapping; docs/figures.md lists the
 * figures and their files.
 *
 * A PDF's creation date is SOURCE_DATE_EPOCH when the environment sets
 * it (the reproducible-builds convention; glissando run sets it to the
 * recording's time of change), else the time of writing.
 *
 * Built without cairo (GLS_HAVE_CAIRO undefined) every function that draws
 * or writes returns GLS_EUNSUPPORTED and gls_plot_available returns 0;
 * building figures in memory still works. The library never prints. */
#ifndef GLISSANDO_PLOT_H
#define GLISSANDO_PLOT_H

#include <stddef.h>

#include "glissando/output.h"
#include "glissando/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Size of every figure (px at 100 % zoom; points in SVG and PDF). */
#define GLS_PLOT_WIDTH_PX 1200
#define GLS_PLOT_HEIGHT_PX 800
/* Horizontal geometry of the data frames (see above). */
#define GLS_PLOT_FRAME_LEFT_PX 100
#define GLS_PLOT_FRAME_RIGHT_PX 40
#define GLS_PLOT_FRAME_RIGHT_Y2_PX 100

/* Most panels a figure may hold. */
#define GLS_PLOT_MAX_PANELS 4

/* Output formats, as bit flags for gls_figure_save. */
typedef enum {
    GLS_PLOT_PNG = 1u,
    GLS_PLOT_SVG = 2u,
    GLS_PLOT_PDF = 4u
} gls_plot_format;
#define GLS_PLOT_ALL_FORMATS (GLS_PLOT_PNG | GLS_PLOT_SVG | GLS_PLOT_PDF)

/* Returns 1 if this build can draw (it has cairo), else 0. */
int gls_plot_available(void);

/* Makes sure figures can be written into dir: this build can draw, and
 * dir is a folder (created, one level deep, if missing). Call it before
 * long work, so that a bad --plot fails at once. Returns GLS_OK,
 * GLS_EUNSUPPORTED without cairo (diag says how to get it), or GLS_EIO
 * (diag says why). A folder it makes is recorded for batch
 * (gls_output_folder_made: removed again, where left empty, when the
 * batch fails; NULL: kept). */
gls_status gls_plot_prepare_dir(const char *dir, gls_output_batch *batch,
                                gls_diag *diag);

/* Returns the file name extension of format f without a dot ("png"), or
 * NULL if f is not exactly one format. */
const char *gls_plot_format_ext(gls_plot_format f);

/* Parses a comma-separated list such as "png,svg" (or "all") into format
 * flags in *formats. Returns GLS_OK or GLS_EINVAL. */
gls_status gls_plot_parse_formats(const char *text, unsigned *formats);

/* ---- The figure level ---------------------------------------------- */

typedef struct gls_figure gls_figure;

typedef enum {
    GLS_DASH_SOLID = 0,
    GLS_DASH_DASHED = 1,
    GLS_DASH_DOTTED = 2,
    GLS_DASH_NONE = 3     /* markers only */
} gls_dash;

typedef enum {
    GLS_MARK_NONE = 0,
    GLS_MARK_PLUS = 1,
    GLS_MARK_CROSS = 2,
    GLS_MARK_CIRCLE = 3,
    GLS_MARK_DOT = 4      /* filled circle */
} gls_mark;

/* How a series, line or span is drawn. */
typedef struct {
    unsigned rgb;         /* colour 0xRRGGBB */
    double alpha;         /* opacity in [0, 1] */
    double width_px;      /* line width */
    gls_dash dash;
    gls_mark mark;
    double mark_px;       /* marker size (diameter) */
    size_t mark_every;    /* marker on every k-th point (0 or 1: all) */
    int y2;               /* non-zero: against the panel's second y axis */
} gls_style;

/* Returns a solid, opaque line of 2 px in colour rgb without markers. */
gls_style gls_style_line(unsigned rgb);

/* Allocates an empty figure of panels (1 to GLS_PLOT_MAX_PANELS) panels in
 * *out, with a title (copied; NULL for none) and a file base name such as
 * "f0" used by gls_figure_save (copied; NULL: "figure"). Returns GLS_OK,
 * GLS_EINVAL or GLS_ENOMEM. Free with gls_figure_free. */
gls_status gls_figure_alloc(gls_figure **out, size_t panels, const char *title,
                            const char *name);

/* Frees f; NULL is allowed. */
void gls_figure_free(gls_figure *f);

/* Sets f's caption (copied; NULL: none): one line of small text under the
 * panels, and the PDF's subject, for what the data rest on (the
 * recording's calibration, say). Returns GLS_OK, GLS_EINVAL or
 * GLS_ENOMEM. */
gls_status gls_figure_caption(gls_figure *f, const char *caption);

/* Makes the panels of f that have no fixed x range share one x range, the
 * union of their data (on non-zero) or not (0, the default). Returns
 * GLS_OK or GLS_EINVAL. */
gls_status gls_figure_share_x(gls_figure *f, int on);

/* Returns the base name of f's files (owned by f). */
const char *gls_figure_name(const gls_figure *f);

/* Sets panel's title (drawn above its frame, left), the x axis label and
 * the y axis labels, each with its unit, e.g. "time (ms)"; y2label non-NULL
 * gives the panel a second y axis on the right. Strings are copied; NULL
 * leaves a label empty. Returns GLS_OK, GLS_EINVAL (no such panel) or
 * GLS_ENOMEM. */
gls_status gls_figure_panel(gls_figure *f, size_t panel, const char *title,
                            const char *xlabel, const char *ylabel,
                            const char *y2label);

/* Colours the y (y2 = 0) or second y axis (y2 != 0) label and ticks of
 * panel, to tie an axis to its series. Returns GLS_OK or GLS_EINVAL. */
gls_status gls_figure_axis_color(gls_figure *f, size_t panel, int y2,
                                 unsigned rgb);

/* Fixes the x range of panel to [lo, hi] (lo < hi, finite). Returns GLS_OK
 * or GLS_EINVAL. */
gls_status gls_figure_xrange(gls_figure *f, size_t panel, double lo,
                             double hi);

/* Fixes the y (y2 = 0) or second y range of panel to [lo, hi] exactly.
 * Returns GLS_OK or GLS_EINVAL. */
gls_status gls_figure_yrange(gls_figure *f, size_t panel, int y2, double lo,
                             double hi);

/* Adds a series of n points (x[i], y[i]) to panel, copied. Non-finite
 * values break the line (gaps), and their points are left out. label (NULL
 * or "": not in the legend; nor is a series that draws nothing: without
 * a finite point, or a line without markers and without two finite points
 * in a row) is copied. Returns GLS_OK, GLS_EINVAL (no such
 * panel, NULL arrays, n = 0, style->y2 on a panel without a second axis)
 * or GLS_ENOMEM. */
gls_status gls_figure_add_series(gls_figure *f, size_t panel,
                                 const char *label, const double *x,
                                 const double *y, size_t n,
                                 const gls_style *style);

/* As gls_figure_add_series, with the points (x[i] xscale, y[i] yscale):
 * SI arrays shown in display units without a copy of their own. */
gls_status gls_figure_add_series_scaled(gls_figure *f, size_t panel,
                                        const char *label, const double *x,
                                        const double *y, size_t n,
                                        double xscale, double yscale,
                                        const gls_style *style);

/* Adds a horizontal reference line at y across panel, counted in the y
 * range but not the x range. Returns as gls_figure_add_series. */
gls_status gls_figure_add_hline(gls_figure *f, size_t panel,
                                const char *label, double y,
                                const gls_style *style);

/* Shades the x interval [x0, x1] of panel over its full height in colour
 * rgb at opacity alpha (behind the data), with an optional legend label.
 * Returns GLS_OK, GLS_EINVAL or GLS_ENOMEM. */
gls_status gls_figure_add_xspan(gls_figure *f, size_t panel,
                                const char *label, double x0, double x1,
                                unsigned rgb, double alpha);

/* Writes f to path in format fmt, whole or not at all (temporary file, then
 * rename; for an output of batch, the rename when the batch ends; batch NULL:
 * at once, glissando/output.h). Returns GLS_OK, GLS_EUNSUPPORTED without
 * cairo (or without its SVG/PDF backend), GLS_ENODATA if a panel has no data,
 * GLS_EIO with diag naming the file, or GLS_ENOMEM. */
gls_status gls_figure_write(const gls_figure *f, const char *path,
                            gls_plot_format fmt, gls_output_batch *batch,
                            gls_diag *diag);

/* Writes f as DIR/NAME.png, .svg and .pdf, for the formats flagged (NAME
 * from gls_figure_name), as outputs of batch (NULL: none). dir must exist.
 * Returns as gls_figure_write, after the first failure. */
gls_status gls_figure_save(const gls_figure *f, const char *dir,
                           unsigned formats, gls_output_batch *batch,
                           gls_diag *diag);

/* Maps data point (x, y) of panel (against its second y axis if y2) to
 * image coordinates (px from the left, py from the top of the PNG), as the
 * figure would be drawn now. Returns GLS_OK, GLS_EINVAL or GLS_ENODATA (the
 * panel has nothing to set its ranges). Works without cairo. */
gls_status gls_figure_map(const gls_figure *f, size_t panel, int y2, double x,
                          double y, double *px, double *py);

/* The data frame of panel in image coordinates and its axis ranges, as
 * drawn. Any pointer may be NULL. Returns as gls_figure_map. */
gls_status gls_figure_frame(const gls_figure *f, size_t panel, double *left,
                            double *top, double *width, double *height,
                            double xr[2], double yr[2], double y2r[2]);

/* ---- Figures of the seed paper, from SI arrays ---------------------- */

/* Base names of the files (gls_figure_name of each builder's figure). */
#define GLS_PLOT_NAME_TRAJECTORIES "trajectories"
#define GLS_PLOT_NAME_F0 "f0"
#define GLS_PLOT_NAME_MASS_TENSION "mass_tension"
#define GLS_PLOT_NAME_PRESSURE "pressure"
#define GLS_PLOT_NAME_FIT "fit"
#define GLS_PLOT_NAME_VERIFY "verify_truth_vs_estimate"
#define GLS_PLOT_NAME_SIMULATION "simulation"

/* Default zoom of the fit figure (s): the 38 ms of seed Fig. 6. */
#define GLS_PLOT_ZOOM_S 0.038

/* One curve over time: n points (t_s[i], v[i]) in SI; v NULL: absent. */
typedef struct {
    size_t n;
    const double *t_s;
    const double *v;
} gls_plot_curve;

/* Seed Figs. 1 and 4: edge trajectories (m) of the left and right fold
 * with their envelopes (m), and optionally the f0 of each side (Hz) in a
 * second panel. Any side may be absent (v = NULL); at least one trajectory
 * is needed. */
typedef struct {
    gls_plot_curve edge[2];   /* GLS_SIDE_LEFT, GLS_SIDE_RIGHT */
    gls_plot_curve env[2];    /* envelopes, any time grid */
    gls_plot_curve f0[2];     /* per-side f0: adds panel b) */
    const char *title;        /* NULL: a default */
    /* The unit of edge and env: 0 (the default) for metres, shown in mm;
     * non-zero for full scale (an audio signal such as an EGG, shown as
     * it is). */
    int full_scale;
} gls_plot_traj_data;

/* Per-frame results of an inversion (SPEC §4's parameter CSV, in SI).
 * Fields not needed by a figure, or unknown, may be NULL. */
typedef struct {
    size_t n;                 /* frames */
    const double *t_s;        /* frame times */
    const double *f0_exp_hz;  /* f0 of the recording */
    const double *f0_model_hz;/* f0 of the fitted model */
    const double *f0_side_hz[2]; /* f0 of each side of the recording (an
                                 analysis' frames), drawn as "left f0" and
                                 "right f0" */
    const double *q;          /* tension factor Q (used for m and k if
                                 m1_kg or k1_n_per_m is NULL) */
    const double *m1_kg;      /* lower mass m1(t) */
    const double *k1_n_per_m; /* lower stiffness k1(t) */
    const double *ps_pa;      /* subglottal pressure Ps(t) */
    const double *ps_mean_pa; /* its sliding mean; NULL: computed with
                                 gls_signal_sliding_mean over the window */
    double ps_mean_window_s;  /* 0: GLS_PS_MEAN_WINDOW_S (invert.h) */
    const char *title;        /* NULL: a default per figure */
    const char *caption;      /* NULL: none (gls_figure_caption) */
    /* Both sides fitted: the right side's tension factor Q_right (m1 and
     * k1 of the right side are drawn beside the left's); NULL: one side. */
    const double *q_right;
    /* The rest opening a0 (m^2) the model ran with, named in the mass and
     * stiffness panel, and where it came from (rest_fitted: 1 fitted, 0
     * given, 2 the model's standard kept as the closed phase matches it);
     * NaN or 0 with rest_known 0: not said. */
    double rest_opening_m2;
    int rest_known, rest_fitted;
    /* The 95 % interval of Ps(t) per frame (NaN where none), drawn dotted
     * about it; NULL: none. */
    const double *ps_lo_pa, *ps_hi_pa;
    /* The upper mass's rest opening a02 (m^2; NaN or 0 with rest_known 0:
     * the panel names a01 alone). */
    double rest_opening_a02_m2;
    /* Ps in two parts (invert.h): ps_rel = Ps / its mean with its 95 %
     * interval (NaN where none; lo, hi NULL: none), and the scale the
     * absolute Ps is on: GLS_PS_SCALE_* (0, AUTO: not said; the pressure
     * figure is then as without these fields) and its 95 % range as
     * factors on ps_pa, ps_scale_range[0] <= 1 <= [1] (0 or NaN: not
     * said). */
    const double *ps_rel, *ps_rel_lo, *ps_rel_hi;
    int ps_scale_source;
    double ps_scale_range[2];
} gls_plot_params_data;

/* Seed Fig. 6: the fitted model trajectory over the experimental one (m),
 * on the same time grid, the whole recording and a zoom. */
typedef struct {
    size_t n;
    const double *t_s;
    const double *exp_m;
    const double *model_m;
    double correlation;       /* shown in the title; NaN: computed here
                                 (Pearson, all samples, no re-alignment) */
    double zoom_start_s;      /* start of the zoom; NaN: centred */
    double zoom_len_s;        /* 0: GLS_PLOT_ZOOM_S (cut to the record) */
    const char *side;         /* "left", "right" or NULL */
    const char *title;        /* NULL: a default */
    /* Both sides fitted: the right recording and its model (m), drawn
     * beside the left's; NULL: one side. */
    const double *exp_right_m;
    const double *model_right_m;
} gls_plot_fit_data;

/* Seed Fig. 3: the predefined truth of a synthetic pitch raise against
 * the inversion's estimate, for f0 (Hz), Q and Ps (Pa). */
typedef struct {
    gls_plot_curve truth_f0, est_f0;
    gls_plot_curve truth_q, est_q;
    gls_plot_curve truth_ps, est_ps;
    const char *title;
} gls_plot_verify_data;

/* A simulation: trajectories (m), glottal flow (m^3/s) and, if given, the
 * schedule Q(t) and Ps(t) (Pa) in a third panel; all on t_s. */
typedef struct {
    size_t n;
    const double *t_s;
    const double *edge_m[2];  /* either may be NULL, not both */
    const double *flow_m3_per_s;
    const double *q;          /* q and ps_pa: both or neither */
    const double *ps_pa;
    const char *title;
} gls_plot_sim_data;

/* Each builder makes its figure in *out (free with gls_figure_free; save
 * with gls_figure_save) from data that it copies. They return GLS_OK,
 * GLS_ENODATA with diag saying which input is missing or empty,
 * GLS_EINVAL for inconsistent input, or GLS_ENOMEM. */

/* trajectories: a) edges with envelopes [b) f0 per side]. Envelopes
 * without edges (an analysis' frames alone) are drawn too. */
gls_status gls_plot_trajectories(const gls_plot_traj_data *d,
                                 gls_figure **out, gls_diag *diag);

/* f0: f0 of the recording against the model's (seed Fig. 5a), and/or the
 * f0 of each side; the f0 axis spans at least 12 % of the mean f0. */
gls_status gls_plot_f0(const gls_plot_params_data *d, gls_figure **out,
                       gls_diag *diag);

/* mass_tension: m1(t) in g (left axis) and k1(t) in N/m (right axis) with
 * the standard values m0, k0 as dashed lines (seed Fig. 5b). */
gls_status gls_plot_mass_tension(const gls_plot_params_data *d,
                                 gls_figure **out, gls_diag *diag);

/* pressure: Ps(t) with its 95 % band (ps_lo_pa..ps_hi_pa) and its
 * sliding mean (seed Fig. 5c), the mean only where the frames span at
 * least two of its windows (shorter clips: the panel title says why it is
 * absent). Where the absolute scale is only a prior (ps_scale_source
 * GLS_PS_SCALE_LENGTH or PRIOR) and ps_rel is given, the curve is ps_rel
 * with its band on a "Ps / mean" axis (spanning at least 0.25), else Ps in
 * cm H2O (spanning at least 2 cm H2O); the axis holds the whole band. With
 * a scale said, the figure's caption begins with it ("absolute Ps not
 * known: on the fold-length prior, x0.47-2.1 ...", or the scale that
 * sets it), followed by d->caption. */
gls_status gls_plot_pressure(const gls_plot_params_data *d, gls_figure **out,
                             gls_diag *diag);

/* fit: a) whole recording, the zoom shaded; b) the zoom (seed Fig. 6).
 * The default zoom is drawn on recordings longer than twice its length,
 * one asked for (zoom_start_s or zoom_len_s given) when it leaves out at
 * least 1 % of the recording; otherwise the figure is the whole recording
 * alone, one panel (a short clip's zoom would repeat it). */
gls_status gls_plot_fit(const gls_plot_fit_data *d, gls_figure **out,
                        gls_diag *diag);

/* verify_truth_vs_estimate: a) f0, b) Q, c) Ps (seed Fig. 3). */
gls_status gls_plot_verify(const gls_plot_verify_data *d, gls_figure **out,
                           gls_diag *diag);

/* simulation: a) trajectories, b) glottal flow [, c) Q and Ps]. */
gls_status gls_plot_simulation(const gls_plot_sim_data *d, gls_figure **out,
                               gls_diag *diag);

/* Builds f0, mass_tension and pressure (those whose inputs d has; NULL in
 * out where not), each with d's caption (the pressure figure puts its
 * scale first), into out[0..2]: the figures gls_plot_save_params saves.
 * Free each with gls_figure_free. Returns GLS_OK if at least one was
 * built, GLS_ENODATA with diag if none could be, or the first failure
 * (out then all NULL). */
gls_status gls_plot_params_figures(const gls_plot_params_data *d, gls_figure *out[3],
                                   gls_diag *diag);

/* Convenience for invert: builds and saves f0, mass_tension and pressure
 * (those whose inputs d has) into dir, as outputs of batch (NULL: none).
 * Returns GLS_OK if at least one was written and no write failed, else the
 * first failure. */
gls_status gls_plot_save_params(const gls_plot_params_data *d,
                                const char *dir, unsigned formats,
                                gls_output_batch *batch,
                                gls_diag *diag);

/* An analysis (glissando analyze): per-frame f0 and envelope of each
 * side, and optionally the signal analysed. */
typedef struct {
    size_t n;                 /* frames */
    const double *t_s;        /* frame times */
    const double *f0_hz[2];   /* per side; NULL: absent */
    const double *env[2];     /* envelope per side, in the signal's unit */
    gls_plot_curve signal[2]; /* the signal of each side (optional) */
    int full_scale;           /* 0: signal and envelope in m (a
                                 trajectory); non-zero: full scale (audio) */
    const char *caption;      /* NULL: none */
} gls_plot_analysis_data;

/* The figures of an analysis, into dir: trajectories (the signal with its
 * envelopes, f0 of each side in panel b) and f0 (f0 of each side), as far as
 * d has their inputs; what glissando analyze --plot and glissando plot
 * --params FRAMES.csv write; as outputs of batch (NULL: none). Returns as
 * gls_plot_save_params. */
gls_status gls_plot_save_analysis(const gls_plot_analysis_data *d,
                                  const char *dir, unsigned formats,
                                  gls_output_batch *batch,
                                  gls_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
