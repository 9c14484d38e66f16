/* fuzz_csv.c - libFuzzer target: the sweep CSV reader of --resume, merge
 * and verify (src/cli/sweep_file.c). The first byte picks the use:
 *   even: a partial file and its checksum records for a fixed study of 3
 *         chains of 3 rows; the next two bytes are the records' length
 *         (little-endian), then the records, then the partial file;
 *   odd:  a finished file as merge and verify read it: header, rows, end
 *         line, and the study rebuilt from the header.
 * Whatever the bytes: no crash, no hang, no leak, and the scan's answer
 * is consistent (what it keeps is inside the file; "complete" means every
 * chain). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../src/cli/sweep_file.h"

static vf_study *study(void)
{
    static vf_study *s;
    if (s)
        return s;
    s = calloc(1, sizeof *s);
    /* the study of `sweep --quantity steady --k lin:10:200:3 --omega
     * 1000,1100,1200 --b 0.01`, so that the corpus can be made by the tool */
    strcpy(s->name, "cli");
    vf_params_default(&s->params);
    vf_steady_options_default(&s->opts);
    vf_design_problem_default(&s->design);
    s->quantity = VF_Q_STEADY;
    vf_error err;
    if (vf_axis_parse("lin:10:200:3", &s->axis[VF_AX_K], &err) ||
        vf_axis_parse("1000,1100,1200", &s->axis[VF_AX_OMEGA], &err) ||
        vf_axis_parse("0.01", &s->axis[VF_AX_B], &err))
        __builtin_trap();
    s->axis_set[VF_AX_K] = s->axis_set[VF_AX_OMEGA] = s->axis_set[VF_AX_B] = 1;
    if (vf_study_check(s, &err) != VF_OK)
        __builtin_trap();
    return s;
}

static void partial(const uint8_t *data, size_t size)
{
    if (size < 2)
        return;
    size_t sl = (size_t)data[0] | (size_t)data[1] << 8;
    data += 2;
    size -= 2;
    if (sl > size)
        sl = size;
    const vf_study *s = study();
    size_t hl;
    char *header = sweep_header_make(s, 1, 1, &hl);
    sweep_reader rows, sums;
    sweep_reader_mem(&sums, (const char *)data, sl);
    sweep_reader_mem(&rows, (const char *)data + sl, size - sl);
    sweep_scan sc;
    int e;
    const int r = sweep_scan_partial(&rows, sl ? &sums : NULL, header, hl, vf_study_id(s), 0,
                                     s->chains, s->chain_length, &sc, &e);
    if (r != 0)
        __builtin_trap(); /* memory cannot fail to be read */
    if (sc.keep < 0 || (size_t)sc.keep > size - sl || sc.chains < 0 || sc.chains > s->chains ||
        (sc.complete && sc.chains != s->chains) ||
        (sc.state == SWEEP_SCAN_ROWS && (size_t)sc.keep < hl))
        __builtin_trap();
    sweep_reader_free(&rows);
    sweep_reader_free(&sums);
    free(header);
}

static void finished(const uint8_t *data, size_t size)
{
    sweep_reader r;
    sweep_reader_mem(&r, (const char *)data, size);
    sweep_header h;
    char why[1200];
    if (sweep_header_read(&r, "fuzz.csv", &h, why, sizeof why) == 0) {
        const char *line;
        ssize_t l = 0;
        for (long i = h.first_row; i <= h.last_row && (l = sweep_getline(&r, &line)) > 0; ++i)
            (void)sweep_row_check(line, (size_t)l, i, h.fields, why, sizeof why);
        long a, b;
        unsigned long long he;
        if ((l = sweep_getline(&r, &line)) > 0)
            (void)sweep_end_parse(line, (size_t)l, &a, &b, &he);
        vf_study *s = malloc(sizeof *s);
        if (s)
            (void)sweep_header_study(&h, s, why, sizeof why);
        vf_study_free(s);
        sweep_header_free(&h);
    }
    sweep_reader_free(&r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    if (data[0] % 2 == 0)
        partial(data + 1, size - 1);
    else
        finished(data + 1, size - 1);
    return 0;
}
