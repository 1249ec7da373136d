/* crossdyn CLI (private): what the commands share. */
#ifndef CROSSDYN_CLI_IMPL_H
#define CROSSDYN_CLI_IMPL_H

#include "crossdyn/crossdyn.h"

/* A resolved run: everything the long-term command needs. */
typedef struct {
  const xd_params *params;
  xd_beam *beam;
  xd_geometry *geom;
  const char *case_text, *path, *cmdline;
  const char *restart_path; /* --restart FILE, or NULL */
  int quiet;
} xd_cli_run;

int xd_cli_run_longterm(const xd_cli_run *r, xd_error *err);

/* Exit status for bad input or usage. */
#define XD_CLI_EXIT_USAGE 2

/* Print "crossdyn: error: <msg>" and return the exit status: 2 for bad
 * input, 1 for other failures. */
int xd_cli_fail(const xd_error *err);
/* Print a usage error followed by the command's usage text; returns 2. */
int xd_cli_usage(const char *what, const char *arg, const char *usage);

#endif
