/* glissando analyze: f0 contour, envelope and glottal cycles of a
 * trajectory (or of an audio recording such as an EGG). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "glissando/audio.h"
#include "glissando/output.h"
#include "glissando/plot.h"
#include "glissando/signal.h"
#include "glissando/traj.h"

typedef struct {
    const char *input, *output, *cycles, *plot_dir;
    double window_s, hop_s, fmin_hz, fmax_hz;
    gls_output_batch *batch; /* the command's outputs (main.c's) */
} analyze_args;

static const char analyze_usage[] =
    "usage: glissando analyze INPUT -o FRAMES.csv [options]\n";

static const char analyze_description[] =
    "Measures, per analysis frame, the fundamental frequency f0 of each fold's\n"
    "trajectory (short-term Fourier analysis, refined against the glide) and\n"
    "its envelope (the peak of the average cycle around the frame), and flags\n"
    "frames without phonation. INPUT is a trajectory CSV (time_s, left_mm\n"
    "and/or right_mm) or an audio file (.wav, .flac, .aiff: one signal, taken\n"
    "as 'left', mean removed, envelope in full-scale units).\n";

/* Parses and checks the command line: CLI_CONTINUE or the exit code. */
static int parse_args(int argc, char **argv, analyze_args *a)
{
    const gls_signal_options d = gls_signal_default_options();
    memset(a, 0, sizeof *a);
    a->hop_s = d.hop_s;
    a->fmin_hz = d.fmin_hz;
    a->fmax_hz = d.fmax_hz;
    int have_window = 0;
    const cli_option options[] = {
        {CLI_OPTION("--output", CLI_OPT_STRING, &a->output, "F",
         "frames CSV: time_s,f0_left_hz,f0_right_hz,env_left_mm, "
         "env_right_mm,voiced (env_*_fs, full scale, for audio); 'nan' where "
         "a side is missing or unvoiced; voiced is 1 if any side is"),
         .alias = "-o"},
        {CLI_OPTION("--cycles", CLI_OPT_STRING, &a->cycles, "F",
         "also write the glottal cycles: start_s,end_s,side, "
         "f0_hz,peak_mm,open_quotient (peak_fs,contact_quotient for audio "
         "such as EGG), and the left/right phase difference as metadata "
         "(works on clips of a few cycles)")},
        {CLI_OPTION("--plot", CLI_OPT_STRING, &a->plot_dir, "DIR",
         "also draw the analysis into DIR (created if missing): "
         "trajectories (the input with its envelopes; f0 of each side "
         "below) and f0, as PNG, SVG and PDF; 'plot --params FRAMES.csv' "
         "draws the same from the frames table")},
        {CLI_OPTION("--window", CLI_OPT_DOUBLE, &a->window_s, "S",
         "analysis window in s (default 4 periods of --fmin)"),
         .seen = &have_window},
        {CLI_OPTION("--hop", CLI_OPT_DOUBLE, &a->hop_s, "S",
         "frame step in s (default 0.005)")},
        {CLI_OPTION("--fmin", CLI_OPT_DOUBLE, &a->fmin_hz, "HZ",
         "lowest f0 looked for (default 80)")},
        {CLI_OPTION("--fmax", CLI_OPT_DOUBLE, &a->fmax_hz, "HZ",
         "highest f0 (default 1000, at most 0.45 x sampling rate)")},
        CLI_OPTIONS_END,
    };
    const cli_command_spec spec = {
        "analyze", analyze_usage, analyze_description, options,
        "Method, defaults and the voicing rule: docs/analysis.md.\n", 1,
        "input"};
    const int rc = cli_parse(&spec, argc, argv, &a->input, NULL);
    if (rc != CLI_CONTINUE)
        return rc;
    gls_signal_options sp = gls_signal_default_options();
    sp.window_s = a->window_s;
    sp.hop_s = a->hop_s;
    sp.fmin_hz = a->fmin_hz;
    sp.fmax_hz = a->fmax_hz;
    if (cli_check_signal_options(&sp, have_window) != CLI_CONTINUE)
        return CLI_USAGE;
    if (!a->input) {
        cli_error("analyze: no input; give a trajectory CSV or a WAV file");
        return CLI_USAGE;
    }
    if (!a->output) {
        cli_error("analyze: no output file; give -o FRAMES.csv");
        return CLI_USAGE;
    }
    const cli_path paths[] = {CLI_IN("INPUT", a->input),
                              CLI_OUT("-o", a->output),
                              CLI_OUT("--cycles", a->cycles),
                              CLI_FIGURES("--plot", a->plot_dir,
                                          cli_figures_analyze)};
    if (cli_check_paths("analyze", paths, sizeof paths / sizeof paths[0]) !=
        CLI_CONTINUE)
        return CLI_USAGE;
    if (a->plot_dir && !gls_plot_available()) {
        cli_error("--plot: figures need cairo, and this glissando was built "
                  "without it: install libcairo2-dev (bash "
                  "scripts/install-deps.sh) and rebuild");
        return CLI_USAGE;
    }
    return CLI_CONTINUE;
}

/* Audio files by their extension (libsndfile reads them). */
static int is_audio(const char *path)
{
    static const char *const ext[] = {".wav", ".flac", ".aiff", ".aif",
                                      ".ogg"};
    const size_t n = strlen(path);
    for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++) {
        const size_t e = strlen(ext[i]);
        if (n <= e)
            continue;
        size_t j = 0;
        while (j < e && tolower((unsigned char)path[n - e + j]) == ext[i][j])
            j++;
        if (j == e)
            return 1;
    }
    return 0;
}

/* Progress of side `side` of `sides`, for cli_progress. */
typedef struct {
    int side, sides;
} progress_state;

static void on_progress(void *user, double fraction)
{
    const progress_state *p = user;
    cli_progress("analyze", ((double)p->side + fraction) / (double)p->sides);
}

/* The signals to analyse: one or two sides, in the unit they are
 * written in (mm for trajectories, full scale for audio). */
typedef struct {
    size_t n;
    double fs_hz, t0_s;
    double *x[2]; /* NULL where a side is missing */
    int audio;
} inputs;

static void inputs_free(inputs *in)
{
    free(in->x[0]);
    free(in->x[1]);
}

static gls_status read_inputs(const char *path, inputs *in, gls_diag *diag)
{
    memset(in, 0, sizeof *in);
    if (is_audio(path)) {
        in->audio = 1;
        return gls_audio_read(path, &in->x[0], &in->n, &in->fs_hz, diag);
    }
    gls_traj *t = NULL;
    gls_status st = gls_traj_read(path, &t, diag);
    if (st != GLS_OK)
        return st;
    in->n = t->n;
    in->fs_hz = t->fs_hz;
    in->t0_s = t->t_s[0];
    for (int s = 0; s < 2; s++) {
        if (!t->side_m[s])
            continue;
        in->x[s] = malloc(t->n * sizeof(double));
        if (!in->x[s]) {
            gls_traj_free(t);
            inputs_free(in);
            gls_diag_set(diag, "out of memory for %zu samples", t->n);
            return GLS_ENOMEM;
        }
        for (size_t k = 0; k < t->n; k++)
            in->x[s][k] = t->side_m[s][k] * 1e3; /* m -> mm */
    }
    gls_traj_free(t);
    return GLS_OK;
}

/* What both tables say of the input and the analysis. */
static gls_signal_csv_info csv_info(const analyze_args *a, const inputs *in,
                                    const gls_signal_options *p, int have_phase,
                                    double phase, size_t pairs)
{
    gls_signal_csv_info info;
    memset(&info, 0, sizeof info);
    info.source = a->input;
    info.fs_hz = in->fs_hz;
    info.options = *p;
    info.audio = in->audio;
    info.has_side[0] = in->x[0] != NULL;
    info.has_side[1] = in->x[1] != NULL;
    info.have_phase = have_phase;
    info.phase_cycles = phase;
    info.phase_pairs = pairs;
    return info;
}

/* The voiced cycle of c around time t (s), or NULL. */
static const gls_signal_cycle *cycle_at(const gls_signal_cycles *c, double t)
{
    for (size_t i = 0; c && i < c->n; i++)
        if (c->c[i].voiced && c->c[i].start_s <= t && t < c->c[i].end_s)
            return &c->c[i];
    return NULL;
}

/* The frames: window frames, or on a clip shorter than one analysis
 * window (typical of real high-speed clips: 30 to 160 frames) one frame
 * per voiced cycle of the first side, at the cycle's centre, with its f0
 * and peak, and the other side's cycle around that time. Times, and per
 * side f0 and envelope in the input's unit (mm, or full scale for audio);
 * one block of 5 n values (free t_s). Non-zero when out of memory. */
typedef struct {
    size_t n;
    double *t_s, *f0[2], *env[2];
} frame_values;

static int frame_values_fill(frame_values *v, const inputs *in,
                             const gls_signal_workspace *w,
                             gls_signal_track *const tracks[2],
                             gls_signal_cycles *const cycles[2])
{
    memset(v, 0, sizeof *v);
    size_t n = gls_signal_frames(w, in->n);
    const int first = cycles[0] ? 0 : 1;
    if (n == 0)
        for (size_t i = 0; cycles[first] && i < cycles[first]->n; i++)
            n += cycles[first]->c[i].voiced != 0;
    if (n == 0)
        return 0;
    double *block = malloc(5 * n * sizeof *block);
    if (!block)
        return 1;
    v->n = n;
    v->t_s = block;
    for (int s = 0; s < 2; s++) {
        v->f0[s] = tracks[s] ? block + (1 + (size_t)s) * n : NULL;
        v->env[s] = tracks[s] ? block + (3 + (size_t)s) * n : NULL;
    }
    if (gls_signal_frames(w, in->n) > 0) {
        for (size_t k = 0; k < n; k++) {
            v->t_s[k] = in->t0_s + gls_signal_frame_time(w, k);
            for (int s = 0; s < 2; s++)
                if (tracks[s]) {
                    v->f0[s][k] = tracks[s]->f0_hz[k];
                    v->env[s][k] = tracks[s]->env[k];
                }
        }
        return 0;
    }
    size_t k = 0;
    for (size_t i = 0; i < cycles[first]->n; i++) {
        const gls_signal_cycle *c = &cycles[first]->c[i];
        if (!c->voiced)
            continue;
        const double t = 0.5 * (c->start_s + c->end_s);
        v->t_s[k] = in->t0_s + t;
        for (int s = 0; s < 2; s++) {
            if (!tracks[s])
                continue;
            const gls_signal_cycle *cs = s == first ? c : cycle_at(cycles[s], t);
            v->f0[s][k] = cs ? cs->f0_hz : NAN;
            v->env[s][k] = cs ? cs->peak : NAN;
        }
        k++;
    }
    return 0;
}

/* The frames table through the library (gls_signal_frames_write). */
static gls_status write_frames(FILE *fp, const gls_signal_csv_info *info,
                               const inputs *in, const gls_signal_workspace *w,
                               gls_signal_track *const tracks[2],
                               const frame_values *v)
{
    const size_t nframes = gls_signal_frames(w, in->n);
    unsigned char *voiced = malloc(v->n ? v->n : 1);
    if (!voiced)
        return GLS_ENOMEM;
    for (size_t k = 0; k < v->n; k++) {
        /* A frame of a cycle is voiced (cycles are voiced ones only). */
        int any = nframes == 0;
        for (int s = 0; s < 2; s++)
            any |= nframes > 0 && tracks[s] && tracks[s]->voiced[k];
        voiced[k] = (unsigned char)any;
    }
    const gls_signal_frames_table f = {v->n, v->t_s, {v->f0[0], v->f0[1]},
                                       {v->env[0], v->env[1]}, voiced,
                                       nframes == 0};
    const gls_status st = gls_signal_frames_write(fp, &f, info);
    free(voiced);
    return st;
}

void cli_analysis_caption(char *buf, size_t cap, const char *source,
                          double fs_hz, int from_cycles)
{
    snprintf(buf, cap, "Analysis of %s, sampled at %.10g Hz%s", source, fs_hz,
             from_cycles ? "; the clip is shorter than one analysis window: "
                           "one frame per glottal cycle"
                         : "");
}

/* analyze --plot: the analysis figures (gls_plot_save_analysis) of the
 * input and its frames. CLI_OK or CLI_DATA after a message. */
static int plot_analysis(const analyze_args *a, const inputs *in,
                         const gls_signal_workspace *w, frame_values *v)
{
    double *t = malloc(in->n * sizeof *t);
    double *x = malloc(2 * in->n * sizeof *x);
    if (!t || !x) {
        free(t);
        free(x);
        cli_error("analyze: out of memory drawing the figures");
        return CLI_DATA;
    }
    gls_plot_analysis_data d;
    memset(&d, 0, sizeof d);
    d.n = v->n;
    d.t_s = v->t_s;
    d.full_scale = in->audio;
    const double unit = in->audio ? 1.0 : 1e-3;
    for (size_t k = 0; k < in->n; k++)
        t[k] = in->t0_s + (double)k / in->fs_hz;
    for (int s = 0; s < 2; s++) {
        if (!in->x[s])
            continue;
        for (size_t k = 0; k < in->n; k++)
            x[(size_t)s * in->n + k] = in->x[s][k] * unit;
        d.signal[s] = (gls_plot_curve){in->n, t, x + (size_t)s * in->n};
        d.f0_hz[s] = v->n ? v->f0[s] : NULL;
        /* The frames were written: the envelope goes to SI in place. */
        for (size_t k = 0; k < v->n; k++)
            v->env[s][k] *= unit;
        d.env[s] = v->n ? v->env[s] : NULL;
    }
    char caption[4400], source[4200];
    cli_analysis_caption(caption, sizeof caption,
                         cli_meta_text(a->input, source, sizeof source),
                         in->fs_hz, gls_signal_frames(w, in->n) == 0);
    d.caption = caption;
    gls_diag diag;
    gls_diag_clear(&diag);
    const gls_status st =
        gls_plot_save_analysis(&d, a->plot_dir, GLS_PLOT_ALL_FORMATS, a->batch, &diag);
    free(t);
    free(x);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, "--plot");
        return CLI_DATA;
    }
    return CLI_OK;
}

int cmd_analyze(int argc, char **argv, gls_output_batch *batch)
{
    analyze_args a;
    const int parsed = parse_args(argc, argv, &a);
    if (parsed != CLI_CONTINUE)
        return parsed;
    a.batch = batch;
    gls_diag diag;
    gls_diag_clear(&diag);
    if (a.plot_dir && gls_plot_prepare_dir(a.plot_dir, batch, &diag) != GLS_OK) {
        cli_diag_error(GLS_EIO, &diag, "--plot");
        return CLI_DATA;
    }
    inputs in;
    gls_status st = read_inputs(a.input, &in, &diag);
    if (st != GLS_OK) {
        if (!diag.file[0])
            snprintf(diag.file, sizeof diag.file, "%s", a.input);
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    gls_signal_options p = gls_signal_default_options();
    p.window_s = a.window_s;
    p.hop_s = a.hop_s;
    p.fmin_hz = a.fmin_hz;
    p.fmax_hz = a.fmax_hz;
    if (in.audio) {
        /* EGG and microphone signals are AC and not clipped at closure. */
        p.remove_trend = 1;
        p.closed_level = NAN;
    }
    progress_state progress = {0, (in.x[0] != NULL) + (in.x[1] != NULL)};
    if (in.n > 200000) {
        p.progress = on_progress;
        p.progress_user = &progress;
    }
    gls_signal_workspace *w = NULL;
    st = gls_signal_alloc(&w, in.fs_hz, in.n, &p, &diag);
    if (st != GLS_OK) {
        /* The settings were checked before any work: what is left (a rate
         * they cannot work with) is the data's. */
        snprintf(diag.file, sizeof diag.file, "%s", a.input);
        cli_diag_error(st, &diag, NULL);
        inputs_free(&in);
        return CLI_DATA;
    }
    const gls_signal_options used = gls_signal_get_options(w);
    const size_t nframes = gls_signal_frames(w, in.n);
    gls_signal_track *tracks[2] = {NULL, NULL};
    gls_signal_cycles *cycles[2] = {NULL, NULL};
    int rc = CLI_OK;
    for (int s = 0; s < 2 && rc == CLI_OK; s++) {
        if (!in.x[s])
            continue;
        if (gls_signal_track_alloc(&tracks[s], nframes) != GLS_OK ||
            gls_signal_cycles_alloc(&cycles[s], gls_signal_max_cycles(w, in.n)) !=
                GLS_OK) {
            cli_error("analyze: out of memory for %zu samples", in.n);
            rc = CLI_DATA;
            break;
        }
        st = gls_signal_analyze(w, in.x[s], in.n, tracks[s], cycles[s], &diag);
        if (st != GLS_OK) {
            snprintf(diag.file, sizeof diag.file, "%s", a.input);
            cli_diag_error(st, &diag, s ? "right side" : "left side");
            rc = CLI_DATA;
        }
        progress.side++;
    }
    if (p.progress)
        cli_progress_done();
    double phase = NAN;
    size_t pairs = 0;
    const int have_phase =
        rc == CLI_OK && cycles[0] && cycles[1] &&
        gls_signal_phase_difference(cycles[0], cycles[1], &phase, NULL, &pairs) ==
            GLS_OK;

    frame_values v;
    memset(&v, 0, sizeof v);
    if (rc == CLI_OK && frame_values_fill(&v, &in, w, tracks, cycles)) {
        cli_error("analyze: out of memory for the frames");
        rc = CLI_DATA;
    }
    /* Both outputs are written to temporary files first and renamed only
     * when both are complete. */
    gls_output of, oc;
    int of_open = 0, oc_open = 0;
    if (rc == CLI_OK) {
        st = gls_output_open_in(&of, batch, a.output, &diag);
        of_open = st == GLS_OK;
        if (st == GLS_OK && a.cycles) {
            st = gls_output_open_in(&oc, batch, a.cycles, &diag);
            oc_open = st == GLS_OK;
        }
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, NULL);
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK) {
        const gls_signal_csv_info info =
            csv_info(&a, &in, &used, have_phase, phase, pairs);
        st = write_frames(of.fp, &info, &in, w, tracks, &v);
        if (st == GLS_OK && oc_open)
            st = gls_signal_cycles_write(
                oc.fp, (const gls_signal_cycles *const *)cycles, in.t0_s, &info);
        if (st != GLS_OK) {
            cli_error("analyze: cannot write %s: %s", a.output, gls_strerror(st));
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK) {
        st = gls_output_commit(&of, &diag);
        of_open = 0;
        if (st == GLS_OK && oc_open) {
            st = gls_output_commit(&oc, &diag);
            oc_open = 0;
        }
        if (st != GLS_OK) {
            cli_diag_error(st, &diag, NULL);
            rc = CLI_DATA;
        }
    }
    if (rc == CLI_OK && a.plot_dir)
        rc = plot_analysis(&a, &in, w, &v);
    free(v.t_s);
    if (of_open)
        gls_output_abort(&of);
    if (oc_open)
        gls_output_abort(&oc);
    if (rc == CLI_OK && nframes == 0)
        cli_error("analyze: note: %s (%.4g s) is shorter than one analysis "
                  "window (%.4g s)%s", a.input, (double)in.n / in.fs_hz,
                  used.window_s, v.n ? ": one frame per glottal cycle instead"
                                     : " and holds no whole glottal cycle "
                                       "(from one opening to the next): no "
                                       "frame");
    for (int s = 0; s < 2; s++) {
        gls_signal_track_free(tracks[s]);
        gls_signal_cycles_free(cycles[s]);
    }
    gls_signal_free(w);
    inputs_free(&in);
    return rc;
}
