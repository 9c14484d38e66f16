/* stub_sweep_run.c - sweep_run for fuzz_study: instead of running the
 * study it writes its header and reads it back as verify does
 * (src/cli/sweep_file.c); a header that is cut, or that does not rebuild
 * to the same study, is a crash. */
#include <stdlib.h>
#include <string.h>

#include "../src/cli/sweep_file.h"
#include "../src/cli/sweep_run.h"

int sweep_run(const vf_study *s, const sweep_run_options *o)
{
    (void)o;
    size_t len;
    char *h = sweep_header_make(s, 1, 1, &len);
    if (!h)
        return 1;
    if (strlen(h) != len)
        __builtin_trap();
    sweep_reader r;
    sweep_reader_mem(&r, h, len);
    sweep_header hd;
    char why[1200];
    vf_study *back = malloc(sizeof *back);
    if (sweep_header_read(&r, "header", &hd, why, sizeof why) != 0 ||
        hd.study_id != vf_study_id(s) || hd.points != s->points)
        __builtin_trap();
    if (!back || sweep_header_study(&hd, back, why, sizeof why) != 0 ||
        vf_study_id(back) != vf_study_id(s))
        __builtin_trap();
    sweep_header_free(&hd);
    sweep_reader_free(&r);
    vf_study_free(back);
    free(h);
    return 0;
}
