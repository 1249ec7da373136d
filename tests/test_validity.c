/* The range of validity (src/pass/validity.c; docs/cases.md, "Range of
 * validity"): hand-made passes and settlement fields just inside and just
 * outside each documented threshold, the worst value kept, the text and the
 * hard stop. The thresholds are the documented numbers, written here, not
 * the header's macros. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "crossdyn/crossdyn.h"
#include "xd_test_util.h"

typedef struct {
  xd_params par;
  xd_beam *beam;
  xd_pass *pass;
  size_t n;
} fixture;

/* A 10 m beam at dx = 0.1 m: 1/(4 beta) = 0.39 m, the dip 0.2 m per ten
 * cells; a quiet pass: F_C = F_0, |z| = 1 mm everywhere. */
static void setup(fixture *f, double dx) {
  xd_error err;
  f->par = xd_paper_params(10.0, dx, 27.8);
  f->beam = NULL;
  assert_int_equal(xd_beam_create_from_params(&f->par.track, &f->beam, &err),
                   XD_OK);
  f->n = xd_beam_num_nodes(f->beam);
  assert_int_equal(xd_pass_create(f->n, &f->pass, &err), XD_OK);
  for (size_t i = 0; i < f->n; ++i)
    f->pass->deflection_max[i] = 1e-3, f->pass->deflection_min[i] = -1e-3;
  for (int k = 0; k < 5; ++k)
    assert_int_equal(xd_pass_append(f->pass, 0.01 * k, 5.0 + 0.1 * k, XD_T1_F0,
                                    0, 0, 0, 0, &err),
                     XD_OK);
}

static void teardown(fixture *f) {
  xd_pass_destroy(&f->pass);
  xd_beam_destroy(&f->beam);
}

static xd_validity check(const fixture *f) {
  xd_validity v;
  xd_validity_init(&v);
  xd_validity_check_pass(&v, &f->par, f->beam, f->pass, 0.0);
  return v;
}

static void test_quiet_pass_within(void **state) {
  (void)state;
  fixture f;
  setup(&f, 0.1);
  xd_validity v = check(&f);
  assert_int_equal(xd_validity_count(&v), 0);
  char text[256] = "x";
  xd_validity_text(&v, text, sizeof text);
  assert_string_equal(text, "");
  teardown(&f);
}

/* dx against min(1/(4 beta), lambda/10): without a dip 1/(4 beta) decides
 * (0.39 m for Table 1: dx = 0.5 m is out, 0.25 m in); with a 2 m dip,
 * 0.2 m is the limit (0.25 m out). */
static void test_mesh(void **state) {
  (void)state;
  const double quarter = 0.25 / xd_hetenyi_beta(XD_T1_K, XD_T1_EI);
  assert_true(quarter > 0.25 && quarter < 0.5);
  fixture f;
  setup(&f, 0.5);
  xd_validity v = check(&f);
  assert_true(v.item[XD_VALIDITY_MESH].exceeded);
  XD_ASSERT_REL(v.item[XD_VALIDITY_MESH].limit, quarter, 1e-12);
  teardown(&f);
  setup(&f, 0.25);
  v = check(&f);
  assert_false(v.item[XD_VALIDITY_MESH].exceeded);
  f.par.geometry.dip_depth = 3e-3;
  v = check(&f);
  assert_true(v.item[XD_VALIDITY_MESH].exceeded);
  XD_ASSERT_REL(v.item[XD_VALIDITY_MESH].limit, 0.2, 1e-12);
  teardown(&f);
}

/* |z| > 25 mm, either sign, at its node */
static void test_deflection(void **state) {
  (void)state;
  fixture f;
  setup(&f, 0.1);
  f.pass->deflection_max[30] = 0.0249;
  assert_false(check(&f).item[XD_VALIDITY_DEFLECTION].exceeded);
  f.pass->deflection_min[40] = -0.0251;
  xd_validity v = check(&f);
  assert_true(v.item[XD_VALIDITY_DEFLECTION].exceeded);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_DEFLECTION].value, 0.0251, 1e-15);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_DEFLECTION].x, 4.0, 1e-12);
  teardown(&f);
}

/* peak F_C > 10 F_0; F_C < 0 only under rigid contact */
static void test_force_and_tension(void **state) {
  (void)state;
  fixture f;
  setup(&f, 0.1);
  f.pass->contact_force[2] = 9.99 * XD_T1_F0;
  assert_false(check(&f).item[XD_VALIDITY_FORCE].exceeded);
  f.pass->contact_force[2] = 10.01 * XD_T1_F0;
  f.pass->contact_force[3] = -500.0;
  xd_validity v = check(&f);
  assert_true(v.item[XD_VALIDITY_FORCE].exceeded);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_FORCE].t, 0.02, 1e-15);
  assert_true(v.item[XD_VALIDITY_TENSILE].exceeded);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_TENSILE].value, 500.0, 1e-9);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_TENSILE].x, 5.3, 1e-12);
  char text[2048];
  xd_validity_text(&v, text, sizeof text);
  assert_non_null(strstr(text, "contact_force: "));
  assert_non_null(strstr(text, "tensile_contact: "));
  assert_non_null(strstr(text, "solver.contact = hertz"));
  f.par.solver.contact = XD_CONTACT_HERTZ;
  assert_false(check(&f).item[XD_VALIDITY_TENSILE].exceeded);
  teardown(&f);
}

/* settlement: a warning beyond 50 mm, XD_ERR_SOLVER beyond 0.3 m naming the
 * cycle; merging keeps the worse value */
static void test_settlement(void **state) {
  (void)state;
  double s[4] = {0.0, 0.01, 0.049, 0.0}, x[4] = {0, 1, 2, 3};
  xd_validity v, w;
  xd_validity_init(&v);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_validity_check_settlement(&v, s, x, 4, 10, &err), XD_OK);
  assert_int_equal(xd_validity_count(&v), 0);
  s[1] = 0.06;
  assert_int_equal(xd_validity_check_settlement(&v, s, x, 4, 20, &err), XD_OK);
  assert_true(v.item[XD_VALIDITY_SETTLEMENT].exceeded);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_SETTLEMENT].x, 1.0, 0.0);
  xd_validity_init(&w);
  s[2] = 0.31;
  assert_int_equal(xd_validity_check_settlement(&w, s, x, 4, 123, &err),
                   XD_ERR_SOLVER);
  assert_non_null(strstr(err.msg, "cycle 123"));
  assert_non_null(strstr(err.msg, "ballast layer"));
  xd_validity_merge(&v, &w);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_SETTLEMENT].value, 0.31, 0.0);
  XD_ASSERT_CLOSE(v.item[XD_VALIDITY_SETTLEMENT].cycle, 123.0, 0.0);
  xd_validity_merge(&w, &v); /* the same worst value: unchanged */
  XD_ASSERT_CLOSE(w.item[XD_VALIDITY_SETTLEMENT].value, 0.31, 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_quiet_pass_within),
      cmocka_unit_test(test_mesh),
      cmocka_unit_test(test_deflection),
      cmocka_unit_test(test_force_and_tension),
      cmocka_unit_test(test_settlement),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
