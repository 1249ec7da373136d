/* The solver conformance tests: every registered solver (solver.h), with
 * every contact model it declares, through the same contract. A new solver
 * gets these by being registered. Fixtures are the embedded default case
 * with overrides (xd_case_set), as a user would write them:
 *   1. a massless wheel under a constant load on straight track carries
 *      F_C = F_0 at every sample;
 *   2. on straight track the support-load envelope is uniform away from the
 *      ends of the run;
 *   3. a slow pass deflects the rail by Hetényi's static w(0) = P beta/(2k);
 *   4. every series, envelope and event is finite;
 *   5. a solver that declares graded meshes (XD_SOLVER_GRADED) deflects the
 *      rail by Hetényi's w(0) in a slow pass that runs from the coarse part
 *      of a graded mesh through its ramp into the fine zone; one that does
 *      not refuses the mesh as bad input naming [track] dx_max;
 *   6. a solver that declares the tensionless bed (XD_SOLVER_TENSIONLESS)
 *      runs a slow pass over a void with finite results, and the rail over
 *      the void hangs open before and after the wheel and closes under it
 *      as the static rail does (xd_beam_static_bed, the exact law, with the
 *      load at each node of the run);
 * and the capability rules hold through the API (xd_pass_run). */
#include <stdio.h>
#include <stdlib.h>

#include "xd_test_util.h"

/* The straight-track fixture: a 20 m beam at dx = 50 mm, the wheel from
 * 5 m to 15 m, no dip and no wear, a constant load (no suspension). */
static const char *const straight[] = {
    "track.length=20 m",          "track.dx=50 mm",
    "vehicle.x_start=5 m",        "vehicle.x_end=15 m",
    "geometry.nose_position=10 m", "geometry.dip_depth=0 mm",
    "geometry.wear_cycles=0",      "vehicle.suspension_frequency=0 Hz",
    NULL};

typedef struct {
  xd_params p;
  xd_run_t r;
} fixture;

/* Default case + the fixture + extra overrides, for solver `type` with
 * contact `contact`; runs the pass. */
static void run_case(const xd_solver_type *type, const char *contact,
                     const char *const *extra, fixture *f) {
  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  assert_int_equal(xd_case_load_file(XD_PAPER_CASE, &c, &err), XD_OK);
  char buf[256];
  for (const char *const *s = straight; *s; ++s)
    assert_int_equal(xd_case_set(c, *s, &err), XD_OK);
  snprintf(buf, sizeof buf, "solver.method=%s", type->name);
  assert_int_equal(xd_case_set(c, buf, &err), XD_OK);
  snprintf(buf, sizeof buf, "solver.contact=%s", contact);
  assert_int_equal(xd_case_set(c, buf, &err), XD_OK);
  /* a solver that needs a wheel mass gets a light one */
  if (type->caps & XD_SOLVER_WHEEL_MASS)
    assert_int_equal(xd_case_set(c, "vehicle.unsprung_mass=20 kg", &err),
                     XD_OK);
  for (const char *const *s = extra; s && *s; ++s) {
    if ((type->caps & XD_SOLVER_WHEEL_MASS) &&
        strcmp(*s, "vehicle.unsprung_mass=0 kg") == 0)
      continue;
    assert_int_equal(xd_case_set(c, *s, &err), XD_OK);
  }
  if (xd_case_resolve(c, &f->p, NULL, &err) != XD_OK)
    fail_msg("%s/%s: %s", type->name, contact, err.msg);
  xd_case_destroy(&c);
  xd_run_pass(&f->p, &f->r);
}

/* Every (solver, contact) pair the registry declares. */
typedef void (*contract_fn)(const xd_solver_type *type, const char *contact);

static void for_every_solver(contract_fn fn) {
  size_t pairs = 0;
  for (size_t i = 0; i < xd_solver_count(); ++i) {
    const xd_solver_type *t = xd_solver_at(i);
    if (t->caps & XD_SOLVER_RIGID) fn(t, "rigid"), ++pairs;
    if (t->caps & XD_SOLVER_HERTZ) fn(t, "hertz"), ++pairs;
  }
  assert_true(pairs >= 5); /* newmark-paper, ida x2, cvode, arkode, ... */
}

static int in_window(const xd_params *p, double x, double margin) {
  return x >= p->vehicle.x_start + margin && x <= p->vehicle.x_end - margin;
}

/* 1. m_U = 0 (20 kg where a wheel mass is needed): F_C = F_0 - m_U a_U,
 * exactly F_0 for a massless rigid wheel. A massless Hertz wheel holds
 * F_C = F_0 through its algebraic row, to the integrator's tolerance on
 * z_U: dF/F = 1.5 d(delta)/delta with delta = (F_0/C_H)^(2/3) ~ 94 um and
 * d(delta) ~ rtol |z_U| + atol ~ 3 nm, times the Newton tolerance's
 * slack: 3e-4. With 20 kg, F_C - F_0 = -m_U a_U, the light wheel ringing
 * on its Hertz spring after the start: 1e-3 (a_U up to 5 m/s^2). */
static void massless_constant_load(const xd_solver_type *type,
                                   const char *contact) {
  const char *const extra[] = {"vehicle.unsprung_mass=0 kg", NULL};
  fixture f;
  run_case(type, contact, extra, &f);
  const xd_pass *p = f.r.pass;
  const double F0 = f.p.vehicle.wheel_load;
  const double tol = strcmp(contact, "rigid") == 0       ? 1e-12
                     : (type->caps & XD_SOLVER_WHEEL_MASS) ? 1e-3
                                                           : 3e-4;
  double worst = 0.0;
  for (size_t i = 0; i < p->n_t; ++i)
    worst = fmax(worst, fabs(p->contact_force[i] - F0) / F0);
  print_message("%-14s %-5s F_C = F_0: worst %.3g (tolerance %g)\n",
                type->name, contact, worst, tol);
  if (!(worst <= tol))
    fail_msg("%s/%s: F_C - F_0 up to %.3g of F_0", type->name, contact,
             worst);
  xd_free_run(&f.r);
}

/* 2. Straight track, the paper's wheel at 100 km/h: the support-load
 * envelope is uniform over the run shrunk by 2 m (more than the influence
 * length 1/beta = 1.6 m) at each end: max / min - 1 below 1e-3. (With the
 * velocity tolerance of docs/model.md for rigid contact, 1e-6 m/s: at the
 * default 1e-4 m/s rigid IDA's contact noise spreads it by 3 %.) */
static void uniform_envelopes(const xd_solver_type *type,
                              const char *contact) {
  const char *const extra[] = {"solver.atol_velocity=1e-6 m/s", NULL};
  fixture f;
  run_case(type, contact, extra, &f);
  const xd_pass *p = f.r.pass;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < p->n_nodes; ++i) {
    if (!in_window(&f.p, xd_beam_x(f.r.beam, i), 2.0)) continue;
    lo = fmin(lo, p->support_load_max[i]);
    hi = fmax(hi, p->support_load_max[i]);
  }
  print_message("%-14s %-5s envelope spread %.3g\n", type->name, contact,
                hi / lo - 1.0);
  if (!(lo > 0.0 && hi / lo - 1.0 <= 1e-3))
    fail_msg("%s/%s: support-load envelope from %g to %g N/m", type->name,
             contact, lo, hi);
  xd_free_run(&f.r);
}

/* 3. At 2 m/s without bed damping the pass is quasi-static (v / v_cr ~
 * 0.007): the largest deflection at the nodes of the window is Hetényi's
 * P beta / (2 k) to the FD error O((beta dx)^2) ~ 2e-3. */
static void hetenyi_quasi_static(const xd_solver_type *type,
                                 const char *contact) {
  const char *const extra[] = {"vehicle.unsprung_mass=0 kg",
                               "vehicle.speed=2 m/s",
                               "track.bed_viscosity=0 kN*s/mm^2", NULL};
  fixture f;
  run_case(type, contact, extra, &f);
  const xd_pass *p = f.r.pass;
  const double k = f.p.track.bed_stiffness, EI = f.p.track.bending_stiffness;
  const double w0 = xd_hetenyi_w(f.p.vehicle.wheel_load, k, EI, 0.0);
  double worst = 0.0;
  for (size_t i = 0; i < p->n_nodes; ++i) {
    if (!in_window(&f.p, xd_beam_x(f.r.beam, i), 2.0)) continue;
    worst = fmax(worst, fabs(p->deflection_max[i] - w0) / w0);
  }
  print_message("%-14s %-5s Hetenyi: worst %.3g\n", type->name, contact,
                worst);
  if (!(worst <= 5e-3))
    fail_msg("%s/%s: deflection differs from Hetenyi by %.3g", type->name,
             contact, worst);
  xd_free_run(&f.r);
}

/* 4. The paper case (dip and wear) at dx = 50 mm: everything finite. */
static void outputs_finite(const xd_solver_type *type, const char *contact) {
  const char *const extra[] = {"geometry.dip_depth=3 mm",
                               "geometry.nose_smoothing_length=50 mm", NULL};
  fixture f;
  run_case(type, contact, extra, &f);
  const xd_pass *p = f.r.pass;
  assert_true(p->n_t > 10);
  for (size_t i = 0; i < p->n_t; ++i)
    assert_true(isfinite(p->t[i] + p->x_contact[i] + p->contact_force[i] +
                         p->wheel_displacement[i] + p->rail_displacement[i] +
                         p->sprung_displacement[i] +
                         p->wheel_acceleration[i]));
  for (size_t i = 0; i < p->n_nodes; ++i)
    if (in_window(&f.p, xd_beam_x(f.r.beam, i), 0.0))
      assert_true(isfinite(p->support_load_max[i] + p->deflection_max[i] +
                           p->deflection_min[i]));
  for (size_t i = 0; i < p->n_events; ++i)
    assert_true(isfinite(p->event_t[i] + p->event_x[i]));
  assert_true(p->n_steps > 0 && p->wall_time >= 0.0);
  xd_free_run(&f.r);
}

/* 5. The 20 m beam graded from dx 50 mm in 8-12 m to 200 mm outside
 * (model-notes M1), the slow pass of 3 from 2.5 m: deflection_max in the fine
 * zone within 3's 5e-3 of w0, and at every node from 3 m on (the coarse
 * part, the ramp and the fine zone) within 2 (beta dx_max)^2. */
static void graded_quasi_static(const xd_solver_type *type,
                                const char *contact) {
  const char *const extra[] = {"vehicle.unsprung_mass=0 kg",
                               "vehicle.speed=2 m/s",
                               "track.bed_viscosity=0 kN*s/mm^2",
                               "vehicle.x_start=2.5 m",
                               "track.dx_max=200 mm",
                               "track.grading=1.2",
                               "track.fine_zone=8 m, 12 m", NULL};
  if (!(type->caps & XD_SOLVER_GRADED)) {
    xd_error err;
    xd_error_clear(&err);
    xd_case *c = NULL;
    assert_int_equal(xd_case_load_file(XD_PAPER_CASE, &c, &err), XD_OK);
    for (const char *const *s = straight; *s; ++s)
      assert_int_equal(xd_case_set(c, *s, &err), XD_OK);
    char buf[128];
    snprintf(buf, sizeof buf, "solver.method=%s", type->name);
    assert_int_equal(xd_case_set(c, buf, &err), XD_OK);
    snprintf(buf, sizeof buf, "solver.contact=%s", contact);
    assert_int_equal(xd_case_set(c, buf, &err), XD_OK);
    for (const char *const *s = extra; *s; ++s)
      assert_int_equal(xd_case_set(c, *s, &err), XD_OK);
    xd_params p;
    assert_int_equal(xd_case_resolve(c, &p, NULL, &err), XD_ERR_INPUT);
    assert_non_null(strstr(err.msg, "[track] dx_max"));
    xd_case_destroy(&c);
    print_message("%-14s %-5s graded mesh refused\n", type->name, contact);
    return;
  }
  fixture f;
  run_case(type, contact, extra, &f);
  const xd_pass *p = f.r.pass;
  assert_false(xd_beam_is_uniform(f.r.beam));
  const double k = f.p.track.bed_stiffness, EI = f.p.track.bending_stiffness;
  const double w0 = xd_hetenyi_w(f.p.vehicle.wheel_load, k, EI, 0.0);
  double worst = 0.0, fine = 0.0;
  for (size_t i = 0; i < p->n_nodes; ++i) {
    double x = xd_beam_x(f.r.beam, i);
    if (x < 3.0 || x > 13.0) continue;
    double e = fabs(p->deflection_max[i] - w0) / w0;
    worst = fmax(worst, e);
    if (x >= 8.5 && x <= 11.5) fine = fmax(fine, e);
  }
  /* the error scale (beta h)^2 of the FD and the B-spline's spread of the
   * load (variance h^2/3), at the coarsest cell */
  const double bh = pow(k / (4.0 * EI), 0.25) * f.p.track.dx_max;
  print_message("%-14s %-5s graded Hetenyi: fine zone %.3g, all %.3g "
                "(tolerance %.3g)\n", type->name, contact, fine, worst,
                2.0 * bh * bh);
  if (!(fine <= 5e-3 && worst <= 2.0 * bh * bh))
    fail_msg("%s/%s: graded mesh: deflection differs from Hetenyi by %.3g "
             "in the fine zone, %.3g over the run", type->name, contact, fine,
             worst);
  xd_free_run(&f.r);
}

/* 6. A 4 m cosine void 2 mm deep at 8-12 m (the straight fixture, model-notes
 * B1-B5), the slow pass of 3 (2 m/s, no bed damping, no wheel mass): the
 * rail's largest and smallest deflection at the void's centre are the
 * static rail's over the load positions (a node every dx of the run, the
 * exact law): the rail hangs open over the void with the load at the run's
 * ends (z = 0.49 mm, the void's bottom at z = g - w_s = 1.71 mm) and
 * closes it under the load (3.1 mm). The tolerance 3e-3 of the largest covers what a slow pass
 * adds to the static rail: the dynamics, (v/v_cr)^2 ~ 5e-5, the load
 * between nodes (B-spline, Hertz), the regularised law of width 1 um
 * (5e-4 of the gap), the wheel mass where a solver needs one (measured:
 * at most 1.1e-3, every solver). Every series and envelope is finite, and
 * on the intact bed (x <= 6 m) no node lifts: the envelopes stay within the
 * bilateral rail's self-weight line (deflection_min > -w_s). */
static void tensionless_void(const xd_solver_type *type, const char *contact) {
  const char *const extra[] = {"vehicle.unsprung_mass=0 kg",
                               "vehicle.speed=2 m/s",
                               "track.bed_viscosity=0 kN*s/mm^2",
                               "track.bed=tensionless",
                               "track.void_start=8 m",
                               "track.void_end=12 m",
                               "track.void_depth=2 mm", NULL};
  if (!(type->caps & XD_SOLVER_TENSIONLESS)) {
    print_message("%-14s %-5s no tensionless bed\n", type->name, contact);
    return;
  }
  fixture f;
  run_case(type, contact, extra, &f);
  const xd_pass *p = f.r.pass;
  const xd_beam *b = f.r.beam;
  assert_true(xd_beam_is_tensionless(b));
  assert_true(p->n_t > 10);
  for (size_t i = 0; i < p->n_t; ++i)
    assert_true(isfinite(p->contact_force[i] + p->rail_displacement[i] +
                         p->wheel_displacement[i]));
  const size_t n = xd_beam_num_nodes(b), c = xd_beam_nearest_node(b, 10.0);
  for (size_t i = 0; i < n; ++i)
    assert_true(isfinite(p->support_load_max[i] + p->deflection_max[i] +
                         p->deflection_min[i]));
  /* the static rail at the void's centre, the load at each node of the run */
  double *z = calloc(2 * n, sizeof *z), *ws = z + n;
  assert_non_null(z);
  xd_error err;
  xd_error_clear(&err);
  double zmin = INFINITY, zmax = -INFINITY, w = 1.0;
  for (size_t j = xd_beam_nearest_node(b, f.p.vehicle.x_start);
       xd_beam_x(b, j) <= f.p.vehicle.x_end + 1e-9; ++j) {
    assert_int_equal(xd_beam_static_bed(b, 1, &j, &w, f.p.vehicle.wheel_load,
                                        0.0, z, ws, &err),
                     XD_OK);
    zmin = fmin(zmin, z[c]), zmax = fmax(zmax, z[c]);
  }
  const double g = xd_beam_gap_c(b)[c];
  assert_true(zmin + ws[c] < g && zmax + ws[c] > g); /* open, then closed */
  const double emax = fabs(p->deflection_max[c] - zmax) / zmax,
               emin = fabs(p->deflection_min[c] - zmin) / zmax;
  int lifted = 0;
  for (size_t i = 1; i + 1 < n; ++i)
    if (xd_beam_x(b, i) <= 6.0) lifted += !(p->deflection_min[i] > -ws[i]);
  print_message("%-14s %-5s void: centre max %.4g mm (static %.4g), min %.4g "
                "mm (static %.4g), gap %.3g mm: %.2e, %.2e of the largest "
                "(tolerance 3e-3)\n",
                type->name, contact, 1e3 * p->deflection_max[c], 1e3 * zmax,
                1e3 * p->deflection_min[c], 1e3 * zmin, 1e3 * (g - ws[c]),
                emax, emin);
  if (!(emax <= 3e-3 && emin <= 3e-3 && lifted == 0))
    fail_msg("%s/%s: over the void the rail's deflection at the centre "
             "differs from the static rail's by %.3g (largest), %.3g "
             "(smallest) of the largest; %d nodes of the intact bed lifted",
             type->name, contact, emax, emin, lifted);
  free(z);
  xd_free_run(&f.r);
}

static void test_massless(void **s) { (void)s, for_every_solver(massless_constant_load); }
static void test_uniform(void **s) { (void)s, for_every_solver(uniform_envelopes); }
static void test_hetenyi(void **s) { (void)s, for_every_solver(hetenyi_quasi_static); }
static void test_finite(void **s) { (void)s, for_every_solver(outputs_finite); }
static void test_graded(void **s) { (void)s, for_every_solver(graded_quasi_static); }
static void test_tensionless(void **s) { (void)s, for_every_solver(tensionless_void); }

/* The registry itself: unique names, found by name, the case key's words in
 * the same order. */
static void test_registry(void **state) {
  (void)state;
  size_t n = xd_solver_count();
  assert_true(n >= 3);
  for (size_t i = 0; i < n; ++i) {
    const xd_solver_type *t = xd_solver_at(i);
    assert_non_null(t->run);
    assert_ptr_equal(xd_solver_find(t->name), t);
    assert_string_equal(xd_solver_words[i], t->name);
    assert_true(t->caps & (XD_SOLVER_RIGID | XD_SOLVER_HERTZ));
  }
  assert_null(xd_solver_words[n]);
  assert_null(xd_solver_at(n));
  assert_null(xd_solver_find("no-such-solver"));
}

/* The capability rules through the API, not only the case checks: the
 * paper's scheme with Hertz contact, a Hertz-only solver with rigid
 * contact, a solver that needs a wheel mass without one, an unknown index. */
static void test_capabilities_enforced(void **state) {
  (void)state;
  xd_params p = xd_paper_params(20.0, 0.05, 27.8);
  xd_error err;
  xd_beam *beam = NULL;
  xd_geometry *geom = NULL;
  xd_pass *pass = NULL;
  assert_int_equal(xd_beam_create_from_params(&p.track, &beam, &err), XD_OK);
  assert_int_equal(xd_geometry_create(&p.geometry, "t", &geom, &err), XD_OK);
  assert_int_equal(xd_pass_create(xd_beam_num_nodes(beam), &pass, &err),
                   XD_OK);
  for (size_t i = 0; i < xd_solver_count(); ++i) {
    const xd_solver_type *t = xd_solver_at(i);
    p.solver.method = (xd_method)i;
    for (int hertz = 0; hertz < 2; ++hertz) {
      p.solver.contact = hertz ? XD_CONTACT_HERTZ : XD_CONTACT_RIGID;
      unsigned need = hertz ? XD_SOLVER_HERTZ : XD_SOLVER_RIGID;
      if (t->caps & need) continue;
      xd_error_clear(&err);
      assert_int_equal(xd_pass_run(&p, beam, geom, pass, &err), XD_ERR_INPUT);
      assert_non_null(strstr(err.msg, t->name));
    }
    if (t->caps & XD_SOLVER_WHEEL_MASS) {
      p.solver.contact = XD_CONTACT_HERTZ;
      p.vehicle.unsprung_mass = 0.0;
      xd_error_clear(&err);
      assert_int_equal(xd_pass_run(&p, beam, geom, pass, &err), XD_ERR_INPUT);
      assert_non_null(strstr(err.msg, "unsprung_mass"));
      p.vehicle.unsprung_mass = XD_T1_MU;
    }
  }
  p.solver.method = (xd_method)xd_solver_count();
  xd_error_clear(&err);
  assert_int_equal(xd_pass_run(&p, beam, geom, pass, &err), XD_ERR_INPUT);
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&geom);
  xd_beam_destroy(&beam);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_registry),
      cmocka_unit_test(test_capabilities_enforced),
      cmocka_unit_test(test_massless),
      cmocka_unit_test(test_uniform),
      cmocka_unit_test(test_hetenyi),
      cmocka_unit_test(test_finite),
      cmocka_unit_test(test_graded),
      cmocka_unit_test(test_tensionless),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
