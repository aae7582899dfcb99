/* glissando — the column names of the CSV files glissando writes and
 * reads (SPEC §4), each spelled once, in src/io/columns.c.
 *
 * Every public format takes its header names from here: trajectories
 * (traj.h: simulate's, extract's, import-contours'), invert's fit
 * (invert.h), schedules (schedule_csv.h), the parameter table
 * (params.h), analyze's frames and cycles (signal.h), measure's cycles
 * (measures.h) and the phonovibrogram matrix (pvg.h). Which columns a
 * format has, in what order, unit and precision, is the format owner's
 * table; the names are these. The program and the Python package refer
 * to a column by its id, never by a spelled name, so a rename is one
 * line. tools/check_formats.sh checks that no other source file spells
 * one. */
#ifndef GLISSANDO_COLUMNS_H
#define GLISSANDO_COLUMNS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    /* Trajectories: time and the two sides, in mm or (extract without a
     * calibration) in px; the four side columns' ids are consecutive. */
    GLS_COLUMN_TIME_S = 0,           /* time_s */
    GLS_COLUMN_LEFT_MM,              /* left_mm */
    GLS_COLUMN_RIGHT_MM,             /* right_mm */
    GLS_COLUMN_LEFT_PX,              /* left_px */
    GLS_COLUMN_RIGHT_PX,             /* right_px */
    /* extract's further columns (and glottal_area_mm2 simulate's) */
    GLS_COLUMN_GLOTTAL_AREA_MM2,     /* glottal_area_mm2 */
    GLS_COLUMN_GLOTTAL_AREA_PX2,     /* glottal_area_px2 */
    GLS_COLUMN_LEFT_AREA_MM2,        /* left_area_mm2 */
    GLS_COLUMN_RIGHT_AREA_MM2,       /* right_area_mm2 */
    GLS_COLUMN_LEFT_AREA_PX2,        /* left_area_px2 */
    GLS_COLUMN_RIGHT_AREA_PX2,       /* right_area_px2 */
    GLS_COLUMN_GLOTTAL_LENGTH_MM,    /* glottal_length_mm (also the
                                        parameter table's) */
    GLS_COLUMN_GLOTTAL_LENGTH_PX,    /* glottal_length_px */
    GLS_COLUMN_MIDLINE_OFFSET_MM,    /* midline_offset_mm */
    GLS_COLUMN_MIDLINE_OFFSET_PX,    /* midline_offset_px */
    /* partial areas under other names (measure reads them) */
    GLS_COLUMN_GLOTTAL_AREA_LEFT_MM2,  /* glottal_area_left_mm2 */
    GLS_COLUMN_GLOTTAL_AREA_RIGHT_MM2, /* glottal_area_right_mm2 */
    GLS_COLUMN_GLOTTAL_AREA_LEFT_PX2,  /* glottal_area_left_px2 */
    GLS_COLUMN_GLOTTAL_AREA_RIGHT_PX2, /* glottal_area_right_px2 */
    /* simulate's further columns */
    GLS_COLUMN_LEFT_LOWER_MM,        /* left_lower_mm */
    GLS_COLUMN_RIGHT_LOWER_MM,       /* right_lower_mm */
    GLS_COLUMN_LEFT_UPPER_MM,        /* left_upper_mm */
    GLS_COLUMN_RIGHT_UPPER_MM,       /* right_upper_mm */
    GLS_COLUMN_AREA1_MM2,            /* area1_mm2 */
    GLS_COLUMN_AREA2_MM2,            /* area2_mm2 */
    GLS_COLUMN_FLOW_ML_PER_S,        /* flow_ml_per_s */
    GLS_COLUMN_Q,                    /* Q (also schedules', parameters') */
    GLS_COLUMN_PS_CMH2O,             /* ps_cmH2O (the same) */
    GLS_COLUMN_Q_ASYM,               /* q_asym (schedules', parameters') */
    /* invert's fit */
    GLS_COLUMN_EXP_MM,               /* exp_mm */
    GLS_COLUMN_MODEL_MM,             /* model_mm */
    GLS_COLUMN_EXP_LEFT_MM,          /* exp_left_mm */
    GLS_COLUMN_MODEL_LEFT_MM,        /* model_left_mm */
    GLS_COLUMN_EXP_RIGHT_MM,         /* exp_right_mm */
    GLS_COLUMN_MODEL_RIGHT_MM,       /* model_right_mm */
    /* analyze's frames: mm of a trajectory, fs (full scale) of audio */
    GLS_COLUMN_F0_LEFT_HZ,           /* f0_left_hz */
    GLS_COLUMN_F0_RIGHT_HZ,          /* f0_right_hz */
    GLS_COLUMN_ENV_LEFT_MM,          /* env_left_mm */
    GLS_COLUMN_ENV_RIGHT_MM,         /* env_right_mm */
    GLS_COLUMN_ENV_LEFT_FS,          /* env_left_fs */
    GLS_COLUMN_ENV_RIGHT_FS,         /* env_right_fs */
    GLS_COLUMN_VOICED,               /* voiced */
    /* analyze's cycles */
    GLS_COLUMN_START_S,              /* start_s */
    GLS_COLUMN_END_S,                /* end_s */
    GLS_COLUMN_SIDE,                 /* side (text: left or right) */
    GLS_COLUMN_PEAK_MM,              /* peak_mm */
    GLS_COLUMN_PEAK_FS,              /* peak_fs */
    GLS_COLUMN_CONTACT_QUOTIENT,     /* contact_quotient (an EGG's) */
    /* measure's cycles: the cycle and its span, then the measures of
     * GLS_MEASURES_LIST (measures.h) under the same names (f0_hz and
     * open_quotient also analyze's cycles') */
    GLS_COLUMN_CYCLE,                /* cycle (1, 2, ...) */
    GLS_COLUMN_T_START_S,            /* t_start_s */
    GLS_COLUMN_T_END_S,              /* t_end_s */
    GLS_COLUMN_F0_HZ,                /* f0_hz */
    GLS_COLUMN_OPEN_QUOTIENT,        /* open_quotient */
    GLS_COLUMN_CLOSING_QUOTIENT,     /* closing_quotient */
    GLS_COLUMN_SPEED_QUOTIENT,       /* speed_quotient */
    GLS_COLUMN_SPEED_INDEX,          /* speed_index */
    GLS_COLUMN_RATE_QUOTIENT,        /* rate_quotient */
    GLS_COLUMN_ASYMMETRY_QUOTIENT,   /* asymmetry_quotient */
    GLS_COLUMN_AMPLITUDE_SYMMETRY_INDEX, /* amplitude_symmetry_index */
    GLS_COLUMN_PHASE_ASYMMETRY_INDEX,    /* phase_asymmetry_index */
    GLS_COLUMN_GLOTTAL_GAP_INDEX,    /* glottal_gap_index */
    GLS_COLUMN_JITTER_PERCENT,       /* jitter_percent */
    GLS_COLUMN_SHIMMER_PERCENT,      /* shimmer_percent */
    /* the parameter table's own (params.h) */
    GLS_COLUMN_F0_EXP_HZ,            /* f0_exp_hz */
    GLS_COLUMN_F0_MODEL_HZ,          /* f0_model_hz */
    GLS_COLUMN_ENV_EXP_MM,           /* env_exp_mm */
    GLS_COLUMN_ENV_MODEL_MM,         /* env_model_mm */
    GLS_COLUMN_PS_MEAN_CMH2O,        /* ps_mean_cmH2O */
    GLS_COLUMN_M1_G,                 /* m1_g */
    GLS_COLUMN_M2_G,                 /* m2_g */
    GLS_COLUMN_K1_N_PER_M,           /* k1_N_per_m */
    GLS_COLUMN_K2_N_PER_M,           /* k2_N_per_m */
    GLS_COLUMN_KC_N_PER_M,           /* kc_N_per_m */
    GLS_COLUMN_Q_RIGHT,              /* Q_right */
    GLS_COLUMN_M1_RIGHT_G,           /* m1_right_g */
    GLS_COLUMN_M2_RIGHT_G,           /* m2_right_g */
    GLS_COLUMN_K1_RIGHT_N_PER_M,     /* k1_right_N_per_m */
    GLS_COLUMN_K2_RIGHT_N_PER_M,     /* k2_right_N_per_m */
    GLS_COLUMN_KC_RIGHT_N_PER_M,     /* kc_right_N_per_m */
    GLS_COLUMN_A0_MM2,               /* a0_mm2 */
    GLS_COLUMN_XI0_MM,               /* xi0_mm */
    GLS_COLUMN_A02_MM2,              /* a02_mm2 */
    GLS_COLUMN_XI02_MM,              /* xi02_mm */
    GLS_COLUMN_Q_LO,                 /* Q_lo */
    GLS_COLUMN_Q_HI,                 /* Q_hi */
    GLS_COLUMN_PS_LO_CMH2O,          /* ps_lo_cmH2O */
    GLS_COLUMN_PS_HI_CMH2O,          /* ps_hi_cmH2O */
    GLS_COLUMN_Q_ASYM_LO,            /* q_asym_lo */
    GLS_COLUMN_Q_ASYM_HI,            /* q_asym_hi */
    GLS_COLUMN_Q_RIGHT_LO,           /* Q_right_lo */
    GLS_COLUMN_Q_RIGHT_HI,           /* Q_right_hi */
    GLS_COLUMN_PS_REL,               /* ps_rel */
    GLS_COLUMN_PS_REL_LO,            /* ps_rel_lo */
    GLS_COLUMN_PS_REL_HI,            /* ps_rel_hi */
    GLS_COLUMN_PS_MODEL_CMH2O,       /* ps_model_cmH2O */
    GLS_COLUMN_PS_SCALE,             /* ps_scale */
    GLS_COLUMN_FLAGS,                /* flags (text: ok or reasons) */
    GLS_COLUMN_COUNT                 /* how many */
} gls_column_id;

/* Returns the header name of column c ("time_s"), or NULL if c is not a
 * column id. Static storage. */
const char *gls_column_name(gls_column_id c);

/* Returns the id of the column named name (exact, case-sensitive), or -1
 * if no column has that name (or name is NULL). */
int gls_column_find(const char *name);

#ifdef __cplusplus
}
#endif

#endif
