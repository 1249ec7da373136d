/* crossdyn sweeps (private): the sweep object and what its files share. */
#ifndef CROSSDYN_SWEEP_IMPL_H
#define CROSSDYN_SWEEP_IMPL_H

#include <stddef.h>

#include "core/partial_impl.h"
#include "crossdyn/sweep.h"

#define XD_SWEEP_MAX_CASES 1000000
#define XD_SWEEP_UNITS_MAX 32

typedef struct {
  char **ov; /* "section.key=value", as given */
  size_t n;
  double cost;
  double *si; /* n_keys SI values of the resolved case */
} xd_sweep_entry;

struct xd_sweep {
  char name[XD_NAME_MAX];
  char source[XD_PATH_MAX]; /* the sweep file, for messages */
  char *text;               /* the sweep file verbatim ("" when built) */
  char base[XD_PATH_MAX];   /* the base case file; "" = embedded default */
  char **fixed;
  size_t n_fixed;
  char **keys; /* the keys that vary, in order of first appearance */
  char (*units)[XD_SWEEP_UNITS_MAX];
  size_t n_keys, cap_keys;
  xd_sweep_entry *cases;
  size_t n_cases, cap_cases;
  char **warned; /* warnings printed once */
  size_t n_warned;
};

/* An empty sweep (no base yet). */
int xd_sweep_alloc(xd_sweep **out, xd_error *err);
/* Set the base and fixed overrides; origin (may be NULL) prefixes the
 * message of a fixed override that the base case refuses. */
int xd_sweep_set_base(xd_sweep *sw, const char *base_path,
                      const char *const *fixed, size_t n_fixed,
                      const char *const *origin, xd_error *err);
char *xd_sweep_strdup(const char *s, xd_error *err);

/* DIR/case-NNNN<suffix> into buf. */
void xd_sweep_case_path(const char *dir, size_t i, const char *suffix,
                        char *buf, size_t n);
/* The headline metrics of a complete case file into r. */
int xd_sweep_read_metrics(const char *path, xd_sweep_result *r,
                          xd_error *err);
/* Write r into the claimed status file of a case (DIR/case-NNNN.status,
 * claimed by xd_sweep_run_case for the whole run) and commit it. */
int xd_sweep_write_status(xd_partial *claim, const xd_sweep_result *r,
                          xd_error *err);
/* Reset r to not run (frees its snapshots). */
void xd_sweep_result_reset(xd_sweep_result *r);
/* mkdir -p of one level: DIR (its parent must exist). */
int xd_sweep_make_dir(const char *dir, xd_error *err);
/* Seconds since an arbitrary origin (monotonic). */
double xd_sweep_now(void);

#endif
