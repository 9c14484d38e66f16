/* main.c - the vibroforce command: dispatches to one subcommand per design
 * question (simulate, onset, steady, kc, omega, flexure, sweep, merge,
 * design, verify, fit, uq, planar). Library calls never print; the commands decide what to
 * print and which exit code to use (0 ok, 2 bad input, 3 a computed non-ok
 * status, 1 an I/O failure); cli_finish makes the code of an I/O failure 1
 * wherever it was found and gives --json its error object. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct {
    const char *name;
    int (*run)(int, char **);
    const char *summary;
} command;

static const command commands[] = {
    {"simulate", cmd_simulate, "event-driven simulation of the hybrid model; trace to CSV"},
    {"onset", cmd_onset, "omega_c_min (eq 7), the locomotion onset and lift-off"},
    {"locomotion", cmd_locomotion, "the free platform's steady cycle, drift and speed"},
    {"planar", cmd_planar, "the planar platform (eqs 3-4): speed and turning rate of two motors"},
    {"steady", cmd_steady, "certified steady state against a wall (eqs 22-27, 29-30)"},
    {"kc", cmd_kc, "critical stiffness k_c: the permissible range 0 < k < k_c"},
    {"omega", cmd_omega, "motor speed for a target mean force (eq 31)"},
    {"flexure", cmd_flexure, "aluminium flexure stiffness and sizing (eqs 32-35)"},
    {"sweep", cmd_sweep, "(k, omega, b) studies to CSV: threads, resume, shards"},
    {"merge", cmd_merge, "join the shards of one study into the single-run file"},
    {"design", cmd_design, "inverse design with NLopt under force/ripple/stress limits"},
    {"verify", cmd_verify, "check a sweep file's rows and recompute a sample of them"},
    {"fit", cmd_fit, "calibrate friction, m r, k, b to measured forces, with uncertainty"},
    {"uq", cmd_uq, "probability and quantiles of the push under uncertain parameters"},
    {"statuses", cmd_statuses, "every status token the tool prints, with its meaning"},
};
static const int ncommands = sizeof commands / sizeof commands[0];

static void usage(FILE *f)
{
    fputs("Usage: vibroforce COMMAND [OPTION]...\n"
          "Design the manipulator of a microrobot driven by two vibrating motors\n"
          "(Vartholomeos and Papadopoulos, IEEE Trans. Robotics 2008).\n\n"
          "Commands:\n",
          f);
    for (int i = 0; i < ncommands; ++i)
        fprintf(f, "  %-11s %s\n", commands[i].name, commands[i].summary);
    fputs("\n  vibroforce COMMAND --help   options of one command\n"
          "  vibroforce --version        versions of vibroforce and its libraries\n"
          "  vibroforce statuses         every status token, its meaning and exit code\n\n"
          "Exit status: 0 ok, 1 I/O failure (or out of memory), 2 bad input, 3 a\n"
          "computed result whose status is not ok (not converged, not physical, ...)\n"
          "or a file that does not verify, 130 / 143 a sweep interrupted by SIGINT /\n"
          "SIGTERM. With --json a failure also prints {\"status\": ..., \"message\": ...}.\n"
          "Every result carries a status: ok, or the check that failed (vibroforce\n"
          "statuses lists them all).\n",
          f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EXIT_BAD_INPUT;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        cli_print_version(stdout);
        return 0;
    }
    /* a file size limit (ulimit -f) is a write error to report, not a
     * signal that kills the run without a word */
    signal(SIGXFSZ, SIG_IGN);
    int json = 0;
    for (int i = 2; i < argc && strcmp(argv[i], "--") != 0; ++i)
        if (strcmp(argv[i], "--json") == 0)
            json = 1;
    for (int i = 0; i < ncommands; ++i)
        if (strcmp(argv[1], commands[i].name) == 0)
            return cli_finish(commands[i].run(argc - 1, argv + 1), json);
    cli_error("unknown command '%s' (see vibroforce --help)", argv[1]);
    return EXIT_BAD_INPUT;
}
