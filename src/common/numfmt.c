/* Numbers as text (see numfmt.h). */
#include "common/numfmt.h"

#include <math.h>
#include <stdio.h>

/* snprintf's own answer: the cases the fast path leaves out. */
static size_t slow(char *buf, double v)
{
    const int n = snprintf(buf, GLS_FMT_G6_CAP, "%.6g", v);
    return n > 0 ? (size_t)n : 0;
}

/* a * 10^k for |k| <= 22 in one rounding (10^k is exact), else -1. */
static double scaled(double a, int k)
{
    static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    if (k >= 0 && k <= 22)
        return a * p10[k];
    if (k < 0 && k >= -22)
        return a / p10[-k];
    return -1.0;
}

size_t gls__fmt_g6(char *buf, double v)
{
    const double a = fabs(v);
    if (!(a > 0.0) || !isfinite(a) || !isnormal(a))
        return slow(buf, v);
    /* e: the decimal exponent of a rounded to six digits, so that
     * c = a * 10^(5 - e) lies in [99999.5, 999999.5). c is the exact
     * product rounded once: within 1.2e-10 of it (c < 1.1e7), so rounding
     * c to an integer, and comparing it with the decade's ends 99999.5
     * and 999999.5, agree with doing so to the exact product unless that
     * is within 1e-8 of a tie. */
    int e = (int)floor(log10(a));
    double c = scaled(a, 5 - e), fl = floor(c);
    for (int tries = 0;; tries++) {
        if (c < 0.0 || fabs(c - fl - 0.5) < 1e-8)
            return slow(buf, v);
        if (c >= 99999.5 && c < 999999.5)
            break;
        e += c < 99999.5 ? -1 : 1;
        if (tries == 2)
            return slow(buf, v);
        c = scaled(a, 5 - e);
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
    /* %g with precision 6: fixed notation with 5 - e decimals for an
     * exponent e in [-4, 5], else d.ddddde+XX; trailing zeros and a bare
     * point dropped. */
    const int fixed = e >= -4 && e <= 5;
    const int int_digits = !fixed ? 1 : (e >= 0 ? e + 1 : 0);
    int last = 5; /* the last digit kept */
    while (last >= int_digits && d[last] == '0')
        last--;
    if (int_digits > 0) {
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
    if (!fixed) {
        int x = e < 0 ? -e : e;
        buf[n++] = 'e';
        buf[n++] = e < 0 ? '-' : '+';
        if (x >= 100) {
            buf[n++] = (char)('0' + x / 100);
            x %= 100;
        }
        buf[n++] = (char)('0' + x / 10);
        buf[n++] = (char)('0' + x % 10);
    }
    buf[n] = '\0';
    return n;
}
