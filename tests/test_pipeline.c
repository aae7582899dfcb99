/* The stages as library calls (glissando/pipeline.h): each writes what it
 * should and says its notes as data, refuses options of another size and
 * bad data with a diagnostic that names no command-line option, and
 * leaves no output behind when it fails. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "glissando/pipeline.h"
#include "testutil.h"

static char dir[256];

static const char *at(char *buf, const char *name)
{
    snprintf(buf, 512, "%s/%s", dir, name);
    return buf;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* The codes of l from i on, as "a,b,". */
static void codes(const gls_warning_list *l, size_t i, char *buf, size_t cap)
{
    buf[0] = '\0';
    for (; i < gls_warning_list_count(l); i++) {
        const size_t n = strlen(buf);
        snprintf(buf + n, cap - n, "%s,", gls_warning_name(gls_warning_list_get(l, i)->code));
    }
}

static void test_measure(const char *traj)
{
    char csv[512], json[512], bad[512], codes_[256];
    gls_warning_list *w = gls_warning_list_alloc();
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_measure_options o = gls_pipeline_measure_default_options();
    gls_status st = gls_pipeline_measure(traj, &o, at(csv, "m.csv"), at(json, "m.json"), w,
                                         &diag);
    CHECK(st == GLS_OK && exists(csv) && exists(json), "measure: the CSV and the JSON (%s)",
          diag.message);
    codes(w, 0, codes_, sizeof codes_);
    CHECK(strcmp(codes_, "jitter,") == 0,
          "a glide's jitter is said as a note, as data: %s", codes_);

    o.struct_size--;
    st = gls_pipeline_measure(traj, &o, at(bad, "b.csv"), NULL, w, &diag);
    CHECK(st == GLS_EINVAL && !exists(bad), "options of another size refused, nothing written");
    o = gls_pipeline_measure_default_options();
    o.level = 0.7;
    st = gls_pipeline_measure(traj, &o, bad, NULL, w, &diag);
    CHECK(st == GLS_ERANGE && !exists(bad), "a level outside [0, 0.5) refused");

    char nocol[512];
    FILE *fp = fopen(at(nocol, "nocol.csv"), "w");
    fputs("time_s,foo\n0,1\n0.001,2\n0.002,3\n0.003,4\n", fp);
    fclose(fp);
    gls_diag_clear(&diag);
    o = gls_pipeline_measure_default_options();
    st = gls_pipeline_measure(nocol, &o, bad, NULL, w, &diag);
    CHECK(st == GLS_EFORMAT && strstr(diag.message, "no area column") &&
              !strstr(diag.message, "--") && !exists(bad),
          "no area column: GLS_EFORMAT, the library names no option: '%s'", diag.message);
    gls_diag_clear(&diag);
    st = gls_pipeline_measure(traj, &o, "/nonexistent-dir/m.csv", NULL, w, &diag);
    CHECK(st != GLS_OK && strcmp(diag.file, "/nonexistent-dir/m.csv") == 0,
          "an output that cannot be made: its file in the diagnostic (%s)", diag.message);
    gls_warning_list_free(w);
}

/* A GIE_segdata file of frames frames: rows 80-175 open, each fold's
 * edge moving about the centre column at 200 Hz (10000 fps). */
static void write_contours(const char *path, size_t frames)
{
    FILE *fp = fopen(path, "w");
    fputs("# synthetic contours\n", fp);
    for (size_t k = 0; k < frames; k++) {
        const double half = 4.0 + 3.0 * sin(2.0 * M_PI * 200.0 * (double)k / 10000.0);
        for (int s = 0; s < 2; s++) {
            for (int row = 0; row < 256; row++) {
                const int open = row >= 80 && row < 176 && half > 0.5;
                const int x = open ? (int)lrint(128.0 + (s ? half : -half)) : 0;
                fprintf(fp, row ? " %d" : "%d", x);
            }
            fputc('\n', fp);
        }
    }
    fclose(fp);
}

static void test_contours(void)
{
    char in[512], out[512], out2[512], plain[512], codes_[256];
    write_contours(at(in, "clip_segdata.txt"), 150);
    CHECK(gls_pipeline_contours_fps_from_name(in) == 10000.0 &&
              gls_pipeline_contours_fps_from_name("a/b_pre_segdata.txt") == 8000.0 &&
              gls_pipeline_contours_fps_from_name("clip.txt") == 0.0,
          "the frame rate from the GIE_segdata naming");
    gls_warning_list *w = gls_warning_list_alloc();
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_contours_options o = gls_pipeline_contours_default_options();
    gls_status st = gls_pipeline_import_contours(in, &o, at(out, "c.csv"), w, &diag);
    codes(w, 0, codes_, sizeof codes_);
    CHECK(st == GLS_OK && exists(out), "contours to a trajectory (%s)", diag.message);
    CHECK(strcmp(codes_, "fps_assumed,calibration_assumed,") == 0 &&
              strstr(gls_warning_list_get(w, 0)->message, "the frame rate not given"),
          "what was assumed, said as notes in the library's words: %s", codes_);
    o.fps_hz = 10000.0;
    o.mm_per_px = 0.05;
    const size_t n = gls_warning_list_count(w);
    st = gls_pipeline_import_contours(in, &o, at(out2, "c2.csv"), w, &diag);
    CHECK(st == GLS_OK && gls_warning_list_count(w) == n, "given, nothing assumed to say");
    write_contours(at(plain, "plain.txt"), 20);
    o = gls_pipeline_contours_default_options();
    gls_diag_clear(&diag);
    st = gls_pipeline_import_contours(plain, &o, at(out2, "c3.csv"), w, &diag);
    CHECK(st == GLS_ERANGE && !exists(out2) && !strstr(diag.message, "--"),
          "no frame rate known: refused, nothing written: '%s'", diag.message);
    o.struct_size = 0;
    CHECK(gls_pipeline_import_contours(in, &o, out2, w, &diag) == GLS_EINVAL,
          "options of another size refused");
    gls_warning_list_free(w);
}

static void test_invert(const char *traj)
{
    char params[512], sum[512], obs[512];
    gls_warning_list *w = gls_warning_list_alloc();
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_invert_options o = gls_pipeline_invert_default_options();
    gls_pipeline_invert_run_result r;
    gls_status st = gls_pipeline_invert_run(traj, &o, &r, w, &diag);
    CHECK(st == GLS_OK && r.result && r.recording && r.failed == GLS_PIPELINE_INVERT_NONE &&
              r.post_fit <= gls_warning_list_count(w),
          "invert: the result, the recording and the warnings (%s)", diag.message);
    const gls_pipeline_invert_outputs out = {at(params, "p.csv"), NULL, at(sum, "s.json"),
                                             NULL, NULL, traj,
                                             gls_invert_side_name(r.fitted), o.method,
                                             r.recording, w, 0, NULL, 0};
    if (st == GLS_OK)
        st = gls_pipeline_invert_write_tables(r.result, &out, NULL, &diag);
    char *text = NULL;
    FILE *fp = fopen(sum, "r");
    char buf[65536] = "";
    if (fp) {
        buf[fread(buf, 1, sizeof buf - 1, fp)] = '\0';
        fclose(fp);
        text = strstr(buf, "\"warnings\":");
    }
    CHECK(st == GLS_OK && exists(params) && text, "the tables, the summary with its warnings");
    gls_pipeline_invert_clear(&r);
    CHECK(r.result == NULL && r.recording == NULL, "cleared");

    fp = fopen(at(obs, "obs.csv"), "w");
    fputs("# observable=weird\ntime_s,left_mm,right_mm\n0,0.1,0.1\n0.001,0.2,0.2\n", fp);
    fclose(fp);
    gls_diag_clear(&diag);
    st = gls_pipeline_invert_run(obs, &o, &r, w, &diag);
    CHECK(st == GLS_EFORMAT && r.failed == GLS_PIPELINE_INVERT_OBSERVABLE &&
              !strstr(diag.message, "--"),
          "an unknown stated observable: refused, no option named: '%s'", diag.message);
    gls_pipeline_invert_clear(&r);
    st = gls_pipeline_invert_run("/nonexistent.csv", &o, &r, w, &diag);
    CHECK(st != GLS_OK && r.failed == GLS_PIPELINE_INVERT_READ, "a missing file: READ");
    gls_pipeline_invert_clear(&r);
    o.struct_size = 1;
    CHECK(gls_pipeline_invert_run(traj, &o, &r, w, &diag) == GLS_EINVAL,
          "options of another size refused");
    gls_pipeline_invert_clear(&r);
    gls_warning_list_free(w);
}

static void test_extract(const char *video)
{
    char traj[512], pvg[512], bad[512], empty[512];
    gls_warning_list *w = gls_warning_list_alloc();
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_pipeline_extract_options o = gls_pipeline_extract_default_options();
    o.video = video;
    o.fps_hz = 4000.0;
    o.mm_per_px = 0.05;
    o.trajectory = at(traj, "x.csv");
    o.pvg = at(pvg, "pvg.csv");
    gls_pipeline_extract_result r;
    gls_status st = gls_pipeline_extract(&o, &r, w, &diag);
    CHECK(st == GLS_OK && exists(traj) && exists(pvg) && r.failed == GLS_PIPELINE_EXTRACT_NONE,
          "extract: the trajectory and the phonovibrogram (%s)", diag.message);
    CHECK(r.frames > 2 && r.width > 0 && r.fps_hz == 4000.0 &&
              strcmp(r.fps_source, "given") == 0 && r.geometry.length_px > 0.0 &&
              !r.have_agreement,
          "what was found: %zu frames %zux%zu, %g fps (%s)", r.frames, r.width, r.height,
          r.fps_hz, r.fps_source ? r.fps_source : "?");

    o.trajectory = at(bad, "bad.csv");
    o.pvg = NULL;
    o.struct_size--;
    st = gls_pipeline_extract(&o, &r, w, &diag);
    CHECK(st == GLS_EINVAL && !exists(bad), "options of another size refused, nothing written");
    o = gls_pipeline_extract_default_options();
    o.video = video;
    st = gls_pipeline_extract(&o, &r, w, &diag);
    CHECK(st == GLS_EINVAL, "no trajectory to write: refused");
    o.trajectory = bad;
    o.glottis.have_roi = 1;
    o.glottis.roi_w = o.glottis.roi_h = 4;
    gls_diag_clear(&diag);
    st = gls_pipeline_extract(&o, &r, w, &diag);
    CHECK(st != GLS_OK && r.failed == GLS_PIPELINE_EXTRACT_OPTIONS && !exists(bad),
          "a ROI that does not fit the frames: OPTIONS, nothing written: '%s'", diag.message);
    o.glottis = gls_glottis_default_options();
    o.masks = at(empty, "nomasks");
    mkdir(empty, 0755);
    gls_diag_clear(&diag);
    st = gls_pipeline_extract(&o, &r, w, &diag);
    CHECK(st != GLS_OK && r.failed == GLS_PIPELINE_EXTRACT_INPUT && !exists(bad) &&
              strcmp(diag.file, empty) == 0 && !strstr(diag.message, "--"),
          "a folder without masks: INPUT, its file named, no option named: '%s'",
          diag.message);
    o.masks = NULL;
    o.video = "/nonexistent.mkv";
    st = gls_pipeline_extract(&o, &r, w, &diag);
    CHECK(st != GLS_OK && r.failed == GLS_PIPELINE_EXTRACT_INPUT, "a missing video: INPUT");
    gls_warning_list_free(w);
}

/* What the caller of gls_pipeline_run hears: each stage once, in order,
 * with its range of the warnings. */
typedef struct {
    char stages[128];
    size_t last_to;
    int ranges_follow; /* each stage's warnings begin where the last's end */
    int fit_seen;
} heard;

static void on_stage(void *ctx, const gls_pipeline_event *e)
{
    heard *h = ctx;
    const size_t n = strlen(h->stages);
    snprintf(h->stages + n, sizeof h->stages - n, "%s%s", n ? "," : "",
             gls_pipeline_stage_name(e->stage));
    if (e->from != h->last_to || e->to < e->from)
        h->ranges_follow = 0;
    h->last_to = e->to;
    if (e->stage == GLS_PIPELINE_STAGE_INVERT && e->invert && e->invert->result)
        h->fit_seen = 1;
}

static void on_fit(void *ctx, const gls_invert_result *r, gls_warning_list *w)
{
    (void)ctx;
    gls_warning_list_add(w, GLS_WARNING_TEST, 0.0, (double)r->n / r->fs_hz, "the fit",
                         0.0, (double)r->n / r->fs_hz);
}

static void test_run(const char *traj, const char *video)
{
    char out[512], path[600];
    at(out, "run");
    mkdir(out, 0777);
    heard h = {"", 0, 1, 0};
    gls_pipeline_options o = gls_pipeline_default_options();
    o.input.input = traj;
    o.input.kind = gls_pipeline_kind_of(traj);
    o.dir = out;
    o.on_stage = on_stage;
    o.on_fit = on_fit;
    o.ctx = &h;
    gls_pipeline_result r;
    gls_status st = gls_pipeline_run(&o, &r);
    CHECK(st == GLS_OK && r.failed == GLS_PIPELINE_STAGE_NONE, "a trajectory: every stage (%s)",
          r.diag.message);
    CHECK(strcmp(h.stages, "input,invert,measure,report") == 0 && h.ranges_follow && h.fit_seen,
          "told each stage once, in order, the warnings' ranges following (%s)", h.stages);
    const char *files[] = {"params.csv", "fit.csv", "invert.json", "measures.csv",
                           "measures.json", "report.pdf", "figures/fit.png"};
    int all = 1;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", out, files[i]);
        all &= exists(path);
    }
    snprintf(path, sizeof path, "%s/traj.csv", out);
    CHECK(all && !exists(path), "its folder holds the stages' files (the trajectory is read "
          "where it is)");
    char codes_[256];
    codes(r.warnings, 0, codes_, sizeof codes_);
    CHECK(strncmp(codes_, "test,", 5) == 0, "the caller's judgement of the fit is the "
          "run's (%s)", codes_);
    snprintf(path, sizeof path, "%s/invert.json", out);
    FILE *fp = fopen(path, "r");
    char text[65536] = "";
    if (fp) {
        text[fread(text, 1, sizeof text - 1, fp)] = '\0';
        fclose(fp);
    }
    CHECK(strstr(text, "\"code\":\t\"test\"") && !strstr(text, "elapsed_s"),
          "and the summary's, which leaves out the time the fit took");
    gls_pipeline_clear(&r);
    CHECK(r.all == NULL && r.warnings == NULL, "cleared");

    /* A video through extract; masks of nothing: the extract stage fails. */
    gls_pipeline_options v = gls_pipeline_default_options();
    v.input.input = video;
    v.input.kind = gls_pipeline_kind_of(video);
    v.input.fps = 4000.0;
    v.input.mm_per_px = 0.05;
    at(out, "runv");
    mkdir(out, 0777);
    v.dir = out;
    st = gls_pipeline_run(&v, &r);
    snprintf(path, sizeof path, "%s/kymogram.png", out);
    CHECK(st == GLS_OK && exists(path), "a video: extracted, inverted, reported (%s)",
          r.diag.message);
    CHECK(strcmp(r.trajectory + strlen(r.trajectory) - 8, "traj.csv") == 0,
          "its trajectory in the folder");
    gls_pipeline_clear(&r);

    v.input.input = "/nonexistent/clip.mp4";
    st = gls_pipeline_run(&v, &r);
    CHECK(st != GLS_OK && r.failed == GLS_PIPELINE_STAGE_INPUT &&
          strstr(r.diag.message, "/nonexistent/clip.mp4") && !strstr(r.diag.message, "--"),
          "a missing input: the input stage, named (%s)", r.diag.message);
    gls_pipeline_clear(&r);
    at(path, "bad.csv");
    fp = fopen(path, "w");
    if (fp) {
        fputs("time_s,left_mm\n0,abc\n", fp);
        fclose(fp);
    }
    o.input.input = path;
    o.input.kind = gls_pipeline_kind_of(path);
    at(out, "runbad");
    mkdir(out, 0777);
    o.dir = out;
    h = (heard){"", 0, 1, 0};
    st = gls_pipeline_run(&o, &r);
    snprintf(text, sizeof text, "%s/report.pdf", out);
    CHECK(st == GLS_EFORMAT && r.failed == GLS_PIPELINE_STAGE_INVERT && r.diag.line == 2 &&
          strcmp(h.stages, "input,invert") == 0 && !exists(text),
          "a malformed trajectory: the invert stage fails, the run ends there (%s: %s)",
          h.stages, r.diag.message);
    gls_pipeline_clear(&r);
    o.struct_size--;
    CHECK(gls_pipeline_run(&o, &r) == GLS_EINVAL && strstr(r.diag.message, "another version"),
          "options of another size refused");
    gls_pipeline_clear(&r);
}

int main(void)
{
    tu_tmpdir_make(dir, sizeof dir, "test_pipeline");
    char traj[512], cmd[1400];
    snprintf(cmd, sizeof cmd, "'%s' simulate --duration 0.2 --q 1:1.3 --ps 8:10 -o '%s' "
             ">/dev/null 2>&1", GLS_CLI, at(traj, "sim.csv"));
    CHECK(system(cmd) == 0 && exists(traj), "a simulated glide to measure and invert");
    test_measure(traj);
    test_contours();
    test_invert(traj);
    char video[512];
    snprintf(cmd, sizeof cmd, "'%s' render '%s' -o '%s' >/dev/null 2>&1", GLS_CLI, traj,
             at(video, "v.mkv"));
    CHECK(system(cmd) == 0 && exists(video), "a rendered clip to extract");
    test_extract(video);
    test_run(traj, video);
    tu_tmpdir_remove(dir);
    return tu_finish();
}
