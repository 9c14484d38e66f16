/* embed.c - a plain C program that uses libvibroforce as an installed C
 * user would: the umbrella header and pkg-config alone
 * (tests/pkgconfig_test.sh). It prints the library version and the onset
 * speeds of the paper's platform, which the test compares with the CLI. */
#include <stdio.h>
#include <string.h>

#include <vibroforce/vibroforce.h>

int main(void)
{
    if (strcmp(vf_version(), VF_VERSION_STRING) != 0) {
        fprintf(stderr, "vf_version() %s, header %s\n", vf_version(), VF_VERSION_STRING);
        return 1;
    }
    vf_params p;
    vf_params_default(&p);
    vf_onset on;
    const vf_status s = vf_onset_compute(&p, 0.0, &on);
    printf("%s %s %.17g %.17g\n", vf_version(), vf_status_str(s), on.omega_c_min_rad_s,
           on.omega_onset_rad_s);
    return s == VF_OK ? 0 : 1;
}
