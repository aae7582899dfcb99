/* Numbers as text (see numfmt.h). */
#include "common/numfmt.h"

#include <math.h>
#include <stdio.h>

static size_t slow(char *buf, double v)
{
    const int n = snprintf(buf, GLS_FMT_G6_CAP, "%.6g", v);
    return n > 0 ? (size_t)n : 0;
}

size_t gls__fmt_g6(char *buf, double v)
{
    /* Exact powers of ten: 10^k is a double without rounding for k <= 22. */
    static const double p10[10] = {1e0, 1e1, 1e2, 1e3, 1e4,
                                   1e5, 1e6, 1e7, 1e8, 1e9};
    const double a = fabs(v);
    if (!(a >= 1e-4 && a < 999999.5))
        return slow(buf, v);
    /* e: the decimal exponent of a rounded to six digits, so that
     * c = a * 10^(5 - e) lies in [99999.5, 999999.5). */
    int e = (int)floor(log10(a));
    e = e < -4 ? -4 : (e > 5 ? 5 : e);
    /* c is a * 10^k rounded once: within 1.2e-10 of the exact product
     * (c < 1.1e7), so rounding it to an integer, and comparing it with
     * the decade's ends 99999.5 and 999999.5, agree with doing so to the
     * exact product unless that is within 1e-8 of a tie. */
    double c = a * p10[5 - e], fl = floor(c);
    for (int tries = 0;; tries++) {
        if (fabs(c - fl - 0.5) < 1e-8)
            return slow(buf, v);
        if (c >= 99999.5 && c < 999999.5)
            break;
        e += c < 99999.5 ? -1 : 1;
        if (tries == 2 || e < -4 || e > 5)
            return slow(buf, v);
        c = a * p10[5 - e];
        fl = floor(c);
    }
    long r = (long)fl + (c - fl > 0.5);
    char d[6];
    for (int i = 5; i >= 0; i--) {
        d[i] = (char)('0' + r % 10);
        r /= 10;
    }
    size_t n = 0;
    if (v < 0.0)
        buf[n++] = '-';
    /* %g with precision 6 and exponent e in [-4, 5]: fixed notation with
     * 5 - e decimals, trailing zeros and a bare point dropped. */
    int last = 5; /* the last digit kept */
    const int int_digits = e >= 0 ? e + 1 : 0;
    while (last >= int_digits && d[last] == '0')
        last--;
    if (e >= 0) {
        for (int i = 0; i < int_digits; i++)
            buf[n++] = d[i];
        if (last >= int_digits) {
            buf[n++] = '.';
            for (int i = int_digits; i <= last; i++)
                buf[n++] = d[i];
        }
    } else {
        buf[n++] = '0';
        buf[n++] = '.';
        for (int i = 0; i < -e - 1; i++)
            buf[n++] = '0';
        for (int i = 0; i <= last; i++)
            buf[n++] = d[i];
    }
    buf[n] = '\0';
    return n;
}
