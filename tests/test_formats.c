/* The file formats' owners write what their readers read back: extract's
 * trajectory (gls_glottis_to_traj), simulate's CSV, invert's fit CSV,
 * measure's CSV and analyze's frames and cycles tables, each written by
 * the library and read back by gls_traj_read or gls_table_read, its
 * values compared with the numbers it was made from within half the
 * printed precision, and its metadata keys. The names come from one
 * table (glissando/columns.h): every id has a name, no two the same. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glissando/columns.h"
#include "glissando/glottis.h"
#include "glissando/glottis_traj.h"
#include "glissando/io.h"
#include "glissando/measures.h"
#include "glissando/params.h"
#include "glissando/signal.h"
#include "glissando/simulate_csv.h"
#include "glissando/traj.h"
#include "synthclip.h"
#include "testutil.h"

static char tmp[] = "/tmp/test_formats_XXXXXX";

static const char *path_of(const char *name)
{
    static char buf[8][1100];
    static int next;
    char *p = buf[next++ % 8];
    snprintf(p, sizeof buf[0], "%s/%s", tmp, name);
    return p;
}

/* Reads the named columns of path (all optional, "nan" allowed). */
static gls_table *read_columns(const char *path, const char *const *names,
                               size_t n)
{
    int req[64];
    for (size_t i = 0; i < n && i < 64; i++)
        req[i] = GLS_COL_OPTIONAL_NAN;
    gls_table *t = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_table_read(path, names, req, n, &t, &d);
    CHECK(st == GLS_OK, "%s reads back as a table (%s)", path, d.message);
    return st == GLS_OK ? t : NULL;
}

static double cell(const gls_table *t, size_t row, size_t col)
{
    return t->data[row * t->cols + col];
}

/* Largest |file - want| over the rows of column c, want[k] the value. */
static double worst(const gls_table *t, size_t c, const double *want)
{
    double w = 0.0;
    for (size_t k = 0; k < t->rows; k++) {
        const double e = fabs(cell(t, k, c) - want[k]);
        w = isfinite(e) ? fmax(w, e) : INFINITY;
    }
    return w;
}

static void names_once(void)
{
    int unique = 1, found = 1;
    for (int c = 0; c < GLS_COLUMN_COUNT; c++) {
        const char *n = gls_column_name((gls_column_id)c);
        if (!n || !n[0]) {
            unique = 0;
            continue;
        }
        found &= gls_column_find(n) == c;
        for (int d = 0; d < c; d++)
            unique &= strcmp(n, gls_column_name((gls_column_id)d)) != 0;
    }
    CHECK(unique && found, "every one of the %d column ids has a name of its "
          "own, and gls_column_find gives the id back", GLS_COLUMN_COUNT);
    CHECK(gls_column_name(GLS_COLUMN_COUNT) == NULL && gls_column_find("nope") == -1 &&
              gls_column_find(NULL) == -1,
          "no name past the last id, no id for an unknown name");
    /* The measures' names are the list's identifiers (measures.h). */
    static const char *const listed[] = {
#define NAME_(e, name) #name,
        GLS_MEASURES_LIST(NAME_)
#undef NAME_
    };
    int same = 1;
    for (size_t m = 0; m < GLS_MEASURE_COUNT; m++)
        same &= strcmp(gls_measures_name((gls_measure)m), listed[m]) == 0;
    CHECK(same, "gls_measures_name spells each measure as GLS_MEASURES_LIST does");
}

/* extract's trajectory, in mm and in px, read back. */
static void extract_round_trip(void)
{
    gls_clip *c = small_clip();
    gls_glottis *g = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    if (!c || gls_glottis_extract(c, NULL, &g, &d) != GLS_OK) {
        CHECK(0, "the synthetic clip is measured (%s)", d.message);
        gls_clip_free(c);
        return;
    }
    const gls_glottis_series s = gls_glottis_get_series(g);
    const double fs = 4000.0, f = 0.05;
    gls_glottis_traj_options o = gls_glottis_traj_default_options();
    o.fs_hz = fs;
    o.mm_per_px = f;
    o.mm_per_px_source = "measured";
    o.mm_per_px_rel_sd = 0.03;
    o.swap_sides = 1;
    o.frame_offset = 3;
    o.source = "clip\nname.avi";
    gls_glottis_traj *x = NULL;
    gls_status st = gls_glottis_to_traj(g, c, &o, &x, &d);
    CHECK(st == GLS_OK && x->ncolumns == GLS_GLOTTIS_TRAJ_MAX_COLUMNS,
          "a measurement converts to a trajectory with its %d columns (%s)",
          GLS_GLOTTIS_TRAJ_MAX_COLUMNS, d.message);
    const char *mm = path_of("extract_mm.csv");
    if (st == GLS_OK)
        st = gls_glottis_traj_write(mm, x, NULL, &d);
    CHECK(st == GLS_OK, "and is written (%s)", d.message);
    gls_traj *t = NULL;
    if (st == GLS_OK) {
        st = gls_traj_read(mm, &t, &d);
        CHECK(st == GLS_OK && t->n == s.n && t->fs_hz == fs,
              "the trajectory reader reads it: %zu samples at %g Hz (%s)",
              t ? t->n : 0, t ? t->fs_hz : 0.0, d.message);
    }
    if (t) {
        double et = 0.0, el = 0.0, er = 0.0;
        for (size_t k = 0; k < t->n; k++) {
            et = fmax(et, fabs(t->t_s[k] - (double)(k + 3) / fs));
            /* swapped: left is the +n fold */
            el = fmax(el, fabs(t->side_m[0][k] * 1e3 - s.right_px[k] * f));
            er = fmax(er, fabs(t->side_m[1][k] * 1e3 - s.left_px[k] * f));
        }
        CHECK(et <= 0.5e-9 && el <= 0.5e-6 + 1e-12 && er <= 0.5e-6 + 1e-12,
              "times (k + offset) / fs within 0.5 ns (%.2g s), sides the px "
              "distances times mm/px, exchanged, within 0.5 nm (%.2g, %.2g mm)",
              et, el, er);
        const char *keys[] = {"fs_hz", "units", "mm_per_px", "mm_per_px_source",
                              "mm_per_px_rel_sd", "left_side", "segmentation",
                              "frames", "midline_source", "quality_contrast"};
        int have = 1;
        for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
            have &= gls_traj_meta(t, keys[i]) != NULL;
        CHECK(have, "the metadata keys are read back");
        const char *src = gls_traj_meta(t, "source");
        const char *u = gls_traj_meta(t, "units");
        CHECK(src && strcmp(src, "clip\\nname.avi") == 0 && u &&
                  strcmp(u, "mm") == 0 &&
                  strcmp(gls_traj_meta(t, "mm_per_px_source"), "measured") == 0 &&
                  strcmp(gls_traj_meta(t, "segmentation"), "glissando") == 0,
              "source (its line break escaped: %s), units, the calibration's "
              "source and the segmentation as given", src ? src : "-");
        gls_traj_free(t);
    }
    /* The areas and the length, read by name: px^2 f^2 and px f. */
    const char *names[] = {gls_column_name(GLS_COLUMN_GLOTTAL_AREA_MM2),
                           gls_column_name(GLS_COLUMN_GLOTTAL_LENGTH_MM),
                           gls_column_name(GLS_COLUMN_LEFT_AREA_MM2)};
    gls_table *tb = st == GLS_OK ? read_columns(mm, names, 3) : NULL;
    if (tb) {
        double *a = malloc(3 * s.n * sizeof *a);
        for (size_t k = 0; a && k < s.n; k++) {
            a[k] = s.area_px2[k] * f * f;
            a[s.n + k] = s.length_px[k] * f;
            a[2 * s.n + k] = s.area_right_px2[k] * f * f;
        }
        CHECK(a && tb->present[0] && tb->present[1] && tb->present[2] &&
                  worst(tb, 0, a) <= 0.5e-6 + 1e-12 &&
                  worst(tb, 1, a + s.n) <= 0.5e-6 + 1e-12 &&
                  worst(tb, 2, a + 2 * s.n) <= 0.5e-6 + 1e-12,
              "areas px^2 (mm/px)^2, length px mm/px, the left area the +n "
              "fold's (swapped), within 0.5e-6");
        free(a);
        gls_table_free(tb);
    }
    gls_glottis_traj_free(x);

    /* Without a calibration: pixels, which the trajectory reader refuses
     * and the table reader reads. */
    o = gls_glottis_traj_default_options();
    o.fs_hz = fs;
    o.source = "clip.avi";
    x = NULL;
    st = gls_glottis_to_traj(g, c, &o, &x, &d);
    const char *px = path_of("extract_px.csv");
    if (st == GLS_OK)
        st = gls_glottis_traj_write(px, x, NULL, &d);
    CHECK(st == GLS_OK && !x->traj->side_m[0] && !x->traj->side_m[1],
          "in pixels: no side in m, all columns extra, written (%s)", d.message);
    t = NULL;
    gls_diag_clear(&d);
    CHECK(st == GLS_OK && gls_traj_read(px, &t, &d) == GLS_EFORMAT &&
              strstr(d.message, "pixels"),
          "the trajectory reader refuses pixels with a hint (%s)", d.message);
    gls_traj_free(t);
    const char *pnames[] = {gls_column_name(GLS_COLUMN_LEFT_PX),
                            gls_column_name(GLS_COLUMN_GLOTTAL_AREA_PX2)};
    tb = st == GLS_OK ? read_columns(px, pnames, 2) : NULL;
    if (tb) {
        CHECK(tb->rows == s.n && worst(tb, 0, s.left_px) <= 0.5e-6 + 1e-12 &&
                  worst(tb, 1, s.area_px2) <= 0.5e-6 + 1e-12 &&
                  strcmp(gls_table_meta(tb, "units"), "px") == 0,
              "left_px and glottal_area_px2 are the series within 0.5e-6 px, units=px");
        gls_table_free(tb);
    }
    gls_glottis_traj_free(x);
    /* Refusals: nothing converted, nothing written. */
    o.fs_hz = 0.0;
    x = (gls_glottis_traj *)1;
    CHECK(gls_glottis_to_traj(g, c, &o, &x, &d) == GLS_EINVAL && x == NULL,
          "a frame rate of 0 is refused (%s)", d.message);
    o.fs_hz = fs;
    o.masks = "m.mkv";
    CHECK(gls_glottis_to_traj(g, c, &o, &x, &d) == GLS_EINVAL,
          "masks without what was found in them are refused (%s)", d.message);
    gls_glottis_free(g);
    gls_clip_free(c);
}

/* simulate's CSV, read back. */
static void simulate_round_trip(void)
{
    gls_simulate_options o = gls_simulate_default_options();
    o.fs_hz = 8000.0;
    o.duration_s = 0.05;
    o.warmup_s = 0.05;
    gls_schedule *sch = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_simulate_output *out = NULL;
    gls_simulate_stats stats;
    const gls_model_params p = gls_model_params_standard();
    gls_status st = gls_schedule_alloc_ramp(&sch, o.duration_s, 1.0, 1.2,
                                            8.0 * GLS_PA_PER_CMH2O,
                                            9.0 * GLS_PA_PER_CMH2O, 1.0,
                                            GLS_RAMP_LINEAR, &d);
    if (st == GLS_OK)
        st = gls_simulate_output_alloc(&out, gls_simulate_samples(&o));
    if (st == GLS_OK)
        st = gls_simulate(&p, sch, &o, out, &stats, &d);
    CHECK(st == GLS_OK, "a short simulation runs (%s)", d.message);
    if (st != GLS_OK) {
        gls_simulate_output_free(out);
        gls_schedule_free(sch);
        return;
    }
    const size_t n = out->n;
    double *side = malloc(2 * n * sizeof *side);
    for (size_t k = 0; k < n; k++) {
        side[k] = out->edge_m[0][k] * 1e3 + 0.01; /* a camera's view */
        side[n + k] = out->edge2_m[1][k] * 1e3;
    }
    const double *const sides[2] = {side, side + n};
    gls_simulate_csv_info info;
    memset(&info, 0, sizeof info);
    info.schedule_kind = gls_schedule_kind(sch);
    info.q[0] = 1.0;
    info.q[1] = 1.2;
    info.ps_cmh2o[0] = 8.0;
    info.ps_cmh2o[1] = 9.0;
    info.ramp = "linear";
    info.q_asym = 1.0;
    info.duration_s = o.duration_s;
    info.warmup_s = o.warmup_s;
    info.theta = "hard";
    info.observable = GLS_OBSERVABLE_LOWER;
    const char *path = path_of("sim.csv");
    st = gls_simulate_csv_write(path, out, sides, &stats, &p, &info, NULL, &d);
    CHECK(st == GLS_OK, "simulate's CSV is written (%s)", d.message);
    gls_traj *t = NULL;
    if (st == GLS_OK && gls_traj_read(path, &t, &d) == GLS_OK) {
        double e = 0.0;
        for (size_t k = 0; k < n; k++)
            e = fmax(e, fmax(fabs(t->side_m[0][k] * 1e3 - side[k]),
                             fabs(t->side_m[1][k] * 1e3 - side[n + k])));
        CHECK(t->n == n && t->fs_hz == 8000.0 && e <= 0.5e-6 + 1e-12,
              "read back as a trajectory: %zu samples at %g Hz, the sides "
              "within 0.5 nm (%.2g mm)", t->n, t->fs_hz, e);
        const char *obs = gls_traj_meta(t, "observable");
        const char *m1 = gls_traj_meta(t, gls_column_name(GLS_COLUMN_M1_G));
        CHECK(obs && strcmp(obs, "lower") == 0 && m1 &&
                  fabs(strtod(m1, NULL) - p.m1_kg * 1e3) <= 1e-6 &&
                  gls_traj_meta(t, "rk4_steps") && gls_traj_meta(t, "seed"),
              "metadata: observable=%s, the tissue's m1_g=%s, the work",
              obs ? obs : "-", m1 ? m1 : "-");
        gls_traj_free(t);
    } else {
        CHECK(0, "simulate's CSV reads back as a trajectory (%s)", d.message);
    }
    /* The other columns against the output in the file's units. */
    const size_t ne = gls_simulate_csv_columns();
    const char *names[16];
    for (size_t i = 0; i < ne && i < 16; i++)
        names[i] = gls_simulate_csv_column_name(i);
    gls_table *tb = st == GLS_OK ? read_columns(path, names, ne) : NULL;
    if (tb) {
        double *want = malloc(n * sizeof *want);
        const struct {
            gls_column_id id;
            const double *x;
            double scale, tol;
        } cols[] = {
            {GLS_COLUMN_LEFT_LOWER_MM, out->edge_m[0], 1e3, 0.5e-6},
            {GLS_COLUMN_RIGHT_UPPER_MM, out->edge2_m[1], 1e3, 0.5e-6},
            {GLS_COLUMN_AREA1_MM2, out->a1_m2, 1e6, 0.5e-6},
            {GLS_COLUMN_FLOW_ML_PER_S, out->flow_m3_per_s, 1e6, 0.5e-4},
            {GLS_COLUMN_Q, out->q, 1.0, 0.5e-6},
            {GLS_COLUMN_PS_CMH2O, out->ps_pa, 1.0 / GLS_PA_PER_CMH2O, 0.5e-5},
        };
        int ok = want != NULL;
        for (size_t j = 0; ok && j < sizeof cols / sizeof cols[0]; j++) {
            size_t c = 0;
            while (c < ne && strcmp(names[c], gls_column_name(cols[j].id)) != 0)
                c++;
            for (size_t k = 0; k < n; k++)
                want[k] = cols[j].x[k] * cols[j].scale;
            ok &= c < ne && tb->present[c] &&
                  worst(tb, c, want) <= cols[j].tol * (1.0 + 1e-9);
        }
        CHECK(ok, "edges, areas, flow, Q and Ps read back within half their "
                  "printed precision");
        free(want);
        gls_table_free(tb);
    }
    free(side);
    gls_simulate_output_free(out);
    gls_schedule_free(sch);
}

/* invert's fit CSV from a result made by hand. */
static void fit_round_trip(void)
{
    enum { N = 50 };
    double exp[2][N], fit[2][N];
    for (size_t k = 0; k < N; k++) {
        exp[0][k] = 1e-4 * (1.0 + sin(0.3 * (double)k));
        fit[0][k] = 1e-4 * (1.0 + sin(0.3 * (double)k + 0.01));
        exp[1][k] = 0.5 * exp[0][k];
        fit[1][k] = 0.5 * fit[0][k];
    }
    for (int two = 0; two < 2; two++) {
        gls_invert_result r;
        memset(&r, 0, sizeof r);
        r.n = N;
        r.fs_hz = 2000.0;
        r.exp_m = exp[0];
        r.fit_m = fit[0];
        r.correlation = 0.99;
        r.two_sided = two;
        if (two) {
            r.exp_right_m = exp[1];
            r.fit_right_m = fit[1];
        }
        const char *keys[] = {"mm_per_px"}, *values[] = {"0.05"};
        const gls_params_info info = {"rec\nname.csv", two ? "both" : "left",
                                      "fast", 1, keys, values};
        const char *path = path_of(two ? "fit2.csv" : "fit1.csv");
        FILE *fp = fopen(path, "w");
        const gls_status st = fp ? gls_params_fit_write(fp, &r, &info) : GLS_EIO;
        if (fp)
            fclose(fp);
        const size_t nc = gls_params_fit_columns(&r);
        CHECK(st == GLS_OK && nc == (two ? 5u : 3u),
              "the %s fit CSV is written with %zu columns", two ? "two-sided" : "one-sided", nc);
        const char *names[5];
        for (size_t i = 0; i < nc && i < 5; i++)
            names[i] = gls_params_fit_column_name(&r, i);
        gls_table *tb = st == GLS_OK ? read_columns(path, names, nc) : NULL;
        if (!tb)
            continue;
        double t[N], e = 0.0;
        for (size_t k = 0; k < N; k++)
            t[k] = (double)k / 2000.0;
        const double *series[4] = {exp[0], fit[0], exp[1], fit[1]};
        for (size_t i = 1; i < nc; i++) {
            double v[N];
            for (size_t k = 0; k < N; k++)
                v[k] = series[i - 1][k] * 1e3;
            e = fmax(e, worst(tb, i, v));
        }
        const char *src = gls_table_meta(tb, "mm_per_px");
        CHECK(tb->rows == N && worst(tb, 0, t) <= 0.5e-9 && e <= 0.5e-6 + 1e-12 &&
                  src && strcmp(src, "0.05") == 0 && gls_table_meta(tb, "correlation") &&
                  (!two || gls_table_meta(tb, "correlation_right")),
              "times within 0.5 ns, distances within 0.5 nm (%.2g mm), the "
              "carried metadata and correlations read back", e);
        gls_table_free(tb);
    }
    FILE *fp = fopen(path_of("fit_bad.csv"), "w");
    CHECK(fp && gls_params_fit_write(fp, NULL, NULL) == GLS_EINVAL,
          "the fit writer refuses a missing result");
    if (fp)
        fclose(fp);
}

/* measure's CSV from the measures of a synthetic area waveform. */
static void measures_round_trip(void)
{
    enum { N = 2000 };
    const double fs = 10000.0;
    double *area = malloc(3 * N * sizeof *area), *left = area + N, *right = area + 2 * N;
    for (size_t k = 0; k < N; k++) {
        const double ph = fmod(100.0 * (double)k / fs, 1.0);
        area[k] = ph < 0.6 ? sin(M_PI * ph / 0.6) * (2.0 + 0.1 * sin(0.01 * (double)k)) : 0.0;
        left[k] = 0.55 * area[k];
        right[k] = 0.45 * area[k];
    }
    gls_measures_options o = gls_measures_default_options();
    gls_measures_result *r = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_status st = gls_measures_compute(area, left, right, N, fs, &o, &r, &d);
    CHECK(st == GLS_OK && r->n >= 15, "a 100 Hz area waveform gives %zu cycles (%s)",
          r ? r->n : 0, d.message);
    if (st != GLS_OK) {
        free(area);
        return;
    }
    const gls_measures_csv_info info = {"area.csv", "glottal_area_mm2", "l", "r",
                                        fs, o.level, 0.25};
    const char *path = path_of("measures.csv");
    FILE *fp = fopen(path, "w");
    st = fp ? gls_measures_write(fp, r, &info) : GLS_EIO;
    if (fp)
        fclose(fp);
    CHECK(st == GLS_OK, "measure's CSV is written");
    const char *names[3 + GLS_MEASURE_COUNT];
    size_t nc = 0;
    while (nc < 3 + GLS_MEASURE_COUNT && gls_measures_csv_column_name(nc))
        names[nc] = gls_measures_csv_column_name(nc), nc++;
    gls_table *tb = st == GLS_OK ? read_columns(path, names, nc) : NULL;
    if (tb) {
        int ok = tb->rows == r->n && nc == 3 + GLS_MEASURE_COUNT;
        double et = 0.0, ev = 0.0;
        for (size_t i = 0; ok && i < r->n; i++) {
            ok &= cell(tb, i, 0) == (double)(i + 1);
            et = fmax(et, fabs(cell(tb, i, 1) - (r->cycle[i].t_start_s + 0.25)));
            et = fmax(et, fabs(cell(tb, i, 2) - (r->cycle[i].t_end_s + 0.25)));
            for (size_t m = 0; m < GLS_MEASURE_COUNT; m++) {
                const double v = r->cycle[i].value[m], got = cell(tb, i, 3 + m);
                if (!isfinite(v))
                    ok &= isnan(got);
                else
                    ev = fmax(ev, fabs(got - v) / fmax(fabs(v), 1e-300));
            }
        }
        CHECK(ok && et <= 0.5e-9 && ev <= 5e-6,
              "cycles numbered from 1, times (+ t0) within 0.5 ns (%.2g s), "
              "measures within 6 significant digits (%.2g), nan where undefined",
              et, ev);
        CHECK(strcmp(gls_table_meta(tb, "area_column"), "glottal_area_mm2") == 0 &&
                  strcmp(gls_table_meta(tb, "sides"), "l,r") == 0 &&
                  strtod(gls_table_meta(tb, "fs_hz"), NULL) == fs,
              "metadata area_column, sides and fs_hz read back");
        gls_table_free(tb);
    }
    CHECK(gls_measures_area_column(0) && !gls_measures_area_column(3) &&
              gls_measures_side_pair_is_edges(4) && !gls_measures_side_pair_is_edges(0) &&
              !gls_measures_side_column(6, 0) && !gls_measures_side_column(0, 2),
          "measure's input columns: 3 area columns, 6 side pairs, the last two edges");
    gls_measures_free(r);
    free(area);
}

/* analyze's frames and cycles of a sinusoidal trajectory. */
static void signal_round_trip(void)
{
    enum { N = 4000 };
    const double fs = 4000.0;
    double *x = malloc(N * sizeof *x);
    for (size_t k = 0; k < N; k++)
        x[k] = fmax(0.0, sin(2.0 * M_PI * 150.0 * (double)k / fs)) * 0.5;
    gls_signal_options p = gls_signal_default_options();
    gls_signal_workspace *w = NULL;
    gls_signal_track *track = NULL;
    gls_signal_cycles *cyc = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_status st = gls_signal_alloc(&w, fs, N, &p, &d);
    const size_t nf = st == GLS_OK ? gls_signal_frames(w, N) : 0;
    if (st == GLS_OK)
        st = gls_signal_track_alloc(&track, nf);
    if (st == GLS_OK)
        st = gls_signal_cycles_alloc(&cyc, gls_signal_max_cycles(w, N));
    if (st == GLS_OK)
        st = gls_signal_analyze(w, x, N, track, cyc, &d);
    CHECK(st == GLS_OK && nf > 10, "a 150 Hz trajectory is analysed: %zu frames (%s)",
          nf, d.message);
    if (st == GLS_OK) {
        double *t = malloc(nf * sizeof *t);
        for (size_t k = 0; k < nf; k++)
            t[k] = 0.5 + gls_signal_frame_time(w, k);
        gls_signal_csv_info info;
        memset(&info, 0, sizeof info);
        info.source = "traj.csv";
        info.fs_hz = fs;
        info.options = gls_signal_get_options(w);
        info.has_side[0] = 1;
        const gls_signal_frames_table f = {nf, t, {track->f0_hz, NULL},
                                           {track->env, NULL}, track->voiced, 0};
        const char *fpath = path_of("frames.csv"), *cpath = path_of("cycles.csv");
        FILE *fp = fopen(fpath, "w"), *cp = fopen(cpath, "w");
        const gls_signal_cycles *const both[2] = {cyc, NULL};
        gls_status s1 = fp ? gls_signal_frames_write(fp, &f, &info) : GLS_EIO;
        gls_status s2 = cp ? gls_signal_cycles_write(cp, both, 0.5, &info) : GLS_EIO;
        if (fp)
            fclose(fp);
        if (cp)
            fclose(cp);
        CHECK(s1 == GLS_OK && s2 == GLS_OK, "the frames and cycles tables are written");
        const char *fn[6];
        for (size_t i = 0; i < 6; i++)
            fn[i] = gls_signal_frames_column_name(i, 0);
        gls_table *tb = s1 == GLS_OK ? read_columns(fpath, fn, 6) : NULL;
        if (tb) {
            int ok = tb->rows == nf && tb->present[5];
            double ef = 0.0, ee = 0.0;
            for (size_t k = 0; ok && k < nf; k++) {
                ok &= isnan(cell(tb, k, 2)) && isnan(cell(tb, k, 4)); /* no right side */
                ok &= cell(tb, k, 5) == (double)(track->voiced[k] != 0);
                if (isfinite(track->f0_hz[k]))
                    ef = fmax(ef, fabs(cell(tb, k, 1) - track->f0_hz[k]));
                else
                    ok &= isnan(cell(tb, k, 1));
                ee = fmax(ee, fabs(cell(tb, k, 3) - track->env[k]));
            }
            CHECK(ok && worst(tb, 0, t) <= 0.5e-7 && ef <= 0.5e-4 && ee <= 0.5e-6 + 1e-12,
                  "frames: times within 0.5e-7 s, f0 within 0.5e-4 Hz (%.2g), "
                  "envelope within 0.5e-6 (%.2g), nan for the missing side, voiced flags",
                  ef, ee);
            CHECK(strcmp(gls_table_meta(tb, "sides"), "left") == 0 &&
                      strcmp(gls_table_meta(tb, "unit"), "mm") == 0 &&
                      strtod(gls_table_meta(tb, "fs_hz"), NULL) == fs,
                  "frames' metadata sides, unit and fs_hz read back");
            gls_table_free(tb);
        }
        const char *cn[6];
        for (size_t i = 0; i < 6; i++)
            cn[i] = gls_signal_cycles_column_name(i, 0);
        /* side (column 2) is text: not read as a number */
        const char *cnum[5] = {cn[0], cn[1], cn[3], cn[4], cn[5]};
        tb = s2 == GLS_OK ? read_columns(cpath, cnum, 5) : NULL;
        if (tb) {
            size_t voiced = 0;
            double e = 0.0;
            for (size_t i = 0; i < cyc->n; i++) {
                if (!cyc->c[i].voiced || voiced >= tb->rows)
                    continue;
                e = fmax(e, fabs(cell(tb, voiced, 0) - (0.5 + cyc->c[i].start_s)) / 0.5e-7);
                e = fmax(e, fabs(cell(tb, voiced, 2) - cyc->c[i].f0_hz) / 0.5e-4);
                e = fmax(e, fabs(cell(tb, voiced, 3) - cyc->c[i].peak) / 0.5e-6);
                e = fmax(e, fabs(cell(tb, voiced, 4) - cyc->c[i].open_quotient) / 0.5e-4);
                voiced++;
            }
            CHECK(voiced == tb->rows && voiced > 20 && e <= 1.0 + 1e-6,
                  "cycles: the %zu voiced ones, times, f0, peak and open "
                  "quotient within half their printed precision", voiced);
            gls_table_free(tb);
        }
        free(t);
    }
    CHECK(strcmp(gls_signal_frames_column_name(3, 1), "env_left_fs") == 0 &&
              strcmp(gls_signal_cycles_column_name(5, 1), "contact_quotient") == 0 &&
              gls_signal_frames_column_name(6, 0) == NULL,
          "an audio signal's envelope is in full scale, its quotient the contact quotient");
    gls_signal_cycles_free(cyc);
    gls_signal_track_free(track);
    gls_signal_free(w);
    free(x);
}

/* A trajectory without a side is written only in pixels. */
static void pixels_only(void)
{
    gls_traj *t = NULL;
    if (gls_traj_alloc(&t, 4, 100.0, 1, 0) != GLS_OK)
        return;
    double *keep = t->side_m[0];
    t->side_m[0] = NULL;
    const double v[4] = {1, 2, 3, 4};
    const gls_traj_column col = {"left_px", v, "%.3f"};
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_traj_write_columns(path_of("noside.csv"), t, NULL, 0, &col, 1, NULL, &d) ==
              GLS_EINVAL,
          "no side and no units=px: refused (%s)", d.message);
    const char *units[] = {"units=px"};
    CHECK(gls_traj_write_columns(path_of("px.csv"), t, units, 1, &col, 1, NULL, &d) == GLS_OK,
          "no side with units=px: written (%s)", d.message);
    t->side_m[0] = keep;
    gls_traj_free(t);
}

int main(void)
{
    if (!mkdtemp(tmp)) {
        perror("mkdtemp");
        return 1;
    }
    names_once();
    extract_round_trip();
    simulate_round_trip();
    fit_round_trip();
    measures_round_trip();
    signal_round_trip();
    pixels_only();
    const char *files[] = {"extract_mm.csv", "extract_px.csv", "sim.csv", "fit1.csv",
                           "fit2.csv", "fit_bad.csv", "measures.csv", "frames.csv",
                           "cycles.csv", "px.csv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        unlink(path_of(files[i]));
    rmdir(tmp);
    return tu_finish();
}
