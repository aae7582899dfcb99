/* Inverting a trajectory as read (see glissando/invert_traj.h): the side,
 * the analyzer, gls_invert. */
#include "glissando/invert_traj.h"

#include <stdlib.h>
#include <string.h>

#include "glissando/model.h"

static const char *const side_names[] = {"left", "right", "mean", "both"};

const char *gls_invert_side_name(gls_invert_side side)
{
    return side >= GLS_INVERT_SIDE_LEFT && side <= GLS_INVERT_SIDE_BOTH
               ? side_names[side]
               : NULL;
}

gls_status gls_invert_side_parse(const char *name, gls_invert_side *side)
{
    for (int i = GLS_INVERT_SIDE_LEFT; name && i <= GLS_INVERT_SIDE_BOTH; i++) {
        if (strcmp(name, side_names[i]) == 0) {
            *side = (gls_invert_side)i;
            return GLS_OK;
        }
    }
    return GLS_EINVAL;
}

/* The side to fit: side itself, or for AUTO both when there are both and
 * the method fits both, else the one there is (left first). */
static gls_invert_side choose_side(const gls_traj *t, gls_invert_side side,
                                   const gls_invert_method_type *m)
{
    const int left = t->side_m[GLS_SIDE_LEFT] != NULL;
    const int right = t->side_m[GLS_SIDE_RIGHT] != NULL;
    if (side != GLS_INVERT_SIDE_AUTO)
        return side;
    if (left && right)
        return m == gls_invert_method_fast ? GLS_INVERT_SIDE_BOTH
                                           : GLS_INVERT_SIDE_LEFT;
    return left ? GLS_INVERT_SIDE_LEFT : GLS_INVERT_SIDE_RIGHT;
}

/* The signal fitted (m), freshly allocated: a side, or the mean of both;
 * for BOTH the left side (the right goes in as x_right_m). NULL with diag
 * set when t lacks it or memory runs out (*st says which). */
static double *side_signal(const gls_traj *t, gls_invert_side side,
                           gls_status *st, gls_diag *diag)
{
    const double *left = t->side_m[GLS_SIDE_LEFT];
    const double *right = t->side_m[GLS_SIDE_RIGHT];
    if ((side == GLS_INVERT_SIDE_LEFT && !left) ||
        (side == GLS_INVERT_SIDE_RIGHT && !right) ||
        ((side == GLS_INVERT_SIDE_MEAN || side == GLS_INVERT_SIDE_BOTH) &&
         (!left || !right)) ||
        side < GLS_INVERT_SIDE_LEFT || side > GLS_INVERT_SIDE_BOTH) {
        gls_diag_set(diag, "no %s trajectory to fit",
                     side == GLS_INVERT_SIDE_LEFT || side == GLS_INVERT_SIDE_RIGHT
                         ? side_names[side]
                         : "left and right");
        *st = GLS_EINVAL;
        return NULL;
    }
    double *x = t->n > 0 ? malloc(t->n * sizeof *x) : NULL;
    if (!x) {
        gls_diag_set(diag, "out of memory");
        *st = GLS_ENOMEM;
        return NULL;
    }
    for (size_t k = 0; k < t->n; k++)
        x[k] = side == GLS_INVERT_SIDE_MEAN ? 0.5 * (left[k] + right[k])
               : side == GLS_INVERT_SIDE_RIGHT ? right[k]
                                               : left[k];
    return x;
}

gls_status gls_invert_signal(double fs_hz, size_t n, const double *left,
                             const double *right, const gls_invert_options *o,
                             const gls_signal_options *analysis,
                             gls_invert_result **out, gls_invert_stage *stage,
                             gls_diag *diag)
{
    if (out)
        *out = NULL;
    if (!out || !left || n == 0 || !(fs_hz > 0.0)) {
        gls_diag_set(diag, "no signal to fit (%zu samples at %g Hz)", n, fs_hz);
        if (stage)
            *stage = GLS_INVERT_STAGE_INPUT;
        return GLS_EINVAL;
    }
    const gls_invert_options opt = o ? *o : gls_invert_default_options();
    gls_signal_options sp = analysis ? *analysis : gls_signal_default_options();
    const gls_invert_method_type *m =
        opt.method ? opt.method : gls_invert_method_fast;
    if (sp.hop_s == 0.0) { /* the method's frames (glissando/invert.h) */
        sp.hop_s = gls_signal_default_options().hop_s;
        sp.hop_s = gls_invert_method_hop_s(m, &sp);
    }
    gls_invert_analyzer *analyzer = NULL;
    gls_invert_stage at = GLS_INVERT_STAGE_ANALYSIS;
    gls_status st = gls_invert_analyzer_alloc(&analyzer, fs_hz, n, &sp, diag);
    if (st == GLS_OK) {
        at = GLS_INVERT_STAGE_FIT;
        size_t nk = 0;
        const double *knots = gls_invert_analyzer_knots(analyzer, &nk);
        const gls_invert_input in = {n, fs_hz, left, nk, knots,
                                     gls_invert_analyzer_run, analyzer,
                                     gls_invert_analyzer_local, right};
        st = gls_invert(&in, &opt, out, diag);
    }
    gls_invert_analyzer_free(analyzer);
    if (stage)
        *stage = st == GLS_OK ? GLS_INVERT_STAGE_NONE : at;
    return st;
}

gls_status gls_invert_traj(const gls_traj *t, gls_invert_side side,
                           const gls_invert_options *o,
                           const gls_signal_options *analysis,
                           gls_invert_result **out, gls_invert_side *fitted,
                           gls_invert_stage *stage, gls_diag *diag)
{
    gls_status st = GLS_EINVAL;
    if (out)
        *out = NULL;
    if (!t || !out) {
        if (stage)
            *stage = GLS_INVERT_STAGE_SIDE;
        return GLS_EINVAL;
    }
    st = gls_traj_check(t, diag);
    if (st != GLS_OK) {
        if (stage)
            *stage = GLS_INVERT_STAGE_INPUT;
        return st;
    }
    const gls_invert_method_type *m =
        o && o->method ? o->method : gls_invert_method_fast;
    side = choose_side(t, side, m);
    if (fitted)
        *fitted = side;
    double *x = side_signal(t, side, &st, diag);
    if (!x) {
        if (stage)
            *stage = GLS_INVERT_STAGE_SIDE;
        return st;
    }
    st = gls_invert_signal(t->fs_hz, t->n, x,
                           side == GLS_INVERT_SIDE_BOTH ? t->side_m[GLS_SIDE_RIGHT]
                                                        : NULL,
                           o, analysis, out, stage, diag);
    free(x);
    return st;
}
