/* crossdyn CLI (private): the compare command (src/cli/compare_cmd.c). */
#ifndef CROSSDYN_CLI_COMPARE_CMD_H
#define CROSSDYN_CLI_COMPARE_CMD_H

/* crossdyn compare REF.h5 OTHER ...: returns the exit status. */
int xd_cli_compare(int argc, char **argv);

#endif
