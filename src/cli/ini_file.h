/* ini_file.h - INI files read with inih, with the file and line of every
 * value, and strict sections and keys: anything unknown is an error that
 * names it and its line. */
#ifndef VIBROFORCE_INI_FILE_H
#define VIBROFORCE_INI_FILE_H

#include <stddef.h>

typedef struct cli_ini_section {
    const char *name;
    const char *const *keys; /* NULL-terminated */
} cli_ini_section;

/* Called for each key; `where` is "path:line". Return 0, or -1 with a
 * message (without the location) in err. */
typedef int (*cli_ini_fn)(void *user, const char *section, const char *key,
                          const char *value, const char *where, char *err,
                          size_t n);

/* 0 on success; -1 with a complete one-line message in err
 * ("path:line: ..."). `what` names the file in messages ("params file").
 * Keys given twice are errors. */
int cli_ini_load(const char *what, const char *path, const cli_ini_section *sections,
                 int nsections, cli_ini_fn fn, void *user, char *err,
                 size_t n);

#endif
