/* Tests of the reference solver: the analytic Jacobian against finite
 * differences of the residual (rigid and Hertz contact, with suspension),
 * a slow moving force against Hetenyi, and IDA against newmark-paper on a
 * straight track (a second solver). */
#include <math.h>
#include <stdlib.h>

#include <sundials/sundials_types.h>

#include "solver/bsys/bsys_impl.h"
#include "xd_test_util.h"

/* Dense copy of the CSC values. */
static double *dense(const xd_bsys *s, const sunindextype *cp,
                     const sunindextype *ri, const double *val) {
  size_t nv = (size_t)s->nv;
  double *D = calloc(nv * nv, sizeof *D);
  assert_non_null(D);
  for (size_t c = 0; c < nv; ++c)
    for (sunindextype q = cp[c]; q < cp[c + 1]; ++q) {
      if (q > cp[c]) assert_true(ri[q] > ri[q - 1]); /* sorted, no dupes */
      D[(size_t)ri[q] * nv + c] = val[q];
    }
  return D;
}

static void check_jacobian(xd_contact contact) {
  xd_params p = xd_paper_params(2.0, 0.05, 30.0);
  p.vehicle.x_start = 0.6;
  p.vehicle.x_end = 1.6;
  p.geometry.nose_position = 1.0;
  p.geometry.dip_depth = 3e-3;
  p.solver.contact = contact;
  xd_beam *b = NULL;
  xd_geometry *g = NULL;
  assert_int_equal(xd_beam_create_from_params(&p.track, &b, NULL), XD_OK);
  /* a non-uniform bed exercises the per-node fields */
  for (size_t i = 0; i < xd_beam_num_nodes(b); ++i)
    xd_beam_stiffness(b)[i] *= 1.0 + 0.3 * sin((double)i);
  assert_int_equal(xd_geometry_create(&p.geometry, "t", &g, NULL), XD_OK);
  xd_bsys s;
  memset(&s, 0, sizeof s);
  assert_int_equal(xd_bsys_init(&s, &p, b, g, NULL), XD_OK);
  const size_t nv = (size_t)s.nv;
  double *y = calloc(6 * nv, sizeof *y);
  assert_non_null(y);
  double *yp = y + nv, *r1 = yp + nv, *r2 = r1 + nv, *yy = r2 + nv,
         *yyp = yy + nv;
  for (size_t i = 0; i < nv; ++i) {
    y[i] = 1e-3 * (1.0 + 0.5 * sin(0.7 * (double)i));
    yp[i] = 1e-2 * cos(0.3 * (double)i);
  }
  const double t = 0.0123, cj = 1234.5; /* x_c between nodes */
  if (contact == XD_CONTACT_HERTZ) {
    xd_contact_state c;
    xd_bsys_contact(&s, t, y, &c);
    y[XD_IZU(&s)] = c.w + c.zE + 2e-4; /* in contact */
  }
  sunindextype nnz = xd_bsys_nnz(&s);
  sunindextype *cp = calloc(nv + 1, sizeof *cp), *ri = calloc((size_t)nnz, sizeof *ri);
  double *val = calloc((size_t)nnz, sizeof *val);
  assert_non_null(cp), assert_non_null(ri), assert_non_null(val);
  xd_bsys_pattern(&s, cp, ri);
  assert_int_equal(cp[nv], nnz);
  xd_bsys_jacobian(&s, t, cj, y, yp, cp, ri, val);
  double *D = dense(&s, cp, ri, val);
  double worst = 0.0;
  for (size_t j = 0; j < nv; ++j) {
    double col[2048];
    assert_true(nv <= 2048);
    for (int part = 0; part < 2; ++part) { /* d/dy, then cj d/dy' */
      const double *base = part ? yp : y;
      double h = 1e-4 * fmax(fabs(base[j]), 1e-5);
      memcpy(yy, y, nv * sizeof *y);
      memcpy(yyp, yp, nv * sizeof *y);
      double *tgt = part ? yyp : yy;
      tgt[j] = base[j] + h;
      xd_bsys_residual(&s, t, yy, yyp, r1);
      tgt[j] = base[j] - h;
      xd_bsys_residual(&s, t, yy, yyp, r2);
      for (size_t i = 0; i < nv; ++i) {
        double d = (r1[i] - r2[i]) / (2.0 * h) * (part ? cj : 1.0);
        col[i] = part ? col[i] + d : d;
      }
    }
    for (size_t i = 0; i < nv; ++i) {
      /* tolerance: 1e-5 of the entry, or 1e-7 of the row's largest entry
       * (the rounding of the large bending terms in the differences) */
      double a = D[i * nv + j], rowmax = 0.0;
      for (size_t q = 0; q < nv; ++q) rowmax = fmax(rowmax, fabs(D[i * nv + q]));
      double e = fabs(a - col[i]) / (1e-5 * fabs(a) + 1e-7 * rowmax + 1e-300);
      if (e > worst) worst = e;
      if (e > 1.0)
        fail_msg("J(%zu,%zu) = %.10g, finite differences %.10g", i, j, a,
                 col[i]);
    }
  }
  print_message("contact %d: worst Jacobian error %.2e of its tolerance over "
                "%zu columns\n", (int)contact, worst, nv);
  free(D);
  free(cp), free(ri), free(val), free(y);
  xd_bsys_free(&s);
  xd_geometry_destroy(&g);
  xd_beam_destroy(&b);
}

static void test_jacobian_rigid(void **state) {
  (void)state;
  check_jacobian(XD_CONTACT_RIGID);
}

static void test_jacobian_hertz(void **state) {
  (void)state;
  check_jacobian(XD_CONTACT_HERTZ);
}

/* A slow moving force (alpha = 0.03, m_U = 0, constant load) on the IDA
 * path reproduces Hetenyi's w0 within 1 % at every node mid-run. */
static void test_ida_slow_force(void **state) {
  (void)state;
  const double vcr = xd_critical_speed_cf(XD_T1_K, XD_T1_EI, XD_T1_M);
  xd_params p = xd_paper_params(30.0, 0.02, 0.03 * vcr);
  p.solver.method = XD_METHOD_IDA;
  p.vehicle.unsprung_mass = 0.0;
  p.vehicle.suspension_frequency = 0.0;
  p.vehicle.x_start = 10.0, p.vehicle.x_end = 20.0;
  xd_run_t r;
  xd_run_pass(&p, &r);
  const double beta = xd_hetenyi_beta(XD_T1_K, XD_T1_EI);
  const double w0 = XD_T1_F0 * beta / (2.0 * XD_T1_K);
  double worst = 0.0;
  for (size_t i = 0; i < r.pass->n_nodes; ++i) {
    double x = (double)i * 0.02;
    if (x < 12.0 || x > 18.0) continue;
    worst = fmax(worst, fabs(r.pass->deflection_max[i] - w0) / w0);
  }
  print_message("IDA, alpha 0.03: max |w_max - w0|/w0 = %.3e (%ld steps)\n",
                worst, r.pass->stats.steps);
  assert_true(worst < 0.01);
  xd_free_run(&r);
}

/* A second solver: on a straight track with the paper's suspension at
 * 100 km/h and a massless wheel (m_U = 0: the paper's node snapping then
 * loses no convective term), IDA and newmark-paper give the same deflection
 * envelope mid-run within 0.5 % at dx = 20 mm. */
static void test_ida_vs_newmark_straight(void **state) {
  (void)state;
  xd_params p = xd_paper_params(30.0, 0.02, 100.0 / 3.6);
  p.geometry.dip_depth = 0.0;
  p.vehicle.unsprung_mass = 0.0;
  xd_run_t a, b;
  xd_run_pass(&p, &a);
  p.solver.method = XD_METHOD_IDA;
  xd_run_pass(&p, &b);
  double worst = 0.0;
  for (size_t i = 0; i < a.pass->n_nodes; ++i) {
    double x = (double)i * 0.02;
    if (x < 10.0 || x > 20.0) continue;
    worst = fmax(worst, fabs(a.pass->deflection_max[i] -
                             b.pass->deflection_max[i]) /
                            b.pass->deflection_max[i]);
  }
  print_message("straight track: IDA vs newmark deflection_max %.3e "
                "(IDA %ld steps)\n", worst, b.pass->stats.steps);
  assert_true(worst < 5e-3);
  xd_free_run(&a);
  xd_free_run(&b);
}

/* Two independent integrators of the same semi-discrete Hertz model: IDA
 * (residual form) and CVODE (explicit ODE form, its own error control) agree
 * on the support-load envelope within 0.2 % and on the peak contact force
 * within 0.5 % at rtol 1e-6 (paper case, dx = 40 mm). */
static void test_cvode_vs_ida_hertz(void **state) {
  (void)state;
  xd_params p = xd_paper_params(30.0, 0.04, 100.0 / 3.6);
  p.geometry.dip_depth = 3e-3;
  p.geometry.nose_position = 10.0;
  p.vehicle.x_end = 14.0;
  p.solver.contact = XD_CONTACT_HERTZ;
  p.solver.method = XD_METHOD_IDA;
  xd_run_t a, b;
  xd_run_pass(&p, &a);
  p.solver.method = XD_METHOD_CVODE;
  xd_run_pass(&p, &b);
  double qmax = 0.0, dq = 0.0, Fa = 0.0, Fb = 0.0;
  for (size_t i = 0; i < a.pass->n_nodes; ++i) {
    double x = (double)i * 0.04;
    if (x < 6.0 || x > 14.0) continue;
    qmax = fmax(qmax, a.pass->support_load_max[i]);
    dq = fmax(dq, fabs(a.pass->support_load_max[i] - b.pass->support_load_max[i]));
  }
  for (size_t k = 0; k < a.pass->n_t; ++k) Fa = fmax(Fa, a.pass->contact_force[k]);
  for (size_t k = 0; k < b.pass->n_t; ++k) Fb = fmax(Fb, b.pass->contact_force[k]);
  print_message("hertz: IDA %ld steps, CVODE %ld steps; envelope diff %.2e, "
                "peak F %.2f vs %.2f kN\n", a.pass->stats.steps,
                b.pass->stats.steps, dq / qmax, 1e-3 * Fa, 1e-3 * Fb);
  assert_true(dq / qmax < 2e-3);
  XD_ASSERT_REL(Fb, Fa, 5e-3);
  assert_true(Fa > 1.5 * XD_T1_F0); /* the nose is hit */
  xd_free_run(&a);
  xd_free_run(&b);
}

/* The wheel acceleration written from the state (m_U a_U = F_susp - F_C)
 * against an independent estimate: the central second difference of the
 * wheel displacement samples, over a smoothed crossing (no kink, so z_U is
 * smooth). The difference is the second difference's O(h^2) error and the
 * tolerances' (atol / h^2): at most 2 % of the largest |a_U| at h = 0.2 ms
 * with atol 1e-12 m. */
static void check_wheel_accel(xd_method method, xd_contact contact) {
  xd_params p = xd_paper_params(20.0, 0.04, 100.0 / 3.6);
  p.vehicle.x_start = 8.5;
  p.vehicle.x_end = 11.5;
  p.geometry.dip_depth = 3e-3;
  p.geometry.nose_smoothing_length = 0.2;
  p.solver.method = method;
  p.solver.contact = contact;
  p.solver.rtol = 1e-8;
  p.solver.atol = 1e-12;
  p.solver.atol_velocity = 1e-9;
  p.solver.output_interval = 2e-4;
  xd_run_t r;
  xd_run_pass(&p, &r);
  const xd_pass *ps = r.pass;
  double a_max = 0.0, d_max = 0.0;
  for (size_t k = 1; k + 1 < ps->n_t; ++k) {
    double h0 = ps->t[k] - ps->t[k - 1], h1 = ps->t[k + 1] - ps->t[k];
    if (fabs(h0 - h1) > 1e-3 * h1) continue; /* an event sample */
    double fd = (ps->wheel_displacement[k + 1] - 2.0 * ps->wheel_displacement[k] +
                 ps->wheel_displacement[k - 1]) / (h0 * h1);
    a_max = fmax(a_max, fabs(ps->wheel_acceleration[k]));
    d_max = fmax(d_max, fabs(fd - ps->wheel_acceleration[k]));
  }
  print_message("method %d contact %d: max |a_U| %.3g m/s^2, max |a_U - "
                "second difference| %.3g m/s^2\n",
                (int)method, (int)contact, a_max, d_max);
  assert_true(a_max > 1.0); /* the dip excites the wheel */
  assert_true(d_max <= 2e-2 * a_max);
  xd_free_run(&r);
}

static void test_wheel_acceleration(void **state) {
  (void)state;
  check_wheel_accel(XD_METHOD_IDA, XD_CONTACT_RIGID);
  check_wheel_accel(XD_METHOD_IDA, XD_CONTACT_HERTZ);
  check_wheel_accel(XD_METHOD_CVODE, XD_CONTACT_HERTZ);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jacobian_rigid),
      cmocka_unit_test(test_jacobian_hertz),
      cmocka_unit_test(test_ida_slow_force),
      cmocka_unit_test(test_ida_vs_newmark_straight),
      cmocka_unit_test(test_cvode_vs_ida_hertz),
      cmocka_unit_test(test_wheel_acceleration),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
