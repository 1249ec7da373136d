/* crossdyn: banded Cholesky of the pentadiagonal beam matrices: LAPACK
 * factorises (dpbtrf); the solves, thousands per pass, run a substitution
 * specialised to bandwidth 2 (reference BLAS dtbsv spent 2/3 of a Newmark
 * pass in its general loops), with LAPACK's dpbtrs kept as the check in
 * tests/test_beam.c. */
#include <stdlib.h>

#include "beam/band_impl.h"

/* LAPACK (Fortran) banded Cholesky: factor and solve. */
extern void dpbtrf_(const char *uplo, const int *n, const int *kd, double *ab,
                    const int *ldab, int *info);
extern void dpbtrs_(const char *uplo, const int *n, const int *kd,
                    const int *nrhs, const double *ab, const int *ldab,
                    double *b, const int *ldb, int *info);

enum { XD_BAND_KD = 2, XD_BAND_LD = 3 };

struct xd_band {
  int n;
  double *ab; /* lower band storage: ab[(i - j) + j*3] = L(i, j), i >= j */
  double *inv_d;  /* 1 / L(i, i), n entries */
  double *l1, *l2; /* L(i, i-1), L(i, i-2), n + 2 entries, zero outside */
};

int xd_band_create(size_t n, const double *d0, const double *d1,
                   const double *d2, xd_band **out, xd_error *err) {
  *out = NULL;
  if (n == 0 || n > 100000000)
    return xd_error_set(err, XD_ERR_INPUT, "band matrix of size %zu", n);
  xd_band *b = xd_calloc(1, sizeof *b, err);
  if (!b) return XD_ERR_NOMEM;
  b->n = (int)n;
  b->ab = xd_calloc(n * XD_BAND_LD, sizeof *b->ab, err);
  if (!b->ab) {
    free(b);
    return XD_ERR_NOMEM;
  }
  for (size_t j = 0; j < n; ++j) {
    b->ab[0 + j * XD_BAND_LD] = d0[j];
    b->ab[1 + j * XD_BAND_LD] = j + 1 < n ? d1[j] : 0.0;
    b->ab[2 + j * XD_BAND_LD] = j + 2 < n ? d2[j] : 0.0;
  }
  const int kd = XD_BAND_KD, ld = XD_BAND_LD;
  int info = 0;
  dpbtrf_("L", &b->n, &kd, b->ab, &ld, &info);
  if (info != 0) {
    xd_band_destroy(&b);
    return xd_error_set(err, XD_ERR_SOLVER,
                        "the beam matrix is not positive definite "
                        "(LAPACK dpbtrf info %d): check the bed and the "
                        "boundary conditions",
                        info);
  }
  b->inv_d = xd_calloc(3 * n + 4, sizeof *b->inv_d, err);
  if (!b->inv_d) {
    xd_band_destroy(&b);
    return XD_ERR_NOMEM;
  }
  b->l1 = b->inv_d + n, b->l2 = b->l1 + n + 2;
  for (size_t j = 0; j < n; ++j) {
    b->inv_d[j] = 1.0 / b->ab[j * XD_BAND_LD];
    if (j >= 1) b->l1[j] = b->ab[1 + (j - 1) * XD_BAND_LD];
    if (j >= 2) b->l2[j] = b->ab[2 + (j - 2) * XD_BAND_LD];
  }
  *out = b;
  return XD_OK;
}

void xd_band_destroy(xd_band **b) {
  if (!b || !*b) return;
  free((*b)->ab);
  free((*b)->inv_d);
  free(*b);
  *b = NULL;
}

/* L L^T x = r for one or two right-hand sides at once: L y = r forward,
 * then L^T x = y backward, with l1[i] = L(i, i-1), l2[i] = L(i, i-2) (zero
 * where outside the matrix, so the loops have no branches). */
static void band_subst(const xd_band *b, double *r0, double *r1) {
  const size_t n = (size_t)b->n;
  const double *l1 = b->l1, *l2 = b->l2, *id = b->inv_d;
  double p1 = 0.0, p2 = 0.0, q1 = 0.0, q2 = 0.0; /* y_{i-1}, y_{i-2} */
  for (size_t i = 0; i < n; ++i) {
    double y = (r0[i] - l1[i] * p1 - l2[i] * p2) * id[i];
    r0[i] = y, p2 = p1, p1 = y;
    if (r1) {
      double v = (r1[i] - l1[i] * q1 - l2[i] * q2) * id[i];
      r1[i] = v, q2 = q1, q1 = v;
    }
  }
  p1 = p2 = q1 = q2 = 0.0; /* x_{i+1}, x_{i+2} */
  for (size_t i = n; i-- > 0;) {
    double x = (r0[i] - l1[i + 1] * p1 - l2[i + 2] * p2) * id[i];
    r0[i] = x, p2 = p1, p1 = x;
    if (r1) {
      double v = (r1[i] - l1[i + 1] * q1 - l2[i + 2] * q2) * id[i];
      r1[i] = v, q2 = q1, q1 = v;
    }
  }
}

int xd_band_solve(const xd_band *b, double *rhs, xd_error *err) {
  (void)err;
  band_subst(b, rhs, NULL);
  return XD_OK;
}

int xd_band_solve2(const xd_band *b, double *r0, double *r1, xd_error *err) {
  (void)err;
  band_subst(b, r0, r1);
  return XD_OK;
}

int xd_band_solve_lapack(const xd_band *b, double *rhs, xd_error *err) {
  const int kd = XD_BAND_KD, ld = XD_BAND_LD, nrhs = 1;
  int info = 0;
  dpbtrs_("L", &b->n, &kd, &nrhs, b->ab, &ld, rhs, &b->n, &info);
  if (info != 0)
    return xd_error_set(err, XD_ERR_SOLVER, "LAPACK dpbtrs failed (info %d)",
                        info);
  return XD_OK;
}
