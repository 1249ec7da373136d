/* Tests of the crossdyn executable: exit status, message on stderr and no
 * output file for bad input; check and --help succeed. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "xd_test_util.h"

#define TMP XD_TEST_TMPDIR
#define OUT_H5 TMP "/cli-should-not-exist.h5"
#define ERR_TXT TMP "/cli-stderr.txt"
#define OUT_TXT TMP "/cli-stdout.txt"

/* Run the executable with args (NULL-terminated), in TMP; return the exit
 * status; stdout and stderr go to OUT_TXT and ERR_TXT. */
static int run_cli(const char *const *args) {
  const char *argv[32];
  size_t n = 0;
  argv[n++] = XD_CLI_PATH;
  for (; args[n - 1] && n < 31; ++n) argv[n] = args[n - 1];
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

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  static char buf[16384];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static void write_case(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* a bad input: exit 2, "crossdyn: error:" and want on stderr, no file */
static void expect_bad(const char *const *args, const char *want) {
  remove(OUT_H5);
  int rc = run_cli(args);
  const char *err = slurp(ERR_TXT);
  if (rc != 2) fail_msg("exit status %d, expected 2; stderr: %s", rc, err);
  if (!strstr(err, "crossdyn: error: "))
    fail_msg("stderr lacks 'crossdyn: error: ': %s", err);
  if (!strstr(err, want)) fail_msg("stderr lacks '%s': %s", want, err);
  if (exists(OUT_H5)) fail_msg("bad input created %s", OUT_H5);
}

static void test_bad_unit(void **state) {
  (void)state;
  const char *args[] = {"run", "--set", "track.bed_stiffness=16 kN/mm", "-o",
                        OUT_H5, NULL};
  expect_bad(args, "bed_stiffness");
}

static void test_unknown_key_in_file(void **state) {
  (void)state;
  write_case(TMP "/cli-unknown-key.ini",
             "[track]\nlength = 30 m\ndx = 10 mm\n"
             "bending_stiffness = 2.44e7 N*m^2\nmass_per_length = 480 kg/m\n"
             "bed_stiffness = 1.6e7 N/m^2\nbed_viscosity = 1.67e5 N*s/m^2\n"
             "[vehicle]\nwheel_lod = 100 kN\n");
  const char *args[] = {"run", "cli-unknown-key.ini", "-o", OUT_H5, NULL};
  expect_bad(args, "wheel_lod");
  assert_non_null(strstr(slurp(ERR_TXT), "did you mean 'wheel_load'?"));
  assert_non_null(strstr(slurp(ERR_TXT), "cli-unknown-key.ini:9:"));
}

static void test_missing_file(void **state) {
  (void)state;
  const char *args[] = {"run", "no-such-case.ini", "-o", OUT_H5, NULL};
  expect_bad(args, "no-such-case.ini");
}

static void test_bad_set(void **state) {
  (void)state;
  const char *a1[] = {"run", "--set", "vehicle.sped=120 km/h", "-o", OUT_H5,
                      NULL};
  expect_bad(a1, "sped");
  const char *a2[] = {"static", "--set", "vehicle.speed", "-o", OUT_H5, NULL};
  expect_bad(a2, "vehicle.speed");
  const char *a3[] = {"run",   "--set", "solver.method=cvode", "--set",
                      "solver.contact=rigid", "-o", OUT_H5, NULL};
  expect_bad(a3, "method");
}

static void test_bad_usage(void **state) {
  (void)state;
  const char *a1[] = {"fly", NULL};
  expect_bad(a1, "unknown command");
  const char *a2[] = {"run", "--frobnicate", "-o", OUT_H5, NULL};
  expect_bad(a2, "--frobnicate");
}

static void test_check_default(void **state) {
  (void)state;
  const char *args[] = {"check", NULL};
  int rc = run_cli(args);
  assert_int_equal(rc, 0);
  const char *out = slurp(OUT_TXT);
  /* Table 1 in SI */
  assert_non_null(strstr(out, "track.bed_stiffness = 16000000 N/m^2\n"));
  assert_non_null(strstr(out, "vehicle.wheel_load = 100000 N\n"));
}

static void test_help_and_version(void **state) {
  (void)state;
  const char *a1[] = {"--help", NULL};
  assert_int_equal(run_cli(a1), 0);
  assert_non_null(strstr(slurp(OUT_TXT), "usage: crossdyn"));
  const char *a2[] = {"--version", NULL};
  assert_int_equal(run_cli(a2), 0);
  assert_non_null(strstr(slurp(OUT_TXT), xd_version()));
  const char *a3[] = {"-V", NULL};
  assert_int_equal(run_cli(a3), 0);
  assert_non_null(strstr(slurp(OUT_TXT), xd_version()));
}

/* A curvature_length below the loop's stability bound (docs/longterm.md)
 * runs, but warns, naming the key and the smallest stable length; the
 * default (4 m) does not warn. */
static void test_unstable_curvature_length_warns(void **state) {
  (void)state;
  const char *bad[] = {"run", XD_SOURCE_DIR "/cases/validation-longterm-short.ini",
                       "--quiet", "--set", "longterm.cycles=2", "--set",
                       "settlement.curvature_length=0.6 m", "-o", OUT_H5, NULL};
  assert_int_equal(run_cli(bad), 0);
  const char *err = slurp(ERR_TXT);
  if (!strstr(err, "warning: [settlement] curvature_length = 0.6 m") ||
      !strstr(err, "unstable") || !strstr(err, "expected curvature_length >="))
    fail_msg("no stability warning: %s", err);
  const char *good[] = {"run", XD_SOURCE_DIR "/cases/validation-longterm-short.ini",
                        "--quiet", "--set", "longterm.cycles=2", "-o", OUT_H5,
                        NULL};
  assert_int_equal(run_cli(good), 0);
  err = slurp(ERR_TXT);
  if (strstr(err, "curvature_length")) fail_msg("unexpected warning: %s", err);
  remove(OUT_H5);
}

/* A usage error prints the command's own usage, not the global one (exit
 * 2); `crossdyn --help` stays the global usage. */
static void test_command_usage(void **state) {
  (void)state;
  static const struct {
    const char *args[4], *usage;
  } cases[] = {
      {{"run", "--frobnicate", NULL}, "usage: crossdyn run "},
      {{"check", "a.ini", "b.ini", NULL}, "usage: crossdyn check "},
      {{"static", "-o", NULL}, "usage: crossdyn static "},
      {{"rerun", NULL}, "usage: crossdyn rerun "},
      {{"case", "-o", "x.h5", NULL}, "usage: crossdyn case "},
      {{"keys", "extra", NULL}, "usage: crossdyn keys"},
      {{"sensor", "--frobnicate", NULL}, "usage: crossdyn sensor "},
      {{"trajectory", "--frobnicate", NULL}, "usage: crossdyn trajectory "},
      {{"campaign", "--frobnicate", NULL}, "usage: crossdyn campaign "},
      {{"compare", "--frobnicate", NULL}, "usage: crossdyn compare "},
      {{"converge", "--frobnicate", NULL}, "usage: crossdyn converge "},
      {{"sweep", "--frobnicate", NULL}, "usage: crossdyn sweep "},
      {{"calibrate", "--frobnicate", NULL}, "usage: crossdyn calibrate "},
      {{"predict", "--frobnicate", NULL}, "usage: crossdyn predict "},
      {{"static", "--stats", NULL}, "usage: crossdyn static "},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    expect_bad(cases[i].args, cases[i].usage);
    const char *err = slurp(ERR_TXT);
    if (strstr(err, "commands:"))
      fail_msg("%s: the global usage instead of the command's: %s",
               cases[i].args[0], err);
  }
  const char *help[] = {"--help", NULL};
  assert_int_equal(run_cli(help), 0);
  assert_non_null(strstr(slurp(OUT_TXT), "commands:"));
}

/* --quiet is accepted by every command; check --quiet prints nothing. */
static void test_quiet_everywhere(void **state) {
  (void)state;
  const char *a1[] = {"check", "--quiet", NULL};
  assert_int_equal(run_cli(a1), 0);
  assert_string_equal(slurp(OUT_TXT), "");
  const char *a2[] = {"keys", "--quiet", NULL};
  assert_int_equal(run_cli(a2), 0);
  assert_non_null(strstr(slurp(OUT_TXT), "`track.length`"));
  static const char *const cmds[] = {"run", "static", "case", "rerun",
                                     "sensor", "trajectory", "campaign",
                                     "compare", "converge", "sweep",
                                     "calibrate", "predict"};
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; ++i) {
    /* a usage error for the missing arguments, but not for --quiet */
    const char *a[] = {cmds[i], "--quiet", "--frobnicate", NULL};
    expect_bad(a, "--frobnicate");
    if (strstr(slurp(ERR_TXT), ": --quiet"))
      fail_msg("%s refuses --quiet: %s", cmds[i], slurp(ERR_TXT));
  }
}

/* --stats: the solver's counters after a pass (the fixed-step scheme: its
 * steps only) and after a lifecycle its counters; the lifecycle's summary
 * line (nose settlement, peak contact force, passes). */
static void test_stats_and_summary(void **state) {
  (void)state;
  const char *a1[] = {"run", XD_SOURCE_DIR "/cases/paper-consistent.ini",
                      "--quiet", "--stats", "-o", OUT_H5, NULL};
  assert_int_equal(run_cli(a1), 0);
  const char *out = slurp(OUT_TXT);
  if (!strstr(out, "solver statistics (newmark-paper):\n  steps") ||
      strstr(out, "Jacobian") || strstr(out, "wrote"))
    fail_msg("run --quiet --stats (newmark-paper): %s", out);
  const char *a2[] = {"run", XD_SOURCE_DIR "/cases/validation-longterm-short.ini",
                      "--stats", "--set", "longterm.cycles=2", "-o", OUT_H5,
                      NULL};
  assert_int_equal(run_cli(a2), 0);
  out = slurp(OUT_TXT);
  const char *want[] = {"nose settlement ", " mm at 2 cycles",
                        "peak contact force of the last pass ", " kN, ",
                        " passes\nwrote ", "lifecycle statistics:",
                        "  dynamic passes               = ",
                        "  rejected cycle jumps         = ",
                        "solver statistics of the last pass",
                        "  steps                        = "};
  for (size_t i = 0; i < sizeof want / sizeof want[0]; ++i)
    if (!strstr(out, want[i])) fail_msg("lacks '%s': %s", want[i], out);
  remove(OUT_H5);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_unit),
      cmocka_unit_test(test_unknown_key_in_file),
      cmocka_unit_test(test_missing_file),
      cmocka_unit_test(test_bad_set),
      cmocka_unit_test(test_bad_usage),
      cmocka_unit_test(test_check_default),
      cmocka_unit_test(test_unstable_curvature_length_warns),
      cmocka_unit_test(test_help_and_version),
      cmocka_unit_test(test_command_usage),
      cmocka_unit_test(test_quiet_everywhere),
      cmocka_unit_test(test_stats_and_summary),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
