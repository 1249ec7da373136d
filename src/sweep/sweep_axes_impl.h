/* crossdyn sweeps (private): the axes of a sweep file, their values as
 * given or generated (lists, linear and log ranges, Latin hypercube). */
#ifndef CROSSDYN_SWEEP_AXES_IMPL_H
#define CROSSDYN_SWEEP_AXES_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "sweep/sweep_impl.h"

#define XD_SWEEP_VALUES_MAX 100000

typedef enum { AX_LIST, AX_LINEAR, AX_LOG, AX_LHS, AX_LHSLOG } axis_kind;

typedef struct {
  char key[XD_NAME_MAX];
  char origin[XD_PATH_MAX + 320]; /* "FILE:LINE: [axes] KEY = VALUE" */
  axis_kind kind;
  char **values;
  size_t n;
  double a, b;
  char unit[XD_NAME_MAX];
  long link; /* "with KEY:": the earlier axis it varies with, or -1 */
} axis;

/* Parse an axis value (a list, linear(a, b, n), log(a, b, n), lhs(a, b),
 * lhs-log(a, b)) into a; messages start with a->origin. value is changed. */
int xd_sweep_axis_parse(axis *a, char *value, xd_error *err);
int xd_sweep_axis_is_lhs(const axis *a);
/* The n Latin hypercube values of an lhs axis: a random permutation of the
 * n strata drawn from *state (splitmix64), a uniform point in each. */
int xd_sweep_axis_lhs(axis *a, size_t n, uint64_t *state, xd_error *err);
/* s without leading and trailing blanks (in place). */
char *xd_sweep_trim(char *s);

#endif
