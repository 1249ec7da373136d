/* Tests of measure/trajectory (and measure/filter): the wheel trajectory
 * from a synthetic axle-box record whose trajectory is a sum of sines,
 * z(x) = sum A_i sin(2 pi x / lambda_i + phi_i), and whose acceleration is
 * its exact second time derivative at constant speed v (x = v t),
 *   a(t) = -sum A_i (2 pi v / lambda_i)^2 sin(2 pi v t / lambda_i + phi_i),
 * sampled at 20 kHz. In-band components must come back within 1e-3 of
 * their amplitude; components near and beyond the band edges must come
 * back scaled by the chain's designed response (xd_trajectory_response),
 * whose magnitude is also checked against the ideal Butterworth band. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/trajectory.h"
#include "measure/filter_impl.h"
#include "xd_test_util.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define FS 20000.0
#define V (100.0 / 3.6) /* m/s */
#define LENGTH 150.0    /* m of record */
#define TOL_IN 1e-3     /* in-band error / amplitude */
#define TOL_EDGE 3e-3   /* error / amplitude of scaled edge components */

typedef struct {
  double A, lambda, phi;
} wave;

static const xd_trajectory_params P = {0.2, 10.0, 4, 0.05, 0.01, ""};

/* A record of the given waves at speed V over length (m); with_x: a
 * position channel, else one speed value. */
static xd_record *make_record(const wave *w, size_t nw, double length,
                              double fs, int with_x) {
  const size_t n = (size_t)(length / V * fs) + 1;
  xd_record *r = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_record_create(n, with_x, with_x ? 0 : 1, &r, &err),
                   XD_OK);
  snprintf(r->source, sizeof r->source, "synthetic.h5");
  r->fs = fs;
  if (!with_x) r->v[0] = V;
  for (size_t k = 0; k < n; ++k) {
    const double t = (double)k / fs, x = V * t;
    r->t[k] = t;
    if (with_x) r->x[k] = x;
    double a = 0.0;
    for (size_t i = 0; i < nw; ++i) {
      const double om = 2.0 * M_PI * V / w[i].lambda;
      a -= w[i].A * om * om * sin(om * t + w[i].phi);
    }
    r->a[k] = a;
  }
  return r;
}

static double wave_at(const wave *w, double x) {
  return w->A * sin(2.0 * M_PI * x / w->lambda + w->phi);
}

/* max |z - sum gain_i w_i| over the kept part, gain_i = response or 1. */
static double max_error(const xd_trajectory *t, const wave *w, size_t nw,
                        int scaled) {
  double e = 0.0;
  for (size_t j = 0; j < t->n; ++j) {
    double z = 0.0;
    for (size_t i = 0; i < nw; ++i)
      z += (scaled ? xd_trajectory_response(t, V / w[i].lambda) : 1.0) *
           wave_at(&w[i], t->x[j]);
    e = fmax(e, fabs(t->z[j] - z));
  }
  return e;
}

static xd_trajectory *compute(const xd_record *r) {
  xd_trajectory *t = NULL;
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_trajectory_compute(r, &P, &t, &err);
  if (rc != XD_OK) fail_msg("xd_trajectory_compute: %s", err.msg);
  return t;
}

/* In-band waves (0.8 m .. 2 m, where the designed response is 1 within
 * 5e-4: the ideal within 5e-5, the single-precision design's pole error) come back within TOL_IN of the largest amplitude, with either a
 * speed or a position channel. */
static void test_in_band(void **state) {
  (void)state;
  const wave w[] = {{1e-3, 1.0, 0.3}, {5e-4, 2.0, 1.1}, {3e-4, 0.8, 2.0},
                    {2e-4, 1.5, -0.4}};
  for (int with_x = 0; with_x <= 1; ++with_x) {
    xd_record *r = make_record(w, 4, LENGTH, FS, with_x);
    xd_trajectory *t = compute(r);
    for (size_t i = 0; i < 4; ++i)
      assert_true(fabs(xd_trajectory_response(t, V / w[i].lambda) - 1.0) <
                  5e-4);
    XD_ASSERT_REL(t->v_mean, V, 1e-9);
    XD_ASSERT_REL(t->f_lo, V / 10.0, 1e-9);
    XD_ASSERT_REL(t->f_hi, V / 0.2, 1e-9);
    assert_true(t->fs_work >= 16.0 * t->f_hi && t->fs_work < 32.0 * t->f_hi);
    /* the kept part: beyond the 7.5 m tapers and 2 lambda_max */
    assert_true(t->x_first_valid >= 0.05 * LENGTH + 20.0 - 0.011);
    assert_true(t->x_last_valid <= 0.95 * LENGTH - 20.0 + 0.011);
    assert_true(t->n > 9000);
    XD_ASSERT_REL(t->x[1] - t->x[0], P.dx, 1e-9);
    const double e = max_error(t, w, 4, 0);
    printf("in band (%s): max error %.3e of A = 1 mm\n",
           with_x ? "position" : "speed", e / 1e-3);
    assert_true(e <= TOL_IN * 1e-3);
    xd_trajectory_destroy(&t);
    assert_null(t);
    xd_record_destroy(&r);
  }
}

/* One wave each below f_lo, in the band near f_hi, and above f_hi: it comes
 * back scaled by the designed response (which is far from 1 there). */
static void test_edges(void **state) {
  (void)state;
  const wave w[] = {{1e-3, 11.5, 0.5}, /* f = 0.87 f_lo */
                    {1e-3, 0.25, 0.2}, /* f = 0.8 f_hi, in band */
                    {1e-3, 0.17, 1.0}}; /* f = 1.18 f_hi */
  const double lo[] = {5e-3, 0.5, 5e-3}, hi[] = {5e-2, 0.8, 5e-2};
  for (size_t i = 0; i < 3; ++i) {
    xd_record *r = make_record(&w[i], 1, LENGTH, FS, 0);
    xd_trajectory *t = compute(r);
    const double H = xd_trajectory_response(t, V / w[i].lambda);
    assert_true(H > lo[i] && H < hi[i]);
    const double e = max_error(t, &w[i], 1, 1);
    printf("lambda %.3g m: response %.4e, max error %.3e of A\n",
           w[i].lambda, H, e / w[i].A);
    assert_true(e <= TOL_EDGE * w[i].A);
    xd_trajectory_destroy(&t);
    xd_record_destroy(&r);
  }
}

/* The designed band-pass against the ideal Butterworth magnitude, and the
 * chain's response at the edges: (1/sqrt 2)^6 = 1/8 at f_lo and f_hi. */
static void test_design(void **state) {
  (void)state;
  const wave w = {1e-3, 1.0, 0.0};
  xd_record *r = make_record(&w, 1, 100.0, FS, 0);
  xd_trajectory *t = compute(r);
  printf("design deviation %.3e, anti-alias ripple %.3e, M = %zu\n",
         t->deviation, t->antialias_ripple, t->decimation);
  assert_true(t->deviation < 1e-3);
  assert_true(t->antialias_ripple < 1e-5);
  assert_true(fabs(xd_trajectory_response(t, t->f_lo) - 0.125) < 1e-3);
  assert_true(fabs(xd_trajectory_response(t, t->f_hi) - 0.125) < 1e-3);
  /* bilinear Butterworth by hand at f = 2 f_hi, order 4 */
  const double T = tan(M_PI * 2.0 * t->f_hi / t->fs_work) /
                   tan(M_PI * t->f_hi / t->fs_work);
  const double lp = pow(1.0 + pow(T, 8.0), -3.0);
  assert_true(fabs(xd_trajectory_response(t, 2.0 * t->f_hi) - lp) < 1e-3 * lp +
              1e-9);
  assert_non_null(strstr(t->kept, "taper"));
  xd_trajectory_destroy(&t);
  xd_record_destroy(&r);
}

/* A simulated trajectory on an x grid through the same band: dx = 10 mm
 * is 20 samples per lambda_min, no decimation, so the design runs at
 * v / dx and the waves come back scaled by the ideal bilinear Butterworth
 * at that rate (by hand: (1 + (tan(pi f dx/lmax)... ) below). */
static double ideal_x(double lambda, double dx) {
  const double t = tan(M_PI * dx / lambda);
  const double hp = pow(tan(M_PI * dx / P.lambda_max) / t, 8.0);
  const double lp = pow(t / tan(M_PI * dx / P.lambda_min), 8.0);
  return pow((1.0 + hp) * (1.0 + lp), -3.0);
}

static void test_bandpass_x(void **state) {
  (void)state;
  const wave w[] = {{1e-3, 1.0, 0.3}, {1e-3, 0.25, 0.2}, {1e-3, 9.0, 0.7}};
  const size_t n = 15001;
  const double dx = 0.01;
  double *z = calloc(2 * n, sizeof *z), *out = z + n;
  assert_non_null(z);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < 3; ++k) z[i] += wave_at(&w[k], dx * (double)i);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_trajectory_bandpass_x(z, n, dx, &P, V, out, &err),
                   XD_OK);
  double e = 0.0;
  for (size_t i = 3000; i + 3000 < n; ++i) { /* beyond 2 lambda_max + 10 m */
    double zi = 0.0;
    for (size_t k = 0; k < 3; ++k)
      zi += ideal_x(w[k].lambda, dx) * wave_at(&w[k], dx * (double)i);
    e = fmax(e, fabs(out[i] - zi));
  }
  printf("band-pass in x: max error %.3e of A (ideal response %.4f, %.4f)\n",
         e / 1e-3, ideal_x(0.25, dx), ideal_x(9.0, dx));
  assert_true(e <= TOL_EDGE * 1e-3);
  /* a grid too coarse for lambda_min */
  assert_int_equal(xd_trajectory_bandpass_x(z, n, 0.1, &P, V, out, &err),
                   XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "lambda_min"));
  free(z);
}

static void expect_refusal(const xd_record *r, const xd_trajectory_params *p,
                           const char *key) {
  xd_trajectory *t = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_trajectory_compute(r, p, &t, &err), XD_ERR_INPUT);
  assert_null(t);
  if (!strstr(err.msg, key) || !strstr(err.msg, "synthetic.h5"))
    fail_msg("message '%s' does not name %s and the source", err.msg, key);
}

static void test_bad_input(void **state) {
  (void)state;
  const wave w = {1e-3, 1.0, 0.0};
  xd_record *r = make_record(&w, 1, 60.0, FS, 0);
  xd_trajectory_params p = P;
  p.lambda_min = 10.0;
  expect_refusal(r, &p, "[trajectory] lambda_min");
  p.lambda_min = 12.0;
  expect_refusal(r, &p, "[trajectory] lambda_max");
  xd_record_destroy(&r);
  r = make_record(&w, 1, 15.0, FS, 0); /* shorter than 2 lambda_max */
  expect_refusal(r, &P, "[trajectory] lambda_max");
  xd_record_destroy(&r);
  r = make_record(&w, 1, 40.0, FS, 0); /* nothing left beyond 2 lambda_max */
  expect_refusal(r, &P, "[trajectory] lambda_max");
  xd_record_destroy(&r);
  r = make_record(&w, 1, 60.0, 200.0, 0); /* f_hi = 139 Hz > 100 Hz */
  expect_refusal(r, &P, "[trajectory] lambda_min");
  xd_record_destroy(&r);
}

/* The result's limit (issue #24 item 4): an in-band wave of 0.5 m comes
 * back (response 1 at 1 m), one of 2 m would be a trajectory beyond the 1
 * m of a wheel's path: XD_ERR_SOLVER naming the source, nothing made. */
static void test_limit(void **state) {
  (void)state;
  const wave ok = {0.5, 1.0, 0.3}, big = {2.0, 1.0, 0.3};
  xd_record *r = make_record(&ok, 1, LENGTH, FS, 0);
  xd_trajectory *t = compute(r);
  assert_true(max_error(t, &ok, 1, 0) <= TOL_IN * 0.5);
  xd_trajectory_destroy(&t);
  xd_record_destroy(&r);
  r = make_record(&big, 1, LENGTH, FS, 0);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_trajectory_compute(r, &P, &t, &err), XD_ERR_SOLVER);
  assert_null(t);
  if (!strstr(err.msg, "synthetic.h5") ||
      !strstr(err.msg, "beyond the limit of 1 m"))
    fail_msg("message '%s'", err.msg);
  xd_record_destroy(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_in_band),    cmocka_unit_test(test_edges),
      cmocka_unit_test(test_design),     cmocka_unit_test(test_bandpass_x),
      cmocka_unit_test(test_bad_input),  cmocka_unit_test(test_limit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
