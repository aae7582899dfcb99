/* Figures: every figure decodes, has the documented size,
 * is not blank, and draws a known curve where its data puts it; SVG and
 * PDF files are what they say. (Voice files: test_wav.c.)
 *
 * Set GLS_PLOT_KEEP=DIR to keep realistic figures (a simulated pitch
 * raise) in DIR for looking at them. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef GLS_HAVE_CAIRO
#include <cairo.h>

#include "extract/png_write.h"
#endif

#include "glissando/model.h"
#include "glissando/plot.h"
#include "glissando/schedule.h"
#include "glissando/camera.h"
#include "glissando/simulate.h"
#include "testutil.h"

/* Series colours of the builders, as documented in docs/figures.md. */
#define BLUE 0x0072B2u
#define VERMILLION 0xD55E00u
#define GREEN 0x009E73u

static char tmpdir[256];

/* Non-zero if the first 64 KiB of path (its last 64 KiB with at_end)
 * contain text. */
static int contains_at(const char *path, const char *text, int at_end)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    static char buf[65536 + 1];
    if (at_end && fseek(fp, -(long)(sizeof buf - 1), SEEK_END) != 0)
        rewind(fp);
    const size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    const size_t m = strlen(text);
    for (size_t i = 0; i + m <= n; i++)
        if (memcmp(buf + i, text, m) == 0)
            return 1;
    return 0;
}

static int contains(const char *path, const char *text)
{
    return contains_at(path, text, 0);
}

static int starts_with(const char *path, const char *magic)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    char buf[64] = {0};
    const size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    return n >= strlen(magic) && strncmp(buf, magic, strlen(magic)) == 0;
}

#ifdef GLS_HAVE_CAIRO
typedef struct {
    cairo_surface_t *s;
    int w, h, stride;
    const unsigned char *px;
} image;

static int load_png(const char *path, image *im)
{
    im->s = cairo_image_surface_create_from_png(path);
    if (cairo_surface_status(im->s) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(im->s);
        im->s = NULL;
        return -1;
    }
    cairo_surface_flush(im->s);
    im->w = cairo_image_surface_get_width(im->s);
    im->h = cairo_image_surface_get_height(im->s);
    im->stride = cairo_image_surface_get_stride(im->s);
    im->px = cairo_image_surface_get_data(im->s);
    return 0;
}

static unsigned pixel(const image *im, int x, int y)
{
    const uint32_t *row = (const uint32_t *)(const void *)(im->px + (size_t)y * (size_t)im->stride);
    return row[x] & 0xFFFFFFu;
}

static double grey_variance(const image *im)
{
    double s = 0.0, s2 = 0.0;
    const double n = (double)im->w * (double)im->h;
    for (int y = 0; y < im->h; y++)
        for (int x = 0; x < im->w; x++) {
            const unsigned p = pixel(im, x, y);
            const double g = ((p >> 16) + ((p >> 8) & 0xFF) + (p & 0xFF)) / 3.0;
            s += g;
            s2 += g * g;
        }
    return s2 / n - (s / n) * (s / n);
}

static double color_dist(unsigned a, unsigned b)
{
    const double dr = (double)((a >> 16) & 0xFF) - (double)((b >> 16) & 0xFF);
    const double dg = (double)((a >> 8) & 0xFF) - (double)((b >> 8) & 0xFF);
    const double db = (double)(a & 0xFF) - (double)(b & 0xFF);
    return sqrt(dr * dr + dg * dg + db * db);
}

/* Topmost (or bottommost) pixel of colour rgb inside the frame
 * [x0, x0 + w) x [y0, y0 + h): its row, and the mean column of that row's
 * matching pixels. Returns the number of matching pixels in the frame. */
static long find_extreme(const image *im, unsigned rgb, double x0, double y0,
                         double w, double h, int bottom, double *col,
                         double *row)
{
    long count = 0;
    int best = -1;
    double sum = 0.0;
    int nsum = 0;
    const int xa = (int)ceil(x0) + 2, xb = (int)floor(x0 + w) - 2;
    const int ya = (int)ceil(y0) + 2, yb = (int)floor(y0 + h) - 2;
    for (int yy = ya; yy <= yb; yy++) {
        const int y = bottom ? yb - (yy - ya) : yy;
        for (int x = xa; x <= xb; x++) {
            if (color_dist(pixel(im, x, y), rgb) < 60.0) {
                count++;
                if (best < 0 || best == y) {
                    best = y;
                    sum += x;
                    nsum++;
                }
            }
        }
    }
    *col = nsum ? sum / nsum : -1.0;
    *row = best;
    return count;
}
#endif

/* Checks the three files of fig in dir: PNG decodes at the documented
 * size and is not blank; SVG and PDF exist and start right. */
static void check_files(const gls_figure *fig, const char *dir)
{
    const char *name = gls_figure_name(fig);
    char path[512];
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
#ifdef GLS_HAVE_CAIRO
    image im;
    CHECK(load_png(path, &im) == 0, "%s.png decodes", name);
    if (im.s) {
        CHECK(im.w == GLS_PLOT_WIDTH_PX && im.h == GLS_PLOT_HEIGHT_PX,
              "%s.png is %dx%d (documented %dx%d)", name, im.w, im.h,
              GLS_PLOT_WIDTH_PX, GLS_PLOT_HEIGHT_PX);
        const double var = grey_variance(&im);
        CHECK(var > 150.0, "%s.png is not blank: grey variance %.0f > 150",
              name, var);
        cairo_surface_destroy(im.s);
    }
#endif
    snprintf(path, sizeof path, "%s/%s.svg", dir, name);
    CHECK(tu_file_size(path) > 1000 && starts_with(path, "<?xml") &&
              contains(path, "<svg"),
          "%s.svg exists (%ld bytes) and is SVG", name, tu_file_size(path));
    CHECK(contains(path, "width=\"1200px\" height=\"800px\"") ||
              contains(path, "width=\"1200pt\" height=\"800pt\""),
          "%s.svg is 1200 x 800", name);
    snprintf(path, sizeof path, "%s/%s.pdf", dir, name);
    CHECK(tu_file_size(path) > 1000 && starts_with(path, "%PDF-"),
          "%s.pdf exists (%ld bytes) and is a PDF", name, tu_file_size(path));
    CHECK(contains(path, "/MediaBox [ 0 0 1200 800 ]"),
          "%s.pdf page is 1200 x 800 pt", name);
    CHECK(tu_no_tmp_files(dir), "%s: no temporary files left", name);
}

/* Where a curve of colour rgb peaks in panel of fig (saved in dir) against
 * where the data puts its maximum (x_peak, y_peak in display units). The
 * column is checked against the documented x mapping too. */
static void check_peak(const gls_figure *fig, const char *dir, size_t panel,
                       int y2, unsigned rgb, double x_peak, double y_peak,
                       int minimum, const char *what)
{
#ifdef GLS_HAVE_CAIRO
    char path[512];
    snprintf(path, sizeof path, "%s/%s.png", dir, gls_figure_name(fig));
    image im;
    if (load_png(path, &im) != 0) {
        CHECK(0, "%s: PNG decodes", what);
        return;
    }
    double left, top, w, h, xr[2];
    CHECK(gls_figure_frame(fig, panel, &left, &top, &w, &h, xr, NULL, NULL) ==
              GLS_OK, "%s: frame known", what);
    /* The documented geometry: frames from GLS_PLOT_FRAME_LEFT_PX to the
     * width less the right margin, x range = data range or the zoom. */
    CHECK(left == GLS_PLOT_FRAME_LEFT_PX &&
              (left + w == GLS_PLOT_WIDTH_PX - GLS_PLOT_FRAME_RIGHT_PX ||
               left + w == GLS_PLOT_WIDTH_PX - GLS_PLOT_FRAME_RIGHT_Y2_PX),
          "%s: frame spans columns %.0f..%.0f as documented", what, left,
          left + w);
    const double want_col = left + (x_peak - xr[0]) / (xr[1] - xr[0]) * w;
    double mpx, mpy;
    gls_figure_map(fig, panel, y2, x_peak, y_peak, &mpx, &mpy);
    CHECK(fabs(mpx - want_col) < 1e-9, "%s: gls_figure_map agrees with the "
          "documented mapping (%.2f vs %.2f)", what, mpx, want_col);
    double col, row;
    const long n = find_extreme(&im, rgb, left, top, w, h, minimum, &col, &row);
    CHECK(n > 50, "%s: %ld pixels of the curve's colour in the frame", what, n);
    CHECK(fabs(col - want_col) <= 3.0,
          "%s: extreme at column %.1f, data puts it at %.1f (tol 3 px)", what,
          col, want_col);
    CHECK(fabs(row - mpy) <= 4.0,
          "%s: extreme at row %.0f, data puts it at %.1f (tol 4 px)", what, row,
          mpy);
    cairo_surface_destroy(im.s);
#else
    (void)fig;
    (void)dir;
    (void)panel;
    (void)y2;
    (void)rgb;
    (void)x_peak;
    (void)y_peak;
    (void)minimum;
    (void)what;
#endif
}

/* ---- Known data ---------------------------------------------------- */

#define NB 811
static double bt[NB], bump[NB], bump_q[NB], bump_ps[NB], bump_f0[NB];
static double bump_flow[NB], flat[NB], bump_ps_mean[NB];
static const double T_PEAK = 0.1234; /* s */

/* A Gaussian bump on [0, 0.3] s peaking at T_PEAK, in several units. */
static void make_bump(void)
{
    for (size_t i = 0; i < NB; i++) {
        bt[i] = 0.3 * (double)i / (double)(NB - 1);
        const double g = exp(-0.5 * pow((bt[i] - T_PEAK) / 0.012, 2.0));
        bump[i] = 0.2e-3 + 0.6e-3 * g;                 /* m */
        bump_q[i] = 1.0 + 2.0 * g;                     /* Q */
        bump_ps[i] = (8.0 + 6.0 * g) * GLS_PA_PER_CMH2O;
        bump_f0[i] = 200.0 + 250.0 * g;                /* Hz */
        bump_flow[i] = 50e-6 + 300e-6 * g;             /* m^3/s */
        flat[i] = 0.3e-3;
        bump_ps_mean[i] = 9.0 * GLS_PA_PER_CMH2O;
    }
}

/* Index of the largest value (the data's peak sample). */
static size_t argmax(const double *x, size_t n)
{
    size_t k = 0;
    for (size_t i = 1; i < n; i++)
        if (x[i] > x[k])
            k = i;
    return k;
}

static void test_known_curves(void)
{
    const char *dir = tmpdir;
    const size_t k = argmax(bump, NB);
    const double tp_ms = bt[k] * 1e3;
    gls_diag diag;
    gls_figure *fig = NULL;

    /* trajectories */
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    td.edge[0] = (gls_plot_curve){NB, bt, bump};
    td.edge[1] = (gls_plot_curve){NB, bt, flat};
    td.f0[0] = (gls_plot_curve){NB, bt, bump_f0};
    CHECK(gls_plot_trajectories(&td, &fig, &diag) == GLS_OK, "trajectories built");
    CHECK(gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) ==
              (gls_plot_available() ? GLS_OK : GLS_EUNSUPPORTED),
          "trajectories saved (or unsupported without cairo)");
    if (gls_plot_available()) {
        check_files(fig, dir);
        check_peak(fig, dir, 0, 0, BLUE, tp_ms, bump[k] * 1e3, 0,
                   "trajectories a) left");
        check_peak(fig, dir, 1, 0, BLUE, tp_ms, bump_f0[k], 0,
                   "trajectories b) f0 left");
    }
    gls_figure_free(fig);

    /* f0, mass_tension, pressure from one parameter set */
    gls_plot_params_data pd;
    memset(&pd, 0, sizeof pd);
    pd.n = NB;
    pd.t_s = bt;
    pd.f0_model_hz = bump_f0;
    pd.q = bump_q;
    pd.ps_pa = bump_ps;
    pd.ps_mean_pa = bump_ps_mean; /* flat, so it does not hide Ps */
    CHECK(gls_plot_f0(&pd, &fig, &diag) == GLS_OK, "f0 built");
    if (gls_plot_available() &&
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        check_files(fig, dir);
        check_peak(fig, dir, 0, 0, BLUE, tp_ms, bump_f0[k], 0, "f0 model");
    }
    gls_figure_free(fig);
    CHECK(gls_plot_mass_tension(&pd, &fig, &diag) == GLS_OK,
          "mass_tension built from Q");
    if (gls_plot_available() &&
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        const gls_model_params p0 = gls_model_params_standard();
        check_files(fig, dir);
        check_peak(fig, dir, 0, 1, VERMILLION, tp_ms,
                   p0.k1_n_per_m * bump_q[k], 0, "mass_tension k1 (right axis)");
        check_peak(fig, dir, 0, 0, BLUE, tp_ms, p0.m1_kg * 1e3 / bump_q[k], 1,
                   "mass_tension m1 minimum (left axis)");
    }
    gls_figure_free(fig);
    CHECK(gls_plot_pressure(&pd, &fig, &diag) == GLS_OK, "pressure built");
    if (gls_plot_available() &&
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        check_files(fig, dir);
        check_peak(fig, dir, 0, 0, VERMILLION, tp_ms,
                   bump_ps[k] / GLS_PA_PER_CMH2O, 0, "pressure Ps");
    }
    gls_figure_free(fig);

    /* fit: whole and zoom around the peak */
    gls_plot_fit_data fd;
    memset(&fd, 0, sizeof fd);
    fd.n = NB;
    fd.t_s = bt;
    fd.exp_m = flat;
    fd.model_m = bump;
    fd.correlation = 0.91;
    fd.zoom_start_s = 0.1;
    fd.zoom_len_s = 0.04;
    fd.side = "left";
    CHECK(gls_plot_fit(&fd, &fig, &diag) == GLS_OK, "fit built");
    if (gls_plot_available() &&
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        check_files(fig, dir);
        check_peak(fig, dir, 0, 0, BLUE, tp_ms, bump[k] * 1e3, 0, "fit a) whole");
        check_peak(fig, dir, 1, 0, BLUE, tp_ms, bump[k] * 1e3, 0, "fit b) zoom");
        double xr[2];
        gls_figure_frame(fig, 1, NULL, NULL, NULL, NULL, xr, NULL, NULL);
        CHECK(fabs(xr[0] - 100.0) < 1e-9 && fabs(xr[1] - 140.0) < 1e-9,
              "fit zoom spans 100..140 ms: %.3f..%.3f", xr[0], xr[1]);
    }
    gls_figure_free(fig);

    /* verify */
    gls_plot_verify_data vd;
    memset(&vd, 0, sizeof vd);
    vd.truth_f0 = (gls_plot_curve){NB, bt, flat};
    vd.est_f0 = (gls_plot_curve){NB, bt, bump_f0};
    vd.truth_q = (gls_plot_curve){NB, bt, bump_q};
    vd.est_q = (gls_plot_curve){NB, bt, bump_q};
    vd.truth_ps = (gls_plot_curve){NB, bt, bump_ps};
    vd.est_ps = (gls_plot_curve){NB, bt, bump_ps};
    CHECK(gls_plot_verify(&vd, &fig, &diag) == GLS_OK, "verify built");
    if (gls_plot_available() &&
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        check_files(fig, dir);
        check_peak(fig, dir, 0, 0, BLUE, tp_ms, bump_f0[k], 0,
                   "verify a) f0 estimate");
        check_peak(fig, dir, 2, 0, BLUE, tp_ms, bump_ps[k] / GLS_PA_PER_CMH2O,
                   0, "verify c) Ps estimate");
    }
    gls_figure_free(fig);

    /* simulation */
    gls_plot_sim_data sd;
    memset(&sd, 0, sizeof sd);
    sd.n = NB;
    sd.t_s = bt;
    sd.edge_m[0] = bump;
    sd.flow_m3_per_s = bump_flow;
    sd.q = bump_q;
    sd.ps_pa = bump_ps;
    CHECK(gls_plot_simulation(&sd, &fig, &diag) == GLS_OK, "simulation built");
    if (gls_plot_available() &&
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        check_files(fig, dir);
        check_peak(fig, dir, 0, 0, BLUE, tp_ms, bump[k] * 1e3, 0,
                   "simulation a) left edge");
        check_peak(fig, dir, 1, 0, GREEN, tp_ms, bump_flow[k] * 1e6, 0,
                   "simulation b) flow");
        check_peak(fig, dir, 2, 1, VERMILLION, tp_ms,
                   bump_ps[k] / GLS_PA_PER_CMH2O, 0, "simulation c) Ps (right)");
    }
    gls_figure_free(fig);
}

/* ---- Layout and long series ------------------------------------------ */

static void test_layout(void)
{
    gls_diag diag;
    const gls_style st = gls_style_line(BLUE);
    gls_figure *fig = NULL;
    double top_short = 0.0, top_long = 0.0;
    CHECK(gls_figure_alloc(&fig, 1, "Title", "layout_short") == GLS_OK, "alloc");
    gls_figure_panel(fig, 0, "a) short", "time (ms)", "y (mm)", NULL);
    gls_figure_add_series(fig, 0, "one", bt, bump, NB, &st);
    gls_figure_frame(fig, 0, NULL, &top_short, NULL, NULL, NULL, NULL, NULL);
    gls_figure_free(fig);
    /* A panel title and a legend that cannot share a line: the legend
     * moves below the title, never over the data. */
    CHECK(gls_figure_alloc(&fig, 1, "Title", "layout_long_legend") == GLS_OK,
          "alloc");
    gls_figure_panel(fig, 0,
                     "a) A rather long panel title that takes half the width",
                     "time (ms)", "y (mm)", NULL);
    const char *labels[5] = {"first series", "second series", "third series",
                             "fourth series", "fifth series"};
    for (int k = 0; k < 5; k++) {
        gls_style sk = st;
        sk.rgb = 0x202020u * (unsigned)(k + 1);
        double y[NB];
        for (size_t i = 0; i < NB; i++)
            y[i] = bump[i] * (1.0 + 0.1 * k);
        gls_figure_add_series(fig, 0, labels[k], bt, y, NB, &sk);
    }
    gls_figure_frame(fig, 0, NULL, &top_long, NULL, NULL, NULL, NULL, NULL);
    CHECK(top_long >= top_short + 20.0,
          "a legend that does not fit beside the title gets its own line: "
          "frame top %.0f vs %.0f px", top_long, top_short);
    if (gls_plot_available()) {
        CHECK(gls_figure_save(fig, tmpdir, GLS_PLOT_PNG, NULL, &diag) == GLS_OK,
              "long-legend figure written");
        const char *keep = getenv("GLS_PLOT_KEEP");
        if (keep && keep[0]) {
            mkdir(keep, 0755);
            gls_figure_save(fig, keep, GLS_PLOT_PNG, NULL, &diag);
        }
    }
    gls_figure_free(fig);

    /* 200 001 points over 1100 px: drawn reduced, the peak where it was,
     * and the SVG small. */
    enum { NL = 200001 };
    double *t = malloc(NL * sizeof *t), *x = malloc(NL * sizeof *x);
    for (size_t i = 0; i < NL; i++) {
        t[i] = 0.3 * (double)i / (double)(NL - 1);
        x[i] = 0.2e-3 + 0.6e-3 * exp(-0.5 * pow((t[i] - T_PEAK) / 0.012, 2.0)) +
               0.05e-3 * sin(2.0 * M_PI * 500.0 * t[i]);
    }
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    td.edge[0] = (gls_plot_curve){NL, t, x};
    CHECK(gls_plot_trajectories(&td, &fig, &diag) == GLS_OK, "long series built");
    if (gls_plot_available() &&
        gls_figure_save(fig, tmpdir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == GLS_OK) {
        const size_t k = argmax(x, NL);
        check_peak(fig, tmpdir, 0, 0, BLUE, t[k] * 1e3, x[k] * 1e3, 0,
                   "200001-point series");
        char path[400];
        snprintf(path, sizeof path, "%s/trajectories.svg", tmpdir);
        CHECK(tu_file_size(path) < 600000,
              "200001 points make a small SVG (%ld bytes < 600 kB)",
              tu_file_size(path));
    }
    gls_figure_free(fig);
    free(t);
    free(x);
}

/* ---- Errors -------------------------------------------------------- */

static void test_errors(void)
{
    gls_diag diag;
    gls_figure *fig = NULL;
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    CHECK(gls_plot_trajectories(&td, &fig, &diag) == GLS_ENODATA && !fig &&
              strstr(diag.message, "no left or right"),
          "trajectories without data: GLS_ENODATA (%s)", diag.message);
    gls_plot_params_data pd;
    memset(&pd, 0, sizeof pd);
    pd.n = NB;
    pd.t_s = bt;
    CHECK(gls_plot_f0(&pd, &fig, &diag) == GLS_ENODATA, "f0 without f0: ENODATA");
    CHECK(gls_plot_pressure(&pd, &fig, &diag) == GLS_ENODATA,
          "pressure without Ps: ENODATA");
    CHECK(gls_plot_mass_tension(&pd, &fig, &diag) == GLS_ENODATA,
          "mass_tension without Q: ENODATA");
    CHECK(gls_plot_save_params(&pd, tmpdir, GLS_PLOT_PNG, NULL, &diag) == GLS_ENODATA,
          "save_params with nothing to plot: ENODATA");
    gls_plot_sim_data sd;
    memset(&sd, 0, sizeof sd);
    sd.n = NB;
    sd.t_s = bt;
    sd.edge_m[0] = bump;
    sd.q = bump_q;
    CHECK(gls_plot_simulation(&sd, &fig, &diag) == GLS_EINVAL,
          "simulation with Q but no Ps: EINVAL");
    gls_plot_fit_data fd;
    memset(&fd, 0, sizeof fd);
    CHECK(gls_plot_fit(&fd, &fig, &diag) == GLS_ENODATA, "fit without data");

    CHECK(gls_figure_alloc(&fig, 0, NULL, NULL) == GLS_EINVAL && !fig,
          "figure of 0 panels: EINVAL");
    CHECK(gls_figure_alloc(&fig, GLS_PLOT_MAX_PANELS + 1, NULL, NULL) == GLS_EINVAL,
          "too many panels: EINVAL");
    CHECK(gls_figure_alloc(&fig, 1, "t", "empty") == GLS_OK, "figure allocated");
    const gls_style st = gls_style_line(0x123456u);
    gls_style st2 = st;
    st2.y2 = 1;
    CHECK(gls_figure_add_series(fig, 1, NULL, bt, bump, NB, &st) == GLS_EINVAL,
          "series on a missing panel: EINVAL");
    CHECK(gls_figure_add_series(fig, 0, NULL, bt, bump, NB, &st2) == GLS_EINVAL,
          "series on a missing second axis: EINVAL");
    CHECK(gls_figure_add_series(fig, 0, NULL, bt, bump, 0, &st) == GLS_EINVAL,
          "empty series: EINVAL");
    CHECK(gls_figure_xrange(fig, 0, 1.0, 1.0) == GLS_EINVAL,
          "empty x range: EINVAL");
    double px, py;
    CHECK(gls_figure_map(fig, 0, 0, 0.0, 0.0, &px, &py) == GLS_ENODATA,
          "mapping an empty panel: ENODATA");
    char path[400];
    snprintf(path, sizeof path, "%s/empty.png", tmpdir);
    const gls_status want = gls_plot_available() ? GLS_ENODATA : GLS_EUNSUPPORTED;
    CHECK(gls_figure_write(fig, path, GLS_PLOT_PNG, NULL, &diag) == want &&
              tu_file_size(path) < 0,
          "writing an empty figure fails and writes nothing");
    CHECK(gls_figure_add_series(fig, 0, "x", bt, bump, NB, &st) == GLS_OK,
          "series added");
    snprintf(path, sizeof path, "%s/no/such/dir/x.png", tmpdir);
    const gls_status st_io = gls_figure_write(fig, path, GLS_PLOT_PNG, NULL, &diag);
    CHECK(st_io == (gls_plot_available() ? GLS_EIO : GLS_EUNSUPPORTED),
          "writing into a missing folder: %s (%s)", gls_strerror(st_io),
          diag.message);
    CHECK(gls_figure_write(fig, path, (gls_plot_format)3, NULL, &diag) == GLS_EINVAL,
          "two formats at once for one file: EINVAL");
    gls_figure_free(fig);
    gls_figure_free(NULL);

    unsigned f = 0;
    CHECK(gls_plot_parse_formats("png,pdf", &f) == GLS_OK &&
              f == (GLS_PLOT_PNG | GLS_PLOT_PDF), "formats png,pdf");
    CHECK(gls_plot_parse_formats("all", &f) == GLS_OK && f == GLS_PLOT_ALL_FORMATS,
          "formats all");
    CHECK(gls_plot_parse_formats("png,gif", &f) == GLS_EINVAL, "format gif refused");
    CHECK(gls_plot_parse_formats("", &f) == GLS_EINVAL, "no format refused");
}

/* ---- A realistic pitch raise, to look at ----------------------------- */

static void keep_realistic(const char *dir)
{
    const double fs = 3704.0, dur = 0.27;
    gls_diag diag;
    gls_schedule *s = NULL;
    gls_schedule_alloc_ramp(&s, dur, 1.5, 3.7, 8.0 * GLS_PA_PER_CMH2O,
                            15.0 * GLS_PA_PER_CMH2O, 1.0, GLS_RAMP_COSINE, &diag);
    gls_simulate_output *out = tu_simulate(s, fs, dur, 0.1);
    if (!out) {
        printf("note: realistic simulation failed\n");
        gls_schedule_free(s);
        return;
    }
    const size_t n = out->n;
    double *cam[2] = {malloc(n * sizeof(double)), malloc(n * sizeof(double))};
    for (int side = 0; side < 2; side++) {
        memcpy(cam[side], out->edge_m[side], n * sizeof(double));
        gls_camera_apply(cam[side], n, 1e-5, 2e-5, (unsigned long)(3 + side));
    }
    /* Frames: 10 ms hop, 30 ms window; f0 by crossings, envelope by max. */
    enum { NF = 25 };
    double ft[NF], f0e[NF], f0m[NF], env[2][NF], fq[NF], fps[NF];
    size_t nf = 0;
    const size_t win = (size_t)(0.03 * fs);
    for (size_t c = win / 2; c + win / 2 < n && nf < NF; c += (size_t)(0.01 * fs)) {
        const size_t a = c - win / 2, b = c + win / 2;
        ft[nf] = out->t_s[c];
        f0e[nf] = tu_crossing_f0(cam[0], a, b, fs);
        f0m[nf] = tu_crossing_f0(out->edge_m[0], a, b, fs) * (1.0 + 0.004 * sin(0.9 * (double)nf));
        env[0][nf] = tu_max(cam[0], a, b);
        env[1][nf] = tu_max(cam[1], a, b);
        fq[nf] = out->q[c] * (1.0 + 0.01 * sin(1.7 * (double)nf));
        fps[nf] = out->ps_pa[c] * (1.0 + 0.06 * sin(2.9 * (double)nf));
        nf++;
    }
    gls_figure *fig = NULL;
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    for (int side = 0; side < 2; side++) {
        td.edge[side] = (gls_plot_curve){n, out->t_s, cam[side]};
        td.env[side] = (gls_plot_curve){nf, ft, env[side]};
    }
    td.f0[0] = (gls_plot_curve){nf, ft, f0e};
    td.f0[1] = (gls_plot_curve){nf, ft, f0m};
    if (gls_plot_trajectories(&td, &fig, &diag) == GLS_OK)
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag);
    gls_figure_free(fig);
    gls_plot_params_data pd;
    memset(&pd, 0, sizeof pd);
    pd.n = nf;
    pd.t_s = ft;
    pd.f0_exp_hz = f0e;
    pd.f0_model_hz = f0m;
    pd.q = fq;
    pd.ps_pa = fps;
    if (gls_plot_save_params(&pd, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) != GLS_OK)
        printf("note: params figures: %s\n", diag.message);
    gls_plot_fit_data fd;
    memset(&fd, 0, sizeof fd);
    fd.n = n;
    fd.t_s = out->t_s;
    fd.exp_m = cam[0];
    fd.model_m = out->edge_m[0];
    fd.correlation = NAN;
    fd.zoom_start_s = NAN;
    fd.side = "left";
    if (gls_plot_fit(&fd, &fig, &diag) == GLS_OK)
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag);
    gls_figure_free(fig);
    gls_plot_verify_data vd;
    memset(&vd, 0, sizeof vd);
    vd.truth_f0 = (gls_plot_curve){nf, ft, f0e};
    vd.est_f0 = (gls_plot_curve){nf, ft, f0m};
    vd.truth_q = (gls_plot_curve){n, out->t_s, out->q};
    vd.est_q = (gls_plot_curve){nf, ft, fq};
    vd.truth_ps = (gls_plot_curve){n, out->t_s, out->ps_pa};
    vd.est_ps = (gls_plot_curve){nf, ft, fps};
    if (gls_plot_verify(&vd, &fig, &diag) == GLS_OK)
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag);
    gls_figure_free(fig);
    gls_plot_sim_data sd;
    memset(&sd, 0, sizeof sd);
    sd.n = n;
    sd.t_s = out->t_s;
    sd.edge_m[0] = out->edge_m[0];
    sd.edge_m[1] = out->edge_m[1];
    sd.flow_m3_per_s = out->flow_m3_per_s;
    sd.q = out->q;
    sd.ps_pa = out->ps_pa;
    if (gls_plot_simulation(&sd, &fig, &diag) == GLS_OK)
        gls_figure_save(fig, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag);
    gls_figure_free(fig);
    printf("note: realistic figures kept in %s\n", dir);
    free(cam[0]);
    free(cam[1]);
    gls_simulate_output_free(out);
    gls_schedule_free(s);
}

/* ---- Short clips (real ones are 7 to 40 ms) ------------------------- */

/* Pixels near black inside panel's frame of fig saved in dir (the sliding
 * mean of Ps is the only black series there); -1 if it cannot be read. */
static long black_pixels(const gls_figure *fig, const char *dir, size_t panel)
{
#ifdef GLS_HAVE_CAIRO
    char path[512];
    snprintf(path, sizeof path, "%s/%s.png", dir, gls_figure_name(fig));
    image im;
    double left, top, w, h, col, row;
    if (load_png(path, &im) != 0)
        return -1;
    gls_figure_frame(fig, panel, &left, &top, &w, &h, NULL, NULL, NULL);
    const long n = find_extreme(&im, 0x000000u, left, top, w, h, 0, &col, &row);
    cairo_surface_destroy(im.s);
    return n;
#else
    (void)fig;
    (void)dir;
    (void)panel;
    return -1;
#endif
}

static void test_short_clips(void)
{
    enum { NS = 61 }; /* 15 ms at 4000 Hz: three cycles at 200 Hz */
    double t[NS], x[NS], y[NS], f0[NS], ps[NS];
    for (size_t i = 0; i < NS; i++) {
        t[i] = (double)i / 4000.0;
        x[i] = 0.3e-3 + 0.2e-3 * sin(2.0 * M_PI * 200.0 * t[i]);
        y[i] = 0.9 * x[i];
        f0[i] = 200.0 * (1.0 + 0.005 * sin(400.0 * t[i])); /* 0.5 % wobble */
        ps[i] = (8.0 + 0.04 * sin(400.0 * t[i])) * GLS_PA_PER_CMH2O;
    }
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_figure *fig = NULL;
    double xr[2], yr[2];

    /* fit: the default zoom (38 ms) would repeat the 15 ms clip: one panel. */
    gls_plot_fit_data fd;
    memset(&fd, 0, sizeof fd);
    fd.n = NS;
    fd.t_s = t;
    fd.exp_m = x;
    fd.model_m = y;
    fd.correlation = NAN;
    fd.zoom_start_s = NAN;
    CHECK(gls_plot_fit(&fd, &fig, &diag) == GLS_OK, "short fit built");
    CHECK(gls_figure_frame(fig, 1, NULL, NULL, NULL, NULL, NULL, NULL, NULL) ==
              GLS_EINVAL &&
              gls_figure_frame(fig, 0, NULL, NULL, NULL, NULL, xr, NULL, NULL) ==
                  GLS_OK &&
              fabs(xr[0]) < 1e-9 && fabs(xr[1] - 15.0) < 1e-9,
          "15 ms fit: one panel, the whole clip (%.3f..%.3f ms), no zoom "
          "repeating it", xr[0], xr[1]);
    gls_figure_free(fig);
    /* A zoom asked for inside the clip is drawn. */
    fd.zoom_start_s = 0.005;
    fd.zoom_len_s = 0.005;
    CHECK(gls_plot_fit(&fd, &fig, &diag) == GLS_OK &&
              gls_figure_frame(fig, 1, NULL, NULL, NULL, NULL, xr, NULL, NULL) ==
                  GLS_OK &&
              fabs(xr[0] - 5.0) < 1e-9 && fabs(xr[1] - 10.0) < 1e-9,
          "15 ms fit, zoom 5-10 ms asked for: drawn (%.3f..%.3f ms)", xr[0],
          xr[1]);
    gls_figure_free(fig);
    /* A 300 ms record keeps the default 38 ms zoom. */
    fd.n = NB;
    fd.t_s = bt;
    fd.exp_m = flat;
    fd.model_m = bump;
    fd.zoom_start_s = NAN;
    fd.zoom_len_s = 0.0;
    CHECK(gls_plot_fit(&fd, &fig, &diag) == GLS_OK &&
              gls_figure_frame(fig, 1, NULL, NULL, NULL, NULL, xr, NULL, NULL) ==
                  GLS_OK &&
              fabs(xr[1] - xr[0] - 38.0) < 1e-9,
          "300 ms fit: the default zoom of 38 ms (%.3f ms)", xr[1] - xr[0]);
    gls_figure_free(fig);

    /* f0 and Ps: a 0.5 % wobble does not fill the axis. */
    gls_plot_params_data pd;
    memset(&pd, 0, sizeof pd);
    pd.n = NS;
    pd.t_s = t;
    pd.f0_exp_hz = f0;
    pd.ps_pa = ps;
    CHECK(gls_plot_f0(&pd, &fig, &diag) == GLS_OK &&
              gls_figure_frame(fig, 0, NULL, NULL, NULL, NULL, NULL, yr, NULL) ==
                  GLS_OK &&
              yr[1] - yr[0] >= 0.12 * 200.0 - 1e-9,
          "f0 axis spans %.2f Hz >= 12 %% of 200 Hz", yr[1] - yr[0]);
    gls_figure_free(fig);
    /* The same for the f0 of each side (an analysis' frames). */
    pd.f0_exp_hz = NULL;
    pd.f0_side_hz[0] = f0;
    pd.f0_side_hz[1] = f0;
    CHECK(gls_plot_f0(&pd, &fig, &diag) == GLS_OK &&
              gls_figure_frame(fig, 0, NULL, NULL, NULL, NULL, NULL, yr, NULL) ==
                  GLS_OK &&
              yr[1] - yr[0] >= 0.12 * 200.0 - 1e-9,
          "f0 of each side: axis spans %.2f Hz", yr[1] - yr[0]);
    gls_figure_free(fig);
    CHECK(gls_plot_pressure(&pd, &fig, &diag) == GLS_OK &&
              gls_figure_frame(fig, 0, NULL, NULL, NULL, NULL, NULL, yr, NULL) ==
                  GLS_OK &&
              yr[1] - yr[0] >= 2.0 - 1e-9,
          "Ps axis spans %.2f cm H2O >= 2", yr[1] - yr[0]);
    /* The sliding mean (50 ms) of a 15 ms clip would be flat: not drawn;
     * on the 300 ms bump (six windows) it is. */
    if (gls_plot_available() &&
        gls_figure_save(fig, tmpdir, GLS_PLOT_PNG, NULL, &diag) == GLS_OK) {
        const long n = black_pixels(fig, tmpdir, 0);
        CHECK(n == 0, "15 ms Ps: no sliding mean drawn (%ld black pixels)", n);
    }
    gls_figure_free(fig);
    memset(&pd, 0, sizeof pd);
    pd.n = NB;
    pd.t_s = bt;
    pd.ps_pa = bump_ps;
    if (gls_plot_available() && gls_plot_pressure(&pd, &fig, &diag) == GLS_OK &&
        gls_figure_save(fig, tmpdir, GLS_PLOT_PNG, NULL, &diag) == GLS_OK) {
        const long n = black_pixels(fig, tmpdir, 0);
        CHECK(n > 500, "300 ms Ps: the sliding mean drawn (%ld black pixels)", n);
    }
    gls_figure_free(fig);

    /* An analysis' figures: the signal with its envelopes, f0 of each side,
     * and from the frames alone (no signal) the envelopes. */
    double ft[3] = {0.0025, 0.0075, 0.0125}, fe[3] = {0.5e-3, 0.5e-3, 0.5e-3};
    double ff[3] = {200.0, 200.5, 201.0};
    gls_plot_analysis_data ad;
    memset(&ad, 0, sizeof ad);
    ad.n = 3;
    ad.t_s = ft;
    ad.f0_hz[0] = ff;
    ad.env[0] = fe;
    ad.signal[0] = (gls_plot_curve){NS, t, x};
    ad.caption = "Analysis of x.csv, sampled at 4000 Hz";
    char dir[600];
    snprintf(dir, sizeof dir, "%s/analysis", tmpdir);
    mkdir(dir, 0755);
    const gls_status want = gls_plot_available() ? GLS_OK : GLS_EUNSUPPORTED;
    CHECK(gls_plot_save_analysis(&ad, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) == want,
          "analysis figures saved (%s)", diag.message);
    if (gls_plot_available()) {
        char path[700];
        snprintf(path, sizeof path, "%s/trajectories.pdf", dir);
        CHECK(contains_at(path, "Analysis of x.csv", 1),
              "trajectories.pdf: caption");
        snprintf(path, sizeof path, "%s/f0.pdf", dir);
        CHECK(contains_at(path, "Analysis of x.csv", 1), "f0.pdf: caption");
    }
    ad.signal[0] = (gls_plot_curve){0, NULL, NULL};
    gls_plot_traj_data td;
    memset(&td, 0, sizeof td);
    td.env[0] = (gls_plot_curve){3, ft, fe};
    td.f0[0] = (gls_plot_curve){3, ft, ff};
    CHECK(gls_plot_trajectories(&td, &fig, &diag) == GLS_OK &&
              gls_figure_frame(fig, 1, NULL, NULL, NULL, NULL, NULL, yr, NULL) ==
                  GLS_OK &&
              yr[1] - yr[0] >= 0.12 * 200.0,
          "envelopes alone drawn; their f0 panel spans %.2f Hz", yr[1] - yr[0]);
    gls_figure_free(fig);
    memset(&ad, 0, sizeof ad);
    CHECK(gls_plot_save_analysis(&ad, dir, GLS_PLOT_ALL_FORMATS, NULL, &diag) ==
              GLS_ENODATA, "an analysis with nothing: GLS_ENODATA");
}

#ifdef GLS_HAVE_CAIRO
/* Pixels of path decoded by cairo's reader into px (w * h, 0xRRGGBB);
 * 0 on failure or another size. */
static int decode_png(const char *path, int w, int h, uint32_t *px)
{
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    int ok = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS &&
             cairo_image_surface_get_width(s) == w &&
             cairo_image_surface_get_height(s) == h;
    if (ok) {
        const unsigned char *d = cairo_image_surface_get_data(s);
        const int st = cairo_image_surface_get_stride(s);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                px[y * w + x] =
                    ((const uint32_t *)(const void *)(d + y * st))[x] & 0xFFFFFFu;
    }
    cairo_surface_destroy(s);
    return ok;
}
#endif

/* The PNG writer (extract/png_write.h) against cairo's: an image of
 * every channel value, noise, text and antialiased curves, written by
 * both, decodes to the same pixels, the source's; a stream that refuses
 * to be written is an error, not a file. */
static void test_png_writer(void)
{
#ifdef GLS_HAVE_CAIRO
    const int w = 301, h = 203;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t *cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0.0, 0.447, 0.698);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, 3, 150);
    for (int x = 3; x < w; x += 2)
        cairo_line_to(cr, x, 150 - 40 * sin(x / 9.0));
    cairo_stroke(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, 17.0);
    cairo_move_to(cr, 20, 190);
    cairo_show_text(cr, "glissando 0.125 g");
    cairo_destroy(cr);
    cairo_surface_flush(s);
    unsigned char *d = cairo_image_surface_get_data(s);
    const int st = cairo_image_surface_get_stride(s);
    uint32_t lcg = 12345u;
    for (int y = 0; y < 64; y++)
        for (int x = 0; x < w; x++) {
            uint32_t v;
            if (y < 32) { /* every value of every channel */
                const uint32_t c = (uint32_t)(x + 7 * y) & 0xFFu;
                v = c << ((uint32_t)(y % 3) * 8) | (255u - c) << ((uint32_t)((y + 1) % 3) * 8);
            } else {
                lcg = lcg * 1664525u + 1013904223u;
                v = lcg >> 8;
            }
            ((uint32_t *)(void *)(d + y * st))[x] = v;
        }
    cairo_surface_mark_dirty(s);
    uint32_t *src = malloc(sizeof *src * (size_t)(w * h));
    uint32_t *a = malloc(sizeof *a * (size_t)(w * h));
    uint32_t *b = malloc(sizeof *b * (size_t)(w * h));
    char pa[300], pb[300];
    snprintf(pa, sizeof pa, "%s/ours.png", tmpdir);
    snprintf(pb, sizeof pb, "%s/cairo.png", tmpdir);
    FILE *fp = fopen(pa, "wb");
    const gls_status wrote = fp ? gls__png_write_surface(s, fp) : GLS_EIO;
    if (fp)
        fclose(fp);
    CHECK(wrote == GLS_OK, "the PNG writer writes (%s)", gls_strerror(wrote));
    CHECK(cairo_surface_write_to_png(s, pb) == CAIRO_STATUS_SUCCESS,
          "cairo writes the same image");
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            src[y * w + x] = ((const uint32_t *)(const void *)(d + y * st))[x] & 0xFFFFFFu;
    if (src && a && b && decode_png(pa, w, h, a) && decode_png(pb, w, h, b)) {
        size_t diff_src = 0, diff_cairo = 0;
        for (size_t i = 0; i < (size_t)(w * h); i++) {
            diff_src += a[i] != src[i];
            diff_cairo += a[i] != b[i];
        }
        CHECK(diff_src == 0 && diff_cairo == 0,
              "the PNG decodes to the source's pixels and to cairo's PNG's "
              "(%zu and %zu of %d pixels differ)", diff_src, diff_cairo, w * h);
    } else {
        CHECK(0, "both PNGs decode at %dx%d", w, h);
    }
    /* A stream open for reading only: every write fails. */
    fp = fopen(pa, "rb");
    const gls_status refused = fp ? gls__png_write_surface(s, fp) : GLS_OK;
    if (fp)
        fclose(fp);
    CHECK(refused == GLS_EIO, "a stream that cannot be written: GLS_EIO (%s)",
          gls_strerror(refused));
    CHECK(gls__png_write_surface(NULL, stdout) == GLS_EINVAL, "no surface: GLS_EINVAL");
    free(src);
    free(a);
    free(b);
    cairo_surface_destroy(s);
#endif
}

int main(void)
{
    tu_tmpdir_make(tmpdir, sizeof tmpdir, "test_plot");
    make_bump();
    printf("plotting %s\n", gls_plot_available() ? "available (cairo)"
                                                 : "NOT available (no cairo)");
    test_known_curves();
    test_layout();
    test_errors();
    test_short_clips();
    test_png_writer();
    const char *keep = getenv("GLS_PLOT_KEEP");
    if (keep && keep[0] && gls_plot_available()) {
        mkdir(keep, 0755);
        keep_realistic(keep);
    }
    tu_tmpdir_remove(tmpdir);
    return tu_finish();
}
