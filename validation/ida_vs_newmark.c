/* Validation study 4 (issue #3): the reference solver against the paper's
 * scheme on the paper case (Table 1 track and wheel, 30 m beam, nose at
 * 10 m as in cases/paper-consistent.ini, dip 3 mm over 2 m, wheel 2000 kg,
 * sprung mass at 1.5 Hz, 100 km/h, the wheel from 5 m to 25 m) at
 * dx = 20 mm and 10 mm:
 *   newmark-paper (rigid contact, load snapped to nodes, dt = dx/v),
 *   IDA rigid (contact between nodes, the kink's impulse applied as an
 *   event and reported in xd_pass.nose_impulse, not in F_C),
 *   IDA Hertz (wheel radius 0.46 m, loss of contact allowed).
 * It documents where they agree (support load and deflection envelopes
 * away from the nose) and where node snapping makes them differ (contact
 * force at the kink). No tolerance beyond sanity: exit 1 only when a result
 * is non-finite or not positive where it must be.
 *
 * Usage: validate_ida_vs_newmark [output-dir] */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define NOSE 10.0
#define SPEED (100.0 / 3.6)

/* IDA tolerances: tight (the study's reference) and the tests' defaults */
#define RTOL 1e-8
#define ATOL 1e-11
#define ATOL_V 1e-6
#define RTOL_D 1e-6
#define ATOL_D 1e-9
#define ATOL_V_D 1e-4

enum { R_NM, R_RIGID, R_HERTZ, R_RIGID_D, R_HERTZ_D, N_RUNS };
static const char *run_name[N_RUNS] = {"newmark-rigid", "ida-rigid",
                                       "ida-hertz", "ida-rigid-deftol",
                                       "ida-hertz-deftol"};

typedef struct {
  double dx;
  long steps;
  double wall;
  double F_max, x_Fmax, F_min, x_Fmin; /* contact force (N), where */
  double J;        /* IDA: nose_impulse; newmark: equivalent impulse */
  double q_max, x_qmax;                /* support_load_max peak */
  double q_before, q_after;            /* max over [6, 8.5] and [14, 24] */
  double d_max, d_min;                 /* deflection envelopes over [6, 24] */
  size_t n_loss;                       /* samples with F_C <= 0 */
  double rough;    /* max |F_q - mean of its 4 neighbours| off the nose */
  double F_mean;   /* mean F_C over x_c in [7, 9] (straight track) */
  int sane;
  /* kept for the comparisons */
  size_t n_nodes, n_t;
  double *q, *dmax, *dmin, *xc, *F;
} ivn_run;

static double range_max(const double *v, double dx, double a, double b) {
  double m = -INFINITY;
  for (size_t i = (size_t)ceil(a / dx - 1e-9); (double)i * dx <= b + 1e-9; ++i)
    m = fmax(m, v[i]);
  return m;
}

/* Newmark's kink force as an impulse: sum (F - baseline) dt over the steps
 * within 3 dx of the nose, the baseline linear between the samples at
 * nose -/+ 4 dx. */
static double newmark_impulse(const ivn_run *r, double dt) {
  double xa = NOSE - 4.0 * r->dx, xb = NOSE + 4.0 * r->dx, Fa = NAN, Fb = NAN;
  for (size_t q = 0; q < r->n_t; ++q) {
    if (fabs(r->xc[q] - xa) < 0.5 * r->dx) Fa = r->F[q];
    if (fabs(r->xc[q] - xb) < 0.5 * r->dx) Fb = r->F[q];
  }
  double J = 0.0;
  for (size_t q = 0; q < r->n_t; ++q) {
    if (fabs(r->xc[q] - NOSE) > 3.0 * r->dx + 1e-9) continue;
    double base = Fa + (Fb - Fa) * (r->xc[q] - xa) / (xb - xa);
    J += (r->F[q] - base) * dt;
  }
  return J;
}

static int run_one(const char *dir, double dx, int kind, ivn_run *r) {
  memset(r, 0, sizeof *r);
  r->dx = dx;
  xd_params p = xdv_paper_params(30.0, dx, SPEED);
  p.geometry.dip_depth = 3e-3;
  p.geometry.nose_position = NOSE;
  if (kind == R_RIGID || kind == R_HERTZ) xdv_use_ida(&p, RTOL, ATOL, ATOL_V);
  if (kind == R_RIGID_D || kind == R_HERTZ_D)
    xdv_use_ida(&p, RTOL_D, ATOL_D, ATOL_V_D);
  if (kind == R_HERTZ || kind == R_HERTZ_D)
    p.solver.contact = XD_CONTACT_HERTZ, p.vehicle.wheel_radius = 0.46;
  xdv_run rr;
  if (xdv_run_pass(&p, &rr) != XD_OK) return -1;
  const xd_pass *ps = rr.pass;
  r->steps = ps->n_steps, r->wall = rr.wall;
  r->n_nodes = ps->n_nodes, r->n_t = ps->n_t;
  r->q = malloc((3 * r->n_nodes + 2 * r->n_t) * sizeof(double));
  if (!r->q) return -1;
  r->dmax = r->q + r->n_nodes, r->dmin = r->dmax + r->n_nodes;
  r->xc = r->dmin + r->n_nodes, r->F = r->xc + r->n_t;
  memcpy(r->q, ps->support_load_max, r->n_nodes * sizeof(double));
  memcpy(r->dmax, ps->deflection_max, r->n_nodes * sizeof(double));
  memcpy(r->dmin, ps->deflection_min, r->n_nodes * sizeof(double));
  memcpy(r->xc, ps->x_contact, r->n_t * sizeof(double));
  memcpy(r->F, ps->contact_force, r->n_t * sizeof(double));
  r->F_max = -INFINITY, r->F_min = INFINITY;
  for (size_t q = 0; q < r->n_t; ++q) {
    if (r->F[q] > r->F_max) r->F_max = r->F[q], r->x_Fmax = r->xc[q];
    if (r->F[q] < r->F_min) r->F_min = r->F[q], r->x_Fmin = r->xc[q];
    r->n_loss += r->F[q] <= 0.0;
  }
  r->q_max = -INFINITY;
  for (size_t i = 0; i < r->n_nodes; ++i) {
    double x = (double)i * dx;
    if (x < 6.0 || x > 24.0) continue;
    if (r->q[i] > r->q_max) r->q_max = r->q[i], r->x_qmax = x;
  }
  r->q_before = range_max(r->q, dx, 6.0, 8.5);
  r->q_after = range_max(r->q, dx, 14.0, 24.0);
  r->d_max = range_max(r->dmax, dx, 6.0, 24.0);
  double dm = INFINITY;
  for (size_t i = xdv_node(6.0, dx); i <= xdv_node(24.0, dx); ++i)
    dm = fmin(dm, r->dmin[i]);
  r->d_min = dm;
  r->rough = 0.0;
  for (size_t q = 2; q + 2 < r->n_t; ++q) {
    double x = r->xc[q];
    /* off the nose and the dip's ends, where z_E'' jumps (F_C steps) */
    if (x < 5.5 || x > 24.0 || (x > 9.8 && x < 10.5) || fabs(x - 9.0) < 0.06 ||
        fabs(x - 11.0) < 0.06)
      continue;
    double nb = 0.25 * (r->F[q - 2] + r->F[q - 1] + r->F[q + 1] + r->F[q + 2]);
    r->rough = fmax(r->rough, fabs(r->F[q] - nb));
  }
  double fs = 0.0;
  size_t fn = 0;
  for (size_t q = 0; q < r->n_t; ++q)
    if (r->xc[q] >= 7.0 && r->xc[q] <= 9.0) fs += r->F[q], ++fn;
  r->F_mean = fn ? fs / (double)fn : NAN;
  r->J = kind == R_NM ? newmark_impulse(r, dx / SPEED) : ps->nose_impulse;
  size_t bad = xdv_nonfinite(r->F, r->n_t) +
               xdv_nonfinite(r->q + xdv_node(5.0, dx), xdv_node(20.0, dx)) +
               xdv_nonfinite(r->dmax + xdv_node(5.0, dx), xdv_node(20.0, dx));
  r->sane = bad == 0 && r->F_max > 0.0 && r->q_max > 0.0 && r->d_max > 0.0 &&
            r->steps > 0;
  /* CSV */
  char name[128];
  snprintf(name, sizeof name, "nodes_%s_dx%g.csv", run_name[kind], 1e3 * dx);
  FILE *f = xdv_open(dir, name);
  if (f) {
    fprintf(f, "x,support_load_max,deflection_max,deflection_min\n");
    for (size_t i = 0; i < r->n_nodes; ++i)
      if (isfinite(r->q[i]))
        fprintf(f, "%.5f,%.6e,%.6e,%.6e\n", (double)i * dx, r->q[i], r->dmax[i],
                r->dmin[i]);
    fclose(f);
  }
  snprintf(name, sizeof name, "series_%s_dx%g.csv", run_name[kind], 1e3 * dx);
  f = xdv_open(dir, name);
  if (f) {
    fprintf(f, "t,x_contact,contact_force\n");
    for (size_t q = 0; q < ps->n_t; ++q)
      fprintf(f, "%.8e,%.6f,%.6e\n", ps->t[q], ps->x_contact[q],
              ps->contact_force[q]);
    fclose(f);
  }
  xdv_run_free(&rr);
  printf("  %-16s dx %2g mm: F_C max %.1f kN at %.3f m, min %.1f kN, J %.2f N "
         "s, roughness %.2f kN, q_max %.1f kN/m at %.2f m, %ld steps, %.1f s%s\n",
         run_name[kind], 1e3 * dx, 1e-3 * r->F_max, r->x_Fmax, 1e-3 * r->F_min,
         r->J, 1e-3 * r->rough, 1e-3 * r->q_max, r->x_qmax, r->steps, r->wall,
         r->sane ? "" : " NOT SANE");
  fflush(stdout);
  return 0;
}

/* Largest |a - b| / scale over nodes in [x0, x1]. */
static double node_diff(const double *a, const double *b, double dx, double x0,
                        double x1, double scale) {
  double e = 0.0;
  for (size_t i = xdv_node(x0, dx); i <= xdv_node(x1, dx); ++i)
    e = fmax(e, fabs(a[i] - b[i]) / scale);
  return e;
}

/* RMS of F_a - F_b over samples with x_c in [x0, x1] (matched by x_c). */
static double force_rms(const ivn_run *a, const ivn_run *b, double x0, double x1) {
  double s = 0.0;
  size_t n = 0, j = 0;
  for (size_t q = 0; q < a->n_t; ++q) {
    double x = a->xc[q];
    if (x < x0 || x > x1) continue;
    while (j + 1 < b->n_t && fabs(b->xc[j + 1] - x) <= fabs(b->xc[j] - x)) ++j;
    if (fabs(b->xc[j] - x) > 1e-6) continue;
    s += (a->F[q] - b->F[j]) * (a->F[q] - b->F[j]);
    ++n;
  }
  return n ? sqrt(s / (double)n) : NAN;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  double t0 = xdv_now();
  FILE *rep = xdv_open(dir, "report.md");
  if (!rep) return 2;
  const double dxs[2] = {0.02, 0.01};
  ivn_run R[2][N_RUNS];
  int sane = 1;
  for (int g = 0; g < 2; ++g)
    for (int k = 0; k < N_RUNS; ++k) {
      if (run_one(dir, dxs[g], k, &R[g][k]) != 0) {
        fprintf(stderr, "%s at dx %g failed\n", run_name[k], dxs[g]);
        return 1;
      }
      sane &= R[g][k].sane;
    }
  fprintf(rep,
          "# Validation: IDA against newmark-paper on the paper case\n\n"
          "Table 1 track (EI = 2.44e7 N m^2, m = 480 kg/m, k = 1.6e7 N/m^2, "
          "eta = 1.67e5 N s/m^2), 30 m simply supported beam, static initial "
          "state; wheel F_0 = 100 kN, m_U = 2000 kg, sprung mass at 1.5 Hz "
          "(zeta 0.1), 100 km/h, from 5 m to 25 m; design dip 3 mm over 2 m "
          "with the sharp kink at the nose x = 10 m (as cases/paper-"
          "consistent.ini; tests/xd_test_util.h puts it at L/2), no wear. "
          "newmark-paper: dt = dx/v, rigid contact on the nearest node. IDA: "
          "rtol %.0e, atol %.0e m, %.0e m/s (the `-deftol` runs: the tests' "
          "%.0e, %.0e m, %.0e m/s), order <= 2, output at node "
          "crossings; rigid (the kink's impulse applied at the event, "
          "reported as xd_pass.nose_impulse and not contained in F_C) and "
          "Hertz (wheel radius 0.46 m, C_H from Jenkins et al.).\n\n"
          "Produced by `build/validation/validate_ida_vs_newmark` (ctest -R "
          "validation_ida_vs_newmark, label slow). No pass/fail tolerance: "
          "this documents a difference (exit 1 only on a non-finite or "
          "non-positive result).\n\n"
          "## Runs\n\n"
          "`roughness`: the largest |F_C - mean of the 2 + 2 neighbouring "
          "samples| over x_c in 5.5-24 m outside 9.8-10.5 m (the nose) and "
          "60 mm around the dip's ends at 9 and 11 m (where z_E'' jumps and "
          "F_C steps by m_U v^2 8 zhat/lambda^2 = 9 kN), a "
          "measure of sample-to-sample noise in the contact force.\n\n"
          "| dx (mm) | run | steps | wall (s) | F_C max (kN) | at x (m) | F_C min "
          "(kN) | mean F_C 7-9 m (kN) | roughness (kN) | kink impulse (N s) | support load max (kN/m) | at x (m) | "
          "before nose, max over 6-8.5 m (kN/m) | after, max over 14-24 m "
          "(kN/m) | deflection max (mm) | deflection min (mm) | samples with "
          "F_C <= 0 |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
          "---|---|---|\n",
          RTOL, ATOL, ATOL_V, RTOL_D, ATOL_D, ATOL_V_D);
  for (int g = 0; g < 2; ++g)
    for (int k = 0; k < N_RUNS; ++k) {
      const ivn_run *r = &R[g][k];
      char J[48];
      if (k == R_HERTZ || k == R_HERTZ_D) snprintf(J, sizeof J, "- (spring)");
      else if (k == R_NM) snprintf(J, sizeof J, "%.1f (one-step force)", r->J);
      else snprintf(J, sizeof J, "%.1f", r->J);
      fprintf(rep, "| %g | %s | %ld | %.1f | %.1f | %.3f | %.1f | %.2f | %.2f | %s | "
                   "%.2f | %.2f | %.2f | %.2f | %.4f | %.4f | %zu |\n",
              1e3 * dxs[g], run_name[k], r->steps, r->wall, 1e-3 * r->F_max,
              r->x_Fmax, 1e-3 * r->F_min, 1e-3 * r->F_mean, 1e-3 * r->rough, J, 1e-3 * r->q_max, r->x_qmax,
              1e-3 * r->q_before, 1e-3 * r->q_after, 1e3 * r->d_max,
              1e3 * r->d_min, r->n_loss);
    }
  fprintf(rep,
          "\nThe newmark kink impulse is the sum of (F_C - baseline) dt over "
          "the steps within 3 dx of the nose, the baseline linear between "
          "x = nose -/+ 4 dx.\n\n"
          "## Differences against newmark-paper at the same dx\n\n"
          "Relative to the newmark-paper value (envelopes: largest nodal "
          "difference over the range divided by the range's largest value; "
          "F_C: RMS of the difference at matching x_c, over F_0).\n\n"
          "| dx (mm) | run | support load 6-8.5 m | support load 8.5-14 m "
          "(nose) | support load 14-24 m | deflection_max 6-24 m | "
          "deflection_min 6-24 m | F_C RMS 5.5-9 m / F_0 | F_C RMS 11-24 m / "
          "F_0 | peak F_C |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int g = 0; g < 2; ++g)
    for (int k = R_RIGID; k < N_RUNS; ++k) {
      const ivn_run *a = &R[g][k], *n = &R[g][R_NM];
      const double dx = dxs[g];
      double s1 = range_max(n->q, dx, 6.0, 8.5), s2 = range_max(n->q, dx, 8.5, 14.0),
             s3 = range_max(n->q, dx, 14.0, 24.0);
      double dd = range_max(n->dmax, dx, 6.0, 24.0);
      double dm = fabs(n->d_min) > 0.0 ? fabs(n->d_min) : 1.0;
      fprintf(rep, "| %g | %s | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e "
                   "| %+.1f %% |\n",
              1e3 * dx, run_name[k], node_diff(a->q, n->q, dx, 6.0, 8.5, s1),
              node_diff(a->q, n->q, dx, 8.5, 14.0, s2),
              node_diff(a->q, n->q, dx, 14.0, 24.0, s3),
              node_diff(a->dmax, n->dmax, dx, 6.0, 24.0, dd),
              node_diff(a->dmin, n->dmin, dx, 6.0, 24.0, dm),
              force_rms(a, n, 5.5, 9.0) / XDV_F0,
              force_rms(a, n, 11.0, 24.0) / XDV_F0,
              100.0 * (a->F_max - n->F_max) / n->F_max);
    }
  fprintf(rep, "\nGrid dependence of each run (dx 10 mm against 20 mm): peak "
               "F_C, kink impulse, support load peak.\n\n| run | peak F_C 20 "
               "-> 10 mm (kN) | impulse (N s) | support load max (kN/m) |\n"
               "|---|---|---|---|\n");
  for (int k = 0; k < N_RUNS; ++k)
    fprintf(rep, "| %s | %.1f -> %.1f | %.1f -> %.1f | %.2f -> %.2f |\n",
            run_name[k], 1e-3 * R[0][k].F_max, 1e-3 * R[1][k].F_max, R[0][k].J,
            R[1][k].J, 1e-3 * R[0][k].q_max, 1e-3 * R[1][k].q_max);
  const double beta = xdv_beta(XDV_K, XDV_EI), w0 = XDV_F0 * beta / (2.0 * XDV_K);
  const double bias = XDV_MU * SPEED * SPEED * 2.0 * beta * beta * w0;
  fprintf(rep,
          "\n## Findings\n\n"
          "1. Straight track (before the dip): both IDA contacts give a mean "
          "F_C of F_0 (%.2f, %.2f kN), as vertical momentum requires in the "
          "steady state. newmark-paper gives %.2f kN: node snapping keeps "
          "only the nodal z_tt (model-notes S4) and drops 2 v z_xt + v^2 "
          "z_xx, which in the steady state z = w(x - v t) is -v^2 w''; so "
          "its F_C is biased by m_U v^2 |w''(0)| = m_U v^2 2 beta^2 w0 = "
          "%.2f kN (Hetenyi curvature), independent of dx (the same on both "
          "grids; it grows as v^2). The bias carries into the support load "
          "and the deflection envelopes: the 2-3 %% differences in the table "
          "above away from the nose are this, not discretisation.\n"
          "2. At the nose kink the rigid models do not converge: "
          "newmark-paper resolves the impulse as a one-step force whose peak "
          "grows as dx falls (%.0f -> %.0f kN) while its impulse (%.0f -> "
          "%.0f N s) does not settle; IDA applies the impulse at the event "
          "(%.2f -> %.2f N s, proportional to dx: the four contact nodes' "
          "mass m dx / sum B^2 shrinks) and its F_C, which excludes it, "
          "peaks after the nose (%.0f -> %.0f kN, min %.0f -> %.0f kN). The "
          "rail velocity jump J B/(m dx) of the impulse does not shrink with "
          "dx, so IDA rigid's support load peak at the nose, eta u, is %.1f "
          "-> %.1f kN/m on both grids. Hertz contact converges: peak F_C "
          "%.1f -> %.1f kN, support load peak %.1f -> %.1f kN/m.\n"
          "3. The rigid IDA contact force is reconstructed from the state "
          "through the rail rows (K z, with K ~ EI/dx^4): it amplifies the "
          "integrator's grid-scale error. At the tests' default tolerances its "
          "sample-to-sample roughness is %.1f / %.1f kN (dx 20 / 10 mm) "
          "against %.1f / %.1f kN at the tight ones; the tight runs cost "
          "%ld / %ld steps instead of %ld / %ld, nearly all of it after the "
          "kink (where the impulse rings the grid-scale modes).\n",
          1e-3 * R[0][R_RIGID].F_mean, 1e-3 * R[0][R_HERTZ].F_mean,
          1e-3 * R[0][R_NM].F_mean, 1e-3 * bias, 1e-3 * R[0][R_NM].F_max,
          1e-3 * R[1][R_NM].F_max, R[0][R_NM].J, R[1][R_NM].J, R[0][R_RIGID].J,
          R[1][R_RIGID].J, 1e-3 * R[0][R_RIGID].F_max, 1e-3 * R[1][R_RIGID].F_max,
          1e-3 * R[0][R_RIGID].F_min, 1e-3 * R[1][R_RIGID].F_min,
          1e-3 * R[0][R_RIGID].q_max, 1e-3 * R[1][R_RIGID].q_max,
          1e-3 * R[0][R_HERTZ].F_max, 1e-3 * R[1][R_HERTZ].F_max,
          1e-3 * R[0][R_HERTZ].q_max, 1e-3 * R[1][R_HERTZ].q_max,
          1e-3 * R[0][R_RIGID_D].rough, 1e-3 * R[1][R_RIGID_D].rough,
          1e-3 * R[0][R_RIGID].rough, 1e-3 * R[1][R_RIGID].rough,
          R[0][R_RIGID].steps, R[1][R_RIGID].steps, R[0][R_RIGID_D].steps,
          R[1][R_RIGID_D].steps);
  fprintf(rep,
          "\n![support load](support_load_max.png)\n\n"
          "![deflection max](deflection_max.png)\n\n"
          "![deflection min](deflection_min.png)\n\n"
          "![contact force](contact_force.png)\n\n");
  double wall = xdv_now() - t0;
  fprintf(rep, "Total wall time %.0f s. Sanity (finite, positive): %s\n", wall,
          sane ? "**pass**" : "**FAIL**");
  fclose(rep);
  for (int g = 0; g < 2; ++g)
    for (int k = 0; k < N_RUNS; ++k) free(R[g][k].q);
  xdv_plot(XD_SOURCE_DIR, "ida_vs_newmark", dir);
  printf("ida_vs_newmark: %s (%.0f s), report %s/report.md\n",
         sane ? "sane" : "NOT SANE", wall, dir);
  return sane ? 0 : 1;
}
