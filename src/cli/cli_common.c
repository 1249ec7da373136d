/* crossdyn CLI: messages and exit codes shared by the commands. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef XD_HAVE_MPI
#include <mpi.h>
#endif

#include "cli/cli_impl.h"
#include "core/clock_impl.h"
#include "io/units_impl.h"
#include "core/number_impl.h"

int xd_cli_exit_code(int code) {
  switch (code) {
  case XD_OK: return 0;
  case XD_ERR_INPUT: return XD_CLI_EXIT_USAGE;
  case XD_ERR_SOLVER: return XD_CLI_EXIT_SOLVER;
  case XD_ERR_IO: return XD_CLI_EXIT_IO;
  case XD_ERR_INTERRUPTED: return 128 + xd_cli_signal_received();
  default: return 1;
  }
}

int xd_cli_fail(const xd_error *err) {
  fprintf(stderr, "crossdyn: error: %s\n",
          err->msg[0] ? err->msg : "unknown failure");
  return xd_cli_exit_code(err->code);
}

/* ---- SIGINT and SIGTERM: a flag the solvers and the loop poll ---- */

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig) { stop_signal = sig; }

void xd_cli_catch_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

const volatile sig_atomic_t *xd_cli_stop_flag(void) { return &stop_signal; }

int xd_cli_signal_received(void) {
  return stop_signal == SIGINT || stop_signal == SIGTERM ? (int)stop_signal
                                                          : SIGTERM;
}

/* ---- MPI: the one place that knows whether the build has it ---- */

#ifdef XD_HAVE_MPI
int xd_cli_mpi_begin(int *argc, char ***argv, int *rank) {
  int size = 1;
  return xd_sweep_mpi_init(argc, argv, rank, &size);
}

int xd_cli_mpi_sweep(const xd_sweep *sw, const xd_sweep_options *o,
                     xd_sweep_result *res, xd_error *err) {
  return xd_sweep_run_mpi(sw, o, res, err);
}

void xd_cli_mpi_barrier(void) { MPI_Barrier(MPI_COMM_WORLD); }

void xd_cli_mpi_end(int mpi) {
  if (mpi) xd_sweep_mpi_finalize();
}
#else
/* without MPI (libcrossdyn_mpi not built) every process is rank 0 of one */
int xd_cli_mpi_begin(int *argc, char ***argv, int *rank) {
  (void)argc, (void)argv;
  *rank = 0;
  return 0;
}

int xd_cli_mpi_sweep(const xd_sweep *sw, const xd_sweep_options *o,
                     xd_sweep_result *res, xd_error *err) {
  return xd_sweep_run(sw, o, res, err);
}

void xd_cli_mpi_barrier(void) {}

void xd_cli_mpi_end(int mpi) { (void)mpi; }
#endif

/* ---- the numbers of the commands' own --set ---- */

/* v as a whole finite decimal number, nothing after it */
static int finite_number(const char *v, double *x) {
  return xd_number_parse(v, x) == 0;
}

int xd_cli_set_number(const char *set, const char *v, double *x) {
  if (finite_number(v, x)) return 0;
  fprintf(stderr, "crossdyn: error: --set %s: expected an SI number\n", set);
  return XD_CLI_EXIT_USAGE;
}

int xd_cli_set_whole(const char *set, const char *v, double lo, double *x) {
  if (finite_number(v, x) && *x >= lo && *x == floor(*x)) return 0;
  fprintf(stderr, "crossdyn: error: --set %s: expected a whole number\n",
          set);
  return XD_CLI_EXIT_USAGE;
}

int xd_cli_set_quantity(const char *what, const char *text, const char *si,
                        double *x) {
  xd_units *u = NULL;
  xd_error err;
  xd_error_clear(&err);
  char why[256] = "";
  int rc = xd_units_create(&u, &err);
  if (rc == XD_OK)
    rc = xd_units_parse_quantity(u, text, si, x, why, sizeof why);
  xd_units_destroy(&u);
  if (rc != XD_OK || !isfinite(*x)) {
    fprintf(stderr, "crossdyn: error: %s = '%s': %s\n", what, text,
            why[0] ? why : "expected a number and a unit");
    return XD_CLI_EXIT_USAGE;
  }
  return 0;
}

void xd_cli_print_stats(FILE *f, const char *title, const xd_solver_stats *st,
                        const xd_solver_type *type) {
  const int fixed = type && (type->caps & XD_SOLVER_FIXED_STEP);
  fprintf(f, "%s (%s):\n", title, type ? type->name : "solver");
  fprintf(f, "  steps                        = %ld\n", st->steps);
  if (!fixed) {
    fprintf(f, "  residual (RHS) evaluations   = %ld\n", st->res_evals);
    fprintf(f, "  Jacobian evaluations         = %ld\n", st->jac_evals);
    fprintf(f, "  linear solver setups         = %ld\n", st->lin_setups);
    fprintf(f, "  nonlinear iterations         = %ld\n", st->nonlin_iters);
    fprintf(f, "  nonlinear convergence fails  = %ld\n", st->nonlin_fails);
    fprintf(f, "  error test failures          = %ld\n", st->err_test_fails);
    fprintf(f, "  restarts (nose kink)         = %ld\n", st->restarts);
  }
  if (fixed && (st->nonlin_iters || st->lin_setups)) {
    /* newmark-paper's active set on a tensionless bed (B1-B4) */
    fprintf(f, "  active-set repeated solves   = %ld\n", st->nonlin_iters);
    fprintf(f, "  refactorisations (set)       = %ld\n", st->lin_setups);
    fprintf(f, "  nodes held at the bed (set)  = %ld\n", st->nonlin_fails);
  }
  fprintf(f, "  last step                    = %.6g s\n", st->last_step);
  if (!fixed) fprintf(f, "  last order                   = %d\n", st->last_order);
}

int xd_cli_usage(const char *what, const char *arg, const char *usage) {
  fprintf(stderr, "crossdyn: error: %s%s%s\n%s", what, arg ? ": " : "",
          arg ? arg : "", usage);
  return XD_CLI_EXIT_USAGE;
}

int xd_cli_create_output(const char *path, const xd_case *c,
                         const char *case_file, const xd_params *p,
                         const xd_beam *beam, const xd_geometry *g,
                         const char *cmdline, xd_output **out, xd_error *err) {
  char *resolved = NULL;
  XD_TRY(xd_case_resolved_text(c, p, &resolved, err));
  int rc = xd_output_create(path, resolved, p, beam, cmdline, out, err);
  free(resolved);
  size_t len = 0, gap_len = 0;
  const char *table = xd_geometry_table_text(g, &len);
  const char *gap = xd_beam_gap_table_text(beam, &gap_len);
  if (rc == XD_OK)
    rc = xd_output_write_sources(*out, case_file ? case_file
                                                 : xd_case_verbatim(c),
                                 table, len, gap, gap_len, err);
  if (rc != XD_OK) xd_output_abort(out, 0);
  return rc;
}

/* Is path the same file as other (both exist)? */
static int same_file(const char *path, const char *other) {
  struct stat a, b;
  return other && other[0] && stat(path, &a) == 0 && stat(other, &b) == 0 &&
         a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

int xd_cli_check_output_against(const char *path, const char *label,
                                const xd_cli_input *in, size_t n_in,
                                xd_error *err) {
  struct stat st;
  if (!path || !path[0])
    return xd_error_set(err, XD_ERR_INPUT, "%s: no output file name given",
                        label);
  /* the message names the path, also when the label does not */
  const char *sep = strstr(label, path) ? "" : " ";
  const char *shown = *sep ? path : "";
  if (strlen(path) + sizeof ".partial" > XD_PATH_MAX)
    return xd_error_set(err, XD_ERR_INPUT, "%s%s%.200s: file name too long",
                        label, sep, shown);
  size_t n = strlen(path);
  const char *why = NULL;
  if (path[n - 1] == '/' || (stat(path, &st) == 0 && S_ISDIR(st.st_mode)))
    why = "is a directory";
  for (size_t i = 0; !why && i < n_in; ++i)
    if (same_file(path, in[i].path)) why = in[i].what;
  if (!why && stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    why = "exists and is not a regular file";
  if (!why) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s%s%s: %s; expected another name for the output",
                      label, sep, shown, why);
}

char *xd_cli_join_args(int argc, char **argv) {
  size_t n = 1;
  for (int i = 0; i < argc; ++i) n += strlen(argv[i]) + 1;
  char *s = calloc(n, 1);
  if (!s) return NULL;
  for (int i = 0; i < argc; ++i) {
    if (i) strcat(s, " ");
    strcat(s, argv[i]);
  }
  return s;
}

/* ---- the postprocess scripts: never the build tree from an install ---- */

/* The directory of the running program (/proc/self/exe), in dir. */
static int exe_dir(char *dir, size_t n) {
  ssize_t len = readlink("/proc/self/exe", dir, n - 1);
  if (len <= 0 || (size_t)len >= n - 1) return 0;
  dir[len] = '\0';
  char *slash = strrchr(dir, '/');
  if (!slash) return 0;
  *slash = '\0';
  return 1;
}

int xd_cli_find_script(const char *name, char *buf, size_t n) {
  const char *env = getenv("CROSSDYN_POSTPROCESS");
  char dir[XD_PATH_MAX];
  if (env && *env)
    snprintf(buf, n, "%s/%s", env, name);
  else if (!exe_dir(dir, sizeof dir))
    return 0;
  else if (strcmp(dir, XD_BUILD_BIN_DIR) == 0)
    snprintf(buf, n, "%s/%s", XD_BUILD_POSTPROCESS_DIR, name);
  else
    snprintf(buf, n, "%s/%s/postprocess/%s", dir, XD_INSTALL_BIN_TO_DATA, name);
  return access(buf, R_OK) == 0;
}

/* ---- progress on standard error, on a terminal only ---- */

int xd_cli_progress_wanted(int quiet) {
  return !quiet && isatty(STDERR_FILENO);
}

void xd_cli_progress_line(void *ctx, double fraction) {
  const xd_cli_progress *pr = ctx;
  fprintf(stderr, "\r%s: %3.0f%%  %.1f s", pr->label, 100.0 * fraction,
          xd_wall_seconds() - pr->t0);
  fflush(stderr);
}

void xd_cli_progress_end(void) {
  fputs("\r\033[K", stderr);
  fflush(stderr);
}

/* ---- --option=VALUE as --option VALUE, for every command ---- */

static char **split_argv; /* reachable until exit: main's argv */

int xd_cli_split_long_options(int *argc, char ***argv) {
  int n = *argc;
  for (int i = 1; i < *argc; ++i)
    n += strncmp((*argv)[i], "--", 2) == 0 && strchr((*argv)[i], '=');
  if (n == *argc) return 0;
  split_argv = calloc((size_t)n + 1, sizeof *split_argv);
  if (!split_argv) return -1;
  int k = 0;
  for (int i = 0; i < *argc; ++i) {
    char *s = (*argv)[i], *eq = strchr(s, '=');
    split_argv[k++] = s;
    if (i == 0 || strncmp(s, "--", 2) != 0 || !eq) continue;
    *eq = '\0'; /* argv's strings are the program's to modify (C11 5.1.2.2.1) */
    split_argv[k++] = eq + 1;
  }
  *argc = k;
  *argv = split_argv;
  return 0;
}
