/* Tests of `crossdyn converge`: the pure arithmetic of src/cli/
 * converge_math.c (compiled into this test: the CLI is not part of the
 * library) against closed forms, and the command on a tiny case through
 * the executable (exit status, CSV rows, bad lists). */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "xd_test_util.h"

#include "cli/converge_math.c"

#define TMP XD_TEST_TMPDIR
#define CASE TMP "/converge-tiny.ini"
#define PREFIX TMP "/converge-tiny"
#define ERR_TXT TMP "/converge-stderr.txt"
#define OUT_TXT TMP "/converge-stdout.txt"

/* q(h) = q0 + C h^p: three runs give p back (constant and varying ratio). */
static void test_order3_synthetic(void **state) {
  (void)state;
  const double q0 = 349.3, C = -71.0;
  for (int p = 1; p <= 3; ++p) {
    double h[3] = {0.04, 0.02, 0.01}, q[3];
    for (int i = 0; i < 3; ++i) q[i] = q0 + C * pow(h[i], p);
    XD_ASSERT_CLOSE(xd_cv_order3(q[0], q[1], q[2], h[0], h[1], h[2]),
                    (double)p, 1e-10);
    /* ratios 3 and 1.5: the bisection branch */
    double g[3] = {0.09, 0.03, 0.02};
    for (int i = 0; i < 3; ++i) q[i] = q0 + C * pow(g[i], p);
    XD_ASSERT_CLOSE(xd_cv_order3(q[0], q[1], q[2], g[0], g[1], g[2]),
                    (double)p, 1e-10);
  }
  /* a converged quantity (equal values) has no order */
  assert_true(isnan(xd_cv_order3(1.0, 1.0, 1.0, 0.04, 0.02, 0.01)));
  assert_true(isnan(xd_cv_order3(1.0, 2.0, 3.0, 0.01, 0.02, 0.04)));
}

/* e(h) = C h^2 between two runs: 2; zero errors: NaN. */
static void test_order2(void **state) {
  (void)state;
  XD_ASSERT_CLOSE(xd_cv_order2(3.0 * 0.04 * 0.04, 3.0 * 0.01 * 0.01, 0.04,
                               0.01),
                  2.0, 1e-12);
  XD_ASSERT_CLOSE(xd_cv_order2(1e-3, 1e-4, 1e-5, 1e-6), 1.0, 1e-12);
  assert_true(isnan(xd_cv_order2(0.0, 1.0, 0.04, 0.02)));
  assert_true(isnan(xd_cv_order2(1.0, 1.0, 0.02, 0.02)));
}

/* a = sin on 5 nodes of dx = 0.5, b = sin + c x on 9 nodes of 0.25
 * (every other node of b is a node of a): diff = -c x at a's nodes. */
static void test_grid_diff_norms(void **state) {
  (void)state;
  double a[5], b[9];
  const double c = 0.1;
  for (int p = 0; p < 5; ++p) a[p] = sin(0.5 * p);
  for (int p = 0; p < 9; ++p) b[p] = sin(0.25 * p) + c * 0.25 * p;
  /* window [0.5, 1.5]: nodes x = 0.5, 1.0, 1.5 */
  xd_cv_norms n;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(
      xd_cv_grid_diff(a, 5, 0.5, b, 9, 0.25, 0.5, 1.5, &n, &err), XD_OK);
  assert_int_equal(n.n_used, 3);
  XD_ASSERT_REL(n.l2, sqrt(0.5 * c * c * (0.25 + 1.0 + 2.25)), 1e-14);
  XD_ASSERT_REL(n.linf, c * 1.5, 1e-14);
  XD_ASSERT_REL(n.ref, sin(1.5) + c * 1.5, 1e-14);
  /* a non-finite entry is skipped */
  a[2] = -INFINITY;
  assert_int_equal(
      xd_cv_grid_diff(a, 5, 0.5, b, 9, 0.25, 0.0, 2.0, &n, &err), XD_OK);
  assert_int_equal(n.skipped, 1);
  assert_int_equal(n.n_used, 4);
  /* 0.5 against 0.2: not nested */
  double b6[11] = {0};
  assert_int_equal(
      xd_cv_grid_diff(a, 5, 0.5, b6, 11, 0.2, 0.0, 2.0, &n, &err),
      XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "not an integer multiple"));
}

static int check_list(const char *text, xd_cv_list *l, xd_error *err) {
  int rc = xd_cv_split(text, l, err);
  if (rc != XD_OK) return rc;
  for (size_t i = 0; i < l->n; ++i)
    if (!xd_cv_is_bare_number(l->item[i], &l->value[i])) l->value[i] = NAN;
  return xd_cv_check(l, 3, "--dx", err);
}

static void test_list_parsing(void **state) {
  (void)state;
  xd_cv_list l;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_cv_split(" 40 mm, 20 mm ,10 mm", &l, &err), XD_OK);
  assert_int_equal(l.n, 3);
  assert_string_equal(l.item[1], "20 mm");
  assert_false(xd_cv_is_bare_number(l.item[0], NULL));
  assert_int_equal(check_list("0.04,0.02,0.01,0.005", &l, &err), XD_OK);
  XD_ASSERT_REL(l.value[3], 0.005, 0);
  /* increasing is accepted and reordered coarse to fine */
  assert_int_equal(check_list("0.01, 0.02, 0.04", &l, &err), XD_OK);
  XD_ASSERT_REL(l.value[0], 0.04, 0);
  assert_string_equal(l.item[2], "0.01");
  static const struct {
    const char *list, *want;
  } bad[] = {
      {"0.04,0.01,0.02", "must be sorted"},
      {"0.04,0.02,0.02", "must be sorted"},
      {"0.04,-0.02,-0.04", "must be positive"},
      {"0.04,0.02", "at least 3 needed"},
      {"0.04,,0.01", "empty value"},
      {"", "empty value"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    xd_error_clear(&err);
    assert_int_equal(check_list(bad[i].list, &l, &err), XD_ERR_INPUT);
    if (!strstr(err.msg, bad[i].want))
      fail_msg("list '%s': message '%s' lacks '%s'", bad[i].list, err.msg,
               bad[i].want);
  }
}

/* Run the executable in TMP with args (NULL-terminated); exit status. */
static int run_cli(const char *const *args) {
  const char *argv[40];
  size_t n = 0;
  argv[n++] = XD_CLI_PATH;
  for (; args[n - 1] && n < 39; ++n) argv[n] = args[n - 1];
  argv[n] = NULL;
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    int fo = open(OUT_TXT, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int fe = open(ERR_TXT, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo < 0 || fe < 0 || chdir(TMP) != 0) _exit(127);
    dup2(fo, 1);
    dup2(fe, 2);
    execv(XD_CLI_PATH, (char *const *)argv);
    _exit(127);
  }
  int status = 0;
  assert_true(waitpid(pid, &status, 0) == pid);
  assert_true(WIFEXITED(status));
  return WEXITSTATUS(status);
}

static const char *slurp(const char *path) {
  static char buf[32768];
  FILE *f = fopen(path, "rb");
  if (!f) return "";
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* A 6 m beam, the wheel over 2 m across a kinked dip. */
static void write_tiny_case(void) {
  FILE *f = fopen(CASE, "w");
  assert_non_null(f);
  fputs("; tiny case for tests/test_converge.c\n[track]\nlength = 6 m\n"
        "dx = 40 mm\nbending_stiffness = 2.44e10 kN*mm^2\n"
        "mass_per_length = 480 kg/m\nbed_stiffness = 0.016 kN/mm^2\n"
        "bed_viscosity = 1.67e-4 kN*s/mm^2\n[vehicle]\nwheel_load = 100 kN\n"
        "unsprung_mass = 2000 kg\nspeed = 100 km/h\nx_start = 2 m\n"
        "x_end = 4 m\n[geometry]\nnose_position = 3 m\ndip_depth = 3 mm\n",
        f);
  fclose(f);
}

static size_t count_lines(const char *text) {
  size_t n = 0;
  for (const char *s = text; *s; ++s) n += *s == '\n';
  return n;
}

static void test_cli_converge_tiny(void **state) {
  (void)state;
  write_tiny_case();
  remove(PREFIX ".csv");
  const char *args[] = {"converge", CASE, "--dx", "80 mm,40 mm,20 mm",
                        "-o", PREFIX, "--no-plot", "--quiet", NULL};
  int rc = run_cli(args);
  if (rc != 0) fail_msg("exit %d: %s", rc, slurp(ERR_TXT));
  const char *csv = slurp(PREFIX ".csv");
  assert_int_equal(count_lines(csv), 4); /* header + 3 runs */
  assert_non_null(strstr(csv, "\ndx,0.08,"));
  assert_non_null(strstr(csv, "\ndx,0.02,"));
  struct stat st;
  assert_int_equal(stat(PREFIX "-dx0.04.h5", &st), 0);
  assert_int_equal(stat(PREFIX ".md", &st), 0);
}

static void expect_exit2(const char *const *args, const char *want) {
  int rc = run_cli(args);
  const char *err = slurp(ERR_TXT);
  if (rc != 2) fail_msg("exit %d, expected 2; stderr: %s", rc, err);
  if (!strstr(err, want)) fail_msg("stderr lacks '%s': %s", want, err);
}

static void test_cli_converge_bad(void **state) {
  (void)state;
  write_tiny_case();
  const char *unsorted[] = {"converge", CASE, "--dx", "0.04,0.08,0.02", "-o",
                            PREFIX "-bad", "--no-plot", NULL};
  expect_exit2(unsorted, "must be sorted");
  const char *shortl[] = {"converge", CASE, "--dx", "0.04,0.02", NULL};
  expect_exit2(shortl, "at least 3 needed");
  const char *unit[] = {"converge", CASE, "--dx", "40 mm,20 kg,10 mm", NULL};
  expect_exit2(unit, "'20 kg'");
  const char *nested[] = {"converge", CASE, "--dx", "0.06,0.04,0.02", NULL};
  expect_exit2(nested, "not a whole multiple");
  const char *dt_ida[] = {"converge", CASE, "--dt", "1e-3,5e-4,2.5e-4",
                          "--set", "solver.method=ida", NULL};
  expect_exit2(dt_ida, "newmark-paper only");
  const char *none[] = {"converge", CASE, NULL};
  expect_exit2(none, "give --dx, --dt or --rtol");
  struct stat st;
  assert_int_not_equal(stat(PREFIX "-bad.csv", &st), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_order3_synthetic),
      cmocka_unit_test(test_order2),
      cmocka_unit_test(test_grid_diff_norms),
      cmocka_unit_test(test_list_parsing),
      cmocka_unit_test(test_cli_converge_tiny),
      cmocka_unit_test(test_cli_converge_bad),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
