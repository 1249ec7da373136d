/* Tests of the moving contact point (cubic B-spline weights): partition of
 * unity, exactness for linear fields, the second-order smoothing error on a
 * quadratic, continuity of the sampled rail and its x_c-derivatives across a
 * node, and the static load between nodes against Hetenyi at second order. */
#include <stdlib.h>

#include "xd_test_util.h"
#include "crossdyn/contact.h"

static double sample(const xd_contact_weights *w, const double *f, int der) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double *c = der == 0 ? w->B : der == 1 ? w->dB : w->d2B;
    s += c[k] * f[w->i0 + k];
  }
  return s;
}

static void test_weights_polynomials(void **state) {
  (void)state;
  const double dx = 0.01;
  double f1[64], f2[64];
  for (int p = 0; p < 64; ++p) {
    double x = p * dx;
    f1[p] = 0.3 - 2.0 * x;
    f2[p] = 5.0 * x * x;
  }
  for (double x = 0.05; x < 0.5; x += 0.00137) {
    xd_contact_weights w;
    xd_contact_weights_eval(dx, x, &w);
    double sum = w.B[0] + w.B[1] + w.B[2] + w.B[3];
    XD_ASSERT_CLOSE(sum, 1.0, 1e-14);
    XD_ASSERT_CLOSE(sample(&w, f1, 0), 0.3 - 2.0 * x, 1e-14);
    XD_ASSERT_CLOSE(sample(&w, f1, 1), -2.0, 1e-11);
    /* B-spline smoothing of a quadratic: f + dx^2 f''/6, exactly */
    XD_ASSERT_CLOSE(sample(&w, f2, 0), 5.0 * x * x + dx * dx * 10.0 / 6.0,
                    1e-13);
    XD_ASSERT_CLOSE(sample(&w, f2, 2), 10.0, 1e-8);
  }
}

/* Across a node the sampled value and its first and second x_c-derivatives
 * are continuous (jump -> 0 with the offset eps, linearly). */
static void test_weights_continuity(void **state) {
  (void)state;
  const double dx = 0.02;
  double f[64];
  for (int p = 0; p < 64; ++p) f[p] = sin(1.3 * p) + 0.1 * p; /* rough */
  for (int node = 5; node < 50; node += 7) {
    double x = node * dx;
    for (int der = 0; der < 3; ++der) {
      double jump[2];
      for (int e = 0; e < 2; ++e) {
        double eps = (e == 0 ? 1e-6 : 1e-7) * dx;
        xd_contact_weights wl, wr;
        xd_contact_weights_eval(dx, x - eps, &wl);
        xd_contact_weights_eval(dx, x + eps, &wr);
        assert_true(wl.i0 + 1 == wr.i0); /* a node was crossed */
        jump[e] = fabs(sample(&wr, f, der) - sample(&wl, f, der));
      }
      double scale = pow(dx, -der);
      assert_true(jump[1] <= 1e-5 * scale);
      assert_true(jump[1] <= 0.2 * jump[0] + 1e-12 * scale);
    }
  }
}

/* A static load between nodes: the rail under the load (sampled with the
 * same weights) converges to Hetenyi's w0 at second order. */
static void test_static_between_nodes(void **state) {
  (void)state;
  const double beta = xd_hetenyi_beta(XD_T1_K, XD_T1_EI);
  const double w0 = XD_T1_F0 * beta / (2.0 * XD_T1_K), L = 40.0;
  double e[3];
  for (int g = 0; g < 3; ++g) {
    size_t n = (size_t)(200 << g);
    double dx = L / (double)n, x_load = 0.5 * L + 0.37 * dx;
    xd_beam *b = NULL;
    assert_int_equal(xd_beam_create(n, dx, XD_BOUNDARY_SIMPLY_SUPPORTED, &b,
                                    NULL), XD_OK);
    xd_beam_set_uniform(b, XD_T1_M, XD_T1_K, XD_T1_ETA, XD_T1_EI);
    size_t nodes[4];
    double w[4], *z = calloc(n + 1, sizeof *z);
    assert_non_null(z);
    size_t nl = xd_contact_load_nodes(b, x_load, nodes, w);
    assert_int_equal(nl, 4);
    assert_int_equal(xd_beam_static(b, nl, nodes, w, XD_T1_F0, z, NULL), XD_OK);
    double wc = 0.0;
    for (size_t k = 0; k < nl; ++k) wc += w[k] * z[nodes[k]];
    e[g] = fabs(wc - w0) / w0;
    print_message("dx = %.4f m: w(x_c) = %.6f mm, Hetenyi %.6f mm, error "
                  "%.3e\n", dx, 1e3 * wc, 1e3 * w0, e[g]);
    free(z);
    xd_beam_destroy(&b);
  }
  for (int g = 0; g < 2; ++g) {
    double order = log(e[g] / e[g + 1]) / log(2.0);
    print_message("observed order %.3f\n", order);
    assert_true(fabs(order - 2.0) < 0.15);
  }
}

/* M5: on a graded mesh the weights sum to one, their x derivatives match
 * central differences of the weights, and B, dB and d2B are continuous where
 * the contact point crosses a node (C2), through the grading ramp. */
static void test_graded_weights_c2(void **state) {
  (void)state;
  xd_track_params t = {.length = 30.0, .dx = 0.01, .bending_stiffness = 1.0,
                       .mass_per_length = 1.0, .bed_stiffness = 1.0,
                       .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED,
                       .dx_max = 0.1, .fine_start = 10.0, .fine_end = 20.0,
                       .grading = 1.05};
  xd_beam *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_beam_create_from_params(&t, &b, &err), XD_OK);
  const double *x = xd_beam_nodes(b);
  const size_t N = xd_beam_num_nodes(b) - 1;
  double worst_sum = 0.0, worst_d1 = 0.0, worst_d2 = 0.0, worst_jump = 0.0;
  for (size_t p = 1; p + 2 < N; ++p) {
    if (x[p] < 6.0 || x[p] > 10.0) continue; /* the left ramp */
    double h = x[p + 1] - x[p];
    for (int k = 1; k < 8; ++k) {
      double xc = x[p] + h * k / 8.0, e = 1e-4 * h;
      xd_contact_weights w, a, c;
      xd_contact_weights_on(b, xc, &w);
      xd_contact_weights_on(b, xc - e, &a);
      xd_contact_weights_on(b, xc + e, &c);
      double sum = 0.0;
      for (int q = 0; q < 4; ++q) {
        sum += w.B[q];
        if (a.i0 != w.i0 || c.i0 != w.i0) continue;
        worst_d1 = fmax(worst_d1, fabs((c.B[q] - a.B[q]) / (2 * e) - w.dB[q]) * h);
        worst_d2 = fmax(worst_d2,
                        fabs((c.dB[q] - a.dB[q]) / (2 * e) - w.d2B[q]) * h * h);
      }
      worst_sum = fmax(worst_sum, fabs(sum - 1.0));
    }
    /* across the node x[p]: the weights of each node, left and right */
    const double e = 1e-7 * h;
    xd_contact_weights l, r;
    xd_contact_weights_on(b, x[p] - e, &l);
    xd_contact_weights_on(b, x[p] + e, &r);
    for (long node = (long)p - 2; node <= (long)p + 2; ++node) {
      double vl[3] = {0, 0, 0}, vr[3] = {0, 0, 0};
      for (int q = 0; q < 4; ++q) {
        if (l.i0 + q == node) vl[0] = l.B[q], vl[1] = l.dB[q], vl[2] = l.d2B[q];
        if (r.i0 + q == node) vr[0] = r.B[q], vr[1] = r.dB[q], vr[2] = r.d2B[q];
      }
      worst_jump = fmax(worst_jump, fabs(vl[0] - vr[0]));
      worst_jump = fmax(worst_jump, fabs(vl[1] - vr[1]) * h);
      worst_jump = fmax(worst_jump, fabs(vl[2] - vr[2]) * h * h);
    }
  }
  if (!(worst_sum <= 1e-12 && worst_d1 <= 1e-6 && worst_d2 <= 1e-5 &&
        worst_jump <= 1e-5))
    fail_msg("graded weights: sum %.2e, dB %.2e, d2B %.2e, jump at a node "
             "%.2e",
             worst_sum, worst_d1, worst_d2, worst_jump);
  xd_beam_destroy(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_weights_polynomials),
      cmocka_unit_test(test_weights_continuity),
      cmocka_unit_test(test_static_between_nodes),
      cmocka_unit_test(test_graded_weights_c2),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
