/* crossdyn CLI: messages and exit codes shared by the commands. */
#include <stdio.h>

#include "cli/cli_impl.h"

int xd_cli_fail(const xd_error *err) {
  fprintf(stderr, "crossdyn: error: %s\n",
          err->msg[0] ? err->msg : "unknown failure");
  return err->code == XD_ERR_INPUT ? XD_CLI_EXIT_USAGE : 1;
}

int xd_cli_usage(const char *what, const char *arg, const char *usage) {
  fprintf(stderr, "crossdyn: error: %s%s%s\n%s", what, arg ? ": " : "",
          arg ? arg : "", usage);
  return XD_CLI_EXIT_USAGE;
}
