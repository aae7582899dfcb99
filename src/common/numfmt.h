/* Private: numbers as text faster than printf, the same bytes.
 *
 * gls__fmt_g6(buf, v) writes v as snprintf(buf, cap, "%.6g", v) does
 * (cap at least GLS_FMT_G6_CAP) and returns the length. Normal values
 * from about 1e-17 to 1e27 are formatted from one product or quotient by
 * an exact power of ten, whose one rounding cannot move a digit unless
 * the value lies within 1e-8 of a tie at the sixth digit; those, and
 * every other value (0, NaN, infinities, subnormals, the far exponents),
 * go through snprintf. A phonovibrogram
 * CSV (4000 frames x 408 cells) is 1.6 million such numbers: some
 * 0.15 s with fprintf, a third of that so. tests/test_pvg.c compares the
 * two over a million values of every magnitude and the ties. */
#ifndef GLS_COMMON_NUMFMT_H
#define GLS_COMMON_NUMFMT_H

#include <stddef.h>

#define GLS_FMT_G6_CAP 32

size_t gls__fmt_g6(char *buf, double v);

#endif
