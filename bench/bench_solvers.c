/* Benchmark (issue #10 items 4 and 5), side by side in one run:
 *
 * 1. one pass in this process: newmark-paper (dt = dx/v) and ida with Hertz
 *    contact at rtol 1e-6 with each linear solver (band, klu), all on the
 *    default case (paper-consistent) at dx = 10 mm: wall and CPU time per
 *    pass (best of repeats), the integrator's statistics, the time per step
 *    and the ratio ida/newmark (goal: <= 5);
 * 2. the linear solvers alone on one Newton matrix of that pass (IDA's
 *    dF/dy + c_j dF/dy', Hertz contact at x_start, c_j = 1.5 / 0.1 ms):
 *    time per setup (factorisation) and per solve, band against klu;
 * 3. the whole `crossdyn run` process against its solve: the process's wall
 *    and CPU time (best of repeats) and the solve's wall time (attribute
 *    wall_time of /pass in the file written), for the default case and for
 *    ida Hertz (goal: process <= 1.3 x solve for the default case).
 *
 *   bench_solvers [repeats] [--crossdyn PATH] [--no-process]
 *
 * repeats defaults to 3; PATH to the crossdyn next to the bench directory.
 * On a loaded machine the minimum is the figure to compare, CPU time before
 * wall time. Prints figures; never fails on time. */
#include <fcntl.h>
#include <hdf5.h>
#include <math.h>
#include <libgen.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "bench_clock.h"
#include "crossdyn/crossdyn.h"
#include "solver/bsys/bsys_impl.h"
#include "solver/linsol/linsol_impl.h"

extern char **environ;

enum { BENCH_MAX_SETS = 8 };

typedef struct {
  const char *label;
  const char *sets[BENCH_MAX_SETS];
} bench_cfg;

typedef struct {
  double wall, cpu;
  xd_solver_stats st;
  long steps;
} pass_figures;

static const bench_cfg cfg_newmark = {
    "newmark-paper, dt = dx/v",
    {"solver.method=newmark-paper", "track.dx=10 mm", NULL}};
static const bench_cfg cfg_ida = {
    "ida hertz, rtol 1e-6, band",
    {"solver.method=ida", "solver.contact=hertz", "solver.rtol=1e-6",
     "track.dx=10 mm", "solver.linear_solver=band", NULL}};
static const bench_cfg cfg_ida_klu = {
    "ida hertz, rtol 1e-6, klu",
    {"solver.method=ida", "solver.contact=hertz", "solver.rtol=1e-6",
     "track.dx=10 mm", "solver.linear_solver=klu", NULL}};

/* Case, beam and geometry of one configuration. */
typedef struct {
  xd_case *c;
  xd_params p;
  xd_beam *beam;
  xd_geometry *geom;
} bench_setup;

static int setup_of(const bench_cfg *b, bench_setup *s, xd_error *err) {
  memset(s, 0, sizeof *s);
  int rc = xd_case_load_file(XD_PAPER_CASE, &s->c, err);
  for (int i = 0; rc == XD_OK && b->sets[i]; ++i)
    rc = xd_case_set(s->c, b->sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(s->c, &s->p, NULL, err);
  if (rc == XD_OK)
    rc = xd_beam_create_from_params(&s->p.track, &s->beam, err);
  if (rc == XD_OK)
    rc = xd_geometry_create(&s->p.geometry, "default", &s->geom, err);
  return rc;
}

static void setup_free(bench_setup *s) {
  xd_geometry_destroy(&s->geom);
  xd_beam_destroy(&s->beam);
  xd_case_destroy(&s->c);
}

/* Best of repeats of one pass (a new result container each time, as the
 * command line does). */
static int time_pass(const bench_cfg *b, int repeats, pass_figures *f,
                     xd_error *err) {
  bench_setup s;
  int rc = setup_of(b, &s, err);
  f->wall = f->cpu = 1e300;
  for (int r = 0; rc == XD_OK && r < repeats; ++r) {
    xd_pass *pass = NULL;
    rc = xd_pass_create(xd_beam_num_nodes(s.beam), &pass, err);
    double w0 = bench_clock(CLOCK_MONOTONIC);
    double c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    if (rc == XD_OK) rc = xd_pass_run(&s.p, s.beam, s.geom, pass, err);
    double w = bench_clock(CLOCK_MONOTONIC) - w0;
    double c = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (rc == XD_OK) {
      f->wall = w < f->wall ? w : f->wall;
      f->cpu = c < f->cpu ? c : f->cpu;
      f->st = pass->stats;
      f->steps = pass->n_steps;
    }
    xd_pass_destroy(&pass);
  }
  setup_free(&s);
  return rc;
}

static void print_pass(const char *label, const pass_figures *f) {
  const xd_solver_stats *s = &f->st;
  long steps = s->steps ? s->steps : f->steps;
  printf("| %-26s | %8.3f | %7.3f | %6ld | %6ld | %4ld | %10ld | %8ld | "
         "%9ld | %10.1f |\n",
         label, f->wall, f->cpu, steps, s->res_evals, s->jac_evals,
         s->lin_setups, s->nonlin_iters, s->err_test_fails,
         steps > 0 ? 1e6 * f->cpu / (double)steps : 0.0);
}

static int bench_passes(int repeats) {
  xd_error err;
  xd_error_clear(&err);
  pass_figures nm, ida, klu;
  printf("## One pass in this process (dx = 10 mm; best of %d)\n\n", repeats);
  printf("| solver                     | wall (s) | cpu (s) | steps  | res    "
         "| jac  | lin_setups | nl_iters | err_fails | cpu/step (us) |\n");
  printf("|---|---|---|---|---|---|---|---|---|---|\n");
  int rc = time_pass(&cfg_newmark, repeats, &nm, &err);
  if (rc == XD_OK) print_pass(cfg_newmark.label, &nm);
  if (rc == XD_OK) rc = time_pass(&cfg_ida, repeats, &ida, &err);
  if (rc == XD_OK) print_pass(cfg_ida.label, &ida);
  if (rc == XD_OK) rc = time_pass(&cfg_ida_klu, repeats, &klu, &err);
  if (rc != XD_OK) {
    fprintf(stderr, "bench_solvers: %s\n", err.msg);
    return 1;
  }
  print_pass(cfg_ida_klu.label, &klu);
  printf("\nratio ida / newmark-paper (goal <= 5): band wall %.2f, cpu %.2f; "
         "klu wall %.2f, cpu %.2f\n\n",
         ida.wall / nm.wall, ida.cpu / nm.cpu, klu.wall / nm.wall,
         klu.cpu / nm.cpu);
  return 0;
}

/* The linear solvers on one Newton matrix of the ida hertz pass. */
typedef struct {
  SUNContext ctx;
  N_Vector y, x, b;
  SUNMatrix J;
} bench_matrix;

static int matrix_of(const bench_setup *bs, xd_bsys *s, bench_matrix *m,
                     xd_error *err) {
  XD_TRY(xd_bsys_init(s, &bs->p, bs->beam, bs->geom, err));
  if (SUNContext_Create(NULL, &m->ctx) != 0)
    return xd_error_set(err, XD_ERR_LIB, "SUNContext_Create failed");
  m->y = N_VNew_Serial(s->nv, m->ctx);
  m->x = N_VNew_Serial(s->nv, m->ctx);
  m->b = N_VNew_Serial(s->nv, m->ctx);
  m->J = SUNSparseMatrix(s->nv, s->nv, xd_bsys_nnz(s), CSC_MAT, m->ctx);
  double *zbuf = calloc(s->N + 1, sizeof *zbuf);
  if (!m->y || !m->x || !m->b || !m->J || !zbuf) {
    free(zbuf);
    return xd_error_set(err, XD_ERR_NOMEM, "bench: out of memory");
  }
  double *y = N_VGetArrayPointer(m->y), *b = N_VGetArrayPointer(m->b);
  int rc = xd_bsys_initial_state(s, &bs->p, bs->beam, y, zbuf, err);
  free(zbuf);
  sunindextype *cp = SUNSparseMatrix_IndexPointers(m->J);
  sunindextype *ri = SUNSparseMatrix_IndexValues(m->J);
  xd_bsys_pattern(s, cp, ri);
  xd_bsys_jacobian(s, 0.0, 1.5 / 1e-4, y, y, cp, ri, SUNSparseMatrix_Data(m->J));
  for (sunindextype i = 0; i < s->nv; ++i) b[i] = 1e-6 * sin(0.37 * (double)i);
  return rc;
}

static void matrix_free(bench_matrix *m) {
  if (m->J) SUNMatDestroy(m->J);
  N_Vector v[] = {m->y, m->x, m->b};
  for (int i = 0; i < 3; ++i)
    if (v[i]) N_VDestroy(v[i]);
  if (m->ctx) SUNContext_Free(&m->ctx);
}

/* Best of repeats of the mean over k setups, then over k solves (us). */
static int time_linsol(xd_linear_solver kind, const xd_bsys *s,
                       bench_matrix *m, int repeats, double *t_setup,
                       double *t_solve, xd_error *err) {
  SUNLinearSolver LS = NULL;
  XD_TRY(xd_linsol_create(kind, s, m->y, m->J, m->ctx, &LS, err));
  const int k_setup = 20, k_solve = 1000;
  *t_setup = *t_solve = 1e300;
  int rc = SUNLinSolSetup(LS, m->J); /* KLU: the symbolic analysis */
  for (int r = 0; rc == 0 && r < repeats; ++r) {
    double c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    for (int k = 0; rc == 0 && k < k_setup; ++k) rc = SUNLinSolSetup(LS, m->J);
    double c1 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    for (int k = 0; rc == 0 && k < k_solve; ++k)
      rc = SUNLinSolSolve(LS, m->J, m->x, m->b, 0.0);
    double c2 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    double ts = 1e6 * (c1 - c0) / k_setup, tv = 1e6 * (c2 - c1) / k_solve;
    *t_setup = ts < *t_setup ? ts : *t_setup;
    *t_solve = tv < *t_solve ? tv : *t_solve;
  }
  SUNLinSolFree(LS);
  return rc == 0 ? XD_OK
                 : xd_error_set(err, XD_ERR_SOLVER, "linear solver: flag %d",
                                rc);
}

static int bench_linsol(int repeats) {
  xd_error err;
  xd_error_clear(&err);
  bench_setup bs;
  xd_bsys s;
  bench_matrix m;
  memset(&s, 0, sizeof s);
  memset(&m, 0, sizeof m);
  double band[2] = {0.0, 0.0}, klu[2] = {0.0, 0.0};
  int rc = setup_of(&cfg_ida, &bs, &err);
  if (rc == XD_OK) rc = matrix_of(&bs, &s, &m, &err);
  if (rc == XD_OK)
    rc = time_linsol(XD_LINEAR_SOLVER_BAND, &s, &m, repeats, &band[0],
                     &band[1], &err);
  if (rc == XD_OK)
    rc = time_linsol(XD_LINEAR_SOLVER_KLU, &s, &m, repeats, &klu[0], &klu[1],
                     &err);
  if (rc == XD_OK) {
    printf("## The linear solvers on one Newton matrix (%ld unknowns; cpu, "
           "best of %d)\n\n", (long)s.nv, repeats);
    printf("| linear solver | setup (us) | solve (us) |\n|---|---|---|\n");
    printf("| band          | %10.1f | %10.1f |\n", band[0], band[1]);
    printf("| klu           | %10.1f | %10.1f |\n\n", klu[0], klu[1]);
    printf("klu / band: setup %.2f, solve %.2f\n\n", klu[0] / band[0],
           klu[1] / band[1]);
  } else {
    fprintf(stderr, "bench_solvers: %s\n", err.msg);
  }
  matrix_free(&m);
  xd_bsys_free(&s);
  setup_free(&bs);
  return rc == XD_OK ? 0 : 1;
}

/* The solve's wall time: attribute wall_time of /pass. */
static double solve_wall(const char *file) {
  double w = -1.0;
  hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return w;
  hid_t a = H5Aopen_by_name(f, "/pass", "wall_time", H5P_DEFAULT,
                            H5P_DEFAULT);
  if (a >= 0) {
    if (H5Aread(a, H5T_NATIVE_DOUBLE, &w) < 0) w = -1.0;
    H5Aclose(a);
  }
  H5Fclose(f);
  return w;
}

static double child_cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* argv of `crossdyn run --set ... -o out` (stdout to /dev/null). */
static int spawn_run(const char *exe, const bench_cfg *b, const char *out) {
  char *argv[2 * BENCH_MAX_SETS + 6];
  int k = 0;
  argv[k++] = (char *)exe;
  argv[k++] = "run";
  for (int i = 0; b && b->sets[i]; ++i) {
    argv[k++] = "--set";
    argv[k++] = (char *)b->sets[i];
  }
  argv[k++] = "-o";
  argv[k++] = (char *)out;
  argv[k] = NULL;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid;
  int rc = posix_spawn(&pid, exe, &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  if (rc == 0 && waitpid(pid, &status, 0) < 0) rc = -1;
  return rc == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

static int time_process(const char *exe, const char *label,
                        const bench_cfg *b, const char *out, int repeats) {
  double wall = 1e300, cpu = 1e300, solve = 1e300;
  for (int r = 0; r < repeats; ++r) {
    remove(out);
    double c0 = child_cpu(), w0 = bench_clock(CLOCK_MONOTONIC);
    if (spawn_run(exe, b, out) != 0) {
      fprintf(stderr, "bench_solvers: %s run failed (%s)\n", exe, label);
      return 1;
    }
    double w = bench_clock(CLOCK_MONOTONIC) - w0, c = child_cpu() - c0;
    double s = solve_wall(out);
    wall = w < wall ? w : wall;
    cpu = c < cpu ? c : cpu;
    solve = s >= 0.0 && s < solve ? s : solve;
  }
  remove(out);
  printf("| %-26s | %8.3f | %7.3f | %9.3f | %9.2f |\n", label, wall, cpu,
         solve, wall / solve);
  return 0;
}

static int bench_processes(const char *exe, int repeats) {
  char dir[] = "/tmp/bench_solvers.XXXXXX";
  if (!mkdtemp(dir)) {
    perror("bench_solvers: mkdtemp");
    return 1;
  }
  char out[sizeof dir + 16];
  snprintf(out, sizeof out, "%s/run.h5", dir);
  printf("## The `crossdyn run` process against its solve (%s; best of %d)"
         "\n\n", exe, repeats);
  printf("| case                       | process wall (s) | process cpu (s) "
         "| solve wall (s) | process / solve |\n");
  printf("|---|---|---|---|---|\n");
  int rc = time_process(exe, "default (newmark-paper)", NULL, out, repeats);
  if (rc == 0) rc = time_process(exe, cfg_ida.label, &cfg_ida, out, repeats);
  rmdir(dir);
  printf("\n(goal: process <= 1.3 x solve for the default case)\n");
  return rc;
}

/* crossdyn next to the directory of this executable. */
static void default_exe(char *buf, size_t n) {
  char self[4096];
  ssize_t k = readlink("/proc/self/exe", self, sizeof self - 1);
  if (k <= 0) {
    snprintf(buf, n, "crossdyn");
    return;
  }
  self[k] = '\0';
  snprintf(buf, n, "%s/../crossdyn", dirname(self));
}

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  int repeats = 3, process = 1;
  char exe[4200];
  default_exe(exe, sizeof exe);
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--no-process") == 0) process = 0;
    else if (strcmp(argv[i], "--crossdyn") == 0 && i + 1 < argc)
      snprintf(exe, sizeof exe, "%s", argv[++i]);
    else repeats = atoi(argv[i]);
  }
  if (repeats < 1) repeats = 1;
  printf("paper-consistent case (the embedded default)\n\n");
  int rc = bench_passes(repeats);
  if (rc == 0) rc = bench_linsol(repeats);
  if (rc == 0 && process) rc = bench_processes(exe, repeats);
  return rc;
}
