/* Benchmark (issue #22): the graded 150 m track against the uniform 40 m
 * track of the default case, one IDA Hertz pass each, in the same run.
 *
 * Rows: the default 40 m track at dx 10 mm (uniform, the reference); the
 * 150 m track graded from dx 10 mm to dx_max 100 mm outside a fine zone
 * 15 m either side of the nose, with the wheel over the same 30 m as the
 * 40 m case (12 m before to 18 m after the nose: what the longer track
 * costs) and over 130 m (the long record a campaign needs: more path, more
 * steps); the 150 m track uniform at dx 10 mm for scale. Each row: cells,
 * steps, the best of REPEATS wall times of the pass (solve only), and the
 * ratio to the first row. Prints figures; never fails on time.
 * Usage: bench_graded [repeats] */
#include <stdio.h>
#include <stdlib.h>

#include "bench_case.h"

typedef struct {
  const char *name;
  const char *sets[10];
} row;

static int bench_one(const row *r, int repeats, double *best, size_t *cells,
                     long *steps, double *peak) {
  xd_error err;
  xd_error_clear(&err);
  bench_case b;
  int rc = bench_case_open(&b, r->sets, &err);
  if (rc == XD_OK) rc = bench_case_time(&b, repeats, best, NULL, &err);
  if (rc == XD_OK) {
    *cells = xd_beam_num_nodes(b.beam) - 1;
    *steps = b.pass->n_steps;
    *peak = bench_case_peak(&b);
  } else {
    fprintf(stderr, "bench_graded: %s: %s\n", r->name, err.msg);
  }
  bench_case_close(&b);
  return rc;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  if (repeats < 1) repeats = 1;
#define IDA "solver.method=ida", "solver.contact=hertz"
#define LONG150 "track.length=150 m", "geometry.nose_position=75 m"
#define GRADED "track.dx_max=100 mm", "track.fine_zone=60 m, 90 m"
  const row rows[] = {
      {"40 m uniform, wheel 5-35 m", {IDA, NULL}},
      {"150 m graded, wheel 63-93 m",
       {IDA, LONG150, GRADED, "vehicle.x_start=63 m", "vehicle.x_end=93 m",
        NULL}},
      {"150 m graded, wheel 10-140 m",
       {IDA, LONG150, GRADED, "vehicle.x_start=10 m", "vehicle.x_end=140 m",
        NULL}},
      {"150 m uniform, wheel 63-93 m",
       {IDA, LONG150, "vehicle.x_start=63 m", "vehicle.x_end=93 m", NULL}},
  };
  printf("IDA Hertz pass, dx = 10 mm (the finest), best of %d; ratio to the "
         "first row\n",
         repeats);
  printf("%-30s %8s %8s %10s %8s %14s\n", "track", "cells", "steps",
         "time (s)", "ratio", "peak F_C (kN)");
  double t_ref = 0.0;
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
    double t, peak;
    size_t cells;
    long steps;
    if (bench_one(&rows[i], repeats, &t, &cells, &steps, &peak) != XD_OK)
      return 1;
    if (i == 0) t_ref = t;
    printf("%-30s %8zu %8ld %10.4f %8.3f %14.2f\n", rows[i].name, cells, steps,
           t, t / t_ref, 1e-3 * peak);
  }
  return 0;
}
