/* Benchmark: wall time of one newmark-paper pass of the default case
 * (paper-consistent) at dx = 40, 20, 10, 5 mm with dt = dx/v.
 * Prints figures; never fails on time. Usage: bench_pass [repeats] */
#include <stdio.h>
#include <stdlib.h>

#include "bench_case.h"

static int bench_one(const char *dx, int repeats) {
  xd_error err;
  xd_error_clear(&err);
  char set[64];
  snprintf(set, sizeof set, "track.dx=%s", dx);
  const char *const sets[] = {set, NULL};
  bench_case b;
  double best;
  int rc = bench_case_open(&b, sets, &err);
  if (rc == XD_OK) rc = bench_case_time(&b, repeats, &best, NULL, &err);
  if (rc == XD_OK)
    printf("%8s %8zu %8ld %12.4f %14.2f\n", dx, xd_beam_num_nodes(b.beam),
           b.pass->n_steps, best, 1e-3 * bench_case_peak(&b));
  else
    fprintf(stderr, "bench_pass: %s\n", err.msg);
  bench_case_close(&b);
  return rc;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  if (repeats < 1) repeats = 1;
  const char *dxs[] = {"40 mm", "20 mm", "10 mm", "5 mm"};
  printf("newmark-paper, paper-consistent case, dt = dx/v, best of %d\n",
         repeats);
  printf("%8s %8s %8s %12s %14s\n", "dx", "nodes", "steps", "time (s)",
         "peak F_C (kN)");
  for (size_t i = 0; i < sizeof dxs / sizeof dxs[0]; ++i)
    if (bench_one(dxs[i], repeats) != XD_OK) return 1;
  return 0;
}
