/* Sweeps (src/sweep/): the sweep file's axes against their definitions
 * (ranges written out, Latin hypercube strata), bad input naming the case
 * and the key, and the engine with a runner of the test's own: a failing
 * case recorded while the others go on, the restart that skips what is
 * done, the refusal of a directory of another sweep, the order of the work. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crossdyn/sweep.h"
#include "xd_test_util.h"

#define BASE XD_SOURCE_DIR "/cases/validation-longterm-short.ini"

static char *write_sweep(const char *name, const char *body) {
  static char path[1024];
  snprintf(path, sizeof path, "%s/%s", XD_TEST_TMPDIR, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "[sweep]\nbase = %s\n%s", BASE, body);
  fclose(f);
  return path;
}

static xd_sweep *load(const char *name, const char *body) {
  xd_error err;
  xd_error_clear(&err);
  xd_sweep *sw = NULL;
  int rc = xd_sweep_load_file(write_sweep(name, body), NULL, &sw, &err);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  return sw;
}

static void expect_error(const char *name, const char *body,
                         const char *const *words) {
  xd_error err;
  xd_error_clear(&err);
  xd_sweep *sw = NULL;
  assert_int_equal(xd_sweep_load_file(write_sweep(name, body), NULL, &sw,
                                      &err),
                   XD_ERR_INPUT);
  assert_null(sw);
  for (size_t k = 0; words[k]; ++k)
    if (!strstr(err.msg, words[k]))
      fail_msg("'%s' not in: %s", words[k], err.msg);
}

/* Product: the first axis varies slowest; linear and log ranges as
 * written out by hand; values in SI. */
static void test_product_ranges(void **state) {
  (void)state;
  xd_sweep *sw = load("product.ini",
                      "[axes]\nvehicle.speed = linear(80 km/h, 160 km/h, 5)\n"
                      "settlement.axle_load = log(10 t, 1000 t, 3)\n");
  assert_int_equal(xd_sweep_num_cases(sw), 15);
  assert_int_equal(xd_sweep_num_keys(sw), 2);
  assert_string_equal(xd_sweep_override(sw, 4, 0), "vehicle.speed=100 km/h");
  assert_string_equal(xd_sweep_override(sw, 4, 1), "settlement.axle_load=100 t");
  assert_string_equal(xd_sweep_override(sw, 14, 0), "vehicle.speed=160 km/h");
  const double kmh[] = {80, 100, 120, 140, 160}, t[] = {10, 100, 1000};
  for (size_t i = 0; i < 15; ++i) {
    XD_ASSERT_REL(xd_sweep_value(sw, i, 0), kmh[i / 3] / 3.6, 1e-14);
    XD_ASSERT_REL(xd_sweep_value(sw, i, 1), t[i % 3] * 1000.0, 1e-13);
  }
  assert_string_equal(xd_sweep_key_units(sw, 0), "m/s");
  xd_sweep_destroy(&sw);
  assert_null(sw);
}

/* Zip pairs the axes; 'with' ties one axis to an earlier one. */
static void test_zip_and_with(void **state) {
  (void)state;
  xd_sweep *sw = load("zip.ini", "combine = zip\n[axes]\n"
                                 "vehicle.speed = 80 km/h, 100 km/h, 120 km/h\n"
                                 "track.dx = 50 mm, 40 mm, 30 mm\n");
  assert_int_equal(xd_sweep_num_cases(sw), 3);
  XD_ASSERT_REL(xd_sweep_value(sw, 2, 0), 120 / 3.6, 1e-14);
  XD_ASSERT_REL(xd_sweep_value(sw, 2, 1), 0.03, 1e-14);
  xd_sweep_destroy(&sw);
  sw = load("with.ini",
            "[axes]\nvehicle.speed = 80 km/h, 120 km/h\n"
            "vehicle.wheel_load = 75 kN, 100 kN, 125 kN\n"
            "settlement.axle_load = with vehicle.wheel_load: 15 t, 20 t, 25 t\n");
  assert_int_equal(xd_sweep_num_cases(sw), 6);
  for (size_t i = 0; i < 6; ++i) /* 2 F_0 / g = axle load: tied */
    XD_ASSERT_REL(xd_sweep_value(sw, i, 1) / xd_sweep_value(sw, i, 2),
                  5.0, 1e-14);
  xd_sweep_destroy(&sw);
}

/* Latin hypercube: every axis hits each of the n strata exactly once, within
 * the bounds; the same seed gives the same cases, another seed others. */
static void test_lhs(void **state) {
  (void)state;
  const char *body = "samples = 8\nseed = %d\n[axes]\n"
                     "vehicle.speed = lhs(80 km/h, 160 km/h)\n"
                     "settlement.ballast_stiffness = "
                     "lhs-log(0.024 kN/mm^2, 0.096 kN/mm^2)\n";
  char text[512];
  snprintf(text, sizeof text, body, 1);
  xd_sweep *a = load("lhs1.ini", text), *b = load("lhs1b.ini", text);
  snprintf(text, sizeof text, body, 2);
  xd_sweep *c = load("lhs2.ini", text);
  assert_int_equal(xd_sweep_num_cases(a), 8);
  int hit[2][8] = {{0}}, differs = 0;
  for (size_t i = 0; i < 8; ++i) {
    double u0 = (xd_sweep_value(a, i, 0) * 3.6 - 80.0) / 80.0;
    double u1 = log(xd_sweep_value(a, i, 1) / 2.4e7) / log(4.0);
    assert_true(u0 >= 0.0 && u0 < 1.0 && u1 >= 0.0 && u1 < 1.0);
    hit[0][(int)(8.0 * u0)]++;
    hit[1][(int)(8.0 * u1)]++;
    assert_string_equal(xd_sweep_override(a, i, 0), xd_sweep_override(b, i, 0));
    differs |= strcmp(xd_sweep_override(a, i, 0), xd_sweep_override(c, i, 0));
  }
  for (int s = 0; s < 8; ++s) {
    assert_int_equal(hit[0][s], 1);
    assert_int_equal(hit[1][s], 1);
  }
  assert_true(differs);
  xd_sweep_destroy(&a);
  xd_sweep_destroy(&b);
  xd_sweep_destroy(&c);
}

static void test_bad_input(void **state) {
  (void)state;
  expect_error("bad1.ini", "[axes]\nvehicle.speed = 100 km/h, -5 km/h\n",
               (const char *const[]){"bad1.ini", "case 1", "[vehicle]",
                                     "speed", NULL});
  expect_error("bad2.ini", "combine = zip\n[axes]\nvehicle.speed = 80 km/h, "
                           "90 km/h\ntrack.dx = 50 mm\n",
               (const char *const[]){"bad2.ini", "zip", "track.dx", NULL});
  expect_error("bad3.ini", "[axes]\nvehicle.speed = linear(80 km/h, 44 m/s, 3)\n",
               (const char *const[]){"bad3.ini:4", "[axes]", "vehicle.speed",
                                     "unit", NULL});
  expect_error("bad4.ini", "[set]\nvehicle.sped = 100 km/h\n",
               (const char *const[]){"bad4.ini:4", "[set]", "sped", NULL});
  expect_error("bad5.ini", "[axes]\nvehicle.speed = lhs(80 km/h, 90 km/h)\n",
               (const char *const[]){"bad5.ini", "[sweep]", "samples", NULL});
  expect_error("bad6.ini", "[set]\nvehicle.speed = 80 km/h\n[axes]\n"
                           "vehicle.speed = 90 km/h\n",
               (const char *const[]){"bad6.ini:6", "twice", NULL});
}

/* ---- the engine with the test's runner ---- */

typedef struct {
  int calls;
  long fail; /* the case whose speed is this (km/h) fails */
} runner_state;

static int test_runner(void *ctx, const xd_case *c, xd_params *p,
                       const char *path, const char *cmdline, xd_error *err) {
  runner_state *s = ctx;
  s->calls++;
  if (fabs(p->vehicle.speed * 3.6 - (double)s->fail) < 1e-9)
    return xd_error_set(err, XD_ERR_SOLVER, "boom at %.0f km/h",
                        p->vehicle.speed * 3.6);
  xd_beam *beam = NULL;
  xd_output *out = NULL;
  char *text = NULL;
  XD_TRY(xd_case_resolved_text(c, p, &text, err));
  int rc = xd_beam_create_from_params(&p->track, &beam, err);
  if (rc == XD_OK) rc = xd_output_create(path, text, p, beam, cmdline, &out, err);
  /* a single pass's file holds its /pass (the sweep adopts no file without) */
  if (rc == XD_OK)
    rc = xd_output_write_scalar(out, "/pass", "speed", p->vehicle.speed, "m/s",
                                err);
  if (rc == XD_OK) rc = xd_output_close(&out, err);
  free(text);
  xd_beam_destroy(&beam);
  return rc;
}

static xd_sweep *speeds(const char *const *sp, size_t n) {
  xd_error err;
  xd_error_clear(&err);
  const char *fixed[] = {"longterm.cycles=0"};
  xd_sweep *sw = NULL;
  assert_int_equal(xd_sweep_create(BASE, fixed, 1, &sw, &err), XD_OK);
  for (size_t i = 0; i < n; ++i)
    if (xd_sweep_add_case(sw, &sp[i], 1, NULL, &err) != XD_OK)
      fail_msg("%s", err.msg);
  return sw;
}

static void test_engine(void **state) {
  (void)state;
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/sweep_engine", XD_TEST_TMPDIR);
  char cmd[1100];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  const char *sp[] = {"vehicle.speed=80 km/h", "vehicle.speed=90 km/h",
                      "vehicle.speed=100 km/h"};
  xd_sweep *sw = speeds(sp, 3);
  runner_state rs = {0, 90};
  xd_sweep_options o = {dir, test_runner, &rs, "test", NULL, NULL};
  xd_error err;
  xd_error_clear(&err);
  xd_sweep_result *res = xd_sweep_results_create(3, &err);
  assert_int_equal(xd_sweep_run(sw, &o, res, &err), XD_OK);
  assert_int_equal(rs.calls, 3);
  assert_int_equal(res[0].status, XD_SWEEP_DONE);
  assert_int_equal(res[1].status, XD_SWEEP_FAILED);
  assert_int_equal(res[1].code, XD_ERR_SOLVER);
  assert_string_equal(res[1].message, "boom at 90 km/h");
  assert_int_equal(res[2].status, XD_SWEEP_DONE);
  xd_sweep_results_free(&res, 3);
  /* again: only the failed case runs; a runner that now succeeds */
  rs.fail = -1;
  res = xd_sweep_results_create(3, &err);
  assert_int_equal(xd_sweep_run(sw, &o, res, &err), XD_OK);
  assert_int_equal(rs.calls, 4);
  for (size_t i = 0; i < 3; ++i) assert_int_equal(res[i].status, XD_SWEEP_DONE);
  xd_sweep_results_free(&res, 3);
  char path[1200];
  snprintf(path, sizeof path, "%s/index.csv", dir);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  int lines = 0;
  for (int ch; (ch = fgetc(f)) != EOF;) lines += ch == '\n';
  fclose(f);
  assert_int_equal(lines, 4);
  /* a status file whose number does not parse, and one that is not a
   * status file at all: those cases run again (docs/sweeps.md), the
   * others are adopted */
  char st[1200];
  snprintf(st, sizeof st, "%s/case-0000.status", dir);
  f = fopen(st, "r");
  assert_non_null(f);
  char text[4096];
  size_t len = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[len] = '\0';
  char *num = strstr(text, "nose_settlement ");
  assert_non_null(num);
  num += strlen("nose_settlement ");
  char *eol = strchr(num, '\n');
  assert_non_null(eol);
  f = fopen(st, "w"); /* the line's number replaced by "1.2.3" */
  assert_non_null(f);
  fprintf(f, "%.*s1.2.3%s", (int)(num - text), text, eol);
  fclose(f);
  snprintf(st, sizeof st, "%s/case-0002.status", dir);
  f = fopen(st, "w");
  assert_non_null(f);
  fputs("garbage\n", f);
  fclose(f);
  res = xd_sweep_results_create(3, &err);
  assert_int_equal(xd_sweep_run(sw, &o, res, &err), XD_OK);
  assert_int_equal(rs.calls, 6);
  for (size_t i = 0; i < 3; ++i) assert_int_equal(res[i].status, XD_SWEEP_DONE);
  xd_sweep_results_free(&res, 3);
  xd_sweep_destroy(&sw);
  /* a sweep whose case 2 differs is refused, naming it */
  const char *sp2[] = {"vehicle.speed=80 km/h", "vehicle.speed=90 km/h",
                       "vehicle.speed=110 km/h"};
  sw = speeds(sp2, 3);
  res = xd_sweep_results_create(3, &err);
  assert_int_equal(xd_sweep_check_dir(sw, dir, res, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "1 case (2)"));
  assert_non_null(strstr(err.msg, "[vehicle] speed"));
  xd_sweep_results_free(&res, 3);
  xd_sweep_destroy(&sw);
}

/* The work queue's order: largest expected cost first (a finer grid
 * costs more), ties in index order. */
static void test_order(void **state) {
  (void)state;
  const char *dx[] = {"track.dx=50 mm", "track.dx=25 mm", "track.dx=50 mm"};
  xd_sweep *sw = speeds(dx, 3);
  xd_error err;
  xd_error_clear(&err);
  xd_sweep_result *res = xd_sweep_results_create(3, &err);
  size_t *order = NULL, n = 0;
  assert_true(xd_sweep_cost(sw, 1) > xd_sweep_cost(sw, 0));
  assert_int_equal(xd_sweep_order(sw, res, &order, &n, &err), XD_OK);
  assert_int_equal(n, 3);
  assert_int_equal(order[0], 1);
  assert_int_equal(order[1], 0);
  assert_int_equal(order[2], 2);
  free(order);
  xd_sweep_results_free(&res, 3);
  xd_sweep_destroy(&sw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_product_ranges), cmocka_unit_test(test_zip_and_with),
      cmocka_unit_test(test_lhs),            cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_engine),         cmocka_unit_test(test_order),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
