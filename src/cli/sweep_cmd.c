/* crossdyn sweep: many cases from a sweep file (docs/sweeps.md).
 *
 *   crossdyn sweep SWEEP.ini --list
 *   crossdyn sweep SWEEP.ini -o DIR [--quiet]          serial, or under
 *   mpirun -n P crossdyn sweep SWEEP.ini -o DIR        the MPI work queue
 *   crossdyn sweep SWEEP.ini -o DIR --case N           one case (Slurm
 *                                     arrays: N from SLURM_ARRAY_TASK_ID)
 *   crossdyn sweep SWEEP.ini -o DIR --index            the index only
 *
 * Exit status: 0 every case done, 2 bad sweep file or usage (nothing
 * written) or a DIR of another sweep, 4 I/O failure, 5 some cases failed
 * or were not run (each recorded in the index), 130/143 interrupted. --case
 * exits with the case's own status (0, 2, 3, 4, 130, 143). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli_impl.h"
#include "core/partial_impl.h"
#include "crossdyn/sweep.h"

#define XD_CLI_EXIT_SOME_FAILED 5

static const char sweep_usage[] =
    "usage: crossdyn sweep SWEEP.ini --list\n"
    "       crossdyn sweep SWEEP.ini -o DIR [--case [N] | --index] [--quiet]\n"
    "       mpirun -n P crossdyn sweep SWEEP.ini -o DIR [--quiet]\n"
    "  --list     the cases (index, expected cost, overrides); nothing run\n"
    "  -o DIR     DIR/case-NNNN.h5 per case, DIR/index.csv, DIR/index.h5;\n"
    "             run again, it skips the cases done and runs the rest\n"
    "  --case N   case N only (no N: $SLURM_ARRAY_TASK_ID); no index\n"
    "  --index    write DIR's index from its files; nothing run\n"
    "  --quiet    no progress lines\n"
    "exit status: 0 every case done, 2 bad input (nothing written), 4 I/O\n"
    "failure, 5 some cases failed or not run (see the index), 130/143\n"
    "interrupted (the same command continues)\n";

typedef struct {
  const char *sweep, *dir, *case_text;
  int list, one_case, index, quiet;
} sweep_args;

static int parse(int argc, char **argv, sweep_args *a) {
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(sweep_usage, stdout);
      return -1;
    } else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) {
      if (i + 1 >= argc)
        return xd_cli_usage("-o needs a directory", NULL, sweep_usage);
      a->dir = argv[++i];
    } else if (strcmp(s, "--case") == 0) {
      a->one_case = 1;
      if (i + 1 < argc && argv[i + 1][0] >= '0' && argv[i + 1][0] <= '9')
        a->case_text = argv[++i];
    } else if (strcmp(s, "--list") == 0) {
      a->list = 1;
    } else if (strcmp(s, "--index") == 0) {
      a->index = 1;
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
    } else if (s[0] == '-' && s[1]) {
      return xd_cli_usage("unknown option", s, sweep_usage);
    } else if (!a->sweep) {
      a->sweep = s;
    } else {
      return xd_cli_usage("more than one sweep file given", s, sweep_usage);
    }
  }
  if (!a->sweep) return xd_cli_usage("no sweep file given", NULL, sweep_usage);
  if (a->list + a->one_case + a->index > 1)
    return xd_cli_usage("give one of --list, --case, --index", NULL,
                        sweep_usage);
  if (!a->list && !a->dir)
    return xd_cli_usage("-o DIR is needed (or --list)", NULL, sweep_usage);
  return 0;
}

/* ---- the runner: the path of `crossdyn run` ---- */

static int file_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static int runner(void *ctx, const xd_case *c, xd_params *p, const char *path,
                  const char *cmdline, xd_error *err) {
  (void)ctx;
  char partial[XD_PATH_MAX + 16];
  snprintf(partial, sizeof partial, "%s.partial", path);
  int resume = p->longterm.cycles > 0 && file_exists(partial);
  xd_cli_case_run r = {c,       NULL, NULL, path, cmdline,
                       resume ? path : NULL, NULL, 1, 0};
  int rc = xd_cli_run_case(&r, p, err);
  /* a .partial it cannot continue (no snapshot yet, or torn by a killed
   * rank: an HDF5 read error) is run afresh (the output truncates it),
   * unless another process is writing it */
  long pid = 0;
  if (resume && (rc == XD_ERR_INPUT || rc == XD_ERR_IO) &&
      !xd_partial_busy(path, &pid)) {
    xd_error_clear(err);
    r.restart_path = NULL;
    rc = xd_cli_run_case(&r, p, err);
  }
  return rc;
}

/* ---- the commands ---- */

static void list_cases(const xd_sweep *sw) {
  size_t n = xd_sweep_num_cases(sw);
  printf("# sweep %s: %zu case%s\n# case  expected_cost  overrides\n",
         xd_sweep_name(sw), n, n == 1 ? "" : "s");
  for (size_t i = 0; i < n; ++i) {
    printf("%6zu  %13.3g ", i, xd_sweep_cost(sw, i));
    for (size_t k = 0; k < xd_sweep_num_overrides(sw, i); ++k)
      printf(" %s", xd_sweep_override(sw, i, k));
    printf("\n");
  }
}

static int case_number(const sweep_args *a, const xd_sweep *sw, size_t *i) {
  const char *t = a->case_text ? a->case_text : getenv("SLURM_ARRAY_TASK_ID");
  if (!t)
    return xd_cli_usage("--case: no N given and SLURM_ARRAY_TASK_ID is not "
                        "set", NULL, sweep_usage);
  char *end = NULL;
  unsigned long long v = strtoull(t, &end, 10);
  if (!end || *end || t[0] == '-' || v >= xd_sweep_num_cases(sw)) {
    fprintf(stderr,
            "crossdyn: error: --case %s: expected a case index in [0, %zu] "
            "(%s has %zu cases)\n",
            t, xd_sweep_num_cases(sw) ? xd_sweep_num_cases(sw) - 1 : 0,
            a->sweep, xd_sweep_num_cases(sw));
    return XD_CLI_EXIT_USAGE;
  }
  *i = (size_t)v;
  return 0;
}

static int run_one(const sweep_args *a, const xd_sweep *sw,
                   const xd_sweep_options *o) {
  size_t i = 0;
  int code = case_number(a, sw, &i);
  if (code) return code;
  xd_error err;
  xd_error_clear(&err);
  xd_sweep_result r;
  memset(&r, 0, sizeof r);
  int rc = xd_sweep_check_case(sw, a->dir, i, &r, &err);
  if (rc == XD_OK && r.status == XD_SWEEP_DONE) {
    if (!a->quiet)
      printf("sweep: case %zu is done (%s/case-%04zu.h5): nothing to run\n",
             i, a->dir, i);
  } else if (rc == XD_OK) {
    xd_cli_catch_signals();
    rc = xd_sweep_run_case(sw, i, o, 0, &r, &err);
    if (rc == XD_OK && r.status != XD_SWEEP_DONE)
      rc = xd_error_set(&err, r.code ? r.code : XD_ERR_LIB, "case %zu: %s", i,
                        r.message);
  }
  free(r.snapshot_cycle);
  free(r.snapshot_nose_settlement);
  return rc == XD_OK ? 0 : xd_cli_fail(&err);
}

/* The outcome of a sweep or index: 0, or 5 naming what is not done. */
static int outcome(const sweep_args *a, const xd_sweep *sw,
                   const xd_sweep_result *res) {
  size_t n = xd_sweep_num_cases(sw), done = 0, failed = 0;
  for (size_t i = 0; i < n; ++i) {
    done += res[i].status == XD_SWEEP_DONE;
    failed += res[i].status == XD_SWEEP_FAILED;
  }
  if (!a->quiet)
    printf("sweep %s: %zu case%s, %zu done, %zu failed, %zu not run; "
           "%s/index.csv\n",
           xd_sweep_name(sw), n, n == 1 ? "" : "s", done, failed,
           n - done - failed, a->dir);
  if (done == n) return 0;
  fprintf(stderr,
          "crossdyn: error: sweep %s: %zu of %zu cases failed or not run "
          "(their status and message: %s/index.csv)\n",
          xd_sweep_name(sw), n - done, n, a->dir);
  return XD_CLI_EXIT_SOME_FAILED;
}

static int run_all(const sweep_args *a, const xd_sweep *sw,
                   const xd_sweep_options *o, int mpi, int rank) {
  xd_error err;
  xd_error_clear(&err);
  xd_sweep_result *res = xd_sweep_results_create(xd_sweep_num_cases(sw), &err);
  if (!res) return xd_cli_fail(&err);
  int rc;
  if (a->index) {
    struct stat st;
    rc = stat(a->dir, &st) == 0
             ? xd_sweep_check_dir(sw, a->dir, res, &err)
             : xd_error_set(&err, XD_ERR_INPUT, "-o %s: no such directory",
                            a->dir);
    if (rc == XD_OK) rc = xd_sweep_write_index(sw, a->dir, res, &err);
  } else {
    xd_cli_catch_signals();
    rc = mpi ? xd_cli_mpi_sweep(sw, o, res, &err)
             : xd_sweep_run(sw, o, res, &err);
  }
  int code = 0;
  if (rank != 0)
    code = rc == XD_OK ? 0 : xd_cli_exit_code(rc);
  else
    code = rc == XD_OK ? outcome(a, sw, res) : xd_cli_fail(&err);
  xd_sweep_results_free(&res, xd_sweep_num_cases(sw));
  return code;
}

static int sweep(const sweep_args *a, int argc, char **argv, int mpi,
                 int rank) {
  (void)argc;
  xd_error err;
  xd_error_clear(&err);
  xd_sweep *sw = NULL;
  if (xd_sweep_load_file(a->sweep, rank == 0 ? stderr : NULL, &sw, &err) !=
      XD_OK)
    return rank == 0 ? xd_cli_fail(&err) : xd_cli_exit_code(err.code);
  int code = 0;
  if (a->list) {
    if (rank == 0) list_cases(sw);
  } else {
    char command[3 * XD_PATH_MAX];
    snprintf(command, sizeof command, "%s sweep %s -o %s", argv[0], a->sweep,
             a->dir);
    xd_sweep_options o = {a->dir, runner, NULL, command,
                          a->quiet ? NULL : stdout, xd_cli_stop_flag()};
    code = a->one_case ? run_one(a, sw, &o) : run_all(a, sw, &o, mpi, rank);
  }
  xd_sweep_destroy(&sw);
  return code;
}

int xd_cli_sweep(int argc, char **argv) {
  sweep_args a;
  memset(&a, 0, sizeof a);
  int code = parse(argc, argv, &a);
  if (code) return code < 0 ? 0 : code;
  int mpi = 0, rank = 0;
  /* --case, --index and --list are one process's work: no MPI */
  if (!a.one_case && !a.index && !a.list)
    mpi = xd_cli_mpi_begin(&argc, &argv, &rank);
  code = sweep(&a, argc, argv, mpi, rank);
  xd_cli_mpi_end(mpi);
  return code;
}
