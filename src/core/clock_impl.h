/* crossdyn (private): wall-clock time for the solvers' statistics. */
#ifndef CROSSDYN_CLOCK_IMPL_H
#define CROSSDYN_CLOCK_IMPL_H

/* Seconds of a monotonic clock (differences only). */
double xd_wall_seconds(void);

#endif
