/* export.h - VF_API marks the declarations of the public API. The library
 * is built with hidden visibility (and a version script, src/vibroforce.map),
 * so only what carries VF_API is exported from libvibroforce.so; everything
 * else is internal even when it has the vf_ prefix. tests/exports.txt is the
 * list of exported symbols, checked against `nm -D` by tests/exports_test.sh. */
#ifndef VIBROFORCE_EXPORT_H
#define VIBROFORCE_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define VF_API __attribute__((visibility("default")))
#else
#define VF_API
#endif

#endif
