/* crossdyn: wall-clock time. */
#include <time.h>

#include "core/clock_impl.h"

double xd_wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
