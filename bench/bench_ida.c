/* Benchmark: time per pass of the default case (paper-consistent) at
 * dx = 10 mm for ida (hertz contact at rtol 1e-6 and 1e-8, rigid contact at
 * rtol 1e-6) and newmark-paper (dt = dx/v), with the integrator statistics
 * (xd_pass.stats). Wall time and process CPU time (on a loaded machine the
 * CPU time is the better figure). Prints figures; never fails on time.
 *
 *   bench_ida [repeats] [--no-rigid]     (best of repeats, default 1)
 *
 * (max_order 5 is left out: at dx = 10 mm IDA crawls, minutes per pass.)
 *
 * Goal (issue #3): ida at rtol 1e-6 (hertz) within 2 s per pass. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_case.h"

typedef struct {
  const char *label;
  const char *sets[8];
} bench_cfg;

static int bench_one(const bench_cfg *b, int repeats) {
  xd_error err;
  xd_error_clear(&err);
  bench_case bc;
  double wall, cpu;
  int rc = bench_case_open(&bc, b->sets, &err);
  if (rc == XD_OK) rc = bench_case_time(&bc, repeats, &wall, &cpu, &err);
  if (rc == XD_OK) {
    const xd_pass *pass = bc.pass;
    const xd_solver_stats *s = &pass->stats;
    printf("| %-26s | %7.3f | %7.3f | %7ld | %7ld | %6ld | %6ld | %7ld | "
           "%5ld | %5ld | %3ld | %9.3g | %d | %8.2f | %7.2f |\n",
           b->label, wall, cpu, s->steps ? s->steps : pass->n_steps,
           s->res_evals, s->jac_evals, s->lin_setups, s->nonlin_iters,
           s->nonlin_fails, s->err_test_fails, s->restarts, s->last_step,
           s->last_order, 1e-3 * bench_case_peak(&bc), pass->nose_impulse);
  } else {
    fprintf(stderr, "bench_ida: %s: %s\n", b->label, err.msg);
  }
  bench_case_close(&bc);
  return rc;
}

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  int repeats = 1, rigid = 1;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--no-rigid") == 0) rigid = 0;
    else repeats = atoi(argv[i]);
  }
  if (repeats < 1) repeats = 1;
  const bench_cfg cfg[] = {
      {"newmark-paper, dt = dx/v", {"solver.method=newmark-paper", NULL}},
      {"ida hertz, rtol 1e-6",
       {"solver.method=ida", "solver.contact=hertz", NULL}},
      {"ida hertz, rtol 1e-8",
       {"solver.method=ida", "solver.contact=hertz", "solver.rtol=1e-8",
        "solver.atol=1e-11 m", "solver.atol_velocity=1e-6 m/s", NULL}},
      {"ida rigid, rtol 1e-6", {"solver.method=ida", NULL}},
  };
  size_t n = sizeof cfg / sizeof cfg[0];
  printf("paper-consistent case, dx = 10 mm (3001 nodes), default output "
         "interval dx/v; best of %d\n\n",
         repeats);
  printf("| %-26s | wall (s) | cpu (s) | steps | res | jac | lin_setups | "
         "nl_iters | nl_fails | err_fails | restarts | last h (s) | order | "
         "peak F_C (kN) | J (N s) |\n",
         "solver");
  printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int rc = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!rigid && strstr(cfg[i].label, "rigid")) continue;
    if (bench_one(&cfg[i], repeats) != XD_OK) rc = 1;
  }
  return rc;
}
