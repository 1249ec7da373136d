/* Tests of the FD beam: the bending operator on polynomials, symmetry, and
 * the static deflection against Hetenyi (validation-anchors 1). */
#include <stdlib.h>
#include <string.h>

#include "beam/band_impl.h"
#include "xd_test_util.h"

static xd_beam *make_beam(size_t n, double dx, xd_boundary bc, double k) {
  xd_beam *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create(n, dx, bc, &b, &err), XD_OK);
  xd_beam_set_uniform(b, XD_T1_M, k, XD_T1_ETA, XD_T1_EI);
  return b;
}

/* The 5-point stencil (3) annihilates cubics and gives EI*24a on a x^4. */
static void test_bending_polynomials(void **state) {
  (void)state;
  const size_t n = 40;
  const double dx = 0.05, a = 3.0;
  xd_beam *b = make_beam(n, dx, XD_BOUNDARY_SIMPLY_SUPPORTED, 0.0);
  double z[41], out[41];
  for (size_t p = 0; p <= n; ++p) {
    double x = (double)p * dx - 0.7;
    z[p] = 2.0 - 1.5 * x + 0.7 * x * x - 4.0 * x * x * x;
  }
  xd_beam_apply_bending(b, z, out);
  for (size_t p = 2; p <= n - 2; ++p)
    XD_ASSERT_CLOSE(out[p] / XD_T1_EI, 0.0, 1e-6);
  for (size_t p = 0; p <= n; ++p) {
    double x = (double)p * dx - 0.7;
    z[p] = a * x * x * x * x + x * x * x;
  }
  xd_beam_apply_bending(b, z, out);
  for (size_t p = 2; p <= n - 2; ++p)
    XD_ASSERT_REL(out[p] / XD_T1_EI, 24.0 * a, 1e-7);
  xd_beam_destroy(&b);
  assert_null(b);
}

/* The banded K equals the operator applied to unit vectors (both
 * boundaries), is symmetric by construction, and has the ghost-node end
 * values 5 (simply supported) and 7 (clamped) times EI/dx^4 in row 1. */
static void test_stiffness_matches_operator(void **state) {
  (void)state;
  for (int bc = 0; bc < 2; ++bc) {
    const size_t n = 12, nn = n - 1;
    const double dx = 0.1, k = 2.0e6;
    xd_beam *b = make_beam(n, dx, (xd_boundary)bc, k);
    /* vary EI so that the variable-EI path is exercised */
    double *EI = xd_beam_ei(b);
    for (size_t p = 0; p <= n; ++p) EI[p] = XD_T1_EI * (1.0 + 0.1 * (double)p);
    double d0[11], d1[11], d2[11], z[13], out[13];
    assert_int_equal(xd_beam_stiffness_diagonals(b, d0, d1, d2, NULL), XD_OK);
    for (size_t c = 0; c < nn; ++c) {
      for (size_t p = 0; p <= n; ++p) z[p] = 0.0;
      z[c + 1] = 1.0;
      xd_beam_apply_bending(b, z, out);
      for (size_t r = 0; r < nn; ++r) {
        double kij = (r == c ? d0[r] - k : 0.0);
        size_t lo = r < c ? r : c, dist = r > c ? r - c : c - r;
        if (dist == 1) kij = d1[lo];
        if (dist == 2) kij = d2[lo];
        XD_ASSERT_CLOSE(out[r + 1], kij, 1e-6 * fabs(d0[0]));
      }
    }
    xd_beam_set_uniform(b, XD_T1_M, 0.0, XD_T1_ETA, XD_T1_EI);
    assert_int_equal(xd_beam_stiffness_diagonals(b, d0, d1, d2, NULL), XD_OK);
    XD_ASSERT_REL(d0[0] * pow(dx, 4) / XD_T1_EI, bc ? 7.0 : 5.0, 1e-12);
    XD_ASSERT_REL(d0[5] * pow(dx, 4) / XD_T1_EI, 6.0, 1e-12);
    xd_beam_destroy(&b);
  }
}

/* w0 under a nodal load on a long beam (beta L = 40) for three grids:
 * relative error below 0.5 % at dx = 1/(10 beta), observed order 2 +/- 0.1. */
static void test_static_hetenyi(void **state) {
  (void)state;
  const double beta = xd_hetenyi_beta(XD_T1_K, XD_T1_EI);
  const double w0 = XD_T1_F0 * beta / (2.0 * XD_T1_K); /* closed form */
  double e[3];
  for (int g = 0; g < 3; ++g) {
    const double dx = 1.0 / (10.0 * beta) / (double)(1 << g);
    const size_t n = (size_t)(400 << g), mid = n / 2, one = 1;
    xd_beam *b = make_beam(n, dx, XD_BOUNDARY_SIMPLY_SUPPORTED, XD_T1_K);
    double *z = calloc(n + 1, sizeof *z), w = 1.0;
    assert_non_null(z);
    assert_int_equal(xd_beam_static(b, one, &mid, &w, XD_T1_F0, z, NULL),
                     XD_OK);
    e[g] = fabs(z[mid] - w0) / w0;
    /* the profile: zero crossing at beta x = 3 pi / 4 (sign change there) */
    size_t p0 = mid + (size_t)floor(0.75 * 3.14159265358979 / (beta * dx));
    assert_true(z[p0 - 1] > 0.0 && z[p0 + 2] < 0.0);
    print_message("dx = %.5f m: w0 = %.6f mm, closed form %.6f mm, "
                  "relative error %.3e\n",
                  dx, 1e3 * z[mid], 1e3 * w0, e[g]);
    free(z);
    xd_beam_destroy(&b);
  }
  assert_true(e[0] < 5e-3);
  for (int g = 0; g < 2; ++g) {
    double order = log(e[g] / e[g + 1]) / log(2.0);
    print_message("observed order %.3f\n", order);
    assert_true(fabs(order - 2.0) <= 0.1);
  }
}

/* The rail's line over a settled bed (xd_beam_rest_line, L7 `rail`)
 * against the continuum: w = C + int k G(x - u) (s(u) - C) du with
 * Hetenyi's point-load line G(x) = beta/(2k) e^(-beta|x|) (cos beta|x| +
 * sin beta|x|) (validation-anchors 1), by a fine trapezoidal quadrature
 * that does not use the grid. A Gaussian trough of depth A and standard
 * deviation sigma = 1/beta on a uniform settlement C: within 1e-3 A at
 * dx = 1/(10 beta) (measured 2.3e-4), the error falling as dx^2; C alone is followed
 * exactly, and a trough much longer than 1/beta nearly so. */
static void test_rest_line(void **state) {
  (void)state;
  const double k = XD_T1_K, beta = xd_hetenyi_beta(k, XD_T1_EI);
  const double A = 2e-3, C = 5e-3, sig = 1.0 / beta;
  double e[2];
  for (int g = 0; g < 2; ++g) {
    const double dx = 1.0 / (10.0 * beta) / (double)(1 << g);
    const size_t n = (size_t)(600 << g), mid = n / 2;
    xd_beam *b = make_beam(n, dx, (xd_boundary)g, k);
    double *s = calloc(2 * (n + 1), sizeof *s), *w = s + n + 1;
    assert_non_null(s);
    for (size_t p = 0; p <= n; ++p)
      s[p] = C + A * exp(-0.5 * pow(((double)p - (double)mid) * dx / sig, 2));
    assert_int_equal(xd_beam_rest_line(b, s, w, NULL), XD_OK);
    assert_true(w[0] == s[0] && w[n] == s[n]);
    double err = 0.0;
    for (size_t p = mid - (size_t)(8.0 / (beta * dx)); p <= mid; p += 7) {
      double x = ((double)p - (double)mid) * dx, h = 1e-3 / beta, ref = C;
      for (double u = -12.0 / beta; u <= 12.0 / beta; u += h)
        ref += h * k * xd_hetenyi_w(1.0, k, XD_T1_EI, x - u) * A *
               exp(-0.5 * pow(u / sig, 2));
      err = fmax(err, fabs(w[p] - ref));
    }
    e[g] = err / A;
    print_message("dx = %.4f m: trough %.4f of its depth in the rail's "
                  "line, largest error %.2e of the depth\n",
                  dx, (w[mid] - C) / A, e[g]);
    /* far from the trough the uniform settlement is followed exactly */
    XD_ASSERT_REL(w[10], C, 1e-12);
    XD_ASSERT_REL(w[n - 10], C, 1e-12);
    free(s);
    xd_beam_destroy(&b);
  }
  assert_true(e[0] < 1e-3);
  assert_true(e[1] < 0.35 * e[0]); /* about dx^2 */
  /* a trough 20 / beta long is followed to within 1 % of its depth, and a
   * one-node bump is bridged: under 3 % of it reaches the rail */
  const double dx = 0.05;
  const size_t n = 2000, mid = 1000;
  xd_beam *b = make_beam(n, dx, XD_BOUNDARY_SIMPLY_SUPPORTED, k);
  double *s = calloc(2 * (n + 1), sizeof *s), *w = s + n + 1;
  assert_non_null(s);
  for (size_t p = 0; p <= n; ++p)
    s[p] = A * exp(-0.5 * pow(((double)p - (double)mid) * dx * beta / 20.0, 2));
  assert_int_equal(xd_beam_rest_line(b, s, w, NULL), XD_OK);
  assert_true(fabs(w[mid] - A) < 0.01 * A);
  memset(s, 0, (n + 1) * sizeof *s);
  s[mid] = A;
  assert_int_equal(xd_beam_rest_line(b, s, w, NULL), XD_OK);
  print_message("a one-node bump: %.4f of it in the rail's line\n",
                w[mid] / A);
  assert_true(w[mid] > 0.0 && w[mid] < 0.03 * A);
  free(s);
  xd_beam_destroy(&b);
}

/* Clamped and simply supported ends give the same w0 on a long beam. */
static void test_boundary_far_field(void **state) {
  (void)state;
  const double dx = 0.02;
  const size_t n = 2000, mid = 1000;
  double w = 1.0, z0 = 0.0;
  for (int bc = 0; bc < 2; ++bc) {
    xd_beam *b = make_beam(n, dx, (xd_boundary)bc, XD_T1_K);
    double *z = calloc(n + 1, sizeof *z);
    assert_non_null(z);
    assert_int_equal(xd_beam_static(b, 1, &mid, &w, XD_T1_F0, z, NULL), XD_OK);
    if (bc == 0) z0 = z[mid];
    else XD_ASSERT_REL(z[mid], z0, 1e-9);
    free(z);
    xd_beam_destroy(&b);
  }
}

static void test_grid_must_fit(void **state) {
  (void)state;
  xd_track_params t = {.length = 30.0, .dx = 0.007, .bending_stiffness = 1.0,
                       .mass_per_length = 1.0, .bed_stiffness = 1.0,
                       .bed_viscosity = 0.0};
  xd_beam *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create_from_params(&t, &b, &err), XD_ERR_INPUT);
  assert_null(b);
  assert_non_null(strstr(err.msg, "dx"));
  t.dx = 0.01;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create_from_params(&t, &b, &err), XD_OK);
  assert_int_equal(xd_beam_num_nodes(b), 3001);
  xd_beam_destroy(&b);
}

/* The specialised pentadiagonal substitution against LAPACK's dpbtrs and
 * against the residual A x - b (independent truth), for one and two
 * right-hand sides, on a diagonally dominant SPD matrix with varying
 * entries. */
static void test_band_solve(void **state) {
  (void)state;
  enum { N = 57 };
  double d0[N], d1[N], d2[N], b[N], x[N], y[N], u[N], v[N];
  for (size_t i = 0; i < N; ++i) {
    d0[i] = 7.0 + sin(1.3 * (double)i);
    d1[i] = -2.0 + 0.5 * cos(0.7 * (double)i);
    d2[i] = 0.8 + 0.3 * sin(2.1 * (double)i);
    b[i] = cos(0.37 * (double)i) + 0.1 * (double)i;
  }
  xd_band *A = NULL;
  assert_int_equal(xd_band_create(N, d0, d1, d2, &A, NULL), XD_OK);
  memcpy(x, b, sizeof b);
  memcpy(y, b, sizeof b);
  assert_int_equal(xd_band_solve(A, x, NULL), XD_OK);
  assert_int_equal(xd_band_solve_lapack(A, y, NULL), XD_OK);
  for (size_t i = 0; i < N; ++i) {
    u[i] = b[i];
    v[i] = (i == 20) ? 1.0 : 0.0;
  }
  assert_int_equal(xd_band_solve2(A, u, v, NULL), XD_OK);
  double worst = 0.0;
  for (size_t i = 0; i < N; ++i) {
    double r = d0[i] * x[i] - b[i];
    if (i >= 1) r += d1[i - 1] * x[i - 1];
    if (i >= 2) r += d2[i - 2] * x[i - 2];
    if (i + 1 < N) r += d1[i] * x[i + 1];
    if (i + 2 < N) r += d2[i] * x[i + 2];
    worst = fmax(worst, fabs(r));
    XD_ASSERT_CLOSE(x[i], y[i], 1e-13);
    XD_ASSERT_CLOSE(u[i], x[i], 0.0);
  }
  assert_true(worst < 1e-13);
  /* the second right-hand side: column 20 of A^-1 (A e = e_20) */
  double r20 = d0[20] * v[20] + d1[19] * v[19] + d2[18] * v[18] +
               d1[20] * v[21] + d2[20] * v[22];
  XD_ASSERT_CLOSE(r20, 1.0, 1e-13);
  xd_band_destroy(&A);
}

/* A graded track of Table 1 (fine zone f0..f1 at dx, up to dx_max). */
static xd_track_params graded(double L, double dx, double dx_max, double f0,
                              double f1, double grading) {
  xd_track_params t = {.length = L, .dx = dx, .bending_stiffness = XD_T1_EI,
                       .mass_per_length = XD_T1_M, .bed_stiffness = XD_T1_K,
                       .bed_viscosity = XD_T1_ETA,
                       .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED,
                       .dx_max = dx_max, .fine_start = f0, .fine_end = f1,
                       .grading = grading};
  return t;
}

/* M1, M2: the nodes run from 0 to L exactly, the fine zone holds the
 * uniform grid's nodes p dx, no cell exceeds dx_max, and neighbours differ
 * by at most `grading`, for gradings across the allowed range; halving dx,
 * dx_max and grading - 1 (the mapped refinement) about doubles the cells. */
static void test_graded_mesh_nodes(void **state) {
  (void)state;
  const double gr[4] = {1.01, 1.05, 1.2, 1.5};
  for (int g = 0; g < 4; ++g) {
    xd_track_params t = graded(150.0, 0.01, 0.1, 60.0, 90.0, gr[g]);
    double *x = NULL;
    size_t N = 0;
    xd_error err;
    xd_error_clear(&err);
    assert_int_equal(xd_track_mesh(&t, &x, &N, &err), XD_OK);
    assert_true(x[0] == 0.0 && x[N] == 150.0);
    double worst = 1.0, hmax = 0.0;
    size_t in_fine = 0;
    for (size_t p = 0; p < N; ++p) {
      double h = x[p + 1] - x[p];
      assert_true(h > 0.0);
      hmax = fmax(hmax, h);
      if (p + 1 < N) {
        double h1 = x[p + 2] - x[p + 1];
        worst = fmax(worst, fmax(h1 / h, h / h1));
      }
      if (x[p] >= 60.0 - 1e-12 && x[p] <= 90.0 + 1e-12) {
        ++in_fine;
        XD_ASSERT_REL(x[p], 0.01 * round(x[p] / 0.01), 1e-13);
        assert_true(fabs(h - 0.01) < 1e-9 || x[p] >= 90.0 - 1e-12);
      }
    }
    assert_int_equal(in_fine, 3001);
    if (!(worst <= gr[g] * (1.0 + 1e-9)))
      fail_msg("grading %g: neighbours differ by %.6f", gr[g], worst);
    assert_true(hmax <= 0.1 * (1.0 + 1e-12));
    if (g == 1) { /* the mapped refinement of M4 */
      xd_track_params h = graded(150.0, 0.005, 0.05, 60.0, 90.0, 1.025);
      double *y = NULL;
      size_t M = 0;
      assert_int_equal(xd_track_mesh(&h, &y, &M, &err), XD_OK);
      XD_ASSERT_REL((double)M, 2.0 * (double)N, 2e-3);
      free(y);
    }
    free(x);
  }
}

/* M3 against the continuum: for z = sin(n pi x / L) on a simply supported
 * graded beam, the discrete energies dx z^T K_b z and dx sum r_p m z_p^2
 * equal EI int z''^2 = EI (n pi/L)^4 L/2 and m L/2 to second order; a
 * uniform line load gives the closed-form deflection of the beam. */
static void test_graded_operator(void **state) {
  (void)state;
  xd_track_params t = graded(30.0, 0.01, 0.1, 10.0, 20.0, 1.05);
  t.bed_stiffness = 0.0;
  xd_beam *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create_from_params(&t, &b, &err), XD_OK);
  assert_false(xd_beam_is_uniform(b));
  const size_t nn = xd_beam_num_nodes(b), n = nn - 2;
  const double *x = xd_beam_nodes(b), *r = xd_beam_row_weights(b);
  double *z = calloc(nn, sizeof *z), *out = calloc(nn, sizeof *out);
  double *d = calloc(3 * n, sizeof *d);
  assert_non_null(z);
  assert_non_null(out);
  assert_non_null(d);
  const double L = 30.0, kw = 6.0 * 3.14159265358979323846 / L;
  for (size_t p = 0; p < nn; ++p) z[p] = sin(kw * x[p]);
  assert_int_equal(xd_beam_stiffness_diagonals(b, d, d + n, d + 2 * n, &err),
                   XD_OK);
  double Eb = 0.0, Em = 0.0;
  for (size_t i = 0; i < n; ++i) {
    double Kz = d[i] * z[i + 1];
    if (i >= 1) Kz += d[n + i - 1] * z[i];
    if (i >= 2) Kz += d[2 * n + i - 2] * z[i - 1];
    if (i + 1 < n) Kz += d[n + i] * z[i + 2];
    if (i + 2 < n) Kz += d[2 * n + i] * z[i + 3];
    Eb += z[i + 1] * Kz * 0.01;
    Em += r[i + 1] * XD_T1_M * z[i + 1] * z[i + 1] * 0.01;
  }
  XD_ASSERT_REL(Eb, XD_T1_EI * pow(kw, 4) * L / 2.0, 1e-3);
  XD_ASSERT_REL(Em, XD_T1_M * L / 2.0, 1e-4);
  /* a uniform line load q on the bed-less simply supported beam: the force
   * q ell_p on node p (row load q r_p, M3) against the closed form
   * w = q x (L^3 - 2 L x^2 + x^3) / (24 EI) */
  size_t *nodes = calloc(n, sizeof *nodes);
  double *w = calloc(n, sizeof *w), wmax = 0.0, worst = 0.0;
  assert_non_null(nodes);
  assert_non_null(w);
  const double q = 1e4;
  for (size_t i = 0; i < n; ++i) nodes[i] = i + 1, w[i] = q * r[i + 1] * 0.01;
  assert_int_equal(xd_beam_static(b, n, nodes, w, 1.0, z, &err), XD_OK);
  for (size_t p = 0; p < nn; ++p) {
    double X = x[p], wc = q * X * (pow(L, 3) - 2 * L * X * X + pow(X, 3)) /
                          (24.0 * XD_T1_EI);
    wmax = fmax(wmax, wc);
    worst = fmax(worst, fabs(z[p] - wc));
  }
  if (!(worst <= 1e-4 * wmax))
    fail_msg("uniform load: max error %.3e of %.3e", worst, wmax);
  free(nodes);
  free(w);
  free(z);
  free(out);
  free(d);
  xd_beam_destroy(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bending_polynomials),
      cmocka_unit_test(test_band_solve),
      cmocka_unit_test(test_stiffness_matches_operator),
      cmocka_unit_test(test_static_hetenyi),
      cmocka_unit_test(test_boundary_far_field),
      cmocka_unit_test(test_rest_line),
      cmocka_unit_test(test_grid_must_fit),
      cmocka_unit_test(test_graded_mesh_nodes),
      cmocka_unit_test(test_graded_operator),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
