/* ini_file.h - INI files read with inih, with the file and line of every
 * value, and strict rules: anything unknown or ambiguous is an error that
 * names its line. What is accepted (README "INI files"):
 *   - a regular file of at most 1 MiB (not a device, pipe or folder);
 *   - lines "[section]", "key = value", comments starting with ';' or '#'
 *     and blank lines; a value may end in an inline comment " ; ...";
 *     leading and trailing blanks are ignored, and so is a "\r" before the
 *     newline and one UTF-8 byte order mark at the start of the file;
 *   - only known sections and keys, each key at most once per section
 *     (even with the same value);
 * and what is refused: ':' as the separator, text after "]", an empty
 * key, a NUL byte or any other control character but tab, lines longer
 * than 198 characters once trimmed. There are no continuation lines: an
 * indented line is a line of its own. */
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

/* The largest INI file read. */
#define CLI_INI_MAX_BYTES (1L << 20)

/* What cli_ini_load returns on failure: the content is wrong (-1), or the
 * file could not be opened or read (CLI_INI_IO). */
enum { CLI_INI_BAD = -1, CLI_INI_IO = -2 };

/* 0 on success; CLI_INI_BAD or CLI_INI_IO with a complete one-line
 * message in err ("path:line: ..."). `what` names the file in messages
 * ("params file"). The file is recorded as an input (out_file.h). */
int cli_ini_load(const char *what, const char *path, const cli_ini_section *sections,
                 int nsections, cli_ini_fn fn, void *user, char *err,
                 size_t n);

/* The same on `len` bytes already read (`path` names them in messages). */
int cli_ini_parse(const char *path, const char *data, size_t len,
                  const cli_ini_section *sections, int nsections, cli_ini_fn fn,
                  void *user, char *err, size_t n);

/* Prints the message of a failed cli_ini_load as an input or an I/O error
 * (cli.h), by its return value r. */
void cli_ini_report(int r, const char *err);

#endif
