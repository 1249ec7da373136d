/* crossdyn: banded Cholesky of the pentadiagonal beam matrices (LAPACK). */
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
  double *ab; /* lower band storage: ab[(i - j) + j*3] = A(i, j), i >= j */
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
  *out = b;
  return XD_OK;
}

void xd_band_destroy(xd_band **b) {
  if (!b || !*b) return;
  free((*b)->ab);
  free(*b);
  *b = NULL;
}

int xd_band_solve(const xd_band *b, double *rhs, xd_error *err) {
  const int kd = XD_BAND_KD, ld = XD_BAND_LD, nrhs = 1;
  int info = 0;
  dpbtrs_("L", &b->n, &kd, &nrhs, b->ab, &ld, rhs, &b->n, &info);
  if (info != 0)
    return xd_error_set(err, XD_ERR_SOLVER, "LAPACK dpbtrs failed (info %d)",
                        info);
  return XD_OK;
}
