/* Contour import: synthetic clips with a known midline (vertical, tilted,
 * with stray rows), glottal length and openings give back exactly those;
 * sides are recognised by position; every malformed file is refused with
 * its line; and the six real clips give non-negative trajectories whose
 * glottal width repeats with the period the data README states (measured
 * here by an autocorrelation of our own). */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "glissando/contours.h"
#include "testutil.h"

enum { ROWS = GLS_CONTOUR_ROWS, FRAMES = 30 };

static int L[FRAMES][ROWS], R[FRAMES][ROWS];

static char tmpdir[] = "/tmp/test_contours_XXXXXX";

/* Writes L and R (frames of them) to name in tmpdir, the lines in the
 * file's order unless swap; returns the path (static buffer). */
static const char *write_clip(const char *name, size_t frames, int swap)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *fp = fopen(path, "w");
    if (!fp)
        return path;
    fputs("# synthetic: left then right contour per frame\n", fp);
    for (size_t f = 0; f < frames; f++) {
        for (int line = 0; line < 2; line++) {
            int(*x)[ROWS] = (line == 0) != (swap != 0) ? L : R;
            for (int r = 0; r < ROWS; r++)
                fprintf(fp, r ? " %d" : "%d", x[f][r]);
            fputc('\n', fp);
        }
    }
    fclose(fp);
    return path;
}

/* Opening of frame f in px: a cycle of 10 frames, closed for 3 of them. */
static int width_px(size_t f)
{
    static const int w[10] = {0, 2, 5, 8, 10, 8, 5, 2, 0, 0};
    return w[f % 10];
}

static gls_traj *import(const char *path, gls_contour_geometry *g)
{
    gls_contours *c = NULL;
    gls_traj *t = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_status st = gls_contours_read(path, &c, &d);
    if (st == GLS_OK)
        st = gls_contours_to_traj(c, 4000.0, 0.1, &t, g, &d);
    if (st != GLS_OK)
        printf("  import %s: %s: %s:%zu %s\n", path, gls_strerror(st), d.file,
               d.line, d.message);
    gls_contours_free(c);
    return t;
}

static void vertical(void)
{
    /* Midline x = 120, glottis rows 60..179 (medial third 100..139). A
     * speck at row 50 in one frame must not count towards the length. */
    memset(L, 0, sizeof L);
    memset(R, 0, sizeof R);
    for (size_t f = 0; f < FRAMES; f++) {
        const int w = width_px(f);
        for (int r = 60; r < 180 && w > 0; r++) {
            L[f][r] = 120 - w;
            R[f][r] = 120 + w;
        }
    }
    L[3][50] = 119;
    R[3][50] = 121;
    /* Frame 4: half the medial third closed (a zipper-like closure). */
    for (int r = 120; r < 140; r++)
        L[4][r] = R[4][r] = 0;
    /* Frame 5: edges crossed past the midline (the centre stays), which
     * counts as touching. */
    for (int r = 100; r < 140; r++) {
        L[5][r] = 125;
        R[5][r] = 115;
    }
    gls_contour_geometry g;
    gls_traj *t = import(write_clip("vertical_segdata.txt", FRAMES, 0), &g);
    CHECK(t != NULL, "vertical clip imports");
    if (!t)
        return;
    CHECK(fabs(g.midline_a_px - 120.0) < 1e-9 && fabs(g.midline_b) < 1e-12,
          "midline x = %.12g + %.3g row (want 120 + 0 row)", g.midline_a_px,
          g.midline_b);
    CHECK(g.first_row == 60 && g.last_row == 179 && g.medial_first_row == 100 &&
              g.medial_last_row == 139,
          "glottis rows %zu..%zu, medial %zu..%zu (want 60..179, 100..139; "
          "the one-frame speck at row 50 ignored)", g.first_row, g.last_row,
          g.medial_first_row, g.medial_last_row);
    CHECK(!g.swapped && g.first_line_left_fraction > 0.98,
          "first line is the image's left fold (%.4f of open cells)",
          g.first_line_left_fraction);
    int exact = t->n == FRAMES && t->fs_hz == 4000.0;
    for (size_t f = 0; f < FRAMES && exact; f++) {
        double wl = width_px(f), wr = wl;
        if (f == 4)
            wl = wr = 0.5 * wl;
        if (f == 5)
            wl = wr = 0.0;
        /* 0.1 mm per px, in m. */
        exact &= fabs(t->side_m[0][f] - wl * 1e-4) < 1e-15 &&
                 fabs(t->side_m[1][f] - wr * 1e-4) < 1e-15;
    }
    CHECK(exact, "distances = opening x 0.1 mm, half where half the medial "
          "third is closed, 0 where closed or crossed");
    const char *rows = gls_traj_meta(t, "medial_rows");
    CHECK(rows && strcmp(rows, "100-139") == 0 &&
              gls_traj_meta(t, "midline_a_px") &&
              gls_traj_meta(t, "mm_per_px"),
          "metadata record the geometry (medial_rows=%s)", rows ? rows : "-");
    gls_traj_free(t);

    /* The same clip with the two lines of every frame exchanged. */
    t = import(write_clip("swapped.txt", FRAMES, 1), &g);
    CHECK(t && g.swapped && g.first_line_left_fraction < 0.02 &&
              fabs(t->side_m[0][3] - 8e-4) < 1e-15 &&
              fabs(t->side_m[1][3] - 8e-4) < 1e-15 &&
              t->side_m[0][5] == 0.0 && t->side_m[1][5] == 0.0,
          "lines in the other order are recognised (left is still the image's "
          "left)");
    gls_traj_free(t);

    /* Stray rows: 5 rows whose centre sits 20 px off in every open frame.
     * Least squares would move the line by about a pixel; the robust fit
     * must stay within 0.1 px. */
    for (size_t f = 0; f < FRAMES; f++)
        for (int r = 150; r < 155; r++)
            if (L[f][r] > 0) {
                L[f][r] += 20;
                R[f][r] += 20;
            }
    t = import(write_clip("stray.txt", FRAMES, 0), &g);
    double worst = 0.0;
    for (int r = 60; r < 180; r++)
        worst = fmax(worst, fabs(g.midline_a_px + g.midline_b * r - 120.0));
    CHECK(t && worst < 0.1, "stray rows move the midline by at most %.3g px",
          worst);
    gls_traj_free(t);
}

static void tilted(void)
{
    /* Midline x = 40 + 0.5 row, edges at floor(mid - w) and ceil(mid + w):
     * centres exactly on the line, distances w on even rows and w + 0.5 on
     * odd rows, perpendicular factor cos(atan 0.5) = 2 / sqrt(5). */
    memset(L, 0, sizeof L);
    memset(R, 0, sizeof R);
    for (size_t f = 0; f < FRAMES; f++) {
        const int w = width_px(f);
        for (int r = 30; r < 150 && w > 0; r++) {
            const double mid = 40.0 + 0.5 * r;
            L[f][r] = (int)floor(mid - w);
            R[f][r] = (int)ceil(mid + w);
        }
    }
    gls_contour_geometry g;
    gls_traj *t = import(write_clip("tilted.txt", FRAMES, 0), &g);
    CHECK(t != NULL, "tilted clip imports");
    if (!t)
        return;
    CHECK(fabs(g.midline_a_px - 40.0) < 1e-9 && fabs(g.midline_b - 0.5) < 1e-12,
          "tilted midline x = %.12g + %.12g row (want 40 + 0.5 row)",
          g.midline_a_px, g.midline_b);
    CHECK(g.medial_first_row == 70 && g.medial_last_row == 109,
          "medial rows %zu..%zu (want 70..109)", g.medial_first_row,
          g.medial_last_row);
    const double c = 2.0 / sqrt(5.0);
    double worst = 0.0;
    for (size_t f = 0; f < FRAMES; f++) {
        const int w = width_px(f);
        /* 40 medial rows, 20 of them odd. */
        const double want = w > 0 ? (w + 0.25) * c * 1e-4 : 0.0;
        worst = fmax(worst, fabs(t->side_m[0][f] - want));
        worst = fmax(worst, fabs(t->side_m[1][f] - want));
    }
    CHECK(worst < 1e-15, "distances perpendicular to the tilted midline "
          "(max error %.2g m)", worst);
    gls_traj_free(t);

    memset(L, 0, sizeof L);
    memset(R, 0, sizeof R);
    const char *path = write_clip("closed.txt", FRAMES, 0);
    gls_contours *cl = NULL;
    gls_traj *tt = NULL;
    gls_diag d;
    gls_diag_clear(&d);
    gls_status st = gls_contours_read(path, &cl, &d);
    if (st == GLS_OK)
        st = gls_contours_to_traj(cl, 4000.0, 0.1, &tt, NULL, &d);
    CHECK(st == GLS_ENODATA && tt == NULL && strstr(d.message, "never open"),
          "a clip that never opens: %s", d.message);
    if (cl) {
        CHECK(gls_contours_to_traj(cl, 0.0, 0.1, &tt, NULL, &d) == GLS_EINVAL &&
                  gls_contours_to_traj(cl, 4000.0, NAN, &tt, NULL, &d) ==
                      GLS_EINVAL,
              "bad frame rate or pixel size refused");
    }
    gls_contours_free(cl);
}

/* Writes text to name in tmpdir and expects the reader to refuse it. */
static void expect_bad(const char *name, const char *text, gls_status want,
                       size_t want_line, const char *words)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *fp = fopen(path, "w");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
    gls_contours *c = (gls_contours *)1;
    gls_diag d;
    gls_diag_clear(&d);
    const gls_status st = gls_contours_read(path, &c, &d);
    CHECK(st == want && c == NULL && d.line == want_line &&
              strcmp(d.file, path) == 0 && strstr(d.message, words),
          "%s: %s at line %zu (want %zu): %s", name, gls_strerror(st), d.line,
          want_line, d.message);
    unlink(path);
}

static void bad_files(void)
{
    char zeros[ROWS * 2 + 2], z255[ROWS * 2 + 2], z257[ROWS * 2 + 4];
    size_t k = 0;
    for (int r = 0; r < ROWS; r++) {
        zeros[k++] = r ? ' ' : '0';
        if (r)
            zeros[k++] = '0';
    }
    zeros[k++] = '\n';
    zeros[k] = '\0';
    memcpy(z255, zeros + 2, sizeof zeros - 2); /* one value fewer */
    snprintf(z257, sizeof z257, "0 %s", zeros);
    char text[8192];

    gls_contours *c = (gls_contours *)1;
    gls_diag d;
    gls_diag_clear(&d);
    CHECK(gls_contours_read("/nonexistent/x_segdata.txt", &c, &d) == GLS_EIO &&
              c == NULL && strstr(d.message, "cannot open"),
          "missing file: %s", d.message);
    snprintf(text, sizeof text, "# c\n%s%s%s", zeros, zeros, zeros);
    expect_bad("odd.txt", text, GLS_EFORMAT, 4, "odd number of contour lines");
    snprintf(text, sizeof text, "# c\n%s%s%s%s", zeros, zeros, z255, zeros);
    expect_bad("short.txt", text, GLS_EFORMAT, 4, "255 values");
    snprintf(text, sizeof text, "# c\n%s%s", z257, zeros);
    expect_bad("long.txt", text, GLS_EFORMAT, 2, "more than 256");
    snprintf(text, sizeof text, "# c\n%s%s%s12a%s", zeros, zeros, zeros,
             zeros + 1);
    expect_bad("token.txt", text, GLS_EFORMAT, 5, "'12a' is not a whole");
    snprintf(text, sizeof text, "# c\n%s%s%s1.5%s", zeros, zeros, zeros,
             zeros + 1);
    expect_bad("float.txt", text, GLS_EFORMAT, 5, "'1.5' is not a whole");
    snprintf(text, sizeof text, "# c\n-3%s%s", zeros + 1, zeros);
    expect_bad("negative.txt", text, GLS_EFORMAT, 2, "negative");
    snprintf(text, sizeof text, "# c\n99999999999999999999%s%s", zeros + 1,
             zeros);
    expect_bad("huge.txt", text, GLS_EFORMAT, 2, "larger than any image");
    snprintf(text, sizeof text, "# c\n%s%s", zeros, zeros);
    expect_bad("one_frame.txt", text, GLS_ENODATA, 3, "1 frame");
    expect_bad("empty.txt", "", GLS_ENODATA, 0, "0 frames");
    expect_bad("control.txt", "# c\n\x01\x02", GLS_EFORMAT, 2,
               "'?" "?' is not a whole number");
    char bin[16] = {'#', ' ', 'c', '\n', '1', 0, '2', '\n'};
    char path[1024];
    snprintf(path, sizeof path, "%s/nul.txt", tmpdir);
    FILE *fp = fopen(path, "wb");
    if (fp) {
        fwrite(bin, 1, 8, fp);
        fclose(fp);
    }
    c = (gls_contours *)1;
    CHECK(gls_contours_read(path, &c, &d) == GLS_EFORMAT && d.line == 2 &&
              strstr(d.message, "binary"),
          "NUL byte: %s", d.message);
    unlink(path);
    /* CRLF line ends and blank lines are fine. */
    snprintf(path, sizeof path, "%s/crlf.txt", tmpdir);
    fp = fopen(path, "w");
    if (fp) {
        fputs("# c\r\n", fp);
        for (int i = 0; i < 4; i++) {
            zeros[strlen(zeros) - 1] = '\0';
            fprintf(fp, "%s\r\n\r\n", zeros);
            strcat(zeros, "\n");
        }
        fclose(fp);
    }
    c = NULL;
    CHECK(gls_contours_read(path, &c, &d) == GLS_OK && c->frames == 2 &&
              strcmp(c->comment, " c") == 0,
          "CRLF and blank lines accepted: %s", c ? "2 frames" : d.message);
    gls_contours_free(c);
    unlink(path);
}

/* Period (frames) of x by autocorrelation: the lag in [first zero
 * crossing, n/2] where the (biased, so that the first period wins over its
 * multiples) autocorrelation of x minus its mean is largest. */
static size_t ac_period(const double *x, size_t n)
{
    double mean = 0.0, e = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += x[i] / (double)n;
    for (size_t i = 0; i < n; i++)
        e += (x[i] - mean) * (x[i] - mean);
    size_t best = 0;
    double best_r = -2.0;
    int crossed = 0;
    for (size_t lag = 1; lag <= n / 2; lag++) {
        double r = 0.0;
        for (size_t i = 0; i + lag < n; i++)
            r += (x[i] - mean) * (x[i + lag] - mean);
        r /= e;
        crossed |= r < 0.0;
        if (crossed && r > best_r) {
            best_r = r;
            best = lag;
        }
    }
    return best;
}

static void real_clips(void)
{
    static const struct {
        const char *name;
        double fps;
        size_t period; /* data README; 0: not stated */
    } clips[] = {
        {"FN003_segdata.txt", 10000, 43},     {"FN007_segdata.txt", 10000, 43},
        {"FD003_pre_segdata.txt", 8000, 34},  {"FP016_segdata.txt", 10000, 37},
        {"MN003_adapt_segdata.txt", 8000, 54}, {"FP005_naso_segdata.txt", 10000, 0},
    };
    for (size_t i = 0; i < sizeof clips / sizeof clips[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/contours/%s", GLS_SHARED_DATA,
                 clips[i].name);
        if (!tu_have_real(path, clips[i].name))
            continue;
        gls_contours *c = NULL;
        gls_traj *t = NULL;
        gls_contour_geometry g;
        gls_diag d;
        gls_diag_clear(&d);
        gls_status st = gls_contours_read(path, &c, &d);
        if (st == GLS_OK)
            st = gls_contours_to_traj(c, clips[i].fps, 0.1, &t, &g, &d);
        CHECK(st == GLS_OK, "%s imports (%s %s)", clips[i].name,
              gls_strerror(st), d.message);
        if (st != GLS_OK) {
            gls_contours_free(c);
            continue;
        }
        double lo = INFINITY, hi = 0.0, peak = 0.0;
        double *w = malloc(t->n * sizeof *w);
        for (size_t k = 0; k < t->n; k++) {
            lo = fmin(lo, fmin(t->side_m[0][k], t->side_m[1][k]));
            w[k] = t->side_m[0][k] + t->side_m[1][k];
            peak = fmax(peak, w[k]);
        }
        for (size_t r = g.first_row; r <= g.last_row; r++) {
            const double x = g.midline_a_px + g.midline_b * (double)r;
            hi = fmax(hi, fabs(x - 127.5));
        }
        const size_t p = ac_period(w, t->n);
        CHECK(lo >= 0.0 && peak > 0.0,
              "%s: %zu frames, distances >= 0, peak width %.3f mm (at an "
              "assumed 0.1 mm/px)", clips[i].name, t->n, peak * 1e3);
        /* Near closure a narrow slit may sit a pixel or two off the
         * straight midline, with both edges on one side of it: most, not
         * all, open cells have the first line on the left. */
        CHECK(hi < 127.5 && g.first_line_left_fraction > 0.75 && !g.swapped,
              "%s: midline x = %.1f + %.4f row stays inside the 256-px image "
              "over rows %zu..%zu (medial %zu..%zu); first line left of it in "
              "%.1f %% of open cells", clips[i].name, g.midline_a_px,
              g.midline_b, g.first_row, g.last_row, g.medial_first_row,
              g.medial_last_row, 100.0 * g.first_line_left_fraction);
        if (clips[i].period)
            CHECK(p + 2 >= clips[i].period && p <= clips[i].period + 2,
                  "%s: glottal width period %zu frames (README %zu, within "
                  "2) = %.0f Hz at %g fps", clips[i].name, p, clips[i].period,
                  clips[i].fps / (double)p, clips[i].fps);
        else
            printf("     %s: glottal width period %zu frames = %.0f Hz at %g "
                   "fps (README states none)\n", clips[i].name, p,
                   clips[i].fps / (double)p, clips[i].fps);
        free(w);
        gls_traj_free(t);
        gls_contours_free(c);
    }
}

int main(int argc, char **argv)
{
    if (tu_real_part(argc, argv)) {
        real_clips();
        return tu_finish();
    }
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        return 1;
    }
    vertical();
    tilted();
    bad_files();
    const char *names[] = {"vertical_segdata.txt", "swapped.txt", "stray.txt",
                           "tilted.txt", "closed.txt"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", tmpdir, names[i]);
        unlink(path);
    }
    rmdir(tmpdir);
    return tu_finish();
}
