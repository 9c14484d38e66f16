/* decimal.h - strtod for the numbers people write: decimal only. strtod
 * also reads hexadecimal ("0x400" is 1024), which no input of this tool
 * means; every parser of numbers in the library and the CLI goes through
 * vf_strtod_dec. Header-only (static inline), not installed. */
#ifndef VIBROFORCE_DECIMAL_H
#define VIBROFORCE_DECIMAL_H

#include <stdlib.h>

/* 1 if s, after blanks and a sign, starts a hexadecimal number */
static inline int vf_hex_prefix(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r' || *s == '\f' || *s == '\v')
        ++s;
    if (*s == '+' || *s == '-')
        ++s;
    return s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
}

/* strtod, but a hexadecimal number converts nothing (*end = s) */
static inline double vf_strtod_dec(const char *s, char **end)
{
    if (vf_hex_prefix(s)) {
        *end = (char *)s;
        return 0.0;
    }
    return strtod(s, end);
}

#endif
