/* Tests of compare's norm arithmetic against closed forms: linear
 * interpolation of a straight line, the L2 and max norms of sin against
 * sin + eps sin, the lag of a shifted Gaussian (sub-sample), the peaks;
 * a CSV as REF is refused. (The files, the CSV reader and the tolerance
 * exit codes: tests/test_compare.py.) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "xd_test_util.h"

#define N_SIN 4000
#define XD_PI_TEST 3.14159265358979323846

/* A straight line is interpolated exactly. */
static void test_interp_line(void **state) {
  (void)state;
  double xs[5] = {0.0, 0.5, 1.7, 2.0, 4.0}, ys[5], xq[7], out[7];
  for (int i = 0; i < 5; ++i) ys[i] = 3.0 * xs[i] - 1.0;
  for (int i = 0; i < 7; ++i) xq[i] = 4.0 * i / 6.0;
  xd_compare_interp(xs, ys, 5, xq, 7, out);
  for (int i = 0; i < 7; ++i) XD_ASSERT_CLOSE(out[i], 3.0 * xq[i] - 1.0, 1e-14);
}

/* sin against sin + eps sin over whole periods: L2 = eps/sqrt(2) (the mean
 * of sin^2 over a period is 1/2), max = eps, both over max|sin| = 1. */
static void test_l2_sin(void **state) {
  (void)state;
  double *a = malloc(3 * N_SIN * sizeof *a), *r = a + N_SIN, *o = a + 2 * N_SIN;
  assert_non_null(a);
  const double eps = 1e-3;
  for (int i = 0; i < N_SIN; ++i) { /* 4 periods, the end point left out */
    a[i] = 4.0 * 2.0 * XD_PI_TEST * i / N_SIN;
    r[i] = sin(a[i]), o[i] = r[i] + eps * r[i];
  }
  xd_error err;
  xd_error_clear(&err);
  xd_compare_norms n;
  assert_int_equal(xd_compare_norms_compute(a, r, o, N_SIN, a, r, N_SIN, a, o,
                                            N_SIN, &n, &err),
                   XD_OK);
  XD_ASSERT_REL(n.l2, eps / sqrt(2.0), 1e-9);
  XD_ASSERT_REL(n.l2_rel, eps / sqrt(2.0), 1e-9);
  XD_ASSERT_REL(n.max, eps, 1e-5); /* sin reaches 1 at a sample within 1e-5 */
  XD_ASSERT_REL(n.peak_rel, eps, 1e-12);
  XD_ASSERT_CLOSE(n.peak_pos, 0.0, 0.0);
  XD_ASSERT_CLOSE(n.lag, 0.0, 1e-9);
  free(a);
}

/* xd_compare_lag of (a, r, o), which must succeed and resample as
 * `resample` says. */
static double lag_of(const double *a, const double *r, const double *o,
                     size_t n, int resample) {
  xd_error err;
  xd_error_clear(&err);
  double lag = NAN;
  int resampled = -1;
  assert_int_equal(xd_compare_lag(a, r, o, n, &lag, &resampled, &err), XD_OK);
  assert_int_equal(resampled, resample);
  return lag;
}

static double gauss(double t, double c, double s) {
  return exp(-0.5 * (t - c) * (t - c) / (s * s));
}

/* A Gaussian pulse shifted by a fraction of a sample: the lag within 1e-3
 * of a sample, with the sign convention OTHER(a) = REF(a - lag). */
static void check_gauss_lag(double shift, double h, double offset) {
  enum { N = 2001 };
  double *a = malloc(3 * N * sizeof *a), *r = a + N, *o = a + 2 * N;
  assert_non_null(a);
  const double sigma = 25.0 * h, c = 1000.0 * h;
  for (int i = 0; i < N; ++i) {
    a[i] = offset + h * i;
    r[i] = 3.0 + gauss(a[i], offset + c, sigma);
    o[i] = 3.0 + gauss(a[i], offset + c + shift * h, sigma);
  }
  const double lag = lag_of(a, r, o, N, 0);
  if (!(fabs(lag / h - shift) <= 1e-3))
    fail_msg("lag %.6f samples, shift %.6f samples", lag / h, shift);
  free(a);
}

static void test_lag_gauss(void **state) {
  (void)state;
  check_gauss_lag(3.37, 1.0, 0.0);
  check_gauss_lag(-0.42, 2e-5, 0.1);
  check_gauss_lag(17.5, 0.01, 5.0);
  check_gauss_lag(0.0, 1.0, 0.0);
}

/* The lag against a second method: the cross-correlation c(k) = sum_i
 * r_i o_{i+k} summed directly (O(n^2)) over |k| <= n/2 of the series minus
 * their chords, its peak and the parabola through its neighbours; an
 * irregular pulse (a Gaussian envelope on three incommensurate sines,
 * OTHER a copy shifted by 41.3 samples, plus a ramp and an offset the chord
 * removes). The two agree to 1e-9 of a sample, and the lag is within a
 * tenth of a sample of the shift. */
static double wavy(double t) {
  return exp(-0.5 * (t - 700.0) * (t - 700.0) / (90.0 * 90.0)) *
         (sin(0.11 * t) + 0.6 * sin(0.37 * t + 1.0) + 0.3 * sin(0.05 * t));
}

static void test_lag_direct(void **state) {
  (void)state;
  enum { N = 1401 };
  const double shift = 41.3;
  double *a = malloc(5 * N * sizeof *a), *r = a + N, *o = a + 2 * N;
  double *dr = a + 3 * N, *dn = a + 4 * N;
  assert_non_null(a);
  for (int i = 0; i < N; ++i) {
    a[i] = 2.0 * i; /* h = 2 */
    r[i] = wavy(i) + 1e-3 * i + 4.0, o[i] = wavy(i - shift) - 7.0;
  }
  for (int i = 0; i < N; ++i) { /* minus the chords */
    dr[i] = r[i] - (r[0] + (r[N - 1] - r[0]) * i / (N - 1.0));
    dn[i] = o[i] - (o[0] + (o[N - 1] - o[0]) * i / (N - 1.0));
  }
  const int kmax = N / 2;
  double cb = -INFINITY, cm = 0, cp = 0;
  int best = 0;
  for (int k = -kmax; k <= kmax; ++k) {
    double c = 0.0;
    for (int i = 0; i < N; ++i)
      if (i + k >= 0 && i + k < N) c += dr[i] * dn[i + k];
    if (c > cb) cb = c, best = k;
  }
  for (int i = 0; i < N; ++i) {
    if (i + best - 1 >= 0 && i + best - 1 < N) cm += dr[i] * dn[i + best - 1];
    if (i + best + 1 >= 0 && i + best + 1 < N) cp += dr[i] * dn[i + best + 1];
  }
  const double direct = best + 0.5 * (cm - cp) / (cm - 2.0 * cb + cp);
  const double lag = lag_of(a, r, o, N, 0);
  if (!(fabs(lag / 2.0 - direct) <= 1e-9))
    fail_msg("lag %.12f samples, direct %.12f samples", lag / 2.0, direct);
  if (!(fabs(lag / 2.0 - shift) <= 0.1))
    fail_msg("lag %.6f samples, shift %.6f samples", lag / 2.0, shift);
  free(a);
}

/* A non-uniform axis is resampled for the lag; a flat pair has none. */
static void test_lag_nonuniform_flat(void **state) {
  (void)state;
  enum { N = 3001 };
  double *a = malloc(3 * N * sizeof *a), *r = a + N, *o = a + 2 * N;
  assert_non_null(a);
  for (int i = 0; i < N; ++i) {
    a[i] = i + 0.3 * sin(0.01 * i); /* increasing, not uniform */
    r[i] = gauss(a[i], 1500.0, 40.0), o[i] = gauss(a[i], 1502.25, 40.0);
  }
  XD_ASSERT_CLOSE(lag_of(a, r, o, N, 1), 2.25,
                  1e-2); /* the resampling's linear error */
  for (int i = 0; i < N; ++i) r[i] = o[i] = 2.0;
  xd_error err;
  xd_error_clear(&err);
  double lag = 0.0;
  int resampled = -1;
  assert_int_equal(xd_compare_lag(a, r, o, N, &lag, &resampled, &err), XD_OK);
  assert_true(isnan(lag));
  free(a);
}

/* Peaks on the native samples within the common range; the largest |v|
 * (a negative envelope's minimum). */
static void test_peaks(void **state) {
  (void)state;
  double a[4] = {0.0, 1.0, 2.0, 3.0}, r[4] = {0.0, -2.0, -1.0, 0.0},
         o[4] = {0.0, -1.0, -2.2, 0.0};
  double ao[3] = {1.5, 2.5, 9.0}, vo[3] = {-1.5, -2.5, -9.0};
  xd_error err;
  xd_error_clear(&err);
  xd_compare_norms n;
  assert_int_equal(xd_compare_norms_compute(a, r, o, 4, a, r, 4, ao, vo, 3, &n,
                                            &err),
                   XD_OK);
  XD_ASSERT_CLOSE(n.peak_ref, -2.0, 0.0);
  XD_ASSERT_CLOSE(n.peak_other, -2.5, 0.0); /* 9.0 is outside [0, 3] */
  XD_ASSERT_CLOSE(n.peak_pos, 1.5, 1e-15);
  XD_ASSERT_CLOSE(n.peak_rel, 0.25, 1e-15);
  XD_ASSERT_CLOSE(n.max, 1.2, 1e-15);
  XD_ASSERT_CLOSE(n.max_rel, 0.6, 1e-15);
  XD_ASSERT_CLOSE(n.l2, sqrt((1.0 + 1.44) / 4.0), 1e-15);
  assert_int_equal(xd_compare_norms_compute(a, r, o, 1, a, r, 4, a, o, 4, &n,
                                            &err),
                   XD_ERR_INPUT);
}

/* A CSV table over t. */
static void write_csv(const char *path) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "# a test table\nt [ms], contact_force [kN], z@15 m [mm]\n");
  for (int i = 0; i <= 400; ++i)
    fprintf(f, "%.17g, %.17g, %.17g\n", 1.0 * i,
            100.0 + 50.0 * gauss(i, 200.0, 20.0), 2.0 * gauss(i, 190.0, 20.0));
  fclose(f);
}

static void test_ref_csv_refused(void **state) {
  (void)state;
  const char *p = XD_TEST_TMPDIR "/test_compare_a.csv";
  write_csv(p);
  xd_error err;
  xd_error_clear(&err);
  xd_compare *c = NULL;
  assert_int_equal(xd_compare_create(p, p, NULL, &c, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "test_compare_a.csv"));
  assert_non_null(strstr(err.msg, "HDF5"));
  assert_null(c);
  remove(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_interp_line),
      cmocka_unit_test(test_l2_sin),
      cmocka_unit_test(test_lag_gauss),
      cmocka_unit_test(test_lag_direct),
      cmocka_unit_test(test_lag_nonuniform_flat),
      cmocka_unit_test(test_peaks),
      cmocka_unit_test(test_ref_csv_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
