/* Unit tests: the arithmetic of the calibration (src/calibrate/calib_math.c)
 * against closed forms. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "crossdyn/calibrate.h"

/* Log scaling of a one-signed key and its inverse; clamping to bounds. */
static void test_map(void **state) {
  (void)state;
  xd_calib_map m;
  xd_calib_map_init(&m, -3e-6, -1.0, 0.0);
  assert_true(m.log_scaled);
  double u = xd_calib_to_u(&m, -5e-6);
  assert_true(fabs(u - log(5e-6)) < 1e-15);
  assert_true(fabs(xd_calib_to_theta(&m, u) + 5e-6) < 1e-20);
  assert_true(fabs(xd_calib_dtheta_du(&m, u) + 5e-6) < 1e-20);
  xd_calib_map_init(&m, 2.0, -10.0, 10.0); /* both signs: linear */
  assert_false(m.log_scaled);
  assert_true(xd_calib_to_theta(&m, 100.0) == 10.0); /* clamped */
}

/* J = [[1,0],[0,2],[0,0]]: (J^T J)^-1 = diag(1, 1/4); correlation 0. A
 * 2x2 with J^T J = [[2,2],[2,2+e]]: closed-form inverse and correlation. */
static void test_covariance(void **state) {
  (void)state;
  double J[6] = {1, 0, 0, 0, 2, 0}, cov[4], corr[4];
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_calib_covariance(J, 3, 2, 3, 3.0, cov, &err), XD_OK);
  assert_true(fabs(cov[0] - 3.0) < 1e-14 && fabs(cov[3] - 0.75) < 1e-14);
  assert_true(fabs(cov[1]) < 1e-14);
  double e = 1e-4, K[4] = {1, 1, 1, 1 + e}; /* columns (1,1), (1,1+e) */
  double Jk[4] = {K[0], K[1], K[2], K[3]};
  assert_int_equal(xd_calib_covariance(Jk, 2, 2, 2, 1.0, cov, &err), XD_OK);
  /* J^T J = [[2, 2+e],[2+e, 1+(1+e)^2]], det = e^2 */
  double a = 2, b = 2 + e, d = 1 + (1 + e) * (1 + e), det = a * d - b * b;
  assert_true(fabs(cov[0] - d / det) < 1e-6 * d / det);
  assert_true(fabs(cov[1] + b / det) < 1e-6 * b / det);
  xd_calib_correlation(cov, 2, corr);
  double rho = -b / sqrt(a * d);
  assert_true(fabs(corr[1] - rho) < 1e-9);
  assert_true(fabs(corr[1]) > 0.9999);
  double S[6] = {1, 1, 0, 1, 1, 0}; /* identical columns: singular */
  assert_int_equal(xd_calib_covariance(S, 3, 2, 3, 1.0, cov, &err),
                   XD_ERR_SOLVER);
}

/* The Gauss-Newton step of a linear residual f(u) = J u - y is the
 * least-squares solution: the line y = a + b x through (0,1), (1,3), (2,4)
 * from u = 0 gives a = 7/6, b = 3/2 (the normal equations by hand); the
 * new residual is orthogonal to J's columns; a singular J is refused. */
static void test_gauss_newton(void **state) {
  (void)state;
  double J[6] = {1, 1, 1, 0, 1, 2}, y[3] = {1, 3, 4}, f[3], p[2];
  xd_error err;
  xd_error_clear(&err);
  for (int i = 0; i < 3; ++i) f[i] = -y[i]; /* at u = 0 */
  assert_int_equal(xd_calib_gauss_newton(J, 3, 2, 3, f, p, &err), XD_OK);
  assert_true(fabs(p[0] - 7.0 / 6.0) < 1e-12 && fabs(p[1] - 1.5) < 1e-12);
  for (int j = 0; j < 2; ++j) {
    double g = 0.0;
    for (int i = 0; i < 3; ++i)
      g += J[j * 3 + i] * (J[i] * p[0] + J[3 + i] * p[1] - y[i]);
    assert_true(fabs(g) < 1e-12);
  }
  double S[6] = {1, 1, 0, 1, 1, 0};
  assert_int_equal(xd_calib_gauss_newton(S, 3, 2, 3, f, p, &err),
                   XD_ERR_SOLVER);
}

/* The whitening of residuals relative to a first campaign: W = (I + 1
 * 1^T)^(-1/2) gives W^T W (I + 1 1^T) = I to rounding (m = 1..6), and
 * differences D_k = e_k - e_0 of independent unit-variance errors come out
 * with unit covariance (Monte Carlo, 20000 draws: within 0.05 of I). */
static double gauss(uint64_t *s) { /* Box-Muller on a 64-bit LCG */
  double u[2];
  for (int i = 0; i < 2; ++i) {
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    u[i] = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
  }
  return sqrt(-2.0 * log(u[0])) * cos(6.283185307179586 * u[1]);
}

static void test_whiten(void **state) {
  (void)state;
  for (size_t m = 1; m <= 6; ++m) {
    double W[36] = {0};
    for (size_t i = 0; i < m; ++i) W[i * m + i] = 1.0; /* columns e_i */
    for (size_t i = 0; i < m; ++i) xd_calib_whiten(W + i * m, m, 1);
    for (size_t i = 0; i < m; ++i)
      for (size_t j = 0; j < m; ++j) {
        double v = 0.0; /* (W^T W (I + 1 1^T))_ij */
        for (size_t l = 0; l < m; ++l) {
          double wtw = 0.0;
          for (size_t k = 0; k < m; ++k) wtw += W[i * m + k] * W[l * m + k];
          v += wtw * ((l == j) + 1.0);
        }
        assert_true(fabs(v - (i == j)) < 1e-13);
      }
  }
  /* per = 2: the columns are whitened separately */
  double f[6] = {1, 10, 2, 20, 3, 30}, g[3] = {1, 2, 3}, h[3] = {10, 20, 30};
  xd_calib_whiten(f, 3, 2);
  xd_calib_whiten(g, 3, 1);
  xd_calib_whiten(h, 3, 1);
  for (size_t k = 0; k < 3; ++k)
    assert_true(f[2 * k] == g[k] && f[2 * k + 1] == h[k]);
  enum { M = 4, DRAWS = 20000 };
  uint64_t s = 12345;
  double C[M * M] = {0};
  for (int d = 0; d < DRAWS; ++d) {
    double e0 = gauss(&s), D[M];
    for (size_t k = 0; k < M; ++k) D[k] = gauss(&s) - e0;
    xd_calib_whiten(D, M, 1);
    for (size_t i = 0; i < M; ++i)
      for (size_t j = 0; j < M; ++j) C[i * M + j] += D[i] * D[j] / DRAWS;
  }
  for (size_t i = 0; i < M; ++i)
    for (size_t j = 0; j < M; ++j)
      assert_true(fabs(C[i * M + j] - (i == j)) < 0.05);
}

/* Eigenvalues of [[2,1],[1,2]] are 1 and 3 (condition 3); of a 3x3
 * correlation with rho: 1 - rho (twice) and 1 + 2 rho. */
static void test_eigen(void **state) {
  (void)state;
  double a[4] = {2, 1, 1, 2}, l[3];
  xd_calib_eigen_sym(a, 2, l);
  assert_true(fabs(l[0] - 1) < 1e-13 && fabs(l[1] - 3) < 1e-13);
  assert_true(fabs(xd_calib_condition(a, 2) - 3) < 1e-12);
  double r = 0.3, c3[9] = {1, r, r, r, 1, r, r, r, 1};
  xd_calib_eigen_sym(c3, 3, l);
  assert_true(fabs(l[0] - 0.7) < 1e-13 && fabs(l[1] - 0.7) < 1e-13 &&
              fabs(l[2] - 1.6) < 1e-13);
}

/* Cholesky of [[4,2],[2,5]] = [[2,0],[1,2]]. */
static void test_cholesky(void **state) {
  (void)state;
  double a[4] = {4, 2, 2, 5}, L[4];
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_calib_cholesky(a, 2, L, &err), XD_OK);
  assert_true(fabs(L[0] - 2) < 1e-15 && fabs(L[2] - 1) < 1e-15 &&
              fabs(L[3] - 2) < 1e-15 && L[1] == 0.0);
}

/* The 3x3 second difference A = tridiag(-1, 2, -1): eigenvalues 2 - sqrt 2,
 * 2, 2 + sqrt 2; inverse [[3,2,1],[2,4,2],[1,2,3]]/4; Cholesky factor
 * rows (sqrt 2, 0, 0), (-1/sqrt 2, sqrt 3/2, 0), (0, -sqrt 2/3, sqrt 4/3)
 * (by hand). The covariance of J = L^T is A^-1. An indefinite matrix and
 * one with a pivot 2^-51 = 4.4e-16 (below 1e-14 a_jj, positive: LAPACK alone would
 * factor it) are refused; a NaN entry has no eigenvalues. */
static void test_spd3_closed_form(void **state) {
  (void)state;
  const double A[9] = {2, -1, 0, -1, 2, -1, 0, -1, 2};
  const double Lx[9] = {sqrt(2.0), 0, 0, -1 / sqrt(2.0), sqrt(1.5), 0,
                        0, -sqrt(2.0 / 3.0), sqrt(4.0 / 3.0)};
  const double inv[9] = {0.75, 0.5, 0.25, 0.5, 1.0, 0.5, 0.25, 0.5, 0.75};
  double L[9], l[3], cov[9], J[9];
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_calib_cholesky(A, 3, L, &err), XD_OK);
  for (int i = 0; i < 9; ++i) assert_true(fabs(L[i] - Lx[i]) < 1e-15);
  for (int i = 0; i < 3; ++i)
    for (int k = i + 1; k < 3; ++k) assert_true(L[i * 3 + k] == 0.0);
  xd_calib_eigen_sym(A, 3, l);
  assert_true(fabs(l[0] - (2 - sqrt(2.0))) < 1e-14);
  assert_true(fabs(l[1] - 2) < 1e-14 && fabs(l[2] - (2 + sqrt(2.0))) < 1e-14);
  assert_true(fabs(xd_calib_condition(A, 3) - (3 + 2 * sqrt(2.0))) < 1e-13);
  for (int j = 0; j < 3; ++j) /* column j of J = L^T is row j of L */
    for (int k = 0; k < 3; ++k) J[j * 3 + k] = Lx[j * 3 + k];
  assert_int_equal(xd_calib_covariance(J, 3, 3, 3, 2.0, cov, &err), XD_OK);
  for (int i = 0; i < 9; ++i) assert_true(fabs(cov[i] - 2 * inv[i]) < 1e-14);
  const double ind[4] = {1, 2, 2, 1}, tiny[4] = {1, 1, 1, 1 + ldexp(1.0, -51)};
  assert_int_equal(xd_calib_cholesky(ind, 2, L, &err), XD_ERR_SOLVER);
  assert_int_equal(xd_calib_cholesky(tiny, 2, L, &err), XD_ERR_SOLVER);
  double nan3[9] = {2, -1, 0, -1, NAN, -1, 0, -1, 2};
  xd_calib_eigen_sym(nan3, 3, l);
  assert_true(isnan(l[0]) && isnan(l[2]));
  assert_true(isinf(xd_calib_condition(nan3, 3)));
}

/* y = log10(x): the limit 2.5 is crossed at x = 10^2.5 exactly (linear in
 * log x); a limit above the series is not reached. */
static void test_crossing(void **state) {
  (void)state;
  double x[4] = {10, 100, 1000, 10000}, y[4] = {1, 2, 3, 4}, at = 0;
  assert_int_equal(xd_calib_crossing(x, y, 4, 2.5, &at), 0);
  assert_true(fabs(at - pow(10, 2.5)) < 1e-9);
  assert_int_equal(xd_calib_crossing(x, y, 4, 5.0, &at), -1);
  assert_int_equal(xd_calib_crossing(x, y, 4, 0.5, &at), 0);
  assert_true(at == 10.0);
}

/* The deviates: mean 0 and variance 1 within 4 standard errors. */
static void test_normal(void **state) {
  (void)state;
  unsigned long long s = 42;
  double m = 0, q = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    double z = xd_calib_normal(&s);
    m += z, q += z * z;
  }
  m /= n, q = q / n - m * m;
  assert_true(fabs(m) < 4.0 / sqrt(n));
  assert_true(fabs(q - 1.0) < 4.0 * sqrt(2.0 / n));
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The fraction of T trials in which a further draw lies inside the band
 * [v_(lo), v_(hi)] of S draws; normal draws, or exponential (-log u) to
 * show that the coverage does not depend on the distribution. */
static double coverage(size_t S, size_t lo, size_t hi, int expo, int T) {
  unsigned long long st = 7;
  double v[64];
  int in = 0;
  for (int t = 0; t < T; ++t) {
    for (size_t i = 0; i <= S; ++i) {
      double z = xd_calib_normal(&st);
      v[i] = expo ? -log(0.5 * erfc(z / sqrt(2.0))) : z; /* Phi(z) uniform */
    }
    double x = v[S];
    qsort(v, S, sizeof *v, cmp);
    in += v[lo - 1] <= x && x <= v[hi - 1];
  }
  return (double)in / T;
}

/* The band's ranks: the coverage (hi - lo) / (S + 1) is at least the level
 * and the next narrower pair falls below it (S = 19..200 at 0.9); 20
 * samples give their extremes (19/21), 10 fewer than the level asks (9/11).
 * And the coverage itself, by Monte Carlo against the exact (hi - lo) /
 * (S + 1) within 4 standard errors, for normal and exponential draws. */
static void test_band_ranks(void **state) {
  (void)state;
  size_t lo, hi;
  for (size_t S = 19; S <= 200; ++S) {
    double c = xd_calib_band_ranks(S, 0.9, &lo, &hi);
    assert_true(lo >= 1 && hi == S + 1 - lo && c >= 0.9 - 1e-12);
    assert_true((double)(S - 1 - 2 * lo) / (double)(S + 1) < 0.9);
  }
  assert_true(fabs(xd_calib_band_ranks(20, 0.9, &lo, &hi) - 19.0 / 21) < 1e-15);
  assert_true(lo == 1 && hi == 20);
  assert_true(fabs(xd_calib_band_ranks(10, 0.9, &lo, &hi) - 9.0 / 11) < 1e-15);
  assert_true(xd_calib_band_ranks(1, 0.9, &lo, &hi) == 0.0 && lo == 0);
  const int T = 20000;
  const size_t Ss[2] = {20, 40};
  for (int k = 0; k < 2; ++k)
    for (int expo = 0; expo < 2; ++expo) {
      double c = xd_calib_band_ranks(Ss[k], 0.9, &lo, &hi);
      double m = coverage(Ss[k], lo, hi, expo, T);
      assert_true(fabs(m - c) < 4.0 * sqrt(c * (1.0 - c) / T));
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_map),       cmocka_unit_test(test_covariance),
      cmocka_unit_test(test_whiten),    cmocka_unit_test(test_gauss_newton),
      cmocka_unit_test(test_eigen),     cmocka_unit_test(test_cholesky),
      cmocka_unit_test(test_spd3_closed_form),
      cmocka_unit_test(test_crossing),  cmocka_unit_test(test_normal),
      cmocka_unit_test(test_band_ranks),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
