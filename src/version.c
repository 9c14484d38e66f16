/* version.c - vf_version(): the version this library was built as (the
 * meson project version, also VF_VERSION_STRING of vibroforce/version.h). */
#include "vibroforce/version.h"

const char *vf_version(void)
{
    return VF_VERSION_STRING;
}
