/* tests/test_campaign.c: the campaign (src/measure/campaign.c) on
 * synthetic trajectory files with a known growth.
 *
 * z_k(x) = A_k g(x - x_n - 0.07) + c_k, g(u) = exp(-(u/w)^2), A_k linear in
 * tonnage, c_k an offset per campaign: the levelling must remove c_k (g is
 * below 1e-40 on the reference zone), the nose depth is (A_k - A_1)
 * g(-0.07), the trough at +0.07 m, the wave 2 w sqrt(ln(1/f)) long, the
 * growth rate the slope of A times g(-0.07). The comparison with a
 * lifecycle uses a cosine of 1 m wavelength (inside the band, so the
 * band-pass passes it with gain 1 to within 1e-3) and an amplitude linear
 * in log(cycle) (so the interpolation between snapshots is exact). Bad
 * input through the program: exit 2, one message naming the file or key,
 * nothing written. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "crossdyn/campaign.h"
#include "calibrate/calib_impl.h"
#include "xd_test_util.h"

#define DIR XD_TEST_TMPDIR "/campaign"
#define NOSE 17.0
#define W 0.6
#define SHIFT 0.07
#define DX 0.01
#define RATE 0.5e-12 /* m/kg: 0.5 mm/Mt */
#define A0 3e-3
#define TWO_PI 6.283185307179586

typedef struct {
  const char *crossing;
  double tonnage;          /* kg */
  double x0, x1;           /* grid ends (m) */
  double lambda_max, offset;
  double amp;              /* A; NAN: A0 + RATE tonnage */
  int cosine;              /* z = amp cos(2 pi (x - NOSE)) instead of g */
  int no_tonnage;          /* leave tonnage_kg out */
} traj_spec;

static void attr_d(hid_t o, const char *n, double v) {
  hid_t s = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(o, n, H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a), H5Sclose(s);
}

static void attr_s(hid_t o, const char *n, const char *v) {
  hid_t s = H5Screate(H5S_SCALAR), t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t a = H5Acreate2(o, n, t, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, &v);
  H5Aclose(a), H5Tclose(t), H5Sclose(s);
}

static void dset(hid_t loc, const char *name, const double *v, hsize_t n0,
                 hsize_t n1, const char *units) {
  hsize_t dims[2] = {n0, n1};
  hid_t s = n0 == 0 ? H5Screate(H5S_SCALAR)
                    : H5Screate_simple(n1 ? 2 : 1, dims, NULL);
  hid_t d = H5Dcreate2(loc, name, H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT,
                       H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  attr_s(d, "units", units);
  attr_s(d, "long_name", name);
  H5Dclose(d), H5Sclose(s);
}

static double g(double x) {
  double u = (x - NOSE - SHIFT) / W;
  return exp(-u * u);
}

static double amp_of(const traj_spec *s) {
  return isnan(s->amp) ? A0 + RATE * s->tonnage : s->amp;
}

/* TRAJ.h5 in the layout of `crossdyn trajectory`. */
static void write_traj(const char *path, const traj_spec *s) {
  size_t n = (size_t)lround((s->x1 - s->x0) / DX) + 1;
  double *x = malloc(n * sizeof *x), *z = malloc(n * sizeof *z);
  assert_non_null(x);
  assert_non_null(z);
  for (size_t j = 0; j < n; ++j) {
    x[j] = s->x0 + (double)j * DX;
    z[j] = (s->cosine ? cos(TWO_PI * (x[j] - NOSE)) : g(x[j])) *
               amp_of(s) + s->offset;
  }
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  assert_true(f >= 0);
  hid_t gr = H5Gcreate2(f, "trajectory", H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  dset(gr, "x", x, n, 0, "m");
  dset(gr, "z", z, n, 0, "m");
  attr_d(gr, "lambda_min", 0.2);
  attr_d(gr, "lambda_max", s->lambda_max);
  hid_t sp = H5Screate(H5S_SCALAR);
  long long order = 4;
  hid_t a = H5Acreate2(gr, "order", H5T_STD_I64LE, sp, H5P_DEFAULT,
                       H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_LLONG, &order);
  H5Aclose(a), H5Sclose(sp);
  attr_d(gr, "taper", 0.05);
  attr_d(gr, "dx", DX);
  attr_d(gr, "f_lo", 27.78 / s->lambda_max);
  attr_d(gr, "f_hi", 27.78 / 0.2);
  attr_d(gr, "v_mean", 27.78 + 1e-3 * s->tonnage / 1e9);
  attr_d(gr, "x_first_valid", s->x0);
  attr_d(gr, "x_last_valid", s->x1);
  attr_s(gr, "filter", "synthetic");
  H5Gclose(gr);
  char ton[64];
  snprintf(ton, sizeof ton, "%.10g Mt", s->tonnage / 1e9);
  attr_s(f, "crossing", s->crossing);
  attr_s(f, "tonnage", ton);
  if (!s->no_tonnage) attr_d(f, "tonnage_kg", s->tonnage);
  attr_s(f, "date", "2026-12-15");
  attr_d(f, "nose_position", NOSE);
  attr_s(f, "record_sha256", "00ff");
  attr_s(f, "crossdyn_version", "test");
  attr_s(f, "command_line", "test_campaign");
  H5Fclose(f);
  free(x), free(z);
}

static xd_campaign_params defaults(void) {
  xd_campaign_params p = {6.0, 9.0, 3.0, 0.1};
  return p;
}

/* Four campaigns given out of order, each grid a little different. */
static const traj_spec base[4] = {
    {"W12", 9e9, 12.40, 27.60, 3.0, 2.2e-3, NAN, 0, 0},
    {"W12", 2e9, 12.50, 27.50, 3.0, 1.3e-3, NAN, 0, 0},
    {"W12", 14e9, 12.30, 27.40, 3.0, 0.7e-3, NAN, 0, 0},
    {"W12", 5e9, 12.60, 27.70, 3.0, -0.4e-3, NAN, 0, 0},
};

static void write_set(const traj_spec *s, size_t n, char paths[][256],
                      const char *stem) {
  mkdir(DIR, 0755);
  for (size_t k = 0; k < n; ++k) {
    snprintf(paths[k], 256, DIR "/%s%zu.h5", stem, k);
    write_traj(paths[k], &s[k]);
  }
}

static void test_growth_recovered(void **state) {
  (void)state;
  char paths[4][256];
  write_set(base, 4, paths, "ok");
  const char *pp[4] = {paths[0], paths[1], paths[2], paths[3]};
  xd_campaign_params p = defaults();
  xd_campaign *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_campaign_build(pp, 4, &p, &c, &err);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  assert_int_equal(c->n_camp, 4);
  /* sorted by tonnage; the common grid is the overlap 12.6..27.4 m */
  const double T[4] = {2e9, 5e9, 9e9, 14e9};
  for (size_t k = 0; k < 4; ++k) assert_true(c->tonnage[k] == T[k]);
  XD_ASSERT_CLOSE(c->x[0], 12.6, 1e-9);
  XD_ASSERT_CLOSE(c->x[c->n_x - 1], 27.4, 1e-9);
  XD_ASSERT_CLOSE(c->x_rel[c->i_nose], 0.0, 1e-9);
  double lev = 0.0, dmax = 0.0;
  for (size_t k = 0; k < 4; ++k)
    for (size_t j = 0; j < c->n_x; ++j) {
      double a = A0 + RATE * T[k], a1 = A0 + RATE * T[0];
      lev = fmax(lev, fabs(c->z[k * c->n_x + j] - a * g(c->x[j])));
      dmax = fmax(dmax, fabs(c->growth[k * c->n_x + j] -
                              (a - a1) * g(c->x[j])));
    }
  print_message("levelling: max |z_k - A_k g| = %.3g m; growth %.3g m\n", lev,
                dmax);
  assert_true(lev <= 1e-15 && dmax <= 1e-15);
  const double g0 = g(NOSE), L = 2.0 * W * sqrt(log(1.0 / 0.1));
  double e_tr = 0.0, e_wave = 0.0;
  for (size_t k = 1; k < 4; ++k) {
    double dA = RATE * (T[k] - T[0]);
    XD_ASSERT_CLOSE(c->nose_depth[k], dA * g0, 1e-15);
    e_tr = fmax(e_tr, fabs(c->trough_position[k] - SHIFT));
    e_wave = fmax(e_wave, fabs(c->wave_length[k] - L));
    XD_ASSERT_REL(c->growth_rate[k], RATE * g0, 1e-9);
    XD_ASSERT_REL(c->trough_depth[k], dA, 1e-6);
  }
  print_message("trough position error %.3g m (dx %g), wave length %.6f m "
                "(closed form %.6f m) error %.3g m\n",
                e_tr, DX, c->wave_length[3], L, e_wave);
  assert_true(e_tr <= 0.1 * DX);
  assert_true(e_wave <= 1e-4);
  /* the first campaign: no growth, no trough */
  assert_true(c->nose_depth[0] == 0.0);
  assert_true(c->trough_position[0] == XD_CAMPAIGN_NONE);
  assert_true(c->growth_rate[0] == XD_CAMPAIGN_NONE);
  /* intensities: the rate is constant; T_1 = 2 Mt > 1 Mt: no O_b */
  XD_ASSERT_REL(c->intensity.overall, RATE * g0, 1e-9);
  XD_ASSERT_REL(c->intensity.initial, RATE * g0, 1e-9);
  assert_false(c->intensity.has_O_b);
  assert_true(c->intensity.has_I_c1);
  XD_ASSERT_REL(c->intensity.I_c1, RATE * g0 * 1e9, 1e-9);
  rc = xd_campaign_write(DIR "/camp.h5", c, "test", &err);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  xd_campaign_destroy(&c);
  assert_null(c);
  /* read back: sorted tonnage, the nose depth, the fill of the first */
  hid_t f = H5Fopen(DIR "/camp.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  double v[4];
  hid_t d = H5Dopen2(f, "/campaign/nose_depth", H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  H5Dclose(d);
  XD_ASSERT_CLOSE(v[3], RATE * 12e9 * g0, 1e-15);
  d = H5Dopen2(f, "/campaign/tonnage_mt", H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  H5Dclose(d);
  assert_true(v[0] == 2.0 && v[3] == 14.0);
  assert_true(H5Aexists_by_name(f, "/campaign", "overall_intensity_mm_per_10Mt",
                                H5P_DEFAULT) > 0);
  assert_true(H5Aexists_by_name(f, "/campaign", "O_b", H5P_DEFAULT) == 0);
  H5Fclose(f);
}

/* O_b needs a campaign at or before 1 Mt. */
static void test_intensities(void **state) {
  (void)state;
  const double T[3] = {0.5e9, 3e9, 8e9}, D[3] = {0.0, 1e-3, 2e-3};
  xd_campaign_intensity I;
  xd_campaign_intensities(T, D, 3, &I);
  XD_ASSERT_REL(I.overall, 2e-3 / 7.5e9, 1e-12);
  XD_ASSERT_REL(I.initial, 1e-3 / 2.5e9, 1e-12);
  assert_true(I.has_O_b);
  /* D(1 Mt) = 0.2 mm by interpolation: (2 - 0.2) mm / 7 Mt */
  XD_ASSERT_REL(I.O_b, 1.8e-3 / 7e9, 1e-12);
  assert_true(I.has_I_c1);
  XD_ASSERT_REL(I.I_c1, 0.4e-3, 1e-12);
}

/* Run the program; exit status, stderr in buf. */
static int run(const char *args, char *buf, size_t n) {
  char cmd[4096];
  /* the [campaign] keys of the paper case (levelling zone 6..9 m), which
   * these trajectories are made for */
  snprintf(cmd, sizeof cmd,
           "%s campaign %s --case " XD_PAPER_CASE " >/dev/null 2>%s/stderr.txt",
           XD_CLI_PATH, args, DIR);
  int st = system(cmd);
  FILE *f = fopen(DIR "/stderr.txt", "r");
  size_t got = f ? fread(buf, 1, n - 1, f) : 0;
  buf[got] = '\0';
  if (f) fclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect_bad(const char *args, const char *w1, const char *w2) {
  char msg[4096];
  remove(DIR "/bad.h5");
  int code = run(args, msg, sizeof msg);
  print_message("exit %d: %s", code, msg);
  assert_int_equal(code, 2);
  if (!strstr(msg, w1) || (w2 && !strstr(msg, w2)))
    fail_msg("message lacks '%s'/'%s': %s", w1, w2 ? w2 : "", msg);
  assert_int_equal(access(DIR "/bad.h5", F_OK), -1);
  assert_int_equal(access(DIR "/bad.h5.partial", F_OK), -1);
}

static void test_bad_input(void **state) {
  (void)state;
  char ok[4][256], bad[4][256];
  write_set(base, 4, ok, "ok");
  traj_spec s[4];
  memcpy(s, base, sizeof s);
  s[0].crossing = "W13";
  s[1].lambda_max = 2.5;
  s[2].no_tonnage = 1;
  s[3].tonnage = base[1].tonnage;
  write_set(s, 4, bad, "bad");
  char a[2048];
  snprintf(a, sizeof a, "%s %s -o " DIR "/bad.h5", ok[1], bad[0]);
  expect_bad(a, bad[0], "crossing");
  snprintf(a, sizeof a, "%s %s -o " DIR "/bad.h5", ok[0], bad[1]);
  expect_bad(a, bad[1], "lambda_max");
  snprintf(a, sizeof a, "%s -o " DIR "/bad.h5", ok[0]);
  expect_bad(a, ok[0], "at least 2");
  snprintf(a, sizeof a, "%s %s -o " DIR "/bad.h5", ok[0], bad[2]);
  expect_bad(a, bad[2], "tonnage_kg");
  /* runs of one tonnage are averaged; all of one tonnage is no campaign */
  snprintf(a, sizeof a, "%s %s -o " DIR "/bad.h5", ok[1], bad[3]);
  expect_bad(a, "at least 2 tonnages", NULL);
  snprintf(a, sizeof a,
           "%s %s --set campaign.reference_start=-6m "
           "--set campaign.reference_end=-4m -o " DIR "/bad.h5",
           ok[0], ok[1]);
  expect_bad(a, "campaign.reference_start", NULL);
  snprintf(a, sizeof a,
           "%s %s --set campaign.reference_end=12m -o " DIR "/bad.h5", ok[0],
           ok[1]);
  expect_bad(a, "campaign.reference_end", NULL);
  snprintf(a, sizeof a, "%s %s --set track.dx=1mm -o " DIR "/bad.h5", ok[0],
           ok[1]);
  expect_bad(a, "track.dx", NULL);
  snprintf(a, sizeof a, "%s " XD_SOURCE_DIR "/README.md -o " DIR "/bad.h5",
           ok[0]);
  expect_bad(a, "README.md", "HDF5");
  /* the physical limits (issue #24 item 4: a trajectory of 1e300 m gave a
   * growth of -1e300 m): |z| <= 1 m, tonnage <= 1e13 kg */
  traj_spec lim[2];
  memcpy(lim, base, sizeof lim);
  lim[0].amp = 1e300;
  lim[1].tonnage = 1e20;
  char limp[2][256];
  write_set(lim, 2, limp, "lim");
  snprintf(a, sizeof a, "%s %s -o " DIR "/bad.h5", ok[1], limp[0]);
  expect_bad(a, "/trajectory/z, row", "limit of 1 m");
  snprintf(a, sizeof a, "%s %s -o " DIR "/bad.h5", ok[0], limp[1]);
  expect_bad(a, "tonnage_kg = 1e+20", "limit of 1e+13 kg");
  /* the same at the library level */
  const char *pp[2] = {ok[0], bad[1]};
  xd_campaign_params p = defaults();
  xd_campaign *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_campaign_build(pp, 2, &p, &c, &err), XD_ERR_INPUT);
  assert_null(c);
  /* and a good run of the program */
  snprintf(a, sizeof a, "%s %s %s -o " DIR "/cli.h5", ok[0], ok[1], ok[2]);
  char msg[4096];
  assert_int_equal(run(a, msg, sizeof msg), 0);
  assert_int_equal(access(DIR "/cli.h5", F_OK), 0);
}

/* Runs of one tonnage are one campaign, their mean: runs of amplitude
 * A + e and A - e (and an offset, which the levelling removes) give the
 * campaign of the one run of amplitude A, to rounding. */
static void test_runs_averaged(void **state) {
  (void)state;
  mkdir(DIR, 0755);
  traj_spec one[2], two[3];
  memcpy(one, base, sizeof one);
  memcpy(two, base, 2 * sizeof *two);
  two[2] = base[1];
  const double A = amp_of(&base[1]), e = 0.4e-3;
  one[1].amp = A;
  two[1].amp = A + e, two[2].amp = A - e, two[2].offset = 1e-3;
  char p1[2][256], p2[3][256];
  write_set(one, 2, p1, "one");
  write_set(two, 3, p2, "runs");
  const char *q1[2] = {p1[0], p1[1]}, *q2[3] = {p2[0], p2[1], p2[2]};
  xd_campaign_params p = defaults();
  xd_campaign *c1 = NULL, *c2 = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_campaign_build(q1, 2, &p, &c1, &err) != XD_OK ||
      xd_campaign_build(q2, 3, &p, &c2, &err) != XD_OK)
    fail_msg("%s", err.msg);
  assert_int_equal(c2->n_camp, 2);
  assert_int_equal(c2->n_in, 3);
  assert_int_equal(c2->runs[0], 2); /* sorted: 2 Mt (two runs), 9 Mt */
  assert_int_equal(c2->runs[1], 1);
  double d = 0.0;
  for (size_t j = 0; j < c1->n_x; ++j)
    d = fmax(d, fabs(c1->growth[c1->n_x + j] - c2->growth[c2->n_x + j]));
  print_message("runs: growth of the mean of 2 runs against the one run: "
                "%.3g m (growth %.3g m)\n",
                d, c1->nose_depth[1]);
  assert_true(d <= 1e-12 * fabs(c1->nose_depth[1]) + 1e-18);
  assert_int_equal(xd_campaign_write(DIR "/runs.h5", c2, "test", &err), XD_OK);
  /* calibrate rebuilds it from /campaign/source, runs joined by "; " */
  xd_campaign *c3 = NULL;
  if (xd_calib_campaign_read(DIR "/runs.h5", &c3, &err) != XD_OK)
    fail_msg("%s", err.msg);
  assert_int_equal(c3->n_in, 3);
  assert_int_equal(c3->n_camp, 2);
  for (size_t j = 0; j < c2->n_x; ++j)
    assert_true(c3->growth[c2->n_x + j] == c2->growth[c2->n_x + j]);
  xd_campaign_destroy(&c3);
  xd_campaign_destroy(&c1);
  xd_campaign_destroy(&c2);
}

/* ---- --compare ------------------------------------------------------------ */

#define AXLE 22500.0
#define WEAR_RATE 1e-9 /* m per cycle, G3 */
static double B_of(double n) { return 2e-3 + 0.2e-3 * log(n); }

/* A lifecycle: z_U = B(n) cos(2 pi (x - NOSE)) + 1 mm over the wheel's run
 * 5..35 m of a 40 m mesh, the fill value outside. */
static void write_life(const char *path) {
  const double cyc[6] = {1.0, 1e3, 1e4, 1e5, 1e6, 2e6};
  const size_t nn = 4001;
  double *x = malloc(nn * sizeof *x), *w = malloc(6 * nn * sizeof *w);
  assert_non_null(x);
  assert_non_null(w);
  for (size_t j = 0; j < nn; ++j) x[j] = (double)j * DX;
  for (size_t i = 0; i < 6; ++i)
    for (size_t j = 0; j < nn; ++j)
      w[i * nn + j] = x[j] >= 5.0 - 1e-9 && x[j] <= 35.0 + 1e-9
                          ? B_of(cyc[i]) * cos(TWO_PI * (x[j] - NOSE)) +
                                1e-3
                          : 9.969209968386869e36;
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t m = H5Gcreate2(f, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  dset(m, "x", x, nn, 0, "m");
  H5Gclose(m);
  hid_t lt = H5Gcreate2(f, "longterm", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  dset(lt, "cycle", cyc, 6, 0, "1");
  dset(lt, "wheel_trajectory", w, 6, nn, "m");
  H5Gclose(lt);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const char *names[6] = {"/input/parameters/settlement/axle_load",
                          "/input/parameters/vehicle/speed",
                          "/input/parameters/geometry/nose_position",
                          "/input/parameters/geometry/wear_rate",
                          "/input/parameters/geometry/wear_length",
                          "/input/parameters/geometry/wear_offset"};
  const double vals[6] = {AXLE, 27.78, NOSE, WEAR_RATE, 0.5, 0.1};
  for (int i = 0; i < 6; ++i) {
    hid_t s = H5Screate(H5S_SCALAR);
    hid_t d = H5Dcreate2(f, names[i], H5T_IEEE_F64LE, s, lcpl, H5P_DEFAULT,
                         H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &vals[i]);
    H5Dclose(d), H5Sclose(s);
  }
  H5Pclose(lcpl);
  attr_s(f, "case_name", "synthetic");
  H5Fclose(f);
  free(x), free(w);
}

static void test_compare(void **state) {
  (void)state;
  mkdir(DIR, 0755);
  write_life(DIR "/life.h5");
  /* campaigns at 2e5, 4e5, 1e6 cycles; measured amplitude B + 0.1 mm k */
  const double n[3] = {2e5, 4e5, 1e6};
  traj_spec s[3];
  char paths[3][256];
  for (int k = 0; k < 3; ++k) {
    s[k] = (traj_spec){"W12", n[k] * AXLE, 12.5, 27.5, 3.0, 0.3e-3 * k,
                       B_of(n[k]) + 0.1e-3 * k, 1, 0};
  }
  write_set(s, 3, paths, "cmp");
  const char *pp[3] = {paths[0], paths[1], paths[2]};
  xd_campaign_params p = defaults();
  p.search_half_width = 0.4; /* one crest of the cosine */
  xd_campaign *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_campaign_build(pp, 3, &p, &c, &err);
  if (rc == XD_OK) rc = xd_campaign_compare(c, DIR "/life.h5", &err);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  const xd_campaign_sim *sim = c->sim;
  /* the levelling subtracts the mean of the cosine over the zone's 301
   * nodes (6..9 m from the nose, both ends): 1/301 */
  double m_ref = 0.0;
  for (int j = 0; j <= 300; ++j) m_ref += cos(TWO_PI * (6.0 + 0.01 * j)) / 301;
  double e_sim = 0.0, e_diff = 0.0, e_rms = 0.0, e_tr = 0.0;
  for (size_t k = 0; k < 3; ++k) {
    double dB = B_of(n[k]) - B_of(n[0]);
    XD_ASSERT_REL(sim->cycle[k], n[k], 1e-12);
    e_sim = fmax(e_sim, fabs(sim->nose_depth[k] - dB * (1.0 - m_ref)));
    e_diff = fmax(e_diff, fabs(sim->nose_depth_diff[k] -
                               0.1e-3 * (double)k * (1.0 - m_ref)));
    e_rms = fmax(e_rms, fabs(sim->rms[k] - 0.1e-3 * (double)k / sqrt(2.0)));
    if (k) e_tr = fmax(e_tr, fabs(sim->trough_diff[k]));
  }
  print_message("compare: simulated nose depth error %.3g m (growth %.3g m), "
                "nose difference error %.3g m, rms error %.3g m, trough "
                "difference %.3g m\n",
                e_sim, B_of(n[2]) - B_of(n[0]), e_diff, e_rms, e_tr);
  /* the band-pass's gain at 1 m is 1 within 1e-3: errors below 1e-3 of
   * the growth; the crest found within a tenth of dx */
  const double tol = 1e-3 * (B_of(n[2]) - B_of(n[0]));
  assert_true(e_sim <= tol && e_diff <= tol && e_rms <= tol);
  assert_true(e_tr <= 0.1 * DX);
  /* the wear apart (G2, G3): its band-passed growth is linear in the cycles
   * since the first campaign (zhat = wear_rate N, a linear filter), and the
   * settlement's part is the growth less it */
  double e_lin = 0.0, e_part = 0.0;
  const double w2 = sim->wear_nose_depth[2];
  for (size_t k = 0; k < 3; ++k) {
    e_lin = fmax(e_lin, fabs(sim->wear_nose_depth[k] -
                             w2 * (n[k] - n[0]) / (n[2] - n[0])));
    e_part = fmax(e_part, fabs(sim->settlement_nose_depth[k] -
                               (c->nose_depth[k] - sim->wear_nose_depth[k])));
  }
  print_message("compare: wear at the nose %.3g m by %.3g cycles, "
                "non-linearity %.3g m, settlement part %.3g m\n",
                w2, n[2], e_lin, e_part);
  assert_true(fabs(w2) > 0.0);
  assert_true(e_lin <= 1e-9 * fabs(w2) && e_part == 0.0);
  rc = xd_campaign_write(DIR "/camp_cmp.h5", c, "test", &err);
  if (rc != XD_OK) fail_msg("%s", err.msg);
  xd_campaign_destroy(&c);
  /* a campaign beyond the run's 2e6 cycles (45 Mt) */
  s[2].tonnage = 50e9;
  write_traj(paths[2], &s[2]);
  rc = xd_campaign_build(pp, 3, &p, &c, &err);
  assert_int_equal(rc, XD_OK);
  assert_int_equal(xd_campaign_compare(c, DIR "/life.h5", &err), XD_ERR_INPUT);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "life.h5"));
  assert_non_null(strstr(err.msg, "50 Mt"));
  assert_null(c->sim);
  xd_campaign_destroy(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_growth_recovered),
      cmocka_unit_test(test_intensities),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_runs_averaged),
      cmocka_unit_test(test_compare),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
