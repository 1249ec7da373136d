/* Benchmark: wall time of one newmark-paper pass of the default case
 * (paper-consistent) at dx = 40, 20, 10, 5 mm with dt = dx/v.
 * Prints figures; never fails on time. Usage: bench_pass [repeats] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_clock.h"
#include "crossdyn/crossdyn.h"

static int bench_one(const char *dx, int repeats) {
  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  xd_params p;
  xd_beam *beam = NULL;
  xd_geometry *geom = NULL;
  xd_pass *pass = NULL;
  char set[64];
  snprintf(set, sizeof set, "track.dx=%s", dx);
  int rc = xd_case_load_default(&c, &err);
  if (rc == XD_OK) rc = xd_case_set(c, set, &err);
  if (rc == XD_OK) rc = xd_case_resolve(c, &p, NULL, &err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &beam, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&p.geometry, "default", &geom, &err);
  if (rc == XD_OK) rc = xd_pass_create(xd_beam_num_nodes(beam), &pass, &err);
  double best = 1e300, peak = 0.0;
  for (int r = 0; rc == XD_OK && r < repeats; ++r) {
    double t0 = bench_clock(CLOCK_MONOTONIC);
    rc = xd_pass_run(&p, beam, geom, pass, &err);
    double t = bench_clock(CLOCK_MONOTONIC) - t0;
    if (t < best) best = t;
  }
  if (rc == XD_OK) {
    for (size_t i = 0; i < pass->n_t; ++i)
      if (pass->contact_force[i] > peak) peak = pass->contact_force[i];
    printf("%8s %8zu %8ld %12.4f %14.2f\n", dx, xd_beam_num_nodes(beam),
           pass->n_steps, best, 1e-3 * peak);
  } else {
    fprintf(stderr, "bench_pass: %s\n", err.msg);
  }
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&geom);
  xd_beam_destroy(&beam);
  xd_case_destroy(&c);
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
