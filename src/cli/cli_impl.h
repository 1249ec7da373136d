/* crossdyn CLI (private): what the commands share. */
#ifndef CROSSDYN_CLI_IMPL_H
#define CROSSDYN_CLI_IMPL_H

#include <stdio.h>

#include "crossdyn/crossdyn.h"

/* A resolved run: everything the long-term command needs. */
typedef struct {
  const xd_params *params;
  xd_beam *beam;
  xd_geometry *geom;
  const xd_case *c;
  const char *case_file;    /* the case file as given when not c's (rerun) */
  const char *path;         /* the result: PATH (written as PATH.partial) */
  const char *cmdline;
  const char *restart_path; /* --restart FILE, or NULL */
  const char *case_path;    /* the case file named on the command line */
  int quiet;
  int stats; /* --stats: the counters after the run (stdout) */
} xd_cli_run;

int xd_cli_run_longterm(const xd_cli_run *r, xd_error *err);

/* One resolved case to a file, the path of `crossdyn run` (main.c): one
 * pass, or the long-term loop when [longterm] cycles > 0 or restart_path is
 * given; messages on stdout unless quiet. The sweep's runner. */
typedef struct {
  const xd_case *c;
  const char *case_file;  /* the case file as given when not c's (rerun) */
  const xd_input_record *rec; /* rerun: what the file records (its
                                 embedded tables), or NULL */
  const char *path;         /* the result (written as PATH.partial) */
  const char *cmdline;
  const char *restart_path; /* --restart FILE, or NULL */
  const char *case_path;    /* the case file named on the command line */
  int quiet;
  int stats; /* --stats: the solver's counters after the run (stdout) */
} xd_cli_case_run;
int xd_cli_run_case(const xd_cli_case_run *r, xd_params *p, xd_error *err);

/* The runner of calibrate and predict (calibrate_cmd.c): xd_cli_run_case
 * afresh, a stale PATH.partial removed. */
int xd_cli_fresh_runner(void *ctx, const xd_case *c, xd_params *p,
                        const char *path, const char *cmdline, xd_error *err);

/* crossdyn sweep (sweep_cmd.c); returns the exit status. */
int xd_cli_sweep(int argc, char **argv);

/* MPI for the commands that run under mpirun (sweep, calibrate, predict),
 * so that only cli_common.c knows whether the program was built with it
 * (XD_HAVE_MPI) and includes <mpi.h>. xd_cli_mpi_begin: MPI initialised
 * when the process was started by mpirun (xd_sweep_mpi_init): 1 and this
 * rank; else, or without MPI in the build, 0 and rank 0. The sweep and the
 * barrier are for a process where it returned 1: xd_sweep_run_mpi and
 * MPI_Barrier (xd_sweep_run and nothing in a build without MPI).
 * xd_cli_mpi_end(mpi): MPI_Finalize when mpi. */
int xd_cli_mpi_begin(int *argc, char ***argv, int *rank);
int xd_cli_mpi_sweep(const xd_sweep *sw, const xd_sweep_options *o,
                     xd_sweep_result *res, xd_error *err);
void xd_cli_mpi_barrier(void);
void xd_cli_mpi_end(int mpi);

/* The number VALUE of the command's own "--set KEY=VALUE" (set: the whole
 * argument, named in the message): 0, or the usage exit status (2) after
 * "--set SET: expected an SI number" (any finite number) or "expected a
 * whole number" (an integer >= lo). */
int xd_cli_set_number(const char *set, const char *v, double *x);
int xd_cli_set_whole(const char *set, const char *v, double lo, double *x);
/* A quantity with its unit ("2 um"), converted to the SI unit si; exit 2
 * with a message naming what on failure. */
int xd_cli_set_quantity(const char *what, const char *text, const char *si,
                        double *x);

#include <signal.h>

/* Exit status: 0 ok, 1 internal error, 2 bad input or usage, 3 solver
 * failure, 4 I/O failure, 128 + signal after SIGINT (130) or SIGTERM (143). */
#define XD_CLI_EXIT_USAGE 2
#define XD_CLI_EXIT_SOLVER 3
#define XD_CLI_EXIT_IO 4
int xd_cli_exit_code(int code);

/* SIGINT and SIGTERM set a flag (the solvers and the long-term loop poll it
 * and stop with XD_ERR_INTERRUPTED); the signal that came. */
void xd_cli_catch_signals(void);
const volatile sig_atomic_t *xd_cli_stop_flag(void);
int xd_cli_signal_received(void);

/* Print "crossdyn: error: <msg>" and return the exit status of its code. */
int xd_cli_fail(const xd_error *err);
/* Create PATH.partial with the run's provenance: the resolved case, the
 * case file as given (case_file, or the case's own text when NULL) and
 * the geometry table's bytes. */
int xd_cli_create_output(const char *path, const xd_case *c,
                         const char *case_file, const xd_params *p,
                         const xd_beam *beam, const xd_geometry *g,
                         const char *cmdline, xd_output **out, xd_error *err);
/* An output path that is a directory (or not a regular file) or one of
 * the command's inputs is bad input; each input with what the message says
 * of it ("is the campaign file"), a NULL path skipped; label names where
 * the path came from ("-o x.h5", "case.ini: [output] file = 'x.h5'"), and
 * the message names the path. */
typedef struct {
  const char *path, *what;
} xd_cli_input;
int xd_cli_check_output_against(const char *path, const char *label,
                                const xd_cli_input *in, size_t n_in,
                                xd_error *err);

/* The command line as one string (malloc'ed; NULL when out of memory). */
char *xd_cli_join_args(int argc, char **argv);

/* The path of postprocess/NAME in buf: $CROSSDYN_POSTPROCESS/NAME, else,
 * for the build tree's program, the source tree's postprocess/, else (an
 * installed program) DATADIR/crossdyn/postprocess/NAME relative to the
 * program's own location (/proc/self/exe). 1 if it is readable. */
int xd_cli_find_script(const char *name, char *buf, size_t n);

/* Progress on standard error, on a terminal only: wanted unless quiet or
 * stderr is not a terminal; xd_cli_progress_line is an xd_pass progress
 * callback (ctx: an xd_cli_progress) drawing "LABEL:  42%  3.1 s" in
 * place; xd_cli_progress_end clears the line. */
typedef struct {
  const char *label;
  double t0; /* xd_wall_seconds() at the start */
} xd_cli_progress;
int xd_cli_progress_wanted(int quiet);
void xd_cli_progress_line(void *ctx, double fraction);
void xd_cli_progress_end(void);

/* Every long option "--name=VALUE" after the program name as the two
 * arguments "--name" "VALUE" (so --output=FILE is -o FILE, for every
 * command); argc and argv are replaced. 0, or -1 when out of memory. */
int xd_cli_split_long_options(int *argc, char ***argv);

/* --stats: the integrator's counters st (xd_solver_stats) under the
 * heading title, one "name = value" line each, as SUNDIALS' examples print
 * their final statistics; type: the solver (a fixed-step one fills steps
 * and last_step only, and only those are printed). */
void xd_cli_print_stats(FILE *f, const char *title, const xd_solver_stats *st,
                        const xd_solver_type *type);

/* Print a usage error followed by the command's usage text; returns 2. */
int xd_cli_usage(const char *what, const char *arg, const char *usage);

#endif
