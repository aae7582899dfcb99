/* The column names of glissando's CSV files (glissando/columns.h): the
 * one place each is spelled. */
#include "glissando/columns.h"

#include <string.h>

#include "glissando/traj.h"

/* X(ID, name): every column, in the order of gls_column_id. */
#define COLUMNS(X) \
    X(TIME_S, "time_s") \
    X(LEFT_MM, "left_mm") \
    X(RIGHT_MM, "right_mm") \
    X(LEFT_PX, "left_px") \
    X(RIGHT_PX, "right_px") \
    X(GLOTTAL_AREA_MM2, "glottal_area_mm2") \
    X(GLOTTAL_AREA_PX2, "glottal_area_px2") \
    X(LEFT_AREA_MM2, "left_area_mm2") \
    X(RIGHT_AREA_MM2, "right_area_mm2") \
    X(LEFT_AREA_PX2, "left_area_px2") \
    X(RIGHT_AREA_PX2, "right_area_px2") \
    X(GLOTTAL_LENGTH_MM, "glottal_length_mm") \
    X(GLOTTAL_LENGTH_PX, "glottal_length_px") \
    X(MIDLINE_OFFSET_MM, "midline_offset_mm") \
    X(MIDLINE_OFFSET_PX, "midline_offset_px") \
    X(GLOTTAL_AREA_LEFT_MM2, "glottal_area_left_mm2") \
    X(GLOTTAL_AREA_RIGHT_MM2, "glottal_area_right_mm2") \
    X(GLOTTAL_AREA_LEFT_PX2, "glottal_area_left_px2") \
    X(GLOTTAL_AREA_RIGHT_PX2, "glottal_area_right_px2") \
    X(LEFT_LOWER_MM, "left_lower_mm") \
    X(RIGHT_LOWER_MM, "right_lower_mm") \
    X(LEFT_UPPER_MM, "left_upper_mm") \
    X(RIGHT_UPPER_MM, "right_upper_mm") \
    X(AREA1_MM2, "area1_mm2") \
    X(AREA2_MM2, "area2_mm2") \
    X(FLOW_ML_PER_S, "flow_ml_per_s") \
    X(Q, "Q") \
    X(PS_CMH2O, "ps_cmH2O") \
    X(Q_ASYM, "q_asym") \
    X(EXP_MM, "exp_mm") \
    X(MODEL_MM, "model_mm") \
    X(EXP_LEFT_MM, "exp_left_mm") \
    X(MODEL_LEFT_MM, "model_left_mm") \
    X(EXP_RIGHT_MM, "exp_right_mm") \
    X(MODEL_RIGHT_MM, "model_right_mm") \
    X(F0_LEFT_HZ, "f0_left_hz") \
    X(F0_RIGHT_HZ, "f0_right_hz") \
    X(ENV_LEFT_MM, "env_left_mm") \
    X(ENV_RIGHT_MM, "env_right_mm") \
    X(ENV_LEFT_FS, "env_left_fs") \
    X(ENV_RIGHT_FS, "env_right_fs") \
    X(VOICED, "voiced") \
    X(START_S, "start_s") \
    X(END_S, "end_s") \
    X(SIDE, "side") \
    X(PEAK_MM, "peak_mm") \
    X(PEAK_FS, "peak_fs") \
    X(CONTACT_QUOTIENT, "contact_quotient") \
    X(CYCLE, "cycle") \
    X(T_START_S, "t_start_s") \
    X(T_END_S, "t_end_s") \
    X(F0_HZ, "f0_hz") \
    X(OPEN_QUOTIENT, "open_quotient") \
    X(CLOSING_QUOTIENT, "closing_quotient") \
    X(SPEED_QUOTIENT, "speed_quotient") \
    X(SPEED_INDEX, "speed_index") \
    X(RATE_QUOTIENT, "rate_quotient") \
    X(ASYMMETRY_QUOTIENT, "asymmetry_quotient") \
    X(AMPLITUDE_SYMMETRY_INDEX, "amplitude_symmetry_index") \
    X(PHASE_ASYMMETRY_INDEX, "phase_asymmetry_index") \
    X(GLOTTAL_GAP_INDEX, "glottal_gap_index") \
    X(JITTER_PERCENT, "jitter_percent") \
    X(SHIMMER_PERCENT, "shimmer_percent") \
    X(F0_EXP_HZ, "f0_exp_hz") \
    X(F0_MODEL_HZ, "f0_model_hz") \
    X(ENV_EXP_MM, "env_exp_mm") \
    X(ENV_MODEL_MM, "env_model_mm") \
    X(PS_MEAN_CMH2O, "ps_mean_cmH2O") \
    X(M1_G, "m1_g") \
    X(M2_G, "m2_g") \
    X(K1_N_PER_M, "k1_N_per_m") \
    X(K2_N_PER_M, "k2_N_per_m") \
    X(KC_N_PER_M, "kc_N_per_m") \
    X(Q_RIGHT, "Q_right") \
    X(M1_RIGHT_G, "m1_right_g") \
    X(M2_RIGHT_G, "m2_right_g") \
    X(K1_RIGHT_N_PER_M, "k1_right_N_per_m") \
    X(K2_RIGHT_N_PER_M, "k2_right_N_per_m") \
    X(KC_RIGHT_N_PER_M, "kc_right_N_per_m") \
    X(A0_MM2, "a0_mm2") \
    X(XI0_MM, "xi0_mm") \
    X(A02_MM2, "a02_mm2") \
    X(XI02_MM, "xi02_mm") \
    X(Q_LO, "Q_lo") \
    X(Q_HI, "Q_hi") \
    X(PS_LO_CMH2O, "ps_lo_cmH2O") \
    X(PS_HI_CMH2O, "ps_hi_cmH2O") \
    X(Q_ASYM_LO, "q_asym_lo") \
    X(Q_ASYM_HI, "q_asym_hi") \
    X(Q_RIGHT_LO, "Q_right_lo") \
    X(Q_RIGHT_HI, "Q_right_hi") \
    X(PS_REL, "ps_rel") \
    X(PS_REL_LO, "ps_rel_lo") \
    X(PS_REL_HI, "ps_rel_hi") \
    X(PS_MODEL_CMH2O, "ps_model_cmH2O") \
    X(PS_SCALE, "ps_scale") \
    X(FLAGS, "flags")

/* Each name as an object of its own, so that other tables here (the
 * trajectory reader's known columns) can point at it. */
#define DEFINE_(e, text) static const char name_##e[] = text;
COLUMNS(DEFINE_)
#undef DEFINE_

static const char *const names[GLS_COLUMN_COUNT] = {
#define ENTRY_(e, text) [GLS_COLUMN_##e] = name_##e,
    COLUMNS(ENTRY_)
#undef ENTRY_
};

const char *gls_column_name(gls_column_id c)
{
    return (unsigned)c < GLS_COLUMN_COUNT ? names[c] : NULL;
}

int gls_column_find(const char *name)
{
    for (int c = 0; name && c < GLS_COLUMN_COUNT; c++)
        if (strcmp(names[c], name) == 0)
            return c;
    return -1;
}

/* The columns glissando writes in trajectory files (traj.h). */
const char *const gls_traj_known_columns[] = {
    name_TIME_S, name_LEFT_MM, name_RIGHT_MM, name_GLOTTAL_LENGTH_MM,
    name_LEFT_LOWER_MM, name_RIGHT_LOWER_MM, name_LEFT_UPPER_MM,
    name_RIGHT_UPPER_MM, name_AREA1_MM2, name_AREA2_MM2,
    name_GLOTTAL_AREA_MM2, name_FLOW_ML_PER_S, name_Q, name_PS_CMH2O,
    name_Q_ASYM, name_LEFT_AREA_MM2, name_RIGHT_AREA_MM2,
    name_MIDLINE_OFFSET_MM, name_LEFT_PX, name_RIGHT_PX,
    name_GLOTTAL_AREA_PX2, name_LEFT_AREA_PX2, name_RIGHT_AREA_PX2,
    name_GLOTTAL_LENGTH_PX, name_MIDLINE_OFFSET_PX,
    name_GLOTTAL_AREA_LEFT_MM2, name_GLOTTAL_AREA_RIGHT_MM2, name_EXP_MM,
    name_MODEL_MM, name_EXP_LEFT_MM, name_MODEL_LEFT_MM, name_EXP_RIGHT_MM,
    name_MODEL_RIGHT_MM, NULL};
