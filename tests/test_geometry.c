/* Tests of the geometry error against hand values (G1-G4). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/table_impl.h"
#include "xd_test_util.h"

/* Table 2 of the paper in SI, by hand. */
static xd_geometry_params table2(void) {
  xd_geometry_params g;
  memset(&g, 0, sizeof g);
  g.nose_position = 10.0;
  g.dip_depth = 3e-3;
  g.dip_length = 2.0;
  g.wear_length = 0.5;
  g.wear_offset = 0.1;
  g.wear_rate = 1e-9;
  return g;
}

/* G1: 3 mm at the nose, 0 at the ends and beyond, slope jump 12 mrad. */
static void test_design_dip(void **state) {
  (void)state;
  xd_geometry_params p = table2();
  xd_geometry *g = NULL;
  assert_int_equal(xd_geometry_create(&p, "test", &g, NULL), XD_OK);
  XD_ASSERT_REL(xd_geometry_eval(g, 10.0), 3e-3, 1e-12);
  XD_ASSERT_CLOSE(xd_geometry_eval(g, 9.0), 0.0, 1e-15);
  XD_ASSERT_CLOSE(xd_geometry_eval(g, 11.0), 0.0, 1e-15);
  XD_ASSERT_CLOSE(xd_geometry_eval(g, 5.0), 0.0, 0.0);
  /* a quarter of the way in: 4 zhat/lambda^2 (lambda/4)^2 = zhat/4 */
  XD_ASSERT_REL(xd_geometry_eval(g, 9.5), 0.75e-3, 1e-12);
  double zl, dl, zr, dr, d2;
  xd_geometry_eval_d(g, 10.0 - 1e-9, &zl, &dl, &d2);
  xd_geometry_eval_d(g, 10.0 + 1e-9, &zr, &dr, &d2);
  XD_ASSERT_REL(dl - dr, 12e-3, 1e-6);
  XD_ASSERT_REL(d2, 8.0 * 3e-3 / 4.0, 1e-12);
  xd_geometry_destroy(&g);
  assert_null(g);
}

/* G2/G3: raised cosine of height f_EW n centred at x_ED + dx_EW. */
static void test_wear(void **state) {
  (void)state;
  xd_geometry_params p = table2();
  p.dip_depth = 0.0;
  xd_geometry *g = NULL;
  assert_int_equal(xd_geometry_create(&p, "test", &g, NULL), XD_OK);
  xd_geometry_set_cycles(g, 2e6);
  XD_ASSERT_REL(xd_geometry_eval(g, 10.1), 2e-3, 1e-12);   /* centre */
  XD_ASSERT_CLOSE(xd_geometry_eval(g, 9.85), 0.0, 1e-15);  /* ends */
  XD_ASSERT_CLOSE(xd_geometry_eval(g, 10.35), 0.0, 1e-15);
  XD_ASSERT_REL(xd_geometry_eval(g, 10.225), 1e-3, 1e-12); /* half height */
  /* derivative against a central difference */
  double z, dz, d2, zp = xd_geometry_eval(g, 10.2 + 1e-6),
                    zm = xd_geometry_eval(g, 10.2 - 1e-6);
  xd_geometry_eval_d(g, 10.2, &z, &dz, &d2);
  XD_ASSERT_REL(dz, (zp - zm) / 2e-6, 1e-6);
  xd_geometry_set_cycles(g, 0.0);
  XD_ASSERT_CLOSE(xd_geometry_eval(g, 10.1), 0.0, 0.0);
  xd_geometry_destroy(&g);
}

/* G4: a natural cubic spline reproduces a straight line exactly and a
 * smooth profile to O(h^4); bad tables are refused with the key named. */
static void test_table(void **state) {
  (void)state;
  const char *path = XD_TEST_TMPDIR "/geometry_table.txt";
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "# a measured crossing\n# units: m mm\n");
  for (int i = 0; i <= 200; ++i) {
    double x = 8.0 + 0.02 * i;
    fprintf(f, "%.6f %.12f\n", x, 2.0 * sin(x)); /* mm */
  }
  fclose(f);
  xd_geometry_params p = table2();
  p.dip_depth = 0.0;
  snprintf(p.table, sizeof p.table, "%s", path);
  xd_geometry *g = NULL;
  assert_int_equal(xd_geometry_create(&p, "case.ini", &g, NULL), XD_OK);
  for (double x = 9.0; x < 11.0; x += 0.0137)
    XD_ASSERT_CLOSE(xd_geometry_eval(g, x), 2e-3 * sin(x), 1e-9);
  xd_geometry_destroy(&g);

  f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "0 0\n1 1\n0.5 2\n3 3\n4 4\n");
  fclose(f);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_geometry_create(&p, "case.ini", &g, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "table"));
  assert_non_null(strstr(err.msg, "monotonic"));
  assert_non_null(strstr(err.msg, "case.ini"));

  snprintf(p.table, sizeof p.table, "%s", XD_TEST_TMPDIR "/no-such-file.txt");
  xd_error_clear(&err);
  assert_int_equal(xd_geometry_create(&p, "case.ini", &g, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "[geometry] table"));
  assert_null(g);
}

/* The table text (as g.txt of case.ini) must be refused, building none;
 * err holds the message. */
static void refused_table(const char *text, xd_error *err) {
  xd_table *t = NULL;
  xd_error_clear(err);
  assert_int_equal(
      xd_table_parse(text, strlen(text), "g.txt", "case.ini", &t, err),
      XD_ERR_INPUT);
  assert_null(t);
}

/* A table is refused unless every value is a finite decimal number within
 * the limits; the same bytes given as text build the same geometry as the
 * file. */
static void test_table_values(void **state) {
  (void)state;
  static const struct {
    const char *line, *want;
  } bad[] = {{"12 nan", "z = nan"},        {"12 inf", "z = inf"},
             {"nan 0", "x = nan"},         {"12 1e300", "finite values"},
             {"12 0x1", "decimal numbers"}, {"0x12 0", "decimal numbers"},
             {"12 0 junk", "decimal numbers"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    char text[256];
    snprintf(text, sizeof text, "10 0\n11 0\n%s\n13 0\n14 0\n", bad[i].line);
    xd_error err;
    refused_table(text, &err);
    if (!strstr(err.msg, bad[i].want) || !strstr(err.msg, "line 3") ||
        !strstr(err.msg, "[geometry] table = 'g.txt'"))
      fail_msg("'%s': %s", bad[i].line, err.msg);
  }
  const char *path = XD_TEST_TMPDIR "/table-text.txt";
  const char *good = "# units: m mm\n9 0\n9.5 1.25\n10 2.5; \n10.5,1\n11 0\n";
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(good, f);
  fclose(f);
  xd_geometry_params p = table2();
  p.dip_depth = 0.0;
  snprintf(p.table, sizeof p.table, "%s", path);
  xd_geometry *g1 = NULL, *g2 = NULL;
  assert_int_equal(xd_geometry_create(&p, "case.ini", &g1, NULL), XD_OK);
  size_t len = 0;
  assert_string_equal(xd_geometry_table_text(g1, &len), good);
  assert_int_equal(len, strlen(good));
  remove(path); /* the text alone suffices */
  assert_int_equal(
      xd_geometry_create_text(&p, "case.ini", good, strlen(good), &g2, NULL),
      XD_OK);
  XD_ASSERT_REL(xd_geometry_eval(g2, 10.0), 2.5e-3, 1e-12);
  for (double x = 8.5; x < 11.5; x += 0.0317)
    assert_true(xd_geometry_eval(g1, x) == xd_geometry_eval(g2, x));
  xd_geometry_destroy(&g1);
  xd_geometry_destroy(&g2);
}

/* The units header through udunits2: x in inches (0.0254 m exactly, by
 * definition) and z in micrometres reproduce the table written in metres
 * to rounding; cm and km likewise; a time unit, a reciprocal length and a
 * word udunits does not know are refused with the file, key, line and the
 * column named. */
static void test_table_units(void **state) {
  (void)state;
  static const struct {
    const char *ux, *uz;
    double fx, fz;
  } ok[] = {{"m", "mm", 1.0, 1e-3}, {"in", "um", 0.0254, 1e-6},
            {"cm", "km", 1e-2, 1e3}, {"mm", "m", 1e-3, 1.0}};
  const double xm[5] = {9.0, 9.5, 10.0, 10.5, 11.0};
  const double zm[5] = {0.0, 1.25e-3, 2.5e-3, 1e-3, 0.0};
  xd_table *ref = NULL;
  assert_int_equal(xd_table_create(5, xm, zm, &ref, NULL), XD_OK);
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; ++i) {
    char text[512];
    int len = snprintf(text, sizeof text, "# units: %s %s\n", ok[i].ux,
                       ok[i].uz);
    for (int k = 0; k < 5; ++k)
      len += snprintf(text + len, sizeof text - (size_t)len, "%.17g %.17g\n",
                      xm[k] / ok[i].fx, zm[k] / ok[i].fz);
    xd_table *t = NULL;
    xd_error err;
    xd_error_clear(&err);
    if (xd_table_parse(text, strlen(text), "g.txt", "case.ini", &t, &err))
      fail_msg("units '%s %s': %s", ok[i].ux, ok[i].uz, err.msg);
    for (double x = 8.9; x < 11.2; x += 0.0173) {
      double z0, d0, c0, z1, d1, c1;
      xd_table_eval(ref, x, &z0, &d0, &c0);
      xd_table_eval(t, x, &z1, &d1, &c1);
      XD_ASSERT_CLOSE(z1, z0, 1e-15);
    }
    xd_table_destroy(&t);
  }
  xd_table_destroy(&ref);
  static const struct {
    const char *header, *col;
  } bad[] = {{"# units: s mm", "the x column unit 's'"},
             {"# units: m 1/m", "the z column unit '1/m'"},
             {"# units: furlongz mm", "the x column unit 'furlongz'"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    char text[256];
    snprintf(text, sizeof text, "# header\n%s\n10 0\n11 0\n12 0\n13 0\n",
             bad[i].header);
    xd_error err;
    refused_table(text, &err);
    if (!strstr(err.msg, "case.ini: [geometry] table = 'g.txt', line 2") ||
        !strstr(err.msg, bad[i].col) || !strstr(err.msg, "length units"))
      fail_msg("'%s': %s", bad[i].header, err.msg);
  }
}

/* Linear data is reproduced exactly by the spline. */
static void test_spline_linear(void **state) {
  (void)state;
  double x[6] = {0, 0.3, 0.5, 1.2, 1.3, 2.0}, z[6];
  for (int i = 0; i < 6; ++i) z[i] = 0.5 - 2.0 * x[i];
  xd_table *t = NULL;
  assert_int_equal(xd_table_create(6, x, z, &t, NULL), XD_OK);
  for (double s = 0.01; s < 2.0; s += 0.05) {
    double zz, d1, d2;
    xd_table_eval(t, s, &zz, &d1, &d2);
    XD_ASSERT_CLOSE(zz, 0.5 - 2.0 * s, 1e-13);
    XD_ASSERT_CLOSE(d1, -2.0, 1e-12);
    XD_ASSERT_CLOSE(d2, 0.0, 1e-11);
  }
  xd_table_destroy(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_design_dip),
      cmocka_unit_test(test_wear),
      cmocka_unit_test(test_table),
      cmocka_unit_test(test_table_values),
      cmocka_unit_test(test_table_units),
      cmocka_unit_test(test_spline_linear),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
