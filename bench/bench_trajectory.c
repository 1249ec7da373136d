/* Benchmark: a 10-minute axle-box record at 20 kHz (12e6 samples, 100 km/h,
 * one speed value, a sum of sines plus white noise) to a trajectory with
 * the default band (0.2 m .. 10 m, order 4, taper 0.05, dx 10 mm). Prints
 * input samples per second on one core (wall and CPU time; the goal is
 * >= 20e6) and the time of the record check alone (xd_record_check, a
 * memory-bound pass over t, a that the chain makes first). Stage shares:
 * perf record build/bench/bench_trajectory (docs/trajectory.md). Never
 * fails on time. Usage: bench_trajectory [minutes] [repeats] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_clock.h"
#include "crossdyn/trajectory.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static xd_record *make_record(double minutes, xd_error *err) {
  const double fs = 20000.0, v = 100.0 / 3.6;
  const size_t n = (size_t)(minutes * 60.0 * fs);
  xd_record *r = NULL;
  if (xd_record_create(n, 0, 1, &r, err) != XD_OK) return NULL;
  r->fs = fs;
  r->v[0] = v;
  unsigned long s = 12345;
  for (size_t k = 0; k < n; ++k) {
    const double t = (double)k / fs;
    r->t[k] = t;
    s = s * 6364136223846793005UL + 1442695040888963407UL;
    const double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
    const double om = 2.0 * M_PI * v; /* 1 m wavelength */
    r->a[k] = -1e-3 * om * om * sin(om * t) + 3.0 * u;
  }
  return r;
}

int main(int argc, char **argv) {
  const double minutes = argc > 1 ? atof(argv[1]) : 10.0;
  int repeats = argc > 2 ? atoi(argv[2]) : 3;
  if (repeats < 1) repeats = 1;
  xd_error err;
  xd_error_clear(&err);
  xd_record *r = make_record(minutes, &err);
  if (!r) {
    fprintf(stderr, "bench_trajectory: %s\n", err.msg);
    return 1;
  }
  const xd_trajectory_params p = {0.2, 10.0, 4, 0.05, 0.01, ""};
  double best = 1e300, best_cpu = 1e300, pre = 1e300;
  xd_trajectory *t = NULL;
  for (int i = 0; i < repeats; ++i) {
    double w0 = bench_clock(CLOCK_MONOTONIC);
    if (xd_record_check(r, &err) != XD_OK) break;
    pre = fmin(pre, bench_clock(CLOCK_MONOTONIC) - w0);
    xd_trajectory_destroy(&t);
    double c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    w0 = bench_clock(CLOCK_MONOTONIC);
    if (xd_trajectory_compute(r, &p, &t, &err) != XD_OK) {
      fprintf(stderr, "bench_trajectory: %s\n", err.msg);
      return 1;
    }
    best = fmin(best, bench_clock(CLOCK_MONOTONIC) - w0);
    best_cpu = fmin(best_cpu, bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0);
  }
  printf("record: %zu samples (%.1f min at %.0f Hz), %zu trajectory points\n",
         r->n, minutes, r->fs, t->n);
  printf("working rate %.1f Hz (M = %zu), band %.3f .. %.2f Hz\n", t->fs_work,
         t->decimation, t->f_lo, t->f_hi);
  printf("best of %d: wall %.3f s (%.1f e6 samples/s), cpu %.3f s (%.1f e6 "
         "samples/s on one core; goal 20e6)\n",
         repeats, best, 1e-6 * (double)r->n / best, best_cpu,
         1e-6 * (double)r->n / best_cpu);
  printf("of which the record check (wall, memory bound): %.3f s\n", pre);
  xd_trajectory_destroy(&t);
  xd_record_destroy(&r);
  return 0;
}
