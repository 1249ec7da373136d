/* Validation study 2 (issue #3): a constant force crossing a simply
 * supported beam (no bed), against Fryba's modal series
 * (validation-anchors.md section 3, 200 modes, resonant term; xdval.c).
 *
 * Table 1's EI and m, span L = 10 m, k = 0 and eta = 0 (set by hand: case
 * files require bed_stiffness > 0), m_U = 0, no suspension, the force enters
 * at x = 0 on a beam at rest and leaves at x = L; alpha in {0.1, 0.5};
 * both solvers at dx = 20 mm.
 *
 * xd_pass does not record a fixed node's history, so the comparisons are
 * what the API gives:
 *  - deflection_max at midspan against the closed form's maximum over the
 *    crossing of w(L/2, t);
 *  - deflection_max at every node against max_t w(x, t) (the envelope);
 *  - rail_displacement under the load against w(v t, t);
 * each within 1 % of the closed form's peak of the compared quantity.
 *
 * Usage: validate_ss_beam [output-dir]   (exit 1 when a tolerance is missed) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define TOL 1e-2
#define SPAN 10.0
#define DX 0.02
#define MODES 200
#define NT_CF 4000 /* closed-form time samples over the crossing */
#define IDA_RTOL 1e-7
#define IDA_ATOL 1e-11
#define IDA_ATOL_V 1e-8

typedef struct {
  double alpha;
  const char *solver;
  double mid_cf, mid, mid_err;    /* normalised by P L^3/(48 EI) */
  double env_err, contact_err;    /* of the peak */
  double contact_peak_cf;
  long steps;
  double wall;
  int ok;
} ss_result;

/* max_t over [0, L/v] of w(x, t) for the nodes x_i (every node), from
 * tabulated modal time functions: T[t][n], S[i][n] = sin(n pi x_i / L). */
static void cf_envelope(const xdv_fryba *f, size_t n_nodes, double dx,
                        double *env) {
  const size_t nt = NT_CF + 1;
  double *T = malloc(nt * MODES * sizeof *T), *S = malloc(MODES * sizeof *S);
  if (!T || !S) {
    free(T), free(S);
    for (size_t i = 0; i < n_nodes; ++i) env[i] = NAN;
    return;
  }
  const double t_end = f->L / f->v;
  for (size_t q = 0; q < nt; ++q)
    for (int n = 1; n <= MODES; ++n)
      T[q * MODES + (size_t)(n - 1)] =
          xdv_fryba_term(n, f->alpha, f->omega, f->omega1,
                         t_end * (double)q / NT_CF, 1e-9);
  for (size_t i = 0; i < n_nodes; ++i) {
    double x = (double)i * dx, best = 0.0;
    for (int n = 1; n <= MODES; ++n) S[n - 1] = sin((double)n * M_PI * x / f->L);
    for (size_t q = 0; q < nt; ++q) {
      double s = 0.0;
      for (int n = 0; n < MODES; ++n) s += T[q * MODES + (size_t)n] * S[n];
      best = fmax(best, f->w0 * s);
    }
    env[i] = best;
  }
  free(T), free(S);
}

/* max over the crossing of w(x, t): scan, then golden refinement. */
static double cf_max_at(const xdv_fryba *f, double x) {
  const double t_end = f->L / f->v, h = t_end / NT_CF;
  double tb = 0.0, wb = -INFINITY;
  for (int q = 0; q <= NT_CF; ++q) {
    double w = xdv_fryba_w(f, x, h * q);
    if (w > wb) wb = w, tb = h * q;
  }
  double a = fmax(0.0, tb - h), c = fmin(t_end, tb + h);
  const double r = 0.5 * (sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    double x1 = c - r * (c - a), x2 = a + r * (c - a);
    if (xdv_fryba_w(f, x, x1) > xdv_fryba_w(f, x, x2)) c = x2;
    else a = x1;
  }
  return fmax(wb, xdv_fryba_w(f, x, 0.5 * (a + c)));
}

static int self_checks(FILE *rep) {
  /* static limit: alpha -> 0 (v tiny), load at midspan: PL^3/(48EI) */
  xdv_fryba f;
  const double P = XDV_F0, L = SPAN, EI = XDV_EI;
  xdv_fryba_init(L, EI, XDV_M, P, 1e-9, MODES, &f);
  double w_static = xdv_fryba_w(&f, 0.5 * L, 0.5 * L / f.v);
  double e_static = fabs(w_static / (P * L * L * L / (48.0 * EI)) - 1.0);
  /* resonant term against its neighbours alpha = n (1 +/- 1e-6) */
  double e_res = 0.0;
  for (int n = 1; n <= 3; ++n)
    for (double t = 0.05; t < 1.0; t += 0.1) {
      const double a = (double)n, om1 = 20.0, ap = a * (1.0 + 1e-6),
                   am = a * (1.0 - 1e-6);
      double r0 = xdv_fryba_term(n, a, a * om1, om1, t, 1e-12);
      double rp = xdv_fryba_term(n, ap, ap * om1, om1, t, 0.0);
      double rm = xdv_fryba_term(n, am, am * om1, om1, t, 0.0);
      e_res = fmax(e_res, fabs(0.5 * (rp + rm) - r0) / fmax(fabs(r0), 1e-3));
    }
  int ok = e_static < 1e-6 && e_res < 1e-4;
  fprintf(rep,
          "Closed-form self-checks (xdval.c): quasi-static limit at midspan "
          "against P L^3/(48 EI): relative error %.1e (tol 1e-6, 200 modes); "
          "resonant term n = alpha against the mean of alpha = n (1 +/- "
          "1e-6), n = 1..3: %.1e (tol 1e-4). %s\n\n",
          e_static, e_res, ok ? "**pass**" : "**FAIL**");
  printf("self-checks: static %.1e, resonant %.1e %s\n", e_static, e_res,
         ok ? "ok" : "FAIL");
  return !ok;
}

static int run(const char *dir, double alpha, int ida, double *env_cf,
               FILE *fenv, FILE *fcon, ss_result *r) {
  memset(r, 0, sizeof *r);
  r->alpha = alpha;
  r->solver = ida ? "ida" : "newmark-paper";
  const double P = XDV_F0, L = SPAN, EI = XDV_EI, m = XDV_M;
  const double v = alpha * (M_PI / L) * sqrt(EI / m);
  const double wref = P * L * L * L / (48.0 * EI);
  xdv_fryba f;
  xdv_fryba_init(L, EI, m, P, v, MODES, &f);
  /* IDA: the force starts 3 dx before the support, where its B-spline
   * weights on the unknowns are zero, so that it enters the span smoothly
   * (C2) at x = 0; a force switched on at x = 0 rings the undamped
   * grid-scale modes, which IDA then resolves at ~1e-7 s steps. The
   * closed form is evaluated at t = x_c / v. newmark-paper snaps the load
   * to node 1 for any x_c < 1.5 dx, so it starts at x = 0. */
  const double x0 = ida ? -3.0 * DX : 0.0;
  xd_params p = xdv_moving_force_params(L, DX, EI, m, 0.0, 0.0, P, v, x0, L);
  p.solver.initial_state = XD_INIT_REST;
  if (ida) xdv_use_ida(&p, IDA_RTOL, IDA_ATOL, IDA_ATOL_V);
  xdv_run rr;
  if (xdv_run_pass(&p, &rr) != XD_OK) return -1;
  const xd_pass *ps = rr.pass;
  r->steps = ps->n_steps, r->wall = rr.wall;
  const size_t n = ps->n_nodes, mid = n / 2;
  r->mid_cf = cf_max_at(&f, 0.5 * L) / wref;
  r->mid = ps->deflection_max[mid] / wref;
  r->mid_err = fabs(r->mid - r->mid_cf) / r->mid_cf;
  double peak = 0.0, e = 0.0;
  for (size_t i = 0; i < n; ++i) peak = fmax(peak, env_cf[i]);
  for (size_t i = 0; i < n; ++i)
    e = fmax(e, fabs(ps->deflection_max[i] - env_cf[i]) / peak);
  r->env_err = e;
  /* under the load */
  double *wc = malloc(ps->n_t * sizeof *wc);
  if (!wc) return -1;
  double cpeak = 0.0, ce = 0.0;
  for (size_t q = 0; q < ps->n_t; ++q) {
    double x = fmin(fmax(ps->x_contact[q], 0.0), L);
    wc[q] = xdv_fryba_w(&f, x, x / v);
    cpeak = fmax(cpeak, wc[q]);
  }
  for (size_t q = 0; q < ps->n_t; ++q)
    if (ps->x_contact[q] >= 0.0)
      ce = fmax(ce, fabs(ps->rail_displacement[q] - wc[q]) / cpeak);
  r->contact_err = ce, r->contact_peak_cf = cpeak / wref;
  size_t bad = xdv_nonfinite(ps->deflection_max, n) +
               xdv_nonfinite(ps->rail_displacement, ps->n_t);
  r->ok = bad == 0 && r->mid_err <= TOL && r->env_err <= TOL &&
          r->contact_err <= TOL;
  /* CSV columns are written by the caller's layout: one column per solver */
  if (fenv)
    for (size_t i = 0; i < n; i += 5)
      fprintf(fenv, "%s,%.6f,%.8e,%.8e\n", ida ? "ida" : "newmark",
              (double)i * DX / L, env_cf[i] / wref, ps->deflection_max[i] / wref);
  if (fcon)
    for (size_t q = 0; q < ps->n_t; ++q)
      fprintf(fcon, "%s,%.6f,%.8e,%.8e\n", ida ? "ida" : "newmark",
              ps->x_contact[q] / L, wc[q] / wref, ps->rail_displacement[q] / wref);
  free(wc);
  xdv_run_free(&rr);
  (void)dir;
  printf("  %-13s alpha %.1f: midspan max %.5f (cf %.5f, err %.1e), envelope "
         "err %.1e, under-load err %.1e, %ld steps, %.1f s %s\n",
         r->solver, alpha, r->mid, r->mid_cf, r->mid_err, r->env_err,
         r->contact_err, r->steps, r->wall, r->ok ? "ok" : "FAIL");
  fflush(stdout);
  return 0;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  double t0 = xdv_now();
  FILE *rep = xdv_open(dir, "report.md");
  if (!rep) return 2;
  const double L = SPAN, EI = XDV_EI, m = XDV_M, P = XDV_F0;
  fprintf(rep,
          "# Validation: constant force crossing a simply supported beam\n\n"
          "Anchor 3 of validation-anchors.md (Fryba 1972, undamped, 200 modes, "
          "resonant term at n = alpha; validation/xdval.c). Span L = %g m, "
          "EI = 2.44e7 N m^2, m = 480 kg/m, no bed (k = 0, eta = 0, set by "
          "hand: xd_beam_create_from_params and the solvers accept it, the SS "
          "beam being nonsingular), P = 100 kN, m_U = 0, no suspension; the "
          "beam starts at rest (initial_state rest), the force enters at "
          "x = 0 and leaves at x = L. dx = %g mm (%d cells). Deflections are "
          "normalised by P L^3/(48 EI) = %.4f mm. omega_1 = %.3f rad/s.\n\n"
          "Produced by `build/validation/validate_ss_beam` (ctest -R validation_ss_beam).\n\n",
          L, 1e3 * DX, (int)(L / DX + 0.5), 1e3 * P * L * L * L / (48.0 * EI),
          (M_PI / L) * (M_PI / L) * sqrt(EI / m));
  int fail = self_checks(rep);
  fprintf(rep,
          "xd_pass records no fixed node's history: compared are "
          "deflection_max at midspan against the maximum over the crossing "
          "of w(L/2, t); deflection_max at every node against max_t w(x, t); "
          "and rail_displacement under the load against w(v t, t) (IDA: the "
          "B-spline interpolant at x_c; newmark-paper: the node nearest to "
          "x_c, compared at x_c). Tolerance: 1 %% of the closed form's peak of "
          "each quantity. IDA: rtol %.0e, atol %.0e m, %.0e m/s, order <= 2, "
          "output at node crossings, the force starting 3 dx before the "
          "support so that it enters the span smoothly (its B-spline weights "
          "on the unknowns grow from zero; the closed form is taken at "
          "t = x_c/v); newmark-paper: dt = dx/v, from x = 0.\n\n"
          "| alpha | v (m/s) | solver | midspan max, closed form | midspan max, "
          "solver | rel. err | envelope err/peak | under-load err/peak | peak "
          "under load, closed form | steps | wall (s) | |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
          IDA_RTOL, IDA_ATOL, IDA_ATOL_V);
  const double as[2] = {0.1, 0.5};
  for (int a = 0; a < 2; ++a) {
    const double v = as[a] * (M_PI / L) * sqrt(EI / m);
    xdv_fryba f;
    xdv_fryba_init(L, EI, m, P, v, MODES, &f);
    const size_t n = (size_t)(L / DX + 0.5) + 1;
    double *env = malloc(n * sizeof *env);
    if (!env) return 2;
    cf_envelope(&f, n, DX, env);
    char name[64];
    snprintf(name, sizeof name, "envelope_a%.1f.csv", as[a]);
    FILE *fe = xdv_open(dir, name);
    snprintf(name, sizeof name, "contact_a%.1f.csv", as[a]);
    FILE *fc = xdv_open(dir, name);
    if (fe) fprintf(fe, "solver,x_over_L,closed_form,solver_value\n");
    if (fc) fprintf(fc, "solver,vt_over_L,closed_form,solver_value\n");
    ss_result res[2];
    for (int s = 0; s < 2; ++s) {
      if (run(dir, as[a], s == 0, env, fe, fc, &res[s]) != 0) {
        res[s].ok = 0;
        res[s].solver = s == 0 ? "ida" : "newmark-paper";
      }
      fail |= !res[s].ok;
      ss_result *r = &res[s];
      fprintf(rep, "| %.1f | %.3f | %s | %.5f | %.5f | %.1e | %.1e | %.1e | "
                   "%.5f | %ld | %.1f | %s |\n",
              as[a], v, r->solver, r->mid_cf, r->mid, r->mid_err, r->env_err,
              r->contact_err, r->contact_peak_cf, r->steps, r->wall,
              r->ok ? "pass" : "**FAIL**");
    }
    if (fe) fclose(fe);
    if (fc) fclose(fc);
    /* closed-form midspan history, with the solvers' maxima */
    snprintf(name, sizeof name, "midspan_a%.1f.csv", as[a]);
    FILE *fm = xdv_open(dir, name);
    if (fm) {
      fprintf(fm, "vt_over_L,closed_form,ida_max,newmark_max\n");
      for (int q = 0; q <= 1000; ++q) {
        double t = (L / v) * q / 1000.0;
        fprintf(fm, "%.5f,%.8e,%.8e,%.8e\n", q / 1000.0,
                xdv_fryba_w(&f, 0.5 * L, t) / (P * L * L * L / (48.0 * EI)),
                res[0].mid, res[1].mid);
      }
      fclose(fm);
    }
    free(env);
  }
  fprintf(rep,
          "\n![midspan](ss_beam.png)\n\n"
          "The midspan history itself (the closed form's curve in the plot) "
          "cannot be compared: xd_pass has no probe of a fixed node (see "
          "moving_force/report.md for the proposed API).\n\n");
  double wall = xdv_now() - t0;
  fprintf(rep, "Total wall time %.0f s. Result: %s\n", wall,
          fail ? "**FAIL**" : "**all checks pass**");
  fclose(rep);
  xdv_plot(XD_SOURCE_DIR, "ss_beam", dir);
  printf("ss_beam: %s (%.0f s), report %s/report.md\n", fail ? "FAIL" : "pass",
         wall, dir);
  return fail ? 1 : 0;
}
