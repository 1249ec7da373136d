/* crossdyn (private): small numeric helpers shared by the modules. */
#ifndef CROSSDYN_MATH_IMPL_H
#define CROSSDYN_MATH_IMPL_H

#define XD_PI 3.14159265358979323846

static inline double xd_sq(double x) { return x * x; }

#endif
