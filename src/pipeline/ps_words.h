/* Private: Ps of an inversion's parameter table in words, for the report's first
 * page and the run's index: the scale the absolute Ps is on (SPEC section
 * 1, "Scale"), what it rests on, and the numbers with no more digits than
 * their 95 % interval allows. */
#ifndef GLS_PIPELINE_PS_WORDS_H
#define GLS_PIPELINE_PS_WORDS_H

#include <stddef.h>

#include "glissando/params.h"

typedef struct {
    double median_cmh2o;       /* medians over the frames of ps_cmH2O, */
    double lo_cmh2o, hi_cmh2o; /* ps_lo_cmH2O and ps_hi_cmH2O (NaN: none) */
    double rel_min, rel_max;   /* ps_rel's range over the frames (NaN: none) */
    double rel_lo, rel_hi;     /* medians of ps_rel_lo and ps_rel_hi */
    int source;                /* GLS_PS_SCALE_* of '# ps_scale=' (0: the
                                  table does not say, an older one) */
    double range[2];           /* the scale's 95 % range as factors on the
                                  Ps given (NaN: not said) */
    char rests_on[512];        /* '# ps_scale_rests_on=' ("" if absent) */
    char calibration[200];     /* '# calibration_sensitivity=' ("") */
    int noise_refits;          /* '# ps_noise_refits=' (-1: not said) */
} gls__ps_words;

/* Fills w from the parameter table p. */
void gls__ps_words_of(const gls_params *p, gls__ps_words *w);

/* Returns non-zero if the absolute Ps is known: a reference or a stated
 * tissue sets it (or the table does not say, as before the scale). */
int gls__ps_words_known(const gls__ps_words *w);

/* "9.0 (8.4-9.6)": the median and its 95 % interval in cm H2O (en
 * dashes; the unit left to the reader's column), with the decimals the
 * interval's half-width allows; "9.04" without an interval; "" with no
 * Ps. Into buf of cap bytes. */
void gls__ps_words_value(const gls__ps_words *w, char *buf, size_t cap);

/* The scale in a short phrase: "scale: stated" where the absolute is
 * known, else "absolute Ps not known (scale: length, x0.47-2.1); Ps / mean
 * 0.72-1.28 over the recording", each with "; Ps scales about 1.7:1 with the
 * calibration (...)" where the table says so. Into buf of cap bytes. */
void gls__ps_words_scale(const gls__ps_words *w, char *buf, size_t cap);

#endif
