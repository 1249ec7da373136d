/* The pass's outputs beside its series: the exact envelopes over an
 * integrator step (the Hermite extrema), the probes' interpolation, and the
 * envelopes of every adaptive solver against a finely sampled field. */
#include <stdlib.h>

#include "xd_test_util.h"

/* The extrema of a cubic on [0, 1] by brute force: 2e6 + 1 samples (the
 * sampling error is below f'' ds^2 / 8 ~ 1e-12 here). */
static void brute_extrema(const double c[4], double *max, double *min) {
  *max = -INFINITY, *min = INFINITY;
  for (long i = 0; i <= 2000000; ++i) {
    double s = (double)i / 2e6;
    double f = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
    *max = fmax(*max, f), *min = fmin(*min, f);
  }
}

static void test_hermite_extrema(void **state) {
  (void)state;
  /* cubics f(s) = c0 + c1 s + c2 s^2 + c3 s^3, mapped to an interval of
   * length h: the slopes handed over are per unit time, f'(s) / h */
  const double cubics[][4] = {{2.0, 0.3, -1.2, 1.0},   /* both roots inside */
                              {0.0, 4.0, -4.0, 0.0},   /* parabola, max 1 */
                              {1.0, -0.5, 0.0, 0.0},   /* linear */
                              {-3.0, 0.0, 6.0, -4.0},  /* max at s = 1 */
                              {0.0, 1e-9, -3.0, 2.0}}; /* min at s = 1 */
  const double hs[] = {1.0, 1e-5, 3.7};
  for (size_t k = 0; k < sizeof cubics / sizeof cubics[0]; ++k)
    for (size_t j = 0; j < sizeof hs / sizeof hs[0]; ++j) {
      const double *c = cubics[k], h = hs[j];
      double q0 = c[0], q1 = c[0] + c[1] + c[2] + c[3];
      double d0 = c[1] / h, d1 = (c[1] + 2.0 * c[2] + 3.0 * c[3]) / h;
      double hi, lo, bhi, blo;
      xd_hermite_extrema(q0, d0, q1, d1, h, &hi, &lo);
      brute_extrema(c, &bhi, &blo);
      XD_ASSERT_CLOSE(hi, bhi, 1e-11);
      XD_ASSERT_CLOSE(lo, blo, 1e-11);
    }
  double hi, lo;
  xd_hermite_extrema(0.0, 4.0, 0.0, -4.0, 1.0, &hi, &lo);
  XD_ASSERT_CLOSE(hi, 1.0, 1e-15); /* the parabola's vertex, exactly */
}

/* A span folded into the envelopes: each node's z(t) a cubic in t with a
 * known maximum inside the span, and u = z_t. */
static void test_fold_span(void **state) {
  (void)state;
  xd_error err;
  xd_pass *p = NULL;
  assert_int_equal(xd_pass_create(5, &p, &err), XD_OK);
  const double h = 2e-3, k[5] = {1e7, 2e7, 3e7, 4e7, 5e7},
               eta[5] = {0.0, 1e5, 2e5, 3e5, 4e5};
  double z[2][3], zt[2][3], u[2][3], ut[2][3], qmax[3], zmax[3], zmin[3];
  for (int i = 0; i < 3; ++i) {
    /* z(s) = a (s - s0)^2 (1 - s) ... written as a cubic in s = t / h */
    const double a = 1e-3 * (i + 1), s0 = 0.2 + 0.25 * i;
    const double c[4] = {a * s0 * s0, -a * (2 * s0 + s0 * s0), a * (1 + 2 * s0),
                         -a};
    const double n = (double)(i + 1); /* node */
    for (int e = 0; e < 2; ++e) {
      double s = e;
      z[e][i] = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
      zt[e][i] = (c[1] + s * (2 * c[2] + 3 * s * c[3])) / h;
      u[e][i] = zt[e][i];
      ut[e][i] = (2 * c[2] + 6 * s * c[3]) / (h * h);
    }
    /* the truth by brute force over s, for z and q = k z + eta z_t */
    zmax[i] = qmax[i] = -INFINITY, zmin[i] = INFINITY;
    for (long m = 0; m <= 1000000; ++m) {
      double s = (double)m / 1e6;
      double zz = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
      double zd = (c[1] + s * (2 * c[2] + 3 * s * c[3])) / h;
      zmax[i] = fmax(zmax[i], zz), zmin[i] = fmin(zmin[i], zz);
      qmax[i] = fmax(qmax[i], k[(int)n] * zz + eta[(int)n] * zd);
    }
  }
  xd_pass_span sp = {1, 3, h, {z[0], z[1]}, {zt[0], zt[1]}, {u[0], u[1]},
                     {ut[0], ut[1]}};
  xd_pass_fold_span(p, k, eta, &sp);
  for (int i = 0; i < 3; ++i) {
    XD_ASSERT_REL(p->deflection_max[i + 1], zmax[i], 1e-9);
    XD_ASSERT_CLOSE(p->deflection_min[i + 1], zmin[i], 1e-12);
    XD_ASSERT_REL(p->support_load_max[i + 1], qmax[i], 1e-9);
  }
  /* untouched nodes keep their reset values */
  assert_true(isinf(p->support_load_max[0]) && isinf(p->deflection_min[4]));
  xd_pass_destroy(&p);
}

/* Probes read the cubic Lagrange interpolant: exact for a cubic in x, and
 * exactly the node's value on a node. */
static void test_probes_interpolate(void **state) {
  (void)state;
  xd_params par = xd_paper_params(10.0, 0.1, 27.8);
  xd_error err;
  xd_beam *beam = NULL;
  assert_int_equal(xd_beam_create_from_params(&par.track, &beam, &err), XD_OK);
  const size_t n = xd_beam_num_nodes(beam);
  xd_pass *p = NULL;
  assert_int_equal(xd_pass_create(n, &p, &err), XD_OK);
  const double xs[] = {2.0, 2.0537, 0.01, 9.97, 10.0, 0.0};
  assert_int_equal(xd_pass_set_probes(p, beam, xs, 6, &err), XD_OK);
  double *z = calloc(2 * n, sizeof *z), *zd = z + n;
  for (size_t i = 0; i < n; ++i) {
    double x = xd_beam_x(beam, i);
    z[i] = 1e-3 * x * (x - 4.0) * (x - 10.0);
    zd[i] = 2e-2 * x * x * (x - 10.0);
  }
  assert_int_equal(xd_pass_append(p, 0, 0, 0, 0, 0, 0, 0, &err), XD_OK);
  xd_pass_sample_probes(p, xd_beam_stiffness_c(beam), xd_beam_viscosity_c(beam),
                        z, zd);
  for (size_t j = 0; j < 6; ++j) {
    double x = xs[j];
    double ze = 1e-3 * x * (x - 4.0) * (x - 10.0);
    double zde = 2e-2 * x * x * (x - 10.0);
    XD_ASSERT_CLOSE(p->probe_z[j], ze, 1e-14);
    XD_ASSERT_CLOSE(p->probe_zt[j], zde, 1e-12);
    XD_ASSERT_CLOSE(p->probe_q[j], XD_T1_K * ze + XD_T1_ETA * zde, 1e-6);
  }
  /* a probe outside the beam is refused */
  const double bad = 10.5;
  assert_int_equal(xd_pass_set_probes(p, beam, &bad, 1, &err), XD_ERR_INPUT);
  free(z);
  xd_pass_destroy(&p);
  xd_beam_destroy(&beam);
}

/* Every adaptive solver: its exact envelope against the maxima of fields
 * sampled every dt = 10 us. A sample can only be lower than the envelope,
 * by at most the sampling error |q''| dt^2 / 8 near the peak; q'' dt^2 is
 * bounded by the largest second difference of the samples around it
 * (taken four times, for the variation of q'' between samples). */
static double sampling_bound(const double *q, size_t nf, size_t stride,
                             size_t f) {
  double b = 0.0;
  for (size_t g = f > 2 ? f - 2 : 1; g <= f + 2 && g + 1 < nf; ++g)
    b = fmax(b, fabs(q[(g + 1) * stride] - 2.0 * q[g * stride] +
                     q[(g - 1) * stride]));
  return 4.0 * b / 8.0;
}

static void check_envelope_against_fields(xd_method method) {
  xd_params par = xd_paper_params(14.0, 0.04, 27.78);
  par.solver.method = method;
  par.solver.contact = XD_CONTACT_HERTZ;
  par.vehicle.hertz_stiffness = 0.0; /* from the wheel radius */
  par.geometry.nose_position = 10.0;
  par.geometry.nose_smoothing_length = 0.05;
  par.vehicle.x_start = 9.0, par.vehicle.x_end = 11.0;
  xd_error err;
  xd_run_t r;
  memset(&r, 0, sizeof r);
  assert_int_equal(xd_beam_create_from_params(&par.track, &r.beam, &err), XD_OK);
  assert_int_equal(xd_geometry_create(&par.geometry, "test", &r.geom, &err),
                   XD_OK);
  const size_t n = xd_beam_num_nodes(r.beam);
  assert_int_equal(xd_pass_create(n, &r.pass, &err), XD_OK);
  assert_int_equal(xd_pass_set_field_interval(r.pass, 1e-5, &err), XD_OK);
  int rc = xd_pass_run(&par, r.beam, r.geom, r.pass, &err);
  if (rc != XD_OK) fail_msg("pass failed: %s", err.msg);
  const xd_pass *p = r.pass;
  const size_t nf = p->n_fields;
  assert_true(nf > 7000);
  double qmax = 0.0, worst = -INFINITY, gap = 0.0;
  size_t interior = 0;
  for (size_t i = 0; i < n; ++i) qmax = fmax(qmax, p->support_load_max[i]);
  for (size_t i = 0; i < n; ++i) {
    size_t fm = 0;
    double zm = -INFINITY, zn = INFINITY;
    for (size_t f = 0; f < nf; ++f) {
      if (p->field_q[f * n + i] > p->field_q[fm * n + i]) fm = f;
      zm = fmax(zm, p->field_z[f * n + i]);
      zn = fmin(zn, p->field_z[f * n + i]);
    }
    double m = p->field_q[fm * n + i], env = p->support_load_max[i];
    /* no sample above the envelope (rounding only) */
    assert_true(m <= env + 1e-12 * qmax);
    assert_true(zm <= p->deflection_max[i] + 1e-15);
    assert_true(zn >= p->deflection_min[i] - 1e-15);
    /* and the envelope within the sampling error above the samples */
    double bound = sampling_bound(p->field_q + i, nf, n, fm) + 1e-9 * qmax;
    /* a maximum at the first or last snapshot: the envelope also covers
     * the end of the pass after the last snapshot (far nodes, still
     * rising); the interior maxima are the test */
    if (fm == 0 || fm + 1 == nf) continue;
    ++interior;
    worst = fmax(worst, (env - m) / bound);
    gap = fmax(gap, (env - m) / qmax);
  }
  assert_true(interior > 100);
  print_message("method %d: %zu fields, %zu interior maxima, envelope above the samples by up to "
                "%.3g of the maximum, %.3g of the sampling bound\n",
                (int)method, nf, interior, gap, worst);
  if (!(worst <= 1.0))
    fail_msg("the envelope exceeds the finest samples by %.3g x the "
             "sampling bound", worst);
  xd_free_run(&r);
}

static void test_envelopes_every_adaptive_solver(void **state) {
  (void)state;
  check_envelope_against_fields(XD_METHOD_IDA);
  check_envelope_against_fields(XD_METHOD_CVODE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hermite_extrema),
      cmocka_unit_test(test_fold_span),
      cmocka_unit_test(test_probes_interpolate),
      cmocka_unit_test(test_envelopes_every_adaptive_solver),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
