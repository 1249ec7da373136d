/* crossdyn converge: a grid / time-step / tolerance study (docs/convergence.md).
 *
 * The command (converge.c) runs one pass per value of a list and tabulates
 * the results; the arithmetic it needs (converge_math.c) is pure and tested
 * on its own (tests/test_converge.c). Private to src/cli. */
#ifndef CROSSDYN_CLI_CONVERGE_H
#define CROSSDYN_CLI_CONVERGE_H

#include <stddef.h>

#include "crossdyn/error.h"

#define XD_CV_MAX_ITEMS 16
#define XD_CV_ITEM_MAX 64

/* A list "40 mm, 20 mm, 10 mm" or "0.04,0.02,0.01": the items as given
 * (trimmed) and their values in SI once known. */
typedef struct {
  size_t n;
  char item[XD_CV_MAX_ITEMS][XD_CV_ITEM_MAX];
  double value[XD_CV_MAX_ITEMS];
} xd_cv_list;

/* Split a comma-separated list into trimmed items (no value yet). Refuses
 * an empty list, an empty item, an item too long, too many items. */
int xd_cv_split(const char *text, xd_cv_list *out, xd_error *err);

/* 1 if the item is a bare number (nothing but a strtod number and blanks);
 * the number in *value. */
int xd_cv_is_bare_number(const char *item, double *value);

/* Check the values of a list: finite, > 0, strictly monotone, at least
 * min_n of them; reorder to decreasing (coarse to fine). what names the
 * option in messages ("--dx"). */
int xd_cv_check(xd_cv_list *l, size_t min_n, const char *what,
                xd_error *err);

/* Observed order between two errors at steps h_c > h_f:
 * log(e_c/e_f)/log(h_c/h_f); NaN if an error is not > 0 or the steps are
 * equal. */
double xd_cv_order2(double e_c, double e_f, double h_c, double h_f);

/* Observed order of a scalar from three runs h1 > h2 > h3 by successive
 * differences: p solves |q1-q2|/|q2-q3| = (h1^p - h2^p)/(h2^p - h3^p),
 * which is log(|q1-q2|/|q2-q3|)/log(r) for a constant ratio r. NaN when a
 * difference is 0 or the equation has no root in [-20, 20]. */
double xd_cv_order3(double q1, double q2, double q3, double h1, double h2,
                    double h3);

/* Norms of a - b over the nodes of grid a (spacing dxa) inside
 * [x0, x1], b on a grid of spacing dxb = dxa/s with an integer s >= 1
 * (node p of a is node p s of b). l2 = sqrt(dxa sum diff^2),
 * linf = max |diff|, ref = max |b| over the same nodes. Non-finite
 * entries are skipped and counted in *skipped (may be NULL). */
typedef struct {
  double l2, linf, ref;
  size_t n_used, skipped;
} xd_cv_norms;

int xd_cv_grid_diff(const double *a, size_t na, double dxa, const double *b,
                    size_t nb, double dxb, double x0, double x1,
                    xd_cv_norms *out, xd_error *err);

/* The command: crossdyn converge [CASE] --dx|--dt|--rtol LIST ...;
 * returns the exit status. */
int xd_cli_converge(int argc, char **argv);

#endif
