/* Tests of the long-term loop: cycle jumping against cycle-by-cycle (the
 * brute force is the independent truth), the snapshot schedule, and a run
 * killed with SIGKILL then continued with --restart, which must end with
 * the fields of an uninterrupted run (1e-12 relative). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <hdf5.h>

#include "xd_test_util.h"

#define CASE XD_SOURCE_DIR "/cases/validation-longterm-short.ini"

static int resolve(const char *const *sets, size_t n, xd_params *p) {
  xd_case *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_case_load_file(CASE, &c, &err);
  for (size_t i = 0; rc == XD_OK && i < n; ++i) rc = xd_case_set(c, sets[i], &err);
  if (rc == XD_OK) rc = xd_case_resolve(c, p, NULL, &err);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  xd_case_destroy(&c);
  return rc;
}

typedef struct {
  size_t n;
  double *s; /* last snapshot's settlement */
  double cycle;
  long passes, rejected, jumps;  /* from the last snapshot */
  long jump_rows, jump_rejected; /* counted by the jump sink */
} last_snap;

static int keep_last(void *ctx, const xd_longterm_snapshot *s, xd_error *err) {
  (void)err;
  last_snap *L = ctx;
  if (!L->s) { /* the first snapshot: the beam's node count */
    L->n = s->n_nodes;
    L->s = calloc(L->n, sizeof(double));
    assert_non_null(L->s);
  }
  memcpy(L->s, s->settlement, L->n * sizeof(double));
  L->cycle = s->cycle;
  L->passes = s->passes;
  L->rejected = s->rejected;
  L->jumps = s->jumps;
  return XD_OK;
}

static int count_jump(void *ctx, const xd_longterm_jump *j, xd_error *err) {
  (void)err;
  last_snap *L = ctx;
  L->jump_rows++;
  L->jump_rejected += !j->accepted;
  return XD_OK;
}

/* The loop of p from `from` (NULL: the new track) into sink, warnings to
 * warn (or NULL), on a beam, geometry and pass of its own. */
static void run_with(const xd_params *p, const xd_longterm_restart *from,
                     const xd_longterm_sink *sink, FILE *warn) {
  xd_beam *b = NULL;
  xd_geometry *g = NULL;
  xd_pass *pass = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create_from_params(&p->track, &b, &err), XD_OK);
  assert_int_equal(xd_geometry_create(&p->geometry, "t", &g, &err), XD_OK);
  assert_int_equal(xd_pass_create(xd_beam_num_nodes(b), &pass, &err), XD_OK);
  int rc = xd_longterm_run(p, b, g, pass, from, sink, warn, &err);
  if (warn) fclose(warn);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&g);
  xd_beam_destroy(&b);
}

static void run_loop(const xd_params *p, last_snap *out) {
  out->n = 0, out->s = NULL;
  out->jump_rows = out->jump_rejected = 0;
  xd_longterm_sink sink = {keep_last, count_jump, out, NULL, NULL, NULL};
  run_with(p, NULL, &sink, NULL);
}

/* Cycle jumping against one pass per cycle over 600 cycles with a fast
 * wear growth (2e-3 mm per cycle: the impact and so the load history grow
 * at every pass, so the jumps must extrapolate): the largest settlement
 * difference is within 1 % of the largest settlement, with at least three
 * times fewer passes. */
static void jump_vs_brute_force(const char *mode) {
  char jump_mode[64];
  snprintf(jump_mode, sizeof jump_mode, "longterm.cycle_jump=%s", mode);
  const char *brute[] = {"longterm.cycles=600", "longterm.cycle_jump=off",
                         "geometry.wear_rate=2e-3 mm"};
  const char *jump[] = {"longterm.cycles=600", jump_mode,
                        "geometry.wear_rate=2e-3 mm",
                        "longterm.jump_ratio=0.1"}; /* geometric only */
  xd_params pb, pj;
  resolve(brute, 3, &pb);
  resolve(jump, 4, &pj);
  last_snap a, b;
  run_loop(&pb, &a);
  run_loop(&pj, &b);
  assert_true(a.cycle == 600.0 && b.cycle == 600.0);
  double smax = 0.0, d = 0.0;
  for (size_t i = 0; i < a.n; ++i) {
    smax = fmax(smax, fabs(a.s[i]));
    d = fmax(d, fabs(a.s[i] - b.s[i]));
  }
  print_message("600 cycles, %s: brute force %ld passes, jumping %ld passes; "
                "max settlement %.4f mm, largest difference %.2e of it\n",
                mode, a.passes, b.passes, 1e3 * smax, d / smax);
  assert_true(smax > 1e-3);
  assert_true(d > 0.0); /* the jumps did extrapolate something */
  assert_true(d <= 0.01 * smax);
  assert_true(b.passes * 3 <= a.passes);
  /* every jump, accepted or rejected, reaches the log */
  assert_int_equal(a.jump_rows, 0);
  assert_true(b.jump_rows > 0);
  assert_int_equal(b.jump_rows, b.jumps);
  assert_int_equal(b.jump_rejected, b.rejected);
  free(a.s);
  free(b.s);
}

static void test_jump_vs_brute_force(void **state) {
  (void)state;
  jump_vs_brute_force("adaptive");
}

static void test_settled_jump_vs_brute_force(void **state) {
  (void)state;
  jump_vs_brute_force("settled");
}

static void test_geometric_jump_vs_brute_force(void **state) {
  (void)state;
  jump_vs_brute_force("geometric");
}

/* A fixed schedule (cycle_jump = geometric): the same passes whatever the
 * parameters, so the state is a smooth function of them where the model is
 * (settlement not in the geometry): plastic_constant x (1 + e) changes the
 * settlement linearly in e, the change at e = 2e-6 twice the one at 1e-6
 * within 1 % at every node that settles (an adaptive run's accept/reject
 * decisions do not promise this). Every jump of the log is accepted. */
static void test_geometric_schedule_smooth(void **state) {
  (void)state;
  const char *base[] = {"longterm.cycles=3000",
                        "longterm.cycle_jump=geometric",
                        "settlement.plastic_constant=0.12 mm^2/N"};
  const char *vals[] = {"settlement.plastic_constant=0.12 mm^2/N",
                        "settlement.plastic_constant=0.12000012 mm^2/N",
                        "settlement.plastic_constant=0.12000024 mm^2/N"};
  last_snap r[3];
  for (int k = 0; k < 3; ++k) {
    const char *sets[] = {base[0], base[1], vals[k]};
    xd_params p;
    resolve(sets, 3, &p);
    run_loop(&p, &r[k]);
    assert_int_equal(r[k].passes, r[0].passes);
    assert_int_equal(r[k].jump_rejected, 0);
  }
  assert_true(r[0].jumps > 10);
  double worst = 0.0, smax = 0.0;
  for (size_t i = 0; i < r[0].n; ++i) smax = fmax(smax, fabs(r[0].s[i]));
  for (size_t i = 0; i < r[0].n; ++i) {
    double d1 = r[1].s[i] - r[0].s[i], d2 = r[2].s[i] - r[0].s[i];
    if (fabs(r[0].s[i]) < 0.5 * smax) continue;
    assert_true(fabs(d1) > 1e-9 * smax);
    worst = fmax(worst, fabs(d2 / (2.0 * d1) - 1.0));
  }
  print_message("geometric schedule: %ld passes, %ld jumps; the settlement's "
                "change at 2e-6 over twice that at 1e-6: worst |ratio - 1| "
                "%.3g\n", r[0].passes, r[0].jumps, worst);
  assert_true(worst <= 0.01);
  for (int k = 0; k < 3; ++k) free(r[k].s);
}

static void test_snapshot_cycles(void **state) {
  (void)state;
  xd_longterm_params lt;
  memset(&lt, 0, sizeof lt);
  lt.cycles = 2e6;
  lt.snapshots = 7;
  snprintf(lt.snapshot_cycles, sizeof lt.snapshot_cycles, "3e3, 1e4,1e5");
  double *c = NULL;
  size_t n = 0;
  assert_int_equal(xd_longterm_snapshot_cycles(&lt, &c, &n, NULL), XD_OK);
  /* 10^(k*log10(2e6)/6), k = 0..6, plus 3e3, 1e4, 1e5; sorted, unique */
  assert_true(n >= 9);
  assert_true(c[0] == 1.0 && c[n - 1] == 2e6);
  for (size_t i = 1; i < n; ++i) assert_true(c[i] > c[i - 1]);
  int has3e3 = 0;
  for (size_t i = 0; i < n; ++i) has3e3 |= c[i] == 3e3;
  assert_true(has3e3);
  free(c);
  snprintf(lt.snapshot_cycles, sizeof lt.snapshot_cycles, "1e4,x");
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_longterm_snapshot_cycles(&lt, &c, &n, &err),
                   XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "snapshot_cycles"));
}

/* The CLI on the short case, finer and longer so that most of the run is
 * computing (a kill during the file's creation leaves no HDF5 file). */
static int run_cli(const char *out, const char *restart, double kill_after,
                   const char *mode) {
  pid_t pid = fork();
  if (pid == 0) {
    const char *base[] = {XD_CLI_PATH, "run", CASE, "--quiet", "--set",
                          "track.dx=25 mm", "--set", "longterm.cycles=20000",
                          "--set", mode,
                          restart ? "--restart" : "-o", restart ? restart : out,
                          NULL};
    execv(XD_CLI_PATH, (char *const *)base);
    _exit(127);
  }
  int status = 0;
  if (kill_after > 0.0) {
    struct timespec ts = {(time_t)kill_after,
                          (long)((kill_after - floor(kill_after)) * 1e9)};
    nanosleep(&ts, NULL);
    kill(pid, SIGKILL);
  }
  waitpid(pid, &status, 0);
  return status;
}

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double *read_last_row(const char *path, const char *name, size_t *n,
                             double *cycle) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  assert_true(ds >= 0);
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[2];
  H5Sget_simple_extent_dims(sp, dims, NULL);
  double *all = calloc(dims[0] * dims[1], sizeof *all);
  assert_non_null(all);
  assert_true(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                      all) >= 0);
  double *row = calloc(dims[1], sizeof *row);
  memcpy(row, all + (dims[0] - 1) * dims[1], dims[1] * sizeof *row);
  *n = dims[1];
  hid_t dc = H5Dopen2(f, "/longterm/cycle", H5P_DEFAULT);
  double *cyc = calloc(dims[0], sizeof *cyc);
  H5Dread(dc, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, cyc);
  *cycle = cyc[dims[0] - 1];
  free(cyc);
  free(all);
  H5Dclose(dc);
  H5Sclose(sp);
  H5Dclose(ds);
  H5Fclose(f);
  return row;
}

/* Kill a run with SIGKILL part way, continue it with --restart, and compare
 * with an uninterrupted run (mode: the cycle_jump setting). */
static void restart_after_sigkill(const char *mode, const char *full,
                                  const char *cut) {
  remove(full);
  remove(cut);
  double t0 = wall();
  int st = run_cli(full, NULL, 0.0, mode);
  double T = wall() - t0;
  assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  /* kill at 60 % of the uninterrupted run's time (earlier if it finished
   * first); every killed run must restart */
  int killed = 0;
  for (double f = 0.6; f > 0.1 && !killed; f -= 0.15) {
    remove(cut);
    st = run_cli(cut, NULL, f * T, mode);
    if (WIFEXITED(st)) continue; /* finished before the kill */
    killed = 1;
    print_message("killed at %.0f %% of %.2f s\n", 100.0 * f, T);
    st = run_cli(NULL, cut, 0.0, mode);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  }
  assert_true(killed);
  const char *names[] = {"/longterm/settlement", "/longterm/stiffness",
                         "/longterm/load_history_max"};
  for (int k = 0; k < 3; ++k) {
    size_t n1, n2;
    double c1, c2;
    double *a = read_last_row(full, names[k], &n1, &c1);
    double *b = read_last_row(cut, names[k], &n2, &c2);
    assert_int_equal(n1, n2);
    assert_true(c1 == 20000.0 && c2 == 20000.0);
    double scale = 0.0, d = 0.0;
    for (size_t i = 0; i < n1; ++i) {
      scale = fmax(scale, fabs(a[i]));
      d = fmax(d, fabs(a[i] - b[i]));
    }
    print_message("%s: restarted vs uninterrupted, max diff %.2e of %.3e\n",
                  names[k], d, scale);
    assert_true(d <= 1e-12 * scale);
    free(a);
    free(b);
  }
}

static void test_restart_after_sigkill(void **state) {
  (void)state;
  restart_after_sigkill("longterm.cycle_jump=adaptive",
                        XD_TEST_TMPDIR "/lt_full.h5",
                        XD_TEST_TMPDIR "/lt_cut.h5");
}

static void test_settled_restart_after_sigkill(void **state) {
  (void)state;
  restart_after_sigkill("longterm.cycle_jump=settled",
                        XD_TEST_TMPDIR "/lt_full_settled.h5",
                        XD_TEST_TMPDIR "/lt_cut_settled.h5");
}

/* ---- settlement in the wheel's path (L7): the loop's short-wave gain ---- */

/* The whole state of the last snapshot, as a restart reads it. */
typedef struct {
  xd_longterm_restart r;
} keep_state;

static int keep_restart(void *ctx, const xd_longterm_snapshot *s,
                        xd_error *err) {
  (void)err;
  xd_longterm_restart *r = &((keep_state *)ctx)->r;
  size_t n = s->n_nodes, sz = n * sizeof(double);
  if (!r->history) {
    r->history = malloc(sz), r->q_last = malloc(sz), r->q_prev = malloc(sz);
    r->settlement = malloc(sz);
  }
  memcpy(r->history, s->history, sz);
  memcpy(r->q_last, s->support_load, sz);
  memcpy(r->q_prev, s->q_prev, sz);
  memcpy(r->settlement, s->settlement, sz);
  r->n_nodes = n, r->cycle = s->cycle, r->N_prev = s->N_prev, r->dN = s->dN;
  r->passes = s->passes, r->rejected = s->rejected, r->jumps = s->jumps;
  return XD_OK;
}

/* Run the loop of p from `from` (NULL: the new track) into *out; the text
 * written on the warning stream into *warn_text (malloc'ed) if asked. */
static void run_state(const xd_params *p, const xd_longterm_restart *from,
                      keep_state *out, char **warn_text) {
  char *text = NULL;
  size_t len = 0;
  FILE *warn = warn_text ? open_memstream(&text, &len) : NULL;
  xd_longterm_sink sink = {keep_restart, NULL, out, NULL, NULL, NULL};
  run_with(p, from, &sink, warn);
  if (warn_text) *warn_text = text;
}

/* The gain the loop reports, or 0 when it does not warn. */
static double reported_gain(const char *text) {
  const char *w = text ? strstr(text, "settlement_in_geometry = ") : NULL;
  const char *c = w ? strstr(w, "comes back ") : NULL;
  return c ? strtod(c + strlen("comes back "), NULL) : 0.0;
}

/* With the settlement in the wheel's path (L7), one pass per cycle
 * (cycle_jump = off, no extrapolation) amplifies a settlement bump of one
 * node: 1 N/m more load history at x = 12 m (0.16 um of settlement,
 * eq. (41)) on the short case's state after 2 cycles is more than 10 um
 * after 20 more passes (measured 10.9 um, carried downstream); with the
 * path off it does not grow (0.02 um). The loop's warning reports a gain
 * above 1 with the path on, none off and none for a law whose one pass
 * settles little (sato); the two diagnostic passes change nothing. */
static void test_path_gain(void **state) {
  (void)state;
  const char *on[] = {"longterm.cycles=2", "longterm.cycle_jump=off",
                      "longterm.snapshots=1",
                      "settlement.settlement_in_geometry=on"};
  const char *off[] = {"longterm.cycles=2", "longterm.cycle_jump=off",
                       "longterm.snapshots=1",
                       "settlement.settlement_in_geometry=off"};
  const char *rail[] = {"longterm.cycles=2", "longterm.cycle_jump=off",
                        "longterm.snapshots=1",
                        "settlement.settlement_in_geometry=rail"};
  const char *const *sets[] = {on, off, rail}, *name[] = {"on", "off", "rail"};
  double grown[3];
  for (int k = 0; k < 3; ++k) {
    xd_params p;
    resolve(sets[k], 4, &p);
    keep_state s0 = {{0}}, a = {{0}}, b = {{0}}, quiet = {{0}};
    char *text = NULL;
    run_state(&p, NULL, &s0, &text);
    double G = reported_gain(text);
    print_message("path %s: reported gain %.3g\n", name[k], G);
    if (k == 0) assert_true(G > 1.0);
    else assert_true(G == 0.0);
    run_state(&p, NULL, &quiet, NULL); /* no warning stream: no extra pass */
    size_t n = s0.r.n_nodes;
    assert_memory_equal(quiet.r.settlement, s0.r.settlement,
                        n * sizeof(double));
    assert_true(quiet.r.passes == s0.r.passes && s0.r.passes == 2);
    free(text);
    p.longterm.cycles = 22;
    run_state(&p, &s0.r, &a, NULL);
    size_t i = (size_t)round(12.0 / p.track.dx);
    s0.r.history[i] += 1.0;
    double d0 = p.settlement.plastic_constant * 1.0;
    run_state(&p, &s0.r, &b, NULL);
    double d = 0.0;
    for (size_t j = 0; j < n; ++j)
      d = fmax(d, fabs(b.r.settlement[j] - a.r.settlement[j]));
    grown[k] = d / d0;
    print_message("path %s: a one-node bump of %.3g um is %.3g um after 20 "
                  "passes\n", name[k], 1e6 * d0, 1e6 * d);
    xd_longterm_restart_free(&s0.r);
    xd_longterm_restart_free(&a.r);
    xd_longterm_restart_free(&b.r);
    xd_longterm_restart_free(&quiet.r);
  }
  assert_true(grown[0] > 50.0);
  assert_true(grown[1] < 1.0);
  assert_true(grown[2] < 1.0); /* the rail bridges it */
  /* a law that settles little in one pass: no warning with the path on */
  const char *sato[] = {"longterm.cycles=1", "longterm.snapshots=1",
                        "settlement.settlement_in_geometry=on",
                        "settlement.law=sato"};
  xd_params p;
  resolve(sato, 4, &p);
  keep_state s = {{0}};
  char *text = NULL;
  run_state(&p, NULL, &s, &text);
  assert_true(reported_gain(text) == 0.0);
  free(text);
  xd_longterm_restart_free(&s.r);
}

/* With the rail's line as the wheel's path (L7 `rail`) the lifecycle is
 * a function of the case, not of the jump schedule: two snapshot sets (the
 * snapshots are jump limits, so the jumps differ) give the same settlement
 * at 3e5 cycles within 1e-5 of the largest, and the difference falls with
 * the tolerance (measured: 4.4e-5 at 1e-4, 5e-7 at 1e-5). With `on` the
 * same pair differs by 1.3e-4 at 1e-4 and 4.4e-5 at 1e-5 on this case, by
 * 0.66 mm on the calibration's (docs/longterm.md). */
static void test_rail_schedule_independent(void **state) {
  (void)state;
  double d[2], smax = 0.0;
  const char *tol[] = {"longterm.tolerance=1e-4", "longterm.tolerance=1e-5"};
  for (int k = 0; k < 2; ++k) {
    const char *a[] = {"longterm.cycles=3e5", "longterm.snapshots=12",
                       "settlement.settlement_in_geometry=rail", tol[k]};
    const char *b[] = {"longterm.cycles=3e5", "longterm.snapshots=1",
                       "longterm.snapshot_cycles=1e5",
                       "settlement.settlement_in_geometry=rail", tol[k]};
    xd_params pa, pb;
    resolve(a, 4, &pa);
    resolve(b, 5, &pb);
    last_snap A, B;
    run_loop(&pa, &A);
    run_loop(&pb, &B);
    assert_true(A.cycle == 3e5 && B.cycle == 3e5);
    d[k] = 0.0;
    for (size_t i = 0; i < A.n; ++i) {
      d[k] = fmax(d[k], fabs(A.s[i] - B.s[i]));
      smax = fmax(smax, fabs(A.s[i]));
    }
    print_message("%s: the schedules differ by %.3g um (largest settlement "
                  "%.4g mm; %ld and %ld passes)\n",
                  tol[k], 1e6 * d[k], 1e3 * smax, A.passes, B.passes);
    free(A.s);
    free(B.s);
  }
  assert_true(smax > 5e-3);
  assert_true(d[1] < 1e-5 * smax);
  assert_true(d[1] < 0.2 * d[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_snapshot_cycles),
      cmocka_unit_test(test_jump_vs_brute_force),
      cmocka_unit_test(test_settled_jump_vs_brute_force),
      cmocka_unit_test(test_geometric_jump_vs_brute_force),
      cmocka_unit_test(test_geometric_schedule_smooth),
      cmocka_unit_test(test_restart_after_sigkill),
      cmocka_unit_test(test_settled_restart_after_sigkill),
      cmocka_unit_test(test_path_gain),
      cmocka_unit_test(test_rail_schedule_independent),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
