/* fuzz_ini.c - libFuzzer target: the INI parser (src/cli/ini_file.c) with
 * the model sections of a --params file (src/cli/cli_common.c). Whatever
 * the bytes: no crash, no hang, no leak; a failure is one line that names
 * the file and a line ("fuzz.ini:N: ...") and holds no control character
 * but a tab (a key may hold one; cli_error shows it escaped);
 * a success records only finite values. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../src/cli/cli.h"
#include "../src/cli/ini_file.h"

extern const cli_ini_section cli_param_sections[3];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cli_params cp;
    cli_params_init(&cp);
    cp.ini_layer = CLI_LAYER_PARAMS;
    char err[1024] = "";
    const int r = cli_ini_parse("fuzz.ini", (const char *)data, size, cli_param_sections, 3,
                                cli_params_ini_key, &cp, err, sizeof err);
    if (r != 0) {
        if (r != CLI_INI_BAD || strncmp(err, "fuzz.ini:", 9) != 0)
            __builtin_trap();
        for (const unsigned char *p = (const unsigned char *)err; *p; ++p)
            if ((*p < 0x20 && *p != '\t') || *p == 0x7f)
                __builtin_trap();
        return 0;
    }
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        if (cp.layer[CLI_LAYER_PARAMS][f].level >= 0 && !isfinite(cp.layer[CLI_LAYER_PARAMS][f].value))
            __builtin_trap();
    return 0;
}
