/* crossdyn calibrate: the arithmetic of the fit (calibrate.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/calibrate.h"

void xd_calib_map_init(xd_calib_map *m, double theta0, double lo, double hi) {
  memset(m, 0, sizeof *m);
  m->lo = lo, m->hi = hi;
  m->log_scaled = theta0 != 0.0 && (lo >= 0.0 || hi <= 0.0);
  m->sign = theta0 < 0.0 ? -1.0 : 1.0;
  m->scale = theta0 != 0.0 ? fabs(theta0) : 1.0;
  m->theta0 = theta0;
  m->u0 = m->log_scaled ? log(theta0 / m->sign) : theta0 / m->scale;
}

double xd_calib_to_u(const xd_calib_map *m, double theta) {
  if (m->log_scaled) return log(theta / m->sign);
  return theta / m->scale;
}

double xd_calib_to_theta(const xd_calib_map *m, double u) {
  double t = u == m->u0 ? m->theta0
                        : (m->log_scaled ? m->sign * exp(u) : u * m->scale);
  if (t < m->lo) t = m->lo;
  if (t > m->hi) t = m->hi;
  return t;
}

double xd_calib_dtheta_du(const xd_calib_map *m, double u) {
  return m->log_scaled ? m->sign * exp(u) : m->scale;
}

/* LAPACK (Fortran): Cholesky factor, inverse from it, symmetric eigenvalues.
 * The row-major symmetric matrices here are their own column-major
 * transposes, so the upper factor U = L^T of LAPACK's column-major storage
 * is the lower L of the row-major one. */
extern void dpotrf_(const char *uplo, const int *n, double *a, const int *lda,
                    int *info);
extern void dpotri_(const char *uplo, const int *n, double *a, const int *lda,
                    int *info);
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a,
                   const int *lda, double *w, double *work, const int *lwork,
                   int *info);

/* dpotrf refuses only a pivot <= 0; a pivot d_j = L_jj^2 below 1e-14 a_jj
 * (a numerically singular J^T J, identical columns included) is refused as
 * well, so that no singular covariance is reported as a fit. */
int xd_calib_cholesky(const double *a, size_t n, double *L, xd_error *err) {
  const int ni = (int)n;
  int info = 0;
  memcpy(L, a, n * n * sizeof *L);
  dpotrf_("U", &ni, L, &ni, &info);
  if (info < 0)
    return xd_error_set(err, XD_ERR_LIB, "dpotrf: argument %d is invalid",
                        -info);
  size_t bad = info > 0 ? (size_t)info - 1 : n;
  for (size_t j = 0; j < n && j < bad; ++j) {
    double d = L[j * n + j] * L[j * n + j];
    if (!(d > 1e-14 * fabs(a[j * n + j])) || !isfinite(d)) bad = j;
  }
  if (bad < n)
    return xd_error_set(err, XD_ERR_SOLVER,
                        "the matrix is not positive definite (pivot %zu)",
                        bad);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) L[i * n + j] = 0.0;
  return XD_OK;
}

/* Inverse of the SPD a from its Cholesky factor L (dpotri), both halves. */
static int chol_inverse(const double *L, size_t n, double *inv,
                        xd_error *err) {
  const int ni = (int)n;
  int info = 0;
  memcpy(inv, L, n * n * sizeof *inv);
  dpotri_("U", &ni, inv, &ni, &info);
  if (info != 0)
    return xd_error_set(err, info < 0 ? XD_ERR_LIB : XD_ERR_SOLVER,
                        "dpotri: %s %d",
                        info < 0 ? "invalid argument" : "zero pivot",
                        info < 0 ? -info : info);
  for (size_t i = 0; i < n; ++i) /* the row-major lower half is complete */
    for (size_t j = i + 1; j < n; ++j) inv[i * n + j] = inv[j * n + i];
  return XD_OK;
}

void xd_calib_jtj(const double *J, size_t m, size_t n, size_t ldj,
                  double *A) {
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      double s = 0.0;
      for (size_t k = 0; k < m; ++k) s += J[i * ldj + k] * J[j * ldj + k];
      A[i * n + j] = s;
    }
}

int xd_calib_covariance(const double *J, size_t m, size_t n, size_t ldj,
                        double s2, double *cov, xd_error *err) {
  double A[XD_CALIB_MAX_PARAMS * XD_CALIB_MAX_PARAMS] = {0};
  double L[XD_CALIB_MAX_PARAMS * XD_CALIB_MAX_PARAMS];
  if (n == 0 || n > XD_CALIB_MAX_PARAMS)
    return xd_error_set(err, XD_ERR_INPUT, "%zu parameters (1 to %d)", n,
                        XD_CALIB_MAX_PARAMS);
  xd_calib_jtj(J, m, n, ldj, A);
  XD_TRY(xd_calib_cholesky(A, n, L, err));
  XD_TRY(chol_inverse(L, n, cov, err));
  for (size_t i = 0; i < n * n; ++i) cov[i] *= s2;
  return XD_OK;
}

int xd_calib_gauss_newton(const double *J, size_t m, size_t n, size_t ldj,
                          const double *f, double *p, xd_error *err) {
  double inv[XD_CALIB_MAX_PARAMS * XD_CALIB_MAX_PARAMS];
  double g[XD_CALIB_MAX_PARAMS];
  XD_TRY(xd_calib_covariance(J, m, n, ldj, 1.0, inv, err));
  for (size_t j = 0; j < n; ++j) {
    g[j] = 0.0;
    for (size_t k = 0; k < m; ++k) g[j] += J[j * ldj + k] * f[k];
  }
  for (size_t i = 0; i < n; ++i) {
    p[i] = 0.0;
    for (size_t j = 0; j < n; ++j) p[i] -= inv[i * n + j] * g[j];
  }
  return XD_OK;
}

void xd_calib_correlation(const double *cov, size_t n, double *corr) {
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      corr[i * n + j] = cov[i * n + j] / sqrt(cov[i * n + i] * cov[j * n + j]);
}

/* Eigenvalues by dsyev (ascending); NaN for a matrix with a non-finite
 * entry or when dsyev does not converge. */
void xd_calib_eigen_sym(const double *a0, size_t n, double *lambda) {
  double a[XD_CALIB_MAX_PARAMS * XD_CALIB_MAX_PARAMS];
  double work[16 * XD_CALIB_MAX_PARAMS];
  const int ni = (int)n, lwork = 16 * XD_CALIB_MAX_PARAMS;
  int info = 0, finite = 1;
  if (n == 0 || n > XD_CALIB_MAX_PARAMS) return;
  memcpy(a, a0, n * n * sizeof *a);
  for (size_t i = 0; i < n * n; ++i) finite &= isfinite(a[i]) != 0;
  if (finite) dsyev_("N", "U", &ni, a, &ni, lambda, work, &lwork, &info);
  if (!finite || info != 0)
    for (size_t i = 0; i < n; ++i) lambda[i] = NAN;
}

double xd_calib_condition(const double *a, size_t n) {
  double l[XD_CALIB_MAX_PARAMS];
  xd_calib_eigen_sym(a, n, l);
  if (!(l[0] > 0.0)) return INFINITY;
  return l[n - 1] / l[0];
}

int xd_calib_crossing(const double *x, const double *y, size_t n,
                      double limit, double *x_at) {
  for (size_t i = 0; i < n; ++i) {
    if (!(y[i] >= limit)) continue;
    if (i == 0) {
      *x_at = x[0];
      return 0;
    }
    double f = (limit - y[i - 1]) / (y[i] - y[i - 1]);
    if (x[i - 1] > 0.0)
      *x_at = exp(log(x[i - 1]) + f * (log(x[i]) - log(x[i - 1])));
    else
      *x_at = x[i - 1] + f * (x[i] - x[i - 1]);
    return 0;
  }
  return -1;
}

/* A further draw X of a continuous distribution falls below the r-th of S
 * order statistics with probability r / (S + 1) (the S + 1 are
 * exchangeable), so [X_(lo), X_(S+1-lo)] holds it with probability
 * (S + 1 - 2 lo) / (S + 1). The interpolated quantiles of the sample are
 * narrower: at S = 20 the 5 % and 95 % quantiles hold 0.82 of further
 * draws (measured, docs/calibration.md), the extremes 19/21. */
double xd_calib_band_ranks(size_t S, double level, size_t *lo, size_t *hi) {
  *lo = *hi = 0;
  if (S < 2) return 0.0;
  size_t r = (size_t)floor(0.5 * (1.0 - level) * (double)(S + 1) + 1e-9);
  if (r < 1) r = 1;
  *lo = r, *hi = S + 1 - r;
  return (double)(*hi - *lo) / (double)(S + 1);
}

double xd_calib_normal(unsigned long long *state) {
  double u[2];
  for (int k = 0; k < 2; ++k) {
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    u[k] = ((double)(*state >> 11) + 0.5) / 9007199254740992.0;
  }
  return sqrt(-2.0 * log(u[0])) * cos(6.283185307179586476925 * u[1]);
}

/* The campaigns after the first share its measurement: D_k = d_k - d_0,
 * so with independent errors of equal variance in the d_k the residuals
 * of one grid point have the covariance s^2 (I + 1 1^T) over k. Its
 * inverse square root is I + b 1 1^T with (1 + b m)^2 = 1/(1 + m); the
 * least squares of W f are then the generalised least squares of f, and
 * s^2 (J^T J)^-1 of the whitened Jacobian the covariance of the keys. */
void xd_calib_whiten(double *f, size_t m, size_t per) {
  if (m == 0) return;
  const double b = (1.0 / sqrt(1.0 + (double)m) - 1.0) / (double)m;
  for (size_t j = 0; j < per; ++j) {
    double s = 0.0;
    for (size_t k = 0; k < m; ++k) s += f[k * per + j];
    for (size_t k = 0; k < m; ++k) f[k * per + j] += b * s;
  }
}
