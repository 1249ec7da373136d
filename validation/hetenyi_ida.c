/* Validation study 3 (issue #3): static deflection against Hetenyi
 * (validation-anchors.md section 1) through the IDA path.
 *
 * Part A, static: xd_beam_static with the cubic B-spline contact weights of
 * include/crossdyn/contact.h (the load between nodes, at a fixed fraction
 * xi of a cell), on three grids (plus a fourth for the order's trend): the
 * deflection the wheel sees, w_h(x_c) = sum B_k z_k, and the nodal profile
 * against Hetenyi's w(x - x_c); observed order 2 +/- 0.1 over the three
 * finest grids. The paper's one-node load (weight 1 on the node) for
 * comparison, with the anchor's estimate (beta dx)^2/4.
 *
 * Part B, dynamic: a very slow force (alpha = 0.01, m_U = 0, constant load,
 * Table 1's damping) on the IDA path: deflection_max mid-run and
 * rail_displacement under the load against w0, tolerance 0.1 %, and the
 * departure from the grid's own static solution (the time integration's
 * share), reported.
 *
 * Usage: validate_hetenyi_ida [output-dir]   (exit 1 when a tolerance is missed) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define LENGTH 40.0          /* m: beta L = 25 > 5 pi */
#define TOL_ORDER 0.1
#define TOL_DYN 1e-3   /* of w0, at dx = 20 mm */
#define TOL_DAF1 5e-6  /* of w0: dynamic share against the closed form */
#define NG 4

typedef struct {
  double dx, xi;
  double err_wc, err_prof; /* B-spline contact: w at contact, profile max */
  double err_node;         /* one-node load: w0 at the node */
} st_row;

/* Static solve; returns 0 and fills the row. */
static int static_case(double dx, double xi, st_row *r) {
  xd_track_params t = {.length = LENGTH, .dx = dx, .bending_stiffness = XDV_EI,
                       .mass_per_length = XDV_M, .bed_stiffness = XDV_K,
                       .bed_viscosity = XDV_ETA,
                       .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED};
  xd_beam *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_beam_create_from_params(&t, &b, &err) != XD_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return -1;
  }
  const size_t nn = xd_beam_num_nodes(b), mid = nn / 2;
  const double P = XDV_F0, w0 = P * xdv_beta(XDV_K, XDV_EI) / (2.0 * XDV_K);
  const double x_c = (double)mid * dx + xi * dx;
  double *z = malloc(nn * sizeof *z);
  size_t nodes[4];
  double w[4];
  size_t nl = xd_contact_load_nodes(b, x_c, nodes, w);
  int rc = z ? xd_beam_static(b, nl, nodes, w, P, z, &err) : -1;
  if (rc == XD_OK) {
    double wc = 0.0, ep = 0.0;
    for (size_t l = 0; l < nl; ++l) wc += w[l] * z[nodes[l]];
    for (size_t p = 0; p < nn; ++p)
      ep = fmax(ep, fabs(z[p] - xdv_hetenyi_w(P, XDV_K, XDV_EI, (double)p * dx - x_c)));
    r->dx = dx, r->xi = xi;
    r->err_wc = (wc - w0) / w0; /* signed */
    r->err_prof = ep / w0;
    const double one = 1.0;
    rc = xd_beam_static(b, 1, &mid, &one, P, z, &err);
    if (rc == XD_OK) r->err_node = (z[mid] - w0) / w0; /* signed */
  }
  if (rc != XD_OK) fprintf(stderr, "static solve failed: %s\n", err.msg);
  free(z);
  xd_beam_destroy(&b);
  return rc == XD_OK ? 0 : -1;
}

static double order(double e1, double e2) {
  return log(fabs(e1) / fabs(e2)) / log(2.0);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  double t0 = xdv_now();
  FILE *rep = xdv_open(dir, "report.md");
  FILE *csv = xdv_open(dir, "static_order.csv");
  if (!rep || !csv) return 2;
  const double beta = xdv_beta(XDV_K, XDV_EI);
  const double w0 = XDV_F0 * beta / (2.0 * XDV_K);
  int fail = 0;
  fprintf(rep,
          "# Validation: static deflection against Hetenyi through the IDA "
          "path\n\nAnchor 1 of validation-anchors.md (w(x) = (P beta/(2k)) "
          "e^(-beta|x|) (cos beta|x| + sin beta|x|), validation/xdval.c). "
          "Table 1's track (EI = 2.44e7 N m^2, k = 1.6e7 N/m^2, m = 480 kg/m, "
          "eta = 1.67e5 N s/m^2), P = 100 kN, a %g m simply supported beam "
          "(beta L = %.1f > 5 pi). beta = %.4f 1/m, w0 = %.5f mm.\n\n"
          "Produced by `build/validation/validate_hetenyi_ida` (ctest -R "
          "validation_hetenyi_ida).\n\n",
          LENGTH, beta * LENGTH, beta, 1e3 * w0);
  /* Part A */
  const double dxs[NG] = {0.16, 0.08, 0.04, 0.02}, xis[3] = {0.0, 0.25, 0.5};
  fprintf(rep,
          "## A. Static: xd_beam_static with the B-spline contact weights\n\n"
          "The load at x_c = x_mid + xi dx (xi fixed in cell units on every "
          "grid) spread over four nodes with the weights of "
          "xd_contact_load_nodes; `w at contact` is the signed "
          "relative error of the interpolant sum B_k z_k the wheel sees, `profile` the largest nodal "
          "|z_p - w(x_p - x_c)| / w0; `one node` is the paper's load on a "
          "single node (at xi = 0), signed. The observed order between successive "
          "grids must be 2 +/- %.1f over the three finest grids (%g, %g, %g "
          "mm).\n\n"
          "| xi | dx (mm) | (beta dx)^2/4 | w at contact err | order | profile "
          "err | order | one node err | order |\n"
          "|---|---|---|---|---|---|---|---|---|\n",
          TOL_ORDER, 1e3 * dxs[1], 1e3 * dxs[2], 1e3 * dxs[3]);
  fprintf(csv, "xi,dx,err_w_contact,err_profile,err_one_node\n");
  double worst_dev = 0.0;
  for (int x = 0; x < 3; ++x) {
    st_row r[NG];
    for (int g = 0; g < NG; ++g) {
      if (static_case(dxs[g], xis[x], &r[g]) != 0) return 2;
      fprintf(csv, "%g,%g,%.8e,%.8e,%.8e\n", xis[x], dxs[g], r[g].err_wc,
              r[g].err_prof, r[g].err_node);
      char o1[32] = "", o2[32] = "", o3[32] = "";
      if (g > 0) {
        double p1 = order(r[g - 1].err_wc, r[g].err_wc),
               p2 = order(r[g - 1].err_prof, r[g].err_prof),
               p3 = order(r[g - 1].err_node, r[g].err_node);
        snprintf(o1, sizeof o1, "%.3f", p1);
        snprintf(o2, sizeof o2, "%.3f", p2);
        snprintf(o3, sizeof o3, "%.3f", p3);
        if (g >= 2) {
          double dev = fmax(fabs(p1 - 2.0), fabs(p2 - 2.0));
          if (x == 0) dev = fmax(dev, fabs(p3 - 2.0));
          worst_dev = fmax(worst_dev, dev);
        }
      }
      char one[40] = "-";
      if (x == 0) snprintf(one, sizeof one, "%+.3e", r[g].err_node);
      fprintf(rep, "| %g | %g | %.2e | %+.3e | %s | %.3e | %s | %s | %s |\n",
              xis[x], 1e3 * dxs[g], 0.25 * pow(beta * dxs[g], 2), r[g].err_wc,
              o1, r[g].err_prof, o2, one, x == 0 ? o3 : "-");
    }
  }
  int ok_order = worst_dev <= TOL_ORDER;
  fail |= !ok_order;
  fprintf(rep,
          "\nLargest |order - 2| over the three finest grids: %.3f (tol %.1f): "
          "%s\n\n![static order](static_order.png)\n\n",
          worst_dev, TOL_ORDER, ok_order ? "**pass**" : "**FAIL**");
  printf("static: largest |order - 2| %.3f %s\n", worst_dev,
         ok_order ? "ok" : "FAIL");
  fclose(csv);
  /* Part B */
  xdv_moving mv;
  const double b_damp = XDV_ETA / (2.0 * sqrt(XDV_K * XDV_M)), alpha = 0.01;
  if (xdv_moving_init(alpha, b_damp, &mv) != 0) return 2;
  const double v = alpha * xdv_vcr(XDV_K, XDV_EI, XDV_M);
  fprintf(rep,
          "## B. Dynamic: a very slow force on the IDA path\n\n"
          "alpha = %.2f (v = %.3f m/s), b = %.3f (Table 1's eta), m_U = 0, "
          "constant load, a 30 m beam, the load from 8 m to 22 m, static "
          "initial state; IDA rtol 1e-6, atol 1e-9 m, 1e-4 m/s (the defaults "
          "of the tests), order <= 2. Window 12-18 m: mean and worst "
          "deflection_max against w0 and rail_displacement under the load "
          "(x_c in the window) against w0, tolerance %.1f %%; for scale the "
          "moving-force closed form at this alpha, b gives DAF - 1 = %.1e, "
          "and the grid's own static solution (B-spline weights at the node "
          "positions) separates the time integration's share.\n\n"
          "| dx (mm) | steps | wall (s) | max dmax/w0 - 1 | min dmax/w0 - 1 | "
          "max under-load err | dmax - grid static (worst, /w0) | |\n"
          "|---|---|---|---|---|---|---|---|\n",
          alpha, v, b_damp, 100 * TOL_DYN, mv.w_max - 1.0);
  FILE *dyn = xdv_open(dir, "dynamic.csv");
  if (dyn) fprintf(dyn, "x,dmax_over_w0,hetenyi_over_w0\n");
  const double ddx[3] = {0.08, 0.04, 0.02};
  double gs_main = 0.0; /* dmax - grid static at dx = 20 mm */
  for (int g = 0; g < 3; ++g) {
    xd_params p = xdv_moving_force_params(30.0, ddx[g], XDV_EI, XDV_M, XDV_K,
                                          XDV_ETA, XDV_F0, v, 8.0, 22.0);
    xdv_use_ida(&p, 1e-6, 1e-9, 1e-4);
    xdv_run r;
    if (xdv_run_pass(&p, &r) != XD_OK) return 2;
    const xd_pass *ps = r.pass;
    double hi = -INFINITY, lo = INFINITY, cerr = 0.0, gs = 0.0;
    /* grid static under a load at a node: the same B-spline weights */
    double *z = malloc(ps->n_nodes * sizeof *z);
    if (!z) return 2;
    size_t nodes[4];
    double wts[4];
    size_t mid = xdv_node(15.0, ddx[g]);
    size_t nl = xd_contact_load_nodes(r.beam, (double)mid * ddx[g], nodes, wts);
    xd_error err;
    if (xd_beam_static(r.beam, nl, nodes, wts, XDV_F0, z, &err) != XD_OK) return 2;
    double zs = z[mid];
    free(z);
    for (size_t i = 0; i < ps->n_nodes; ++i) {
      double x = (double)i * ddx[g], d = ps->deflection_max[i] / w0;
      if (g == 2 && dyn && x >= 6.0 && x <= 24.0)
        fprintf(dyn, "%.4f,%.8e,1.0\n", x, d);
      if (x < 12.0 - 1e-9 || x > 18.0 + 1e-9) continue;
      hi = fmax(hi, d), lo = fmin(lo, d);
      gs = fmax(gs, fabs(ps->deflection_max[i] - zs) / w0);
    }
    for (size_t q = 0; q < ps->n_t; ++q)
      if (ps->x_contact[q] >= 12.0 && ps->x_contact[q] <= 18.0)
        cerr = fmax(cerr, fabs(ps->rail_displacement[q] / w0 - 1.0));
    int ok = fmax(fabs(hi - 1.0), fabs(lo - 1.0)) <= TOL_DYN && cerr <= TOL_DYN &&
             xdv_nonfinite(ps->deflection_max, ps->n_nodes) == 0;
    if (g == 2) fail |= !ok, gs_main = gs;
    fprintf(rep, "| %g | %ld | %.1f | %+.2e | %+.2e | %.2e | %.2e | %s |\n",
            1e3 * ddx[g], ps->n_steps, r.wall, hi - 1.0, lo - 1.0, cerr, gs,
            g < 2 ? "(no tolerance)" : ok ? "pass" : "**FAIL**");
    printf("dynamic dx %g: dmax/w0 - 1 in [%+.2e, %+.2e], under-load %.2e, "
           "vs grid static %.2e, %ld steps, %.1f s %s\n",
           ddx[g], lo - 1.0, hi - 1.0, cerr, gs, ps->n_steps, r.wall,
           g < 2 ? "(no tolerance)" : ok ? "ok" : "FAIL");
    xdv_run_free(&r);
  }
  if (dyn) fclose(dyn);
  /* the dynamic share, sampled finely, against the closed form's DAF - 1 */
  {
    const double dx = 0.02, oi = 5e-4;
    xd_params p = xdv_moving_force_params(30.0, dx, XDV_EI, XDV_M, XDV_K,
                                          XDV_ETA, XDV_F0, v, 8.0, 22.0);
    xdv_use_ida(&p, 1e-8, 1e-11, 1e-6);
    p.solver.output_interval = oi;
    xdv_run r;
    if (xdv_run_pass(&p, &r) != XD_OK) return 2;
    const xd_pass *ps = r.pass;
    size_t mid = xdv_node(15.0, dx), nodes[4];
    double wts[4], *z = malloc(ps->n_nodes * sizeof *z);
    if (!z) return 2;
    size_t nl = xd_contact_load_nodes(r.beam, (double)mid * dx, nodes, wts);
    if (xd_beam_static(r.beam, nl, nodes, wts, XDV_F0, z, NULL) != XD_OK) return 2;
    double worst = 0.0, share = 0.0;
    for (size_t i = xdv_node(12.0, dx); i <= xdv_node(18.0, dx); ++i) {
      double d = ps->deflection_max[i] / z[mid] - 1.0;
      share = i == mid ? d : share;
      worst = fmax(worst, fabs(d - (mv.w_max - 1.0)));
    }
    int ok = worst <= TOL_DAF1;
    fail |= !ok;
    fprintf(rep,
            "\nThe dynamic share: at node-crossing sampling the envelope misses "
            "the peak, which lags the load by s* = %.4f (%.1f mm), by about "
            "s*^2 = %.1e: the last column, %.1e on every grid, is |DAF - 1| "
            "plus this sampling loss. "
            "Sampled every %.1f ms (IDA rtol 1e-8, atol 1e-11 m, 1e-6 m/s, "
            "dx = 20 mm, %ld steps, %.1f s), deflection_max / (grid static "
            "at a node) - 1 = %.3e at x = 15 m against the closed form's "
            "DAF - 1 = %.3e: worst difference over the window %.1e of w0 "
            "(tol %.0e): %s\n",
            mv.s_max, 1e3 * mv.s_max / xdv_beta(XDV_K, XDV_EI),
            mv.s_max * mv.s_max, gs_main, 1e3 * oi, ps->n_steps, r.wall, share,
            mv.w_max - 1.0, worst, TOL_DAF1, ok ? "**pass**" : "**FAIL**");
    printf("dynamic share (fine sampling): %.3e vs closed form %.3e, worst "
           "%.1e %s\n", share, mv.w_max - 1.0, worst, ok ? "ok" : "FAIL");
    free(z);
    xdv_run_free(&r);
  }
  double wall = xdv_now() - t0;
  fprintf(rep, "\n![dynamic](dynamic.png)\n\nTotal wall time %.0f s. Result: "
               "%s\n", wall, fail ? "**FAIL**" : "**all checks pass**");
  fclose(rep);
  xdv_plot(XD_SOURCE_DIR, "hetenyi_ida", dir);
  printf("hetenyi_ida: %s (%.0f s), report %s/report.md\n",
         fail ? "FAIL" : "pass", wall, dir);
  return fail ? 1 : 0;
}
