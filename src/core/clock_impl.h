/* crossdyn (private): wall-clock and CPU time for the statistics. */
#ifndef CROSSDYN_CLOCK_IMPL_H
#define CROSSDYN_CLOCK_IMPL_H

/* Seconds of a monotonic clock (differences only). */
double xd_wall_seconds(void);
/* CPU seconds of this process since it started (user + system, all its
 * threads; the dynamic loader's work before main included). */
double xd_cpu_seconds(void);

#endif
