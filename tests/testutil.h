/* testutil.h - cmocka with tolerance checks that print both numbers. */
#ifndef VF_TESTUTIL_H
#define VF_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

/* |a - b| <= tol_rel * |scale| (scale defaults to |b| when given as 0) */
#define assert_close(a, b, tol_rel, scale)                                          \
    do {                                                                            \
        const double a_ = (a), b_ = (b), s0_ = (scale);                             \
        const double s_ = s0_ != 0.0 ? fabs(s0_) : fabs(b_);                        \
        if (!(fabs(a_ - b_) <= (tol_rel) * s_)) {                                   \
            print_error("%s = %.17g, %s = %.17g: |diff| = %.3g > %.3g * %.3g\n", #a, \
                        a_, #b, b_, fabs(a_ - b_), (double)(tol_rel), s_);          \
            fail();                                                                 \
        }                                                                           \
    } while (0)

/* deterministic uniform deviates in (0, 1): xorshift64* */
static inline double test_uniform01(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return ((double)((*s * 2685821657736338717ull) >> 11) + 0.5) * 0x1.0p-53;
}

#endif
