/* crossdyn tests: the settlement model (src/settlement), eq. (40)-(50),
 * model-notes K1-K8, L1-L7. Every expected value is computed here by hand
 * from the paper's formulas (or a closed form), never read back from the
 * code. */
#include <math.h>
#include <stdlib.h>

#include "crossdyn/settlement.h"
#include "xd_test_util.h"

/* Tables 3-4 in SI, written out by hand; k_B0 the paper-consistent preset
 * (K6: 3 x 0.016 kN/mm^2). */
#define K_B0 4.8e7   /* N/m^2 */
#define S_T0 0.015   /* m */
#define KAPPA_0 2e-3 /* 1/m (2e-6 1/mm) */
#define C_P1 1.6e-7  /* m^2/N (0.16 mm^2/N) */
#define C_P2 (-3e-6) /* per cycle */

static xd_settlement_params paper_sp(double ell) {
  xd_settlement_params sp;
  memset(&sp, 0, sizeof sp);
  sp.ballast_stiffness = K_B0;
  sp.settlement_limit = S_T0;
  sp.curvature_limit = KAPPA_0;
  sp.plastic_constant = C_P1;
  sp.viscoplastic_constant = C_P2;
  sp.curvature_length = ell;
  sp.window_margin = 1.0;
  sp.axle_load = 22500.0;
  return sp;
}

static xd_settlement *make_state(const xd_settlement_params *sp, size_t n,
                                 double dx, double x_a, double x_b) {
  xd_error err;
  xd_error_clear(&err);
  xd_settlement *st = NULL;
  int rc = xd_settlement_create(sp, n, dx, x_a, x_b, &st, &err);
  if (rc != XD_OK) fail_msg("create: %s", err.msg);
  return st;
}

static void update_ok(xd_settlement *st, const double *q, double c) {
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_settlement_update(st, q, xd_settlement_num_nodes(st), c, &err);
  if (rc != XD_OK) fail_msg("update: %s", err.msg);
}

/* (45), (41): H is the running maximum; a lower load changes nothing
 * plastic, a higher one ratchets up; per node. */
static void test_ratchet(void **state) {
  (void)state;
  xd_settlement_params sp = paper_sp(0.1);
  size_t n = 301;
  xd_settlement *st = make_state(&sp, n, 0.01, 0.0, 3.0);
  double *q = calloc(n, sizeof *q);
  assert_non_null(q);
  for (size_t p = 0; p < n; ++p)
    q[p] = 3.0e4 + 1.0e4 * sin((double)p * 0.05);
  update_ok(st, q, 1.0);
  const double *H = xd_settlement_history(st);
  const double *s1 = xd_settlement_plastic(st);
  for (size_t p = 0; p < n; ++p) {
    XD_ASSERT_REL(H[p], q[p], 1e-15);
    XD_ASSERT_REL(s1[p], C_P1 * q[p], 1e-14);
  }
  /* a lower load: H and s_T1 unchanged, exactly */
  double *q_low = calloc(n, sizeof *q_low), *q_hi = calloc(n, sizeof *q_hi);
  assert_non_null(q_low);
  assert_non_null(q_hi);
  for (size_t p = 0; p < n; ++p)
    q_low[p] = 0.5 * q[p];
  update_ok(st, q_low, 2.0);
  for (size_t p = 0; p < n; ++p) {
    assert_true(H[p] == q[p]);
    XD_ASSERT_REL(s1[p], C_P1 * q[p], 1e-14);
  }
  /* higher on even nodes only: those ratchet, odd nodes keep theirs */
  for (size_t p = 0; p < n; ++p)
    q_hi[p] = (p % 2 ? 0.9 : 1.2) * q[p];
  update_ok(st, q_hi, 3.0);
  for (size_t p = 0; p < n; ++p) {
    double expect = p % 2 ? q[p] : 1.2 * q[p];
    XD_ASSERT_REL(H[p], expect, 1e-15);
    XD_ASSERT_REL(s1[p], C_P1 * expect, 1e-14);
  }
  /* negative support load (uplift) never enters: H starts at 0, (48) */
  xd_settlement *st2 = make_state(&sp, n, 0.01, 0.0, 3.0);
  for (size_t p = 0; p < n; ++p)
    q_low[p] = -1.0e4;
  update_ok(st2, q_low, 1.0);
  for (size_t p = 0; p < n; ++p)
    assert_true(xd_settlement_total(st2)[p] == 0.0);
  xd_settlement_destroy(&st2);
  free(q);
  free(q_low);
  free(q_hi);
  xd_settlement_destroy(&st);
  assert_null(st);
}

/* (42)/(46) and (43): saturation at s_T1/3, the closed form at finite c,
 * and the state against the same formula written out here. */
static void test_viscoplastic(void **state) {
  (void)state;
  xd_settlement_params sp = paper_sp(0.1);
  double q = 3.0e4, s_T1 = C_P1 * q;
  /* c -> inf: exp(-3e-6 * 1e9) = exp(-3000) = 0 */
  XD_ASSERT_REL(xd_settlement_closed_form(&sp, q, 1e9), s_T1 * 4.0 / 3.0,
                1e-15);
  /* c = 1/|c_P2|: 1 + (1 - e^-1)/3 */
  double c1 = 1.0 / 3e-6;
  XD_ASSERT_REL(xd_settlement_closed_form(&sp, q, c1),
                s_T1 * (1.0 + (1.0 - exp(-1.0)) / 3.0), 1e-13);
  /* c = 0: plastic only */
  XD_ASSERT_REL(xd_settlement_closed_form(&sp, q, 0.0), s_T1, 1e-15);
  /* c = 1: s_T2/s_T1 = -c_P2/3 (1 + c_P2/2 + c_P2^2/6) to 1e-18, Taylor */
  double r = (xd_settlement_closed_form(&sp, q, 1.0) - s_T1) / s_T1;
  XD_ASSERT_REL(r, 1e-6 * (1.0 - 1.5e-6 + 1.5e-12), 1e-9);
  assert_true(xd_settlement_closed_form(&sp, -q, 1e6) == 0.0);
  /* the state: s_T2 and s after an update at c = 2e6 (Table 4's scale) */
  size_t n = 101;
  xd_settlement *st = make_state(&sp, n, 0.01, 0.0, 1.0);
  double *qv = calloc(n, sizeof *qv);
  assert_non_null(qv);
  for (size_t p = 0; p < n; ++p)
    qv[p] = q;
  update_ok(st, qv, 2e6);
  double f = (1.0 - exp(-3e-6 * 2e6)) / 3.0; /* (1 - e^-6)/3 */
  for (size_t p = 0; p < n; ++p) {
    XD_ASSERT_REL(xd_settlement_viscoplastic(st)[p], f * s_T1, 1e-13);
    XD_ASSERT_REL(xd_settlement_total(st)[p], (1.0 + f) * s_T1, 1e-13);
  }
  assert_true(xd_settlement_cycles(st) == 2e6);
  free(qv);
  xd_settlement_destroy(&st);
}

/* (49)/(50): k_B0/3 exactly for the new track; hand values; clamps K5. */
static void test_stiffness(void **state) {
  (void)state;
  xd_settlement_params sp = paper_sp(0.1);
  assert_true(xd_settlement_stiffness_of(&sp, 0.0, 0.0) == K_B0 / 3.0);
  xd_settlement *st = make_state(&sp, 101, 0.01, 0.0, 1.0);
  for (size_t p = 0; p < 101; ++p)
    assert_true(xd_settlement_stiffness(st)[p] == K_B0 / 3.0); /* (50) */
  xd_settlement_destroy(&st);
  /* s = s_T0/2, kappa = kappa_0/2: (1/2)/(2 + 1/2) = 1/5 */
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 7.5e-3, 1e-3), 0.2 * K_B0,
                1e-14);
  /* s = 3 mm (1 - s/s_T0 = 0.8), kappa = 5e-4 (1 - kappa/kappa_0 = 0.75) */
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 3e-3, 5e-4), 0.75 / 2.8 * K_B0,
                1e-14);
  /* homogeneous settlement stiffens (K2): 1/(2 + 0.8) > 1/3 */
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 3e-3, 0.0), K_B0 / 2.8, 1e-14);
  /* clamps: s >= s_T0 -> 1 - s/s_T0 = 0 -> k_B0/2, never k_B0 */
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, S_T0, 0.0), 0.5 * K_B0, 1e-15);
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 2.0 * S_T0, 0.0), 0.5 * K_B0,
                1e-15);
  /* kappa >= kappa_0: a void, exactly 0 (not negative) */
  assert_true(xd_settlement_stiffness_of(&sp, 3e-3, KAPPA_0) == 0.0);
  assert_true(xd_settlement_stiffness_of(&sp, 3e-3, 3.0 * KAPPA_0) == 0.0);
  /* convex curvature stiffens but stays below (35): k_B0/2 */
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 0.0, -0.2 * KAPPA_0),
                1.2 / 3.0 * K_B0, 1e-14);
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 0.0, -KAPPA_0), 0.5 * K_B0,
                1e-15);
  XD_ASSERT_REL(xd_settlement_stiffness_of(&sp, 1e-2, -5.0 * KAPPA_0),
                0.5 * K_B0, 1e-15);
}

/* A Gaussian trough s = A exp(-xi^2/2), xi = (x - x0)/sigma, on n nodes. */
static double *gaussian(size_t n, double dx, double A, double x0,
                        double sigma) {
  double *s = calloc(n, sizeof *s);
  assert_non_null(s);
  for (size_t p = 0; p < n; ++p) {
    double xi = ((double)p * dx - x0) / sigma;
    s[p] = A * exp(-0.5 * xi * xi);
  }
  return s;
}
static double gaussian_kappa(double x, double A, double x0, double sigma) {
  double xi = (x - x0) / sigma; /* -s'' */
  return A / (sigma * sigma) * (1.0 - xi * xi) * exp(-0.5 * xi * xi);
}

/* K7: a smooth trough of width sigma = 3 m >> ell = 0.6 m against its
 * analytic -s''. The local quadratic fit's leading bias is
 * ell^2 s''''/12 * (m0 m6 - m2 m4)/(m0 m4 - m2^2) = 0.0385 ell^2 s'''' for
 * the triweight; at the centre that is 0.115 (ell/sigma)^2 = 0.46 % of the
 * peak curvature: tolerance 1 % of the peak everywhere. */
static void test_curvature_gaussian(void **state) {
  (void)state;
  double dx = 0.01, A = 0.01, x0 = 15.0, sigma = 3.0, ell = 0.6;
  size_t n = 3001;
  double *s = gaussian(n, dx, A, x0, sigma);
  double *kappa = calloc(n, sizeof *kappa);
  assert_non_null(kappa);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(
      xd_settlement_curvature_of(n, dx, s, 0, n - 1, ell, kappa, &err), XD_OK);
  double peak = A / (sigma * sigma), worst = 0.0;
  for (size_t p = 0; p < n; ++p) {
    double e = fabs(kappa[p] - gaussian_kappa((double)p * dx, A, x0, sigma));
    worst = fmax(worst, e);
  }
  if (!(worst <= 0.01 * peak))
    fail_msg("Gaussian trough: max |kappa - (-s'')| = %.3e > 1%% of %.3e",
             worst, peak);
  /* the centre is concave: positive kappa (K3 sign), and within the
   * leading-order bias 0.115 (ell/sigma)^2 to 20 % */
  double bias = (peak - kappa[1500]) / peak;
  XD_ASSERT_REL(bias, 0.1154 * (ell / sigma) * (ell / sigma), 0.2);
  free(s);
  free(kappa);
}

/* K7/K8: the fit is exact for a parabola up to the window edges, and reads
 * nothing outside the window (NaN there). */
static void test_curvature_parabola_edges(void **state) {
  (void)state;
  double dx = 0.01, ell = 0.6, alpha = -3e-4; /* s = alpha (x - 7)^2 + ... */
  size_t n = 1501, i_a = 200, i_b = 1200;
  double *s = calloc(n, sizeof *s), *kappa = calloc(n, sizeof *kappa);
  assert_non_null(s);
  assert_non_null(kappa);
  for (size_t p = 0; p < n; ++p) {
    double x = (double)p * dx;
    s[p] = (p < i_a || p > i_b)
               ? NAN
               : alpha * (x - 7.0) * (x - 7.0) + 1e-4 * x + 2e-3;
  }
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(
      xd_settlement_curvature_of(n, dx, s, i_a, i_b, ell, kappa, &err), XD_OK);
  for (size_t p = 0; p < n; ++p)
    XD_ASSERT_REL(kappa[p], -2.0 * alpha, 1e-8);
  free(s);
  free(kappa);
}

/* K7: grid independence. The same trough (sigma = 1 m, close to ell so that
 * the smoothing is strong) at dx = 20, 10, 5 mm gives the same kappa at the
 * common points within 1e-3 of the peak, converging at order 4; grid-scale
 * ripple eps (-1)^p, whose
 * raw second difference 4 eps/dx^2 exceeds kappa_0 by far, moves the smoothed
 * kappa by less than 1 % of kappa_0. */
static void test_curvature_grid_independence(void **state) {
  (void)state;
  double A = 5e-3, x0 = 6.0, sigma = 1.0, ell = 0.6, L = 12.0;
  double eps = 5e-6, dxs[3] = {0.02, 0.01, 0.005};
  double *k_ref = NULL; /* at dx = 20 mm nodes */
  size_t n_ref = 0;
  double diff[3] = {0.0, 0.0, 0.0}, kc[3];
  for (int g = 0; g < 3; ++g) {
    double dx = dxs[g];
    size_t n = (size_t)lround(L / dx) + 1;
    double *s = gaussian(n, dx, A, x0, sigma);
    double *k = calloc(n, sizeof *k), *kr = calloc(n, sizeof *kr);
    assert_non_null(k);
    assert_non_null(kr);
    xd_error err;
    xd_error_clear(&err);
    assert_int_equal(
        xd_settlement_curvature_of(n, dx, s, 0, n - 1, ell, k, &err), XD_OK);
    for (size_t p = 0; p < n; ++p)
      s[p] += (p % 2 ? -eps : eps);
    assert_int_equal(
        xd_settlement_curvature_of(n, dx, s, 0, n - 1, ell, kr, &err), XD_OK);
    double raw = fabs(s[n / 2 - 1] - 2.0 * s[n / 2] + s[n / 2 + 1]) / (dx * dx);
    assert_true(raw > 10.0 * KAPPA_0); /* what K7 warns about */
    kc[g] = k[(size_t)lround(x0 / dx)];
    size_t stride = (size_t)lround(0.02 / dx);
    if (g == 0) {
      n_ref = n;
      k_ref = k;
      k = NULL;
    } else {
      for (size_t p = 0; p < n_ref; ++p)
        diff[g] = fmax(diff[g], fabs(k[p * stride] - k_ref[p]));
    }
    double ripple = 0.0;
    for (size_t p = 0; p < n; ++p)
      ripple = fmax(ripple, fabs(kr[p] - (g == 0 ? k_ref[p] : k[p])));
    if (!(ripple < 0.01 * KAPPA_0))
      fail_msg("dx = %g m: ripple moves kappa by %.3e >= 1%% of kappa_0", dx,
               ripple);
    free(s);
    free(k);
    free(kr);
  }
  double peak = A / (sigma * sigma);
  /* observed order at the centre: the weighted sums are quadratures of
   * integrands that vanish with two derivatives at |u| = 1, O(dx^4) */
  double order = log(fabs(kc[0] - kc[1]) / fabs(kc[1] - kc[2])) / log(2.0);
  if (!(order > 3.5 && order < 4.5))
    fail_msg("observed order of kappa(x0) in dx: %.3f, expected 4", order);
  if (!(diff[1] <= 1e-3 * peak && diff[2] <= 1e-3 * peak))
    fail_msg("kappa changes with dx: %.3e (10 mm), %.3e (5 mm) vs 20 mm; "
             "peak %.3e",
             diff[1], diff[2], peak);
  free(k_ref);
}

/* The static envelope of a wheel P run from x_s to x_e over a Winkler beam
 * (Hetenyi, anchor 1): k w(0) inside the run, k w(d) at distance d outside. */
static double envelope(double x, double x_s, double x_e, double P, double k,
                       double EI) {
  double d = x < x_s ? x_s - x : (x > x_e ? x - x_e : 0.0);
  return k * xd_hetenyi_w(P, k, EI, d);
}

static xd_params k8_params(void) {
  xd_params p = xd_paper_params(30.0, 0.01, 100.0 / 3.6);
  p.settlement = paper_sp(0.6);
  p.track.bed_stiffness = K_B0 / 3.0;
  return p;
}

/* K8: a straight track under a uniform wheel run keeps uniform s and k_T
 * over the evaluated window; without the window the lead-in ramp would
 * soften (even void) the track. */
static void test_straight_track_window(void **state) {
  (void)state;
  xd_params p = k8_params();
  double k = K_B0 / 3.0, EI = XD_T1_EI, P = XD_T1_F0;
  double x_s = p.vehicle.x_start, x_e = p.vehicle.x_end;
  /* the window: [x_s + 1/beta, x_e - 1/beta], 1/beta = (4 EI/k)^(1/4) */
  double L_i = pow(4.0 * EI / k, 0.25);
  XD_ASSERT_REL(xd_settlement_influence_length(&p.settlement, EI), L_i, 1e-14);
  double x_a, x_b;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_settlement_window(&p, &x_a, &x_b, &err), XD_OK);
  XD_ASSERT_REL(x_a, x_s + L_i, 1e-14);
  XD_ASSERT_REL(x_b, x_e - L_i, 1e-14);
  xd_settlement *st = NULL;
  assert_int_equal(xd_settlement_create_from_params(&p, &st, &err), XD_OK);
  size_t n = xd_settlement_num_nodes(st), i_a, i_b;
  assert_int_equal(n, 3001);
  xd_settlement_window_nodes(st, &i_a, &i_b);
  assert_int_equal(i_a, (size_t)ceil(x_a / 0.01));
  assert_int_equal(i_b, (size_t)floor(x_b / 0.01));
  double *q = calloc(n, sizeof *q);
  assert_non_null(q);
  for (size_t j = 0; j < n; ++j)
    q[j] = envelope((double)j * 0.01, x_s, x_e, P, k, EI);
  double c = 1e6;
  update_ok(st, q, c);
  double q_0 = P * xd_hetenyi_beta(k, EI) / 2.0; /* k w(0) = P beta/2 */
  double s_0 = C_P1 * q_0 * (1.0 + (1.0 - exp(-3.0)) / 3.0);
  double k_0 = K_B0 / (2.0 + (1.0 - s_0 / S_T0));
  const double *s = xd_settlement_total(st), *kap = xd_settlement_curvature(st);
  const double *kT = xd_settlement_stiffness(st);
  for (size_t j = i_a; j <= i_b; ++j) {
    XD_ASSERT_REL(s[j], s_0, 1e-12);
    XD_ASSERT_CLOSE(kap[j], 0.0, 1e-9 * KAPPA_0);
  }
  for (size_t j = 0; j < n; ++j)
    XD_ASSERT_REL(kT[j], k_0, 1e-9); /* held */
  /* the ramp: just outside the run -s'' = -c s_0 w''(0+)/w(0) = 2 beta^2 s_0
   * exceeds kappa_0 (a void) in the raw second difference ... */
  size_t j0 = (size_t)lround(x_s / 0.01) - 2;
  double raw = -(s[j0 - 1] - 2.0 * s[j0] + s[j0 + 1]) / (0.01 * 0.01);
  double beta = xd_hetenyi_beta(k, EI);
  XD_ASSERT_REL(raw, 2.0 * beta * beta * s_0, 0.05);
  assert_true(raw > KAPPA_0);
  /* ... and the smoothed curvature evaluated over the whole beam still
   * softens the run's ends by more than 30 % */
  double *kw = calloc(n, sizeof *kw);
  assert_non_null(kw);
  assert_int_equal(
      xd_settlement_curvature_of(n, 0.01, s, 0, n - 1, 0.6, kw, &err), XD_OK);
  double worst = 0.0;
  for (size_t j = (size_t)lround(x_s / 0.01); j < i_a; ++j)
    worst = fmax(worst, kw[j]);
  if (!(worst > 0.3 * KAPPA_0))
    fail_msg("expected the unwindowed ramp to soften: max kappa %.3e", worst);
  free(kw);
  free(q);
  xd_settlement_destroy(&st);
}

/* K5: a void (k_T = 0) from a deep narrow trough stays allowed: the beam
 * written by xd_settlement_apply still solves (bending + boundaries). */
static void test_void_and_apply(void **state) {
  (void)state;
  xd_params p = k8_params();
  p.settlement.curvature_length = 0.3;
  xd_error err;
  xd_error_clear(&err);
  xd_settlement *st = NULL;
  assert_int_equal(xd_settlement_create_from_params(&p, &st, &err), XD_OK);
  size_t n = xd_settlement_num_nodes(st);
  /* s = c_P1 q at c = 0: a trough 5 mm deep, sigma = 0.5 m at x = 15 m */
  double *s = gaussian(n, 0.01, 5e-3, 15.0, 0.5);
  for (size_t j = 0; j < n; ++j)
    s[j] /= C_P1;
  update_ok(st, s, 0.0);
  const double *kT = xd_settlement_stiffness(st);
  assert_true(kT[1500] == 0.0);
  xd_beam *beam = NULL;
  assert_int_equal(xd_beam_create_from_params(&p.track, &beam, &err), XD_OK);
  assert_int_equal(xd_settlement_apply(st, beam, &err), XD_OK);
  assert_memory_equal(xd_beam_stiffness_c(beam), kT, n * sizeof(double));
  size_t node = 1500;
  double w = 1.0, *z = calloc(n, sizeof *z);
  assert_non_null(z);
  assert_int_equal(xd_beam_static(beam, 1, &node, &w, XD_T1_F0, z, &err),
                   XD_OK);
  /* softer than the intact bed (Hetenyi at k_B0/3), and finite */
  assert_true(isfinite(z[1500]));
  assert_true(z[1500] > xd_hetenyi_w(XD_T1_F0, K_B0 / 3.0, XD_T1_EI, 0.0));
  /* a state of another grid is refused */
  xd_settlement *other = make_state(&p.settlement, 101, 0.01, 0.0, 1.0);
  assert_int_equal(xd_settlement_apply(other, beam, &err), XD_ERR_INPUT);
  /* copy restores a saved state */
  assert_int_equal(xd_settlement_copy(other, st, &err), XD_ERR_INPUT);
  xd_settlement *saved = NULL;
  assert_int_equal(xd_settlement_create_from_params(&p, &saved, &err), XD_OK);
  assert_int_equal(xd_settlement_copy(saved, st, &err), XD_OK);
  for (size_t j = 0; j < n; ++j)
    s[j] *= 2.0;
  update_ok(st, s, 10.0);
  assert_int_equal(xd_settlement_copy(st, saved, &err), XD_OK);
  assert_true(xd_settlement_stiffness(st)[1500] == 0.0);
  XD_ASSERT_REL(xd_settlement_total(st)[1500], 5e-3, 1e-12);
  /* bad updates */
  s[7] = NAN;
  xd_error_clear(&err);
  assert_int_equal(xd_settlement_update(st, s, n, 1.0, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "node 7"));
  assert_int_equal(xd_settlement_update(st, s, n - 1, 1.0, &err), XD_ERR_INPUT);
  s[7] = 0.0;
  assert_int_equal(xd_settlement_update(st, s, n, -1.0, &err), XD_ERR_INPUT);
  free(z);
  free(s);
  xd_beam_destroy(&beam);
  xd_settlement_destroy(&other);
  xd_settlement_destroy(&saved);
  xd_settlement_destroy(&st);
}

/* L6: one cycle is one axle passage. 1e4 axles of 22.5 t = 0.225 Mt (the
 * paper's "10 thousand axles (0.15 Mt)" implies 15 t axles). */
static void test_tonnage(void **state) {
  (void)state;
  xd_settlement_params sp = paper_sp(0.6);
  XD_ASSERT_REL(xd_settlement_tonnage(&sp, 1e4), 0.225, 1e-15);
  XD_ASSERT_REL(xd_settlement_tonnage(&sp, 2e6), 45.0, 1e-15);
  sp.axle_load = 15000.0;
  XD_ASSERT_REL(xd_settlement_tonnage(&sp, 1e4), 0.15, 1e-15);
}

/* The case keys: defaults in SI, ranges refused with the key named. */
static xd_case *default_case(void) {
  xd_case *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_load_file(XD_PAPER_CASE, &c, &err), XD_OK);
  return c;
}

static void expect_refused(const char *assignment, const char *needle) {
  xd_case *c = default_case();
  xd_error err;
  xd_error_clear(&err);
  xd_params p;
  int rc = xd_case_set(c, assignment, &err);
  if (rc == XD_OK) rc = xd_case_resolve(c, &p, NULL, &err);
  if (rc != XD_ERR_INPUT) fail_msg("'%s' was accepted", assignment);
  if (!strstr(err.msg, needle))
    fail_msg("'%s': message lacks '%s': %s", assignment, needle, err.msg);
  xd_case_destroy(&c);
}

static void test_case_keys(void **state) {
  (void)state;
  xd_case *c = default_case();
  xd_error err;
  xd_error_clear(&err);
  xd_params p;
  assert_int_equal(xd_case_resolve(c, &p, NULL, &err), XD_OK);
  XD_ASSERT_REL(p.settlement.ballast_stiffness, 4.8e7, 1e-12);
  XD_ASSERT_REL(p.settlement.settlement_limit, 0.015, 1e-12);
  XD_ASSERT_REL(p.settlement.curvature_limit, 2e-3, 1e-12);
  XD_ASSERT_REL(p.settlement.plastic_constant, 1.6e-7, 1e-12);
  XD_ASSERT_REL(p.settlement.viscoplastic_constant, -3e-6, 1e-12);
  /* 4 m, not model-notes K7's 0.6 m: docs/longterm.md, loop stability */
  XD_ASSERT_REL(p.settlement.curvature_length, 4.0, 1e-12);
  XD_ASSERT_REL(p.settlement.window_margin, 1.0, 1e-12);
  XD_ASSERT_REL(p.settlement.axle_load, 22500.0, 1e-12);
  assert_int_equal(p.settlement.settlement_in_geometry,
                   XD_SETTLEMENT_GEOMETRY_OFF);
  XD_ASSERT_CLOSE(p.longterm.cycles, 0.0, 0.0); /* default: a single pass */
  assert_int_equal(p.longterm.cycle_jump, XD_CYCLE_JUMP_SETTLED);
  XD_ASSERT_REL(p.longterm.tolerance, 1e-2, 1e-12);
  assert_int_equal(p.longterm.snapshots, 40);
  /* the paper-consistent preset: the new track is the case's bed (K6) */
  XD_ASSERT_REL(p.settlement.ballast_stiffness / 3.0, p.track.bed_stiffness,
                1e-12);
  /* units convert: the paper-literal k_B0 and a curvature in 1/km */
  assert_int_equal(
      xd_case_set(c, "settlement.ballast_stiffness=0.012 kN/mm^2", &err),
      XD_OK);
  assert_int_equal(xd_case_set(c, "settlement.curvature_limit=3 1/km", &err),
                   XD_OK);
  assert_int_equal(xd_case_set(c, "settlement.settlement_in_geometry=on", &err),
                   XD_OK);
  assert_int_equal(xd_case_set(c, "longterm.cycle_jump=off", &err), XD_OK);
  assert_int_equal(xd_case_resolve(c, &p, NULL, &err), XD_OK);
  XD_ASSERT_REL(p.settlement.ballast_stiffness, 1.2e7, 1e-12);
  XD_ASSERT_REL(p.settlement.curvature_limit, 3e-3, 1e-12);
  assert_int_equal(p.settlement.settlement_in_geometry,
                   XD_SETTLEMENT_GEOMETRY_ON);
  assert_int_equal(p.longterm.cycle_jump, XD_CYCLE_JUMP_OFF);
  xd_case_destroy(&c);
  expect_refused("settlement.settlement_limit=-5 mm", "settlement_limit");
  /* the paper's misprint "2e-6 mm" for a curvature: reciprocal, refused */
  expect_refused("settlement.curvature_limit=2e-6 mm", "curvature_limit");
  expect_refused("settlement.settlement_limit=5", "settlement_limit");
  expect_refused("settlement.plastic_constant=0.16 mm^2/kN*s",
                 "plastic_constant");
  expect_refused("settlement.viscoplastic_constant=3e-6",
                 "viscoplastic_constant");
  expect_refused("settlement.curvature_length=0 m", "curvature_length");
  expect_refused("settlement.settlement_in_geometry=yes",
                 "settlement_in_geometry");
  expect_refused("longterm.snapshots=0", "snapshots");
  expect_refused("longterm.cycle_jump=fast", "cycle_jump");
  expect_refused("settlement.settlment_limit=5 mm", "settlement_limit");
}

/* The window check across keys, at the module (the resolver does not know
 * it): a run too short for the window is refused naming the keys. */
static void test_window_refused(void **state) {
  (void)state;
  xd_case *c = default_case();
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_set(c, "vehicle.x_end=8 m", &err), XD_OK);
  xd_params p;
  assert_int_equal(xd_case_resolve(c, &p, NULL, &err), XD_OK);
  xd_settlement *st = NULL;
  assert_int_equal(xd_settlement_create_from_params(&p, &st, &err),
                   XD_ERR_INPUT);
  assert_null(st);
  assert_non_null(strstr(err.msg, "window_margin"));
  assert_non_null(strstr(err.msg, "x_end"));
  /* dx too coarse for the fit */
  xd_settlement_params sp = paper_sp(0.6);
  xd_error_clear(&err);
  assert_int_equal(xd_settlement_create(&sp, 101, 0.4, 0.0, 40.0, &st, &err),
                   XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "curvature_length"));
  sp.settlement_limit = -1.0;
  xd_error_clear(&err);
  assert_int_equal(xd_settlement_create(&sp, 101, 0.01, 0.0, 1.0, &st, &err),
                   XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "settlement_limit"));
  xd_case_destroy(&c);
}

/* The loop-stability transfer functions (docs/longterm.md) against
 * independent truths: F(z) against the library's own curvature operator
 * applied to a sampled cosine (a different code path: discrete sums, not
 * quadrature), T at the limits (Hetenyi: q_max = P beta/2 grows like
 * k^(1/4); a short ripple passes unchanged), and the gain's 1/ell^2 law
 * where T is flat. */
static void test_loop_stability(void **state) {
  (void)state;
  const double dx = 1e-3, ell = 1.0;
  const size_t n = 4001; /* 4 m, centre node 2000 */
  double *s = calloc(n, sizeof *s), *kap = calloc(n, sizeof *kap);
  assert_non_null(s);
  assert_non_null(kap);
  const double zs[] = {0.5, 2.0, 4.0, 6.0, 9.0};
  for (size_t m = 0; m < sizeof zs / sizeof zs[0]; ++m) {
    double k = zs[m] / ell;
    for (size_t i = 0; i < n; ++i) s[i] = cos(k * ((double)i - 2000.0) * dx);
    assert_int_equal(
        xd_settlement_curvature_of(n, dx, s, 0, n - 1, ell, kap, NULL), XD_OK);
    double F_disc = kap[2000] / (k * k), F = xd_settlement_curvature_transfer(zs[m]);
    print_message("z = %.1f: F = %.6f (quadrature), %.6f (curvature_of)\n",
                  zs[m], F, F_disc);
    XD_ASSERT_CLOSE(F, F_disc, 1e-4);
  }
  XD_ASSERT_CLOSE(xd_settlement_curvature_transfer(1e-4), 1.0, 1e-9);
  free(s);
  free(kap);
  const double EI = 2.44e7, k = 1.6e7;
  XD_ASSERT_CLOSE(xd_settlement_load_transfer(1e-6, k, EI), 0.25, 1e-9);
  XD_ASSERT_CLOSE(xd_settlement_load_transfer(1e4, k, EI), 1.0, 1e-6);
  /* gain ~ 1/ell^2 while the peak wavelength is far below the beam's */
  xd_settlement_params sp = {0};
  sp.ballast_stiffness = 4.8e7;
  sp.settlement_limit = 0.015;
  sp.curvature_limit = 2e-3;
  sp.plastic_constant = 1.6e-7;
  sp.curvature_length = 0.05;
  xd_settlement_stability a, b;
  assert_int_equal(xd_settlement_loop_stability(&sp, EI, 1e5, &a, NULL), XD_OK);
  sp.curvature_length = 0.1;
  assert_int_equal(xd_settlement_loop_stability(&sp, EI, 1e5, &b, NULL), XD_OK);
  XD_ASSERT_REL(a.gain / b.gain, 4.0, 2e-2);
  XD_ASSERT_REL(a.curvature_length_min, b.curvature_length_min, 1e-6);
  /* the settled state: s0 = c_P1 P beta/2 with k from (49) at kappa = 0 */
  double beta = pow(a.stiffness / (4.0 * EI), 0.25);
  XD_ASSERT_REL(a.settlement, 1.6e-7 * 1e5 * beta / 2.0, 1e-9);
  XD_ASSERT_REL(a.stiffness, 4.8e7 / (3.0 - a.settlement / 0.015), 1e-9);
  assert_int_equal(xd_settlement_loop_stability(NULL, EI, 1e5, &a, NULL),
                   XD_ERR_INPUT);
}

/* M6, K7: on a graded mesh the curvature fit is exact for a parabola and,
 * for a Gaussian trough reaching into the ramp and the coarse zone, equals
 * the fit on a uniform fine grid (interpolated to the graded nodes) within
 * 1 % of the peak curvature: the fit does not depend on the grid. */
static void test_curvature_graded(void **state) {
  (void)state;
  xd_track_params t = {.length = 30.0, .dx = 0.01, .bending_stiffness = 1.0,
                       .mass_per_length = 1.0, .bed_stiffness = 1.0,
                       .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED,
                       .dx_max = 0.1, .fine_start = 14.0, .fine_end = 16.0,
                       .grading = 1.05};
  xd_beam *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create_from_params(&t, &b, &err), XD_OK);
  const size_t n = xd_beam_num_nodes(b);
  const double *x = xd_beam_nodes(b), *r = xd_beam_row_weights(b);
  double *s = calloc(n, sizeof *s), *k = calloc(n, sizeof *k);
  assert_non_null(s);
  assert_non_null(k);
  const double ell = 1.0, A = 0.01, x0 = 15.0, sg = 3.0;
  for (size_t p = 0; p < n; ++p) s[p] = 2e-4 * (x[p] - 9.0) * (x[p] - 9.0);
  assert_int_equal(
      xd_settlement_curvature_on(n, x, r, s, 0, n - 1, ell, k, &err), XD_OK);
  for (size_t p = 0; p < n; ++p) XD_ASSERT_REL(k[p], -4e-4, 1e-8);
  for (size_t p = 0; p < n; ++p)
    s[p] = A * exp(-0.5 * pow((x[p] - x0) / sg, 2));
  assert_int_equal(
      xd_settlement_curvature_on(n, x, r, s, 0, n - 1, ell, k, &err), XD_OK);
  const size_t nu = 3001;
  double *su = gaussian(nu, 0.01, A, x0, sg), *ku = calloc(nu, sizeof *ku);
  assert_non_null(ku);
  assert_int_equal(
      xd_settlement_curvature_of(nu, 0.01, su, 0, nu - 1, ell, ku, &err), XD_OK);
  double worst = 0.0, peak = A / (sg * sg);
  for (size_t p = 0; p < n; ++p) {
    double q = x[p] / 0.01, f = floor(q);
    size_t i = f >= (double)(nu - 1) ? nu - 2 : (size_t)f;
    double w = q - (double)i, kv = (1.0 - w) * ku[i] + w * ku[i + 1];
    worst = fmax(worst, fabs(k[p] - kv));
  }
  if (!(worst <= 0.01 * peak))
    fail_msg("graded vs uniform curvature: %.3e > 1%% of %.3e", worst, peak);
  free(s);
  free(k);
  free(su);
  free(ku);
  xd_beam_destroy(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ratchet),
      cmocka_unit_test(test_viscoplastic),
      cmocka_unit_test(test_stiffness),
      cmocka_unit_test(test_curvature_gaussian),
      cmocka_unit_test(test_curvature_graded),
      cmocka_unit_test(test_curvature_parabola_edges),
      cmocka_unit_test(test_curvature_grid_independence),
      cmocka_unit_test(test_straight_track_window),
      cmocka_unit_test(test_void_and_apply),
      cmocka_unit_test(test_tonnage),
      cmocka_unit_test(test_case_keys),
      cmocka_unit_test(test_window_refused),
      cmocka_unit_test(test_loop_stability),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
