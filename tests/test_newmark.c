/* Tests of the paper's Newmark scheme (S5-S7) against closed forms and
 * symmetry: a slow moving force gives Hetenyi's static w0; on a straight
 * track every node away from the ends sees the same maximum deflection. */
#include <stdlib.h>
#include <string.h>

#include "xd_test_util.h"

/* A moving force (m_U = 0, constant load) at alpha = v/v_cr = 0.03 is
 * quasi-static: the maximum deflection of nodes mid-run is Hetenyi's w0
 * within 1 %. */
static void test_slow_moving_force(void **state) {
  (void)state;
  const double vcr = xd_critical_speed_cf(XD_T1_K, XD_T1_EI, XD_T1_M);
  xd_params p = xd_paper_params(30.0, 0.02, 0.03 * vcr);
  p.vehicle.unsprung_mass = 0.0;
  p.vehicle.suspension_frequency = 0.0;
  p.geometry.dip_depth = 0.0;
  xd_run_t r;
  xd_run_pass(&p, &r);
  const double beta = xd_hetenyi_beta(XD_T1_K, XD_T1_EI);
  const double w0 = XD_T1_F0 * beta / (2.0 * XD_T1_K);
  double worst = 0.0;
  for (size_t i = 0; i < r.pass->n_nodes; ++i) {
    double x = (double)i * 0.02;
    if (x < 10.0 || x > 20.0) continue;
    double e = fabs(r.pass->deflection_max[i] - w0) / w0;
    if (e > worst) worst = e;
  }
  print_message("alpha 0.03: max |w_max - w0|/w0 over 10..20 m = %.3e\n",
                worst);
  assert_true(worst < 0.01);
  /* the contact force of a massless wheel is the applied load */
  for (size_t s = 0; s < r.pass->n_t; ++s)
    XD_ASSERT_REL(r.pass->contact_force[s], XD_T1_F0, 1e-12);
  xd_free_run(&r);
}

/* Straight track, the paper's wheel with its sprung mass at 100 km/h:
 * translation invariance makes deflection_max uniform away from the ends
 * (within 0.1 %), and the support load envelope too. */
static void test_straight_track_uniform(void **state) {
  (void)state;
  xd_params p = xd_paper_params(30.0, 0.01, 100.0 / 3.6);
  p.geometry.dip_depth = 0.0;
  xd_run_t r;
  xd_run_pass(&p, &r);
  double lo = INFINITY, hi = -INFINITY, qlo = INFINITY, qhi = -INFINITY;
  for (size_t i = 0; i < r.pass->n_nodes; ++i) {
    double x = (double)i * 0.01;
    if (x < 10.0 || x > 20.0) continue;
    lo = fmin(lo, r.pass->deflection_max[i]);
    hi = fmax(hi, r.pass->deflection_max[i]);
    qlo = fmin(qlo, r.pass->support_load_max[i]);
    qhi = fmax(qhi, r.pass->support_load_max[i]);
  }
  print_message("straight track: deflection_max spread %.3e, support load "
                "spread %.3e (relative)\n",
                (hi - lo) / hi, (qhi - qlo) / qhi);
  assert_true((hi - lo) / hi < 1e-3);
  assert_true((qhi - qlo) / qhi < 1e-3);
  /* static start: the sprung mass sits at the wheel, F_C starts at F_0 */
  XD_ASSERT_REL(r.pass->contact_force[0], XD_T1_F0, 1e-12);
  xd_free_run(&r);
}

/* The dip makes the wheel hit the nose: the peak contact force is well above
 * F_0 (order of magnitude from Jenkins' P2, validation-anchors 5) and occurs
 * just after the nose; before the dip F_C stays within 5 % of F_0 (the sprung mass
 * still rings after the static start). */
static void test_crossing_impact(void **state) {
  (void)state;
  xd_params p = xd_paper_params(30.0, 0.01, 100.0 / 3.6);
  p.geometry.dip_depth = 3e-3;
  p.geometry.nose_position = 10.0;
  xd_run_t r;
  xd_run_pass(&p, &r);
  double Fmax = 0.0, xmax = 0.0;
  for (size_t s = 0; s < r.pass->n_t; ++s)
    if (r.pass->contact_force[s] > Fmax)
      Fmax = r.pass->contact_force[s], xmax = r.pass->x_contact[s];
  print_message("peak contact force %.1f kN at x = %.3f m\n", 1e-3 * Fmax,
                xmax);
  assert_true(Fmax > 1.5 * XD_T1_F0 && Fmax < 6.0 * XD_T1_F0);
  assert_true(xmax >= 10.0 && xmax < 10.2);
  for (size_t s = 0; s < r.pass->n_t; ++s)
    if (r.pass->x_contact[s] < 8.5 && r.pass->x_contact[s] > 6.0)
      XD_ASSERT_REL(r.pass->contact_force[s], XD_T1_F0, 0.05);
  xd_free_run(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_slow_moving_force),
      cmocka_unit_test(test_straight_track_uniform),
      cmocka_unit_test(test_crossing_impact),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
