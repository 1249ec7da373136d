/* Tests of io/units: case-file quantities converted to SI, against values
 * worked out by hand; dimension mismatches and malformed input refused. */
#include <string.h>

#include "io/units_impl.h"
#include "xd_test_util.h"

static int setup(void **state) {
  xd_units *u = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_units_create(&u, &err) != XD_OK) return -1;
  *state = u;
  return 0;
}

static int teardown(void **state) {
  xd_units *u = *state;
  xd_units_destroy(&u);
  return 0;
}

static double si(void **state, const char *text, const char *unit) {
  double v = 0.0;
  char why[512] = "";
  int rc = xd_units_parse_quantity(*state, text, unit, &v, why, sizeof why);
  if (rc != XD_OK) fail_msg("'%s' -> %s failed: %s", text, unit, why);
  return v;
}

/* Table 1 in the paper's units; SI values by hand:
 * 1 kN mm^2 = 1e3 N * 1e-6 m^2 = 1e-3 N m^2, so 2.44e10 kN mm^2 = 2.44e7 N m^2;
 * 1 kN/mm^2 = 1e3 / 1e-6 = 1e9 N/m^2; 1 kg/mm = 1e3 kg/m;
 * 100 km/h = 1e5 m / 3600 s = 27.777... m/s. */
static void test_table1_conversions(void **state) {
  XD_ASSERT_REL(si(state, "2.44e10 kN*mm^2", "N*m^2"), 2.44e7, 1e-12);
  XD_ASSERT_REL(si(state, "100 km/h", "m/s"), 250.0 / 9.0, 1e-12);
  XD_ASSERT_REL(si(state, "0.016 kN/mm^2", "N/m^2"), 1.6e7, 1e-12);
  XD_ASSERT_REL(si(state, "1.67e-4 kN*s/mm^2", "N*s/m^2"), 1.67e5, 1e-12);
  XD_ASSERT_REL(si(state, "480e-3 kg/mm", "kg/m"), 480.0, 1e-12);
  XD_ASSERT_REL(si(state, "1.5 Hz", "Hz"), 1.5, 1e-12);
  XD_ASSERT_REL(si(state, "1e-6 mm", "m"), 1e-9, 1e-12);
  XD_ASSERT_REL(si(state, "100 kN", "N"), 1e5, 1e-12);
  XD_ASSERT_REL(si(state, "10 mm", "m"), 0.01, 1e-12);
}

static void test_other_spellings(void **state) {
  XD_ASSERT_REL(si(state, "2.44e7 N m^2", "N*m^2"), 2.44e7, 1e-12);
  XD_ASSERT_REL(si(state, "  30m  ", "m"), 30.0, 1e-12);
  XD_ASSERT_REL(si(state, "0.5 ms", "s"), 5e-4, 1e-12);
  XD_ASSERT_REL(si(state, "90 1/min", "Hz"), 1.5, 1e-12);
  XD_ASSERT_REL(si(state, "9.81 m/s^2", "m/s^2"), 9.81, 1e-12);
  XD_ASSERT_REL(si(state, "16 MPa", "N/m^2"), 1.6e7, 1e-12);
  XD_ASSERT_REL(si(state, "2000", ""), 2000.0, 1e-12);
  XD_ASSERT_REL(si(state, "50 %", ""), 0.5, 1e-12);
}

/* parse and expect a failure whose reason contains want */
static void refused(void **state, const char *text, const char *unit,
                    const char *want) {
  double v = -1.0;
  char why[512] = "";
  int rc = xd_units_parse_quantity(*state, text, unit, &v, why, sizeof why);
  if (rc != XD_ERR_INPUT)
    fail_msg("'%s' -> %s: expected XD_ERR_INPUT, got %d (v = %g)", text, unit,
             rc, v);
  if (!strstr(why, want))
    fail_msg("'%s' -> %s: reason '%s' lacks '%s'", text, unit, why, want);
}

static void test_dimension_mismatch(void **state) {
  refused(state, "16 kN/mm", "N/m^2",
          "has dimension of N/m, expected N/m^2 (force per length per length)");
  refused(state, "100 kg", "N", "has dimension of kg, expected N");
  refused(state, "27 m", "m/s", "expected m/s");
  refused(state, "1 m", "", "expected a dimensionless number");
  /* udunits calls reciprocal units convertible; a dimension check must not */
  refused(state, "2e-6 mm", "1/m", "has dimension of m, expected 1/m");
  refused(state, "100 1/m", "m", "expected m");
}

static void test_malformed(void **state) {
  refused(state, "100", "N", "has no unit");
  refused(state, "fast", "m/s", "is not a number");
  refused(state, "inf m", "m", "is not a number");
  refused(state, "120 kmh", "m/s", "cannot parse the unit 'kmh'");
  refused(state, "3 m/", "m/s", "cannot parse the unit");
  /* udunits reads "cycle" as 2 pi rad, dimensionless: would scale silently */
  refused(state, "1e-6 mm/cycle", "m", "cycle");
  /* udunits has integer exponents only: it would read m^1.5 as 5 m */
  refused(state, "1 N/m^1.5", "N/m", "cannot parse the unit");
}

static void test_convert_direct(void **state) {
  double v = 0.0;
  char why[256];
  assert_int_equal(xd_units_convert(*state, 1.0, "kN/mm", "N/m", &v, why,
                                    sizeof why),
                   XD_OK);
  XD_ASSERT_REL(v, 1e6, 1e-12);
  assert_int_equal(xd_units_convert(*state, 1.0, "s", "m", &v, why,
                                    sizeof why),
                   XD_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table1_conversions),
      cmocka_unit_test(test_other_spellings),
      cmocka_unit_test(test_dimension_mismatch),
      cmocka_unit_test(test_malformed),
      cmocka_unit_test(test_convert_direct),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
