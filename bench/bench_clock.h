/* crossdyn benches: the one clock they share (seconds of clock id:
 * CLOCK_MONOTONIC for wall time, CLOCK_PROCESS_CPUTIME_ID for CPU time). */
#ifndef CROSSDYN_BENCH_CLOCK_H
#define CROSSDYN_BENCH_CLOCK_H

#include <time.h>

static inline double bench_clock(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
