/* crossdyn CLI (private): the measurement commands, sensor, trajectory and
 * campaign (src/cli/measure_cmd.c and siblings). */
#ifndef CROSSDYN_CLI_MEASURE_CMD_H
#define CROSSDYN_CLI_MEASURE_CMD_H

#include "crossdyn/crossdyn.h"

typedef struct {
  const char **inputs; /* positional files */
  int n_inputs;
  const char **sets; /* --set */
  int n_sets;
  const char *out;       /* -o */
  const char *case_path; /* --case */
  const char *compare;   /* --compare */
  double cycle;          /* --cycle, NAN when not given */
  int quiet;
  char *cmdline;
} xd_cli_measure_args;

/* Parse the options after the command; 0, an exit code, or -1 after
 * --help. */
int xd_cli_measure_parse(int argc, char **argv, const char *usage,
                         xd_cli_measure_args *a);
void xd_cli_measure_free(xd_cli_measure_args *a);
/* Apply the --set of the listed sections (NULL-terminated); others are
 * bad input. */
int xd_cli_apply_sets(xd_case *c, const xd_cli_measure_args *a,
                      const char *const *sections, xd_error *err);

int xd_cli_sensor(int argc, char **argv);
int xd_cli_campaign(int argc, char **argv);
int xd_cli_trajectory(int argc, char **argv);

#endif
